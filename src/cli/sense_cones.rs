//! `tabletop sense cones`: cone views of a part and every pose consistent with them
//! (Jia & Erdmann 1994, §2 and §4).

use super::{AngleArg, CliError, Globals, Outcome, PartArgs, PointArg, PoseArg};
use crate::geometry::{ConvexPolygon, Point, Pose, Vector};
use crate::sensing::inscription::{poses_from_cones, Cone, PoseCandidate, Tolerance};
use crate::sensing::scene::{read_cone, SensorError, StaticScene};
use clap::Args;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde_json::{json, Value};
use std::fmt::Write;

const EXAMPLES: &str = "\
Examples:
  # A part at a known pose, seen from two sites: which poses fit the two cones?
  tabletop sense cones --polygon \"0,0 30,0 40,20 10,30\" --pose 50,40,30deg \\
      --site -40,0 --site 120,130

  # The same with 0.1° of Gaussian noise on every ray, and a picture
  tabletop sense cones --polygon \"0,0 30,0 40,20 10,30\" --pose 50,40,30deg \\
      --site -40,0 --site 120,130 --noise 0.1deg --seed 7 --svg cones.svg

  # Cones measured elsewhere (apex, then the left and right ray directions), read to six
  # digits, so searched with a small angular tolerance
  tabletop sense cones --polygon \"0,0 30,0 40,20 10,30\" --noise 0.001deg \\
      --cone \"-40,0 0.762526,0.646958 0.913812,0.406138\" \\
      --cone \"120,130 -0.506179,-0.862428 -0.791137,-0.611638\"

A cone is what a camera at the site sees: the apex and the two outermost rays that graze the
part. `left` is the counterclockwise-most ray as seen from the apex (the part lies to its right),
`right` the clockwise-most one. Two cones with distinct apexes usually fix the pose; the answer
lists every pose consistent with all cones (at most 6n for two cones, Jia & Erdmann 1994,
Corollary 1), each with its residual (how far the worst ray misses the placed part) and its
tolerance box. Exit status 1 means no pose fits the cones read from --site (could not decide);
given --cone values that no pose of the part fits are bad input (exit status 2).";

/// Cone views of a part from exterior sites (or given cones), then every pose consistent with
/// them (sensing by inscription, Jia & Erdmann 1994, §2.2.4, Algorithm 2).
#[derive(Debug, Args)]
#[command(after_long_help = EXAMPLES)]
pub struct SenseConesArgs {
    #[command(flatten)]
    part: PartArgs,
    /// The part's true pose X,Y,THETA; with --site the cones are computed from it, with --cone
    /// it is only used to say which returned pose is the true one.
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    pose: Option<PoseArg>,
    /// A sensor site X,Y outside the part (repeat; at least two). Needs --pose.
    #[arg(
        long = "site",
        value_name = "X,Y",
        allow_hyphen_values = true,
        conflicts_with = "cones"
    )]
    sites: Vec<PointArg>,
    /// A measured cone "AX,AY LDX,LDY RDX,RDY": apex, left and right ray directions (repeat; at
    /// least two).
    #[arg(long = "cone", value_name = "CONE", allow_hyphen_values = true)]
    cones: Vec<String>,
    /// Standard deviation of Gaussian noise on each ray's angle (e.g. 0.1deg). With --site the
    /// rays are perturbed by it; in both modes the poses are then searched with this tolerance
    /// and refined by least squares (Jia & Erdmann 1994, §4).
    #[arg(long, value_name = "ANGLE", allow_hyphen_values = true)]
    noise: Option<AngleArg>,
    /// Seed of the noise generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write an SVG picture of the cones, the loci and every candidate pose (like the paper's
    /// Fig. 2, 5 and 6).
    #[arg(long, value_name = "FILE")]
    svg: Option<std::path::PathBuf>,
}

fn parse_cone(s: &str, i: usize) -> Result<Cone, CliError> {
    let bad = |m: String| CliError::Input(format!("--cone #{} `{s}`: {m}", i + 1));
    let pts: Vec<Point> = s
        .split_whitespace()
        .map(crate::units::parse_point)
        .collect::<Result<_, _>>()
        .map_err(bad)?;
    if pts.len() != 3 {
        return Err(bad(
            "expected three X,Y pairs: apex, left direction, right direction".into(),
        ));
    }
    Cone::new(pts[0], pts[1].coords, pts[2].coords, i).map_err(|e| bad(e.to_string()))
}

fn turn(v: &Vector, a: f64) -> Vector {
    let (s, c) = a.sin_cos();
    Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// `tabletop sense cones`.
pub fn run(a: &SenseConesArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let poly = a.part.resolve()?;
    let part = ConvexPolygon::from_polygon(poly).map_err(|e| {
        CliError::Input(format!(
            "part: {e} (sensing by inscription needs a convex part)"
        ))
    })?;
    let sigma = a.noise.map(|n| n.0).unwrap_or(0.0);
    if sigma < 0.0 {
        return Err(CliError::Input(format!(
            "--noise {sigma} rad: the noise's standard deviation must be ≥ 0"
        )));
    }
    let tol = Tolerance::angular(sigma);
    let truth: Option<Pose> = a.pose.map(|p| p.0);
    if let Some(p) = truth {
        if !p.is_finite() {
            return Err(CliError::Input("--pose: not finite".into()));
        }
    }
    let cones: Vec<Cone> = if !a.sites.is_empty() {
        let pose = truth.ok_or_else(|| {
            CliError::Input("--site needs --pose (the part's true pose) to compute cones".into())
        })?;
        let scene = StaticScene {
            parts: vec![part.transformed(&pose).polygon().clone()],
        };
        let mut rng = ChaCha8Rng::seed_from_u64(a.seed);
        let noise = Normal::new(0.0, sigma.max(0.0))
            .map_err(|e| CliError::Input(format!("--noise: {e}")))?;
        let mut out = Vec::new();
        for (i, s) in a.sites.iter().enumerate() {
            let t = read_cone(&scene, &s.0).map_err(|e| match e {
                SensorError::SiteInsidePart { x, y, .. } => CliError::Input(format!(
                    "--site {x},{y} (site #{}) is inside or on the part at --pose: a cone needs an exterior site",
                    i + 1
                )),
                other => CliError::Input(format!("--site #{}: {other}", i + 1)),
            })?;
            let mut c = Cone::from_tangents(&t);
            if sigma > 0.0 {
                c.left = turn(&c.left, noise.sample(&mut rng));
                c.right = turn(&c.right, noise.sample(&mut rng));
            }
            out.push(c);
        }
        out
    } else {
        a.cones
            .iter()
            .enumerate()
            .map(|(i, s)| parse_cone(s, i))
            .collect::<Result<_, _>>()?
    };
    if cones.len() < 2 {
        return Err(CliError::Input(format!(
            "need at least two cones (--site with --pose, or --cone), got {}",
            cones.len()
        )));
    }
    let poses =
        poses_from_cones(&part, &cones, &tol).map_err(|e| CliError::Input(e.to_string()))?;
    // Measured cones that no pose of the part fits contradict the part: the input is wrong, not
    // the sensing undecided (the cones from --site always come from a real pose).
    if poses.is_empty() && a.sites.is_empty() {
        return Err(CliError::Input(format!(
            "--cone: no pose of the part is consistent with these {} cones{}",
            cones.len(),
            if sigma > 0.0 {
                " within --noise"
            } else {
                " (give --noise if they are measured)"
            }
        )));
    }
    let true_index = truth.and_then(|t| true_pose_index(&poses, &t));

    if let Some(path) = &a.svg {
        let svg = crate::render::inscription::cones_figure(&part, &cones, &poses, truth.as_ref());
        std::fs::write(path, svg)
            .map_err(|e| CliError::Input(format!("--svg {}: {e}", path.display())))?;
    }

    let json = json!({
        "cones": cones.iter().map(|c| json!({
            "apex": [c.apex.x, c.apex.y],
            "left": [c.left.x, c.left.y],
            "right": [c.right.x, c.right.y],
        })).collect::<Vec<Value>>(),
        "poses": poses.iter().map(|c| json!({"theta": c.pose.theta, "x": c.pose.x, "y": c.pose.y})).collect::<Vec<Value>>(),
        "true_pose_index": true_index,
        "residuals": poses.iter().map(|c| c.residual).collect::<Vec<f64>>(),
        "tolerances": poses.iter().map(|c| json!({"theta": c.tolerance.theta, "x": c.tolerance.x, "y": c.tolerance.y})).collect::<Vec<Value>>(),
        "noise": sigma,
        "decided": poses.len() == 1,
    });
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{} cone{}, {} consistent pose{}{}:",
        cones.len(),
        if cones.len() == 1 { "" } else { "s" },
        poses.len(),
        if poses.len() == 1 { "" } else { "s" },
        if sigma > 0.0 {
            format!(" (ray noise {:.4}°)", sigma.to_degrees())
        } else {
            String::new()
        }
    );
    for (i, c) in poses.iter().enumerate() {
        let _ = writeln!(
            text,
            "  [{i}] x = {:.6}, y = {:.6}, theta = {:.6} rad ({:.4}°)  residual {:.2e}  ± ({:.2e}, {:.2e}, {:.2e} rad){}",
            c.pose.x,
            c.pose.y,
            c.pose.theta,
            c.pose.theta.to_degrees(),
            c.residual,
            c.tolerance.x,
            c.tolerance.y,
            c.tolerance.theta,
            if Some(i) == true_index { "  ← true pose" } else { "" }
        );
    }
    let code = if poses.is_empty() {
        let _ = writeln!(
            text,
            "could not decide: no pose of the part is consistent with these cones"
        );
        1
    } else {
        if poses.len() > 1 {
            let _ = writeln!(
                text,
                "ambiguous: {} poses fit; another cone or a point sample tells them apart",
                poses.len()
            );
        }
        if truth.is_some() && true_index.is_none() {
            let _ = writeln!(text, "the true pose is not among them");
        }
        0
    };
    Ok(Outcome { json, text, code })
}

/// The candidate whose tolerance box holds `truth` (or which is within 1e-6 of it in every
/// coordinate), the nearest if several do.
fn true_pose_index(poses: &[PoseCandidate], truth: &Pose) -> Option<usize> {
    let dist = |c: &PoseCandidate| {
        crate::geometry::angle_diff(c.pose.theta, truth.theta).abs()
            + (c.pose.x - truth.x).hypot(c.pose.y - truth.y)
    };
    poses
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            c.contains(truth)
                || (crate::geometry::angle_diff(c.pose.theta, truth.theta).abs() < 1e-6
                    && (c.pose.x - truth.x).abs() < 1e-6 * (1.0 + truth.x.abs())
                    && (c.pose.y - truth.y).abs() < 1e-6 * (1.0 + truth.y.abs()))
        })
        .min_by(|a, b| dist(a.1).total_cmp(&dist(b.1)))
        .map(|(i, _)| i)
}

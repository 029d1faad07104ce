//! `tabletop stable-poses`: analytic stable poses of a part in the fence corner
//! (Jia & Erdmann 1994, §3.1, Fig. 7), against one fence (Goldberg 1993), or the fence design of
//! a conveyor feeder that leaves it in one orientation (Berretty et al. 2001).

use super::{AngleArg, CliError, Globals, Outcome, PartArgs};
use crate::feeding::{
    corner_stable_poses, fence_stable_poses, plan_fence_feeder, CornerPoses, FeederConfig,
    FencePlan, FencePoses,
};
use crate::geometry::{wrap_angle, Polygon};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use std::fmt::Write;

const EXAMPLES: &str = "\
Fixtures:
  corner  Two fences meet at the origin: one on the line y = 0, one on x = 0. The part lies in
          x ≥ 0, y ≥ 0 and is pushed along −(cos β, sin β) with 0 < β < 90° (--push-angle β,
          default 45°). It settles where the height of its centre of mass along the push,
          U(θ) = cos β·(c_x − min x) + sin β·(c_y − min y), has a strict local minimum: touching
          both fences, with an edge flush against at least one (Jia & Erdmann 1994, Fig. 7).
  fence   One frictionless fence through the origin whose inward normal is (cos ψ, sin ψ)
          (--push-angle ψ, default 90°: the fence y = 0). The part is pushed along −(cos ψ, sin ψ)
          and turns until an edge is flush (Goldberg 1993). The push function maps every initial
          orientation to the pose it ends in; its steps are the radius function's maxima. Poses
          put the centre of mass on the fence's normal through the origin.
  feeder  A conveyor moving along +x with fences across it at 10°–80° to the belt, alternating
          sides (--alpha-min, --alpha-max, --alpha-step): the fewest fences that leave every part
          in one orientation (up to the push function's symmetry), and that orientation in the
          world frame (belt along +x).

Conventions: a pose (x, y, theta) rotates the part's own vertices by theta about its origin, then
translates by (x, y); theta is in [0, 2π). Vertex indices name the part's vertices as stored,
counterclockwise (listed as `vertices` in the JSON). A basin is the range of initial orientations
that end in a pose; its share of the circle is the chance of reaching the pose from a uniformly
random orientation.

Examples:
  # The stable poses of an L bracket in the corner, with a picture like Fig. 7(a)
  tabletop stable-poses --polygon \"0,0 30,0 30,10 10,10 10,20 0,20\" --svg corner.svg

  # The same part pushed against the fence y = 0, and its push function, as JSON
  tabletop stable-poses --polygon \"0,0 30,0 30,10 10,10 10,20 0,20\" --fixture fence --json

  # A fence feeder for a part from a world file
  tabletop stable-poses --part worlds/parts.toml#l_bracket --fixture feeder";

/// Which fixture pushes the part.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Fixture {
    /// Two fences at a right angle (y = 0 and x = 0), pushed into the corner.
    Corner,
    /// One fence, pushed along its normal.
    Fence,
    /// Alternating fences across a conveyor belt moving along +x.
    Feeder,
}

/// Analytic stable poses of a part pushed into the fence corner or against one fence, or a fence
/// design that orients it on a conveyor.
#[derive(Debug, Args)]
#[command(after_long_help = EXAMPLES)]
pub struct StablePosesArgs {
    #[command(flatten)]
    part: PartArgs,
    /// The fixture: corner (fences y = 0 and x = 0), fence (one fence), or feeder (conveyor
    /// fences). See --help for their conventions.
    #[arg(long, value_enum, default_value_t = Fixture::Corner)]
    fixture: Fixture,
    /// Corner: β, the part pushed along −(cos β, sin β), 0 < β < 90° (default 45deg). Fence: ψ,
    /// the fence's inward normal angle, the part pushed along −(cos ψ, sin ψ) (default 90deg).
    #[arg(long, value_name = "ANGLE", allow_hyphen_values = true)]
    push_angle: Option<AngleArg>,
    /// Feeder: smallest fence angle to the belt.
    #[arg(long, value_name = "ANGLE", default_value = "10deg")]
    alpha_min: AngleArg,
    /// Feeder: largest fence angle to the belt.
    #[arg(long, value_name = "ANGLE", default_value = "80deg")]
    alpha_max: AngleArg,
    /// Feeder: grid step of the fence angles searched.
    #[arg(long, value_name = "ANGLE", default_value = "1deg")]
    alpha_step: AngleArg,
    /// Feeder: the longest fence sequence searched.
    #[arg(long, value_name = "N", default_value_t = 10)]
    max_fences: usize,
    /// Write an SVG picture of the stable poses overlaid on the fixture (corner and fence).
    #[arg(long, value_name = "FILE")]
    svg: Option<std::path::PathBuf>,
}

/// Runs `tabletop stable-poses`.
pub fn run(a: &StablePosesArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let part = a.part.resolve()?;
    let input = |e: crate::feeding::FeedingError| CliError::Input(e.to_string());
    let (mut json, text, svg) = match a.fixture {
        Fixture::Corner => {
            let beta = a.push_angle.map_or(std::f64::consts::FRAC_PI_4, |x| x.0);
            let c = corner_stable_poses(&part, beta)
                .map_err(|e| CliError::Input(format!("--push-angle: {e}")))?;
            let svg = crate::render::feeding::corner_poses_svg(&part, &c, 640.0);
            (corner_json(&c), corner_text(&part, &c), Some(svg))
        }
        Fixture::Fence => {
            let psi = a.push_angle.map_or(std::f64::consts::FRAC_PI_2, |x| x.0);
            let f = fence_stable_poses(&part, psi)
                .map_err(|e| CliError::Input(format!("--push-angle: {e}")))?;
            let svg = crate::render::feeding::fence_poses_svg(&part, &f, 640.0);
            (fence_json(&f), fence_text(&part, &f), Some(svg))
        }
        Fixture::Feeder => {
            if a.push_angle.is_some() {
                return Err(CliError::Input(
                    "--push-angle does not apply to --fixture feeder (the fences set the pushes)"
                        .into(),
                ));
            }
            let cfg = FeederConfig {
                alpha_min: a.alpha_min.0,
                alpha_max: a.alpha_max.0,
                step: a.alpha_step.0,
                max_fences: a.max_fences,
                ..FeederConfig::default()
            };
            let plan = plan_fence_feeder(&part, &cfg).map_err(input)?;
            let last = plan.fences.last().expect("a plan has a fence").push_angle;
            let f = fence_stable_poses(&part, last).map_err(input)?;
            (feeder_json(&plan, &f), feeder_text(&part, &plan), None)
        }
    };
    json["centroid"] = json!([part.centroid().x, part.centroid().y]);
    json["vertices"] = part.vertices().iter().map(|v| json!([v.x, v.y])).collect();
    if let Some(path) = &a.svg {
        let Some(svg) = svg else {
            return Err(CliError::Input(
                "--svg draws the corner and fence fixtures; the feeder has no picture yet".into(),
            ));
        };
        std::fs::write(path, svg)
            .map_err(|e| CliError::Input(format!("--svg {}: {e}", path.display())))?;
    }
    Ok(Outcome::ok(json, text))
}

fn basin_json(lo: f64, hi: f64) -> Value {
    json!({"lo": lo, "hi": hi, "fraction": ((hi - lo) / std::f64::consts::TAU).min(1.0)})
}

fn corner_json(c: &CornerPoses) -> Value {
    json!({
        "fixture": "corner",
        "push_angle": c.beta,
        "poses": c.poses.iter().map(|p| json!({
            "theta": p.pose.theta,
            "x": p.pose.x,
            "y": p.pose.y,
            "contacts": {"bottom": p.contacts.bottom, "left": p.contacts.left},
            "flush_edges": {"bottom": p.contacts.bottom_flush_edge, "left": p.contacts.left_flush_edge},
            "basin": basin_json(p.basin.lo, p.basin.hi),
            "potential": p.potential,
            "symmetric_to": p.congruent_to,
        })).collect::<Vec<Value>>(),
        "maxima": c.maxima,
        "marginal": c.marginal,
    })
}

fn fence_json(f: &FencePoses) -> Value {
    let mut push: Vec<Value> = f
        .poses
        .iter()
        .enumerate()
        .map(|(i, p)| {
            json!({"from": wrap_angle(p.basin.lo), "to": wrap_angle(p.basin.hi), "pose": i, "theta": p.pose.theta})
        })
        .collect();
    push.sort_by(|a, b| {
        a["from"]
            .as_f64()
            .unwrap_or(0.0)
            .total_cmp(&b["from"].as_f64().unwrap_or(0.0))
    });
    json!({
        "fixture": "fence",
        "push_angle": f.push_angle,
        "poses": f.poses.iter().map(|p| json!({
            "theta": p.pose.theta,
            "x": p.pose.x,
            "y": p.pose.y,
            "flush_edge": p.flush_edge,
            "contacts": p.contacts,
            "radius": p.radius,
            "basin": basin_json(p.basin.lo, p.basin.hi),
            "symmetric_to": p.congruent_to,
        })).collect::<Vec<Value>>(),
        "push_function": push,
        "breakpoints": f.steps,
    })
}

fn feeder_json(plan: &FencePlan, last: &FencePoses) -> Value {
    let finals: Vec<Value> = last
        .poses
        .iter()
        .filter(|p| {
            plan.final_thetas
                .iter()
                .any(|&t| crate::geometry::angle_diff(t, p.pose.theta).abs() < 1e-9)
        })
        .map(|p| json!({"theta": p.pose.theta, "x": p.pose.x, "y": p.pose.y}))
        .collect();
    json!({
        "fixture": "feeder",
        "belt_direction": [1.0, 0.0],
        "fences": plan.fences,
        "final_theta": plan.final_theta,
        "final_thetas": plan.final_thetas,
        "flush_edge": plan.flush_edge,
        "margin": plan.margin,
        "classes": plan.classes,
        "poses": finals,
    })
}

fn deg(x: f64) -> String {
    format!("{:.3}", x.to_degrees())
}

fn list(v: &[usize]) -> String {
    v.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

fn header(part: &Polygon, text: &mut String) {
    let c = part.centroid();
    let _ = writeln!(
        text,
        "part: {} vertices, centroid ({:.6}, {:.6}), area {:.6}",
        part.len(),
        c.x,
        c.y,
        part.area()
    );
}

fn corner_text(part: &Polygon, c: &CornerPoses) -> String {
    let mut t = String::new();
    header(part, &mut t);
    let _ = writeln!(
        t,
        "fence corner (fences y = 0 and x = 0), pushed along −(cos β, sin β), β = {}°: {} stable pose{}",
        deg(c.beta),
        c.poses.len(),
        if c.poses.len() == 1 { "" } else { "s" }
    );
    let _ = writeln!(
        t,
        "{:>3}  {:>10}  {:>12}  {:>12}  {:>12}  {:>12}  {:>22}  {:>6}  congruent to",
        "#", "theta°", "x", "y", "bottom y=0", "left x=0", "basin (θ°)", "share"
    );
    for (i, p) in c.poses.iter().enumerate() {
        let _ = writeln!(
            t,
            "{:>3}  {:>10}  {:>12.6}  {:>12.6}  {:>12}  {:>12}  {:>22}  {:>6.3}  {}",
            i,
            deg(p.pose.theta),
            p.pose.x,
            p.pose.y,
            list(&p.contacts.bottom),
            list(&p.contacts.left),
            format!("[{}, {})", deg(p.basin.lo), deg(p.basin.hi)),
            p.basin.fraction(),
            if p.congruent_to.is_empty() {
                "-".into()
            } else {
                list(&p.congruent_to)
            }
        );
    }
    if !c.marginal.is_empty() {
        let _ = writeln!(
            t,
            "marginal balances (zero one-sided slope, not stable) at θ° = {}",
            c.marginal
                .iter()
                .map(|&x| deg(x))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        t,
        "vertex indices name the counterclockwise vertex list (JSON `vertices`)"
    );
    t
}

fn fence_text(part: &Polygon, f: &FencePoses) -> String {
    let mut t = String::new();
    header(part, &mut t);
    let _ = writeln!(
        t,
        "one fence through the origin, inward normal at ψ = {}°, pushed along −(cos ψ, sin ψ): {} stable pose{}",
        deg(f.push_angle),
        f.poses.len(),
        if f.poses.len() == 1 { "" } else { "s" }
    );
    let _ = writeln!(
        t,
        "{:>3}  {:>10}  {:>12}  {:>12}  {:>12}  {:>12}  {:>22}  {:>6}  congruent to",
        "#", "theta°", "x", "y", "on fence", "radius", "push from θ° in", "share"
    );
    for (i, p) in f.poses.iter().enumerate() {
        let _ = writeln!(
            t,
            "{:>3}  {:>10}  {:>12.6}  {:>12.6}  {:>12}  {:>12.6}  {:>22}  {:>6.3}  {}",
            i,
            deg(p.pose.theta),
            p.pose.x,
            p.pose.y,
            list(&p.contacts),
            p.radius,
            format!("[{}, {})", deg(p.basin.lo), deg(p.basin.hi)),
            p.basin.fraction(),
            if p.congruent_to.is_empty() {
                "-".into()
            } else {
                list(&p.congruent_to)
            }
        );
    }
    let _ = writeln!(
        t,
        "vertex indices name the counterclockwise vertex list (JSON `vertices`)"
    );
    t
}

fn feeder_text(part: &Polygon, plan: &FencePlan) -> String {
    let mut t = String::new();
    header(part, &mut t);
    let _ = writeln!(
        t,
        "fence feeder: belt along +x, {} fence{} (the part meets them in this order)",
        plan.fences.len(),
        if plan.fences.len() == 1 { "" } else { "s" }
    );
    let _ = writeln!(
        t,
        "{:>3}  {:>6}  {:>9}  {:>9}  orientations after (θ°)",
        "#", "side", "α°", "ψ°"
    );
    for (i, f) in plan.fences.iter().enumerate() {
        let _ = writeln!(
            t,
            "{:>3}  {:>6}  {:>9}  {:>9}  {}",
            i,
            format!("{:?}", f.side).to_lowercase(),
            deg(f.alpha),
            deg(f.push_angle),
            f.orientations
                .iter()
                .map(|&x| deg(x))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        t,
        "every part leaves at θ = {}° (world frame){}, edge {}–{} against the last fence; margin {}°",
        deg(plan.final_theta),
        if plan.final_thetas.len() > 1 {
            format!(
                " or a symmetric equivalent ({})",
                plan.final_thetas.iter().map(|&x| deg(x)).collect::<Vec<_>>().join(", ")
            )
        } else {
            String::new()
        },
        plan.flush_edge[0],
        plan.flush_edge[1],
        deg(plan.margin)
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(fixture: Fixture, push: Option<f64>) -> StablePosesArgs {
        StablePosesArgs {
            part: PartArgs {
                polygon: Some("0,0 30,0 30,10 10,10 10,20 0,20".into()),
                part: None,
            },
            fixture,
            push_angle: push.map(AngleArg),
            alpha_min: AngleArg(10f64.to_radians()),
            alpha_max: AngleArg(80f64.to_radians()),
            alpha_step: AngleArg(1f64.to_radians()),
            max_fences: 10,
            svg: None,
        }
    }

    #[test]
    fn json_keeps_the_contract() {
        let g = Globals::default();
        for fx in [Fixture::Corner, Fixture::Fence, Fixture::Feeder] {
            let out = run(&args(fx, None), &g).unwrap();
            assert_eq!(out.code, 0);
            let poses = out.json["poses"].as_array().unwrap();
            assert!(!poses.is_empty());
            let th: Vec<f64> = poses.iter().map(|p| p["theta"].as_f64().unwrap()).collect();
            assert!(th.windows(2).all(|w| w[0] < w[1]));
            assert!(th
                .iter()
                .all(|&t| (0.0..std::f64::consts::TAU).contains(&t)));
            assert!(poses.iter().all(|p| p["x"].is_f64() && p["y"].is_f64()));
            assert_eq!(out.json["centroid"], json!([12.5, 7.5]));
        }
    }

    #[test]
    fn bad_input_is_an_input_error() {
        let g = Globals::default();
        for (fx, push) in [
            (Fixture::Corner, Some(0.0)),
            (Fixture::Corner, Some(f64::NAN)),
            (Fixture::Feeder, Some(1.0)),
        ] {
            let e = run(&args(fx, push), &g).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{e}");
        }
        let mut a = args(Fixture::Fence, None);
        a.part.polygon = Some("0,0 1,1 2,2".into());
        assert_eq!(run(&a, &g).unwrap_err().exit_code(), 2);
    }
}

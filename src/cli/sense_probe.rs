//! `tabletop sense probe`: proximity-probe a placed part and reconstruct it (Adler, Panahi,
//! van der Stappen & Goldberg, Algorithm 1), or identify it among known parts (Algorithm 2).

use super::{CliError, Globals, Outcome, PartArgs, PoseArg};
use crate::geometry::{ConvexPolygon, Point, Polygon, Pose};
use crate::sensing::probing::{
    identify, reconstruct_traced, Disk, NoisyOracle, PolygonOracle, ProbeOptions, ProbeRecord,
    ProbingError, Strategy, Tolerances,
};
use clap::Args;
use serde_json::{json, Value};

/// Proximity-probe a part placed at a pose and reconstruct its shape from the readings alone.
///
/// A proximity probe at a point reads the distance to the part's boundary (−1 inside). Knowing
/// only a disk D that contains the part, Algorithm 1 of Adler et al. places each probe on the
/// boundary of the region the readings so far leave feasible and determines the convex part
/// exactly with at most 3.5n + k + 2 probes (n vertices, k ≤ 3 acute angles). With --known, the
/// part is instead identified among a known set (Algorithm 2, at most 2n + 2 probes).
///
/// Examples:
///   tabletop sense probe --polygon "0,0 40,0 40,20 0,30" --pose 100,50,30deg
///   tabletop sense probe --part worlds/parts.toml#l_bracket --disk 0,0,200 --svg probe.svg
///   tabletop sense probe --polygon "0,0 2,0 0,1" --known-polygon "0,0 2,0 0,1" \
///       --known-polygon "0,0 1,0 1,1 0,1" --pose 0.3,0.2,1 --json
///
/// Exit codes: 0 determined (and identified); 1 the readings could not be reconciled (noise
/// beyond the tolerances, or no known part matches); 2 bad input.
#[derive(Debug, Args)]
#[command(verbatim_doc_comment)]
pub struct SenseProbeArgs {
    #[command(flatten)]
    part: PartArgs,
    /// Where the part is: X,Y,THETA (THETA in radians or with a `deg` suffix).
    #[arg(
        long,
        value_name = "X,Y,THETA",
        allow_hyphen_values = true,
        default_value = "0,0,0"
    )]
    pose: PoseArg,
    /// The known disk D ⊃ part: CX,CY,R. Default: about the placed part's vertex centroid, with
    /// radius 1.5 × its circumradius there (a 50% margin).
    #[arg(long, value_name = "CX,CY,R", allow_hyphen_values = true)]
    disk: Option<String>,
    /// A world file whose parts are the known set Γ: identify the part among them.
    #[arg(long, value_name = "FILE")]
    known: Option<std::path::PathBuf>,
    /// A known part "x,y x,y ..." (repeat for a set); used with or instead of --known.
    #[arg(
        long = "known-polygon",
        value_name = "VERTICES",
        allow_hyphen_values = true
    )]
    known_polygon: Vec<String>,
    /// Also match mirror images of the known parts (an augmented set).
    #[arg(long)]
    reflections: bool,
    /// Add a bounded uniform error in [−EPS, EPS] to every reading (world units).
    #[arg(
        long,
        value_name = "EPS",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    noise: f64,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Angle about D's centre of the first probe (radians or `deg`).
    #[arg(
        long,
        value_name = "ANGLE",
        default_value = "0",
        allow_hyphen_values = true
    )]
    start_angle: super::AngleArg,
    /// Give up after this many probes.
    #[arg(long, default_value_t = 100_000)]
    max_probes: usize,
    /// How Algorithm 1 chooses probes: `paper` (Phase 1, then the walk along the edges) or
    /// `query-only` (a baseline: Phase 1's choice until every edge is confirmed).
    #[arg(long, value_enum, default_value_t = StrategyArg::Paper)]
    strategy: StrategyArg,
    /// Stop when the walk answers. By default the probes left under 3.5n + k + 2 audit the
    /// answer: they test the longest stretches of edges that no reading saw,
    /// and place a vertex hidden there (`audit_probes` in the JSON).
    #[arg(long)]
    no_audit: bool,
    /// Return the walk's vertices as they are. By default each edge's line is fitted to every
    /// reading that touches it, and the vertices placed again where the lines cross
    /// (`refit_edges` in the JSON); it takes no probe, and is skipped with --noise.
    #[arg(long)]
    no_refit: bool,
    /// Write a figure like the paper's Fig. 1 (disks, ∂R, Q, the confirmed polygon) to FILE.
    /// When the run stops without an answer, the figure shows the run where it stopped (a
    /// probe that landed inside the part as a red cross), and the exit code is 1.
    #[arg(long, value_name = "FILE")]
    svg: Option<std::path::PathBuf>,
    /// Draw the figure as it stood after N probes (the run still goes to the end). Default: at
    /// the end, when ∂R is the polygon itself; a third of the way is a good picture of Phase 1.
    #[arg(long, value_name = "N")]
    figure_at: Option<usize>,
}

/// `--strategy`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum StrategyArg {
    /// The paper's Phase 1 then Phase 2 walk.
    Paper,
    /// Phase 1's choice to the end.
    QueryOnly,
}

fn parse_disk(s: &str) -> Result<Disk, CliError> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(CliError::Input(format!("--disk `{s}`: expected CX,CY,R")));
    }
    let mut v = [0.0; 3];
    for (i, p) in parts.iter().enumerate() {
        v[i] =
            crate::units::parse_number(p).map_err(|e| CliError::Input(format!("--disk: {e}")))?;
    }
    Disk::new(Point::new(v[0], v[1]), v[2]).map_err(|e| CliError::Input(format!("--disk: {e}")))
}

fn probes_json(ps: &[ProbeRecord]) -> Value {
    Value::Array(
        ps.iter()
            .map(|p| json!({"index": p.index, "point": [p.point.x, p.point.y], "reading": p.reading}))
            .collect(),
    )
}

fn undecided(e: &ProbingError) -> bool {
    matches!(
        e,
        ProbingError::Inconsistent { .. }
            | ProbingError::ProbeInside { .. }
            | ProbingError::BudgetExceeded { .. }
            | ProbingError::Repeating { .. }
            | ProbingError::NoProgress { .. }
            | ProbingError::NotIdentified { .. }
    )
}

pub fn run(a: &SenseProbeArgs, g: &Globals) -> Result<Outcome, CliError> {
    let part = a.part.resolve()?;
    if !a.pose.0.is_finite() {
        return Err(CliError::Input("--pose: not finite".into()));
    }
    let placed: Polygon = part.transformed(&a.pose.0);
    if !placed.is_convex() {
        let v = placed.reflex_vertices()[0];
        return Err(CliError::Input(format!(
            "the part is not convex (vertex {v} is reflex): proximity probing reconstructs convex parts"
        )));
    }
    let disk = match &a.disk {
        Some(s) => parse_disk(s)?,
        None => Disk::around(&placed, 0.5),
    };
    if !disk.strictly_contains(&placed) {
        return Err(CliError::Input(format!(
            "--disk ({}, {}, {}) does not strictly contain the placed part",
            disk.center.x, disk.center.y, disk.radius
        )));
    }
    if !(a.noise.is_finite() && a.noise >= 0.0) {
        return Err(CliError::Input(format!(
            "--noise {}: must be a finite number ≥ 0",
            a.noise
        )));
    }
    let tolerances = if a.noise > 0.0 {
        Tolerances::for_noise(a.noise, disk.radius)
    } else {
        Tolerances::default()
    };
    let opts = ProbeOptions {
        tolerances,
        max_probes: a.max_probes.max(2),
        start_angle: a.start_angle.0,
        verify: true,
        strategy: match a.strategy {
            StrategyArg::Paper => Strategy::Paper,
            StrategyArg::QueryOnly => Strategy::QueryOnly,
        },
        figure_at: a.figure_at,
        audit: !a.no_audit,
        refit: !a.no_refit,
    };
    let mut oracle = NoisyOracle::new(PolygonOracle::new(placed.clone()), a.noise, a.seed);
    let mut doc = json!({
        "disk": {"center": [disk.center.x, disk.center.y], "radius": disk.radius},
        "noise": a.noise,
    });
    let mut text = String::new();
    let mut code = 0u8;
    match reconstruct_traced(&mut oracle, disk, &opts) {
        Ok(r) => {
            doc["probes"] = probes_json(&r.probes);
            doc["count"] = json!(r.count());
            doc["bound"] = json!(r.bound);
            doc["acute"] = json!(r.acute);
            doc["phase1_probes"] = json!(r.phase1_probes);
            doc["audit_probes"] = json!(r.audit_probes);
            doc["refit_edges"] = json!(r.refit_edges);
            doc["vertices"] = Value::Array(r.vertices.iter().map(|v| json!([v.x, v.y])).collect());
            text += &format!(
                "reconstructed a {}-gon ({} acute) with {} probes (bound 3.5n + k + 2 = {}; {} in phase 1, {} in the audit; {} edges refitted)\n",
                r.vertices.len(),
                r.acute,
                r.count(),
                r.bound,
                r.phase1_probes,
                r.audit_probes,
                r.refit_edges
            );
            for v in &r.vertices {
                text += &format!("  vertex {:.6}, {:.6}\n", v.x, v.y);
            }
            if let Some(path) = &a.svg {
                let svg = crate::render::probing::reconstruction_svg(&r, Some(&placed));
                std::fs::write(path, svg)
                    .map_err(|e| CliError::Input(format!("--svg {}: {e}", path.display())))?;
                if !g.quiet {
                    text += &format!("figure written to {}\n", path.display());
                }
            }
        }
        Err(f) if undecided(&f.error) => {
            doc["probes"] = probes_json(&f.probes);
            doc["count"] = json!(f.probes.len());
            doc["bound"] = Value::Null;
            doc["vertices"] = json!([]);
            doc["error"] = json!(f.error.to_string());
            text += &format!(
                "could not determine the part after {} probes: {}\n",
                f.probes.len(),
                f.error
            );
            code = 1;
            if let Some(path) = &a.svg {
                let svg = crate::render::probing::failed_reconstruction_svg(&f, Some(&placed));
                std::fs::write(path, svg)
                    .map_err(|e| CliError::Input(format!("--svg {}: {e}", path.display())))?;
                if !g.quiet {
                    text += &format!(
                        "figure of the run where it stopped written to {}\n",
                        path.display()
                    );
                }
            }
        }
        Err(f) => return Err(CliError::Input(f.error.to_string())),
    }
    // Identification.
    let mut known: Vec<(String, ConvexPolygon)> = Vec::new();
    if let Some(f) = &a.known {
        let world =
            crate::scenario::load_world(f).map_err(|e| CliError::Input(format!("--known: {e}")))?;
        for p in &world.parts {
            let c = ConvexPolygon::from_polygon(p.polygon.clone()).map_err(|e| {
                CliError::Input(format!("--known: part `{}` is not convex: {e}", p.name))
            })?;
            known.push((p.name.clone(), c));
        }
    }
    for (i, s) in a.known_polygon.iter().enumerate() {
        let pts = crate::units::parse_vertices(s)
            .map_err(|e| CliError::Input(format!("--known-polygon #{}: {e}", i + 1)))?;
        let c = ConvexPolygon::new(pts)
            .map_err(|e| CliError::Input(format!("--known-polygon #{}: {e}", i + 1)))?;
        known.push((format!("known-polygon #{}", i + 1), c));
    }
    if !known.is_empty() {
        let set: Vec<ConvexPolygon> = known.iter().map(|(_, c)| c.clone()).collect();
        let mut oracle = NoisyOracle::new(PolygonOracle::new(placed.clone()), a.noise, a.seed);
        match identify(&mut oracle, disk, &set, a.reflections, &opts) {
            Ok(id) => {
                let p: Pose = id.pose;
                doc["identified"] = json!({
                    "index": id.index,
                    "name": known[id.index].0,
                    "reflected": id.reflected,
                    "pose": {"x": p.x, "y": p.y, "theta": crate::geometry::wrap_angle(p.theta)},
                    "count": id.count(),
                    "bound": id.bound,
                    "probes": probes_json(&id.probes),
                    "consistent": id.consistent.iter().map(|(i, r)| json!({"index": i, "reflected": r})).collect::<Vec<_>>(),
                });
                text += &format!(
                    "identified `{}`{} at pose ({:.6}, {:.6}, {:.6}) with {} probes (bound 2n + 2 = {})\n",
                    known[id.index].0,
                    if id.reflected { " (mirrored)" } else { "" },
                    p.x,
                    p.y,
                    crate::geometry::wrap_angle(p.theta),
                    id.count(),
                    id.bound
                );
            }
            Err(e) if undecided(&e) => {
                doc["identified"] = Value::Null;
                doc["identify_error"] = json!(e.to_string());
                text += &format!("could not identify the part: {e}\n");
                code = 1;
            }
            Err(e) => return Err(CliError::Input(e.to_string())),
        }
    }
    Ok(Outcome {
        json: doc,
        text,
        code,
    })
}

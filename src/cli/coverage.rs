//! `tabletop coverage`: the coverage diameter of a part, and optionally a cage of disc robots.

use super::{CliError, Globals, Outcome, PartArgs, PoseArg};
use crate::caging::{
    self, edge_count, form_cage_with, node_count, CageOptions, Coverage, Formulation,
};
use crate::geometry::{ConvexPolygon, Point, Polygon, Pose};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use std::fmt::Write;

/// What `tabletop coverage --help` teaches, after the options.
const GUIDE: &str = "\
The coverage diameter φ_cov of a part is the largest gap between two points that the part cannot
pass through (Vongmasa & Sudsang, \"Coverage Diameters of Polygons\"). Disc robots ringed around
a part cage it as long as every surface gap between neighbouring robots (centre distance − 2r)
stays below φ_cov (Lemma 1), however the ring deforms.

For a convex part φ_cov is its minimum width. For a non-convex part it can be far smaller than
its hull's width: an L whose arms are w wide has φ_cov = w√2, the diagonal of its corner. The
answer comes with its witness, the two boundary points at distance φ_cov where the part is
tightest, and the boundary coverage that attains it: two points starting together at a vertex,
moving apart along the boundary in opposite directions and meeting again, never farther apart
than φ_cov (JSON `states`: each state V_iE_j / E_iV_j with its closest pair a, b).

With --cage R --margin M it also places the fewest robots of radius R around the part at --pose
so that no robot touches the part and every surface gap is below φ_cov − M. With --svg it draws
the part, its coverage diameter (dotted, as in the paper's Fig. 8), the chords of the coverage,
and the robots with their gaps (green below φ_cov − M, orange below φ_cov, red above).

Examples:
  tabletop coverage --polygon \"0,0 60,0 60,30 0,30\"
  tabletop coverage --part worlds/parts.toml#l_bracket --cage 4 --margin 2 --pose 0,0,20deg \\
      --svg l_bracket.svg
  tabletop coverage --part worlds/parts.toml#t_part --json";

/// `tabletop coverage`: the coverage diameter of a part, its witness and boundary coverage, and
/// optionally a cage of disc robots (see [`GUIDE`]).
#[derive(Debug, Args)]
#[command(after_help = GUIDE)]
pub struct CoverageArgs {
    #[command(flatten)]
    part: PartArgs,
    /// Also place a cage of disc robots of this radius (world units) around the part.
    #[arg(
        long,
        value_name = "R",
        requires = "margin",
        allow_hyphen_values = true
    )]
    cage: Option<f64>,
    /// With --cage: keep every surface gap below φ_cov minus this (world units, > 0).
    #[arg(long, value_name = "M", requires = "cage", allow_hyphen_values = true)]
    margin: Option<f64>,
    /// With --cage: the part's pose X,Y,THETA (THETA in radians or with a `deg` suffix).
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    pose: Option<PoseArg>,
    /// With --cage: smallest distance between a robot and the part's hull (default R/50).
    #[arg(long, value_name = "C", requires = "cage", allow_hyphen_values = true)]
    clearance: Option<f64>,
    /// Write an SVG picture to this file.
    #[arg(long, value_name = "FILE")]
    svg: Option<std::path::PathBuf>,
    /// Which state graph to search: `complete` (correct), or `paper` (§IV-D as printed, which
    /// misses transitions between opposite sides of a square and can overestimate φ_cov).
    #[arg(long, value_enum, default_value_t = GraphArg::Complete)]
    graph: GraphArg,
}

/// `--graph`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum GraphArg {
    Complete,
    Paper,
}

fn xy(p: &Point) -> Value {
    json!([p.x, p.y])
}

pub fn run(a: &CoverageArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let part = a.part.resolve()?;
    let formulation = match a.graph {
        GraphArg::Complete => Formulation::Complete,
        GraphArg::Paper => Formulation::Paper,
    };
    let cov = caging::coverage_diameter_with(&part, formulation)
        .map_err(|e| CliError::Input(format!("part: {e}")))?;
    let pose = a.pose.map(|p| p.0).unwrap_or_default();
    let mut doc = coverage_json(&part, &cov);
    let mut text = coverage_text(&part, &cov);
    let cage = match (a.cage, a.margin) {
        (Some(r), Some(m)) => {
            let opts = CageOptions {
                clearance: a.clearance,
                phi_cov: Some(cov.phi_cov),
                ..CageOptions::default()
            };
            let cage = form_cage_with(&part, pose, r, m, &opts)
                .map_err(|e| CliError::Input(format!("--cage {r} --margin {m}: {e}")))?;
            doc["cage"] = cage_json(&cage, pose);
            let _ = write!(
                text,
                "\ncage: {} robots of radius {} (at least {} for any ring), offset {:.4} from the hull\n\
                 largest surface gap {:.4} < bound {:.4} (φ_cov − margin); margin to φ_cov {:.4}\n",
                cage.centres.len(),
                cage.r,
                cage.lower_bound,
                cage.offset,
                cage.max_gap(),
                cage.gap_bound,
                cage.phi_cov - cage.max_gap()
            );
            Some(cage)
        }
        _ => None,
    };
    if let Some(path) = &a.svg {
        let s = crate::render::caging::coverage_svg(&part, pose, &cov, cage.as_ref());
        std::fs::write(path, s)
            .map_err(|e| CliError::Input(format!("--svg {}: {e}", path.display())))?;
        let _ = writeln!(text, "wrote {}", path.display());
    }
    Ok(Outcome::ok(doc, text))
}

fn coverage_json(part: &Polygon, cov: &Coverage) -> Value {
    let n = part.len();
    let min_width = if part.is_convex() {
        ConvexPolygon::from_polygon(part.clone())
            .map(|c| json!(c.min_width().0))
            .unwrap_or(Value::Null)
    } else {
        Value::Null
    };
    let states: Vec<Value> = cov
        .path
        .iter()
        .map(|s| {
            json!({"state": s.state.label(), "a": xy(&s.a), "b": xy(&s.b), "distance": s.distance})
        })
        .collect();
    json!({
        "coverage_diameter": cov.phi_cov,
        "witness": [xy(&cov.witness[0]), xy(&cov.witness[1])],
        "witness_state": cov.witness_state.label(),
        "vertices": part.vertices().iter().map(xy).collect::<Vec<_>>(),
        "convex": part.is_convex(),
        "min_width": min_width,
        "hull_min_width": part.convex_hull().min_width().0,
        "formulation": cov.formulation,
        "graph": {
            "nodes": node_count(n),
            "edges": edge_count(n, cov.formulation),
            "paper_edges": edge_count(n, Formulation::Paper),
            "searched_states": 2 * n * n,
            "settled": cov.settled,
        },
        "states": states,
    })
}

fn coverage_text(part: &Polygon, cov: &Coverage) -> String {
    let [a, b] = cov.witness;
    let n = part.len();
    let mut t = format!(
        "coverage diameter φ_cov = {:.6}\nwitness {} : ({:.4}, {:.4}) – ({:.4}, {:.4})\n",
        cov.phi_cov,
        cov.witness_state.label(),
        a.x,
        a.y,
        b.x,
        b.y
    );
    if part.is_convex() {
        let _ = writeln!(t, "convex part: φ_cov is its minimum width");
    } else {
        let _ = writeln!(
            t,
            "non-convex part; its hull's minimum width is {:.6}",
            part.convex_hull().min_width().0
        );
    }
    let _ = writeln!(
        t,
        "boundary coverage: {} states, from {} to {}; graph G: {} nodes, {} edges ({:?}), {} states settled",
        cov.path.len(),
        cov.path[0].state.label(),
        cov.path.last().map(|s| s.state.label()).unwrap_or_default(),
        node_count(n),
        edge_count(n, cov.formulation),
        cov.formulation,
        cov.settled
    );
    t
}

fn cage_json(cage: &caging::Cage, pose: Pose) -> Value {
    json!({
        "pose": {"x": pose.x, "y": pose.y, "theta": pose.theta},
        "r": cage.r,
        "margin": cage.margin,
        "gap_bound": cage.gap_bound,
        "robots": cage.centres.len(),
        "lower_bound": cage.lower_bound,
        "offset": cage.offset,
        "centres": cage.centres.iter().map(xy).collect::<Vec<_>>(),
        "gaps": cage.gaps,
        "max_gap": cage.max_gap(),
        "margin_to_phi": cage.phi_cov - cage.max_gap(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(polygon: &str, cage: Option<(f64, f64)>) -> CoverageArgs {
        CoverageArgs {
            part: PartArgs {
                polygon: Some(polygon.into()),
                part: None,
            },
            cage: cage.map(|c| c.0),
            margin: cage.map(|c| c.1),
            pose: None,
            clearance: None,
            svg: None,
            graph: GraphArg::Complete,
        }
    }

    #[test]
    fn json_has_the_contracted_keys() {
        let out = run(
            &args("0,0 60,0 60,30 0,30", Some((5.0, 3.0))),
            &Globals::default(),
        )
        .unwrap();
        let j = &out.json;
        assert_eq!(j["coverage_diameter"], 30.0);
        assert_eq!(j["min_width"], 30.0);
        let w = j["witness"].as_array().unwrap();
        let (a, b) = (&w[0], &w[1]);
        let d = ((a[0].as_f64().unwrap() - b[0].as_f64().unwrap()).powi(2)
            + (a[1].as_f64().unwrap() - b[1].as_f64().unwrap()).powi(2))
        .sqrt();
        assert!((d - 30.0).abs() < 1e-12);
        assert_eq!(j["vertices"].as_array().unwrap().len(), 4);
        assert_eq!(j["graph"]["nodes"], 44);
        assert_eq!(j["graph"]["paper_edges"], 96);
        assert!(j["states"].as_array().unwrap().len() >= 2);
        assert!(j["cage"]["max_gap"].as_f64().unwrap() < 27.0);
    }

    #[test]
    fn bad_cage_input_is_an_input_error() {
        let e = run(
            &args("0,0 60,0 60,30 0,30", Some((5.0, 40.0))),
            &Globals::default(),
        )
        .unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("no cage possible"));
        let e = run(
            &args("0,0 60,0 60,30 0,30", Some((-1.0, 1.0))),
            &Globals::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("radius"));
        let e = run(&args("0,0 1,0 1,0", None), &Globals::default()).unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }
}

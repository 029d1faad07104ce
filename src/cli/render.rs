//! `tabletop render`.

use super::{CliError, Globals, Outcome};
use crate::render::world::{catalogue, draw_world, PlacedPart};
use crate::render::Style;
use crate::scenario::{self, RunOptions};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;

/// Draw an SVG picture of a world, a scenario or a log.
///
/// - a world file: its fences, belts, table, sensors and pushers, and its parts catalogue laid
///   out in a row;
/// - a scenario file: the world with every part at its starting pose (random placements drawn
///   with the scenario's seed, as `run` would); with `--run`, the scenario is simulated and the
///   final poses are drawn solid over the dashed starting poses, with each part's path;
/// - an MCAP log: the final poses recorded in it, over the world of the scenario it names
///   (`--scenario`).
///
/// With `--run --snapshots N`, a scenario that forms a cage is drawn as N moments of its
/// transport: the part and its robots with their gaps, along the path.
///
/// The picture has a scale bar in world units. Example:
/// `tabletop render scenarios/corner_drop.toml --run --out corner.svg`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// A world file, a scenario file, or an MCAP log.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Where to write the SVG (default: FILE with .svg).
    #[arg(long, value_name = "SVG")]
    pub out: Option<PathBuf>,
    /// For a scenario: simulate it and draw where the parts end.
    #[arg(long)]
    pub run: bool,
    /// With --run, for a scenario that forms a cage: draw the part and its robots at N moments
    /// evenly spaced over the run instead (the first cage's record).
    #[arg(long, value_name = "N", requires = "run")]
    pub snapshots: Option<usize>,
}

pub fn run(a: &RenderArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| a.file.with_extension("svg"));
    let ext = a.file.extension().and_then(|e| e.to_str()).unwrap_or("");
    let svg = match ext {
        "toml" => render_toml(a)?,
        "mcap" => {
            return Err(CliError::Input(format!(
                "{}: to draw a log, render its scenario with --run (logs are drawn by Foxglove: File > Open local file)",
                a.file.display()
            )))
        }
        _ => {
            return Err(CliError::Input(format!(
                "{}: expected a .toml world or scenario file",
                a.file.display()
            )))
        }
    };
    std::fs::write(&out, svg)
        .map_err(|e| CliError::Input(format!("--out {}: cannot write: {e}", out.display())))?;
    Ok(Outcome::ok(
        json!({"svg": out.display().to_string()}),
        format!("wrote {}", out.display()),
    ))
}

fn render_toml(a: &RenderArgs) -> Result<String, CliError> {
    if a.snapshots == Some(0) {
        return Err(CliError::Input("--snapshots: give at least 1".into()));
    }
    let src = scenario::Source::read(&a.file).map_err(|e| CliError::Input(e.to_string()))?;
    let is_scenario = toml::from_str::<toml::Table>(&src.text)
        .map(|t| t.contains_key("scenario"))
        .unwrap_or(false);
    if !is_scenario {
        if a.run {
            return Err(CliError::Input("--run needs a scenario file".into()));
        }
        let w = scenario::world_from_source(&src).map_err(|e| CliError::Input(e.to_string()))?;
        let parts = if w.fences.is_empty() && w.pushers.is_empty() {
            catalogue(&w)
        } else {
            Vec::new()
        };
        return Ok(draw_world(
            &w,
            &parts,
            &[],
            &format!("world `{}`", w.name),
            None,
        ));
    }
    let sc = scenario::scenario_from_source(&src).map_err(|e| CliError::Input(e.to_string()))?;
    let sim = scenario::build_world(&sc).map_err(|e| CliError::Input(e.to_string()))?;
    let start: Vec<PlacedPart> = (0..sim.parts.len())
        .map(|i| PlacedPart {
            label: if a.run {
                String::new()
            } else {
                sim.parts[i].name.clone()
            },
            polygon: sim.part_world_polygon(i),
            style: if a.run {
                Style::stroke("#1d4a9a", 1.0).dashed()
            } else {
                Style::filled("#3a73d9", 0.35, "#1d4a9a")
            },
            label_at: None,
        })
        .collect();
    if !a.run {
        return Ok(draw_world(
            &sc.world,
            &start,
            &[],
            &format!("scenario `{}`: start", sc.name),
            None,
        ));
    }
    let dir = std::env::temp_dir().join(format!("tabletop-render-{}", std::process::id()));
    let report = scenario::run_scenario(
        &sc,
        &RunOptions {
            log_dir: dir.clone(),
        },
        None,
    )
    .map_err(|e| CliError::Internal(e.to_string()))?;
    let _ = std::fs::remove_dir_all(&dir);
    if let Some(n) = a.snapshots {
        let Some(trace) = report.cages.first() else {
            return Err(CliError::Input(format!(
                "--snapshots: scenario `{}` forms no cage",
                sc.name
            )));
        };
        return Ok(crate::render::caging::cage_snapshots_svg(trace, n));
    }
    let paths: Vec<Vec<crate::geometry::Point>> =
        report.trajectories.iter().map(|(_, p)| p.clone()).collect();
    let mut parts = start;
    for (name, pose) in &report.final_poses {
        let i = sim.part_index(name).expect("same world");
        parts.push(PlacedPart {
            label: name.clone(),
            polygon: sim.parts[i].polygon.transformed(pose),
            style: Style::filled("#3a73d9", 0.45, "#1d4a9a"),
            label_at: None,
        });
    }
    let paths = paths
        .into_iter()
        .map(|p| (p, Style::stroke("#888888", 1.0).dashed()))
        .collect::<Vec<_>>();
    let verdict = if report.passed { "passed" } else { "FAILED" };
    Ok(draw_world(
        &sc.world,
        &parts,
        &paths,
        &format!("scenario `{}`: start (dashed) and end, {verdict}", sc.name),
        None,
    ))
}

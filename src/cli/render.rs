//! `tabletop render`.

use super::{CliError, Globals, Outcome};
use crate::geometry::Point;
use crate::render::log::{draw_log_scene, LogScene, LogView};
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
/// - an MCAP log (`.mcap`): the scene the run drew on `/scene` as it stood at the end (or at
///   `--at SECONDS`): fences, sensors, parts at their last `/tf` poses (dashed where they
///   started, with the path of their centroid), and what sensing actions drew, such as cone rays,
///   locus curves and candidate poses. `--focus` crops to a rectangle, `--hide` leaves out
///   entities by id prefix (e.g. `--hide cones/cam_east+cam_noisy`).
///
/// With `--run --snapshots N`, a scenario that forms a cage is drawn as N moments of its
/// transport: the part and its robots with their gaps, along the path.
///
/// The picture has a scale bar in world units. Examples:
/// `tabletop render scenarios/corner_drop.toml --run --out corner.svg`,
/// `tabletop render logs/corner_cones.mcap --focus 0,0,120,120 --out cones.svg`.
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
    /// For a log: draw the scene as it stood at this simulation time (seconds).
    #[arg(long, value_name = "SECONDS")]
    pub at: Option<f64>,
    /// For a log: draw only the world rectangle X0,Y0,X1,Y1.
    #[arg(long, value_name = "X0,Y0,X1,Y1", allow_hyphen_values = true)]
    pub focus: Option<String>,
    /// For a log: leave out the scene entities whose id starts with PREFIX (repeatable).
    #[arg(long, value_name = "PREFIX")]
    pub hide: Vec<String>,
    /// For a log: the picture's caption.
    #[arg(long, value_name = "TEXT")]
    pub title: Option<String>,
}

pub fn run(a: &RenderArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| a.file.with_extension("svg"));
    let ext = a.file.extension().and_then(|e| e.to_str()).unwrap_or("");
    if ext != "mcap"
        && (a.at.is_some() || a.focus.is_some() || !a.hide.is_empty() || a.title.is_some())
    {
        return Err(CliError::Input(
            "--at, --focus, --hide and --title apply to a log (.mcap)".into(),
        ));
    }
    let svg = match ext {
        "toml" => render_toml(a)?,
        "mcap" => render_log(a)?,
        _ => {
            return Err(CliError::Input(format!(
                "{}: expected a .toml world or scenario file, or an .mcap log",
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

/// `--focus X0,Y0,X1,Y1` as a rectangle with `x0 < x1`, `y0 < y1`.
fn parse_focus(s: &str) -> Result<(Point, Point), CliError> {
    let bad = |why: &str| CliError::Input(format!("--focus `{s}`: {why}"));
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad("expected four numbers X0,Y0,X1,Y1"))?;
    let [x0, y0, x1, y1] = v[..] else {
        return Err(bad("expected four numbers X0,Y0,X1,Y1"));
    };
    if !v.iter().all(|x| x.is_finite()) {
        return Err(bad("the numbers must be finite"));
    }
    if !(x0 < x1 && y0 < y1) {
        return Err(bad("need X0 < X1 and Y0 < Y1"));
    }
    Ok((Point::new(x0, y0), Point::new(x1, y1)))
}

fn render_log(a: &RenderArgs) -> Result<String, CliError> {
    if a.run {
        return Err(CliError::Input("--run needs a scenario file".into()));
    }
    let focus = a.focus.as_deref().map(parse_focus).transpose()?;
    if let Some(t) = a.at {
        if !(t.is_finite() && t >= 0.0) {
            return Err(CliError::Input(format!(
                "--at {t}: expected a time in seconds ≥ 0"
            )));
        }
    }
    let messages =
        crate::log::read_messages(&a.file).map_err(|e| CliError::Input(e.to_string()))?;
    let scene = LogScene::replay(&messages, a.at);
    if scene.entities.is_empty() {
        return Err(CliError::Input(format!(
            "{}: the log draws nothing on /scene{}",
            a.file.display(),
            a.at.map_or(String::new(), |t| format!(" up to --at {t}"))
        )));
    }
    let name = a
        .file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let title = a.title.clone().unwrap_or_else(|| {
        format!(
            "log `{name}` at t = {:.3} s: parts at their last logged poses (dashed: start, path)",
            scene.end
        )
    });
    Ok(draw_log_scene(
        &scene,
        &LogView {
            at: a.at,
            focus,
            hide: a.hide.clone(),
            title: Some(title),
        },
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

//! `tabletop run`.

use super::{CliError, Globals, Outcome};
use crate::scenario::{self, RunError, RunOptions};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// Run scenario files headless: one MCAP log each (`logs/<scenario>.mcap`), then check their
/// expectations. A folder runs every `*.toml` in it, in name order.
///
/// Exit code 0 when every expectation of every scenario held, 1 when one failed or a run
/// faulted (its log is still complete), 2 when a file is malformed (no log is written for it).
///
/// Example: `tabletop run scenarios/` then open `logs/corner_drop.mcap` in Foxglove.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario files or folders of them.
    #[arg(required = true, value_name = "SCENARIO")]
    pub scenarios: Vec<PathBuf>,
    /// Where the logs go.
    #[arg(long, default_value = "logs", value_name = "DIR")]
    pub log_dir: PathBuf,
}

/// Set by the SIGINT handler: runs stop at the next step and finish their logs.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Expands folders into their `*.toml` files, sorted.
pub fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CliError> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| CliError::Input(format!("{}: cannot read folder: {e}", p.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().and_then(|e| e.to_str()) == Some("toml"))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(CliError::Input(format!(
                    "{}: no .toml files in this folder",
                    p.display()
                )));
            }
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

pub fn run(a: &RunArgs, g: &Globals) -> Result<Outcome, CliError> {
    let files = expand(&a.scenarios)?;
    // Validate everything before running anything: bad input writes no log.
    let mut scenarios = Vec::new();
    for f in &files {
        let sc = scenario::load_scenario(f).map_err(|e| CliError::Input(e.to_string()))?;
        scenario::build_world(&sc).map_err(|e| CliError::Input(e.to_string()))?;
        scenarios.push(sc);
    }
    let mut names = std::collections::BTreeMap::new();
    for sc in &scenarios {
        if let Some(other) = names.insert(sc.name.clone(), sc.path.clone()) {
            return Err(CliError::Input(format!(
                "{} and {} both have the name `{}`: their logs would collide",
                other.display(),
                sc.path.display(),
                sc.name
            )));
        }
    }
    // An unusable log folder is a bad flag, found before any run starts.
    std::fs::create_dir_all(&a.log_dir).map_err(|e| {
        CliError::Input(format!(
            "--log-dir {}: cannot create the folder: {e}",
            a.log_dir.display()
        ))
    })?;
    let opts = RunOptions {
        log_dir: a.log_dir.clone(),
    };
    let mut reports = Vec::new();
    let mut text = String::new();
    let mut interrupted = false;
    for sc in &scenarios {
        if !g.quiet && !g.json {
            eprintln!("running {} ...", sc.name);
        }
        let r = scenario::run_scenario(sc, &opts, Some(&INTERRUPTED)).map_err(|e| match e {
            RunError::Input { .. } => CliError::Input(e.to_string()),
            RunError::Log(e) => CliError::Internal(e.to_string()),
        })?;
        text.push_str(&format!(
            "{} {}  ({:.2} s simulated, {} steps) -> {}\n",
            if r.passed { "PASS" } else { "FAIL" },
            r.name,
            r.sim_time,
            r.steps,
            r.log.display()
        ));
        for e in &r.expectations {
            text.push_str(&format!(
                "  [{}] {}\n        {}\n",
                if e.passed { "ok" } else { "FAILED" },
                e.what,
                e.detail
            ));
        }
        interrupted |= r.interrupted;
        reports.push(r);
        if interrupted {
            break;
        }
    }
    let passed = reports.iter().all(|r| r.passed);
    let json = json!({
        "scenarios": reports.iter().map(|r| json!({
            "name": r.name,
            "passed": r.passed,
            "log": r.log.display().to_string(),
            "fault": r.fault,
            "sim_time": r.sim_time,
            "steps": r.steps,
            "final_poses": r.final_poses.iter().map(|(n, p)| json!({"part": n, "x": p.x, "y": p.y, "theta": p.theta})).collect::<Vec<_>>(),
            "expectations": r.expectations.iter().map(|e| json!({"what": e.what, "passed": e.passed, "detail": e.detail})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "passed": passed,
    });
    let n_pass = reports.iter().filter(|r| r.passed).count();
    text.push_str(&format!(
        "{} of {} scenarios passed\n",
        n_pass,
        reports.len()
    ));
    Ok(Outcome {
        json,
        text,
        code: if interrupted {
            130
        } else if passed {
            0
        } else {
            1
        },
    })
}

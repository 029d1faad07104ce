//! `tabletop run`.

use super::args::JobsArgs;
use super::{CliError, Globals, Outcome};
use crate::experiments::parallel::Shard;
use crate::scenario::{self, RunError, RunOptions, RunReport};
use clap::Args;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

/// Run scenario files headless: one MCAP log each (`logs/<scenario>.mcap`), then check their
/// expectations. A folder runs every `*.toml` in it, in name order. Scenarios run in parallel
/// (`--jobs`) and are reported in file order; `--shard K/N` runs every N-th file from the K-th,
/// and `tabletop merge` joins the shards' `--json` outputs into the document of one whole run.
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
    #[command(flatten)]
    pub jobs: JobsArgs,
    /// Run only shard K of N (1-based): files K, K+N, K+2N, ... of the sorted list.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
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
    // Validate everything before running anything: bad input writes no log. Every shard checks
    // every file, so all shards agree on what the batch is.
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
    let shard = a.shard.unwrap_or_else(Shard::whole);
    let mine = shard.slice(scenarios.len());
    // Scenarios run in parallel; reports come back in file order. Each thread takes the next
    // file from one queue, so scenarios start in file order and the progress lines read as a
    // serial run's, whatever the thread count. One that has not started when SIGINT arrives
    // does not start.
    type Slot = Option<Result<RunReport, CliError>>;
    let slots: Vec<std::sync::Mutex<Slot>> = mine.iter().map(|_| Default::default()).collect();
    let queue = std::sync::Mutex::new(0usize);
    let take = || -> Option<usize> {
        let mut next = queue.lock().unwrap_or_else(|e| e.into_inner());
        if *next >= mine.len() || INTERRUPTED.load(Ordering::SeqCst) {
            return None;
        }
        let k = *next;
        *next += 1;
        if !g.quiet && !g.json {
            eprintln!("running {} ...", scenarios[mine[k]].name);
        }
        Some(k)
    };
    let pool = a.jobs.pool()?;
    pool.scope(|s| {
        for _ in 0..pool.current_num_threads().min(mine.len()) {
            s.spawn(|_| {
                while let Some(k) = take() {
                    let r = scenario::run_scenario(&scenarios[mine[k]], &opts, Some(&INTERRUPTED))
                        .map_err(|e| match e {
                            RunError::Input { .. } => CliError::Input(e.to_string()),
                            RunError::Log(e) => CliError::Internal(e.to_string()),
                        });
                    *slots[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
                }
            });
        }
    });
    let runs: Vec<Slot> = slots
        .into_iter()
        .map(|m| m.into_inner().unwrap_or_else(|e| e.into_inner()))
        .collect();
    let (mut reports, mut ran) = (Vec::new(), Vec::new());
    let mut interrupted = false;
    for (r, &i) in runs.into_iter().zip(&mine) {
        match r {
            Some(r) => {
                let r = r?;
                interrupted |= r.interrupted;
                reports.push(r);
                ran.push(i);
            }
            None => interrupted = true,
        }
    }
    let mut out = outcome(reports.iter().map(report_json).collect(), interrupted);
    if let Some(shard) = a.shard {
        out.json["shard"] = json!({
            "index": shard.index,
            "count": shard.count,
            "version": env!("CARGO_PKG_VERSION"),
            "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
            "ran": ran,
            "interrupted": interrupted,
        });
        out.text.push_str(&format!(
            "shard {shard}: {} of {} scenario files; `tabletop merge` joins the --json outputs of all {} shards\n",
            reports.len(),
            files.len(),
            shard.count
        ));
    }
    Ok(out)
}

/// One scenario's entry in the `run` document.
fn report_json(r: &RunReport) -> Value {
    json!({
        "name": r.name,
        "passed": r.passed,
        "log": r.log.display().to_string(),
        "fault": r.fault,
        "sim_time": r.sim_time,
        "steps": r.steps,
        "final_poses": r.final_poses.iter().map(|(n, p)| json!({"part": n, "x": p.x, "y": p.y, "theta": p.theta})).collect::<Vec<_>>(),
        "expectations": r.expectations.iter().map(|e| json!({"what": e.what, "passed": e.passed, "detail": e.detail})).collect::<Vec<_>>(),
    })
}

/// The `run` outcome from the scenarios' entries, in file order: the JSON document, the text
/// for people and the exit code. `tabletop merge` builds a joined run's outcome with it too.
pub fn outcome(scenarios: Vec<Value>, interrupted: bool) -> Outcome {
    let mut text = String::new();
    for s in &scenarios {
        let passed = s["passed"].as_bool() == Some(true);
        text.push_str(&format!(
            "{} {}  ({:.2} s simulated, {} steps) -> {}\n",
            if passed { "PASS" } else { "FAIL" },
            s["name"].as_str().unwrap_or_default(),
            s["sim_time"].as_f64().unwrap_or(f64::NAN),
            s["steps"],
            s["log"].as_str().unwrap_or_default(),
        ));
        for e in s["expectations"].as_array().into_iter().flatten() {
            text.push_str(&format!(
                "  [{}] {}\n        {}\n",
                if e["passed"].as_bool() == Some(true) {
                    "ok"
                } else {
                    "FAILED"
                },
                e["what"].as_str().unwrap_or_default(),
                e["detail"].as_str().unwrap_or_default(),
            ));
        }
    }
    let n_pass = scenarios
        .iter()
        .filter(|s| s["passed"].as_bool() == Some(true))
        .count();
    let passed = n_pass == scenarios.len();
    text.push_str(&format!(
        "{} of {} scenarios passed\n",
        n_pass,
        scenarios.len()
    ));
    Outcome {
        json: json!({"scenarios": scenarios, "passed": passed}),
        text,
        code: if interrupted {
            130
        } else if passed {
            0
        } else {
            1
        },
    }
}

//! `tabletop merge`: join the `--json` outputs of the shards of one experiment or one run.

use super::{experiment, run, CliError, Globals, Outcome};
use crate::experiments::{self, parallel, parallel::Shard};
use clap::Args;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Join the `--json` outputs of all N shards of one `experiment ... --shard K/N` or one
/// `run ... --shard K/N` into the output one unsharded command gives: the same JSON document,
/// the same table or report, the same exit code.
///
/// The shards must agree (the same experiment and parameters, or the same scenario files, and
/// the same N) and be complete: every shard from 1 to N exactly once, none interrupted. An
/// experiment's rows are computed again from the recorded trial outcomes by the experiment's
/// own aggregation, which reads the same input files (run merge in the same checkout).
///
/// Example: `tabletop merge shard-*.json --json > sweep.json`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' `--json` outputs, in any order.
    #[arg(required = true, value_name = "SHARD.json")]
    pub files: Vec<PathBuf>,
}

/// One shard's output, read and checked for the keys every shard has.
struct Piece {
    file: String,
    doc: Value,
    shard: Shard,
    kind: Kind,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Experiment,
    Run,
}

impl Kind {
    fn what(self) -> &'static str {
        match self {
            Kind::Experiment => "an experiment's shard",
            Kind::Run => "a run's shard",
        }
    }
}

fn read_piece(path: &Path) -> Result<Piece, CliError> {
    let file = path.display().to_string();
    let bad = |m: String| CliError::Input(format!("{file}: {m}"));
    let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let doc: Value = serde_json::from_slice(&bytes)
        .map_err(|e| bad(format!("not a JSON document (line {}): {e}", e.line())))?;
    let sh = &doc["shard"];
    if !sh.is_object() {
        return Err(bad(
            "no `shard` key: not the --json output of a command run with --shard K/N".into(),
        ));
    }
    let num = |k: &str| {
        sh[k]
            .as_u64()
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| bad(format!("`shard.{k}` must be a whole number")))
    };
    let (k, n) = (num("index")?, num("count")?);
    let shard = Shard::new(k, n).ok_or_else(|| bad(format!("shard {k}/{n}: K must be 1..=N")))?;
    if sh["version"] != env!("CARGO_PKG_VERSION") {
        return Err(bad(format!(
            "made by tabletop {}, this is {}",
            sh["version"],
            env!("CARGO_PKG_VERSION")
        )));
    }
    let kind = if doc["scenarios"].is_array() {
        Kind::Run
    } else if doc["name"].is_string() && doc["rows"].is_array() {
        Kind::Experiment
    } else {
        return Err(bad(
            "neither an experiment's output (`name`, `rows`) nor a run's (`scenarios`)".into(),
        ));
    };
    Ok(Piece {
        file,
        doc,
        shard,
        kind,
    })
}

/// Checks that the pieces belong together and cover shards 1..=N once each; returns them in
/// shard order.
fn check_set(mut pieces: Vec<Piece>) -> Result<Vec<Piece>, CliError> {
    let first = &pieces[0];
    let same = |p: &Piece, key: &str, what: &str| -> Result<(), CliError> {
        let (a, b) = (pointer(&first.doc, key), pointer(&p.doc, key));
        if a != b {
            return Err(CliError::Input(format!(
                "{}: {what} {}, but {} has {}",
                p.file,
                short(b),
                first.file,
                short(a)
            )));
        }
        Ok(())
    };
    for p in &pieces[1..] {
        if p.kind != first.kind {
            return Err(CliError::Input(format!(
                "{}: {}, but {} is {}",
                p.file,
                p.kind.what(),
                first.file,
                first.kind.what()
            )));
        }
        match p.kind {
            Kind::Experiment => {
                same(p, "/name", "experiment")?;
                for key in ["seed", "trials", "site_ratio", "parts", "exact_budget"] {
                    let flag = format!("--{}", key.replace('_', "-"));
                    same(p, &format!("/shard/params/{key}"), &flag)?;
                }
                same(p, "/shard/trials", "total trials")?;
            }
            Kind::Run => same(p, "/shard/files", "scenario files")?,
        }
        if p.shard.count != first.shard.count {
            return Err(CliError::Input(format!(
                "{}: shard {}, but {} is shard {}: every shard must split the work the same N ways",
                p.file, p.shard, first.file, first.shard
            )));
        }
    }
    pieces.sort_by_key(|p| p.shard.index);
    for w in pieces.windows(2) {
        if w[0].shard == w[1].shard {
            return Err(CliError::Input(format!(
                "{}: shard {} again ({} is shard {} too)",
                w[1].file, w[1].shard, w[0].file, w[0].shard
            )));
        }
    }
    let n = pieces[0].shard.count;
    if let Some(k) = (1..=n).find(|&k| pieces.iter().all(|p| p.shard.index != k)) {
        let given: Vec<String> = pieces
            .iter()
            .map(|p| format!("{} ({})", p.file, p.shard))
            .collect();
        return Err(CliError::Input(format!(
            "shard {k}/{n} is missing: given {}",
            given.join(", ")
        )));
    }
    Ok(pieces)
}

fn pointer<'a>(doc: &'a Value, key: &str) -> &'a Value {
    doc.pointer(key).unwrap_or(&Value::Null)
}

/// A value for a message: short JSON.
fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 80 {
        format!("{}…", s.chars().take(80).collect::<String>())
    } else {
        s
    }
}

/// The indices a piece lists under `shard.<key>`, checked to be exactly its shard's slice of
/// `total`.
fn slice_of(
    p: &Piece,
    items: &[Value],
    index_key: Option<&str>,
    total: usize,
) -> Result<(), CliError> {
    let got: Option<Vec<usize>> = items
        .iter()
        .map(|v| {
            let v = match index_key {
                Some(k) => &v[k],
                None => v,
            };
            v.as_u64().and_then(|n| usize::try_from(n).ok())
        })
        .collect();
    let want = p.shard.slice(total);
    match got {
        Some(g) if g == want => Ok(()),
        Some(g) => Err(CliError::Input(format!(
            "{}: holds {} of the {} items of shard {} of {total}: incomplete (interrupted?) or edited",
            p.file,
            g.len(),
            want.len(),
            p.shard
        ))),
        None => Err(CliError::Input(format!(
            "{}: an entry without a whole-number index",
            p.file
        ))),
    }
}

fn merge_experiment(pieces: &[Piece]) -> Result<Outcome, CliError> {
    let first = &pieces[0];
    let name = first.doc["name"].as_str().unwrap_or_default();
    let spec = experiments::find(name)
        .ok_or_else(|| CliError::Input(format!("{}: unknown experiment `{name}`", first.file)))?;
    let params = experiment::params_from_json(&first.doc["shard"]["params"])
        .map_err(|m| CliError::Input(format!("{}: {m}", first.file)))?;
    let total = first.doc["shard"]["trials"]
        .as_u64()
        .and_then(|n| usize::try_from(n).ok())
        .ok_or_else(|| {
            CliError::Input(format!(
                "{}: `shard.trials` must be a whole number",
                first.file
            ))
        })?;
    let mut records: Vec<Option<(Value, String)>> = vec![None; total];
    for p in pieces {
        let recs = p.doc["shard"]["records"].as_array().ok_or_else(|| {
            CliError::Input(format!("{}: `shard.records` must be a list", p.file))
        })?;
        slice_of(p, recs, Some("trial"), total)?;
        for r in recs {
            let i = r["trial"].as_u64().unwrap_or_default() as usize;
            records[i] = Some((r["outcome"].clone(), p.file.clone()));
        }
    }
    let records: Vec<(Value, String)> = records
        .into_iter()
        .collect::<Option<_>>()
        .ok_or_else(|| CliError::Internal("a trial without a record".into()))?;
    let res = parallel::run_replay(&spec, &params, records).map_err(experiment::cli_error)?;
    Ok(experiment::outcome(spec.name, &res))
}

fn merge_run(pieces: &[Piece]) -> Result<Outcome, CliError> {
    let total = pieces[0].doc["shard"]["files"]
        .as_array()
        .map(Vec::len)
        .ok_or_else(|| {
            CliError::Input(format!("{}: `shard.files` must be a list", pieces[0].file))
        })?;
    let mut scenarios: Vec<Option<Value>> = vec![None; total];
    for p in pieces {
        let sh = &p.doc["shard"];
        if sh["interrupted"] != false {
            return Err(CliError::Input(format!(
                "{}: shard {} was interrupted: run it again",
                p.file, p.shard
            )));
        }
        let ran = sh["ran"].as_array().cloned().unwrap_or_default();
        slice_of(p, &ran, None, total)?;
        let sc = p.doc["scenarios"].as_array().cloned().unwrap_or_default();
        if sc.len() != ran.len() {
            return Err(CliError::Input(format!(
                "{}: {} scenario reports for {} files run",
                p.file,
                sc.len(),
                ran.len()
            )));
        }
        for (i, s) in ran.iter().zip(sc) {
            scenarios[i.as_u64().unwrap_or_default() as usize] = Some(s);
        }
    }
    let scenarios: Vec<Value> = scenarios
        .into_iter()
        .collect::<Option<_>>()
        .ok_or_else(|| CliError::Internal("a scenario file without a report".into()))?;
    Ok(run::outcome(scenarios, false))
}

pub fn run(a: &MergeArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let pieces = a
        .files
        .iter()
        .map(|f| read_piece(f))
        .collect::<Result<Vec<_>, _>>()?;
    let pieces = check_set(pieces)?;
    match pieces[0].kind {
        Kind::Experiment => merge_experiment(&pieces),
        Kind::Run => merge_run(&pieces),
    }
}

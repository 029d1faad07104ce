//! `tabletop experiment NAME`.

use super::args::JobsArgs;
use super::{CliError, Globals, Outcome};
use crate::experiments::parallel::{self, Shard};
use crate::experiments::{self, ExperimentError, ExperimentParams, ExperimentResult};
use clap::Args;
use serde_json::{json, Value};

/// Reproduce a paper's table or run a sweep. `tabletop experiment list` names them all.
///
/// Sweeps run their trials in parallel (`--jobs`) with the same rows as one thread gives.
/// `--shard K/N --json` runs every N-th trial from the K-th and records their outcomes;
/// `tabletop merge` joins the N outputs into the document one whole run prints.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// The experiment (`list` to see them all).
    pub name: String,
    /// Number of trials (tests); each experiment documents its default.
    #[arg(long)]
    pub trials: Option<usize>,
    /// Seed of the portable random generator.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Ratio of the outer site region to the polygon's bounding square or circle (2, 5 or 10 in
    /// the paper), for `inscription-two-cones`.
    #[arg(long)]
    pub site_ratio: Option<f64>,
    /// World file whose parts the experiment uses (default: worlds/parts.toml).
    #[arg(long, value_name = "FILE")]
    pub parts: Option<std::path::PathBuf>,
    /// Node cap of the exact minimum search in each scene of `sampling-sparse` and
    /// `sampling-dense` (default 300000; 0 skips the search).
    #[arg(long, value_name = "NODES")]
    pub exact_budget: Option<u64>,
    #[command(flatten)]
    pub jobs: JobsArgs,
    /// Run only shard K of N (1-based) of the trials: trials K−1, K−1+N, ... (with `--json`,
    /// their outcomes, for `tabletop merge`).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
}

pub fn run(a: &ExperimentArgs, _g: &Globals) -> Result<Outcome, CliError> {
    if a.name == "list" {
        if a.shard.is_some() {
            return Err(CliError::Input(
                "--shard: `list` names the experiments; shard one of them".into(),
            ));
        }
        let reg = experiments::registry();
        let names: Vec<Value> = reg
            .iter()
            .map(|e| json!({"name": e.name, "about": e.about}))
            .collect();
        let text = reg
            .iter()
            .map(|e| format!("{:<28} {}", e.name, e.about))
            .collect::<Vec<_>>()
            .join("\n");
        return Ok(Outcome::ok(json!({"name": "list", "rows": names}), text));
    }
    let spec = experiments::find(&a.name).ok_or_else(|| {
        let names: Vec<&str> = experiments::registry().iter().map(|e| e.name).collect();
        CliError::Input(format!(
            "unknown experiment `{}` (known: {})",
            a.name,
            names.join(", ")
        ))
    })?;
    if let Some(r) = a.site_ratio {
        if !(r.is_finite() && r >= 1.0) {
            return Err(CliError::Input(format!(
                "--site-ratio {r}: must be a finite number ≥ 1"
            )));
        }
    }
    let params = ExperimentParams {
        trials: a.trials,
        seed: a.seed,
        site_ratio: a.site_ratio,
        parts_file: a.parts.clone(),
        exact_budget: a.exact_budget,
    };
    let pool = a.jobs.pool()?;
    let Some(shard) = a.shard else {
        let res = pool
            .install(|| parallel::run_full(&spec, &params))
            .map_err(cli_error)?;
        return Ok(outcome(spec.name, &res));
    };
    let rec = pool
        .install(|| parallel::run_shard(&spec, &params, shard))
        .map_err(cli_error)?;
    let text = format!(
        "{} shard {shard}: ran {} of {} trials; `tabletop merge` joins the --json outputs of all {} shards into the table\n",
        spec.name,
        rec.records.len(),
        rec.total,
        shard.count
    );
    let json = json!({
        "name": spec.name,
        "rows": [],
        "notes": [],
        "shard": {
            "index": shard.index,
            "count": shard.count,
            "version": env!("CARGO_PKG_VERSION"),
            "params": params_json(&params),
            "trials": rec.total,
            "records": rec.records.iter().map(|(i, v)| json!({"trial": i, "outcome": v})).collect::<Vec<_>>(),
        },
    });
    Ok(Outcome::ok(json, text))
}

/// An experiment's failure at the command line.
pub fn cli_error(e: ExperimentError) -> CliError {
    match e {
        ExperimentError::Input(m) => CliError::Input(m),
        ExperimentError::Internal(m) => CliError::Internal(m),
        ExperimentError::Sharded => CliError::Internal(e.to_string()),
    }
}

/// The outcome of a whole experiment (`tabletop merge` builds a joined one with it too).
pub fn outcome(name: &str, res: &ExperimentResult) -> Outcome {
    let text = format!(
        "{}\n{}{}",
        name,
        table(&res.rows),
        res.notes
            .iter()
            .map(|n| format!("\n{n}"))
            .collect::<String>()
    );
    Outcome::ok(
        json!({"name": name, "rows": res.rows, "notes": res.notes}),
        text,
    )
}

/// The parameters a shard records, so that `merge` can check the shards agree and run the
/// experiment's aggregation with them.
pub fn params_json(p: &ExperimentParams) -> Value {
    json!({
        "trials": p.trials,
        "seed": p.seed,
        "site_ratio": p.site_ratio,
        "parts": p.parts_file.as_ref().map(|f| f.display().to_string()),
        "exact_budget": p.exact_budget,
    })
}

/// The inverse of [`params_json`]; the error says which key is wrong.
pub fn params_from_json(v: &Value) -> Result<ExperimentParams, String> {
    let opt_u64 = |k: &str| -> Result<Option<u64>, String> {
        match &v[k] {
            Value::Null => Ok(None),
            x => x
                .as_u64()
                .map(Some)
                .ok_or_else(|| format!("`shard.params.{k}` must be a whole number or null")),
        }
    };
    let seed = opt_u64("seed")?.ok_or("`shard.params.seed` is missing")?;
    let trials = opt_u64("trials")?
        .map(|t| usize::try_from(t).map_err(|_| "`shard.params.trials` is too large".to_string()))
        .transpose()?;
    let site_ratio = match &v["site_ratio"] {
        Value::Null => None,
        x => Some(
            x.as_f64()
                .ok_or("`shard.params.site_ratio` must be a number or null")?,
        ),
    };
    let parts_file = match &v["parts"] {
        Value::Null => None,
        Value::String(s) => Some(std::path::PathBuf::from(s)),
        _ => return Err("`shard.params.parts` must be a path or null".into()),
    };
    Ok(ExperimentParams {
        trials,
        seed,
        site_ratio,
        parts_file,
        exact_budget: opt_u64("exact_budget")?,
    })
}

/// Formats JSON rows as an aligned text table (columns from the first row, in order).
pub fn table(rows: &[Value]) -> String {
    let Some(first) = rows.first().and_then(|r| r.as_object()) else {
        return "(no rows)\n".into();
    };
    let cols: Vec<&String> = first.keys().collect();
    let cell = |v: &Value| match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            Some(f) if n.is_f64() => format!("{f:.4}"),
            _ => n.to_string(),
        },
        other => other.to_string(),
    };
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            cols.iter()
                .map(|c| r.get(c.as_str()).map(cell).unwrap_or_default())
                .collect()
        })
        .collect();
    let widths: Vec<usize> = cols
        .iter()
        .enumerate()
        .map(|(i, c)| {
            body.iter()
                .map(|r| r[i].chars().count())
                .chain([c.chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    let line = |cells: Vec<String>| {
        cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    out.push_str(&line(cols.iter().map(|c| c.to_string()).collect()));
    out.push('\n');
    for r in body {
        out.push_str(&line(r));
        out.push('\n');
    }
    out
}

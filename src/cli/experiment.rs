//! `tabletop experiment NAME`.

use super::{CliError, Globals, Outcome};
use crate::experiments::{self, ExperimentError, ExperimentParams};
use clap::Args;
use serde_json::{json, Value};

/// Reproduce a paper's table or run a sweep. `tabletop experiment list` names them all.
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
}

pub fn run(a: &ExperimentArgs, _g: &Globals) -> Result<Outcome, CliError> {
    if a.name == "list" {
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
    };
    let res = (spec.run)(&params).map_err(|e| match e {
        ExperimentError::Input(m) => CliError::Input(m),
        ExperimentError::Internal(m) => CliError::Internal(m),
    })?;
    let text = format!(
        "{}\n{}{}",
        spec.name,
        table(&res.rows),
        res.notes
            .iter()
            .map(|n| format!("\n{n}"))
            .collect::<String>()
    );
    Ok(Outcome::ok(
        json!({"name": spec.name, "rows": res.rows, "notes": res.notes}),
        text,
    ))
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

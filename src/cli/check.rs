//! `tabletop check`.

use super::{CliError, Globals, Outcome};
use crate::scenario::{self, FileError, Source};
use clap::Args;
use serde_json::json;
use std::path::{Path, PathBuf};

/// Validate world and scenario files without running them. A file with a `[scenario]` table is a
/// scenario (its world is checked too, and its placements against the world); any other is a
/// world. Folders are checked file by file.
///
/// Each error names file, line, column and key, one per line:
/// `scenarios/x.toml:12:5: key `step[2].duration`: must be a finite number > 0, got -1`.
/// Exit code 0 when every file is valid, 2 otherwise.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// World or scenario files, or folders of them.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
}

/// Validates one file, whichever kind it is.
pub fn check_file(path: &Path) -> Result<Vec<String>, FileError> {
    let src = Source::read(path)?;
    // Decide the kind from the top-level table; a parse error is reported by the loader below.
    let is_scenario = toml::from_str::<toml::Table>(&src.text)
        .map(|t| t.contains_key("scenario"))
        .unwrap_or_else(|_| src.text.contains("[scenario]"));
    if is_scenario {
        let sc = scenario::scenario_from_source(&src)?;
        scenario::build_world(&sc).map_err(|e| match e {
            scenario::RunError::Input { line, message, .. } => FileError {
                path: path.to_path_buf(),
                line,
                column: 1,
                message,
            },
            other => src.file_error(other.to_string()),
        })?;
        Ok(sc.world.warnings.clone())
    } else {
        Ok(scenario::world_from_source(&src)?.warnings)
    }
}

pub fn run(a: &CheckArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let mut files = Vec::new();
    for p in &a.files {
        if p.is_dir() {
            files.extend(super::run::expand(std::slice::from_ref(p))?);
        } else {
            files.push(p.clone());
        }
    }
    let mut rows = Vec::new();
    let mut text = String::new();
    let mut all_ok = true;
    for f in &files {
        match check_file(f) {
            Ok(warnings) => {
                text.push_str(&format!("ok  {}\n", f.display()));
                for w in &warnings {
                    text.push_str(&format!("    warning: {w}\n"));
                }
                rows.push(json!({"path": f.display().to_string(), "ok": true, "errors": [], "warnings": warnings}));
            }
            Err(e) => {
                all_ok = false;
                text.push_str(&format!("{e}\n"));
                rows.push(json!({"path": f.display().to_string(), "ok": false,
                    "errors": [{"line": e.line, "column": e.column, "message": e.message}], "warnings": []}));
            }
        }
    }
    Ok(Outcome {
        json: json!({ "files": rows }),
        text,
        code: if all_ok { 0 } else { 2 },
    })
}

//! The integration tests: one binary, a module per concern.

mod bad_input;
mod cage;
mod cli;
mod determinism;
mod faults;
mod feeder;
mod flagship;
mod identify;
mod log;
mod props;
mod scenarios;
mod shard;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `tabletop` binary from the repository root.
pub fn tabletop(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tabletop"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the binary runs")
}

/// The one JSON document a `--json` command printed on stdout.
pub fn json_of(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON document ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// Asserts that a run of the binary exited with `code`, showing its stderr if not.
#[track_caller]
pub fn assert_exit(out: &Output, code: i32) {
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `tabletop inspect LOG --json`, which must succeed: its document and the topic names.
pub fn inspect_log(log: &Path) -> (serde_json::Value, Vec<String>) {
    let out = tabletop(&["inspect", log.to_str().unwrap(), "--json"]);
    assert_exit(&out, 0);
    let doc = json_of(&out);
    let topics = doc["topics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap().to_string())
        .collect();
    (doc, topics)
}

/// A fresh empty folder under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let d = root()
        .join("target")
        .join("it-scratch")
        .join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every `*.toml` in a folder, sorted.
pub fn tomls(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("toml"))
        .collect();
    v.sort();
    v
}

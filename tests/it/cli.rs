//! The command-line contract: exit codes, `--json` documents, complete logs on failure.

use super::{scratch, tabletop};
use serde_json::Value;

fn json_of(out: &std::process::Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON document ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

#[test]
fn a_failing_expectation_exits_1_and_leaves_a_complete_log() {
    let logs = scratch("failing");
    let out = tabletop(&[
        "run",
        "tests/fixtures/failing_expectation.toml",
        "--log-dir",
        logs.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc = json_of(&out);
    let sc = &doc["scenarios"][0];
    assert_eq!(sc["name"], "failing_expectation");
    assert_eq!(sc["passed"], false);
    assert_eq!(sc["expectations"][0]["passed"], false);
    assert!(sc["expectations"][0]["what"]
        .as_str()
        .unwrap()
        .contains("right_triangle"));
    let log = logs.join("failing_expectation.mcap");
    assert_eq!(sc["log"].as_str().unwrap(), log.to_str().unwrap());
    // Complete: summary and indexes present, the expectation recorded as failed.
    let summary = tabletop::log::summarize(&log).unwrap();
    assert_eq!(summary.expectations.len(), 1);
    assert!(!summary.expectations[0].passed);
    // No temporary file is left beside it.
    let names: Vec<String> = std::fs::read_dir(&logs)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["failing_expectation.mcap".to_string()]);
    // `inspect` reads it back with the expectation outcome.
    let out = tabletop(&["inspect", log.to_str().unwrap(), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc = json_of(&out);
    let topics: Vec<&str> = doc["topics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    for t in ["/scene", "/poses", "/tf", "/events", "/expectations"] {
        assert!(topics.contains(&t), "{t} missing from {topics:?}");
    }
}

#[test]
fn check_accepts_the_shipped_files_and_reports_json() {
    let out = tabletop(&["check", "worlds", "scenarios", "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let doc = json_of(&out);
    let files = doc["files"].as_array().unwrap();
    assert!(files.len() >= 6);
    assert!(files
        .iter()
        .all(|f| f["ok"] == true && f["errors"].as_array().unwrap().is_empty()));
}

#[test]
fn check_json_names_line_and_column_of_an_error() {
    let out = tabletop(&["check", "tests/bad/world_repeated_vertex.toml", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let doc = json_of(&out);
    let e = &doc["files"][0]["errors"][0];
    assert_eq!(e["line"], 5);
    assert!(e["column"].as_u64().unwrap() > 1);
    assert!(e["message"]
        .as_str()
        .unwrap()
        .contains("part[0].vertices[3]"));
}

#[test]
fn render_draws_a_scenario() {
    let dir = scratch("render");
    let svg = dir.join("corner.svg");
    let out = tabletop(&[
        "render",
        "scenarios/corner_drop.toml",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    // Two fences, one part, a scale bar.
    assert!(text.matches("<polygon").count() >= 3, "{text}");
    assert!(text.contains("bottom") && text.contains("left"));
}

fn spawn_long_run(logs: &std::path::Path) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_tabletop"))
        .args([
            "run",
            "tests/fixtures/long_wait.toml",
            "--quiet",
            "--log-dir",
        ])
        .arg(logs)
        .current_dir(super::root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

/// Waits until the run has started writing (its temporary file exists).
fn wait_for_temp(logs: &std::path::Path) {
    for _ in 0..200 {
        let any = std::fs::read_dir(logs).unwrap().any(|e| {
            e.unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".partial")
        });
        if any {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    panic!("the run never started its log");
}

#[test]
fn sigint_finishes_the_log_and_exits_130() {
    let logs = scratch("sigint");
    let mut child = spawn_long_run(&logs);
    wait_for_temp(&logs);
    std::thread::sleep(std::time::Duration::from_millis(200));
    let ok = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let log = logs.join("long_wait.mcap");
    let summary = tabletop::log::summarize(&log).unwrap();
    assert!(summary
        .expectations
        .iter()
        .any(|e| !e.passed && e.detail.contains("interrupted")));
    tabletop::log::decode_all(&log).unwrap();
}

#[test]
fn sigkill_leaves_no_file_at_the_final_path() {
    let logs = scratch("sigkill");
    let mut child = spawn_long_run(&logs);
    wait_for_temp(&logs);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(!logs.join("long_wait.mcap").exists());
}

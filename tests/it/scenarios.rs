//! The regression suite: every scenario under `scenarios/` runs and meets its expectations, and
//! its log is complete and readable by the `mcap` crate's reader.

use super::{root, scratch, tomls};
use tabletop::scenario::{load_scenario, run_scenario, RunOptions};

#[test]
fn every_scenario_meets_its_expectations() {
    let logs = scratch("scenarios");
    let files = tomls(&root().join("scenarios"));
    assert!(files.len() >= 3, "ship at least three scenarios");
    let mut failures = Vec::new();
    for f in &files {
        let sc = load_scenario(f).unwrap_or_else(|e| panic!("{e}"));
        let report = run_scenario(
            &sc,
            &RunOptions {
                log_dir: logs.clone(),
            },
            None,
        )
        .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        if !report.passed {
            failures.push(format!(
                "{}: fault {:?}; {}",
                sc.name,
                report.fault,
                report
                    .expectations
                    .iter()
                    .filter(|e| !e.passed)
                    .map(|e| format!("{} ({})", e.what, e.detail))
                    .collect::<Vec<_>>()
                    .join("; ")
            ));
        }
        // The log is at its final path and every message decodes.
        assert!(report.log.exists());
        let summary = tabletop::log::summarize(&report.log).unwrap();
        assert_eq!(summary.expectations.len(), report.expectations.len());
        tabletop::log::decode_all(&report.log).unwrap();
    }
    assert!(
        failures.is_empty(),
        "failed scenarios:\n{}",
        failures.join("\n")
    );
}

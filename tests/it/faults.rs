//! Faults during a run: a body whose state becomes non-finite, a part driven through a fence,
//! a part that leaves the table. Each stops its scenario with an error event on `/events`, a
//! failed "completes without a fault" expectation, exit code 1, and a complete log that
//! `tabletop inspect --json` decodes. (SIGINT and SIGKILL are in `cli`.)

use super::{inspect_log, json_of, scratch, tabletop};
use serde_json::Value;
use tabletop::geometry::{Pose, Vector};
use tabletop::scenario::load_world;
use tabletop::sim::{SimFault, SimWorld};

/// Runs a fault fixture; checks exit 1, the report, the log's completeness and its fault event.
/// Returns the run's JSON report of the scenario.
fn faulting_run(name: &str, fault_words: &[&str]) -> Value {
    let logs = scratch(&format!("fault-{name}"));
    let file = format!("tests/fixtures/{name}.toml");
    let out = tabletop(&["run", &file, "--log-dir", logs.to_str().unwrap(), "--json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{name}: {stderr}");
    assert_eq!(out.status.code(), Some(1), "{name}: {stderr}");
    let doc = json_of(&out);
    let sc = doc["scenarios"][0].clone();
    assert_eq!(sc["passed"], false);
    let fault = sc["fault"].as_str().expect("a fault is reported");
    for w in fault_words {
        assert!(fault.contains(w), "{name}: `{w}` missing from {fault}");
    }
    let failed: Vec<&Value> = sc["expectations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["passed"] == false)
        .collect();
    assert!(
        failed.iter().any(|e| e["detail"] == fault),
        "{name}: {failed:?}"
    );
    // The log is at its final path, alone (no temporary file), and complete.
    let log = logs.join(format!("{name}.mcap"));
    let names: Vec<String> = std::fs::read_dir(&logs)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec![format!("{name}.mcap")]);
    let (summary, topics) = inspect_log(&log);
    for t in ["/scene", "/poses", "/events", "/expectations"] {
        assert!(
            topics.iter().any(|x| x == t),
            "{name}: {t} missing from {topics:?}"
        );
    }
    assert_eq!(summary["passed"], false);
    assert!(summary["expectations"]
        .as_array()
        .unwrap()
        .iter()
        .any(|e| e["passed"] == false && e["detail"] == fault));
    // The fault is an event, the last but one (the verdict closes the log).
    let out = tabletop(&[
        "inspect",
        log.to_str().unwrap(),
        "--messages",
        "--topic",
        "/events",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let events: Vec<String> = json_of(&out)["decoded"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["text"].as_str().unwrap().to_string())
        .collect();
    let n = events.len();
    assert!(n >= 3, "{name}: {events:?}");
    assert!(
        events[n - 2].contains("fault") && events[n - 2].contains(fault),
        "{name}: {events:?}"
    );
    assert!(events[n - 1].contains("failed"), "{name}: {events:?}");
    tabletop::log::decode_all(&log).unwrap();
    sc
}

#[test]
fn a_part_that_leaves_the_table_stops_the_run_with_exit_1_and_a_complete_log() {
    let sc = faulting_run("fault_left_table", &["rectangle", "left the table"]);
    // Closed form: the push (4000 mm/s² along 45°) less Coulomb support friction (μg = 0.3 ×
    // 9810 mm/s²) accelerates the centre of mass from (330, 315); it crosses x = 400 after a
    // path of 70·√2 mm, at t = √(2·70√2 / (4000 − 2943)) ≈ 0.433 s.
    let a = 4000.0 - 0.3 * 9810.0;
    let t_exit = (2.0 * 70.0 * 2f64.sqrt() / a).sqrt();
    let t = sc["sim_time"].as_f64().unwrap();
    assert!(
        (t - t_exit).abs() < 0.02,
        "left at {t} s, expected {t_exit}"
    );
    let x = sc["final_poses"][0]["x"].as_f64().unwrap();
    assert!(x + 30.0 > 400.0, "centre of mass still on the table: {x}");
}

#[test]
fn a_part_driven_through_a_fence_stops_the_run_naming_the_fence() {
    let sc = faulting_run("fault_tunnel", &["rectangle", "fence `bottom`"]);
    // It is below the fence's face when the run stops.
    let y = sc["final_poses"][0]["y"].as_f64().unwrap();
    assert!(y + 15.0 < 0.0, "centre of mass still above the fence: {y}");
}

#[test]
fn a_push_that_overflows_stops_the_run_with_a_non_finite_state() {
    let sc = faulting_run("fault_non_finite", &["rectangle", "non-finite"]);
    // It stops on the first step, before the overflowing load is applied.
    assert_eq!(sc["steps"], 0);
}

/// The bug: a load whose magnitude overflows f64 gave Rapier an infinite velocity, which it reset
/// to rest silently; the part froze where it stood and the run passed. The fix checks every
/// part's load and, before and after support friction, its speed.
#[test]
fn non_finite_loads_fault_instead_of_freezing_the_part() {
    let world = load_world(&super::root().join("worlds/corner.toml")).unwrap();
    let part = world.part("rectangle").unwrap();
    for (force, torque) in [
        (Vector::new(f64::INFINITY, 0.0), 0.0),
        (Vector::new(f64::NAN, 0.0), 0.0),
        (Vector::new(1e200, 1e200), 0.0),
        (Vector::zeros(), f64::NAN),
    ] {
        let mut sim = SimWorld::new(&world, 1.0 / 240.0).unwrap();
        sim.add_part("p", part, Pose::new(100.0, 100.0, 0.0))
            .unwrap();
        sim.step().unwrap();
        sim.disturb(0, force, torque);
        assert!(
            matches!(sim.step(), Err(SimFault::NonFinite { ref part, .. }) if part == "p"),
            "{force:?} {torque}"
        );
    }
    // A large but representable load still moves the part.
    let mut sim = SimWorld::new(&world, 1.0 / 240.0).unwrap();
    sim.add_part("p", part, Pose::new(100.0, 100.0, 0.0))
        .unwrap();
    sim.disturb(0, Vector::new(0.0, 1e6), 0.0);
    sim.step().unwrap();
    assert!(sim.part_velocity(0).0.y > 0.0);
}

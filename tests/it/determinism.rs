//! Determinism, scenario by scenario: every scenario under `scenarios/` run twice gives identical
//! decoded logs, and so do runs spread over several threads at once; and each scenario's final
//! body transforms hash to the value committed for it in [`GOLDEN`].
//!
//! A new scenario needs its golden hash: the test `every_scenario_matches_its_golden_hash`
//! fails, naming it and printing the line to paste into `GOLDEN`. Re-minting deliberately (a
//! change to the physics, such as the Rapier version, the friction model or a timestep, or to a
//! scenario): run `cargo test --release --test it determinism`, check that the runs still do
//! what the scenarios expect, replace the lines the failure prints, and say why in the commit
//! message. docs/scale.md says the same.

use super::{root, scratch, tomls};
use rayon::prelude::*;
use std::sync::OnceLock;
use tabletop::log::DecodedMessage;
use tabletop::scenario::{load_scenario, run_scenario, RunOptions};

/// The committed hash of each scenario's final transforms ([`transforms_hash`]), by scenario
/// name, in name order.
const GOLDEN: &[(&str, u64)] = &[
    ("cage_s_convex", 0xa973_7d51_3a90_899c),
    ("cage_s_nonconvex", 0x7901_63b8_937d_8b65),
    ("corner_cones", 0xca4f_7474_2564_f20b),
    ("corner_detectors", 0xca22_2192_2263_525e),
    ("corner_drop", 0x38e0_6ec0_a66e_0d74),
    ("corner_nonconvex", 0xcfe1_a478_5e72_b87c),
    ("feeder_rectangle", 0x1cab_b005_b207_b21e),
    ("flagship", 0xf217_5589_af14_171d),
    ("probe_corner", 0x95b9_a81e_bbd8_ac3c),
    ("pusher_square", 0x971f_4035_120b_85c3),
];

/// FNV-1a over the bit patterns of every part's final (x, y, θ), in placement order.
fn transforms_hash(poses: &[(String, tabletop::geometry::Pose)]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for (name, p) in poses {
        for b in name.bytes().chain(
            [p.x, p.y, p.theta]
                .iter()
                .flat_map(|v| v.to_bits().to_le_bytes()),
        ) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// A hash as it is written in [`GOLDEN`]: `0x7852_5a00_8cd6_6085`.
fn hex(h: u64) -> String {
    let s = format!("{h:016x}");
    format!("0x{}_{}_{}_{}", &s[0..4], &s[4..8], &s[8..12], &s[12..16])
}

/// One scenario's run: its name, decoded log and final-transforms hash.
struct Run {
    name: String,
    log: Vec<DecodedMessage>,
    hash: u64,
}

/// Runs every scenario once, writing logs under `tag` (one folder per copy, so runs of the same
/// scenario at once cannot share a path).
fn run_one(file: &std::path::Path, dir: std::path::PathBuf) -> Run {
    let sc = load_scenario(file).unwrap_or_else(|e| panic!("{e}"));
    let r = run_scenario(&sc, &RunOptions { log_dir: dir }, None)
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    Run {
        name: sc.name.clone(),
        log: tabletop::log::decode_all(&r.log).unwrap_or_else(|e| panic!("{e}")),
        hash: transforms_hash(&r.final_poses),
    }
}

fn scenario_files() -> Vec<std::path::PathBuf> {
    tomls(&root().join("scenarios"))
}

/// Every scenario, one after another on this thread: computed once, shared by the tests.
fn sequential() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let dir = scratch("det-seq");
        scenario_files()
            .iter()
            .map(|f| run_one(f, dir.clone()))
            .collect()
    })
}

/// The first difference between two decoded logs of scenario `name`, if any.
pub(super) fn difference(name: &str, a: &[DecodedMessage], b: &[DecodedMessage]) -> Option<String> {
    if let Some((i, (x, y))) = a.iter().zip(b).enumerate().find(|(_, (x, y))| x != y) {
        return Some(format!("{name}: message {i} differs:\n  {x:?}\n  {y:?}"));
    }
    (a.len() != b.len()).then(|| format!("{name}: {} messages vs {}", a.len(), b.len()))
}

/// Compares computed hashes with the golden table: `Err` holds a message that names every
/// scenario without a golden hash, with a wrong one, and every golden line without a scenario,
/// with the lines to paste.
fn check_goldens(found: &[(String, u64)], golden: &[(&str, u64)]) -> Result<(), String> {
    let mut msg = Vec::new();
    for (name, h) in found {
        match golden.iter().find(|(n, _)| n == name) {
            None => msg.push(format!(
                "scenario `{name}` has no golden hash: if its run is as intended, add this line \
                 to GOLDEN in tests/it/determinism.rs:\n    (\"{name}\", {}),",
                hex(*h)
            )),
            Some((_, g)) if g != h => msg.push(format!(
                "scenario `{name}`: final transforms hash {} but GOLDEN has {}: the physics or the \
                 scenario changed. If deliberately, replace its line in tests/it/determinism.rs with\n    \
                 (\"{name}\", {}),\nand say why in the commit message",
                hex(*h),
                hex(*g),
                hex(*h)
            )),
            Some(_) => {}
        }
    }
    for (name, _) in golden {
        if !found.iter().any(|(n, _)| n == name) {
            msg.push(format!(
                "GOLDEN has `{name}`, but no scenario under scenarios/ has that name: remove its line"
            ));
        }
    }
    if msg.is_empty() {
        Ok(())
    } else {
        Err(msg.join("\n"))
    }
}

#[test]
fn every_scenario_matches_its_golden_hash() {
    let found: Vec<(String, u64)> = sequential()
        .iter()
        .map(|r| (r.name.clone(), r.hash))
        .collect();
    assert!(!found.is_empty());
    if let Err(m) = check_goldens(&found, GOLDEN) {
        panic!("{m}\n(see the doc comment of tests/it/determinism.rs)");
    }
}

#[test]
fn the_golden_check_names_what_is_missing_wrong_or_stale() {
    let found = vec![
        ("a".to_string(), 0x1234_5678_9abc_def0),
        ("b".to_string(), 7),
    ];
    assert_eq!(
        check_goldens(&found, &[("a", 0x1234_5678_9abc_def0), ("b", 7)]),
        Ok(())
    );
    let m = check_goldens(&found, &[("a", 0x1234_5678_9abc_def0)]).unwrap_err();
    assert!(m.contains("scenario `b` has no golden hash"), "{m}");
    assert!(m.contains("(\"b\", 0x0000_0000_0000_0007),"), "{m}");
    let m = check_goldens(&found, &[("a", 1), ("b", 7), ("c", 3)]).unwrap_err();
    assert!(m.contains("(\"a\", 0x1234_5678_9abc_def0),"), "{m}");
    assert!(m.contains("GOLDEN has 0x0000_0000_0000_0001"), "{m}");
    assert!(m.contains("GOLDEN has `c`"), "{m}");
    assert!(!m.contains("`b`"), "{m}");
}

#[test]
fn every_scenario_run_twice_gives_identical_decoded_logs() {
    let dir = scratch("det-again");
    let mut diffs = Vec::new();
    for (f, a) in scenario_files().iter().zip(sequential()) {
        let b = run_one(f, dir.clone());
        assert!(!a.log.is_empty(), "{}: empty log", a.name);
        diffs.extend(difference(&a.name, &a.log, &b.log));
        if a.hash != b.hash {
            diffs.push(format!("{}: final transforms differ", a.name));
        }
    }
    assert!(diffs.is_empty(), "{}", diffs.join("\n"));
}

#[test]
fn every_scenario_spread_over_threads_gives_the_sequential_logs() {
    // Every scenario twice at once, on three threads, in whatever order they get scheduled.
    let files = scenario_files();
    let jobs: Vec<(usize, usize)> = (0..files.len()).flat_map(|i| [(i, 0), (i, 1)]).collect();
    let dirs = [scratch("det-par-0"), scratch("det-par-1")];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let runs: Vec<Run> = pool.install(|| {
        jobs.par_iter()
            .map(|&(i, c)| run_one(&files[i], dirs[c].clone()))
            .collect()
    });
    let seq = sequential();
    let mut diffs = Vec::new();
    for (&(i, c), r) in jobs.iter().zip(&runs) {
        let name = format!("{} (copy {c} on the pool)", seq[i].name);
        diffs.extend(difference(&name, &seq[i].log, &r.log));
        if seq[i].hash != r.hash {
            diffs.push(format!("{name}: final transforms differ"));
        }
    }
    assert!(diffs.is_empty(), "{}", diffs.join("\n"));
}

/// The caging transports (seeded robot errors and delays, seeded gusts) are among the scenarios
/// the tests above repeat, with their cage and disturbance topics in the log.
#[test]
fn cage_transport_logs_are_among_those_repeated() {
    let files = scenario_files();
    let i = files
        .iter()
        .position(|f| f.ends_with("scenarios/cage_s_nonconvex.toml"))
        .expect("scenarios/cage_s_nonconvex.toml exists");
    let log = &sequential()[i].log;
    assert!(
        log.iter().any(|m| m.topic == "/cage") && log.iter().any(|m| m.topic == "/disturbance")
    );
}

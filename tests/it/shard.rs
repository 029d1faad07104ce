//! Parallel and sharded sweeps: `--jobs` never changes a result, and `tabletop merge` of all the
//! shards of an experiment or a run prints exactly what one unsharded command prints (the
//! oracle: the unsharded command, a different code path through the same experiment). Bad
//! `--shard`, `--jobs` and merge inputs exit 2 naming the flag or the file.

use super::{scratch, tabletop};
use std::path::{Path, PathBuf};
use std::process::Output;

fn ok(out: &Output, what: &str) {
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(1),
        "{what}: exit {:?}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `args` with `--shard K/N --json` for every K, writes the outputs into `dir`, and
/// returns the files in a scrambled order (merge must not depend on it).
fn shards(dir: &Path, tag: &str, args: &[&str], n: usize) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for k in 1..=n {
        let shard = format!("{k}/{n}");
        let mut a = args.to_vec();
        a.extend(["--shard", &shard, "--json", "--jobs", "1"]);
        let out = tabletop(&a);
        ok(&out, &format!("{args:?} --shard {shard}"));
        let f = dir.join(format!("{tag}-{k}.json"));
        std::fs::write(&f, &out.stdout).unwrap();
        files.push(f);
    }
    files.reverse();
    files.rotate_left(n / 2);
    files
}

fn merge(files: &[PathBuf], json: bool) -> Output {
    let mut a: Vec<&str> = vec!["merge"];
    a.extend(files.iter().map(|f| f.to_str().unwrap()));
    if json {
        a.push("--json");
    }
    tabletop(&a)
}

/// The unsharded output (on two threads and on one), and the merge of `n` shards (each on one
/// thread), agree byte for byte, JSON and text, exit code too.
fn assert_merge_is_unsharded(tag: &str, args: &[&str], n: usize) {
    assert_merge_is_unsharded_with(tag, args, n, true)
}

/// [`assert_merge_is_unsharded`], where `text` also compares the merged text with an
/// unsharded text run (left out for the slowest sweeps, whose text comes from the same rows).
fn assert_merge_is_unsharded_with(tag: &str, args: &[&str], n: usize, text: bool) {
    let dir = scratch(&format!("shard-{tag}"));
    let with = |extra: &[&str]| {
        let mut a = args.to_vec();
        a.extend(extra);
        tabletop(&a)
    };
    let whole = with(&["--json", "--jobs", "2"]);
    ok(&whole, tag);
    let one_thread = with(&["--json", "--jobs", "1"]);
    assert_eq!(
        String::from_utf8_lossy(&whole.stdout),
        String::from_utf8_lossy(&one_thread.stdout),
        "{tag}: --jobs 2 and --jobs 1 differ"
    );
    let doc: serde_json::Value = serde_json::from_slice(&whole.stdout).unwrap();
    assert!(doc.get("shard").is_none());
    let rows = doc.get("rows").or(doc.get("scenarios"));
    assert!(
        rows.and_then(|r| r.as_array())
            .is_some_and(|r| !r.is_empty()),
        "{tag}: nothing to compare: {doc}"
    );
    let files = shards(&dir, tag, args, n);
    let merged = merge(&files, true);
    assert_eq!(
        merged.status.code(),
        whole.status.code(),
        "{tag}: {}",
        String::from_utf8_lossy(&merged.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&merged.stdout),
        String::from_utf8_lossy(&whole.stdout),
        "{tag}: merged shards differ from the unsharded output"
    );
    if !text {
        return;
    }
    let text = with(&[]);
    assert_eq!(
        String::from_utf8_lossy(&merge(&files, false).stdout),
        String::from_utf8_lossy(&text.stdout),
        "{tag}: merged text differs"
    );
}

/// One experiment sweep of the merge tests: its arguments (small trial counts, so that each
/// takes seconds), how many shards, and whether the text output is compared too (left out for
/// the slowest sweeps, whose text comes from the same rows).
struct Sweep {
    args: &'static [&'static str],
    shards: usize,
    text: bool,
}

const fn sweep(args: &'static [&'static str], shards: usize) -> Sweep {
    Sweep {
        args,
        shards,
        text: true,
    }
}

/// Every experiment of `experiment list` appears here at least once (checked by
/// `every_listed_experiment_has_a_merge_test_and_accepts_a_shard`).
const SWEEPS: &[Sweep] = &[
    sweep(
        &[
            "experiment",
            "feeding-stable-counts",
            "--trials",
            "7",
            "--seed",
            "4",
        ],
        3,
    ),
    // More shards than some parts have trials: a shard holds one drop of some parts, none of others.
    sweep(
        &[
            "experiment",
            "feeding-corner",
            "--trials",
            "1",
            "--seed",
            "2",
        ],
        4,
    ),
    Sweep {
        args: &["experiment", "feeding-fence-design", "--trials", "1"],
        shards: 3,
        text: false,
    },
    Sweep {
        args: &["experiment", "feeding-fence-friction", "--trials", "1"],
        shards: 3,
        text: false,
    },
    sweep(
        &["experiment", "inscription-halfplanes", "--trials", "7"],
        3,
    ),
    sweep(&["experiment", "inscription-two-cones", "--trials", "7"], 3),
    sweep(
        &[
            "experiment",
            "inscription-two-cones",
            "--trials",
            "4",
            "--site-ratio",
            "5",
        ],
        3,
    ),
    sweep(
        &["experiment", "inscription-many-cones", "--trials", "7"],
        3,
    ),
    sweep(&["experiment", "inscription-shape", "--trials", "7"], 3),
    sweep(&["experiment", "inscription-noise", "--trials", "7"], 3),
    // Without the exact search; and with a small cap that some dense scenes finish under, so
    // that the exact columns carry numbers (checked below); Fig. 8 has no randomness at all.
    sweep(
        &[
            "experiment",
            "sampling-sparse",
            "--trials",
            "1",
            "--exact-budget",
            "0",
        ],
        3,
    ),
    sweep(DENSE, 3),
    sweep(&["experiment", "sampling-fig8"], 3),
    sweep(&["experiment", "probing", "--trials", "2"], 3),
    sweep(&["experiment", "coverage-diameter", "--trials", "2"], 3),
    sweep(
        &[
            "experiment",
            "cage-formation",
            "--trials",
            "2",
            "--seed",
            "5",
        ],
        3,
    ),
    sweep(
        &[
            "experiment",
            "caging-transport",
            "--trials",
            "1",
            "--parts",
            "tests/fixtures/two_parts.toml",
        ],
        2,
    ),
];

const DENSE: &[&str] = &[
    "experiment",
    "sampling-dense",
    "--trials",
    "1",
    "--exact-budget",
    "1000",
    "--seed",
    "2",
];

/// The merge test of every sweep whose experiment name starts with `prefix`.
fn assert_sweeps_merge(prefix: &str) {
    let mine: Vec<&Sweep> = SWEEPS
        .iter()
        .filter(|s| s.args[1].starts_with(prefix))
        .collect();
    assert!(!mine.is_empty(), "no sweep named {prefix}*");
    for (i, s) in mine.into_iter().enumerate() {
        let tag = format!("{}-{i}", s.args[1]);
        assert_merge_is_unsharded_with(&tag, s.args, s.shards, s.text);
    }
}

#[test]
fn merged_shards_of_feeding_sweeps_equal_the_unsharded_experiment() {
    assert_sweeps_merge("feeding-");
}

#[test]
fn merged_shards_of_inscription_sweeps_equal_the_unsharded_experiment() {
    assert_sweeps_merge("inscription-");
}

#[test]
fn merged_shards_of_sampling_sweeps_equal_the_unsharded_experiment() {
    assert_sweeps_merge("sampling-");
    let doc = super::json_of(&tabletop(&[DENSE, &["--json"][..]].concat()));
    assert!(
        doc["rows"]
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r["exact computed"] == "1/1"),
        "no dense scene finished its exact search: {doc}"
    );
}

#[test]
fn merged_shards_of_probing_and_caging_sweeps_equal_the_unsharded_experiment() {
    for prefix in ["probing", "coverage-", "cage-", "caging-"] {
        assert_sweeps_merge(prefix);
    }
}

/// Every experiment that `experiment list` names has a merge test in [`SWEEPS`] and splits into
/// shards; a new experiment fails here until it is added.
#[test]
fn every_listed_experiment_has_a_merge_test_and_accepts_a_shard() {
    let list = super::json_of(&tabletop(&["experiment", "list", "--json"]));
    let names: Vec<&str> = list["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert!(names.len() >= 16, "{names:?}");
    for name in names {
        let sweep = SWEEPS
            .iter()
            .find(|s| s.args[1] == name)
            .unwrap_or_else(|| panic!("experiment `{name}` has no entry in SWEEPS"));
        // Far more shards than trials: the first holds at most a trial or two.
        let mut a = sweep.args.to_vec();
        a.extend(["--shard", "1/1000", "--json"]);
        let out = tabletop(&a);
        ok(&out, name);
        let doc = super::json_of(&out);
        assert_eq!(doc["shard"]["index"], 1, "{name}: {doc}");
        let total = doc["shard"]["trials"].as_u64().unwrap();
        let held = doc["shard"]["records"].as_array().unwrap().len() as u64;
        assert!(total >= 1, "{name}: {doc}");
        assert_eq!(held, total.div_ceil(1000), "{name}: {doc}");
    }
}

#[test]
fn a_run_on_two_threads_prints_and_logs_what_a_serial_run_does() {
    let dir = scratch("run-jobs");
    let logs = dir.to_str().unwrap();
    let run = |jobs: &str| {
        let out = tabletop(&["run", "scenarios", "--log-dir", logs, "--jobs", jobs]);
        ok(&out, &format!("run --jobs {jobs}"));
        let mut decoded = Vec::new();
        for f in super::tomls(&super::root().join("scenarios")) {
            let name = f.file_stem().unwrap().to_str().unwrap().to_string();
            let log = dir.join(format!("{name}.mcap"));
            let msgs = tabletop::log::decode_all(&log).unwrap_or_else(|e| panic!("{e}"));
            decoded.push((name, msgs));
        }
        (out, decoded)
    };
    let (serial, serial_logs) = run("1");
    let (two, two_logs) = run("2");
    assert_eq!(
        String::from_utf8_lossy(&two.stdout),
        String::from_utf8_lossy(&serial.stdout)
    );
    // The progress lines too: scenarios start in file order on any number of threads.
    assert_eq!(
        String::from_utf8_lossy(&two.stderr),
        String::from_utf8_lossy(&serial.stderr)
    );
    assert!(String::from_utf8_lossy(&serial.stderr).contains("running corner_drop ..."));
    assert_eq!(serial_logs.len(), two_logs.len());
    let mut diffs = Vec::new();
    for ((name, a), (_, b)) in serial_logs.iter().zip(&two_logs) {
        assert!(!a.is_empty(), "{name}: empty log");
        diffs.extend(super::determinism::difference(name, a, b));
    }
    assert!(diffs.is_empty(), "{}", diffs.join("\n"));
}

#[test]
fn merged_shards_of_a_run_equal_the_unsharded_run() {
    // One log folder for all, so the `log` paths in the documents agree.
    let logs = scratch("shard-run-logs");
    let logs = logs.to_str().unwrap();
    assert_merge_is_unsharded("run", &["run", "scenarios", "--log-dir", logs], 2);
    // A failing scenario among them: the merged run fails as the whole one does (exit 1).
    assert_merge_is_unsharded(
        "run-failing",
        &[
            "run",
            "scenarios/corner_drop.toml",
            "tests/fixtures/failing_expectation.toml",
            "scenarios/pusher_square.toml",
            "--log-dir",
            logs,
        ],
        3,
    );
}

fn assert_exit_2_naming(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "`{needle}` not in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_shard_and_jobs_values_exit_2_naming_the_flag() {
    for bad in ["0/3", "4/3", "1/0", "3", "x/2", "1/2/3", "-1/2", ""] {
        for cmd in [
            vec!["experiment", "feeding-stable-counts", "--trials", "1"],
            vec!["run", "scenarios/corner_drop.toml"],
        ] {
            let flag = format!("--shard={bad}");
            let mut a = cmd.clone();
            a.push(&flag);
            assert_exit_2_naming(&tabletop(&a), "--shard");
        }
    }
    for bad in ["0", "x", "-2"] {
        let flag = format!("--jobs={bad}");
        assert_exit_2_naming(
            &tabletop(&["run", "scenarios/corner_drop.toml", &flag]),
            "--jobs",
        );
    }
    assert_exit_2_naming(
        &tabletop(&["experiment", "list", "--shard", "1/2"]),
        "--shard",
    );
}

#[test]
fn merge_rejects_shards_that_do_not_belong_together() {
    let dir = scratch("shard-bad");
    let base = ["experiment", "feeding-stable-counts", "--trials", "2"];
    let good = shards(&dir, "good", &base, 2);
    let (a, b) = if good[0].ends_with("good-1.json") {
        (good[0].clone(), good[1].clone())
    } else {
        (good[1].clone(), good[0].clone())
    };
    assert_eq!(merge(&[a.clone(), b.clone()], true).status.code(), Some(0));
    let one = |tag: &str, args: &[&str], shard: &str| {
        let mut v = args.to_vec();
        v.extend(["--shard", shard, "--json"]);
        let out = tabletop(&v);
        ok(&out, tag);
        let f = dir.join(format!("{tag}.json"));
        std::fs::write(&f, &out.stdout).unwrap();
        f
    };
    let name = |f: &PathBuf| f.to_str().unwrap().to_string();
    // Another seed, another trial count, another experiment, another N, a run.
    let seed = one("seed", &[&base[..], &["--seed", "9"][..]].concat(), "2/2");
    assert_exit_2_naming(&merge(&[a.clone(), seed.clone()], false), &name(&seed));
    assert_exit_2_naming(&merge(&[a.clone(), seed.clone()], false), "--seed");
    let trials = one(
        "trials",
        &["experiment", "feeding-stable-counts", "--trials", "3"],
        "2/2",
    );
    assert_exit_2_naming(&merge(&[a.clone(), trials.clone()], false), &name(&trials));
    let other = one(
        "other",
        &["experiment", "feeding-corner", "--trials", "1"],
        "2/2",
    );
    assert_exit_2_naming(&merge(&[a.clone(), other.clone()], false), &name(&other));
    let three = one("three", &base, "2/3");
    assert_exit_2_naming(&merge(&[a.clone(), three.clone()], false), &name(&three));
    assert_exit_2_naming(
        &merge(&[a.clone(), three.clone()], false),
        "the same N ways",
    );
    let run = one(
        "run",
        &[
            "run",
            "scenarios/corner_drop.toml",
            "--log-dir",
            dir.to_str().unwrap(),
        ],
        "2/2",
    );
    assert_exit_2_naming(&merge(&[a.clone(), run.clone()], false), &name(&run));
    // A shard twice, a shard missing.
    assert_exit_2_naming(&merge(&[a.clone(), a.clone()], false), &name(&a));
    assert_exit_2_naming(&merge(&[a.clone(), a.clone()], false), "shard 1/2 again");
    assert_exit_2_naming(
        &merge(std::slice::from_ref(&b), false),
        "shard 1/2 is missing",
    );
    assert_exit_2_naming(&merge(std::slice::from_ref(&b), false), &name(&b));
    // Edited: a record gone; a record that is not an outcome; not JSON; not a shard.
    let mut doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&b).unwrap()).unwrap();
    doc["shard"]["records"].as_array_mut().unwrap().pop();
    let cut = dir.join("cut.json");
    std::fs::write(&cut, doc.to_string()).unwrap();
    assert_exit_2_naming(&merge(&[a.clone(), cut.clone()], false), &name(&cut));
    let mut doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&b).unwrap()).unwrap();
    doc["shard"]["records"][0]["outcome"] = serde_json::json!({"corner": "many"});
    let odd = dir.join("odd.json");
    std::fs::write(&odd, doc.to_string()).unwrap();
    assert_exit_2_naming(&merge(&[a.clone(), odd.clone()], false), &name(&odd));
    let junk = dir.join("junk.json");
    std::fs::write(&junk, b"{\"name\": \"feeding").unwrap();
    assert_exit_2_naming(&merge(&[a.clone(), junk.clone()], false), &name(&junk));
    let whole = dir.join("whole.json");
    std::fs::write(
        &whole,
        tabletop(&[&base[..], &["--json"][..]].concat()).stdout,
    )
    .unwrap();
    assert_exit_2_naming(&merge(&[a.clone(), whole.clone()], false), &name(&whole));
    let missing = dir.join("no-such.json");
    assert_exit_2_naming(&merge(&[a, missing.clone()], false), &name(&missing));
}

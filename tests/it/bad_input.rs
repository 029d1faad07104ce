//! The bad-input corpus: every file under `tests/bad/` must be rejected by `tabletop check` (and
//! `tabletop run` for scenarios) with exit code 2, a one-line message naming the file, the line
//! and the key its first line promises (`# expect: line N; key `k`; words`), no panic, and no
//! log written. Command lines that cannot be files (an empty file, a folder, a missing file,
//! malformed flags) are a table below, each row naming the flag or file its message must name.

use super::{root, scratch, tabletop, tomls};
use std::path::Path;

struct Promise {
    line: usize,
    needles: Vec<String>,
}

fn promise(path: &Path) -> Promise {
    let bytes = std::fs::read(path).unwrap();
    let first = String::from_utf8_lossy(&bytes)
        .lines()
        .next()
        .unwrap_or("")
        .to_string();
    let spec = first
        .strip_prefix("# expect: ")
        .unwrap_or_else(|| panic!("{}: first line must be `# expect: ...`", path.display()));
    let mut parts = spec.split(';').map(str::trim);
    let line = parts
        .next()
        .and_then(|l| l.strip_prefix("line "))
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{}: `# expect: line N; ...`", path.display()));
    Promise {
        line,
        needles: parts.map(String::from).collect(),
    }
}

fn rel(f: &Path) -> String {
    f.strip_prefix(root())
        .unwrap()
        .to_str()
        .unwrap()
        .to_string()
}

/// No panic and no crash: exit code 2, nothing of Rust's panic or abort output.
fn assert_clean_exit_2(what: &str, out: &std::process::Output) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{what}: {stderr}");
    assert!(!stderr.contains("stack overflow"), "{what}: {stderr}");
    assert_eq!(
        out.status.code(),
        Some(2),
        "{what}: {}{stderr}",
        String::from_utf8_lossy(&out.stdout)
    );
}

fn bad_files() -> Vec<std::path::PathBuf> {
    tomls(&root().join("tests/bad"))
}

#[test]
fn corpus_is_large_enough() {
    assert!(bad_files().len() >= 60, "{}", bad_files().len());
    assert!(bad_files().len() + CASES.len() >= 100);
}

#[test]
fn check_rejects_every_bad_file_with_a_located_one_line_message() {
    for f in bad_files() {
        let rel = rel(&f);
        let p = promise(&f);
        let out = tabletop(&["check", &rel]);
        assert_clean_exit_2(&rel, &out);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), 1, "{rel}: one line expected, got {stdout}");
        let msg = lines[0];
        assert!(
            msg.starts_with(&format!("{rel}:{}:", p.line)),
            "{rel}: wrong place: {msg}"
        );
        for n in &p.needles {
            assert!(msg.contains(n.as_str()), "{rel}: `{n}` missing from: {msg}");
        }
    }
}

#[test]
fn check_json_reports_the_same_place_for_every_bad_file() {
    let rels: Vec<String> = bad_files().iter().map(|f| rel(f)).collect();
    let mut args = vec!["check", "--json"];
    args.extend(rels.iter().map(String::as_str));
    let out = tabletop(&args);
    assert_clean_exit_2("check --json", &out);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let files = doc["files"].as_array().unwrap();
    assert_eq!(files.len(), rels.len());
    for (f, r) in files.iter().zip(&rels) {
        assert_eq!(f["path"], r.as_str());
        assert_eq!(f["ok"], false, "{r}");
        let e = &f["errors"][0];
        let p = promise(&root().join(r));
        assert_eq!(e["line"].as_u64(), Some(p.line as u64), "{r}: {e}");
        assert!(e["column"].as_u64().unwrap() >= 1, "{r}: {e}");
    }
}

#[test]
fn run_rejects_bad_scenarios_with_exit_2_and_writes_no_log() {
    let logs = scratch("bad-run");
    let scenarios: Vec<String> = bad_files()
        .iter()
        .filter(|f| {
            f.file_name()
                .unwrap()
                .to_str()
                .unwrap()
                .starts_with("scenario_")
        })
        .map(|f| rel(f))
        .collect();
    assert!(scenarios.len() >= 30);
    for rel in &scenarios {
        let out = tabletop(&["run", rel, "--log-dir", logs.to_str().unwrap()]);
        assert_clean_exit_2(rel, &out);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.lines().count(), 1, "{rel}: {stderr}");
        assert!(
            stderr.contains(rel.as_str()),
            "{rel}: message does not name the file: {stderr}"
        );
        let left: Vec<_> = std::fs::read_dir(&logs).unwrap().collect();
        assert!(
            left.is_empty(),
            "{rel}: left files in the log folder: {left:?}"
        );
    }
}

#[test]
fn a_part_from_a_bad_world_file_is_a_flag_error_naming_the_file_line() {
    for f in bad_files() {
        let rel = rel(&f);
        if !rel.starts_with("tests/bad/world_") {
            continue;
        }
        let spec = format!("{rel}#a");
        let out = tabletop(&["coverage", "--part", &spec]);
        assert_clean_exit_2(&spec, &out);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let p = promise(&f);
        assert!(
            stderr.contains(&format!("--part: {rel}:{}:", p.line)),
            "{spec}: {stderr}"
        );
    }
}

/// One malformed command line: its arguments (`{tmp}` is a fresh folder, set up by `setup`), and
/// what its message must name.
struct Case {
    args: &'static [&'static str],
    names: &'static str,
    setup: fn(&Path),
}

fn none(_: &Path) {}
fn empty_file(d: &Path) {
    std::fs::write(d.join("empty.toml"), b"").unwrap();
}
fn folder(d: &Path) {
    std::fs::create_dir_all(d.join("folder.toml")).unwrap();
}
fn not_a_folder(d: &Path) {
    std::fs::write(d.join("file"), b"x").unwrap();
}

const P: &str = "0,0 30,0 40,20 10,30";

const CASES: &[Case] = &[
    Case {
        args: &["run"],
        names: "<SCENARIO>",
        setup: none,
    },
    Case {
        args: &["check"],
        names: "<FILE>",
        setup: none,
    },
    Case {
        args: &["check", "{tmp}"],
        names: "no .toml files",
        setup: none,
    },
    Case {
        args: &["frobnicate"],
        names: "frobnicate",
        setup: none,
    },
    Case {
        args: &["check", "no/such/file.toml"],
        names: "no/such/file.toml",
        setup: none,
    },
    Case {
        args: &["run", "scenarios/corner_drop.toml", "--bogus"],
        names: "--bogus",
        setup: none,
    },
    Case {
        args: &["render", "README.md"],
        names: "README.md",
        setup: none,
    },
    Case {
        args: &["render", "no/such/world.toml"],
        names: "no/such/world.toml",
        setup: none,
    },
    Case {
        args: &["experiment", "no-such-experiment"],
        names: "no-such-experiment",
        setup: none,
    },
    Case {
        args: &["experiment", "list", "--trials", "many"],
        names: "--trials",
        setup: none,
    },
    Case {
        args: &["inspect", "no/such.mcap"],
        names: "no/such.mcap",
        setup: none,
    },
    Case {
        args: &["inspect", "README.md"],
        names: "README.md",
        setup: none,
    },
    // Empty files, folders and missing files.
    Case {
        args: &["check", "{tmp}/empty.toml"],
        names: "empty.toml",
        setup: empty_file,
    },
    Case {
        args: &["run", "{tmp}/empty.toml"],
        names: "empty.toml",
        setup: empty_file,
    },
    Case {
        args: &["check", "{tmp}/folder.toml"],
        names: "folder.toml",
        setup: folder,
    },
    Case {
        args: &["run", "{tmp}/folder.toml"],
        names: "folder.toml",
        setup: folder,
    },
    Case {
        args: &["run", "{tmp}/missing.toml"],
        names: "missing.toml",
        setup: none,
    },
    Case {
        args: &[
            "run",
            "scenarios/corner_drop.toml",
            "scenarios/corner_drop.toml",
        ],
        names: "corner_drop",
        setup: none,
    },
    Case {
        args: &[
            "run",
            "scenarios/corner_drop.toml",
            "--log-dir",
            "{tmp}/file",
        ],
        names: "--log-dir",
        setup: not_a_folder,
    },
    // --polygon.
    Case {
        args: &["stable-poses"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", ""],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0 1,0"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0 1,x 0,1"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0;1,0;0,1"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0 1e300,0 0,1"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0 1e-300,0 0,1e-300"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0 nan,0 0,1"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0 2,2 2,0 0,2"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", "0,0 1,0 1,0 0,1"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", P, "--push-angle", "90deg"],
        names: "--push-angle",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", P, "--push-angle", "45 degrees"],
        names: "--push-angle",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--polygon", P, "--fixture", "table"],
        names: "--fixture",
        setup: none,
    },
    // --part FILE#NAME.
    Case {
        args: &["stable-poses", "--part", "worlds/parts.toml"],
        names: "--part",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--part", "worlds/parts.toml#gear"],
        names: "--part",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--part", "no/such.toml#a"],
        names: "--part",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--part", "#"],
        names: "--part",
        setup: none,
    },
    Case {
        args: &["stable-poses", "--part", "worlds#a"],
        names: "--part",
        setup: none,
    },
    Case {
        args: &[
            "stable-poses",
            "--part",
            "worlds/parts.toml#rectangle",
            "--polygon",
            P,
        ],
        names: "--polygon",
        setup: none,
    },
    // --pose.
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "1,2",
            "--site",
            "-40,0",
            "--site",
            "120,130",
        ],
        names: "--pose",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "1,2,3,4",
            "--site",
            "-40,0",
            "--site",
            "120,130",
        ],
        names: "--pose",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "a,b,c",
            "--site",
            "-40,0",
            "--site",
            "120,130",
        ],
        names: "--pose",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "1,2,90grad",
            "--site",
            "-40,0",
            "--site",
            "120,130",
        ],
        names: "--pose",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "1e400,0,0",
            "--site",
            "-40,0",
            "--site",
            "120,130",
        ],
        names: "--pose",
        setup: none,
    },
    // --site.
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "50,40,0",
            "--site",
            "1",
            "--site",
            "120,130",
        ],
        names: "--site",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "50,40,0",
            "--site",
            "60,50",
            "--site",
            "120,130",
        ],
        names: "--site",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "50,40,0",
            "--site",
            "50,40",
            "--site",
            "120,130",
        ],
        names: "--site",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "50,40,0",
            "--site",
            "-40,0",
        ],
        names: "--site",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--site",
            "-40,0",
            "--site",
            "120,130",
        ],
        names: "--site",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--pose",
            "50,40,0",
            "--site",
            "-40,0",
            "--site",
            "120,130",
            "--noise",
            "-1deg",
        ],
        names: "--noise",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            "0,0 2,0 2,1 1,1 1,2 0,2",
            "--pose",
            "50,40,0",
            "--site",
            "-40,0",
            "--site",
            "120,130",
        ],
        names: "reflex",
        setup: none,
    },
    // --cone, including cones that no pose of the part satisfies.
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--cone",
            "bad",
            "--cone",
            "0,0 1,1 1,-1",
        ],
        names: "--cone",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--cone",
            "0,0 1,1",
            "--cone",
            "0,0 1,1 1,-1",
        ],
        names: "--cone",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--cone",
            "0,0 0,0 1,0",
            "--cone",
            "0,0 1,1 1,-1",
        ],
        names: "--cone",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--cone",
            "0,0 1,-1 1,1",
            "--cone",
            "0,0 1,1 1,-1",
        ],
        names: "--cone",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "cones",
            "--polygon",
            P,
            "--cone",
            "0,0 1,0.005 1,-0.005",
            "--cone",
            "1000,0 -1,-0.005 -1,0.005",
        ],
        names: "--cone",
        setup: none,
    },
    // sense points and sense probe.
    Case {
        args: &[
            "sense",
            "points",
            "--polygon",
            P,
            "--pose",
            "0,0,0",
            "--pose",
            "0,0,1",
            "--clearance",
            "nan",
        ],
        names: "--clearance",
        setup: none,
    },
    Case {
        args: &["sense", "points", "--polygon", P, "--poses-from", "nowhere"],
        names: "--poses-from",
        setup: none,
    },
    Case {
        args: &["sense", "probe", "--polygon", P, "--disk", "0,0,-1"],
        names: "--disk",
        setup: none,
    },
    Case {
        args: &["sense", "probe", "--polygon", P, "--disk", "0,0"],
        names: "--disk",
        setup: none,
    },
    Case {
        args: &["sense", "probe", "--polygon", P, "--disk", "0,0,1"],
        names: "--disk",
        setup: none,
    },
    Case {
        args: &["sense", "probe", "--polygon", P, "--noise", "-1"],
        names: "--noise",
        setup: none,
    },
    Case {
        args: &["sense", "probe", "--polygon", P, "--noise", "nan"],
        names: "--noise",
        setup: none,
    },
    Case {
        args: &["sense", "probe", "--polygon", P, "--known", "no/such.toml"],
        names: "no/such.toml",
        setup: none,
    },
    Case {
        args: &[
            "sense",
            "probe",
            "--polygon",
            P,
            "--known-polygon",
            "0,0 1,0",
        ],
        names: "--known-polygon",
        setup: none,
    },
    Case {
        args: &["sense", "probe", "--polygon", P, "--pose", "inf,0,0"],
        names: "--pose",
        setup: none,
    },
    // coverage.
    Case {
        args: &["coverage", "--polygon", "0,0 1,1"],
        names: "--polygon",
        setup: none,
    },
    Case {
        args: &["coverage", "--polygon", P, "--cage", "-1", "--margin", "1"],
        names: "--cage",
        setup: none,
    },
    Case {
        args: &["coverage", "--polygon", P, "--cage", "5"],
        names: "--margin",
        setup: none,
    },
    Case {
        args: &["coverage", "--polygon", P, "--cage", "5", "--margin", "nan"],
        names: "--margin",
        setup: none,
    },
    Case {
        args: &["coverage", "--polygon", P, "--cage", "nan", "--margin", "1"],
        names: "--cage",
        setup: none,
    },
    Case {
        args: &["coverage", "--polygon", P, "--margin", "1"],
        names: "--cage",
        setup: none,
    },
    Case {
        args: &["coverage", "--polygon", "0,0 1e300,0 0,1e300"],
        names: "--polygon",
        setup: none,
    },
];

#[test]
fn command_line_errors_exit_2_naming_the_flag() {
    for (i, c) in CASES.iter().enumerate() {
        let tmp = scratch(&format!("bad-cli-{i}"));
        (c.setup)(&tmp);
        let t = tmp.to_str().unwrap();
        let mut args: Vec<String> = c.args.iter().map(|a| a.replace("{tmp}", t)).collect();
        let logs = tmp.join("logs");
        if args[0] == "run" && !args.iter().any(|a| a == "--log-dir") {
            args.extend(["--log-dir".to_string(), logs.to_str().unwrap().to_string()]);
        }
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = tabletop(&argv);
        let what = format!("{argv:?}");
        assert_clean_exit_2(&what, &out);
        // One error (clap adds usage hints after a blank line), naming the flag or the file.
        let stderr = String::from_utf8_lossy(&out.stderr);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let text = format!("{stdout}{stderr}");
        let lines: Vec<&str> = text.lines().collect();
        let starts: Vec<usize> = (0..lines.len())
            .filter(|&k| lines[k].starts_with("error") || lines[k].contains(".toml:"))
            .collect();
        assert_eq!(starts.len(), 1, "{what}: {text}");
        let error: Vec<&str> = lines[starts[0]..]
            .iter()
            .take_while(|l| !l.trim().is_empty())
            .copied()
            .collect();
        let error = error.join(" ");
        assert!(
            error.contains(c.names),
            "{what}: `{}` missing from: {error}",
            c.names
        );
        if logs.exists() {
            let left: Vec<_> = std::fs::read_dir(&logs).unwrap().collect();
            assert!(left.is_empty(), "{what}: left files: {left:?}");
        }
    }
}

//! The bad-input corpus: every file under `tests/bad/` must be rejected by `tabletop check` (and
//! `tabletop run` for scenarios) with exit code 2, a one-line message naming the file, the line
//! and the key its first line promises (`# expect: line N; key `k`; words`), no panic, and no
//! log written.

use super::{root, scratch, tabletop, tomls};

struct Promise {
    line: usize,
    needles: Vec<String>,
}

fn promise(path: &std::path::Path) -> Promise {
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

#[test]
fn corpus_is_large_enough() {
    assert!(tomls(&root().join("tests/bad")).len() >= 25);
}

#[test]
fn check_rejects_every_bad_file_with_a_located_one_line_message() {
    for f in tomls(&root().join("tests/bad")) {
        let rel = f
            .strip_prefix(root())
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        let p = promise(&f);
        let out = tabletop(&["check", &rel]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{rel}: {stdout}{stderr}");
        assert!(!stderr.contains("panicked"), "{rel}: {stderr}");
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
fn run_rejects_bad_scenarios_with_exit_2_and_writes_no_log() {
    let logs = scratch("bad-run");
    for f in tomls(&root().join("tests/bad")) {
        let name = f.file_name().unwrap().to_str().unwrap();
        if !name.starts_with("scenario_") {
            continue;
        }
        let rel = f
            .strip_prefix(root())
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        let out = tabletop(&["run", &rel, "--log-dir", logs.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{rel}: {stderr}");
        assert!(
            stderr.contains(&rel),
            "{rel}: message does not name the file: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{rel}: {stderr}");
        let left: Vec<_> = std::fs::read_dir(&logs).unwrap().collect();
        assert!(
            left.is_empty(),
            "{rel}: left files in the log folder: {left:?}"
        );
    }
}

#[test]
fn command_line_errors_exit_2() {
    for args in [
        vec!["run"],
        vec!["frobnicate"],
        vec!["check", "no/such/file.toml"],
        vec!["run", "scenarios/corner_drop.toml", "--bogus"],
        vec!["render", "README.md"],
        vec!["experiment", "no-such-experiment"],
    ] {
        let out = tabletop(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    }
}

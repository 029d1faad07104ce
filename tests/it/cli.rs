//! The command-line contract: exit codes, `--json` documents, complete logs on failure.

use super::{assert_exit, inspect_log, json_of, scratch, tabletop};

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
    assert_exit(&out, 1);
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
    let (_, topics) = inspect_log(&log);
    for t in ["/scene", "/poses", "/tf", "/events", "/expectations"] {
        assert!(topics.iter().any(|x| x == t), "{t} missing from {topics:?}");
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
    assert_exit(&out, 0);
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

/// `render LOG.mcap` draws the scene a run logged. The corner_cones run is drawn from its log
/// alone: the fences and camera sites the runner drew, the part at its last pose, and the cone
/// rays and candidate outlines the `sense_cones` action drew. The log's own records are the
/// oracle: each drawn ray starts at the camera's site and runs along the direction logged on
/// `/sensors/cones`, and the candidate that holds the true pose outlines the part's body entity
/// placed by its last `/tf` transform.
#[test]
fn render_draws_a_log_with_its_cone_rays_and_candidates() {
    use tabletop::log::{read_messages, Body};
    let dir = scratch("render-log");
    let out = tabletop(&[
        "run",
        "scenarios/corner_cones.toml",
        "--log-dir",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_exit(&out, 0);
    let log = dir.join("corner_cones.mcap");
    let msgs = read_messages(&log).unwrap();

    // The rays on /scene against the readings on /sensors/cones.
    let readings: Vec<&serde_json::Value> = msgs
        .iter()
        .filter(|m| m.topic == "/sensors/cones")
        .filter_map(|m| match &m.body {
            Body::Json(v) => Some(v),
            _ => None,
        })
        .collect();
    let entities: Vec<_> = msgs
        .iter()
        .filter_map(|m| match &m.body {
            Body::SceneUpdate(u) => Some(u.entities.clone()),
            _ => None,
        })
        .flatten()
        .collect();
    let ray_entities: Vec<_> = entities
        .iter()
        .filter(|e| e.id.starts_with("cones/") && e.id.ends_with("/rays"))
        .collect();
    assert_eq!(ray_entities.len(), readings.len(), "one ray pair a reading");
    for (e, r) in ray_entities.iter().zip(&readings) {
        assert_eq!(e.frame_id, "world");
        assert!(e.id.contains(r["sensor"].as_str().unwrap()), "{}", e.id);
        assert_eq!(e.lines.len(), 2, "two rays");
        for (line, key) in e.lines.iter().zip(["left", "right"]) {
            let (a, b) = (&line.points[0], &line.points[1]);
            assert!((a.x - r["apex"][0].as_f64().unwrap()).abs() < 1e-9);
            assert!((a.y - r["apex"][1].as_f64().unwrap()).abs() < 1e-9);
            let (dx, dy) = (r[key][0].as_f64().unwrap(), r[key][1].as_f64().unwrap());
            let cross = (b.x - a.x) * dy - (b.y - a.y) * dx;
            let dot = (b.x - a.x) * dx + (b.y - a.y) * dy;
            assert!(
                dot > 0.0 && cross.abs() < 1e-9 * dot,
                "{key} ray of {}",
                e.id
            );
        }
    }
    // The true candidate (green) of the exact pair outlines the body at its last transform.
    let cands = entities
        .iter()
        .find(|e| e.id == "cones/cam_east+cam_north/candidates")
        .expect("the exact pair's candidates are drawn");
    let body = entities
        .iter()
        .find(|e| e.id == "body/random_convex_a")
        .unwrap();
    let tf = msgs
        .iter()
        .rev()
        .filter_map(|m| match &m.body {
            Body::FrameTransforms(t) => t
                .transforms
                .iter()
                .find(|t| t.child_frame_id == "random_convex_a")
                .cloned(),
            _ => None,
        })
        .next()
        .unwrap();
    let (tx, ty) = (
        tf.translation.as_ref().unwrap().x,
        tf.translation.as_ref().unwrap().y,
    );
    let q = tf.rotation.unwrap();
    let th = 2.0 * q.z.atan2(q.w);
    let placed: Vec<(f64, f64)> = body.lines[0]
        .points
        .iter()
        .map(|p| {
            (
                tx + p.x * th.cos() - p.y * th.sin(),
                ty + p.x * th.sin() + p.y * th.cos(),
            )
        })
        .collect();
    let green = cands
        .lines
        .iter()
        .find(|l| l.color.as_ref().unwrap().g > 0.5)
        .expect("a candidate holds the true pose");
    for p in &green.points {
        let d = placed
            .iter()
            .map(|(x, y)| (x - p.x).hypot(y - p.y))
            .fold(f64::INFINITY, f64::min);
        assert!(d < 1e-4, "candidate vertex {p:?} is off the part by {d}");
    }

    // The picture: the run's whole scene, and a crop without the noisy pair's entities.
    let svg = dir.join("cones.svg");
    let out = tabletop(&[
        "render",
        log.to_str().unwrap(),
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_exit(&out, 0);
    let all = std::fs::read_to_string(&svg).unwrap();
    assert!(all.starts_with("<svg") && all.trim_end().ends_with("</svg>"));
    assert!(all.contains("cam_east") && all.contains("bottom"));
    let out = tabletop(&[
        "render",
        log.to_str().unwrap(),
        "--hide",
        "cones/cam_east+cam_noisy",
        "--focus",
        "0,0,150,150",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let some = std::fs::read_to_string(&svg).unwrap();
    let polylines = |s: &str| s.matches("<polyline").count();
    assert!(polylines(&some) < polylines(&all));
    // Bad flags and a file that is not a log exit 2 with the flag or file named.
    let bad = tabletop(&["render", log.to_str().unwrap(), "--focus", "1,2,3"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--focus"));
    let fake = dir.join("fake.mcap");
    std::fs::write(&fake, b"not a log").unwrap();
    let bad = tabletop(&["render", fake.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("fake.mcap"));
}

/// `sense probe --figure-at N --svg` draws the run as it stood after N probes: the title says
/// so, ∂R is drawn (orange polylines), and only the first N p-disks are; the run itself, and
/// its JSON, are those of the run without the flag.
/// A run that stops without an answer (here: a budget of 6 probes) still names every probe it
/// took, exits with 1, and draws the run where it stopped.
/// The audit's probes are counted in the run and named in the JSON; `--no-audit` stops when
/// the walk answers, with exactly those probes fewer. A square with a vertex 0.002 above the
/// middle of its top edge (turning by 8e-4 rad) has edges the audit tests.
#[test]
fn sense_probe_counts_the_audit_and_no_audit_skips_it() {
    let args = [
        "sense",
        "probe",
        "--polygon",
        "0,0 10,0 10,10 5,10.002 0,10",
        "--json",
    ];
    let out = tabletop(&args);
    assert_exit(&out, 0);
    let with = json_of(&out);
    let mut no = args.to_vec();
    no.push("--no-audit");
    let out = tabletop(&no);
    assert_exit(&out, 0);
    let without = json_of(&out);
    let audit = with["audit_probes"].as_u64().unwrap();
    assert!(audit > 0, "{with}");
    assert_eq!(without["audit_probes"], 0);
    assert_eq!(
        with["count"].as_u64().unwrap(),
        without["count"].as_u64().unwrap() + audit
    );
    assert!(with["count"].as_f64().unwrap() <= with["bound"].as_f64().unwrap());
    for doc in [&with, &without] {
        assert_eq!(doc["vertices"].as_array().map(Vec::len), Some(5));
    }
}

#[test]
fn sense_probe_draws_a_failed_run_where_it_stopped() {
    let dir = scratch("failed_figure");
    let svg = dir.join("stopped.svg");
    let out = tabletop(&[
        "sense",
        "probe",
        "--part",
        "worlds/parts.toml#random_convex_b",
        "--max-probes",
        "6",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_exit(&out, 1);
    let doc = json_of(&out);
    assert_eq!(doc["probes"].as_array().map(Vec::len), Some(6));
    assert_eq!(doc["count"], 6);
    assert!(doc["error"].as_str().unwrap().contains("budget of 6"));
    assert_eq!(doc["vertices"].as_array().map(Vec::len), Some(0));
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(figure.contains("proximity probing stopped: no answer within the budget of 6"));
    assert!(figure.contains("#4a7fb5"), "the p-disks are drawn");
    assert!(figure.contains("#e67e22"), "∂R is drawn");
    assert!(
        !figure.contains("#c0392b"),
        "no polygon, and no probe read inside"
    );
}

/// The shipped pentagon at its file pose, in the default disk: the run's last vertex is placed
/// from a confirmed line and two p-disks far from the line's members, which once put it 1.6e-9
/// inside a probe disk and stopped the run. The answer is checked against the part file's own
/// vertices.
#[test]
fn sense_probe_reconstructs_random_convex_a() {
    let out = tabletop(&[
        "sense",
        "probe",
        "--part",
        "worlds/parts.toml#random_convex_a",
        "--json",
    ]);
    assert_exit(&out, 0);
    let doc = json_of(&out);
    let truth = [
        [-29.5, -22.2],
        [17.0, -19.3],
        [22.5, -14.5],
        [16.8, 18.6],
        [-23.8, 9.7],
    ];
    let got: Vec<[f64; 2]> = doc["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()])
        .collect();
    assert_eq!(got.len(), 5, "{got:?}");
    // 1e-7 of the part's size (its bounding box diagonal, about 67).
    for t in truth {
        let near = got
            .iter()
            .map(|g| (g[0] - t[0]).hypot(g[1] - t[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            near < 1e-7 * 67.0,
            "vertex {t:?}: nearest answer {near:e} away"
        );
    }
    // n = 5 with two acute angles, at (-29.5, -22.2) and (16.8, 18.6): 3.5n + k + 2 = 21.5.
    let count = doc["count"].as_u64().unwrap() as f64;
    assert!(count <= 21.5, "{count} probes");
    for p in doc["probes"].as_array().unwrap() {
        assert!(p["reading"].as_f64().unwrap() >= 0.0, "a probe inside: {p}");
    }
}

#[test]
fn sense_probe_draws_the_figure_under_way() {
    let dir = scratch("figure_at");
    let (mid, end) = (dir.join("mid.svg"), dir.join("end.svg"));
    let args = |svg: &std::path::Path, at: Option<&str>| {
        let mut a = vec![
            "sense",
            "probe",
            "--part",
            "worlds/parts.toml#random_convex_b",
            "--pose",
            "0,0,20deg",
            "--json",
            "--svg",
        ];
        a.push(svg.to_str().unwrap());
        if let Some(n) = at {
            a.extend(["--figure-at", n]);
        }
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let run = |a: Vec<String>| {
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        let out = tabletop(&refs);
        assert_exit(&out, 0);
        json_of(&out)
    };
    let with = run(args(&mid, Some("9")));
    let without = run(args(&end, None));
    assert_eq!(with["probes"], without["probes"]);
    assert_eq!(with["vertices"], without["vertices"]);
    let (m, e) = (
        std::fs::read_to_string(&mid).unwrap(),
        std::fs::read_to_string(&end).unwrap(),
    );
    assert!(m.contains("drawn after probe 9") && !e.contains("drawn after"));
    assert!(m.contains("#e67e22"), "∂R is drawn");
    let dashed = |s: &str| s.matches("stroke-dasharray").count();
    assert!(
        dashed(&m) < dashed(&e),
        "{} p-disks under way, {} at the end",
        dashed(&m),
        dashed(&e)
    );
}

//! Caging transport through the scenario runner: what `/cage` records is checked against values
//! recomputed from the logged robot centres and against the closed form of a convex part's
//! coverage diameter (its minimum width); a cage whose gaps may open far beyond `φ_cov` lets a
//! pushed part out, and that run faults with exit 1 and a complete log.

use super::{root, scratch, tabletop};
use serde_json::Value;
use tabletop::geometry::Point;
use tabletop::log::decode_all;
use tabletop::scenario::{load_scenario, run_scenario, Action, RunOptions};

fn json_messages(log: &std::path::Path, topic: &str) -> Vec<Value> {
    decode_all(log)
        .unwrap()
        .into_iter()
        .filter(|m| m.topic == topic)
        .map(|m| serde_json::from_str(&m.text).unwrap())
        .collect()
}

fn pt_of(v: &Value) -> Point {
    Point::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn cage_log_matches_gaps_recomputed_from_the_robots_and_the_min_width() {
    let sc = load_scenario(&root().join("scenarios/cage_s_convex.toml")).unwrap();
    let dir = scratch("cage-log");
    let report = run_scenario(&sc, &RunOptions { log_dir: dir }, None).unwrap();
    assert!(report.passed, "{:?}", report.expectations);
    let part = &sc.placements[0];
    let poly = &sc.world.part(&part.part).unwrap().polygon;
    let width = tabletop::geometry::ConvexPolygon::new(poly.vertices().to_vec())
        .unwrap()
        .min_width()
        .0;
    let msgs = json_messages(&report.log, "/cage");
    let steps = report.steps as usize;
    assert!(
        msgs.len() >= steps / sc.log_every as usize,
        "{} messages",
        msgs.len()
    );
    assert_eq!(msgs.len(), report.cages[0].frames.len());
    let mut first: Option<Point> = None;
    let mut last = Point::origin();
    for m in &msgs {
        let phi = m["phi_cov"].as_f64().unwrap();
        assert!(
            (phi - width).abs() < 1e-9,
            "φ_cov {phi} vs min width {width}"
        );
        let r = m["radius"].as_f64().unwrap();
        let robots: Vec<Point> = m["robots"].as_array().unwrap().iter().map(pt_of).collect();
        assert!((6..=10).contains(&robots.len()), "{} robots", robots.len());
        let k = robots.len();
        let gap = (0..k)
            .map(|i| (robots[(i + 1) % k] - robots[i]).norm() - 2.0 * r)
            .fold(f64::NEG_INFINITY, f64::max);
        let logged = m["max_gap"].as_f64().unwrap();
        assert!((gap - logged).abs() < 1e-9, "gap {gap} vs logged {logged}");
        assert!((m["margin"].as_f64().unwrap() - (phi - gap)).abs() < 1e-9);
        assert!(gap < phi && !m["released"].as_bool().unwrap());
        let centre = Point::from(
            robots
                .iter()
                .map(|p| p.coords)
                .sum::<tabletop::geometry::Vector>()
                / k as f64,
        );
        first.get_or_insert(centre);
        last = centre;
    }
    // The ring went along the S: its centre ends near the last waypoint, far from the start.
    let Some(Action::Transport { path, .. }) = sc
        .timeline
        .iter()
        .find(|a| matches!(a, Action::Transport { .. }))
    else {
        panic!("the scenario transports");
    };
    let goal = *path.last().unwrap();
    assert!((first.unwrap() - last).norm() > 150.0);
    assert!((last - goal).norm() < 30.0, "ring centre {last:?}");
    let (_, end) = &report.final_poses[0];
    let com = poly.transformed(end).centroid();
    assert!((com - goal).norm() <= 3.0, "centre of mass {com:?}");
    // The robots are drawn on /scene, once formed and at every logged step.
    let drawn = decode_all(&report.log)
        .unwrap()
        .into_iter()
        .filter(|m| m.topic == "/scene" && m.text.contains("cage/random_convex_a"))
        .count();
    assert_eq!(drawn, msgs.len() + 1);
}

#[test]
fn a_cage_allowed_gaps_far_above_phi_cov_lets_a_pushed_part_escape_and_the_run_faults() {
    let dir = scratch("cage-escape");
    let parts = root().join("worlds/parts.toml");
    std::fs::write(
        dir.join("sloppy.toml"),
        format!(
            "[world]\nname = \"sloppy\"\nparts_from = [{:?}]\n[table]\nfriction = 0.3\n\
             [robots]\nradius = 6.0\nspeed_error = 0.6\nmax_delay = 1.0\n",
            parts.display().to_string()
        ),
    )
    .unwrap();
    let scenario = dir.join("escape.toml");
    std::fs::write(
        &scenario,
        "[scenario]\nworld = \"sloppy.toml\"\nseed = 1\nduration = 20.0\n\
         [[place]]\npart = \"rectangle\"\npose = [0, 0, 0]\n\
         [[step]]\naction = \"form_cage\"\npart = \"rectangle\"\nclearance = 4.0\n\
         [[step]]\naction = \"push\"\npart = \"rectangle\"\ndirection = \"90deg\"\nacceleration = 4000.0\n\
         [[step]]\naction = \"transport\"\npart = \"rectangle\"\nspeed = 80.0\n\
         path = [[100, 40], [200, -40], [300, 40]]\ngap_ratio = 3.0\n\
         [[expect]]\nkind = \"no_escape\"\npart = \"rectangle\"\n",
    )
    .unwrap();
    let logs = dir.join("logs");
    let out = tabletop(&[
        "run",
        "--json",
        scenario.to_str().unwrap(),
        "--log-dir",
        logs.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["scenarios"][0];
    assert_eq!(s["passed"], false);
    let ex = s["expectations"].as_array().unwrap();
    assert!(ex
        .iter()
        .any(|e| e["what"].as_str().unwrap().contains("never escapes") && e["passed"] == false));
    let fault = ex
        .iter()
        .find(|e| e["what"] == "the run completes without a fault")
        .expect("a fault expectation");
    assert!(fault["detail"]
        .as_str()
        .unwrap()
        .contains("escaped its cage"));
    // The log is complete: its summary reads, the error event is there, and the last cage record
    // shows the part outside, through a gap wider than φ_cov (recomputed from the robots).
    let log = logs.join("escape.mcap");
    let summary = tabletop::log::summarize(&log).unwrap();
    assert_eq!(summary.expectations.len(), ex.len());
    let all = decode_all(&log).unwrap();
    assert!(all
        .iter()
        .any(|m| m.topic == "/events" && m.text.contains("Error") && m.text.contains("escaped")));
    let cage = json_messages(&log, "/cage");
    let end = cage.last().unwrap();
    assert_eq!(end["released"], true);
    let r = end["radius"].as_f64().unwrap();
    let robots: Vec<Point> = end["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(pt_of)
        .collect();
    let k = robots.len();
    let widest = (0..k)
        .map(|i| (robots[(i + 1) % k] - robots[i]).norm() - 2.0 * r)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(widest > end["phi_cov"].as_f64().unwrap(), "{end}");
}

#[test]
fn cage_snapshots_are_drawn_from_a_real_run() {
    let dir = scratch("cage-render");
    let svg = dir.join("s.svg");
    let out = tabletop(&[
        "render",
        "scenarios/cage_s_nonconvex.toml",
        "--run",
        "--snapshots",
        "3",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text.matches("t = ").count(), 3);
    assert!(text.contains("l_bracket"));
    let out = tabletop(&[
        "render",
        "scenarios/corner_drop.toml",
        "--run",
        "--snapshots",
        "3",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("forms no cage")
            || String::from_utf8_lossy(&out.stderr).contains("forms no cage")
    );
}

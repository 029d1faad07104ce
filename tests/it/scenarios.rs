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

/// probe_corner draws Fig. 1 of Adler et al. on /scene under `probe/finger/fig1`: ∂R as line
/// strips, the query points, the open cp-disks, and a caption naming the probe count. ∂R holds
/// the part inside it, so no point of it is inside the part (judged by the true polygon at its
/// final pose, which the probe does not move), and neither is a query point.
#[test]
fn the_probe_scenario_draws_r_and_q_clear_of_the_part() {
    use tabletop::log::{read_messages, Body};
    let sc = load_scenario(&root().join("scenarios/probe_corner.toml")).unwrap();
    let report = run_scenario(
        &sc,
        &RunOptions {
            log_dir: scratch("probe-fig1"),
        },
        None,
    )
    .unwrap();
    assert!(report.passed, "{:?}", report.expectations);
    let (name, pose) = &report.final_poses[0];
    let part = sc.world.part(name).unwrap().polygon.transformed(pose);
    let fig = read_messages(&report.log)
        .unwrap()
        .into_iter()
        .find_map(|m| match m.body {
            Body::SceneUpdate(u) => u.entities.into_iter().find(|e| e.id == "probe/finger/fig1"),
            _ => None,
        })
        .expect("a fig1 entity on /scene");
    let caption = &fig.texts[0].text;
    assert!(caption.starts_with("R and Q after "), "{caption}");
    // ∂R: the strips drawn in the region's colour (the supporting lines are black).
    let region: Vec<_> = fig
        .lines
        .iter()
        .filter(|l| l.color.as_ref().is_some_and(|c| c.r > 0.8 && c.g < 0.6))
        .collect();
    assert!(!region.is_empty(), "no ∂R drawn");
    let tol = 1e-6 * part.boundary_distance(&part.centroid()).max(1.0);
    let mut checked = 0;
    for l in &region {
        for q in &l.points {
            let q = tabletop::geometry::Point::new(q.x, q.y);
            assert!(
                !part.contains(&q) || part.boundary_distance(&q) <= tol,
                "∂R point {q} inside the part"
            );
            checked += 1;
        }
    }
    // Query points: filled (Q*) as cylinders, Q as outlines; every cylinder's centre.
    for c in &fig.cylinders {
        let p = c.pose.as_ref().unwrap().position.as_ref().unwrap();
        let q = tabletop::geometry::Point::new(p.x, p.y);
        assert!(
            !part.contains(&q) || part.boundary_distance(&q) <= tol,
            "filled point {q} inside the part"
        );
    }
    assert!(checked >= 10, "{checked} points of ∂R");
}

//! End to end for point sampling (Jia & Erdmann 1994, §3): an L bracket dropped into the corner
//! from random poses; every drop that comes to rest in an analytic stable pose must be identified
//! by detectors at the sample points of those poses. With Coulomb support friction some drops
//! stop off every analytic pose (held near a potential maximum); they are counted, not judged.

use super::{root, scratch};
use tabletop::log::{read_messages, Body};
use tabletop::scenario::{load_scenario, run_scenario, RunOptions};

/// The detector readings a run logged on `/detectors`, and the detector discs it drew on
/// `/scene` (id, filled), in log order.
type Logged = (Vec<serde_json::Value>, Vec<(String, bool)>);

fn logged_detectors(log: &std::path::Path) -> Logged {
    let mut readings = Vec::new();
    let mut discs = Vec::new();
    for m in read_messages(log).unwrap() {
        match (&m.topic[..], m.body) {
            ("/detectors", Body::Json(v)) => {
                assert_eq!(m.schema, "tabletop.DetectorReading");
                readings.push(v);
            }
            ("/scene", Body::SceneUpdate(u)) => {
                for e in u.entities {
                    if e.id.starts_with("detector/") {
                        // Filled discs are cylinders; outlines are line strips.
                        discs.push((e.id.clone(), !e.cylinders.is_empty()));
                    }
                }
            }
            _ => {}
        }
    }
    (readings, discs)
}

#[test]
fn detectors_identify_the_resting_pose_in_100_drops() {
    let base = load_scenario(&root().join("scenarios/corner_detectors.toml")).unwrap();
    let dir = scratch("identify");
    let (mut identified, mut off_pose) = (0, 0);
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..300 {
        if identified == 100 {
            break;
        }
        let mut sc = base.clone();
        sc.seed = seed;
        sc.name = format!("drop{seed}");
        let r = run_scenario(
            &sc,
            &RunOptions {
                log_dir: dir.clone(),
            },
            None,
        )
        .unwrap();
        let id = r
            .expectations
            .iter()
            .find(|e| e.what.starts_with("point detectors identify"))
            .expect("the identification ran");
        if id.detail.contains("off every analytic pose") {
            off_pose += 1;
            continue;
        }
        assert!(id.passed, "seed {seed}: {}", id.detail);
        if identified % 20 == 0 {
            // Each detector's reading is logged and drawn; oracle: exact point-in-polygon on
            // the part at its final pose.
            let (name, pose) = &r.final_poses[0];
            let part = sc.world.parts.iter().find(|p| &p.name == name).unwrap();
            let at_rest = part.polygon.transformed(pose);
            let (readings, discs) = logged_detectors(&r.log);
            assert!(!readings.is_empty());
            assert_eq!(readings.len(), discs.len());
            for (k, (v, (id, filled))) in readings.iter().zip(&discs).enumerate() {
                let name = format!("l_bracket/p{k}");
                assert_eq!(v["detector"], name.as_str());
                assert_eq!(id, &format!("detector/{name}"));
                let q = tabletop::geometry::pt(
                    v["point"][0].as_f64().unwrap(),
                    v["point"][1].as_f64().unwrap(),
                );
                let covered = at_rest.contains(&q);
                assert_eq!(v["covered"], covered, "seed {seed} detector {k}");
                assert_eq!(*filled, covered, "seed {seed} detector {k} drawn");
            }
        }
        identified += 1;
        seen.insert(id.detail.clone());
    }
    println!("identified {identified} drops; {off_pose} rested off every analytic pose");
    assert_eq!(
        identified, 100,
        "too many drops rested off the analytic poses ({off_pose})"
    );
    // The drops reach more than one pose, so the detectors really discriminate.
    assert!(seen.len() >= 2, "{seen:?}");
}

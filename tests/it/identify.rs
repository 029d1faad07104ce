//! End to end for point sampling (Jia & Erdmann 1994, §3): an L bracket dropped into the corner
//! from random poses; every drop that comes to rest in an analytic stable pose must be identified
//! by detectors at the sample points of those poses. With Coulomb support friction some drops
//! stop off every analytic pose (held near a potential maximum); they are counted, not judged.

use super::{root, scratch};
use tabletop::scenario::{load_scenario, run_scenario, RunOptions};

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

//! The shipped fence feeder is the planner's design: `worlds/feeder.toml`'s fences are the
//! segments of `plan_fence_feeder` for the rectangle, and `scenarios/feeder_rectangle.toml`
//! expects the plan's final orientation. (The scenario itself runs with every other scenario.)

use super::root;
use tabletop::feeding::{plan_fence_feeder, FeederConfig};
use tabletop::scenario::{load_scenario, load_world, Expectation};

#[test]
fn the_feeder_world_is_the_planned_design() {
    let world = load_world(&root().join("worlds/feeder.toml")).unwrap();
    let part = &world.part("rectangle").unwrap().polygon;
    let plan = plan_fence_feeder(part, &FeederConfig::default()).unwrap();
    let segments = plan.segments(200.0, 70.0, 100.0, 60.0);
    assert_eq!(world.fences.len(), segments.len());
    for (f, [a, b]) in world.fences.iter().zip(&segments) {
        // The working face is on the fence's left, so a fence may run either way along its
        // segment.
        let same = (f.from - a).norm().max((f.to - b).norm());
        let flipped = (f.from - b).norm().max((f.to - a).norm());
        assert!(same.min(flipped) < 1e-3, "{}: {same} / {flipped}", f.name);
    }
    // Every belt orientation leaves in the plan's final orientation (mod the push function's
    // symmetry), and the scenario expects exactly that.
    let sc = load_scenario(&root().join("scenarios/feeder_rectangle.toml")).unwrap();
    let mut expected = 0;
    for e in &sc.expectations {
        if let Expectation::Orientation {
            theta, symmetry, ..
        } = e
        {
            let period = *symmetry;
            let d = (theta - plan.final_theta).rem_euclid(period);
            assert!(d.min(period - d) < 1e-9, "{theta} vs {}", plan.final_theta);
            expected += 1;
        }
    }
    assert_eq!(expected, 4);
    for k in 0..360 {
        let out = plan.apply((k as f64).to_radians());
        assert!(plan
            .final_thetas
            .iter()
            .any(|t| tabletop::geometry::angle_diff(*t, out).abs() < 1e-9));
    }
}

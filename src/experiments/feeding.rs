//! Experiments of this area, analytic only: how many stable poses random parts have in the fence
//! corner (Jia & Erdmann 1994, §3.1, Fig. 7 shows a part with 12) and against one fence
//! (Goldberg 1993), how large their basins are, and how many conveyor fences orient them
//! (Berretty et al. 2001). The Rapier drop experiment `feeding-corner` is built on the simulator.

use super::{parallel, ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::feeding::{
    corner_stable_poses, fence_stable_poses, plan_fence_feeder, FeederConfig, FeedingError,
};
use crate::geometry::{random, Polygon};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![
        ExperimentSpec {
            name: "feeding-stable-counts",
            about: "analytic stable poses of random parts in the fence corner (β = 45°) and against one fence",
            run: stable_counts,
        },
        ExperimentSpec {
            name: "feeding-fence-design",
            about: "fewest conveyor fences (10°-80°, 1° grid) that leave random parts in one orientation",
            run: fence_design,
        },
    ]
}

/// The random part sources: the paper's §2.3 generators and star-shaped non-convex parts.
const SOURCES: [(&str, usize); 8] = [
    ("10 sq.", 10),
    ("20 sq.", 20),
    ("10 circle", 10),
    ("20 circle", 20),
    ("cir. march 3-15", 0),
    ("star 8", 8),
    ("star 16", 16),
    ("star 32", 32),
];

fn draw(rng: &mut ChaCha8Rng, source: &str, n: usize) -> Polygon {
    use rand::Rng;
    if source.ends_with("sq.") {
        random::hull_of_points_in_square(rng, n, 2.0)
            .polygon()
            .clone()
    } else if source.ends_with("circle") {
        random::hull_of_points_in_disc(rng, n, 1.0)
            .polygon()
            .clone()
    } else if source.starts_with("cir.") {
        let k = rng.random_range(3..=15);
        random::circular_march(rng, k, 1.0).polygon().clone()
    } else {
        random::star_polygon(rng, n, 0.4, 1.0)
    }
}

fn stable_counts(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let trials = p.trials.unwrap_or(1000);
    if trials == 0 {
        return Err(ExperimentError::Input("--trials must be at least 1".into()));
    }
    // Part `t` of source `k` is trial `k · trials + t`, drawn from its own stream.
    let outs: Vec<(usize, usize, usize, f64)> = parallel::trials(SOURCES.len() * trials, |j| {
        let (k, t) = (j / trials, j % trials);
        let (source, n) = SOURCES[k];
        let mut rng =
            ChaCha8Rng::seed_from_u64(parallel::trial_seed(p.seed, &[k as u64, t as u64]));
        let part = draw(&mut rng, source, n);
        let c = corner_stable_poses(&part, std::f64::consts::FRAC_PI_4)
            .map_err(|e| ExperimentError::Internal(e.to_string()))?;
        let f = fence_stable_poses(&part, std::f64::consts::FRAC_PI_2)
            .map_err(|e| ExperimentError::Internal(e.to_string()))?;
        let share = c
            .poses
            .iter()
            .map(|q| q.basin.fraction())
            .fold(0.0, f64::max);
        Ok((
            c.poses.len(),
            f.poses.len(),
            part.convex_hull().len(),
            share,
        ))
    })?;
    let mut rows = Vec::new();
    for (k, (source, _)) in SOURCES.into_iter().enumerate() {
        let mine = &outs[k * trials..(k + 1) * trials];
        let corner: Vec<usize> = mine.iter().map(|o| o.0).collect();
        let fence: Vec<usize> = mine.iter().map(|o| o.1).collect();
        let hull: f64 = mine.iter().map(|o| o.2 as f64).sum();
        let share: f64 = mine.iter().map(|o| o.3).sum();
        let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len() as f64;
        rows.push(json!({
            "source": source,
            "trials": trials,
            "hull vertices": hull / trials as f64,
            "corner poses mean": mean(&corner),
            "corner poses min": corner.iter().min(),
            "corner poses max": corner.iter().max(),
            "largest basin share": share / trials as f64,
            "fence poses mean": mean(&fence),
            "fence poses max": fence.iter().max(),
        }));
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            "corner: fences y = 0 and x = 0, push along −(cos 45°, sin 45°); fence: y = 0, push along −y".into(),
            "largest basin share: mean over parts of the largest fraction of initial orientations ending in one pose".into(),
            "every pose is a strict local minimum of the exact potential; counts include congruent poses".into(),
        ],
    })
}

fn fence_design(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let trials = p.trials.unwrap_or(20);
    if trials == 0 {
        return Err(ExperimentError::Input("--trials must be at least 1".into()));
    }
    let cfg = FeederConfig::default();
    let sources = [SOURCES[0], SOURCES[2], SOURCES[4], SOURCES[5]];
    // Part `t` of source `k` is trial `k · trials + t`: its plan's (fences, margin, classes),
    // or `None` when no plan exists.
    let outs: Vec<Option<(usize, f64, usize)>> = parallel::trials(sources.len() * trials, |j| {
        let (k, t) = (j / trials, j % trials);
        let (source, n) = sources[k];
        let mut rng =
            ChaCha8Rng::seed_from_u64(parallel::trial_seed(p.seed, &[k as u64, t as u64]));
        let part = draw(&mut rng, source, n);
        match plan_fence_feeder(&part, &cfg) {
            // An unbounded margin counts as π.
            Ok(plan) => Ok(Some((
                plan.fences.len(),
                if plan.margin.is_finite() {
                    plan.margin
                } else {
                    std::f64::consts::PI
                },
                plan.classes,
            ))),
            Err(FeedingError::NoFencePlan { .. }) => Ok(None),
            Err(e) => Err(ExperimentError::Internal(e.to_string())),
        }
    })?;
    let mut rows = Vec::new();
    for (k, (source, _)) in sources.into_iter().enumerate() {
        let mine = &outs[k * trials..(k + 1) * trials];
        let planned: Vec<(usize, f64, usize)> = mine.iter().flatten().copied().collect();
        let failed = mine.len() - planned.len();
        let lengths: Vec<usize> = planned.iter().map(|o| o.0).collect();
        let margins: f64 = planned.iter().map(|o| o.1).sum();
        let classes: f64 = planned.iter().map(|o| o.2 as f64).sum();
        let k = lengths.len().max(1) as f64;
        rows.push(json!({
            "source": source,
            "trials": trials,
            "planned": lengths.len(),
            "no plan": failed,
            "stable edge classes mean": classes / k,
            "fences mean": lengths.iter().sum::<usize>() as f64 / k,
            "fences max": lengths.iter().max(),
            "margin mean (deg)": (margins / k).to_degrees(),
        }));
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            "belt along +x; fences alternate sides at 10°-80° to the belt on a 1° grid; at most 10 fences".into(),
            "margin: smallest angular distance of a predicted contact direction to a basin end".into(),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn experiments_run_and_keep_their_columns() {
        let p = ExperimentParams {
            trials: Some(5),
            seed: 3,
            site_ratio: None,
            parts_file: None,
            exact_budget: None,
        };
        let r = stable_counts(&p).unwrap();
        assert_eq!(r.rows.len(), SOURCES.len());
        for row in &r.rows {
            assert!(row["corner poses min"].as_u64().unwrap() >= 1);
            assert!(row["largest basin share"].as_f64().unwrap() <= 1.0);
        }
        let r = fence_design(&ExperimentParams {
            trials: Some(2),
            ..p
        })
        .unwrap();
        assert_eq!(r.rows.len(), 4);
    }
}

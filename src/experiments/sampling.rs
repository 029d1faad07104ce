//! Experiments of sensing by point sampling (Jia & Erdmann 1994, §3.6, Tables 4 and 5, Fig. 8).
//!
//! Scenes follow §3.6.1: polygons are cycles of a random walk on an arrangement of 100 random
//! lines, scaled to a perimeter and placed "uniformly" in a square (orientation uniform, then
//! position uniform among those that keep the polygon inside). The square is 1000 units wide in
//! the sparse tests (Table 4) and 250 in the dense ones (Table 5). Sample points keep a clearance
//! of 0.5 units from every boundary (the paper dropped regions below an unstated area instead).

use super::{parallel, ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::geometry::Polygon;
use crate::sensing::sampling::scenes::{
    diameter, scaled_to_perimeter, uniform_pose_in_square, LineArrangement,
};
use crate::sensing::sampling::{ceil_log2, fig8_lower, fig8_upper, plan_sampling, SamplingOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![
        ExperimentSpec {
            name: "sampling-sparse",
            about: "Jia & Erdmann 1994 Table 4: sample points for 50-100 sparse random polygons/poses",
            run: sparse,
        },
        ExperimentSpec {
            name: "sampling-dense",
            about: "Jia & Erdmann 1994 Table 5: sample points for densely overlapping polygons/poses",
            run: dense,
        },
        ExperimentSpec {
            name: "sampling-fig8",
            about: "Jia & Erdmann 1994 Fig. 8: constructions whose minimum region basis is ⌈log n⌉ and n−1",
            run: fig8,
        },
    ]
}

/// Side of the sparse square (world units); the dense square is a quarter of it.
const SIDE: f64 = 1000.0;
/// Clearance of every sample point (world units).
const CLEARANCE: f64 = 0.5;
/// Default node budget of the exact minimum a scene (`--exact-budget`).
const EXACT_BUDGET: u64 = 300_000;

/// One test group of a table: how the polygons are drawn, and the paper's rows.
struct Group {
    label: &'static str,
    side: f64,
    /// `Some(p)`: poses of one polygon of perimeter `p`; `None`: distinct polygons.
    single: Option<f64>,
    /// Perimeter range of distinct polygons.
    perimeters: (f64, f64),
    /// `(polys, paper regions, paper sampling points)`.
    paper: &'static [(usize, usize, usize)],
}

const TABLE4: [Group; 2] = [
    Group {
        label: "a",
        side: SIDE,
        single: None,
        perimeters: (SIDE / 4.0, 3.0 * SIDE / 4.0),
        paper: &[
            (50, 320, 31),
            (60, 500, 37),
            (70, 594, 41),
            (80, 783, 46),
            (90, 973, 47),
            (100, 1422, 51),
        ],
    },
    Group {
        label: "b",
        side: SIDE,
        single: Some(5.0 * SIDE / 8.0),
        perimeters: (0.0, 0.0),
        paper: &[
            (50, 362, 36),
            (60, 609, 34),
            (70, 741, 34),
            (80, 1061, 39),
            (90, 1125, 49),
            (100, 1643, 61),
        ],
    },
];

const TABLE5: [Group; 2] = [
    Group {
        label: "c",
        side: SIDE / 4.0,
        single: None,
        perimeters: (SIDE / 8.0, SIDE / 2.0),
        paper: &[
            (25, 776, 8),
            (30, 998, 8),
            (35, 1270, 12),
            (40, 1759, 12),
            (45, 2153, 11),
            (50, 2678, 13),
        ],
    },
    Group {
        label: "d",
        side: SIDE / 4.0,
        single: Some(5.0 * SIDE / 8.0),
        perimeters: (0.0, 0.0),
        paper: &[
            (10, 264, 4),
            (20, 1121, 7),
            (25, 1781, 6),
            (30, 2796, 7),
            (35, 3655, 9),
            (40, 4995, 9),
        ],
    },
];

/// A random polygon of the line arrangement with at least a random 3–7 corners.
fn walk_polygon(rng: &mut ChaCha8Rng, lines: &LineArrangement) -> Polygon {
    let k = rng.random_range(3..=7);
    lines.random_polygon(rng, k)
}

/// The single polygon of groups (b) and (d): perimeter `5/8` of the sparse square, and fat
/// enough (diameter under 0.9 × the dense square) to fit the dense square at every orientation,
/// as footnote 9 requires.
fn single_polygon(rng: &mut ChaCha8Rng, lines: &LineArrangement, perimeter: f64) -> Polygon {
    loop {
        let p = scaled_to_perimeter(&walk_polygon(rng, lines), perimeter);
        if diameter(&p) < 0.9 * SIDE / 4.0 {
            return p;
        }
    }
}

/// A scene of `n` placed polygons for a group.
fn scene(
    rng: &mut ChaCha8Rng,
    lines: &LineArrangement,
    g: &Group,
    single: &Polygon,
    n: usize,
) -> Vec<Polygon> {
    (0..n)
        .map(|_| loop {
            let shape = match g.single {
                Some(_) => single.clone(),
                None => {
                    let per = rng.random_range(g.perimeters.0..=g.perimeters.1);
                    scaled_to_perimeter(&walk_polygon(rng, lines), per)
                }
            };
            if diameter(&shape) >= g.side {
                continue; // footnote 9: such polygons were avoided
            }
            if let Some(pose) = uniform_pose_in_square(rng, &shape, g.side) {
                break shape.transformed(&pose);
            }
        })
        .collect()
}

fn number(mean: f64, trials: usize) -> Value {
    if trials == 1 {
        json!(mean.round() as i64)
    } else {
        json!((mean * 10.0).round() / 10.0)
    }
}

/// One scene's outcome: its regions, the greedy plan's points and the exact minimum where the
/// search finished within its node cap.
type SceneOutcome = (usize, usize, Option<usize>);

/// Draws one scene of `n` polygons for group `g` from `seed` and plans its sample points,
/// checking the greedy against the exact minimum where that finished (§3.4: within
/// ln⌊n²/4⌋ + 1 < 2 ln n of it). A `budget` of 0 skips the exact search.
fn scene_trial(
    lines: &LineArrangement,
    g: &Group,
    single: &Polygon,
    n: usize,
    seed: u64,
    budget: u64,
) -> Result<SceneOutcome, ExperimentError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let polys = scene(&mut rng, lines, g, single, n);
    let opts = SamplingOptions {
        clearance: CLEARANCE,
        exact_budget: (budget > 0).then_some(budget),
        ..Default::default()
    };
    let r = plan_sampling(&polys, &opts)
        .map_err(|e| ExperimentError::Internal(format!("group {} n = {n}: {e}", g.label)))?;
    let greedy = r.plan.points.len();
    if let Some(m) = r.exact_minimum {
        let bound = ((n * n / 4) as f64).ln() + 1.0;
        if greedy < m || greedy as f64 > bound * m as f64 {
            return Err(ExperimentError::Internal(format!(
                "group {} n = {n}: greedy {greedy} against exact minimum {m} breaks the \
                 ratio bound {bound:.3}",
                g.label
            )));
        }
    }
    Ok((r.regions, greedy, r.exact_minimum))
}

fn run_groups(p: &ExperimentParams, groups: &[Group]) -> Result<ExperimentResult, ExperimentError> {
    let budget = p.exact_budget.unwrap_or(EXACT_BUDGET);
    let trials = p.trials.unwrap_or(1).max(1);
    // The arrangement and the single polygon are the experiment's fixed material, drawn from
    // the seed itself; every scene then comes from its own stream.
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let lines = LineArrangement::random(&mut rng, 100);
    let single = single_polygon(&mut rng, &lines, 5.0 * SIDE / 8.0);
    // Row `r` (group `gi`, its row `ri`, `n` polygons and the paper's two numbers).
    let table: Vec<(usize, usize, usize, usize, usize)> = groups
        .iter()
        .enumerate()
        .flat_map(|(gi, g)| {
            g.paper
                .iter()
                .enumerate()
                .map(move |(ri, &(n, pr, pp))| (gi, ri, n, pr, pp))
        })
        .collect();
    // Scene `t` of row `r` is trial `r · trials + t`.
    let outs: Vec<SceneOutcome> = parallel::trials(table.len() * trials, |j| {
        let (r, t) = (j / trials, j % trials);
        let (gi, ri, n, _, _) = table[r];
        let seed = parallel::trial_seed(p.seed, &[gi as u64, ri as u64, t as u64]);
        scene_trial(&lines, &groups[gi], &single, n, seed, budget)
    })?;
    let mut rows = Vec::new();
    let mut notes = vec![format!(
        "means over {trials} scene(s) a row; clearance {CLEARANCE} units; exact minimum by branch \
         and bound (cap {budget} nodes a scene, `--exact-budget`; 0 skips it): `exact computed` counts the scenes where it \
         finished, `exact minimum` is its mean over those scenes (null if none) and \
         `greedy/exact` the largest ratio among them; paper columns from the paper's table"
    )];
    let mut worst: Option<(f64, &str, usize)> = None;
    let (mut computed, mut total) = (0, 0);
    for (r, &(gi, _, n, paper_regions, paper_points)) in table.iter().enumerate() {
        let g = &groups[gi];
        let mine = &outs[r * trials..(r + 1) * trials];
        let exact: Vec<(usize, usize)> = mine
            .iter()
            .filter_map(|&(_, greedy, m)| m.map(|m| (greedy, m)))
            .collect();
        let t = trials as f64;
        let k = exact.len();
        computed += k;
        total += trials;
        let ratio = exact
            .iter()
            .map(|&(gr, m)| gr as f64 / m as f64)
            .fold(None, |a: Option<f64>, r| Some(a.map_or(r, |a| a.max(r))));
        if let Some(r) = ratio {
            if worst.is_none_or(|w| r > w.0) {
                worst = Some((r, g.label, n));
            }
        }
        let regions: usize = mine.iter().map(|o| o.0).sum();
        let points: usize = mine.iter().map(|o| o.1).sum();
        let exact_mean = (k > 0).then(|| exact.iter().map(|e| e.1 as f64).sum::<f64>() / k as f64);
        rows.push(json!({
            "group": g.label,
            "polys": n,
            "regions": number(regions as f64 / t, trials),
            "sampling points": number(points as f64 / t, trials),
            "lower bound": ceil_log2(n),
            "exact minimum": exact_mean.map(|m| number(m, k)),
            "exact computed": format!("{k}/{trials}"),
            "greedy/exact": ratio.map(|r| (r * 1000.0).round() / 1000.0),
            "paper regions": paper_regions,
            "paper sampling points": paper_points,
        }));
    }
    notes.push(format!(
        "exact minimum computed in {computed} of {total} scenes"
    ));
    if let Some((r, label, n)) = worst {
        notes.push(format!(
            "largest greedy / exact ratio where computed: {r:.3} (group {label}, {n} polys)"
        ));
    }
    Ok(ExperimentResult { rows, notes })
}

fn sparse(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    run_groups(p, &TABLE4)
}

fn dense(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    run_groups(p, &TABLE5)
}

/// A Fig. 8 construction: its `n` polygons.
type Construction = fn(usize) -> Vec<Polygon>;

fn fig8(_p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    // One construction and size a trial (no randomness: the same on every shard).
    let cases: Vec<(&str, Construction, usize)> = [
        ("a", fig8_lower as Construction, 32usize),
        ("b", fig8_upper as Construction, 16usize),
    ]
    .into_iter()
    .flat_map(|(label, build, max_n)| (2..=max_n).map(move |n| (label, build, n)))
    .collect();
    let outs: Vec<(usize, usize, Option<usize>)> = parallel::trials(cases.len(), |j| {
        let (label, build, n) = cases[j];
        let opts = SamplingOptions {
            exact_budget: Some(1 << 22),
            ..Default::default()
        };
        let r = plan_sampling(&build(n), &opts)
            .map_err(|e| ExperimentError::Internal(format!("Fig. 8({label}) n = {n}: {e}")))?;
        Ok((r.regions, r.plan.points.len(), r.exact_minimum))
    })?;
    let rows = cases
        .iter()
        .zip(outs)
        .map(|(&(label, _, n), (regions, greedy, exact))| {
            json!({
                "construction": label,
                "polys": n,
                "regions": regions,
                "lower bound": ceil_log2(n),
                "upper bound": n - 1,
                "greedy": greedy,
                "exact minimum": exact,
            })
        })
        .collect();
    Ok(ExperimentResult {
        rows,
        notes: vec!["(a) should reach ⌈log₂ n⌉ and (b) n − 1 exactly (Lemma 1 is tight)".into()],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 5(d) scenes (20 and 25 poses of one polygon in the dense square): the exact minimum
    /// finishes within the experiments' cap on every scene, and the greedy stays within §3.4's
    /// `2 ln n` of it and Lemma 1's bounds hold.
    #[test]
    fn dense_poses_have_an_exact_minimum_within_the_greedy_ratio() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let lines = LineArrangement::random(&mut rng, 100);
        let single = single_polygon(&mut rng, &lines, 5.0 * SIDE / 8.0);
        let g = &TABLE5[1];
        for n in [20, 25] {
            for t in 0..3 {
                let seed = parallel::trial_seed(11, &[1, n as u64, t]);
                let (_, greedy, exact) =
                    scene_trial(&lines, g, &single, n, seed, EXACT_BUDGET).unwrap();
                let exact = exact.unwrap_or_else(|| panic!("n = {n}: exact minimum not computed"));
                assert!(exact >= ceil_log2(n) && exact < n, "n = {n}: {exact}");
                assert!(greedy >= exact, "n = {n}: greedy {greedy} < exact {exact}");
                assert!(
                    greedy as f64 <= 2.0 * (n as f64).ln() * exact as f64,
                    "n = {n}: greedy {greedy}, exact {exact}"
                );
            }
        }
    }
}

//! Fence feeders: fixed fences across a conveyor that leave every part in one orientation
//! (Peshkin & Sanderson 1988, "Planning robotic manipulation strategies for workpieces that slide";
//! Berretty, Goldberg, Overmars & van der Stappen 2001, "Computing fence designs for orienting
//! parts"), planned on Goldberg's push function.
//!
//! # Model
//!
//! The belt moves along world `+x`; its left edge is at `y = +W/2`, its right edge at `y = −W/2`.
//! A fence is a straight segment mounted on one edge and reaching diagonally downstream across the
//! belt, at angle `α` to the belt direction: a *left* fence runs along `(cos α, −sin α)`, a *right*
//! fence along `(cos α, sin α)`. Fences alternate sides, so a part leaving the end of one fence
//! meets the next. The belt drags the part into the fence; as in Berretty et al. the fence acts as
//! a frictionless push along its inward normal, so the part ends in the push function's stable
//! orientation for that fence (see [`super::fence_stable_poses`]), with inward normal angle
//! `ψ = −π/2 − α` (left) or `ψ = π/2 + α` (right). Assumptions: each fence is long enough for
//! the part to finish turning, the part keeps its orientation between fences (the belt only
//! translates it), and `α` is limited to `[α_min, α_max]` (default 10°–80°): a flatter fence
//! does not turn the part before it slides off, a steeper one stops it.
//!
//! # Search
//!
//! After the first fence the part is in one of the stable orientations of that fence (every stable
//! edge has a basin of positive width). A state is the side and angle of the last fence and the
//! set of stable edges the part may rest on; the next fence at `ψ'` maps edge `j` (contact
//! direction `ν_j` in the part's frame) to the stable edge whose basin contains
//! `ψ' − ψ + ν_j`. Breadth-first search over a grid of fence angles finds the fewest fences whose
//! composition collapses the set to one edge, up to the push function's period (two edges related
//! by the radius function's rotational symmetry cannot be told apart by pushing; Goldberg 1993).
//! Among the shortest plans it keeps the one with the largest margin: the smallest angular distance
//! between a predicted contact direction and a basin end over all its fences (maximin over
//! first-visit paths, level by level).

use super::error::FeedingError;
use super::hull::PushHull;
use super::radius::RadiusFunction;
use crate::geometry::{wrap_angle, Point, Polygon};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::{FRAC_PI_2, PI};

/// Which belt edge a fence is mounted on (looking downstream, along `+x`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BeltSide {
    /// The edge at `y = +W/2`.
    Left,
    /// The edge at `y = −W/2`.
    Right,
}

impl BeltSide {
    /// The other side.
    pub fn other(self) -> BeltSide {
        match self {
            BeltSide::Left => BeltSide::Right,
            BeltSide::Right => BeltSide::Left,
        }
    }
}

/// The inward normal angle ψ of a fence at angle `alpha` to the belt on `side` (the push angle
/// of [`super::fence_stable_poses`]).
pub fn fence_push_angle(side: BeltSide, alpha: f64) -> f64 {
    match side {
        BeltSide::Left => -FRAC_PI_2 - alpha,
        BeltSide::Right => FRAC_PI_2 + alpha,
    }
}

/// Search parameters, with documented defaults ([`FeederConfig::default`]).
#[derive(Clone, Debug, PartialEq)]
pub struct FeederConfig {
    /// Smallest fence angle to the belt, radians (default 10°).
    pub alpha_min: f64,
    /// Largest fence angle, radians (default 80°).
    pub alpha_max: f64,
    /// Grid step of fence angles, radians (default 1°).
    pub step: f64,
    /// Longest plan searched (default 10 fences).
    pub max_fences: usize,
    /// Abort when a search level holds more states than this (default 200 000).
    pub max_states: usize,
}

impl Default for FeederConfig {
    fn default() -> Self {
        FeederConfig {
            alpha_min: 10f64.to_radians(),
            alpha_max: 80f64.to_radians(),
            step: 1f64.to_radians(),
            max_fences: 10,
            max_states: 200_000,
        }
    }
}

/// One fence of a plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FenceStep {
    /// The belt edge it is mounted on.
    pub side: BeltSide,
    /// Its angle to the belt direction, radians.
    pub alpha: f64,
    /// Its inward normal angle ψ (world frame).
    pub push_angle: f64,
    /// The part's possible world orientations after this fence, one per class of
    /// push-indistinguishable orientations, sorted, in `[0, 2π)`.
    pub orientations: Vec<f64>,
}

/// A fence design and its prediction.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FencePlan {
    /// The fences in the order the part meets them.
    pub fences: Vec<FenceStep>,
    /// The predicted final orientation in the world frame (belt along `+x`), in `[0, 2π)`.
    pub final_theta: f64,
    /// All final orientations equivalent to it under the push function's symmetry (includes
    /// `final_theta`); a part whose radius function has no symmetry has just one.
    pub final_thetas: Vec<f64>,
    /// The hull edge flush against the last fence (part's own vertex indices).
    pub flush_edge: [usize; 2],
    /// The smallest distance (radians) between a predicted contact direction and a basin end over
    /// all fences after the first: how much orientation error the plan tolerates.
    pub margin: f64,
    /// The number of push-distinguishable stable edges (the push function's period count).
    pub classes: usize,
    #[serde(skip)]
    radius_function: RadiusFunction,
}

impl FencePlan {
    /// The orientation a part starting at world orientation `theta0` leaves in, by composing the
    /// fences' push functions.
    pub fn apply(&self, theta0: f64) -> f64 {
        let mut theta = theta0;
        for f in &self.fences {
            let (i, _) = self.radius_function.settle(f.push_angle + PI - theta);
            theta = wrap_angle(f.push_angle + PI - self.radius_function.minima()[i].0);
        }
        theta
    }

    /// Fence segments for a belt of width `belt_width` centred on `y = 0`: each fence starts on
    /// its edge and reaches across until `opening` (world units, at least the part's width) is
    /// left at the far edge; the first starts at `x = x0`, each next one `spacing` downstream of
    /// the previous fence's end.
    pub fn segments(
        &self,
        belt_width: f64,
        opening: f64,
        x0: f64,
        spacing: f64,
    ) -> Vec<[Point; 2]> {
        let half = 0.5 * belt_width;
        let reach = (belt_width - opening).max(0.0);
        let mut x = x0;
        self.fences
            .iter()
            .map(|f| {
                let len = reach / f.alpha.sin();
                let dx = len * f.alpha.cos();
                let seg = match f.side {
                    BeltSide::Left => [Point::new(x, half), Point::new(x + dx, half - reach)],
                    BeltSide::Right => [Point::new(x, -half), Point::new(x + dx, -half + reach)],
                };
                x += dx + spacing;
                seg
            })
            .collect()
    }
}

type Key = (BeltSide, u32, Vec<u32>);

struct Node {
    margin: f64,
    parent: Option<Key>,
}

/// Plans a fence feeder for `polygon`: the fewest alternating fences (angles on a grid within
/// `config`'s range) whose push functions compose to one final orientation, up to the push
/// function's symmetry. See the module documentation for the model and the search.
///
/// Fails on bad parameters (non-finite, empty range, step not positive) and when no plan of at
/// most `max_fences` fences exists on the grid.
///
/// ```
/// use tabletop::feeding::{plan_fence_feeder, FeederConfig};
/// use tabletop::geometry::{pt, Polygon};
/// let part = Polygon::new(vec![pt(0.0, 0.0), pt(3.0, 0.0), pt(2.5, 1.0), pt(0.0, 1.5)]).unwrap();
/// let plan = plan_fence_feeder(&part, &FeederConfig::default()).unwrap();
/// for k in 0..100 {
///     let out = plan.apply(k as f64 * 0.0628);
///     assert!(plan.final_thetas.iter().any(|t| (t - out).abs() < 1e-9));
/// }
/// ```
pub fn plan_fence_feeder(
    polygon: &Polygon,
    config: &FeederConfig,
) -> Result<FencePlan, FeedingError> {
    let c = config;
    for (what, v) in [
        ("alpha_min", c.alpha_min),
        ("alpha_max", c.alpha_max),
        ("step", c.step),
    ] {
        if !v.is_finite() {
            return Err(FeedingError::FeederParameter(format!(
                "{what} is not finite ({v})"
            )));
        }
    }
    if !(c.alpha_min > 0.0 && c.alpha_min <= c.alpha_max && c.alpha_max < FRAC_PI_2) {
        return Err(FeedingError::FeederParameter(format!(
            "fence angles must satisfy 0 < alpha_min ≤ alpha_max < 90° (got {}°–{}°)",
            c.alpha_min.to_degrees(),
            c.alpha_max.to_degrees()
        )));
    }
    if c.step.is_nan() || c.step <= 0.0 || c.max_fences == 0 {
        return Err(FeedingError::FeederParameter(
            "step must be positive and max_fences at least 1".into(),
        ));
    }
    let count = ((c.alpha_max - c.alpha_min) / c.step + 1e-9).floor() as usize + 1;
    if count > 100_000 {
        return Err(FeedingError::FeederParameter(format!(
            "{count} fence angles is too fine a grid"
        )));
    }
    let alphas: Vec<f64> = (0..count)
        .map(|i| c.alpha_min + i as f64 * c.step)
        .collect();
    let hull = PushHull::new(polygon);
    let rf = RadiusFunction::new(&hull);
    let s = rf.period(1e-9);
    let psi_of = |side: BeltSide, a: u32| fence_push_angle(side, alphas[a as usize]);
    let no_plan = |best: usize| FeedingError::NoFencePlan {
        max_fences: c.max_fences,
        alpha_min_deg: c.alpha_min.to_degrees(),
        alpha_max_deg: c.alpha_max.to_degrees(),
        step_deg: c.step.to_degrees(),
        best,
    };
    let all: Vec<u32> = (0..s as u32).collect();
    let mut levels: Vec<BTreeMap<Key, Node>> = Vec::new();
    let mut first = BTreeMap::new();
    // Prefer fences near the middle of the range when margins tie (the first level ties always).
    let mut order: Vec<u32> = (0..count as u32).collect();
    let mid = 0.5 * (c.alpha_min + c.alpha_max);
    order.sort_by(|&a, &b| {
        (alphas[a as usize] - mid)
            .abs()
            .total_cmp(&(alphas[b as usize] - mid).abs())
    });
    for side in [BeltSide::Left, BeltSide::Right] {
        for &a in &order {
            first.insert(
                (side, a, all.clone()),
                Node {
                    margin: f64::INFINITY,
                    parent: None,
                },
            );
        }
    }
    let mut seen: BTreeSet<Key> = first.keys().cloned().collect();
    levels.push(first);
    let mut best = s;
    loop {
        let level = levels.last().expect("a level");
        let goal = level.iter().filter(|(k, _)| k.2.len() == 1).max_by(|x, y| {
            x.1.margin
                .total_cmp(&y.1.margin)
                .then(std::cmp::Ordering::Greater)
        });
        if let Some((key, _)) = goal {
            let key = if levels.len() == 1 {
                // One fence suffices: the one nearest the middle of the range, on the left.
                (BeltSide::Left, order[0], all.clone())
            } else {
                key.clone()
            };
            return Ok(build_plan(&levels, key, &rf, &hull, &alphas, s));
        }
        if levels.len() >= c.max_fences {
            return Err(no_plan(best));
        }
        let mut next: BTreeMap<Key, Node> = BTreeMap::new();
        for (key, node) in level {
            let (side, a, set) = key;
            let psi = psi_of(*side, *a);
            let nside = side.other();
            for na in 0..count as u32 {
                let npsi = psi_of(nside, na);
                let mut margin = node.margin;
                let mut nset: Vec<u32> = set
                    .iter()
                    .map(|&cl| {
                        let phi = npsi - psi + rf.minima()[cl as usize].0;
                        let (i, mg) = rf.settle(phi);
                        margin = margin.min(mg);
                        (i % s) as u32
                    })
                    .collect();
                nset.sort_unstable();
                nset.dedup();
                best = best.min(nset.len());
                let nkey = (nside, na, nset);
                if seen.contains(&nkey) {
                    continue;
                }
                match next.get_mut(&nkey) {
                    Some(n) if n.margin >= margin => {}
                    Some(n) => {
                        n.margin = margin;
                        n.parent = Some(key.clone());
                    }
                    None => {
                        next.insert(
                            nkey,
                            Node {
                                margin,
                                parent: Some(key.clone()),
                            },
                        );
                    }
                }
            }
            if next.len() > c.max_states {
                return Err(no_plan(best));
            }
        }
        if next.is_empty() {
            return Err(no_plan(best));
        }
        seen.extend(next.keys().cloned());
        levels.push(next);
    }
}

fn build_plan(
    levels: &[BTreeMap<Key, Node>],
    goal: Key,
    rf: &RadiusFunction,
    hull: &PushHull,
    alphas: &[f64],
    s: usize,
) -> FencePlan {
    let margin = levels
        .last()
        .and_then(|l| l.get(&goal))
        .map_or(f64::INFINITY, |n| n.margin);
    let mut keys = vec![goal];
    for level in levels.iter().rev() {
        let k = keys.last().expect("a key");
        match level.get(k).and_then(|n| n.parent.clone()) {
            Some(p) => keys.push(p),
            None => break,
        }
    }
    keys.reverse();
    let fences: Vec<FenceStep> = keys
        .iter()
        .map(|(side, a, set)| {
            let alpha = alphas[*a as usize];
            let psi = fence_push_angle(*side, alpha);
            let mut orientations: Vec<f64> = set
                .iter()
                .map(|&cl| wrap_angle(psi + PI - rf.minima()[cl as usize].0))
                .collect();
            orientations.sort_by(f64::total_cmp);
            FenceStep {
                side: *side,
                alpha,
                push_angle: psi,
                orientations,
            }
        })
        .collect();
    let last = keys.last().expect("a key");
    let psi = fence_push_angle(last.0, alphas[last.1 as usize]);
    let cl = last.2[0] as usize;
    let m = rf.stable_count();
    let mut final_thetas: Vec<f64> = (0..m)
        .filter(|i| i % s == cl)
        .map(|i| wrap_angle(psi + PI - rf.minima()[i].0))
        .collect();
    final_thetas.sort_by(f64::total_cmp);
    let j = rf.minima()[cl].1;
    FencePlan {
        final_theta: wrap_angle(psi + PI - rf.minima()[cl].0),
        final_thetas,
        flush_edge: [hull.hull_index(j), hull.hull_index(j + 1)],
        margin,
        classes: s,
        fences,
        radius_function: rf.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::feeding::fence_stable_poses;
    use crate::geometry::{angle_diff, pt, random, Pose};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::TAU;

    /// Distance from the centroid to the fence ψ at orientation θ, from the rotated polygon.
    fn brute_r(poly: &Polygon, psi: f64, theta: f64) -> f64 {
        let p = poly.transformed(&Pose::new(0.0, 0.0, theta));
        let c = p.centroid();
        let n = crate::geometry::Vector::new(psi.cos(), psi.sin());
        p.vertices()
            .iter()
            .map(|v| (c - v).dot(&n))
            .fold(f64::MIN, f64::max)
    }

    fn descend(f: &dyn Fn(f64) -> f64, t0: f64, max_step: f64) -> f64 {
        let (mut t, mut step) = (t0, max_step);
        let mut ft = f(t);
        while step > 1e-10 {
            let (fp, fm) = (f(t + step), f(t - step));
            if fp < ft && fp <= fm {
                t += step;
                ft = fp;
            } else if fm < ft {
                t -= step;
                ft = fm;
            } else {
                step *= 0.5;
            }
        }
        wrap_angle(t)
    }

    fn parts(rng: &mut ChaCha8Rng, count: usize) -> Vec<Polygon> {
        (0..count)
            .map(|i| {
                let n = rng.random_range(3..10);
                if i % 2 == 0 {
                    random::hull_of_points_in_square(rng, n, 2.0)
                        .polygon()
                        .clone()
                } else {
                    random::star_polygon(rng, n + 2, 0.4, 1.0)
                }
            })
            .collect()
    }

    fn check_plan_shape(plan: &FencePlan, cfg: &FeederConfig) {
        for w in plan.fences.windows(2) {
            assert_ne!(w[0].side, w[1].side, "fences alternate sides");
        }
        for f in &plan.fences {
            assert!(f.alpha >= cfg.alpha_min - 1e-12 && f.alpha <= cfg.alpha_max + 1e-12);
            assert!((f.push_angle - fence_push_angle(f.side, f.alpha)).abs() < 1e-15);
        }
        assert_eq!(plan.fences.last().unwrap().orientations.len(), 1);
        assert!(plan.final_thetas.contains(&plan.final_theta));
    }

    #[test]
    fn plans_collapse_every_orientation_under_brute_force_pushing() {
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        let cfg = FeederConfig::default();
        let mut planned = 0;
        for poly in parts(&mut rng, 16) {
            let plan = match plan_fence_feeder(&poly, &cfg) {
                Ok(p) => p,
                Err(FeedingError::NoFencePlan { .. }) => continue,
                Err(e) => panic!("{e}"),
            };
            planned += 1;
            check_plan_shape(&plan, &cfg);
            // Composition of the analytic push functions, from many starts.
            let fences: Vec<_> = plan
                .fences
                .iter()
                .map(|f| fence_stable_poses(&poly, f.push_angle).unwrap())
                .collect();
            for _ in 0..500 {
                let mut t: f64 = rng.random_range(0.0..TAU);
                let t0 = t;
                for f in &fences {
                    t = f.push(t);
                }
                assert!(
                    plan.final_thetas
                        .iter()
                        .any(|&x| angle_diff(x, t).abs() < 1e-9),
                    "from {t0} the part leaves at {t}, plan says {:?}",
                    plan.final_thetas
                );
                assert!(angle_diff(plan.apply(t0), t).abs() < 1e-9);
            }
            // Independent: descend the brute-force radius function fence after fence.
            for _ in 0..6 {
                let mut t: f64 = rng.random_range(0.0..TAU);
                if fences[0]
                    .steps
                    .iter()
                    .any(|&m| angle_diff(m, t).abs() < 2e-2)
                {
                    continue;
                }
                for f in &plan.fences {
                    let psi = f.push_angle;
                    t = descend(&|x| brute_r(&poly, psi, x), t, 1e-2);
                }
                assert!(
                    plan.final_thetas
                        .iter()
                        .any(|&x| angle_diff(x, t).abs() < 1e-6),
                    "descent ends at {t}, plan says {:?}",
                    plan.final_thetas
                );
            }
        }
        assert!(planned >= 12, "only {planned} of 16 parts planned");
    }

    #[test]
    fn plans_are_shortest_on_the_grid() {
        // Exhaustive check: no alternating sequence one fence shorter collapses the orientations.
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let cfg = FeederConfig {
            step: 2f64.to_radians(),
            ..FeederConfig::default()
        };
        let count = ((cfg.alpha_max - cfg.alpha_min) / cfg.step + 1e-9).floor() as usize + 1;
        let alphas: Vec<f64> = (0..count)
            .map(|i| cfg.alpha_min + i as f64 * cfg.step)
            .collect();
        let mut checked = 0;
        for poly in parts(&mut rng, 12) {
            let Ok(plan) = plan_fence_feeder(&poly, &cfg) else {
                continue;
            };
            check_plan_shape(&plan, &cfg);
            let len = plan.fences.len();
            if len > 4 {
                continue;
            }
            let fences: Vec<Vec<_>> = [BeltSide::Left, BeltSide::Right]
                .iter()
                .map(|&side| {
                    alphas
                        .iter()
                        .map(|&a| fence_stable_poses(&poly, fence_push_angle(side, a)).unwrap())
                        .collect()
                })
                .collect();
            let rf = &fences[0][0].radius_function;
            let k = rf.stable_count() / rf.period(1e-9);
            let distinct = |thetas: &[f64]| {
                let mut reps: Vec<f64> = Vec::new();
                for &t in thetas {
                    let same = |r: f64| {
                        let d = wrap_angle(t - r) * k as f64 / TAU;
                        (d - d.round()).abs() < 1e-6
                    };
                    if !reps.iter().any(|&r| same(r)) {
                        reps.push(t);
                    }
                }
                reps.len()
            };
            // Any alternating sequence of `left` more fences, starting on `side`, from `set`.
            fn collapses(
                fences: &[Vec<crate::feeding::FencePoses>],
                side: usize,
                set: &[f64],
                left: usize,
                distinct: &dyn Fn(&[f64]) -> usize,
            ) -> bool {
                if left == 0 {
                    return distinct(set) == 1;
                }
                fences[side].iter().any(|f| {
                    let out: Vec<f64> = set.iter().map(|&t| f.push(t)).collect();
                    collapses(fences, 1 - side, &out, left - 1, distinct)
                })
            }
            for side in 0..2 {
                for f in &fences[side] {
                    let start: Vec<f64> = f.poses.iter().map(|p| p.pose.theta).collect();
                    assert!(
                        !collapses(&fences, 1 - side, &start, len - 2, &distinct),
                        "a plan of {} fences exists",
                        len - 1
                    );
                }
            }
            checked += 1;
        }
        assert!(checked >= 3, "only {checked} plans checked");
    }

    #[test]
    fn symmetric_parts_collapse_up_to_symmetry() {
        let sq =
            Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
        let plan = plan_fence_feeder(&sq, &FeederConfig::default()).unwrap();
        assert_eq!(plan.classes, 1);
        assert_eq!(plan.fences.len(), 1);
        assert_eq!(plan.final_thetas.len(), 4);
        let rect =
            Polygon::new(vec![pt(0.0, 0.0), pt(3.0, 0.0), pt(3.0, 1.0), pt(0.0, 1.0)]).unwrap();
        let plan = plan_fence_feeder(&rect, &FeederConfig::default()).unwrap();
        assert_eq!(plan.classes, 2);
        assert!(plan.fences.len() >= 2);
        assert_eq!(plan.final_thetas.len(), 2);
        let d = angle_diff(plan.final_thetas[1], plan.final_thetas[0]).abs();
        assert!((d - PI).abs() < 1e-9);
        for k in 0..360 {
            let out = plan.apply(k as f64 * TAU / 360.0);
            assert!(plan
                .final_thetas
                .iter()
                .any(|&t| angle_diff(t, out).abs() < 1e-9));
        }
    }

    #[test]
    fn bad_parameters_are_errors() {
        let sq =
            Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
        let bad = [
            FeederConfig {
                alpha_min: f64::NAN,
                ..FeederConfig::default()
            },
            FeederConfig {
                alpha_min: 0.9,
                alpha_max: 0.5,
                ..FeederConfig::default()
            },
            FeederConfig {
                alpha_max: 2.0,
                ..FeederConfig::default()
            },
            FeederConfig {
                step: 0.0,
                ..FeederConfig::default()
            },
            FeederConfig {
                max_fences: 0,
                ..FeederConfig::default()
            },
        ];
        for c in bad {
            assert!(matches!(
                plan_fence_feeder(&sq, &c),
                Err(FeedingError::FeederParameter(_))
            ));
        }
    }

    #[test]
    fn segments_alternate_and_leave_the_opening() {
        let rect =
            Polygon::new(vec![pt(0.0, 0.0), pt(3.0, 0.0), pt(3.0, 1.0), pt(0.0, 1.0)]).unwrap();
        let plan = plan_fence_feeder(&rect, &FeederConfig::default()).unwrap();
        let segs = plan.segments(10.0, 4.0, 0.0, 1.0);
        assert_eq!(segs.len(), plan.fences.len());
        for (s, f) in segs.iter().zip(&plan.fences) {
            let d = s[1] - s[0];
            assert!((d.y.abs() - 6.0).abs() < 1e-12);
            assert!((d.y.abs().atan2(d.x) - f.alpha).abs() < 1e-12);
        }
        for w in segs.windows(2) {
            assert!(w[1][0].x > w[0][1].x);
        }
    }
}

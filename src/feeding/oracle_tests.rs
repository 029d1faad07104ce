//! Tests of the analytic fixtures against independent brute-force oracles: dense sampling of the
//! potential computed from the transformed polygon itself, and step-by-step descent.

use super::*;
use crate::geometry::{angle_diff, pt, random, wrap_angle, Polygon, Pose};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// U(θ) from scratch: rotate the whole polygon, recompute its centroid and lowest coordinates.
fn brute_corner_u(poly: &Polygon, beta: f64, theta: f64) -> f64 {
    let p = poly.transformed(&Pose::new(0.0, 0.0, theta));
    let (lo, _) = p.aabb();
    let c = p.centroid();
    beta.cos() * (c.x - lo.x) + beta.sin() * (c.y - lo.y)
}

/// Distance from the centroid to the fence with inward normal angle ψ at orientation θ, from the
/// rotated polygon's vertices.
fn brute_fence_r(poly: &Polygon, psi: f64, theta: f64) -> f64 {
    let p = poly.transformed(&Pose::new(0.0, 0.0, theta));
    let c = p.centroid();
    let (s, co) = psi.sin_cos();
    p.vertices()
        .iter()
        .map(|v| (c - v).x * co + (c - v).y * s)
        .fold(f64::MIN, f64::max)
}

/// Local minima of a periodic function by dense sampling, refined by golden section.
fn grid_minima(f: &dyn Fn(f64) -> f64, n: usize) -> Vec<f64> {
    let step = TAU / n as f64;
    let vals: Vec<f64> = (0..n).map(|i| f(i as f64 * step)).collect();
    let mut out = Vec::new();
    for i in 0..n {
        let (a, b, c) = (vals[(i + n - 1) % n], vals[i], vals[(i + 1) % n]);
        if b < a && b <= c {
            let (mut lo, mut hi) = ((i as f64 - 1.0) * step, (i as f64 + 1.0) * step);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..80 {
                let x1 = hi - g * (hi - lo);
                let x2 = lo + g * (hi - lo);
                if f(x1) < f(x2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            out.push(wrap_angle(0.5 * (lo + hi)));
        }
    }
    out
}

/// Follows `f` downhill from `t0` in steps of at most `max_step`, then refines: an independent
/// simulation of the quasi-static push.
fn descend(f: &dyn Fn(f64) -> f64, t0: f64, max_step: f64) -> f64 {
    let mut t = t0;
    let mut step = max_step;
    let mut ft = f(t);
    while step > 1e-11 {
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

fn random_parts(rng: &mut ChaCha8Rng, count: usize) -> Vec<Polygon> {
    let mut v = Vec::new();
    for i in 0..count {
        let n = rng.random_range(3..12);
        v.push(match i % 3 {
            0 => random::hull_of_points_in_square(rng, n, 2.0)
                .polygon()
                .clone(),
            1 => random::hull_of_points_in_disc(rng, n, 1.0)
                .polygon()
                .clone(),
            _ => random::circular_march(rng, n, 1.0).polygon().clone(),
        });
    }
    v
}

fn random_star_parts(rng: &mut ChaCha8Rng, count: usize) -> Vec<Polygon> {
    let mut v = Vec::new();
    while v.len() < count {
        let n = rng.random_range(4..14);
        let p = random::star_polygon(rng, n, 0.3, 1.0);
        if !p.is_convex() {
            // Shift so the part's origin is away from its centroid: poses must handle that.
            v.push(p.translated(&crate::geometry::Vector::new(0.7, -0.4)));
        }
    }
    v
}

const GRID: usize = 6000;

fn check_corner_against_grid(poly: &Polygon, beta: f64) {
    let analytic = corner_stable_poses(poly, beta).unwrap();
    let f = |t: f64| brute_corner_u(poly, beta, t);
    let numeric = grid_minima(&f, GRID);
    let step = TAU / GRID as f64;
    // Every numerical minimum is an analytic pose.
    for &t in &numeric {
        let hit = analytic
            .poses
            .iter()
            .any(|p| angle_diff(p.pose.theta, t).abs() < 1e-6);
        assert!(
            hit,
            "numeric minimum {t} not analytic; {:?}",
            analytic.pose_list()
        );
    }
    // Every analytic pose well inside its basin is found numerically; all are true minima.
    for p in &analytic.poses {
        let th = p.pose.theta;
        let u = f(th);
        for d in [1e-7, 1e-5] {
            assert!(
                f(th + d) > u && f(th - d) > u,
                "pose {th} not a local minimum"
            );
        }
        assert!((u - p.potential).abs() < 1e-9, "{u} vs {}", p.potential);
        if th - p.basin.lo > 2.5 * step && p.basin.hi - th > 2.5 * step {
            assert!(
                numeric.iter().any(|&t| angle_diff(th, t).abs() < 1e-6),
                "analytic pose {th} missed by the grid"
            );
        }
    }
    check_corner_placement(poly, &analytic);
}

fn check_corner_placement(poly: &Polygon, analytic: &CornerPoses) {
    let tol = 1e-9 * poly.radius_about_centroid().max(1.0);
    for p in &analytic.poses {
        let placed = poly.transformed(&p.pose);
        let (lo, _) = placed.aabb();
        assert!(
            lo.x.abs() < tol && lo.y.abs() < tol,
            "not in the corner: {lo:?}"
        );
        let on_left: Vec<usize> = (0..poly.len())
            .filter(|&i| placed.vertex(i).x.abs() < tol)
            .collect();
        let on_bottom: Vec<usize> = (0..poly.len())
            .filter(|&i| placed.vertex(i).y.abs() < tol)
            .collect();
        let mut l = p.contacts.left.clone();
        l.sort();
        let mut b = p.contacts.bottom.clone();
        b.sort();
        assert_eq!(l, on_left);
        assert_eq!(b, on_bottom);
        // The paper's remark: one fence touches at least two vertices.
        assert!(l.len() >= 2 || b.len() >= 2);
        assert_eq!(p.contacts.left_flush_edge.is_some(), l.len() >= 2);
        assert_eq!(p.contacts.bottom_flush_edge.is_some(), b.len() >= 2);
    }
    // Sorted, and the basins tile the circle.
    for w in analytic.poses.windows(2) {
        assert!(w[0].pose.theta < w[1].pose.theta);
    }
    let total: f64 = analytic.poses.iter().map(|p| p.basin.width()).sum();
    assert!((total - TAU).abs() < 1e-9, "basins cover {total}");
}

#[test]
fn corner_poses_match_dense_minimisation_on_random_convex_parts() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for (k, poly) in random_parts(&mut rng, 210).iter().enumerate() {
        let beta = [PI / 4.0, 0.3, 1.2][k % 3];
        check_corner_against_grid(poly, beta);
    }
}

#[test]
fn corner_poses_match_dense_minimisation_on_random_nonconvex_parts() {
    let mut rng = ChaCha8Rng::seed_from_u64(32);
    for (k, poly) in random_star_parts(&mut rng, 210).iter().enumerate() {
        let beta = [PI / 4.0, 0.15, 1.4][k % 3];
        check_corner_against_grid(poly, beta);
    }
}

#[test]
fn corner_basins_match_descent_simulation() {
    let mut rng = ChaCha8Rng::seed_from_u64(33);
    let mut parts = random_parts(&mut rng, 40);
    parts.extend(random_star_parts(&mut rng, 40));
    for poly in &parts {
        let beta: f64 = rng.random_range(0.1..1.4);
        let analytic = corner_stable_poses(poly, beta).unwrap();
        let f = |t: f64| brute_corner_u(poly, beta, t);
        for _ in 0..5 {
            let t0: f64 = rng.random_range(0.0..TAU);
            if analytic
                .maxima
                .iter()
                .any(|&m| angle_diff(m, t0).abs() < 2e-3)
            {
                continue;
            }
            let k = analytic.outcome(t0).expect("basins cover the circle");
            let target = &analytic.poses[k];
            if target.pose.theta - target.basin.lo < 2e-3
                || target.basin.hi - target.pose.theta < 2e-3
            {
                // A side narrower than the descent's step: the oracle cannot resolve it.
                continue;
            }
            let end = descend(&f, t0, 1e-3);
            assert!(
                angle_diff(end, analytic.poses[k].pose.theta).abs() < 1e-6,
                "from {t0} descent ends at {end}, basin says {}",
                analytic.poses[k].pose.theta
            );
        }
    }
}

#[test]
fn fence_poses_match_brute_radius_sweep_and_descent() {
    let mut rng = ChaCha8Rng::seed_from_u64(34);
    let mut parts = random_parts(&mut rng, 150);
    parts.extend(random_star_parts(&mut rng, 150));
    for poly in &parts {
        let psi: f64 = rng.random_range(-PI..PI);
        let fence = fence_stable_poses(poly, psi).unwrap();
        let f = |t: f64| brute_fence_r(poly, psi, t);
        let numeric = grid_minima(&f, GRID);
        let step = TAU / GRID as f64;
        for &t in &numeric {
            assert!(
                fence
                    .poses
                    .iter()
                    .any(|p| angle_diff(p.pose.theta, t).abs() < 1e-6),
                "numeric minimum {t} not analytic"
            );
        }
        let tol = 1e-9 * poly.radius_about_centroid();
        let n = crate::geometry::Vector::new(psi.cos(), psi.sin());
        for p in &fence.poses {
            let th = p.pose.theta;
            if th - p.basin.lo > 2.5 * step && p.basin.hi - th > 2.5 * step {
                assert!(numeric.iter().any(|&t| angle_diff(th, t).abs() < 1e-6));
            }
            assert!((f(th) - p.radius).abs() < tol);
            // Placed touching the fence with the flush edge, the centroid on the normal.
            let placed = poly.transformed(&p.pose);
            let d: Vec<f64> = placed.vertices().iter().map(|v| v.coords.dot(&n)).collect();
            let on: Vec<usize> = (0..d.len()).filter(|&i| d[i].abs() < tol).collect();
            let mut c = p.contacts.clone();
            c.sort();
            assert_eq!(c, on);
            assert!(d.iter().all(|&x| x > -tol));
            let cw = p.pose.apply(&poly.centroid());
            assert!((cw.coords - p.radius * n).norm() < tol);
        }
        let total: f64 = fence.poses.iter().map(|p| p.basin.width()).sum();
        assert!((total - TAU).abs() < 1e-9);
        // The push function agrees with descent of r(θ).
        for _ in 0..5 {
            let t0: f64 = rng.random_range(0.0..TAU);
            if fence.steps.iter().any(|&m| angle_diff(m, t0).abs() < 2e-3) {
                continue;
            }
            let end = descend(&f, t0, 1e-3);
            assert!(
                angle_diff(end, fence.push(t0)).abs() < 1e-6,
                "push({t0}) = {} but descent ends at {end}",
                fence.push(t0)
            );
            let k = fence.outcome(t0);
            assert!(fence.poses[k].basin.contains(t0));
        }
    }
}

fn regular(n: usize, r: f64) -> Polygon {
    Polygon::new(
        (0..n)
            .map(|k| {
                let a = TAU * k as f64 / n as f64 + 0.1;
                pt(3.0 + r * a.cos(), 1.0 + r * a.sin())
            })
            .collect(),
    )
    .unwrap()
}

#[test]
fn symmetric_parts_list_congruent_poses() {
    for (n, beta) in [(4, PI / 4.0), (4, 0.3), (6, PI / 4.0), (6, 1.0), (5, 0.7)] {
        let poly = regular(n, 1.0);
        let c = corner_stable_poses(&poly, beta).unwrap();
        check_corner_against_grid(&poly, beta);
        // Turning the part by 2π/n gives the same region: each pose has n − 1 congruent others,
        // found by comparing the placed polygons.
        assert_eq!(c.poses.len() % n, 0);
        for (i, p) in c.poses.iter().enumerate() {
            assert_eq!(p.congruent_to.len(), n - 1, "pose {i} of the {n}-gon");
            for &j in &p.congruent_to {
                let d = wrap_angle(c.poses[j].pose.theta - p.pose.theta) * n as f64 / TAU;
                assert!((d - d.round()).abs() < 1e-9);
                let (a, b) = (
                    p.pose.apply(&poly.centroid()),
                    c.poses[j].pose.apply(&poly.centroid()),
                );
                assert!((a - b).norm() < 1e-9);
            }
        }
        let f = fence_stable_poses(&poly, FRAC_PI_2).unwrap();
        assert_eq!(f.poses.len(), n);
        assert!(f.poses.iter().all(|p| p.congruent_to.len() == n - 1));
    }
    // An asymmetric part: nothing congruent.
    let tri = Polygon::new(vec![pt(0.0, 0.0), pt(3.0, 0.0), pt(0.5, 1.0)]).unwrap();
    let c = corner_stable_poses(&tri, PI / 4.0).unwrap();
    assert!(c.poses.iter().all(|p| p.congruent_to.is_empty()));
}

#[test]
fn square_in_the_corner_closed_form() {
    // A square rests with both sides flush in four orientations; its maxima are the diagonal
    // balances, at θ = π/4 + kπ/2 for β = 45°, and each basin is a quarter turn.
    let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
    let c = corner_stable_poses(&sq, PI / 4.0).unwrap();
    assert_eq!(c.poses.len(), 4);
    for (k, p) in c.poses.iter().enumerate() {
        assert!(angle_diff(p.pose.theta, k as f64 * FRAC_PI_2).abs() < 1e-12);
        assert!((p.basin.width() - FRAC_PI_2).abs() < 1e-9);
        assert_eq!(p.contacts.left.len(), 2);
        assert_eq!(p.contacts.bottom.len(), 2);
        assert!((p.potential - 0.5 * 2f64.sqrt()).abs() < 1e-12);
    }
    for (k, m) in c.maxima.iter().enumerate() {
        assert!((m - (PI / 4.0 + k as f64 * FRAC_PI_2)).abs() < 1e-9);
    }
}

#[test]
fn bad_angles_are_typed_errors() {
    let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
    for b in [0.0, FRAC_PI_2, -0.1, 2.0] {
        assert_eq!(
            corner_stable_poses(&sq, b),
            Err(FeedingError::CornerPushAngle { beta: b })
        );
    }
    assert!(matches!(
        corner_stable_poses(&sq, f64::NAN),
        Err(FeedingError::NonFiniteAngle { .. })
    ));
    assert!(fence_stable_poses(&sq, f64::INFINITY).is_err());
}

#[test]
fn marginal_balance_is_not_stable() {
    // A trapezoid whose centroid lies exactly above vertex (0, 0): a 2 × 2 square (moment 4 about
    // x = 0) and the triangle (0,0), (0,2), (−√12, 2) (moment −√12²/3 = −4). Resting on the bottom
    // edge, the foot of the perpendicular from the centroid is the edge's end: a balance, not a
    // stable pose (decision in RadiusFunction's documentation), and vertex (0, 0) is no maximum.
    let a = 12f64.sqrt();
    let p = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(-a, 2.0)]).unwrap();
    assert!(p.centroid().x.abs() < 1e-14);
    let hull = PushHull::new(&p);
    let rf = RadiusFunction::new(&hull);
    assert!(rf.minima().iter().all(|&(_, j)| hull.hull_index(j) != 0));
    assert_eq!(rf.minima().len(), rf.maxima().len());
    // The fence poses never rest on that edge.
    let f = fence_stable_poses(&p, FRAC_PI_2).unwrap();
    assert!(f.poses.iter().all(|q| q.flush_edge != [0, 1]));
}

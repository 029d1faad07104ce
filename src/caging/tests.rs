//! Tests of the coverage diameter against closed forms and independent methods.

use super::*;
use crate::geometry::{pt, random, ConvexPolygon, Point, Polygon, Pose};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;

fn trapezoid() -> Polygon {
    Polygon::new(vec![
        pt(0.0, 0.0),
        pt(10.0, 0.0),
        pt(15.0, 1.0),
        pt(-5.0, 1.0),
    ])
    .unwrap()
}

fn random_convex(rng: &mut ChaCha8Rng) -> ConvexPolygon {
    let n = rng.random_range(3..30);
    match rng.random_range(0..3) {
        0 => random::hull_of_points_in_disc(rng, n, 1.0),
        1 => random::hull_of_points_in_square(rng, n, 2.0),
        _ => random::circular_march(rng, n.min(15), 1.0),
    }
}

fn random_nonconvex(rng: &mut ChaCha8Rng) -> Polygon {
    loop {
        let n = rng.random_range(5..13);
        let p = random::star_polygon(rng, n, 0.25, 1.0);
        if !p.is_convex() {
            return p;
        }
    }
}

/// Arc-length position of a boundary point known to lie on edge `e`.
fn arc(poly: &Polygon, starts: &[f64], e: usize, p: &Point) -> f64 {
    starts[e] + (p - poly.vertex(e)).norm()
}

/// Checks that a coverage is a genuine boundary coverage: consecutive waypoints move each point
/// along one edge, the counterclockwise arc from `a` to `b` grows continuously from 0 to the
/// perimeter without leaving `[0, L]`, and the motion's maximum distance (sampled densely) is
/// `phi_cov`, attained at the witness.
fn assert_valid_coverage(poly: &Polygon, cov: &Coverage) {
    let n = poly.len();
    let mut starts = vec![0.0; n + 1];
    for i in 0..n {
        starts[i + 1] = starts[i] + (poly.vertex(i + 1) - poly.vertex(i)).norm();
    }
    let l = starts[n];
    let pos = |s: &CoverageStep| -> (f64, f64) {
        match s.state {
            State::VV(i, j) => (starts[i], starts[j]),
            State::VE(i, j) => (starts[i], arc(poly, &starts, j, &s.b)),
            State::EV(i, j) => (arc(poly, &starts, i, &s.a), starts[j]),
        }
    };
    let first = cov.path.first().unwrap();
    let last = cov.path.last().unwrap();
    assert_eq!(role(first.state, n), Role::Initial);
    assert_eq!(role(last.state, n), Role::Final);
    assert!((first.a - first.b).norm() < 1e-12 && (last.a - last.b).norm() < 1e-12);
    let circ = |d: f64| {
        let d = d.rem_euclid(l);
        if d > l / 2.0 {
            d - l
        } else {
            d
        }
    };
    let on_common_edge = |p: &Point, q: &Point| {
        poly.edges().any(|(u, v)| {
            crate::geometry::point_segment_distance(p, &u, &v) < 1e-9
                && crate::geometry::point_segment_distance(q, &u, &v) < 1e-9
        })
    };
    let mut u = 0.0;
    for w in cov.path.windows(2) {
        assert!(on_common_edge(&w[0].a, &w[1].a) && on_common_edge(&w[0].b, &w[1].b));
        let ((s0, t0), (s1, t1)) = (pos(&w[0]), pos(&w[1]));
        u += circ(t1 - t0) - circ(s1 - s0);
        assert!(
            u > -1e-9 && u < l + 1e-9,
            "a and b crossed: u = {u}, L = {l}"
        );
    }
    assert!(
        (u - l).abs() < 1e-9,
        "coverage ends at u = {u}, not L = {l}"
    );
    let mut worst = 0.0f64;
    for k in 0..=4000 {
        let (a, b) = cov.pair_at(k as f64 / 4000.0);
        worst = worst.max((a - b).norm());
    }
    assert!(worst <= cov.phi_cov * (1.0 + 1e-12) + 1e-12);
    let [a, b] = cov.witness;
    assert_eq!((a - b).norm(), cov.phi_cov);
    assert_eq!(cov.witness_state.min_inner_distance(poly), cov.phi_cov);
}

#[test]
fn convex_coverage_diameter_is_min_width() {
    let mut rng = ChaCha8Rng::seed_from_u64(71);
    for case in 0..500 {
        let p = random_convex(&mut rng);
        let (w, _) = p.min_width();
        let cov = coverage_diameter(&p).unwrap();
        assert!(
            (cov.phi_cov - w).abs() <= 1e-9,
            "case {case}: phi_cov {} vs min width {w}",
            cov.phi_cov
        );
    }
}

#[test]
fn nonconvex_agrees_with_sampled_oracle() {
    let mut rng = ChaCha8Rng::seed_from_u64(72);
    for case in 0..200 {
        let p = random_nonconvex(&mut rng);
        let cov = coverage_diameter(&p).unwrap();
        let s = coverage_diameter_sampled(&p, 0.025).unwrap();
        assert!(
            cov.phi_cov <= s.value + 1e-9 && s.value - s.error_bound <= cov.phi_cov + 1e-9,
            "case {case}: phi_cov {} outside [{} − {}, {}]",
            cov.phi_cov,
            s.value,
            s.error_bound,
            s.value
        );
        assert_valid_coverage(&p, &cov);
    }
}

#[test]
fn sampled_oracle_is_tight_on_fine_grids() {
    // The oracle's bound is not vacuous: on a finer grid it closes in on the graph's value.
    let mut rng = ChaCha8Rng::seed_from_u64(73);
    for _ in 0..10 {
        let p = random_nonconvex(&mut rng);
        let cov = coverage_diameter(&p).unwrap();
        let s = coverage_diameter_sampled(&p, 0.004).unwrap();
        assert!(s.value - cov.phi_cov <= s.error_bound + 1e-9);
        assert!(s.value >= cov.phi_cov - 1e-9);
    }
}

#[test]
fn graph_has_the_papers_sizes() {
    let mut rng = ChaCha8Rng::seed_from_u64(74);
    for n in 3..14 {
        let p = random::star_polygon(&mut rng, n, 0.3, 1.0);
        for f in [Formulation::Paper, Formulation::Complete] {
            let g = StateGraph::new(&p, f);
            assert_eq!(g.graph.node_count(), 3 * n * n - n);
            assert_eq!(g.graph.node_count(), node_count(n));
            let expected = match f {
                Formulation::Paper => 8 * n * n - 8 * n,
                Formulation::Complete => 10 * n * n - 10 * n,
            };
            assert_eq!(g.graph.edge_count(), expected);
            assert_eq!(edge_count(n, f), expected);
            // No edge twice, no loop.
            let mut seen = BTreeSet::new();
            for e in g.graph.edge_indices() {
                let (x, y) = g.graph.edge_endpoints(e).unwrap();
                assert_ne!(x, y);
                assert!(seen.insert((x.min(y), x.max(y))), "duplicate edge");
            }
            // 2n initial and 2n final nodes.
            let roles: Vec<Role> = g.graph.node_indices().map(|x| g.role(x)).collect();
            assert_eq!(roles.iter().filter(|r| **r == Role::Initial).count(), 2 * n);
            assert_eq!(roles.iter().filter(|r| **r == Role::Final).count(), 2 * n);
        }
    }
}

#[test]
fn implicit_search_agrees_with_explicit_graph() {
    let mut rng = ChaCha8Rng::seed_from_u64(75);
    for case in 0..120 {
        let p: Polygon = if case % 2 == 0 {
            random_convex(&mut rng).polygon().clone()
        } else {
            random_nonconvex(&mut rng)
        };
        for f in [Formulation::Paper, Formulation::Complete] {
            let fast = coverage_diameter_with(&p, f).unwrap();
            let slow = coverage_diameter_reference(&p, f).unwrap();
            assert!(
                (fast.phi_cov - slow.phi_cov).abs() <= 1e-12 * (1.0 + slow.phi_cov),
                "case {case} {f:?}: implicit {} explicit {}",
                fast.phi_cov,
                slow.phi_cov
            );
            if f == Formulation::Complete {
                assert_valid_coverage(&p, &fast);
                assert_valid_coverage(&p, &slow);
            }
        }
    }
}

/// Regression: the paper's graph (§IV-D) has no edge between opposite sides of a square
/// E_i × E_j. On this trapezoid the only cheap way across the long bottom edge slides `a` along it
/// while `b` stays inside the top edge, from side V_iE_j to side V_{i+1}E_j; the paper's graph must
/// detour through a top corner and reports √26 instead of the minimum width 1.
#[test]
fn paper_graph_misses_opposite_side_transitions() {
    let t = trapezoid();
    let paper = coverage_diameter_reference(&t, Formulation::Paper).unwrap();
    assert!((paper.phi_cov - 26f64.sqrt()).abs() < 1e-12);
    let complete = coverage_diameter(&t).unwrap();
    let w = ConvexPolygon::new(t.vertices().to_vec())
        .unwrap()
        .min_width()
        .0;
    assert!((complete.phi_cov - w).abs() < 1e-12 && (w - 1.0).abs() < 1e-12);
    let s = coverage_diameter_sampled(&t, 0.05).unwrap();
    assert!(s.value - s.error_bound <= complete.phi_cov && complete.phi_cov <= s.value);
    assert!(
        paper.phi_cov > s.value + 1.0,
        "the oracle rules the paper's value out"
    );
}

#[test]
fn invariant_under_rigid_motion_and_scaling() {
    let mut rng = ChaCha8Rng::seed_from_u64(76);
    for _ in 0..50 {
        let p = random_nonconvex(&mut rng);
        let phi = coverage_diameter(&p).unwrap().phi_cov;
        let pose = Pose::new(
            rng.random_range(-1e4..1e4),
            rng.random_range(-1e4..1e4),
            rng.random_range(0.0..6.3),
        );
        let moved = coverage_diameter(&p.transformed(&pose)).unwrap().phi_cov;
        assert!((moved - phi).abs() < 1e-9, "{moved} vs {phi}");
        let scaled = coverage_diameter(&p.scaled(7.5)).unwrap().phi_cov;
        assert!((scaled - 7.5 * phi).abs() < 1e-9);
    }
}

#[test]
fn coverage_diameter_is_at_most_the_hull_width() {
    // A polygon passes wherever its convex hull passes (the hull's coverage is one of its own).
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    for _ in 0..100 {
        let p = random_nonconvex(&mut rng);
        let phi = coverage_diameter(&p).unwrap().phi_cov;
        assert!(phi <= p.convex_hull().min_width().0 + 1e-12);
    }
}

#[test]
fn size_limits_are_errors() {
    let mut rng = ChaCha8Rng::seed_from_u64(78);
    let p = random::star_polygon(&mut rng, MAX_REFERENCE_VERTICES + 1, 0.9, 1.0);
    assert!(matches!(
        coverage_diameter_reference(&p, Formulation::Complete),
        Err(CagingError::TooManyVertices { .. })
    ));
    let t = trapezoid();
    assert!(matches!(
        coverage_diameter_sampled(&t, 0.0),
        Err(CagingError::BadStep { .. })
    ));
    assert!(matches!(
        coverage_diameter_sampled(&t, f64::NAN),
        Err(CagingError::BadStep { .. })
    ));
    assert!(matches!(
        coverage_diameter_sampled(&t, 1e-6),
        Err(CagingError::TooManySamples { .. })
    ));
}

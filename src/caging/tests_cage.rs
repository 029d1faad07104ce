//! Tests of cage formation and of the per-step caging checks.

use super::*;
use crate::geometry::{point_segment_distance, pt, random, Containment, Point, Polygon, Pose};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

fn random_part(rng: &mut ChaCha8Rng) -> Polygon {
    let scale = rng.random_range(10.0..80.0);
    if rng.random_bool(0.5) {
        let n = rng.random_range(3..12);
        random::hull_of_points_in_disc(rng, n, 1.0)
            .polygon()
            .scaled(scale)
    } else {
        let n = rng.random_range(5..12);
        random::star_polygon(rng, n, 0.3, 1.0).scaled(scale)
    }
}

fn ring_on_offset(part_world: &Polygon, k: usize, d: f64) -> Vec<Point> {
    let curve = OffsetCurve::new(&part_world.convex_hull(), d);
    (0..k)
        .map(|m| curve.point_at(m as f64 * curve.length() / k as f64))
        .collect()
}

#[test]
fn formed_cages_meet_every_constraint() {
    let mut rng = ChaCha8Rng::seed_from_u64(81);
    let mut tight_cases = 0;
    for case in 0..300 {
        let part = random_part(&mut rng);
        let phi = coverage_diameter(&part).unwrap().phi_cov;
        let pose = Pose::new(
            rng.random_range(-500.0..500.0),
            rng.random_range(-500.0..500.0),
            rng.random_range(0.0..TAU),
        );
        let r = rng.random_range(0.05..1.5) * phi;
        let margin = rng.random_range(0.02..0.8) * phi;
        let cage = form_cage(&part, pose, r, margin).unwrap();
        let world = part.transformed(&pose);
        let k = cage.centres.len();
        assert!(k >= 3 && k >= cage.lower_bound, "case {case}");
        // Gaps, recomputed from the centres.
        for i in 0..k {
            let gap = (cage.centres[(i + 1) % k] - cage.centres[i]).norm() - 2.0 * r;
            assert!(
                gap < phi - margin,
                "case {case}: gap {gap} ≥ {}",
                phi - margin
            );
            assert!(gap >= 0.0, "case {case}: neighbours overlap");
        }
        // No robot reaches the part: outside it, farther than r from every edge.
        for c in &cage.centres {
            assert_eq!(world.containment(c), Containment::Outside);
            for (u, v) in world.edges() {
                assert!(
                    point_segment_distance(c, &u, &v) > r,
                    "case {case}: robot touches part"
                );
            }
        }
        for a in 0..k {
            for b in a + 1..k {
                assert!((cage.centres[a] - cage.centres[b]).norm() >= 2.0 * r);
            }
        }
        let s = cage_status(&world, world.centroid(), &cage.centres, r, phi);
        assert!(
            s.caged && !s.escaped && s.part_inside && s.winding == 1,
            "case {case}"
        );
        assert!(s.overlapping.is_empty());
        assert!((s.margin - (phi - cage.max_gap())).abs() < 1e-12);
        if s.margin < margin * 1.5 {
            tight_cases += 1;
        }
    }
    // The count is tight: many cages use most of the admissible gap.
    assert!(
        tight_cases > 100,
        "only {tight_cases} cages come near the gap bound"
    );
}

#[test]
fn one_robot_fewer_fails_at_every_offset() {
    // Minimality within the placement family: k − 1 robots evenly spaced on the hull's offset
    // curve never meet all constraints, at any offset on a fine grid from r + clearance to 4r.
    let mut rng = ChaCha8Rng::seed_from_u64(82);
    for case in 0..120 {
        let part = random_part(&mut rng);
        let phi = coverage_diameter(&part).unwrap().phi_cov;
        let pose = Pose::new(0.0, 0.0, rng.random_range(0.0..TAU));
        let r = rng.random_range(0.05..1.0) * phi;
        let margin = rng.random_range(0.05..0.5) * phi;
        let cage = form_cage(&part, pose, r, margin).unwrap();
        let k = cage.centres.len();
        if k - 1 < 3 {
            continue;
        }
        let world = part.transformed(&pose);
        for step in 0..=200 {
            let d = r * 1.02 + (4.0 * r) * step as f64 / 200.0;
            let centres = ring_on_offset(&world, k - 1, d);
            let trial = Cage {
                centres,
                gaps: Vec::new(),
                offset: d,
                ..cage.clone()
            };
            assert!(
                verify_cage(&trial).is_err(),
                "case {case}: {} robots suffice at d = {d}",
                k - 1
            );
        }
    }
}

#[test]
fn cage_errors_name_the_bad_input() {
    let sq = Polygon::new(vec![
        pt(0.0, 0.0),
        pt(10.0, 0.0),
        pt(10.0, 10.0),
        pt(0.0, 10.0),
    ])
    .unwrap();
    let p = Pose::identity();
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            form_cage(&sq, p, r, 1.0),
            Err(CagingError::BadRadius { .. })
        ));
    }
    for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            form_cage(&sq, p, 1.0, m),
            Err(CagingError::BadMargin { .. })
        ));
    }
    let e = form_cage(&sq, p, 1.0, 10.0).unwrap_err();
    assert!(matches!(e, CagingError::NoCagePossible { .. }));
    assert!(e.to_string().contains("margin 10"));
    assert!(matches!(
        form_cage(&sq, Pose::new(f64::NAN, 0.0, 0.0), 1.0, 1.0),
        Err(CagingError::NonFinite { .. })
    ));
}

#[test]
fn offset_curve_lies_at_distance_d_from_the_hull() {
    let mut rng = ChaCha8Rng::seed_from_u64(83);
    for _ in 0..100 {
        let n = rng.random_range(3..15);
        let h = random::hull_of_points_in_disc(&mut rng, n, 1.0);
        let d = rng.random_range(0.01..2.0);
        let c = OffsetCurve::new(&h, d);
        assert!((c.length() - (h.perimeter() + TAU * d)).abs() < 1e-9);
        let mut len = 0.0;
        let m = 2000;
        for i in 0..m {
            let p = c.point_at(c.length() * i as f64 / m as f64);
            let q = c.point_at(c.length() * (i + 1) as f64 / m as f64);
            len += (q - p).norm();
            assert!(!h.contains(&p));
            assert!((h.boundary_distance(&p) - d).abs() < 1e-9);
        }
        // Evenly spaced samples of a closed curve: their polygon is a little shorter than it.
        assert!(len <= c.length() + 1e-9 && len > 0.999 * c.length());
    }
}

fn circle_ring(k: usize, radius: f64, centre: Point) -> Vec<Point> {
    (0..k)
        .map(|i| {
            let a = i as f64 * TAU / k as f64;
            centre + crate::geometry::Vector::new(a.cos(), a.sin()) * radius
        })
        .collect()
}

#[test]
fn status_reports_largest_gap_and_escape() {
    let part = Polygon::new(vec![
        pt(-1.0, -1.0),
        pt(1.0, -1.0),
        pt(1.0, 1.0),
        pt(-1.0, 1.0),
    ])
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(84);
    for _ in 0..200 {
        let k = rng.random_range(3..12);
        let mut ring = circle_ring(
            k,
            2.5 / (std::f64::consts::PI / k as f64).cos(),
            pt(0.0, 0.0),
        );
        for c in &mut ring {
            c.x += rng.random_range(-0.5..0.5);
            c.y += rng.random_range(-0.5..0.5);
        }
        let r = 0.3;
        let s = cage_status(&part, pt(0.0, 0.0), &ring, r, 2.0);
        // Brute force: the largest gap over consecutive pairs.
        let (mut best, mut pair) = (f64::NEG_INFINITY, (0, 0));
        for i in 0..k {
            let g = (ring[(i + 1) % k] - ring[i]).norm() - 2.0 * r;
            if g > best {
                best = g;
                pair = (i, (i + 1) % k);
            }
        }
        assert_eq!(s.max_gap, best);
        assert_eq!(s.max_gap_pair, pair);
        assert_eq!(s.margin, 2.0 - best);
        assert_eq!(s.winding, 1);
        assert!(!s.escaped && s.com_inside && s.part_inside);
        assert_eq!(s.caged, best < 2.0);
        // Clockwise ring: winding −1, still around the part.
        let rev: Vec<Point> = ring.iter().rev().copied().collect();
        let t = cage_status(&part, pt(0.0, 0.0), &rev, r, 2.0);
        assert_eq!(t.winding, -1);
        assert!(!t.escaped);
        // The centre of mass outside the ring: escaped.
        let out = cage_status(&part, pt(10.0, 0.3), &ring, r, 2.0);
        assert!(out.escaped && out.winding == 0 && !out.com_inside);
    }
}

#[test]
fn status_of_degenerate_rings() {
    let part = Polygon::new(vec![
        pt(-1.0, -1.0),
        pt(1.0, -1.0),
        pt(1.0, 1.0),
        pt(-1.0, 1.0),
    ])
    .unwrap();
    // A figure-eight ring: its two loops wind in opposite senses; a point outside both, above
    // the crossing, has winding 0 although the ring's hull contains it.
    let eight = vec![pt(-4.0, -2.0), pt(4.0, 2.0), pt(4.0, -2.0), pt(-4.0, 2.0)];
    assert_eq!(winding_number(&eight, &pt(3.0, 0.0)), -1);
    assert_eq!(winding_number(&eight, &pt(-3.0, 0.0)), 1);
    let s = cage_status(&part, pt(0.0, 1.5), &eight, 0.1, 2.0);
    assert!(s.escaped && !s.part_inside && !s.caged);
    // A ring through the part is not a cage and reports the overlapping robot.
    let mut ring = circle_ring(6, 3.0, pt(0.0, 0.0));
    ring[0] = pt(0.5, 0.0);
    let t = cage_status(&part, pt(0.0, 0.0), &ring, 0.2, 2.0);
    assert_eq!(t.overlapping, vec![0]);
    assert!(!t.part_inside && !t.caged);
    // Too few robots, or non-finite input: escaped, never caged, no panic.
    assert!(cage_status(&part, pt(0.0, 0.0), &ring[..2], 0.2, 2.0).escaped);
    assert!(cage_status(&part, pt(0.0, 0.0), &[], 0.2, 2.0).escaped);
    let mut bad = ring.clone();
    bad[2] = pt(f64::NAN, 0.0);
    let u = cage_status(&part, pt(0.0, 0.0), &bad, 0.2, 2.0);
    assert!(u.escaped && !u.caged);
}

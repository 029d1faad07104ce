//! Tests of the arrangement against independent oracles: exact point-in-polygon tests at a point
//! strictly inside each face, and polygon areas against the areas of the faces they contain.

use super::*;
use crate::geometry::inscribed_circle::{largest_inscribed_circle, signed_distance};
use crate::geometry::random::{hull_of_points_in_square, star_polygon};
use crate::geometry::{pt, Containment, Pose};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn poly(v: &[(f64, f64)]) -> Polygon {
    Polygon::new(v.iter().map(|&(x, y)| pt(x, y)).collect()).unwrap()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
    poly(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
}

/// Checks every invariant against the oracles; returns the number of regions.
fn check(polys: &[Polygon]) -> usize {
    let arr = Arrangement::new(polys).expect("arrangement builds");
    assert!(arr.euler_holds(), "Euler's formula");
    for f in arr.faces() {
        let outer = arr.ring_points(&f.outer);
        let holes: Vec<Vec<Point>> = f.holes.iter().map(|h| arr.ring_points(h)).collect();
        let c = largest_inscribed_circle(&outer, &holes, 1e-9 * (1.0 + f.area.abs().sqrt()));
        assert!(
            signed_distance(&outer, &holes, &c.centre) > 0.0,
            "interior point of a face"
        );
        for (k, p) in polys.iter().enumerate() {
            let inside = p.containment(&c.centre);
            assert_ne!(inside, Containment::Boundary, "face point on an edge");
            assert_eq!(
                inside == Containment::Inside,
                f.containing.contains(k),
                "face containing set vs point-in-polygon for polygon {k}"
            );
        }
    }
    // Each polygon is the union of the faces that it contains.
    for (k, p) in polys.iter().enumerate() {
        let sum: f64 = arr
            .faces()
            .iter()
            .filter(|f| f.containing.contains(k))
            .map(|f| f.area)
            .sum();
        assert!(
            (sum - p.area()).abs() <= 1e-9 * p.area().max(1.0),
            "polygon {k}: faces sum to {sum}, area {}",
            p.area()
        );
    }
    arr.regions().count()
}

#[test]
fn five_hundred_random_scenes_agree_with_point_in_polygon() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let (mut total, mut with_holes, mut multi) = (0, 0, 0);
    for scene in 0..500 {
        let n = rng.random_range(1..9);
        let polys: Vec<Polygon> = (0..n)
            .map(|_| {
                let k = rng.random_range(3..12);
                let shape = if rng.random_bool(0.5) {
                    star_polygon(&mut rng, k, 0.3, 1.5)
                } else {
                    hull_of_points_in_square(&mut rng, k, 2.0).polygon().clone()
                };
                let pose = Pose::new(
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-2.0..2.0),
                    rng.random_range(0.0..std::f64::consts::TAU),
                );
                shape.transformed(&pose)
            })
            .collect();
        let regions = check(&polys);
        assert!(regions >= 1, "scene {scene}");
        total += regions;
        let arr = Arrangement::new(&polys).unwrap();
        with_holes += arr.faces().iter().any(|f| !f.holes.is_empty()) as usize;
        multi += (arr.component_count() > 1) as usize;
    }
    // The scenes exercise overlaps, several components and faces with holes.
    assert!(
        total > 5000 && with_holes >= 5 && multi > 50,
        "{total} {with_holes} {multi}"
    );
}

#[test]
fn empty_and_single_polygon() {
    let arr = Arrangement::new(&[]).unwrap();
    assert_eq!(arr.faces().len(), 0);
    assert!(arr.euler_holds());
    assert_eq!(check(&[rect(0.0, 0.0, 1.0, 1.0)]), 1);
}

#[test]
fn identical_polygons_make_one_region_contained_in_both() {
    let a = rect(0.0, 0.0, 2.0, 1.0);
    let arr = Arrangement::new(&[a.clone(), a.clone()]).unwrap();
    let r: Vec<_> = arr.regions().collect();
    assert_eq!(r.len(), 1);
    assert_eq!(r[0].1.containing.iter().collect::<Vec<_>>(), vec![0, 1]);
    check(&[a.clone(), a]);
}

#[test]
fn shared_edge_touching_vertex_and_collinear_overlap() {
    // Shared edge: V = 6, E = 7, two regions.
    let shared = [rect(0.0, 0.0, 1.0, 1.0), rect(1.0, 0.0, 2.0, 1.0)];
    let arr = Arrangement::new(&shared).unwrap();
    assert_eq!((arr.vertices().len(), arr.edge_count()), (6, 7));
    assert_eq!(check(&shared), 2);
    // Touching at one vertex: one component, two regions.
    let touch = [rect(0.0, 0.0, 1.0, 1.0), rect(1.0, 1.0, 2.0, 2.0)];
    assert_eq!(Arrangement::new(&touch).unwrap().component_count(), 1);
    assert_eq!(check(&touch), 2);
    // Collinear overlapping bottom edges: a, a∩b, b.
    let overlap = [rect(0.0, 0.0, 2.0, 1.0), rect(1.0, 0.0, 3.0, 2.0)];
    assert_eq!(check(&overlap), 3);
    // A vertex of one polygon in the middle of another's edge (T-junction).
    let t = [
        rect(0.0, 0.0, 2.0, 1.0),
        poly(&[(1.0, 1.0), (2.0, 3.0), (0.0, 3.0)]),
    ];
    assert_eq!(check(&t), 2);
    // Collinear edges, one inside the other, from several polygons.
    let stack = [
        rect(0.0, 0.0, 4.0, 1.0),
        rect(1.0, 0.0, 2.0, 2.0),
        rect(1.5, -1.0, 3.0, 0.0),
        rect(0.5, 0.0, 3.5, 0.5),
    ];
    check(&stack);
}

#[test]
fn many_edges_through_one_point() {
    // Triangles whose long edge passes through the origin at irrational angles: their crossings
    // are computed in floating point and must merge into one vertex.
    let mut polys = Vec::new();
    for k in 0..12 {
        let a = 0.1 + k as f64 * std::f64::consts::PI / 12.0;
        let (c, s) = (a.cos(), a.sin());
        polys.push(poly(&[
            (3.0 * c, 3.0 * s),
            (-3.0 * c, -3.0 * s),
            (-s + 0.5 * c, c + 0.5 * s),
        ]));
    }
    let arr = Arrangement::new(&polys).unwrap();
    let near_origin = arr
        .vertices()
        .iter()
        .filter(|v| v.coords.norm() < 1e-6)
        .count();
    assert_eq!(near_origin, 1);
    check(&polys);
    // And triangles sharing an exact apex.
    let fan: Vec<Polygon> = (0..10)
        .map(|k| {
            let a = k as f64 * 0.6;
            poly(&[
                (0.0, 0.0),
                (2.0 * a.cos(), 2.0 * a.sin()),
                (2.0 * (a + 0.9).cos(), 2.0 * (a + 0.9).sin()),
            ])
        })
        .collect();
    check(&fan);
}

#[test]
fn nested_components_become_holes() {
    // Concentric squares: each annulus is one face with one hole.
    let nested: Vec<Polygon> = (1..=4)
        .map(|i| {
            let h = i as f64;
            rect(-h, -h, h, h)
        })
        .collect();
    let arr = Arrangement::new(&nested).unwrap();
    assert_eq!(arr.component_count(), 4);
    assert_eq!(arr.regions().filter(|(_, f)| f.holes.len() == 1).count(), 3);
    assert_eq!(check(&nested), 4);
    // A ring of two U shapes around an empty hole, with a polygon inside the hole.
    let left = poly(&[
        (0.0, 0.0),
        (3.0, 0.0),
        (3.0, 1.0),
        (1.0, 1.0),
        (1.0, 5.0),
        (3.0, 5.0),
        (3.0, 6.0),
        (0.0, 6.0),
    ]);
    let right = poly(&[
        (3.0, 0.0),
        (6.0, 0.0),
        (6.0, 6.0),
        (3.0, 6.0),
        (3.0, 5.0),
        (5.0, 5.0),
        (5.0, 1.0),
        (3.0, 1.0),
    ]);
    let inner = rect(2.0, 2.0, 4.0, 4.0);
    let scene = [left, right, inner];
    let arr = Arrangement::new(&scene).unwrap();
    let holes: Vec<_> = arr
        .faces()
        .iter()
        .filter(|f| f.containing.is_empty())
        .collect();
    assert_eq!(holes.len(), 1);
    assert_eq!(holes[0].holes.len(), 1);
    assert!((holes[0].area - 12.0).abs() < 1e-12);
    assert_eq!(check(&scene), 3);
}

#[test]
fn survives_a_large_translation() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for _ in 0..20 {
        let t = crate::geometry::Vector::new(1e6, -2e6);
        let polys: Vec<Polygon> = (0..5)
            .map(|_| {
                star_polygon(&mut rng, 8, 0.5, 1.5)
                    .transformed(&Pose::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(0.0..6.0),
                    ))
                    .translated(&t)
            })
            .collect();
        let moved = check(&polys);
        let back: Vec<Polygon> = polys.iter().map(|p| p.translated(&-t)).collect();
        assert_eq!(moved, check(&back));
    }
}

#[test]
fn vertices_within_the_tolerance_of_an_edge_are_routed_through() {
    // A triangle's apex 1e-12 below (outside) and then above (inside) the square's bottom edge:
    // closer than the snapping tolerance, so the apex becomes a vertex of that edge and the
    // sliver of height 1e-12 is not resolved. Both must still give a valid subdivision.
    for dy in [-1e-12, 1e-12, 0.0] {
        let sq = rect(0.0, 0.0, 1.0, 1.0);
        let tri = poly(&[(0.5, dy), (0.2, -1.0), (0.8, -1.0)]);
        let arr = Arrangement::new(&[sq.clone(), tri.clone()]).unwrap();
        assert_eq!(arr.component_count(), 1, "dy = {dy}");
        assert_eq!(check(&[sq, tri]), 2, "dy = {dy}");
    }
    // Three lines nearly through one point, crossing within the tolerance of each other.
    let a = poly(&[(-1.0, -1.0), (1.0, 1.0), (1.0, -1.0)]);
    let b = poly(&[(-1.0, 1.0 + 3e-13), (1.0, -1.0 + 3e-13), (-1.0, -1.0)]);
    let c = poly(&[(-1.0, 1e-13), (1.0, -1e-13), (0.0, 2.0)]);
    check(&[a, b, c]);
}

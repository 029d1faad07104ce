//! Seeded random polygon generators, as the papers use them.
//!
//! All take a caller's generator so experiments stay reproducible (use a portable one such as
//! `rand_chacha::ChaCha8Rng`).

use super::{ConvexPolygon, Point, Polygon};
use rand::Rng;
use std::f64::consts::TAU;

/// The convex hull of `n ≥ 3` points drawn uniformly in the square `[−side/2, side/2]²`
/// (Jia & Erdmann 1994, §2.3, the "sq." data sources). Redraws in the measure-zero event that
/// the hull has no area.
pub fn hull_of_points_in_square<R: Rng + ?Sized>(
    rng: &mut R,
    n: usize,
    side: f64,
) -> ConvexPolygon {
    assert!(n >= 3);
    loop {
        let pts: Vec<Point> = (0..n)
            .map(|_| {
                Point::new(
                    (rng.random::<f64>() - 0.5) * side,
                    (rng.random::<f64>() - 0.5) * side,
                )
            })
            .collect();
        if let Some(h) = ConvexPolygon::hull_of(&pts) {
            return h;
        }
    }
}

/// A point drawn uniformly in the disc of radius `radius` about the origin.
pub fn point_in_disc<R: Rng + ?Sized>(rng: &mut R, radius: f64) -> Point {
    let r = radius * rng.random::<f64>().sqrt();
    let a = rng.random::<f64>() * TAU;
    Point::new(r * a.cos(), r * a.sin())
}

/// The convex hull of `n ≥ 3` points drawn uniformly in the disc of radius `radius`
/// (Jia & Erdmann 1994, §2.3, the "circle" data sources).
pub fn hull_of_points_in_disc<R: Rng + ?Sized>(
    rng: &mut R,
    n: usize,
    radius: f64,
) -> ConvexPolygon {
    assert!(n >= 3);
    loop {
        let pts: Vec<Point> = (0..n).map(|_| point_in_disc(rng, radius)).collect();
        if let Some(h) = ConvexPolygon::hull_of(&pts) {
            return h;
        }
    }
}

/// "Circular march" (Jia & Erdmann 1994, §2.3): a convex polygon with exactly `n ≥ 3` vertices,
/// output counterclockwise as random points of a circle.
///
/// The paper describes it only as producing "the vertices of a convex polygon as random points
/// inside a circle in counterclockwise order". Our reading: march counterclockwise around the circle
/// of radius `radius`, placing vertices at `n` sorted uniform angles; a draw whose polygon misses the
/// circle's centre is kept (such shapes, with one long edge, are what make this source produce two
/// poses more often). Points lie on the circle so the polygon is convex with exactly `n` vertices.
pub fn circular_march<R: Rng + ?Sized>(rng: &mut R, n: usize, radius: f64) -> ConvexPolygon {
    assert!(n >= 3);
    loop {
        let mut angles: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * TAU).collect();
        angles.sort_by(f64::total_cmp);
        let pts: Vec<Point> = angles
            .iter()
            .map(|a| Point::new(radius * a.cos(), radius * a.sin()))
            .collect();
        if let Ok(p) = ConvexPolygon::new(pts) {
            if p.len() == n {
                return p;
            }
        }
    }
}

/// A random simple star-shaped polygon with `n ≥ 3` vertices: sorted random angles about the
/// origin and radii uniform in `[r_min, r_max]`. Usually non-convex; used for tests of
/// algorithms that accept any simple polygon.
pub fn star_polygon<R: Rng + ?Sized>(rng: &mut R, n: usize, r_min: f64, r_max: f64) -> Polygon {
    assert!(n >= 3 && 0.0 < r_min && r_min <= r_max);
    loop {
        // Jittered angles keep vertices apart so the polygon stays well shaped.
        let mut pts = Vec::with_capacity(n);
        for i in 0..n {
            let a = (i as f64 + 0.1 + 0.8 * rng.random::<f64>()) * TAU / n as f64;
            let r = r_min + (r_max - r_min) * rng.random::<f64>();
            pts.push(Point::new(r * a.cos(), r * a.sin()));
        }
        if let Ok(p) = Polygon::new(pts) {
            return p;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn generators_produce_valid_shapes_in_bounds() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for n in 3..40 {
            let h = hull_of_points_in_square(&mut rng, n, 2.0);
            assert!(h.len() >= 3 && h.len() <= n);
            assert!(h
                .vertices()
                .iter()
                .all(|v| v.x.abs() <= 1.0 && v.y.abs() <= 1.0));
            let d = hull_of_points_in_disc(&mut rng, n, 1.0);
            assert!(d.vertices().iter().all(|v| v.coords.norm() <= 1.0));
            let m = circular_march(&mut rng, n.min(15), 1.0);
            assert_eq!(m.len(), n.min(15));
            let s = star_polygon(&mut rng, n, 0.5, 1.0);
            assert_eq!(s.len(), n);
        }
    }

    #[test]
    fn same_seed_same_polygon() {
        let a = hull_of_points_in_disc(&mut ChaCha8Rng::seed_from_u64(9), 50, 1.0);
        let b = hull_of_points_in_disc(&mut ChaCha8Rng::seed_from_u64(9), 50, 1.0);
        assert_eq!(a, b);
    }
}

//! The worst case of Appendix A (Jia & Erdmann 1994): a convex n-gon with exactly 6n poses in
//! three half-planes.

use super::HalfPlane;
use crate::geometry::{ConvexPolygon, Point, Vector};
use std::f64::consts::PI;

/// Appendix A's construction for `n ≥ 3`: the three half-planes bounding an equilateral
/// triangle of altitude `d = 1`, and the polygon whose vertex `p_0` is the centre of an arc of
/// radius `r` and measure `α` that `p_1, …, p_{n−1}` divide into `n − 2` equal pieces. With
/// `0 < α < π/6` and `d < r < min(d / cos(π/6 − α), d / cos(α / 2(n − 2)))` it has `6n`
/// poses: `6(n − 1)` with `p_0` at a corner of the triangle and `6` with `p_0`, `p_1`, `p_{n−1}`
/// on three different edges. We take `α = π/12` and `r` at the geometric middle of its range.
/// Returns the polygon, the triangle and its three edge half-planes.
///
/// ```
/// use tabletop::sensing::inscription::{embed_in_half_planes, worst_case::appendix_a};
/// let (part, _triangle, h) = appendix_a(5);
/// assert_eq!(embed_in_half_planes(&part, &h).unwrap().len(), 6 * 5);
/// ```
pub fn appendix_a(n: usize) -> (ConvexPolygon, ConvexPolygon, [HalfPlane; 3]) {
    assert!(n >= 3, "Appendix A needs n ≥ 3");
    let d = 1.0;
    let alpha = PI / 12.0;
    let hi = (d / (PI / 6.0 - alpha).cos()).min(d / (alpha / (2.0 * (n - 2) as f64)).cos());
    let r = (d * hi).sqrt();
    let mut pts = vec![Point::origin()];
    for i in 0..n - 1 {
        let a = PI / 2.0 + alpha * (i as f64 / (n - 2) as f64 - 0.5);
        pts.push(Point::new(r * a.cos(), r * a.sin()));
    }
    let part = ConvexPolygon::new(pts).expect("Appendix A polygon is convex");
    // Equilateral triangle with altitude d: base on y = 0, apex at (0, d).
    let side = 2.0 * d / 3f64.sqrt();
    let q = [
        Point::new(-side / 2.0, 0.0),
        Point::new(side / 2.0, 0.0),
        Point::new(0.0, d),
    ];
    let tri = ConvexPolygon::new(q.to_vec()).expect("triangle");
    let mut h = [HalfPlane {
        normal: Vector::new(0.0, -1.0),
        offset: 0.0,
    }; 3];
    for i in 0..3 {
        let (a, b) = (q[i], q[(i + 1) % 3]);
        let e = b - a;
        let n = Vector::new(e.y, -e.x).normalize();
        h[i] = HalfPlane {
            normal: n,
            offset: a.coords.dot(&n),
        };
    }
    (part, tri, h)
}

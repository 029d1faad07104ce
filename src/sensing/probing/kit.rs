//! Small circle-and-line primitives for the feasible-region boundary (Adler et al., §II.D–E):
//! outer common tangents, ray/line/circle intersections, arcs measured counterclockwise.

use crate::geometry::{Point, Vector};

/// `v` turned a quarter counterclockwise.
#[inline]
pub(crate) fn rot90(v: Vector) -> Vector {
    Vector::new(-v.y, v.x)
}

/// `v` turned a quarter clockwise.
#[inline]
pub(crate) fn rot_cw(v: Vector) -> Vector {
    Vector::new(v.y, -v.x)
}

/// Unit vector at angle `a`.
#[inline]
pub(crate) fn dir(a: f64) -> Vector {
    Vector::new(a.cos(), a.sin())
}

/// An outer common tangent of two disks (either may have radius 0), directed from disk 1 to
/// disk 2 (§II.D: L_{i,j} has the disks on its left, L'_{i,j} on its right).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tangent {
    /// Tangency point on disk 1.
    pub t1: Point,
    /// Tangency point on disk 2.
    pub t2: Point,
}

/// The outer tangent directed from (c1, r1) to (c2, r2) with both disks on its left
/// (`left = true`, the paper's L_{1,2}) or on its right (`left = false`, L'_{1,2}).
///
/// When one disk (nearly) contains the other the tangent degenerates to the line through their
/// internal contact: the sine `(r2 − r1)/d` is clamped to [−1, 1]. Returns `None` for
/// coincident centres.
pub(crate) fn outer_tangent(c1: Point, r1: f64, c2: Point, r2: f64, left: bool) -> Option<Tangent> {
    let dv = c2 - c1;
    let d = dv.norm();
    if d <= 0.0 || !d.is_finite() {
        return None;
    }
    let e = dv / d;
    let ep = rot90(e);
    let s = ((r2 - r1) / d).clamp(-1.0, 1.0);
    let k = (1.0 - s * s).max(0.0).sqrt();
    // n points from the line towards the disks.
    let n = if left { s * e + k * ep } else { s * e - k * ep };
    Some(Tangent {
        t1: c1 - r1 * n,
        t2: c2 - r2 * n,
    })
}

/// The intersection points of two circles; circles within `tol` of tangency meet once.
pub(crate) fn circle_circle(c1: Point, r1: f64, c2: Point, r2: f64, tol: f64) -> Vec<Point> {
    let dv = c2 - c1;
    let d = dv.norm();
    if d <= 0.0 {
        return vec![];
    }
    if d > r1 + r2 + tol || d < (r1 - r2).abs() - tol {
        return vec![];
    }
    let e = dv / d;
    if (d - (r1 + r2)).abs() <= tol || (d - (r1 - r2).abs()).abs() <= tol {
        // Tangent: the contact lies on the centre line.
        let a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
        let a = if a >= 0.0 { r1 } else { -r1 };
        return vec![c1 + a * e];
    }
    let a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    let h = (r1 * r1 - a * a).max(0.0).sqrt();
    let m = c1 + a * e;
    let p = rot90(e);
    vec![m + h * p, m - h * p]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cross, pt};

    #[test]
    fn outer_tangent_touches_both_disks_on_the_requested_side() {
        for &(c1, r1, c2, r2) in &[
            (pt(0.0, 2.0), 2.0, pt(5.0, 1.0), 1.0),
            (pt(-1.0, 0.0), 0.3, pt(2.0, 0.5), 1.7),
            (pt(0.0, 0.0), 0.0, pt(3.0, 0.0), 1.0),
        ] {
            for left in [true, false] {
                let t = outer_tangent(c1, r1, c2, r2, left).unwrap();
                // Tangency: centres at distance r from the line, on the requested side.
                let side = if left { 1.0 } else { -1.0 };
                let u = (t.t2 - t.t1).normalize();
                let d1 = cross(&u, &(c1 - t.t1)) * side;
                let d2 = cross(&u, &(c2 - t.t1)) * side;
                assert!((d1 - r1).abs() < 1e-12 && (d2 - r2).abs() < 1e-12);
                assert!(((t.t1 - c1).norm() - r1).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn intersections_lie_on_both_curves() {
        let ps = circle_circle(pt(0.0, 0.0), 1.0, pt(1.5, 0.2), 0.9, 1e-12);
        assert_eq!(ps.len(), 2);
        for p in ps {
            assert!((p.coords.norm() - 1.0).abs() < 1e-12);
            assert!(((p - pt(1.5, 0.2)).norm() - 0.9).abs() < 1e-12);
        }
        let tangent = circle_circle(pt(0.0, 0.0), 1.0, pt(2.0, 0.0), 1.0, 1e-12);
        assert_eq!(tangent.len(), 1);
        assert!((tangent[0] - pt(1.0, 0.0)).norm() < 1e-12);
        let inner = circle_circle(pt(0.0, 0.0), 2.0, pt(1.0, 0.0), 1.0, 1e-12);
        assert_eq!(inner.len(), 1);
        assert!((inner[0] - pt(2.0, 0.0)).norm() < 1e-12);
    }
}

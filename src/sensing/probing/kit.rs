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

/// The common chord of two circles whose centres differ: its midpoint m, the unit vector e̅
/// from c0 to c1 turned a quarter counterclockwise, and the half-length h² (negative where the
/// circles miss), so that the crossings are m ∓ h·e̅.
///
/// Computed from the smaller circle: m's distance a from that centre is
/// (r² + (l − R)(l + R)) / 2l, and h² = (r − a)(r + a). The textbook form from c0,
/// h² = r0² − a0², loses everything when c0's circle is large and the other small: a disk
/// of radius 2 and one of 1e-7 give h² ≈ 1e-14 as the difference of two numbers near 4, so
/// h, and the crossings, come out wrong by some 5 % of the small radius.
pub(crate) fn circle_chord(c0: Point, r0: f64, c1: Point, r1: f64) -> Option<(Point, Vector, f64)> {
    let dv = c1 - c0;
    let l = dv.norm();
    if l <= 0.0 || !l.is_finite() {
        return None;
    }
    let e = dv / l;
    // (centre, radius, unit vector to the other centre) of the smaller and the larger circle.
    let ((cs, rs, es), rb) = if r0 <= r1 {
        ((c0, r0, e), r1)
    } else {
        ((c1, r1, -e), r0)
    };
    let a = (rs * rs + (l - rb) * (l + rb)) / (2.0 * l);
    Some((cs + a * es, rot90(e), (rs - a) * (rs + a)))
}

/// The intersection points of two circles; circles within `tol` of tangency meet once.
pub(crate) fn circle_circle(c1: Point, r1: f64, c2: Point, r2: f64, tol: f64) -> Vec<Point> {
    let Some((m, p, h2)) = circle_chord(c1, r1, c2, r2) else {
        return vec![];
    };
    let d = (c2 - c1).norm();
    if d > r1 + r2 + tol || d < (r1 - r2).abs() - tol {
        return vec![];
    }
    if (d - (r1 + r2)).abs() <= tol || (d - (r1 - r2).abs()).abs() <= tol {
        // Tangent: the contact lies on the centre line, on the side of the chord's midpoint.
        let e = (c2 - c1) / d;
        let a = if (m - c1).dot(&e) >= 0.0 { r1 } else { -r1 };
        return vec![c1 + a * e];
    }
    let h = h2.max(0.0).sqrt();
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

    /// A small circle crossing a large one (the walk's last disks before a vertex beside the
    /// first, large ones): each crossing is checked against both circles, measured from each
    /// centre. From the large circle's centre the textbook formula put the crossings some 5 %
    /// of the small radius off the small circle (trial 8116: 3.9e-9 for a radius of 1.7e-7).
    #[test]
    fn crossings_of_a_small_and_a_large_circle_lie_on_both() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..5000 {
            let big = rng.random_range(0.5..3.0);
            let cb = pt(rng.random_range(-10.0..10.0), rng.random_range(-10.0..10.0));
            let small = big * 10f64.powf(rng.random_range(-9.0..-1.0));
            // The small centre just off the large circle, so that the circles cross at a fair
            // angle: within 0.9 of the small radius of it, inside or out.
            let phi = rng.random_range(0.0..std::f64::consts::TAU);
            let off = small * rng.random_range(-0.9..0.9);
            let cs = cb + (big + off) * dir(phi);
            for (c0, r0, c1, r1) in [(cb, big, cs, small), (cs, small, cb, big)] {
                let ps = circle_circle(c0, r0, c1, r1, 0.0);
                assert_eq!(ps.len(), 2);
                for p in ps {
                    // Rounding of the coordinates alone is about 2e-15 at this scale.
                    let e0 = ((p - c0).norm() - r0).abs();
                    let e1 = ((p - c1).norm() - r1).abs();
                    assert!(
                        e0.max(e1) <= 1e-13,
                        "{e0:e} {e1:e} (small radius {small:e})"
                    );
                }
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

//! Point-to-segment distance and projection.

use super::Point;

/// The closest point to `p` on the closed segment `ab`.
#[inline]
pub fn project_on_segment(p: &Point, a: &Point, b: &Point) -> Point {
    let ab = b - a;
    let l2 = ab.norm_squared();
    if l2 == 0.0 {
        return *a;
    }
    let t = ((p - a).dot(&ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

/// Euclidean distance from `p` to the closed segment `ab`.
#[inline]
pub fn point_segment_distance(p: &Point, a: &Point, b: &Point) -> f64 {
    (p - project_on_segment(p, a, b)).norm()
}

/// `a − b` exactly, as the rounded difference and its rounding error (Knuth's TwoSum).
#[inline]
fn two_diff(a: f64, b: f64) -> (f64, f64) {
    let s = a - b;
    let bb = s - a;
    (s, (a - (s - bb)) - (b + bb))
}

/// `a·b` exactly, as the rounded product and its rounding error (one fused multiply-add).
#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// A difference of points kept exactly: each coordinate as a rounded value and its error.
#[derive(Clone, Copy)]
struct ExactDiff {
    x: (f64, f64),
    y: (f64, f64),
}

impl ExactDiff {
    fn new(p: &Point, q: &Point) -> ExactDiff {
        ExactDiff {
            x: two_diff(p.x, q.x),
            y: two_diff(p.y, q.y),
        }
    }

    /// `u·v − w·z` for the exact values of four coordinates, to a relative error of about
    /// 2⁻⁵³ of the result plus 2⁻¹⁰⁴ of the terms: the leading products are exact, their
    /// difference is taken with its error, and only second-order terms are rounded.
    fn det(u: (f64, f64), v: (f64, f64), w: (f64, f64), z: (f64, f64)) -> f64 {
        let (p, pe) = two_prod(u.0, v.0);
        let (q, qe) = two_prod(w.0, z.0);
        let (d, de) = two_diff(p, q);
        let small = u.0 * v.1 + u.1 * v.0 + u.1 * v.1 - (w.0 * z.1 + w.1 * z.0 + w.1 * z.1);
        d + (de + (pe - qe) + small)
    }

    /// `self × o`.
    fn cross(&self, o: &ExactDiff) -> f64 {
        ExactDiff::det(self.x, o.y, self.y, o.x)
    }

    /// `self · o`.
    fn dot(&self, o: &ExactDiff) -> f64 {
        let neg = |(h, l): (f64, f64)| (-h, -l);
        ExactDiff::det(self.x, o.x, self.y, neg(o.y))
    }

    /// The length, to a relative error of about 2⁻⁵².
    fn norm(&self) -> f64 {
        let n = self.x.0.hypot(self.y.0);
        if n == 0.0 {
            return 0.0;
        }
        n + (self.x.0 * self.x.1 + self.y.0 * self.y.1) / n
    }
}

/// Euclidean distance from `p` to the closed segment `ab`, computed from the exact differences
/// of the coordinates, so that its error is a few units in the last place of the distance
/// itself, not of the coordinates.
///
/// [`point_segment_distance`] rounds the foot of the perpendicular to the coordinates' precision
/// (about 2⁻⁵² |p|), so a point 10⁻¹⁰ from an edge at coordinates near 10 reads with a relative
/// error near 10⁻⁵. Here the cross and dot products are formed from the exact differences
/// `p − a` and `b − a` with error-free products, and the distance is rounded once at the end:
/// within 4 units in the last place of the true distance of the given floating-point points.
///
/// ```
/// use tabletop::geometry::{point_segment_distance, point_segment_distance_accurate, pt};
/// // A point about 1e-12 from a segment near (10, 10). Its distance, from the exact rational
/// // values of these f64 coordinates, rounded once: 1.0013358683501215e-12.
/// let (a, b) = (pt(10.0, 10.0), pt(11.3, 10.7));
/// let p = pt(10.480999999999526, 10.259000000000881);
/// let truth = 1.0013358683501215e-12;
/// let accurate = point_segment_distance_accurate(&p, &a, &b);
/// assert!((accurate - truth).abs() <= 2.0 * f64::EPSILON * truth);
/// // The foot of the perpendicular, rounded near 10, costs the plain formula 7e-4 of it.
/// let plain = point_segment_distance(&p, &a, &b);
/// assert!((plain - truth).abs() > 1e-4 * truth);
/// ```
pub fn point_segment_distance_accurate(p: &Point, a: &Point, b: &Point) -> f64 {
    let e = ExactDiff::new(b, a);
    let w = ExactDiff::new(p, a);
    let len = e.norm();
    if len == 0.0 {
        return w.norm();
    }
    // The foot's side of a and of b, from exact-difference dot products (their signs are
    // right but for a relative error near 2⁻¹⁰⁴ of the terms).
    if w.dot(&e) <= 0.0 {
        return w.norm();
    }
    let wb = ExactDiff::new(p, b);
    if wb.dot(&e) >= 0.0 {
        return wb.norm();
    }
    e.cross(&w).abs() / len
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;

    #[test]
    fn distance_matches_dense_sampling() {
        let (a, b) = (pt(-1.0, 0.5), pt(2.0, 1.5));
        for &p in &[pt(0.0, 0.0), pt(5.0, 5.0), pt(-3.0, 0.0), pt(0.5, 1.0)] {
            let brute = (0..=100_000)
                .map(|i| {
                    let t = i as f64 / 100_000.0;
                    (p - (a + (b - a) * t)).norm()
                })
                .fold(f64::INFINITY, f64::min);
            assert!((point_segment_distance(&p, &a, &b) - brute).abs() < 1e-4);
        }
    }

    const UNIT: f64 = 1.0 / (1u64 << 40) as f64;

    /// The distance from grid point p to the segment between grid points a and b, from exact
    /// integer arithmetic: the cross product, the dot products and the squared lengths are
    /// exact `i128`s, each rounded once to `f64` (about 2 units in the last place in all).
    fn exact(p: (i128, i128), a: (i128, i128), b: (i128, i128)) -> f64 {
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let (wx, wy) = (p.0 - a.0, p.1 - a.1);
        let len2 = ex * ex + ey * ey;
        let t = wx * ex + wy * ey;
        let norm = |x: i128, y: i128| ((x * x + y * y) as f64).sqrt() * UNIT;
        if t <= 0 {
            norm(wx, wy)
        } else if t >= len2 {
            norm(p.0 - b.0, p.1 - b.1)
        } else {
            ((ex * wy - ey * wx).abs() as f64) / (len2 as f64).sqrt() * UNIT
        }
    }

    fn grid(x: f64) -> i128 {
        (x / UNIT).round() as i128
    }

    fn at(q: (i128, i128)) -> Point {
        pt(q.0 as f64 * UNIT, q.1 as f64 * UNIT)
    }

    /// Coordinates on a grid of 2⁻⁴⁰ near 10, where [`exact`] is the reference.
    #[test]
    fn accurate_distance_matches_exact_integer_arithmetic_near_ten() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (mut worst, mut worst_plain) = (0.0f64, 0.0f64);
        for _ in 0..20_000 {
            // A segment of length 1e-4 to 2 near (10, 10), and a point at 1e-11 to 1e-3 off
            // its line, at a foot anywhere from before a to past b.
            let a = (
                grid(10.0 + rng.random::<f64>()),
                grid(10.0 + rng.random::<f64>()),
            );
            let len = 10f64.powf(rng.random_range(-4.0..0.3));
            let th = rng.random_range(0.0..std::f64::consts::TAU);
            let b = (a.0 + grid(len * th.cos()), a.1 + grid(len * th.sin()));
            let s = rng.random_range(-0.2..1.2) * len;
            let h =
                10f64.powf(rng.random_range(-11.0..-3.0)) * if rng.random() { 1.0 } else { -1.0 };
            let p = (
                a.0 + grid(s * th.cos() - h * th.sin()),
                a.1 + grid(s * th.sin() + h * th.cos()),
            );
            let truth = exact(p, a, b);
            if truth == 0.0 {
                continue;
            }
            let got = point_segment_distance_accurate(&at(p), &at(a), &at(b));
            let plain = point_segment_distance(&at(p), &at(a), &at(b));
            worst = worst.max((got - truth).abs() / truth);
            worst_plain = worst_plain.max((plain - truth).abs() / truth);
        }
        // The reference is itself rounded about 2 units in the last place.
        assert!(worst < 8.0 * f64::EPSILON, "relative error {worst:e}");
        // And the plain formula is far from that here, so the test tells the two apart.
        assert!(
            worst_plain > 1e-6,
            "plain relative error only {worst_plain:e}"
        );
    }

    /// A polygon's boundary distance (the plain distance picks the candidate edges, the
    /// accurate one measures them) against the exact distance to its nearest edge, for points
    /// 1e-12 to 1e-3 outside an edge or a vertex of random convex polygons near (10, 10).
    #[test]
    fn boundary_distance_matches_exact_integer_arithmetic_near_ten() {
        use crate::geometry::Polygon;
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (mut worst, mut points) = (0.0f64, 0);
        for _ in 0..2000 {
            let n = rng.random_range(3..40);
            let mut th: Vec<f64> = (0..n)
                .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
                .collect();
            th.sort_by(f64::total_cmp);
            th.dedup_by(|x, y| (*x - *y).abs() < 1e-3);
            if th.len() < 3 {
                continue;
            }
            let vs: Vec<(i128, i128)> = th
                .iter()
                .map(|t| (grid(10.0 + t.cos()), grid(10.0 + t.sin())))
                .collect();
            let Ok(poly) = Polygon::new(vs.iter().map(|&v| at(v)).collect()) else {
                continue;
            };
            for _ in 0..20 {
                // Off edge i, at a foot from just before its start to just past its end.
                let i = rng.random_range(0..vs.len());
                let (a, b) = (vs[i], vs[(i + 1) % vs.len()]);
                let (ex, ey) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
                let len = ex.hypot(ey);
                let s = rng.random_range(-0.01..1.01);
                let h = 10f64.powf(rng.random_range(-12.0..-3.0)) / UNIT;
                let p = (
                    a.0 + (s * ex + h * ey / len).round() as i128,
                    a.1 + (s * ey - h * ex / len).round() as i128,
                );
                if poly.contains(&at(p)) {
                    continue;
                }
                let truth = (0..vs.len())
                    .map(|j| exact(p, vs[j], vs[(j + 1) % vs.len()]))
                    .fold(f64::INFINITY, f64::min);
                let got = poly.boundary_distance(&at(p));
                worst = worst.max((got - truth).abs() / truth);
                points += 1;
            }
        }
        assert!(points > 20_000, "only {points} points outside");
        assert!(worst < 8.0 * f64::EPSILON, "relative error {worst:e}");
    }

    #[test]
    fn accurate_distance_of_degenerate_segments_and_endpoints() {
        let a = pt(10.1, -3.7);
        assert_eq!(point_segment_distance_accurate(&a, &a, &a), 0.0);
        assert_eq!(point_segment_distance_accurate(&pt(13.1, 0.3), &a, &a), 5.0);
        let b = pt(12.5, 1.9);
        assert_eq!(point_segment_distance_accurate(&b, &a, &b), 0.0);
        assert_eq!(point_segment_distance_accurate(&a, &a, &b), 0.0);
    }
}

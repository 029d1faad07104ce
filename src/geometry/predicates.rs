//! Robust orientation predicates: the one kernel every combinatorial decision goes through.
//!
//! Adaptive-precision arithmetic (Shewchuk's predicates, through the `robust` crate), so the sign
//! returned is exact for every pair of finite f64 inputs.

use super::Point;

/// Which side of a directed line a point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// Counterclockwise: `c` is to the left of `a → b`.
    Left,
    /// Clockwise: `c` is to the right of `a → b`.
    Right,
    /// The three points are collinear (exactly).
    Collinear,
}

/// Twice the signed area of triangle `abc`, computed with adaptive precision: positive when
/// `a, b, c` turn counterclockwise. The sign is exact; the magnitude is accurate to rounding.
#[inline]
pub fn orient2d(a: &Point, b: &Point, c: &Point) -> f64 {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
}

/// The exact orientation of `c` relative to the directed line `a → b`.
#[inline]
pub fn orientation(a: &Point, b: &Point, c: &Point) -> Orientation {
    let d = orient2d(a, b, c);
    if d > 0.0 {
        Orientation::Left
    } else if d < 0.0 {
        Orientation::Right
    } else {
        Orientation::Collinear
    }
}

/// Whether closed segments `ab` and `cd` share at least one point (exact).
pub fn segments_intersect(a: &Point, b: &Point, c: &Point, d: &Point) -> bool {
    let o1 = orientation(a, b, c);
    let o2 = orientation(a, b, d);
    let o3 = orientation(c, d, a);
    let o4 = orientation(c, d, b);
    use Orientation::Collinear as C;
    if o1 != o2 && o3 != o4 && o1 != C && o2 != C && o3 != C && o4 != C {
        return true;
    }
    (o1 == C && on_segment(a, b, c))
        || (o2 == C && on_segment(a, b, d))
        || (o3 == C && on_segment(c, d, a))
        || (o4 == C && on_segment(c, d, b))
}

/// For `p` collinear with `ab`: whether `p` lies within the closed segment's bounding box.
#[inline]
pub fn on_segment(a: &Point, b: &Point, p: &Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;

    #[test]
    fn orientation_is_exact_near_degeneracy() {
        // The classic failure of naive evaluation: points nearly on a line with large coordinates.
        let a = pt(12.0, 12.0);
        let b = pt(24.0, 24.0);
        for i in 0..64 {
            let c = pt(0.5 + i as f64 * f64::EPSILON, 0.5);
            // Exact answer: left iff c.y > c.x, right iff c.y < c.x.
            let expect = if c.y > c.x {
                Orientation::Left
            } else if c.y < c.x {
                Orientation::Right
            } else {
                Orientation::Collinear
            };
            assert_eq!(orientation(&a, &b, &c), expect, "i = {i}");
        }
    }

    #[test]
    fn segment_intersection_cases() {
        let (a, b) = (pt(0.0, 0.0), pt(2.0, 0.0));
        assert!(segments_intersect(&a, &b, &pt(1.0, -1.0), &pt(1.0, 1.0)));
        assert!(segments_intersect(&a, &b, &pt(2.0, 0.0), &pt(3.0, 1.0))); // touch at endpoint
        assert!(segments_intersect(&a, &b, &pt(1.0, 0.0), &pt(3.0, 0.0))); // collinear overlap
        assert!(!segments_intersect(&a, &b, &pt(3.0, 0.0), &pt(4.0, 0.0)));
        assert!(!segments_intersect(&a, &b, &pt(0.0, 1.0), &pt(2.0, 1.0)));
    }
}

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
}

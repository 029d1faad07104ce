//! Convex hull (Andrew's monotone chain with exact orientation tests).

use super::predicates::orient2d;
use super::Point;

/// The convex hull of `points`, counterclockwise, with collinear points removed.
///
/// Returns fewer than three points when the input has fewer than three distinct points or when
/// all points are collinear (then the two extreme points, or the single point). Points with a
/// NaN or infinite coordinate, or one beyond ±1e150 (where the orientation test's products
/// overflow), are ignored: no orientation test can place them. O(n log n).
///
/// ```
/// use tabletop::geometry::{convex_hull, pt};
/// let h = convex_hull(&[pt(0.0, 0.0), pt(1.0, 0.0), pt(0.5, 0.2), pt(1.0, 1.0), pt(0.0, 1.0)]);
/// assert_eq!(h.len(), 4);
/// ```
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = points
        .iter()
        .filter(|p| p.x.abs() <= 1e150 && p.y.abs() <= 1e150)
        .copied()
        .collect();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut lower: Vec<Point> = Vec::with_capacity(pts.len());
    for p in &pts {
        while lower.len() >= 2
            && orient2d(&lower[lower.len() - 2], &lower[lower.len() - 1], p) <= 0.0
        {
            lower.pop();
        }
        lower.push(*p);
    }
    let mut upper: Vec<Point> = Vec::with_capacity(pts.len());
    for p in pts.iter().rev() {
        while upper.len() >= 2
            && orient2d(&upper[upper.len() - 2], &upper[upper.len() - 1], p) <= 0.0
        {
            upper.pop();
        }
        upper.push(*p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    if lower.len() == 2 && lower[0] == lower[1] {
        lower.pop();
    }
    lower
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::predicates::{orientation, Orientation};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn hull_contains_all_points_and_vertices_are_extreme() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for trial in 0..300 {
            let n = 3 + trial % 40;
            // Snap to a coarse grid to create many collinear and repeated points.
            let pts: Vec<Point> = (0..n)
                .map(|_| Point::new(rng.random_range(0..8) as f64, rng.random_range(0..8) as f64))
                .collect();
            let h = convex_hull(&pts);
            if h.len() < 3 {
                continue;
            }
            // Every input point is inside or on the hull (brute force).
            for p in &pts {
                for i in 0..h.len() {
                    let o = orientation(&h[i], &h[(i + 1) % h.len()], p);
                    assert_ne!(o, Orientation::Right);
                }
            }
            // Every hull vertex is strictly convex, and is an input point.
            for i in 0..h.len() {
                let o = orientation(
                    &h[(i + h.len() - 1) % h.len()],
                    &h[i],
                    &h[(i + 1) % h.len()],
                );
                assert_eq!(o, Orientation::Left);
                assert!(pts.contains(&h[i]));
            }
        }
    }

    #[test]
    fn degenerate_inputs() {
        assert_eq!(convex_hull(&[]).len(), 0);
        let p = Point::new(1.0, 2.0);
        assert_eq!(convex_hull(&[p, p, p]), vec![p]);
        let line = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0),
        ];
        assert_eq!(convex_hull(&line), vec![line[0], line[2]]);
    }
}

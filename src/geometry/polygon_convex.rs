//! The convex polygon type: support function, supporting lines, tangents, width.

use super::predicates::{orient2d, orientation, Orientation};
use super::{convex_hull, cross, Point, Polygon, PolygonError, Pose, Vector};
use std::ops::Deref;

/// A strictly convex polygon (counterclockwise, no collinear vertices).
///
/// Dereferences to [`Polygon`], so area, centroid, containment and distance are shared.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPolygon {
    poly: Polygon,
}

/// The two outermost occluding rays of a convex polygon seen from an exterior point.
///
/// Seen from the apex, `left` is the counterclockwise-most ray (the polygon lies to its right)
/// and `right` the clockwise-most one (the polygon lies to its left). Where an edge lies along a
/// ray, the nearer of its two vertices is reported.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangents {
    /// The apex.
    pub apex: Point,
    /// Index of the vertex touched by the left ray.
    pub left_vertex: usize,
    /// Index of the vertex touched by the right ray.
    pub right_vertex: usize,
    /// Unit direction of the left ray.
    pub left: Vector,
    /// Unit direction of the right ray.
    pub right: Vector,
}

impl Tangents {
    /// The cone's opening angle, in (0, π).
    pub fn opening(&self) -> f64 {
        cross(&self.right, &self.left).atan2(self.right.dot(&self.left))
    }
}

impl Deref for ConvexPolygon {
    type Target = Polygon;
    fn deref(&self) -> &Polygon {
        &self.poly
    }
}

impl ConvexPolygon {
    /// Validates a vertex list as a convex polygon (either orientation; consecutive collinear
    /// vertices dropped). A reflex vertex is an error naming it (index as given).
    ///
    /// ```
    /// use tabletop::geometry::{pt, ConvexPolygon, PolygonError};
    /// let l = vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 1.0), pt(1.0, 1.0), pt(1.0, 2.0), pt(0.0, 2.0)];
    /// assert_eq!(ConvexPolygon::new(l), Err(PolygonError::Reflex { vertex: 3 }));
    /// ```
    pub fn new(vertices: Vec<Point>) -> Result<ConvexPolygon, PolygonError> {
        let n = vertices.len();
        let poly = Polygon::new(vertices.clone())?;
        let s = super::polygon::signed_area(&vertices).signum();
        for i in 0..n {
            let o = orient2d(
                &vertices[(i + n - 1) % n],
                &vertices[i],
                &vertices[(i + 1) % n],
            );
            if o * s < 0.0 {
                return Err(PolygonError::Reflex { vertex: i });
            }
        }
        Self::from_polygon(poly)
    }

    /// A convex polygon from a validated polygon, or the first reflex vertex (stored order).
    pub fn from_polygon(poly: Polygon) -> Result<ConvexPolygon, PolygonError> {
        match poly.reflex_vertices().first() {
            Some(&vertex) => Err(PolygonError::Reflex { vertex }),
            None => Ok(ConvexPolygon { poly }),
        }
    }

    /// The convex hull of a point set, or `None` when it has no area.
    pub fn hull_of(points: &[Point]) -> Option<ConvexPolygon> {
        let h = convex_hull(points);
        if h.len() < 3 {
            return None;
        }
        Some(ConvexPolygon {
            poly: Polygon::from_ccw_unchecked(h),
        })
    }

    /// The underlying polygon.
    pub fn polygon(&self) -> &Polygon {
        &self.poly
    }

    /// The convex polygon mapped by `pose`.
    pub fn transformed(&self, pose: &Pose) -> ConvexPolygon {
        ConvexPolygon {
            poly: self.poly.transformed(pose),
        }
    }

    /// Index of a vertex maximising `⟨v, dir⟩` (the lowest index among ties). O(n).
    pub fn support_vertex(&self, dir: &Vector) -> usize {
        let vs = self.vertices();
        let mut best = 0;
        let mut bv = vs[0].coords.dot(dir);
        for (i, v) in vs.iter().enumerate().skip(1) {
            let d = v.coords.dot(dir);
            if d > bv {
                best = i;
                bv = d;
            }
        }
        best
    }

    /// The support function `h(dir) = max ⟨v, dir⟩`.
    pub fn support(&self, dir: &Vector) -> f64 {
        self.vertex(self.support_vertex(dir)).coords.dot(dir)
    }

    /// The supporting line with outward normal `normal` (any length): a point on it (a vertex)
    /// and the unit normal. The polygon lies in `⟨x − p, n⟩ ≤ 0`.
    pub fn supporting_line(&self, normal: &Vector) -> (Point, Vector) {
        let n = normal.normalize();
        (self.vertex(self.support_vertex(&n)), n)
    }

    /// The two outermost occluding rays from `apex`, or `None` when `apex` is inside or on the
    /// polygon. O(n).
    pub fn tangents_from(&self, apex: &Point) -> Option<Tangents> {
        if self.contains(apex) {
            return None;
        }
        let vs = self.vertices();
        let n = vs.len();
        // Vertex i is the right tangent vertex when edge (i-1, i) faces the apex-side inequality
        // flip: apex sees edge (i-1,i) from outside and edge (i, i+1) from inside, or vice versa.
        let visible = |i: usize| orient2d(&vs[i], &vs[(i + 1) % n], apex) < 0.0; // edge i faces apex
        let mut left = None;
        let mut right = None;
        for i in 0..n {
            let prev = visible((i + n - 1) % n);
            let next = visible(i);
            if !prev && next {
                // Walking counterclockwise, the boundary enters the chain of edges facing the
                // apex at i: seen from the apex this is the counterclockwise-most point.
                left = Some(i);
            }
            if prev && !next {
                right = Some(i);
            }
        }
        let (mut l, mut r) = (left?, right?);
        // Ties: an edge along the ray; prefer the nearer vertex.
        let nearer = |a: usize, b: usize| {
            if (vs[a] - apex).norm_squared() <= (vs[b] - apex).norm_squared() {
                a
            } else {
                b
            }
        };
        let lp = (l + n - 1) % n;
        if orientation(apex, &vs[l], &vs[lp]) == Orientation::Collinear {
            l = nearer(l, lp);
        }
        let rn = (r + 1) % n;
        if orientation(apex, &vs[r], &vs[rn]) == Orientation::Collinear {
            r = nearer(r, rn);
        }
        Some(Tangents {
            apex: *apex,
            left_vertex: l,
            right_vertex: r,
            left: (vs[l] - apex).normalize(),
            right: (vs[r] - apex).normalize(),
        })
    }

    /// Width in the direction `dir` (unit): `h(dir) + h(−dir)`.
    pub fn width_in(&self, dir: &Vector) -> f64 {
        self.support(dir) + self.support(&-dir)
    }

    /// Minimum width (rotating calipers, O(n)): the smallest distance between two parallel
    /// supporting lines. Returns the width and the index `i` of the edge `(v_i, v_{i+1})` that lies
    /// on one of the two lines (the minimum is always attained with an edge flush).
    pub fn min_width(&self) -> (f64, usize) {
        let vs = self.vertices();
        let n = vs.len();
        let mut j = 1;
        let mut best = (f64::INFINITY, 0);
        for i in 0..n {
            let a = vs[i];
            let b = vs[(i + 1) % n];
            let e = b - a;
            let len = e.norm();
            let h = |k: usize| cross(&e, &(vs[k % n] - a));
            while h(j + 1) > h(j) {
                j += 1;
            }
            let w = h(j) / len;
            if w < best.0 {
                best = (w, i);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{pt, random};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn tangents_match_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..500 {
            let poly = random::hull_of_points_in_disc(&mut rng, 12, 1.0);
            let ang: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let r: f64 = rng.random_range(1.05..5.0);
            let apex = pt(r * ang.cos(), r * ang.sin());
            let t = poly.tangents_from(&apex).unwrap();
            // Brute force: the ray angle extremes over all vertices.
            let mid = (poly.centroid() - apex).normalize();
            let angle_of = |v: &Point| {
                let d = v - apex;
                cross(&mid, &d).atan2(mid.dot(&d))
            };
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for v in poly.vertices() {
                lo = lo.min(angle_of(v));
                hi = hi.max(angle_of(v));
            }
            assert!((angle_of(&poly.vertex(t.left_vertex)) - hi).abs() < 1e-12);
            assert!((angle_of(&poly.vertex(t.right_vertex)) - lo).abs() < 1e-12);
            assert!(t.opening() > 0.0);
        }
        let sq = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)])
            .unwrap();
        assert!(sq.tangents_from(&pt(0.5, 0.5)).is_none());
        assert!(sq.tangents_from(&pt(1.0, 0.5)).is_none());
        // Edge along the ray: nearer vertex reported.
        let t = sq.tangents_from(&pt(-1.0, 0.0)).unwrap();
        assert_eq!(sq.vertex(t.left_vertex), pt(0.0, 1.0));
        assert_eq!(sq.vertex(t.right_vertex), pt(0.0, 0.0));
    }

    #[test]
    fn min_width_matches_dense_direction_sweep() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for _ in 0..200 {
            let poly = random::hull_of_points_in_square(&mut rng, 30, 2.0);
            let (w, i) = poly.min_width();
            let mut brute = f64::INFINITY;
            for k in 0..20_000 {
                let a = std::f64::consts::PI * k as f64 / 20_000.0;
                brute = brute.min(poly.width_in(&Vector::new(a.cos(), a.sin())));
            }
            assert!(w <= brute + 1e-12, "{w} > {brute}");
            assert!(brute - w < 1e-3);
            // The reported edge is flush with a supporting line at that width.
            let e = poly.vertex(i + 1) - poly.vertex(i);
            let nrm = Vector::new(e.y, -e.x).normalize();
            assert!((poly.width_in(&nrm) - w).abs() < 1e-12);
        }
    }

    #[test]
    fn support_is_max_dot() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let poly = random::circular_march(&mut rng, 9, 1.0);
        for k in 0..100 {
            let a = k as f64 * 0.1;
            let d = Vector::new(a.cos(), a.sin());
            let brute = poly
                .vertices()
                .iter()
                .map(|v| v.coords.dot(&d))
                .fold(f64::MIN, f64::max);
            assert_eq!(poly.support(&d), brute);
        }
    }
}

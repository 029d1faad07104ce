//! The validated simple polygon type.

use super::predicates::{orient2d, orientation, segments_intersect, Orientation};
use super::{distance::point_segment_distance, Point, Pose, Vector};
use thiserror::Error;

/// Why a vertex list is not a valid simple polygon. Indices name vertices of the list as given
/// (0-based), before any reordering.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PolygonError {
    /// A coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// The offending vertex.
        vertex: usize,
    },
    /// Two vertices coincide exactly.
    #[error("vertex {vertex} repeats vertex {first}")]
    Repeated {
        /// The later of the two equal vertices.
        vertex: usize,
        /// The earlier one.
        first: usize,
    },
    /// Fewer than three distinct vertices were given.
    #[error("a polygon needs at least 3 distinct vertices, got {count}")]
    TooFew {
        /// How many were given.
        count: usize,
    },
    /// Two edges cross or overlap.
    #[error("edge from vertex {edge_a} crosses edge from vertex {edge_b} (self-intersection)")]
    SelfIntersection {
        /// First vertex of one edge.
        edge_a: usize,
        /// First vertex of the other edge.
        edge_b: usize,
    },
    /// The vertices enclose no area (all collinear, or a spike folds back on itself).
    #[error("polygon has zero area (vertex {vertex} folds back along its neighbours)")]
    ZeroArea {
        /// A vertex at which the boundary degenerates.
        vertex: usize,
    },
    /// A convex polygon was required but this vertex is reflex.
    #[error("vertex {vertex} is reflex: the polygon is not convex")]
    Reflex {
        /// The reflex vertex.
        vertex: usize,
    },
    /// The polygon's coordinates are too large for its area to be represented.
    #[error("vertex {vertex} is too far from the origin (|coordinate| > 1e150)")]
    OutOfRange {
        /// The offending vertex.
        vertex: usize,
    },
}

/// Something tolerated while building a polygon.
#[derive(Clone, Debug, PartialEq)]
pub enum PolygonWarning {
    /// A vertex lay exactly on the segment between its neighbours and was dropped.
    CollinearDropped {
        /// The dropped vertex (index in the list as given).
        vertex: usize,
    },
}

impl std::fmt::Display for PolygonWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolygonWarning::CollinearDropped { vertex } => {
                write!(
                    f,
                    "vertex {vertex} is collinear with its neighbours and was dropped"
                )
            }
        }
    }
}

/// Where a point lies relative to a polygon (exact).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Containment {
    /// Strictly inside.
    Inside,
    /// On an edge or a vertex.
    Boundary,
    /// Strictly outside.
    Outside,
}

/// A simple polygon (no self-intersections, no repeated vertices, no consecutive collinear
/// vertices, positive area), stored counterclockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point>,
}

/// Coordinates beyond this are rejected: squares of them would overflow in area computations.
const MAX_COORD: f64 = 1e150;

impl Polygon {
    /// Validates a vertex list (either orientation) and stores it counterclockwise.
    ///
    /// Fails on a non-finite or huge coordinate, a repeated vertex, fewer than three distinct
    /// vertices, zero area, or a self-intersection, naming the vertex. Consecutive collinear
    /// vertices are dropped; use [`Polygon::new_with_warnings`] to hear about them.
    ///
    /// ```
    /// use tabletop::geometry::{pt, Polygon};
    /// let square = Polygon::new(vec![pt(0.0, 0.0), pt(0.0, 1.0), pt(1.0, 1.0), pt(1.0, 0.0)]).unwrap();
    /// assert_eq!(square.area(), 1.0); // clockwise input, stored counterclockwise
    /// assert!(Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 0.0)]).is_err());
    /// ```
    pub fn new(vertices: Vec<Point>) -> Result<Polygon, PolygonError> {
        Self::new_with_warnings(vertices).map(|(p, _)| p)
    }

    /// As [`Polygon::new`], also returning the collinear vertices that were dropped.
    pub fn new_with_warnings(
        vertices: Vec<Point>,
    ) -> Result<(Polygon, Vec<PolygonWarning>), PolygonError> {
        for (i, v) in vertices.iter().enumerate() {
            if !v.x.is_finite() || !v.y.is_finite() {
                return Err(PolygonError::NonFinite { vertex: i });
            }
            if v.x.abs() > MAX_COORD || v.y.abs() > MAX_COORD {
                return Err(PolygonError::OutOfRange { vertex: i });
            }
        }
        check_repeats(&vertices)?;
        if vertices.len() < 3 {
            return Err(PolygonError::TooFew {
                count: vertices.len(),
            });
        }
        // Drop consecutive collinear vertices, repeatedly, remembering original indices.
        let mut idx: Vec<usize> = (0..vertices.len()).collect();
        let mut warnings = Vec::new();
        let mut changed = true;
        while changed && idx.len() >= 3 {
            changed = false;
            let n = idx.len();
            let mut keep = Vec::with_capacity(n);
            for k in 0..n {
                let a = &vertices[idx[(k + n - 1) % n]];
                let b = &vertices[idx[k]];
                let c = &vertices[idx[(k + 1) % n]];
                if orientation(a, b, c) == Orientation::Collinear {
                    // b between a and c: a harmless extra vertex. Otherwise the boundary folds.
                    let between = (b - a).dot(&(c - b)) > 0.0;
                    if !between {
                        return Err(PolygonError::ZeroArea { vertex: idx[k] });
                    }
                    warnings.push(PolygonWarning::CollinearDropped { vertex: idx[k] });
                    changed = true;
                    // Drop this one only; re-examine the rest next sweep.
                    keep.extend(idx[k + 1..].iter().copied());
                    break;
                }
                keep.push(idx[k]);
            }
            idx = keep;
        }
        if idx.len() < 3 {
            return Err(PolygonError::ZeroArea {
                vertex: idx.first().copied().unwrap_or(0),
            });
        }
        check_simple(&vertices, &idx)?;
        let mut vs: Vec<Point> = idx.iter().map(|&i| vertices[i]).collect();
        let a = signed_area(&vs);
        if a == 0.0 {
            return Err(PolygonError::ZeroArea { vertex: idx[0] });
        }
        if a < 0.0 {
            vs.reverse();
        }
        Ok((Polygon { vertices: vs }, warnings))
    }

    /// Builds a polygon from vertices already known to be valid and counterclockwise
    /// (checked in debug builds).
    pub(crate) fn from_ccw_unchecked(vertices: Vec<Point>) -> Polygon {
        debug_assert!(vertices.len() >= 3 && signed_area(&vertices) > 0.0);
        Polygon { vertices }
    }

    /// The vertices, counterclockwise.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a polygon has at least three vertices.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Vertex `i` modulo `n`.
    #[inline]
    pub fn vertex(&self, i: usize) -> Point {
        self.vertices[i % self.vertices.len()]
    }

    /// The edges `(v_i, v_{i+1})`, counterclockwise.
    pub fn edges(&self) -> impl Iterator<Item = (Point, Point)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// Area (positive).
    pub fn area(&self) -> f64 {
        signed_area(&self.vertices)
    }

    /// Perimeter.
    pub fn perimeter(&self) -> f64 {
        self.edges().map(|(a, b)| (b - a).norm()).sum()
    }

    /// The area centroid (centre of mass of a uniform lamina).
    pub fn centroid(&self) -> Point {
        // Shift to the first vertex for accuracy far from the origin.
        let o = self.vertices[0];
        let (mut a2, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for (p, q) in self.edges() {
            let (p, q) = (p - o, q - o);
            let c = p.x * q.y - q.x * p.y;
            a2 += c;
            cx += (p.x + q.x) * c;
            cy += (p.y + q.y) * c;
        }
        Point::new(o.x + cx / (3.0 * a2), o.y + cy / (3.0 * a2))
    }

    /// Second moment of area about the centroid (polar), per unit density.
    pub fn polar_moment_about_centroid(&self) -> f64 {
        let c = self.centroid();
        let mut j = 0.0;
        for (p, q) in self.edges() {
            let (p, q) = (p - c, q - c);
            let cr = p.x * q.y - q.x * p.y;
            j += cr * (p.dot(&p) + p.dot(&q) + q.dot(&q));
        }
        j / 12.0
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub fn aabb(&self) -> (Point, Point) {
        let mut lo = self.vertices[0];
        let mut hi = lo;
        for v in &self.vertices {
            lo.x = lo.x.min(v.x);
            lo.y = lo.y.min(v.y);
            hi.x = hi.x.max(v.x);
            hi.y = hi.y.max(v.y);
        }
        (lo, hi)
    }

    /// The largest distance from the centroid to a vertex: a size scale for tolerances.
    pub fn radius_about_centroid(&self) -> f64 {
        let c = self.centroid();
        self.vertices
            .iter()
            .map(|v| (v - c).norm())
            .fold(0.0, f64::max)
    }

    /// Indices of reflex vertices (interior angle above π).
    pub fn reflex_vertices(&self) -> Vec<usize> {
        let n = self.len();
        (0..n)
            .filter(|&i| {
                orientation(
                    &self.vertices[(i + n - 1) % n],
                    &self.vertices[i],
                    &self.vertices[(i + 1) % n],
                ) == Orientation::Right
            })
            .collect()
    }

    /// Whether every vertex is convex.
    pub fn is_convex(&self) -> bool {
        self.reflex_vertices().is_empty()
    }

    /// Exact location of `p` relative to the polygon (winding-number test with exact predicates).
    pub fn containment(&self, p: &Point) -> Containment {
        let mut winding = 0i32;
        for (a, b) in self.edges() {
            let o = orient2d(&a, &b, p);
            if o == 0.0 && super::predicates::on_segment(&a, &b, p) {
                return Containment::Boundary;
            }
            if a.y <= p.y {
                if b.y > p.y && o > 0.0 {
                    winding += 1;
                }
            } else if b.y <= p.y && o < 0.0 {
                winding -= 1;
            }
        }
        if winding != 0 {
            Containment::Inside
        } else {
            Containment::Outside
        }
    }

    /// Whether `p` is inside or on the boundary.
    pub fn contains(&self, p: &Point) -> bool {
        self.containment(p) != Containment::Outside
    }

    /// Euclidean distance from `p` to the boundary, within a few units in the last place of the
    /// distance itself (O(n)).
    ///
    /// Every edge is measured with [`point_segment_distance`], whose error is a few units in the
    /// last place of the coordinates; the edges that could be nearest within that error are
    /// measured again with [`super::point_segment_distance_accurate`]. A proximity probe at
    /// 10⁻¹⁰ from an edge near coordinates 10 thus reads to about 10⁻²⁶, not 10⁻¹⁵.
    pub fn boundary_distance(&self, p: &Point) -> f64 {
        let scale = self.vertices.iter().fold(p.x.abs().max(p.y.abs()), |m, v| {
            m.max(v.x.abs().max(v.y.abs()))
        });
        // A generous bound on the error of the plain distance: the foot is rounded at the
        // coordinates' precision, then subtracted from p. An edge can be the nearest only if
        // its plain distance is within twice that of the smallest.
        let slack = 2.0 * (64.0 * f64::EPSILON * scale);
        let mut plain = f64::INFINITY;
        let mut near: smallvec::SmallVec<[(Point, Point, f64); 4]> = smallvec::SmallVec::new();
        for (a, b) in self.edges() {
            let d = point_segment_distance(p, &a, &b);
            if d <= plain + slack {
                if d < plain {
                    plain = d;
                    near.retain(|e| e.2 <= plain + slack);
                }
                near.push((a, b, d));
            }
        }
        near.iter()
            .map(|(a, b, _)| super::point_segment_distance_accurate(p, a, b))
            .fold(f64::INFINITY, f64::min)
    }

    /// The polygon mapped by `pose`.
    pub fn transformed(&self, pose: &Pose) -> Polygon {
        Polygon {
            vertices: self.vertices.iter().map(|v| pose.apply(v)).collect(),
        }
    }

    /// The polygon translated by `t`.
    pub fn translated(&self, t: &Vector) -> Polygon {
        Polygon {
            vertices: self.vertices.iter().map(|v| v + t).collect(),
        }
    }

    /// The polygon scaled by `s > 0` about the origin.
    pub fn scaled(&self, s: f64) -> Polygon {
        assert!(
            s > 0.0 && s.is_finite(),
            "scale must be positive and finite"
        );
        Polygon {
            vertices: self
                .vertices
                .iter()
                .map(|v| Point::from(v.coords * s))
                .collect(),
        }
    }

    /// The convex hull of the vertices.
    pub fn convex_hull(&self) -> super::ConvexPolygon {
        super::ConvexPolygon::hull_of(&self.vertices).expect("a valid polygon has a proper hull")
    }

    /// Whether two polygons' closed regions intersect (edges cross, or one contains the other).
    pub fn intersects(&self, other: &Polygon) -> bool {
        for (a, b) in self.edges() {
            for (c, d) in other.edges() {
                if segments_intersect(&a, &b, &c, &d) {
                    return true;
                }
            }
        }
        self.contains(&other.vertices[0]) || other.contains(&self.vertices[0])
    }
}

/// Twice-halved shoelace area, shifted to the first vertex for accuracy.
pub(crate) fn signed_area(vs: &[Point]) -> f64 {
    let n = vs.len();
    let o = vs[0];
    let mut s = 0.0;
    for i in 0..n {
        let p = vs[i] - o;
        let q = vs[(i + 1) % n] - o;
        s += p.x * q.y - q.x * p.y;
    }
    0.5 * s
}

fn check_repeats(vs: &[Point]) -> Result<(), PolygonError> {
    let mut order: Vec<usize> = (0..vs.len()).collect();
    order.sort_by(|&i, &j| {
        vs[i]
            .x
            .total_cmp(&vs[j].x)
            .then(vs[i].y.total_cmp(&vs[j].y))
            .then(i.cmp(&j))
    });
    let mut worst: Option<(usize, usize)> = None;
    for w in order.windows(2) {
        if vs[w[0]] == vs[w[1]] {
            let pair = (w[1], w[0]);
            // Report the repeat whose later vertex comes first in the list.
            if worst.is_none_or(|(v, _)| pair.0 < v) {
                worst = Some(pair);
            }
        }
    }
    match worst {
        Some((vertex, first)) => {
            let distinct = {
                let mut d = 1;
                for w in order.windows(2) {
                    if vs[w[0]] != vs[w[1]] {
                        d += 1;
                    }
                }
                d
            };
            if distinct < 3 {
                Err(PolygonError::TooFew { count: distinct })
            } else {
                Err(PolygonError::Repeated { vertex, first })
            }
        }
        None => Ok(()),
    }
}

/// Edge-pair intersection test with an x-sorted sweep over edge bounding boxes.
fn check_simple(vs: &[Point], idx: &[usize]) -> Result<(), PolygonError> {
    let n = idx.len();
    let p = |k: usize| vs[idx[k % n]];
    let mut edges: Vec<(f64, f64, usize)> = (0..n)
        .map(|k| {
            let (a, b) = (p(k), p(k + 1));
            (a.x.min(b.x), a.x.max(b.x), k)
        })
        .collect();
    edges.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
    let mut active: Vec<(f64, usize)> = Vec::new();
    for &(lo, hi, k) in &edges {
        active.retain(|&(h, _)| h >= lo);
        for &(_, j) in &active {
            let adjacent = (j + 1) % n == k || (k + 1) % n == j;
            let (a, b, c, d) = (p(k), p(k + 1), p(j), p(j + 1));
            if adjacent {
                // Adjacent edges share one endpoint; they may not overlap beyond it. Consecutive
                // collinear vertices were removed, so only a triangle-like fold could do this,
                // which the area check catches; still, test for safety.
                if n == 3 {
                    continue;
                }
                let (shared, x, y) = if (k + 1) % n == j {
                    (b, a, d)
                } else {
                    (a, b, c)
                };
                if orientation(&shared, &x, &y) == Orientation::Collinear
                    && (x - shared).dot(&(y - shared)) > 0.0
                {
                    return Err(PolygonError::SelfIntersection {
                        edge_a: idx[j.min(k)],
                        edge_b: idx[j.max(k)],
                    });
                }
                continue;
            }
            if segments_intersect(&a, &b, &c, &d) {
                return Err(PolygonError::SelfIntersection {
                    edge_a: idx[j.min(k)],
                    edge_b: idx[j.max(k)],
                });
            }
        }
        active.push((hi, k));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn sq() -> Vec<Point> {
        vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)]
    }

    #[test]
    fn errors_name_the_vertex() {
        let mut v = sq();
        v[2].y = f64::NAN;
        assert_eq!(Polygon::new(v), Err(PolygonError::NonFinite { vertex: 2 }));
        let mut v = sq();
        v.push(pt(2.0, 0.0));
        assert_eq!(
            Polygon::new(v),
            Err(PolygonError::Repeated {
                vertex: 4,
                first: 1
            })
        );
        // A bow tie.
        let v = vec![pt(0.0, 0.0), pt(2.0, 2.0), pt(2.0, 0.0), pt(0.0, 2.0)];
        assert!(matches!(
            Polygon::new(v),
            Err(PolygonError::SelfIntersection { .. })
        ));
        let v = vec![pt(0.0, 0.0), pt(1.0, 1.0), pt(2.0, 2.0)];
        assert!(matches!(
            Polygon::new(v),
            Err(PolygonError::ZeroArea { .. })
        ));
        assert_eq!(
            Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0)]),
            Err(PolygonError::TooFew { count: 2 })
        );
    }

    #[test]
    fn collinear_vertex_dropped_with_warning() {
        let v = vec![
            pt(0.0, 0.0),
            pt(1.0, 0.0),
            pt(2.0, 0.0),
            pt(2.0, 2.0),
            pt(0.0, 2.0),
        ];
        let (p, w) = Polygon::new_with_warnings(v).unwrap();
        assert_eq!(p.len(), 4);
        assert_eq!(w, vec![PolygonWarning::CollinearDropped { vertex: 1 }]);
    }

    #[test]
    fn spike_is_rejected() {
        // Vertex 1 goes out and straight back along the same line.
        let v = vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0)];
        assert!(Polygon::new(v).is_err());
    }

    #[test]
    fn area_centroid_against_triangle_fan_and_grid() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..100 {
            let poly = crate::geometry::random::star_polygon(&mut rng, 12, 1.0, 3.0);
            let c = poly.centroid();
            // Brute force: fine grid sampling of the region.
            let (lo, hi) = poly.aabb();
            let m = 300;
            let (mut cnt, mut sx, mut sy) = (0usize, 0.0, 0.0);
            for i in 0..m {
                for j in 0..m {
                    let p = pt(
                        lo.x + (hi.x - lo.x) * (i as f64 + 0.5) / m as f64,
                        lo.y + (hi.y - lo.y) * (j as f64 + 0.5) / m as f64,
                    );
                    if poly.contains(&p) {
                        cnt += 1;
                        sx += p.x;
                        sy += p.y;
                    }
                }
            }
            let cell = (hi.x - lo.x) * (hi.y - lo.y) / (m * m) as f64;
            let area = cnt as f64 * cell;
            assert!((area - poly.area()).abs() < 0.02 * poly.area());
            assert!((sx / cnt as f64 - c.x).abs() < 0.02);
            assert!((sy / cnt as f64 - c.y).abs() < 0.02);
            let _ = rng.random::<u8>();
        }
    }

    #[test]
    fn containment_and_boundary_distance() {
        let p = Polygon::new(sq()).unwrap();
        assert_eq!(p.containment(&pt(1.0, 1.0)), Containment::Inside);
        assert_eq!(p.containment(&pt(2.0, 1.0)), Containment::Boundary);
        assert_eq!(p.containment(&pt(0.0, 0.0)), Containment::Boundary);
        assert_eq!(p.containment(&pt(3.0, 1.0)), Containment::Outside);
        assert!((p.boundary_distance(&pt(1.0, 0.5)) - 0.5).abs() < 1e-15);
        assert!((p.boundary_distance(&pt(3.0, 3.0)) - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn validation_survives_large_translation() {
        let t = Vector::new(1e9, -3e9);
        let p = Polygon::new(sq().iter().map(|v| v + t).collect()).unwrap();
        assert!((p.area() - 4.0).abs() < 1e-6);
        let c = p.centroid();
        assert!((c.x - (1e9 + 1.0)).abs() < 1e-5 && (c.y - (-3e9 + 1.0)).abs() < 1e-5);
    }
}

//! The contact geometry shared by every fixture: the part's convex hull about its centre of mass,
//! with hull vertices mapped back to the part's own vertex indices.

use crate::geometry::predicates::{on_segment, orient2d};
use crate::geometry::{wrap_angle, Point, Polygon, Vector};

/// A part as fences see it: the convex hull of its vertices (fences touch only hull vertices) and
/// the area centroid of the true polygon (the centre of mass of a uniform lamina, which for a
/// non-convex part is *not* the hull's centroid).
///
/// Hull vertex `k` is `polygon.vertex(hull_index(k))`; hull edge `k` runs from hull vertex `k` to
/// `k + 1` (counterclockwise) and has outward normal angle [`PushHull::normal_angle`]`(k)`. The
/// support function of the hull about the centroid, `h(φ) = max_k ⟨q_k, (cos φ, sin φ)⟩` with
/// `q_k = v_k − c`, is Goldberg's (1993) radius function; every fixture here is built from it.
///
/// ```
/// use tabletop::feeding::PushHull;
/// use tabletop::geometry::{pt, Polygon};
/// // An L bracket: its reflex vertex 3 is not on the hull.
/// let l = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 1.0), pt(1.0, 1.0), pt(1.0, 2.0), pt(0.0, 2.0)]).unwrap();
/// let h = PushHull::new(&l);
/// assert_eq!(h.len(), 5);
/// assert!((0..h.len()).all(|k| h.hull_index(k) != 3));
/// ```
#[derive(Clone, Debug)]
pub struct PushHull {
    centroid: Point,
    idx: Vec<usize>,
    q: Vec<Vector>,
    normal: Vec<f64>,
    on_edge: Vec<usize>,
    edge_start: Vec<usize>,
    radius: f64,
}

impl PushHull {
    /// The hull of `polygon` about its area centroid. O(n) for a convex polygon, O(n log n)
    /// otherwise.
    pub fn new(polygon: &Polygon) -> PushHull {
        let vs = polygon.vertices();
        let n = vs.len();
        let idx: Vec<usize> = if polygon.is_convex() {
            (0..n).collect()
        } else {
            hull_indices(vs)
        };
        let centroid = polygon.centroid();
        let h = idx.len();
        let q: Vec<Vector> = idx.iter().map(|&i| vs[i] - centroid).collect();
        let normal = (0..h)
            .map(|k| {
                let e = vs[idx[(k + 1) % h]] - vs[idx[k]];
                wrap_angle((-e.x).atan2(e.y))
            })
            .collect();
        // Vertices of the part lying on a hull edge: for a simple polygon they lie on the chain
        // between the edge's two hull vertices, so one pass over the chains finds them (exactly).
        let mut on_edge = Vec::with_capacity(2 * h + 1);
        let mut edge_start = Vec::with_capacity(h + 1);
        for k in 0..h {
            let (a, b) = (idx[k], idx[(k + 1) % h]);
            edge_start.push(on_edge.len());
            on_edge.push(a);
            let mut i = (a + 1) % n;
            while i != b {
                if orient2d(&vs[a], &vs[b], &vs[i]) == 0.0 && on_segment(&vs[a], &vs[b], &vs[i]) {
                    on_edge.push(i);
                }
                i = (i + 1) % n;
            }
            on_edge.push(b);
        }
        edge_start.push(on_edge.len());
        let radius = q.iter().map(|v| v.norm()).fold(0.0, f64::max);
        PushHull {
            centroid,
            idx,
            q,
            normal,
            on_edge,
            edge_start,
            radius,
        }
    }

    /// Number of hull vertices (and hull edges).
    pub fn len(&self) -> usize {
        self.idx.len()
    }

    /// Always false: a hull has at least three vertices.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The area centroid of the part (its own frame).
    pub fn centroid(&self) -> Point {
        self.centroid
    }

    /// The part's own index of hull vertex `k` (modulo the hull size).
    pub fn hull_index(&self, k: usize) -> usize {
        self.idx[k % self.idx.len()]
    }

    /// Hull vertex `k` relative to the centroid, `q_k = v_k − c`.
    pub fn q(&self, k: usize) -> Vector {
        self.q[k % self.q.len()]
    }

    /// Outward normal angle of hull edge `k`, in `[0, 2π)`; increasing with `k` (cyclically).
    pub fn normal_angle(&self, k: usize) -> f64 {
        self.normal[k % self.normal.len()]
    }

    /// The part's own indices of the vertices on hull edge `k`, in order along the edge: its two
    /// hull vertices and any part vertex lying exactly on the segment between them.
    pub fn edge_vertices(&self, k: usize) -> &[usize] {
        let k = k % self.idx.len();
        &self.on_edge[self.edge_start[k]..self.edge_start[k + 1]]
    }

    /// The largest distance from the centroid to a hull vertex: the size scale for tolerances.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Hull vertex supporting direction `φ` (the lowest index among ties). O(n).
    pub fn support_vertex(&self, phi: f64) -> usize {
        let d = Vector::new(phi.cos(), phi.sin());
        let mut best = 0;
        for k in 1..self.q.len() {
            if self.q[k].dot(&d) > self.q[best].dot(&d) {
                best = k;
            }
        }
        best
    }

    /// Goldberg's radius function: the support function `h(φ)` of the hull about the centroid, the
    /// distance from the centre of mass to the supporting line with outward normal angle `φ`. O(n).
    pub fn radius_function(&self, phi: f64) -> f64 {
        let d = Vector::new(phi.cos(), phi.sin());
        self.q.iter().map(|v| v.dot(&d)).fold(f64::MIN, f64::max)
    }
}

/// Indices of the convex hull of a simple polygon's counterclockwise vertices, counterclockwise,
/// starting at the smallest index (Andrew's monotone chain with exact orientation; collinear
/// points dropped). For a simple polygon the hull vertices appear in the polygon's own cyclic order.
fn hull_indices(vs: &[Point]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..vs.len()).collect();
    order.sort_by(|&a, &b| {
        vs[a]
            .x
            .total_cmp(&vs[b].x)
            .then(vs[a].y.total_cmp(&vs[b].y))
    });
    let mut chain: Vec<usize> = Vec::with_capacity(2 * vs.len());
    for pass in 0..2 {
        let start = chain.len();
        let it: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(order.iter())
        } else {
            Box::new(order.iter().rev())
        };
        for &p in it {
            while chain.len() >= start + 2
                && orient2d(
                    &vs[chain[chain.len() - 2]],
                    &vs[chain[chain.len() - 1]],
                    &vs[p],
                ) <= 0.0
            {
                chain.pop();
            }
            chain.push(p);
        }
        chain.pop();
    }
    let m = chain
        .iter()
        .enumerate()
        .min_by_key(|(_, &i)| i)
        .map(|(k, _)| k)
        .unwrap_or(0);
    chain.rotate_left(m);
    chain
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{convex_hull, random};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn hull_indices_match_the_geometry_hull_and_keep_polygon_order() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for n in 3..60 {
            let p = random::star_polygon(&mut rng, n, 0.3, 1.0);
            let h = PushHull::new(&p);
            let reference = convex_hull(p.vertices());
            assert_eq!(h.len(), reference.len());
            for k in 0..h.len() {
                let v = p.vertex(h.hull_index(k));
                assert!(reference.contains(&v));
                // Counterclockwise and in polygon order.
                assert!(h.hull_index(k + 1) > h.hull_index(k) || k + 1 == h.len());
                let d = h.normal_angle(k + 1) - h.normal_angle(k);
                assert!(wrap_angle(d) < std::f64::consts::PI);
            }
        }
    }

    #[test]
    fn collinear_part_vertices_on_a_hull_edge_are_found() {
        // A comb whose three tooth tips lie on the line y = 2.
        let comb = Polygon::new(vec![
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.0),
            Point::new(4.0, 2.0),
            Point::new(3.0, 1.0),
            Point::new(2.0, 2.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 2.0),
        ])
        .unwrap();
        let h = PushHull::new(&comb);
        assert_eq!(h.len(), 4);
        let top = (0..4)
            .find(|&k| h.hull_index(k) == 2)
            .expect("vertex 2 on hull");
        assert_eq!(h.edge_vertices(top), &[2, 4, 6]);
        assert!(
            (h.radius_function(std::f64::consts::FRAC_PI_2) - (2.0 - comb.centroid().y)).abs()
                < 1e-12
        );
    }
}

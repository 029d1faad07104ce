//! The boundary of a convex polygon grown by a disc, parameterised by arc length.

use crate::geometry::{ConvexPolygon, Point, Vector};
use std::f64::consts::TAU;

/// One piece of the offset curve: an edge pushed out along its normal, or a circular arc about a
/// vertex.
#[derive(Clone, Copy, Debug)]
enum Piece {
    Segment {
        from: Point,
        to: Point,
    },
    Arc {
        centre: Point,
        start: f64,
        sweep: f64,
    },
}

/// `∂(H ⊕ D_d)` for a convex polygon `H` and `d > 0`: edges shifted out by `d` joined by arcs of
/// radius `d` about the vertices; its length is `perimeter(H) + 2πd`. Arc length 0 is vertex 0
/// shifted along the outward normal of edge 0, and arc length grows counterclockwise.
#[derive(Clone, Debug)]
pub struct OffsetCurve {
    pieces: Vec<Piece>,
    /// Cumulative arc length at the start of each piece, plus the total at the end.
    starts: Vec<f64>,
    d: f64,
}

impl OffsetCurve {
    /// The offset curve of `hull` at distance `d > 0`.
    pub fn new(hull: &ConvexPolygon, d: f64) -> OffsetCurve {
        let vs = hull.vertices();
        let n = vs.len();
        let normal = |i: usize| {
            let e: Vector = vs[(i + 1) % n] - vs[i];
            Vector::new(e.y, -e.x) / e.norm()
        };
        let mut pieces = Vec::with_capacity(2 * n);
        let mut starts = Vec::with_capacity(2 * n + 1);
        let mut s = 0.0;
        for i in 0..n {
            let (a, b) = (vs[i], vs[(i + 1) % n]);
            let ni = normal(i);
            starts.push(s);
            pieces.push(Piece::Segment {
                from: a + ni * d,
                to: b + ni * d,
            });
            s += (b - a).norm();
            let nj = normal((i + 1) % n);
            let start = ni.y.atan2(ni.x);
            let sweep = (nj.y.atan2(nj.x) - start).rem_euclid(TAU);
            starts.push(s);
            pieces.push(Piece::Arc {
                centre: b,
                start,
                sweep,
            });
            s += d * sweep;
        }
        starts.push(s);
        OffsetCurve { pieces, starts, d }
    }

    /// Total length.
    pub fn length(&self) -> f64 {
        *self.starts.last().expect("a curve has pieces")
    }

    /// The point at arc length `s` (taken modulo the length).
    pub fn point_at(&self, s: f64) -> Point {
        let l = self.length();
        let s = s.rem_euclid(l);
        let k = match self.starts.binary_search_by(|x| x.total_cmp(&s)) {
            Ok(k) => k.min(self.pieces.len() - 1),
            Err(k) => k - 1,
        };
        let f = s - self.starts[k];
        match self.pieces[k] {
            Piece::Segment { from, to } => {
                let len = (to - from).norm();
                if len == 0.0 {
                    from
                } else {
                    from + (to - from) * (f / len).min(1.0)
                }
            }
            Piece::Arc {
                centre,
                start,
                sweep,
            } => {
                let a = start + (f / self.d).min(sweep);
                centre + Vector::new(a.cos(), a.sin()) * self.d
            }
        }
    }
}

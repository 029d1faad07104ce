//! The audit of Algorithm 1's answer: a numerical safeguard the paper does not need.
//!
//! With exact tests, three p-disks tangent to one line prove an edge (§II.F). With tolerances,
//! members of a line that sit in two tight clusters at its ends prove much less: between the
//! clusters, ∂P may rise above the line by up to `tangent` × (stretch ÷ cluster spread), enough
//! to hide a vertex that turns by a few 1e-4 rad. The walk then takes a known point of ∂P just
//! past that vertex for the vertex itself and returns the right number of vertices, one of them
//! up to 3e-4 from the truth, with every reading still explained to 1e-10 (docs/probing.md,
//! "The audit"). Once the walk has answered, the probes left under 3.5n + k + 2 test the
//! stretches most at risk, each from outside its middle; a reading short of the answer's
//! distance shows the hidden vertex, which one more reading places.
//!
//! This module holds the geometry; [`super::reconstruct`] takes the probes.

use crate::geometry::predicates::orient2d;
use crate::geometry::{cross, point_segment_distance, Point, Vector};

/// The longest stretch of an edge with no member on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Stretch {
    /// Where it starts and ends, as distances along the edge from its first vertex.
    pub lo: f64,
    pub hi: f64,
    /// How far the members before `lo` and after `hi` spread along the edge.
    pub spread_before: f64,
    pub spread_after: f64,
}

impl Stretch {
    /// How far ∂P could rise above the edge unseen in the middle of the stretch, for members
    /// each known to within `tangent` of the line: the line may leave the better spread
    /// cluster tilted by 2·tangent/spread and run on over the stretch.
    pub fn risk(&self, tangent: f64) -> f64 {
        let spread = self.spread_before.max(self.spread_after);
        if spread > 0.0 {
            tangent * (self.hi - self.lo) / spread
        } else {
            f64::INFINITY
        }
    }
}

/// The longest stretch without a member along an edge of length `l`, from the members'
/// distances along it (the two vertices count as members at 0 and `l`; each distance is
/// clamped to the edge). Sorts `ts`.
pub(super) fn unseen_stretch(ts: &mut Vec<f64>, l: f64) -> Stretch {
    for t in ts.iter_mut() {
        *t = t.clamp(0.0, l);
    }
    ts.push(0.0);
    ts.push(l);
    ts.sort_by(f64::total_cmp);
    let k = (0..ts.len() - 1)
        .max_by(|&a, &b| (ts[a + 1] - ts[a]).total_cmp(&(ts[b + 1] - ts[b])))
        .unwrap_or(0);
    Stretch {
        lo: ts[k],
        hi: ts[k + 1],
        spread_before: ts[k] - ts[0],
        spread_after: ts[ts.len() - 1] - ts[k + 1],
    }
}

/// The signed exterior angle at b of the path a → b → c (positive turning left).
pub(super) fn turn(a: Point, b: Point, c: Point) -> f64 {
    let (d1, d2) = (b - a, c - b);
    cross(&d1, &d2).atan2(d1.dot(&d2))
}

/// Whether `vs` is a strictly convex polygon, counterclockwise: every vertex turns left and
/// the turns add up to one full turn (a polygon winding twice turns left everywhere too). O(n),
/// where validating it as a simple polygon costs O(n²).
pub(super) fn is_convex_ccw(vs: &[Point]) -> bool {
    let m = vs.len();
    if m < 3 {
        return false;
    }
    let mut total = 0.0;
    for t in 0..m {
        let (a, b, c) = (vs[(t + m - 1) % m], vs[t], vs[(t + 1) % m]);
        if orient2d(&a, &b, &c) <= 0.0 {
            return false;
        }
        total += turn(a, b, c);
    }
    (total - std::f64::consts::TAU).abs() < 1e-6
}

/// The part of the stretch [lo, hi] on one side of s (clamped to it) where the hidden vertex
/// lies: towards the fixed end (`towards_fixed`) or towards the known point, which is at `hi`
/// when `spur_after`. `None` once that part is no longer than `min`.
pub(super) fn narrow(
    lo: f64,
    hi: f64,
    s: f64,
    spur_after: bool,
    towards_fixed: bool,
    min: f64,
) -> Option<(f64, f64)> {
    let s = s.clamp(lo, hi);
    let (lo, hi) = if towards_fixed == spur_after {
        (lo, s)
    } else {
        (s, hi)
    };
    (hi - lo > min).then_some((lo, hi))
}

/// What one reading says about a vertex hidden between `fixed` and `spur`, two points of ∂P,
/// when ∂P leaves `spur` backwards along a known line (unit direction `back`, away from the
/// next vertex) and runs straight from the hidden vertex w = spur + s·back to `fixed`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Hidden {
    /// The reading's disk is tangent to the known line at `foot`: w lies beyond it, and this
    /// reading places it no better.
    Beyond { foot: Point },
    /// The reading's disk all but touches the known line (within `margin` of its distance
    /// to it) without touching it: w lies between the foot and spur, but placing it from
    /// this reading is ill-conditioned.
    Toward { foot: Point },
    /// The only w (0 < s ≤ `limit`) whose boundary fixed → w → spur is at the reading's
    /// distance from x.
    At(Point),
    /// No such w: the hypothesis does not explain the reading.
    None,
}

/// Solves for the hidden vertex of [`Hidden`] from the reading `f` at x; `tol` is how close
/// to tangency the disk must come to the known line to touch it, `margin` (≥ `tol`) how
/// close it may come and still place w. The boundary fixed → w → spur encloses more as s
/// grows (w moves out along the line), so its distance to x only falls: bisection on s.
#[allow(clippy::too_many_arguments)]
pub(super) fn hidden_vertex(
    x: Point,
    f: f64,
    fixed: Point,
    spur: Point,
    back: Vector,
    limit: f64,
    tol: f64,
    margin: f64,
) -> Hidden {
    // Tangent to the known line, on its part behind spur and from outside (the side away from
    // fixed, a point of P): w is past the foot.
    let along = (x - spur).dot(&back);
    let off = (x - spur - along * back).norm();
    let outside = cross(&back, &(x - spur)) * cross(&back, &(fixed - spur)) < 0.0;
    if along > 0.0 && outside && (off - f).abs() <= tol {
        return Hidden::Beyond {
            foot: spur + along * back,
        };
    }
    let h = |s: f64| {
        let w = spur + s * back;
        point_segment_distance(&x, &fixed, &w).min(point_segment_distance(&x, &w, &spur))
    };
    if h(limit) > f {
        return Hidden::None;
    }
    let (mut lo, mut hi) = (0.0, limit);
    if h(lo) <= f {
        return Hidden::None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if h(mid) > f {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    if along > 0.0 && f - off <= margin {
        return Hidden::Toward {
            foot: spur + along * back,
        };
    }
    Hidden::At(spur + 0.5 * (lo + hi) * back)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;

    /// Closed cases: a square either way round, a pentagram's vertices (every turn left, twice
    /// round), a reflex vertex, collinear vertices.
    #[test]
    fn convexity_counterclockwise_and_once_round() {
        let sq = [pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)];
        assert!(is_convex_ccw(&sq));
        let mut cw = sq;
        cw.reverse();
        assert!(!is_convex_ccw(&cw));
        let star: Vec<Point> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                pt(a.cos(), a.sin())
            })
            .collect();
        assert!(!is_convex_ccw(&star));
        let reflex = [
            pt(0.0, 0.0),
            pt(2.0, 0.0),
            pt(1.0, 0.5),
            pt(2.0, 2.0),
            pt(0.0, 2.0),
        ];
        assert!(!is_convex_ccw(&reflex));
        let flat = [pt(0.0, 0.0), pt(1.0, 0.0), pt(2.0, 0.0), pt(1.0, 1.0)];
        assert!(!is_convex_ccw(&flat));
    }

    /// With the known point at the far end (0.8), the fixed end's side is below s; with it at
    /// the near end, above.
    #[test]
    fn narrowing_keeps_the_side_of_the_hidden_vertex() {
        assert_eq!(narrow(0.2, 0.8, 0.5, true, true, 1e-9), Some((0.2, 0.5)));
        assert_eq!(narrow(0.2, 0.8, 0.5, true, false, 1e-9), Some((0.5, 0.8)));
        assert_eq!(narrow(0.2, 0.8, 0.5, false, true, 1e-9), Some((0.5, 0.8)));
        assert_eq!(narrow(0.2, 0.8, 0.5, false, false, 1e-9), Some((0.2, 0.5)));
        assert_eq!(narrow(0.2, 0.8, 9.0, true, true, 1e-9), Some((0.2, 0.8)));
        assert_eq!(narrow(0.2, 0.8, 0.2, true, true, 1e-9), None);
    }

    #[test]
    fn the_longest_unseen_stretch_and_the_spread_on_each_side() {
        let mut ts = vec![0.25, 0.5e-8, 1e-8, 0.3];
        let s = unseen_stretch(&mut ts, 1.0);
        assert_eq!((s.lo, s.hi), (0.3, 1.0));
        assert_eq!(s.spread_before, 0.3);
        assert_eq!(s.spread_after, 0.0);
        // A tight pair at one end and a lone member at the other: the line's tilt is free.
        let mut ts = vec![1e-8, 2e-8];
        let s = unseen_stretch(&mut ts, 1e-3);
        assert_eq!((s.lo, s.hi), (2e-8, 1e-3));
        assert!((s.risk(2e-11) - 2e-11 * (1e-3 - 2e-8) / 2e-8).abs() < 1e-18);
    }

    /// A hidden vertex placed by hand: the boundary runs from fixed (0, 0) to w = (1, 0.01)
    /// and on along the known line to spur = (2, 0.03) (slope 0.02, so w turns by 0.01 rad),
    /// below the chord fixed → spur, on the side the readings come from. A reading from a
    /// point below the first edge is its distance to that edge (closed form); solving from it
    /// gives w back.
    #[test]
    fn one_reading_on_the_hidden_edge_places_the_hidden_vertex() {
        let (fixed, w, spur) = (pt(0.0, 0.0), pt(1.0, 0.01), pt(2.0, 0.03));
        let back = (w - spur).normalize();
        let x = pt(0.5, -0.2);
        // The edge fixed → w has outward unit normal (0.01, −1)/|·|.
        let n = Vector::new(0.01, -1.0).normalize();
        let f = n.dot(&(x - fixed));
        match hidden_vertex(x, f, fixed, spur, back, 2.0, 1e-12, 1e-12) {
            Hidden::At(got) => assert!((got - w).norm() < 1e-9, "{got:?}"),
            other => panic!("{other:?}"),
        }
        // The same reading is within 0.01 of x's distance to the known line (0.2 against
        // 0.205): with that margin it only says w lies between that line's foot and spur.
        let off = Vector::new(0.02, -1.0).normalize().dot(&(x - spur));
        assert!(f - off > 0.0 && f - off < 0.01);
        match hidden_vertex(x, f, fixed, spur, back, 2.0, 1e-12, 0.01) {
            Hidden::Toward { foot } => assert!((foot - spur).norm() > (w - spur).norm()),
            other => panic!("{other:?}"),
        }
        // From below the known line's part, the reading only bounds w.
        let x = pt(1.6, -0.3);
        let m = Vector::new(0.02, -1.0).normalize();
        let f = m.dot(&(x - spur));
        assert!(point_segment_distance(&x, &fixed, &w) > f);
        match hidden_vertex(x, f, fixed, spur, back, 2.0, 1e-12, 1e-12) {
            Hidden::Beyond { foot } => {
                assert!((foot - (x - f * m)).norm() < 1e-12);
                assert!((foot - spur).norm() < (w - spur).norm());
            }
            other => panic!("{other:?}"),
        }
        // A reading farther than the chord fixed → spur is explained by no hidden vertex.
        let x = pt(1.0, -0.5);
        let f = point_segment_distance(&x, &fixed, &spur) + 0.01;
        assert_eq!(
            hidden_vertex(x, f, fixed, spur, back, 2.0, 1e-12, 1e-12),
            Hidden::None
        );
    }

    /// The vertex at a corner of the chain is found too: a reading from inside the hidden
    /// vertex's normal cone is its distance to w.
    #[test]
    fn a_reading_that_touches_the_hidden_vertex_itself_places_it() {
        let (fixed, w, spur) = (pt(0.0, 0.0), pt(1.0, 0.0), pt(2.0, 0.5));
        let back = (w - spur).normalize();
        // Between the outward normals (0, −1) and (0.5, −1)/|·| at w.
        let x = w + 0.3 * Vector::new(0.1, -1.0).normalize();
        let f = (x - w).norm();
        match hidden_vertex(x, f, fixed, spur, back, 3.0, 1e-12, 1e-12) {
            Hidden::At(got) => assert!((got - w).norm() < 1e-9, "{got:?}"),
            other => panic!("{other:?}"),
        }
    }
}

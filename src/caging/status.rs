//! The caging check a simulation runs every step: gaps against the coverage diameter, and escape.

use crate::geometry::predicates::{orient2d, segments_intersect};
use crate::geometry::{Point, Polygon};

/// The state of a ring of disc robots around a part, at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct CageStatus {
    /// Surface gap `‖c_i − c_{i+1}‖ − 2r` after robot `i` (cyclically; empty for fewer than two).
    pub gaps: Vec<f64>,
    /// The largest surface gap (−∞ for an empty ring).
    pub max_gap: f64,
    /// The two robots `(i, i + 1 mod k)` with the largest gap.
    pub max_gap_pair: (usize, usize),
    /// `φ_cov − max_gap`: positive while Lemma 1's gap condition holds.
    pub margin: f64,
    /// Winding number of the ring (centres in order, closed) about the centre of mass.
    pub winding: i32,
    /// Whether the centre of mass is strictly inside the ring polygon (even–odd rule, exact).
    pub com_inside: bool,
    /// Whether the whole part is inside the ring: every part vertex has a non-zero winding
    /// number and no ring edge meets a part edge (exact predicates).
    pub part_inside: bool,
    /// Robots whose disc overlaps the part's interior (centre inside the part, or closer than `r`
    /// to its boundary).
    pub overlapping: Vec<usize>,
    /// The escape test: the centre of mass has left the ring polygon, or the ring's winding number
    /// about it is 0.
    pub escaped: bool,
    /// Lemma 1's sufficient condition: the part is inside the ring and every gap is below
    /// `φ_cov`. While it holds, the part cannot escape however the ring deforms.
    pub caged: bool,
}

/// Checks a ring of robots of radius `r` with centres `centres` (in ring order, either
/// orientation) around a part at its world pose `part_world` with centre of mass `com`, against
/// the part's coverage diameter `phi_cov` (Vongmasa & Sudsang, Lemma 1, with disc robots: the
/// part cannot pass between two discs whose surfaces are closer than `φ_cov`, because it would
/// pass between the two nearest surface points).
///
/// Pure geometry, O(k·n) for k robots and n part vertices, exact predicates for inside tests. A
/// ring of fewer than three robots, or any non-finite input, is reported as escaped and not caged.
///
/// ```
/// use tabletop::caging::cage_status;
/// use tabletop::geometry::{pt, Polygon};
/// let part = Polygon::new(vec![pt(-1.0, -1.0), pt(1.0, -1.0), pt(1.0, 1.0), pt(-1.0, 1.0)]).unwrap();
/// let ring: Vec<_> = (0..8)
///     .map(|i| {
///         let a = i as f64 * std::f64::consts::TAU / 8.0;
///         pt(2.0 * a.cos(), 2.0 * a.sin())
///     })
///     .collect();
/// let s = cage_status(&part, pt(0.0, 0.0), &ring, 0.5, 2.0);
/// assert!(s.caged && !s.escaped && s.margin > 0.0 && s.winding == 1);
/// ```
pub fn cage_status(
    part_world: &Polygon,
    com: Point,
    centres: &[Point],
    r: f64,
    phi_cov: f64,
) -> CageStatus {
    let k = centres.len();
    let gaps: Vec<f64> = if k >= 2 {
        (0..k)
            .map(|i| (centres[(i + 1) % k] - centres[i]).norm() - 2.0 * r)
            .collect()
    } else {
        Vec::new()
    };
    let (mut max_gap, mut max_gap_pair) = (f64::NEG_INFINITY, (0, 0));
    for (i, &g) in gaps.iter().enumerate() {
        if g > max_gap || g.is_nan() {
            max_gap = g;
            max_gap_pair = (i, (i + 1) % k);
            if g.is_nan() {
                break;
            }
        }
    }
    let finite = com.x.is_finite()
        && com.y.is_finite()
        && r.is_finite()
        && phi_cov.is_finite()
        && centres.iter().all(|c| c.x.is_finite() && c.y.is_finite());
    let margin = phi_cov - max_gap;
    let overlapping: Vec<usize> = if finite {
        centres
            .iter()
            .enumerate()
            .filter(|(_, c)| part_world.contains(c) || part_world.boundary_distance(c) < r)
            .map(|(i, _)| i)
            .collect()
    } else {
        Vec::new()
    };
    if !finite || k < 3 {
        return CageStatus {
            gaps,
            max_gap,
            max_gap_pair,
            margin,
            winding: 0,
            com_inside: false,
            part_inside: false,
            overlapping,
            escaped: true,
            caged: false,
        };
    }
    let winding = winding_number(centres, &com);
    let com_inside = inside_even_odd(centres, &com);
    let part_inside = part_world
        .vertices()
        .iter()
        .all(|v| winding_number(centres, v) != 0)
        && (0..k).all(|i| {
            let (p, q) = (centres[i], centres[(i + 1) % k]);
            !part_world
                .edges()
                .any(|(u, v)| segments_intersect(&p, &q, &u, &v))
        });
    let escaped = !com_inside || winding == 0;
    CageStatus {
        gaps,
        max_gap,
        max_gap_pair,
        margin,
        winding,
        com_inside,
        part_inside,
        overlapping,
        escaped,
        caged: part_inside && max_gap < phi_cov,
    }
}

/// Winding number of the closed polyline `ring` about `p` (exact orientation tests; a point on
/// the ring counts the crossing rule's way, half-open in y).
pub fn winding_number(ring: &[Point], p: &Point) -> i32 {
    let k = ring.len();
    let mut w = 0;
    for i in 0..k {
        let (a, b) = (ring[i], ring[(i + 1) % k]);
        if a.y <= p.y {
            if b.y > p.y && orient2d(&a, &b, p) > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && orient2d(&a, &b, p) < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Whether `p` is strictly inside the closed polyline `ring` by the even–odd rule (exact; a point
/// on the ring is not inside).
fn inside_even_odd(ring: &[Point], p: &Point) -> bool {
    let k = ring.len();
    let mut inside = false;
    for i in 0..k {
        let (a, b) = (ring[i], ring[(i + 1) % k]);
        let o = orient2d(&a, &b, p);
        if o == 0.0 && crate::geometry::predicates::on_segment(&a, &b, p) {
            return false;
        }
        if (a.y > p.y) != (b.y > p.y) {
            // The edge crosses the horizontal line through p; count it if the crossing is to the
            // right of p, i.e. p is left of the upward-directed edge.
            let up = if b.y > a.y { o } else { -o };
            if up > 0.0 {
                inside = !inside;
            }
        }
    }
    inside
}

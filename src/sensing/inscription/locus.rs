//! One-cone inscription: the piecewise elliptic locus of a convex part sliding in a cone
//! (Jia & Erdmann 1994, §2.2.1 and §2.2.2, Algorithm 1).

use super::prepared::{cells, PreparedPart};
use super::{Cone, HalfPlane};
use crate::geometry::{cross, ConvexPolygon, Point, Pose, Vector};

/// One piece of a locus curve: over `[lo, hi]` the vertices `left_vertex` and `right_vertex`
/// touch the cone's left and right rays, and the part's origin (the pose translation) runs on
/// `apex + a cos θ + b sin θ` (§2.2.3, proof of Claim 1: the form
/// `(a_x cos θ + b_x sin θ + x_0, a_y cos θ + b_y sin θ + y_0)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocusPiece {
    /// Start of the orientation interval (radians, pose θ).
    pub lo: f64,
    /// End of the orientation interval.
    pub hi: f64,
    /// Part vertex on the left ray.
    pub left_vertex: usize,
    /// Part vertex on the right ray.
    pub right_vertex: usize,
    /// Coefficient of `cos θ`.
    pub a: Vector,
    /// Coefficient of `sin θ`.
    pub b: Vector,
}

/// The shape traced by one part point over one piece (§2.2.1): an ellipse arc, or in the
/// degenerate cases a segment of a line through the apex, or a single point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LocusCurve {
    /// `center + a cos θ + b sin θ` with `a`, `b` independent: an arc of an ellipse, monotone in θ.
    Ellipse {
        /// Centre (the cone's apex).
        center: Point,
        /// Coefficient of `cos θ`.
        a: Vector,
        /// Coefficient of `sin θ`.
        b: Vector,
    },
    /// `a`, `b` parallel: the point moves back and forth on the line through `center` along
    /// `direction` (§2.2.1, the line-segment cases), reaching each point at most twice.
    Segment {
        /// A point of the line (the cone's apex).
        center: Point,
        /// Unit direction of the line.
        direction: Vector,
        /// Coefficient of `cos θ`.
        a: Vector,
        /// Coefficient of `sin θ`.
        b: Vector,
    },
    /// The point does not move (it is the vertex touching both rays, at the apex).
    Point(Point),
}

impl LocusCurve {
    /// The curve's point at orientation `theta`.
    pub fn at(&self, theta: f64) -> Point {
        let (s, c) = theta.sin_cos();
        match self {
            LocusCurve::Ellipse { center, a, b } | LocusCurve::Segment { center, a, b, .. } => {
                center + a * c + b * s
            }
            LocusCurve::Point(p) => *p,
        }
    }
}

impl LocusPiece {
    /// The pose at orientation `theta` (meaningful for `theta` in `[lo, hi]`).
    pub fn pose(&self, apex: &Point, theta: f64) -> Pose {
        let (s, c) = theta.sin_cos();
        let t = apex.coords + self.a * c + self.b * s;
        Pose::new(t.x, t.y, theta)
    }

    /// The curve traced by the part-frame point `q` over this piece, classified as in §2.2.1.
    /// `q` at the part's origin gives the pose translation; `q = p_0` gives the paper's locus of
    /// `p_0`.
    pub fn curve_of(&self, apex: &Point, q: &Point) -> LocusCurve {
        // R(θ) q = cos θ q + sin θ J q.
        let a = self.a + q.coords;
        let b = self.b + Vector::new(-q.y, q.x);
        let (na, nb) = (a.norm(), b.norm());
        let scale = na.max(nb);
        if scale <= 1e-12 * (1.0 + apex.coords.norm()) {
            return LocusCurve::Point(apex + a);
        }
        if cross(&a, &b).abs() <= 1e-12 * na.max(1e-300) * nb.max(1e-300) + 1e-300 {
            let direction = if na >= nb { a / na } else { b / nb };
            return LocusCurve::Segment {
                center: *apex,
                direction,
                a,
                b,
            };
        }
        LocusCurve::Ellipse {
            center: *apex,
            a,
            b,
        }
    }
}

/// The locus curve of a part inscribed in one cone (§2.2.2): at most `2n` pieces partitioning
/// `[0, 2π)` (the first and last may share their vertices across 0).
#[derive(Clone, Debug)]
pub struct Locus {
    /// The cone.
    pub cone: Cone,
    /// Pieces sorted by `lo`, contiguous, covering `[0, 2π)`.
    pub pieces: Vec<LocusPiece>,
}

impl Locus {
    /// The piece whose interval holds `theta` (wrapped into `[0, 2π)`), by binary search.
    pub fn piece_at(&self, theta: f64) -> &LocusPiece {
        let t = crate::geometry::wrap_angle(theta);
        let i = self.pieces.partition_point(|p| p.hi < t);
        &self.pieces[i.min(self.pieces.len() - 1)]
    }

    /// The pose at orientation `theta` with the part inscribed in the cone.
    pub fn pose_at(&self, theta: f64) -> Pose {
        let mut p = self.piece_at(theta).pose(&self.cone.apex, theta);
        p.theta = theta;
        p
    }
}

/// Algorithm 1 (Jia & Erdmann 1994, §2.2.2): the orientation intervals over which the pair of
/// vertices touching the cone's two rays is fixed, each with the closed-form locus of the
/// part's origin.
///
/// The paper rotates the part counterclockwise from the pose with edge `p_0p_1` on the right ray
/// and, at each step, advances the left contact, the right contact or both (Cases 1–3) by
/// comparing the cone angle φ with the angle ψ between the rays `p_{l−1}p_l` and `p_rp_{r−1}`.
/// Advancing whichever contact reaches its next vertex first is exactly a merge of the two
/// sorted lists of orientations at which each ray's supporting vertex changes; we compute those
/// lists from the part's sorted edge normals and merge them (ψ < φ ⇔ the right breakpoint comes
/// first; equal breakpoints are Case 3). O(n). Decision: the orientation parameter is the pose
/// θ of DESIGN.md (a constant shift from the paper's angle of edge `p_0p_1`), the intervals
/// start at θ = 0 rather than at the paper's initial pose, and the locus is that of the part's
/// origin (use [`LocusPiece::curve_of`] for any other point, such as `p_0`).
///
/// ```
/// use tabletop::geometry::{pt, ConvexPolygon, Vector};
/// use tabletop::sensing::inscription::{one_cone_locus, Cone};
/// let sq = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let cone = Cone::new(pt(0.0, -3.0), Vector::new(-1.0, 2.0), Vector::new(1.0, 2.0), 0).unwrap();
/// let locus = one_cone_locus(&sq, &cone);
/// assert!(locus.pieces.len() <= 2 * sq.len() + 1);
/// // Every pose on the locus has the square touching both rays.
/// let placed = sq.transformed(&locus.pose_at(0.3));
/// let [hl, hr] = cone.half_planes();
/// assert!(placed.vertices().iter().map(|v| hl.excess(v)).fold(f64::MIN, f64::max).abs() < 1e-12);
/// assert!(placed.vertices().iter().map(|v| hr.excess(v)).fold(f64::MIN, f64::max).abs() < 1e-12);
/// ```
pub fn one_cone_locus(part: &ConvexPolygon, cone: &Cone) -> Locus {
    locus_prepared(&PreparedPart::new(part), cone)
}

/// [`one_cone_locus`] on a prepared part.
pub fn locus_prepared(part: &PreparedPart, cone: &Cone) -> Locus {
    let [hl, hr] = cone.half_planes();
    let solver = WedgeSolver::new(&hl, &hr);
    let pieces = cells(part, [hl.normal_angle(), hr.normal_angle()])
        .into_iter()
        .map(|c| {
            let (a, b) = solver.coefficients(part, c.vertex[0], c.vertex[1]);
            LocusPiece {
                lo: c.lo,
                hi: c.hi,
                left_vertex: c.vertex[0],
                right_vertex: c.vertex[1],
                a,
                b,
            }
        })
        .collect();
    Locus {
        cone: *cone,
        pieces,
    }
}

/// Solves the two support equations `⟨t + R(θ) v_i, n_1⟩ = c_1`, `⟨t + R(θ) v_j, n_2⟩ = c_2`
/// for the translation `t = o + a cos θ + b sin θ` (non-parallel normals).
#[derive(Clone, Copy, Debug)]
pub(crate) struct WedgeSolver {
    n1: Vector,
    n2: Vector,
    inv_det: f64,
    /// The lines' intersection.
    pub(crate) apex: Point,
}

impl WedgeSolver {
    pub(crate) fn new(h1: &HalfPlane, h2: &HalfPlane) -> WedgeSolver {
        let det = cross(&h1.normal, &h2.normal);
        let inv_det = 1.0 / det;
        let apex = Point::new(
            (h2.normal.y * h1.offset - h1.normal.y * h2.offset) * inv_det,
            (-h2.normal.x * h1.offset + h1.normal.x * h2.offset) * inv_det,
        );
        WedgeSolver {
            n1: h1.normal,
            n2: h2.normal,
            inv_det,
            apex,
        }
    }

    #[inline]
    fn solve(&self, p1: f64, p2: f64) -> Vector {
        Vector::new(
            (self.n2.y * p1 - self.n1.y * p2) * self.inv_det,
            (-self.n2.x * p1 + self.n1.x * p2) * self.inv_det,
        )
    }

    /// `(a, b)` for vertex `i` on line 1 and vertex `j` on line 2.
    #[inline]
    pub(crate) fn coefficients(&self, part: &PreparedPart, i: usize, j: usize) -> (Vector, Vector) {
        let a = -self.solve(part.v[i].dot(&self.n1), part.v[j].dot(&self.n2));
        let b = -self.solve(part.jv[i].dot(&self.n1), part.jv[j].dot(&self.n2));
        (a, b)
    }
}

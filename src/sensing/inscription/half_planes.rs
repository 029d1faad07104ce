//! A convex part embedded in three half-planes (Jia & Erdmann 1994, §2.2.3, Theorem 1), and
//! the polygon inscription problem (§2.2.4).

use super::locus::WedgeSolver;
use super::many_cones::poses_from_cones_prepared;
use super::prepared::{cells, PreparedPart};
use super::robust::{accepted, dedupe, refine, Constraint};
use super::{Cone, HalfPlane, InscriptionError, PoseCandidate, Tolerance};
use crate::geometry::{cross, wrap_angle, ConvexPolygon, Pose};

/// Every pose of `part` embedded in the three half-planes `h` (contained in each, touching each
/// bounding line), by the construction of Theorem 1 (Jia & Erdmann 1994, §2.2.3): two of the
/// lines that meet form a cone in which the part slides (Algorithm 1's locus); refining its at
/// most `2n` intervals by the `n` intervals of the third line's supporting vertex gives at most
/// `3n` cells, on each of which the third line meets the elliptic (or line-segment) curve of its
/// supporting vertex where `A cos θ + B sin θ = C`: at most two roots, so at most `6n` poses.
/// Tangential crossings (`|C| = √(A² + B²)`) are double roots, kept once. Each root is refined
/// by Newton's method on the three support equations and verified to [`super::EXACT_REL`].
///
/// Errors: a zero normal; lines all parallel, or all through one point (then the poses form a
/// continuum or do not exist).
///
/// ```
/// use tabletop::geometry::{pt, ConvexPolygon, Vector};
/// use tabletop::sensing::inscription::{embed_in_half_planes, HalfPlane};
/// // A unit square in the corner x ≥ 0, y ≥ 0 under the line x + y = 2.
/// let sq = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let h = [
///     HalfPlane::through(pt(0.0, 0.0), Vector::new(-1.0, 0.0), 0).unwrap(),
///     HalfPlane::through(pt(0.0, 0.0), Vector::new(0.0, -1.0), 1).unwrap(),
///     HalfPlane::through(pt(2.0, 0.0), Vector::new(1.0, 1.0), 2).unwrap(),
/// ];
/// let poses = embed_in_half_planes(&sq, &h).unwrap();
/// assert!(poses.len() <= 6 * 4);
/// // The square as given (flush in the corner, its far vertex on the line) is one of them.
/// assert!(poses.iter().any(|c| c.pose.theta.abs() < 1e-9 && c.pose.x.abs() < 1e-9 && c.pose.y.abs() < 1e-9));
/// ```
pub fn embed_in_half_planes(
    part: &ConvexPolygon,
    h: &[HalfPlane; 3],
) -> Result<Vec<PoseCandidate>, InscriptionError> {
    embed_prepared(&PreparedPart::new(part), h)
}

/// [`embed_in_half_planes`] on a prepared part.
pub fn embed_prepared(
    part: &PreparedPart,
    h: &[HalfPlane; 3],
) -> Result<Vec<PoseCandidate>, InscriptionError> {
    for (i, hp) in h.iter().enumerate() {
        let n = hp.normal.norm();
        if !(n.is_finite() && (n - 1.0).abs() < 1e-9) {
            return Err(InscriptionError::BadHalfPlane { index: i });
        }
        if !hp.offset.is_finite() {
            return Err(InscriptionError::NonFinite {
                what: format!("half-plane {i} offset"),
            });
        }
    }
    let par = |a: &HalfPlane, b: &HalfPlane| cross(&a.normal, &b.normal).abs() < 1e-12;
    // Two lines that meet make the cone; the third crosses its locus.
    let (i, j, k) = if !par(&h[0], &h[1]) {
        (0, 1, 2)
    } else if !par(&h[0], &h[2]) {
        (0, 2, 1)
    } else if !par(&h[1], &h[2]) {
        (1, 2, 0)
    } else {
        return Err(InscriptionError::DegenerateLines("all parallel"));
    };
    let (h1, h2, h3) = (h[i], h[j], h[k]);
    let wedge = WedgeSolver::new(&h1, &h2);
    let o = wedge.apex;
    let miss3 = h3.excess(&o);
    // The spread of the lines' pairwise intersections sets the scale.
    let mut spread: f64 = 0.0;
    for (a, b) in [(&h1, &h3), (&h2, &h3)] {
        if !par(a, b) {
            spread = spread.max((WedgeSolver::new(a, b).apex - o).norm());
        }
    }
    let scale = part.radius + spread.max(miss3.abs());
    if miss3.abs() <= 1e-12 * scale {
        return Err(InscriptionError::DegenerateLines("concurrent"));
    }
    let n3 = h3.normal;
    let mut raw = Vec::new();
    for cell in cells(
        part,
        [h1.normal_angle(), h2.normal_angle(), h3.normal_angle()],
    ) {
        let [vi, vj, vk] = cell.vertex;
        let (a, b) = wedge.coefficients(part, vi, vj);
        // ⟨o + a cos + b sin + cos v_k + sin J v_k, n₃⟩ = c₃.
        let ca = a.dot(&n3) + part.v[vk].dot(&n3);
        let cb = b.dot(&n3) + part.jv[vk].dot(&n3);
        let cc = h3.offset - o.coords.dot(&n3);
        let amp = ca.hypot(cb);
        if amp <= 1e-15 * scale {
            continue;
        }
        let ratio = cc / amp;
        if ratio.abs() > 1.0 + 1e-9 {
            continue;
        }
        let phase = cb.atan2(ca);
        let d = ratio.clamp(-1.0, 1.0).acos();
        for theta in [phase + d, phase - d] {
            let rel = wrap_angle(theta - cell.lo + 1e-9);
            if rel > cell.hi - cell.lo + 2e-9 {
                continue;
            }
            let (s, c) = theta.sin_cos();
            let t = o.coords + a * c + b * s;
            raw.push(Pose::new(t.x, t.y, wrap_angle(theta)));
        }
    }
    let cons: Vec<Constraint> = h.iter().map(|&h| Constraint::new(h, None)).collect();
    let tol = Tolerance::exact();
    let found: Vec<PoseCandidate> = raw
        .into_iter()
        .map(|p| refine(part, &cons, p, &tol, scale))
        .filter(|r| accepted(r, 3, &tol, scale))
        .map(|r| PoseCandidate {
            pose: r.pose,
            residual: r.residual,
            chi2: r.chi2,
            tolerance: r.tolerance,
        })
        .collect();
    Ok(dedupe(found, 1e-7, 1e-7 * scale))
}

/// The polygon inscription problem (Jia & Erdmann 1994, §2.2.4): every pose of the convex
/// `part` inside the convex `container` with every edge of the container touching it.
///
/// The container is the intersection of the cones at its vertices, so this is Algorithm 2 on
/// those cones ([`super::poses_from_cones`]); cones at adjacent vertices share a bounding line,
/// which the two-cone step handles as its degenerate (two roots a cell) case.
///
/// ```
/// use tabletop::geometry::{pt, ConvexPolygon};
/// use tabletop::sensing::inscription::inscribe_in_polygon;
/// let tri = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(0.0, 1.0)]).unwrap();
/// let sq = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)]).unwrap();
/// // The triangle touches all four sides of the square only if it is large enough: it is not.
/// assert!(inscribe_in_polygon(&tri, &sq).unwrap().is_empty());
/// ```
pub fn inscribe_in_polygon(
    part: &ConvexPolygon,
    container: &ConvexPolygon,
) -> Result<Vec<PoseCandidate>, InscriptionError> {
    let cones = Cone::at_vertices(container);
    poses_from_cones_prepared(&PreparedPart::new(part), &cones, &Tolerance::exact())
}

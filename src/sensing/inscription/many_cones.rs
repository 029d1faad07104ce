//! Inscription in m ≥ 2 cones (Jia & Erdmann 1994, §2.2.4, Algorithm 2), the public entry point
//! of the cone sensor.

use super::locus::locus_prepared;
use super::prepared::PreparedPart;
use super::robust::{accepted, dedupe, refine, Constraint, EXACT_REL};
use super::two_cones::{candidates, Gate};
use super::{Cone, InscriptionError, PoseCandidate, Tolerance};
use crate::geometry::{ConvexPolygon, Pose};

/// Every pose of a known convex part consistent with two or more cone views
/// (Jia & Erdmann 1994, §2.2.4, Algorithm 2; §4 for noisy readings).
///
/// Step 1 intersects the locus curves of the first two cones with distinct apexes (§2.2.3; at
/// most 6n poses, Corollary 1). Step 2, while more than two poses remain, builds the next cone's
/// locus (Algorithm 1) and keeps the poses on it. Step 3 checks each of the last one or two
/// poses against every remaining cone by testing that both of its rays support the placed part,
/// with an O(log n) binary search for the supporting vertex (the supporting-cone test).
///
/// With exact readings (`Tolerance::exact()`), a pose is kept when every ray misses the placed
/// part by at most [`super::EXACT_REL`] times the problem's scale. With noisy readings
/// (`Tolerance::angular(σ)`), candidates are the places where the two locus curves come within
/// a gate of each other (§4); each is refined by Levenberg–Marquardt on all cones' constraints
/// and kept when its χ² passes, and Steps 2 and 3 are replaced by that joint refinement (an
/// exact on-locus test is meaningless under noise). Poses are sorted by θ in `[0, 2π)`, each with
/// its residual and tolerance box.
///
/// Errors: fewer than two cones, a malformed cone, all apexes equal, a bad tolerance.
///
/// ```
/// use tabletop::geometry::{pt, ConvexPolygon, Pose};
/// use tabletop::sensing::inscription::{poses_from_cones, Cone, Tolerance};
/// let part = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(3.0, 0.0), pt(2.0, 2.0), pt(0.0, 1.0)]).unwrap();
/// let truth = Pose::new(1.0, 2.0, 0.4);
/// let placed = part.transformed(&truth);
/// let cones: Vec<Cone> = [pt(-6.0, 0.0), pt(5.0, 9.0)]
///     .iter()
///     .map(|s| Cone::from_tangents(&placed.tangents_from(s).unwrap()))
///     .collect();
/// let poses = poses_from_cones(&part, &cones, &Tolerance::exact()).unwrap();
/// assert!(poses.iter().any(|c| (c.pose.theta - 0.4).abs() < 1e-9
///     && (c.pose.x - 1.0).abs() < 1e-9 && (c.pose.y - 2.0).abs() < 1e-9));
/// ```
pub fn poses_from_cones(
    part: &ConvexPolygon,
    cones: &[Cone],
    tol: &Tolerance,
) -> Result<Vec<PoseCandidate>, InscriptionError> {
    let prepared = PreparedPart::new(part);
    poses_from_cones_prepared(&prepared, cones, tol)
}

/// [`poses_from_cones`] on a [`PreparedPart`] (reuse it when solving many times for one part).
pub fn poses_from_cones_prepared(
    part: &PreparedPart,
    cones: &[Cone],
    tol: &Tolerance,
) -> Result<Vec<PoseCandidate>, InscriptionError> {
    tol.validate()?;
    if cones.len() < 2 {
        return Err(InscriptionError::TooFew {
            what: "cones",
            need: 2,
            got: cones.len(),
        });
    }
    let cones: Vec<Cone> = cones
        .iter()
        .enumerate()
        .map(|(i, c)| Cone::new(c.apex, c.left, c.right, i))
        .collect::<Result<_, _>>()?;
    let second = (1..cones.len())
        .find(|&j| cones[j].apex != cones[0].apex)
        .ok_or(InscriptionError::CoincidentApexes { a: 0, b: 1 })?;
    let (c1, c2) = (cones[0], cones[second]);
    let spread = cones
        .iter()
        .map(|c| (c.apex - c1.apex).norm())
        .fold(0.0, f64::max);
    let scale = part.radius + spread;

    let all: Vec<Constraint> = cones.iter().flat_map(constraints_of).collect();
    let pair: Vec<Constraint> = if second == 1 && cones.len() == 2 {
        all.clone()
    } else {
        [c1, c2].iter().flat_map(constraints_of).collect()
    };
    let gate = gate_for(part, &[c1, c2], tol, scale);
    let mut raw = Vec::new();
    candidates(part, &c1, &c2, gate, &mut raw);

    let eps_t = 1e-7;
    let eps_xy = 1e-7 * scale;
    if !tol.is_exact() {
        let found: Vec<PoseCandidate> = raw
            .into_iter()
            .map(|p| refine(part, &all, p, tol, scale))
            .filter(|r| accepted(r, all.len(), tol, scale))
            .map(to_candidate)
            .collect();
        return Ok(dedupe(found, eps_t, eps_xy));
    }

    // Step 1: poses for the first two cones.
    let step1: Vec<PoseCandidate> = raw
        .into_iter()
        .map(|p| refine(part, &pair, p, tol, scale))
        .filter(|r| accepted(r, pair.len(), tol, scale))
        .map(to_candidate)
        .collect();
    let step1_kept = dedupe(step1, eps_t, eps_xy);
    let mut s: Vec<Pose> = step1_kept.iter().map(|c| c.pose).collect();
    // Steps 2 and 3 over the remaining cones.
    let lim = EXACT_REL * scale;
    for (i, cone) in cones.iter().enumerate() {
        if i == 0 || i == second || s.is_empty() {
            continue;
        }
        if s.len() > 2 {
            // Step 2: keep the poses on this cone's locus curve.
            let locus = locus_prepared(part, cone);
            s.retain(|p| {
                let q = locus.pose_at(p.theta);
                (q.x - p.x).hypot(q.y - p.y) <= lim
            });
        } else {
            // Step 3: the supporting cone of the placed part at this apex must be this cone.
            s.retain(|p| supports(part, cone, p, lim));
        }
    }
    if cones.len() == 2 {
        // Step 1 already refined and verified on every cone.
        let kept: Vec<PoseCandidate> = s
            .iter()
            .filter_map(|p| step1_by_pose(&step1_kept, p))
            .collect();
        return Ok(kept);
    }
    let out: Vec<PoseCandidate> = s
        .into_iter()
        .map(|p| refine(part, &all, p, tol, scale))
        .filter(|r| accepted(r, all.len(), tol, scale))
        .map(to_candidate)
        .collect();
    Ok(dedupe(out, eps_t, eps_xy))
}

fn step1_by_pose(v: &[PoseCandidate], p: &Pose) -> Option<PoseCandidate> {
    v.iter().find(|c| c.pose == *p).copied()
}

fn to_candidate(r: super::robust::Refined) -> PoseCandidate {
    PoseCandidate {
        pose: r.pose,
        residual: r.residual,
        chi2: r.chi2,
        tolerance: r.tolerance,
    }
}

pub(crate) fn constraints_of(c: &Cone) -> [Constraint; 2] {
    let [l, r] = c.half_planes();
    [
        Constraint::new(l, Some(c.apex)),
        Constraint::new(r, Some(c.apex)),
    ]
}

/// Step 3's test: both rays of `cone` support the part placed at `p` (each ray's supporting
/// vertex found by binary search, O(log n)). Since the part then lies in both half-planes, its
/// supporting cone from the apex is `cone`.
pub(crate) fn supports(part: &PreparedPart, cone: &Cone, p: &Pose, lim: f64) -> bool {
    cone.half_planes().iter().all(|h| {
        let (val, _) = part.support(p.theta, &h.normal);
        (val + p.x * h.normal.x + p.y * h.normal.y - h.offset).abs() <= lim
    })
}

/// The candidate gate: with exact readings a loose multiple of the exact tolerance (candidates
/// are refined and verified afterwards); with noise, ten standard deviations of how far a ray's
/// noise moves the intersection of a cone's two lines.
fn gate_for(part: &PreparedPart, pair: &[Cone; 2], tol: &Tolerance, scale: f64) -> Gate {
    if tol.is_exact() {
        return Gate {
            gate: 1e3 * EXACT_REL * scale,
            margin: 1e-7,
        };
    }
    // The part is within `scale` of every apex.
    let g: f64 = pair.iter().map(|c| scale / c.opening().sin()).sum();
    Gate {
        gate: 10.0 * tol.ray_sigma * g,
        margin: 1e-7 + 20.0 * tol.ray_sigma * (scale / part.radius.max(1e-300)),
    }
}

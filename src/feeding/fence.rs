//! Stable poses against one fence pushed along its normal, and the push function
//! (Goldberg 1993, "Orienting polygonal parts without sensors", §3).
//!
//! # Convention
//!
//! The fence is the line through the origin with unit *inward* normal `n = (cos ψ, sin ψ)`: the
//! part lies in `⟨p, n⟩ ≥ 0` and is pushed against the fence, i.e. moved along `−n` (the same sense
//! as the corner, whose part is pushed along `−(cos β, sin β)`). `ψ` is the `--push-angle`; with
//! `ψ = π/2` the fence is the table's bottom fence `y = 0`. The part's orientation `θ` is the pose
//! angle of DESIGN.md. At orientation `θ` the part touches the fence with the hull vertex extreme in
//! the world direction `−n`, which in the part's frame has angle `φ = ψ + π − θ`; the distance from
//! the centre of mass to the fence is the radius function `h(φ)`. A frictionless fence turns the
//! part downhill in `h` (Goldberg's model), so each initial `θ` ends in the stable orientation
//! `θ* = ψ + π − ν_j` of the stable edge `j` whose basin contains `φ`, with that edge flush.
//!
//! The push function is piecewise constant in `θ`, with its steps at the orientations
//! `θ = ψ + π − φ_max` of the radius function's maxima. For a fence at another angle the push
//! function is this one shifted: `F_ψ(θ) = F_0(θ − ψ) + ψ`.
//!
//! The placed pose puts the centre of mass on the normal through the origin: its world position is
//! `h(ν_j)·n` (the fence does not fix the part's position along it; this choice is a convention).

use super::basin::Basin;
use super::congruence::congruent_poses;
use super::error::FeedingError;
use super::hull::PushHull;
use super::radius::RadiusFunction;
use crate::geometry::{wrap_angle, Point, Polygon, Pose, Vector};
use serde::Serialize;
use std::f64::consts::PI;

/// One stable pose against the fence.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FencePose {
    /// The pose, `theta` in `[0, 2π)`, touching the fence with its centre of mass on the fence's
    /// normal through the origin.
    pub pose: Pose,
    /// The hull edge flush with the fence, as its two end vertices (part's own indices).
    pub flush_edge: [usize; 2],
    /// Every part vertex on the fence, in order along the edge.
    pub contacts: Vec<usize>,
    /// The orientations that end here (world `θ`, unwrapped about `pose.theta`).
    pub basin: Basin,
    /// The distance from the centre of mass to the fence, `h(ν_j)`.
    pub radius: f64,
    /// Other poses placing the part on the same region (symmetric parts).
    pub congruent_to: Vec<usize>,
}

/// The result for one fence: stable poses sorted by `theta` in `[0, 2π)`, the push function and
/// the radius function's maxima.
#[derive(Clone, Debug, PartialEq)]
pub struct FencePoses {
    /// The fence's inward normal angle ψ (radians).
    pub push_angle: f64,
    /// The part's centre of mass in its own frame.
    pub centroid: Point,
    /// The stable poses.
    pub poses: Vec<FencePose>,
    /// The push function's steps: world orientations of the radius function's maxima, in
    /// `[0, 2π)`, sorted. Between two consecutive steps every orientation ends in one pose.
    pub steps: Vec<f64>,
    /// The radius function in the part's frame.
    pub radius_function: RadiusFunction,
}

impl FencePoses {
    /// The index of the pose an initial orientation `theta` ends in.
    pub fn outcome(&self, theta: f64) -> usize {
        let phi = self.push_angle + PI - theta;
        let (i, _) = self.radius_function.settle(phi);
        let nu = self.radius_function.minima()[i].0;
        let t = wrap_angle(self.push_angle + PI - nu);
        self.poses
            .iter()
            .enumerate()
            .min_by(|a, b| {
                let da = crate::geometry::angle_diff(a.1.pose.theta, t).abs();
                let db = crate::geometry::angle_diff(b.1.pose.theta, t).abs();
                da.total_cmp(&db)
            })
            .map(|(k, _)| k)
            .unwrap_or(0)
    }

    /// The push function: the stable orientation (in `[0, 2π)`) that an initial orientation
    /// `theta` ends in.
    pub fn push(&self, theta: f64) -> f64 {
        self.poses[self.outcome(theta)].pose.theta
    }

    /// The poses alone, in order.
    pub fn pose_list(&self) -> Vec<Pose> {
        self.poses.iter().map(|p| p.pose).collect()
    }
}

/// Stable poses of `polygon` pushed against a frictionless fence with inward normal angle
/// `push_angle` (see the module documentation for the convention), with the push function
/// (Goldberg 1993, §3). Non-convex parts touch with their hull; the centre of mass is the true
/// polygon's area centroid. Fails on a non-finite angle.
///
/// ```
/// use tabletop::feeding::fence_stable_poses;
/// use tabletop::geometry::{pt, Polygon};
/// use std::f64::consts::{FRAC_PI_2, PI};
/// // A 4 × 1 rectangle on the bottom fence (ψ = π/2): it ends on a long side, at θ = 0 or π,
/// // unless it starts nearly upright and lands on a short side.
/// let r = Polygon::new(vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(4.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let f = fence_stable_poses(&r, FRAC_PI_2).unwrap();
/// assert_eq!(f.poses.len(), 4);
/// assert!((f.push(0.3) - 0.0).abs() < 1e-12);
/// assert!((f.push(PI - 0.3) - PI).abs() < 1e-12);
/// assert!((f.push(FRAC_PI_2 + 0.1) - FRAC_PI_2).abs() < 1e-12);
/// ```
pub fn fence_stable_poses(polygon: &Polygon, push_angle: f64) -> Result<FencePoses, FeedingError> {
    if !push_angle.is_finite() {
        return Err(FeedingError::NonFiniteAngle {
            what: "fence push angle",
            value: push_angle,
        });
    }
    let hull = PushHull::new(polygon);
    Ok(fence_stable_poses_of_hull(polygon, &hull, push_angle))
}

/// As [`fence_stable_poses`] with a computed hull.
pub(crate) fn fence_stable_poses_of_hull(
    polygon: &Polygon,
    hull: &PushHull,
    psi: f64,
) -> FencePoses {
    let rf = RadiusFunction::new(hull);
    let n = Vector::new(psi.cos(), psi.sin());
    let mut poses: Vec<FencePose> = (0..rf.stable_count())
        .map(|i| {
            let (nu, j) = rf.minima()[i];
            let theta = wrap_angle(psi + PI - nu);
            let r = rf.min_values[i];
            let rot = Pose::new(0.0, 0.0, theta);
            let c = rot.apply(&hull.centroid());
            let pose = Pose::new(r * n.x - c.x, r * n.y - c.y, theta);
            let (blo, bhi) = rf.basin(i);
            // φ = ψ + π − θ reverses direction: the basin's ends swap.
            let basin = Basin {
                lo: theta - (bhi - nu),
                hi: theta + (nu - blo),
            };
            let mut contacts = hull.edge_vertices(j).to_vec();
            let t = Vector::new(-n.y, n.x);
            let vs = polygon.vertices();
            contacts.sort_by(|&a, &b| {
                pose.apply(&vs[a])
                    .coords
                    .dot(&t)
                    .total_cmp(&pose.apply(&vs[b]).coords.dot(&t))
            });
            FencePose {
                pose,
                flush_edge: [hull.hull_index(j), hull.hull_index(j + 1)],
                contacts,
                basin,
                radius: r,
                congruent_to: Vec::new(),
            }
        })
        .collect();
    poses.sort_by(|a, b| a.pose.theta.total_cmp(&b.pose.theta));
    let congruent = congruent_poses(
        polygon,
        &poses.iter().map(|p| p.pose).collect::<Vec<_>>(),
        1e-9 * hull.radius().max(f64::MIN_POSITIVE),
    );
    for (p, c) in poses.iter_mut().zip(congruent) {
        p.congruent_to = c;
    }
    let mut steps: Vec<f64> = rf
        .maxima()
        .iter()
        .map(|&m| wrap_angle(psi + PI - m))
        .collect();
    steps.sort_by(f64::total_cmp);
    FencePoses {
        push_angle: psi,
        centroid: hull.centroid(),
        poses,
        steps,
        radius_function: rf,
    }
}

//! Stable poses of a part pushed into the fence corner (Jia & Erdmann 1994, §3.1, Fig. 7).
//!
//! # The potential and where its minima can be
//!
//! The corner (DESIGN.md): fences on `y = 0` ("bottom") and `x = 0` ("left"), the part in
//! `x ≥ 0, y ≥ 0`, pushed along `−(cos β, sin β)`, `0 < β < π/2`. With the part touching both
//! fences at orientation `θ`, the work the push can still do is measured by the potential
//!
//! `U(θ) = cos β·(c_x − min x) + sin β·(c_y − min y)`,
//!
//! the height of the centre of mass `c` above the corner along the push. A frictionless,
//! quasi-static push slides the part along both fences and turns it downhill in `U`, so it comes to
//! rest at a strict local minimum of `U`: these are the stable poses.
//!
//! Write `q_k = v_k − c` for the hull vertices about the centroid and `h(φ) = max_k ⟨q_k, u(φ)⟩`
//! (`u(φ) = (cos φ, sin φ)`) for the hull's support function about `c`. Rotating the part by `θ`,
//! `c_x − min x = h(π − θ)` and `c_y − min y = h(−π/2 − θ)`, so
//!
//! `U(θ) = cos β·h(π − θ) + sin β·h(−π/2 − θ)`.
//!
//! On an arc of directions where one vertex `k` supports, `h(φ) = |q_k| cos(φ − ∠q_k)`, whose second
//! derivative is `−h(φ) < 0` (the centroid lies strictly inside the hull). Hence between two
//! *breakpoints* — orientations at which the vertex touching either fence changes, i.e. a hull edge
//! lies flush with a fence — `U = A cos θ + B sin θ` with `U'' = −U < 0`: strictly concave. A strictly
//! concave piece has no interior minimum and no flat stretch, so **minima occur only at breakpoints**
//! and `U` has no plateaus at all. At a breakpoint `h` has a convex kink (it is a maximum of
//! sinusoids), so the one-sided slopes satisfy `U'(θ⁻) ≤ U'(θ⁺)`, and the breakpoint is a strict local
//! minimum exactly when `U'(θ⁻) < 0 < U'(θ⁺)`, with `U'(θ) = cos β·(R q_a)_y − sin β·(R q_b)_x` for
//! the vertices `a` (left fence) and `b` (bottom fence) touching just before or just after. This is
//! the paper's remark that a stable pose touches both fences with at least one fence touching two
//! vertices. Maxima lie inside the concave pieces, at `θ = atan2(B, A)`, and bound the basins.
//!
//! # Breakpoints, ties and marginal equilibria
//!
//! Edge `k` (outward normal angle `ν_k`) is flush with the left fence at `θ = π − ν_k` and with the
//! bottom fence at `θ = 3π/2 − ν_k`. The `ν_k` increase around the hull, so each family is one
//! cyclically sorted list; merging the two gives all `2h` breakpoints in O(h). Two breakpoints of
//! different fences closer than [`BREAKPOINT_MERGE`] radians are one breakpoint with an edge flush
//! on each fence (a rectangle's corner pose); two of the same fence are never merged (they belong
//! to two edges that are parallel only to rounding, and each keeps its own piece).
//!
//! Decisions, tested: a breakpoint where a one-sided slope is zero (to `1e-12·R`, `R` the part's
//! radius about its centroid) is *not* a strict minimum — by strict concavity the potential falls
//! on that side — and is listed in [`CornerPoses::marginal`] instead of `poses` (the centre of mass
//! is then exactly above a contact vertex along the push: an unstable balance no simulation keeps).
//! Plateaus cannot occur (proved above), so no tie-breaking between equal-potential orientations is
//! ever needed; congruent poses of a symmetric part are all listed, each naming the others.

use super::basin::Basin;
use super::congruence::congruent_poses;
use super::error::FeedingError;
use super::hull::PushHull;
use crate::geometry::{wrap_angle, Point, Polygon, Pose};
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Breakpoints of the two fences closer than this (radians) are treated as one.
pub const BREAKPOINT_MERGE: f64 = 1e-12;

/// Which vertices of the part touch which fence in a corner pose. Indices are into the part's own
/// vertex list ([`Polygon::vertices`]); hull vertices are mapped back, and part vertices lying on a
/// flush hull edge (between its two hull vertices) are included.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CornerContacts {
    /// Vertices on the bottom fence `y = 0`, in order along it.
    pub bottom: Vec<usize>,
    /// Vertices on the left fence `x = 0`, in order along it.
    pub left: Vec<usize>,
    /// The hull edge flush with the bottom fence, as its two end vertices, if any.
    pub bottom_flush_edge: Option<[usize; 2]>,
    /// The hull edge flush with the left fence, if any.
    pub left_flush_edge: Option<[usize; 2]>,
}

/// One stable pose in the corner.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CornerPose {
    /// The pose (DESIGN.md convention), `theta` in `[0, 2π)`, placing the part touching both fences.
    pub pose: Pose,
    /// Which vertices touch which fence.
    pub contacts: CornerContacts,
    /// The orientations that descend to this pose.
    pub basin: Basin,
    /// The potential `U` at the pose (world units).
    pub potential: f64,
    /// Indices of the other poses that place the part on the same region (symmetric parts).
    pub congruent_to: Vec<usize>,
}

/// All stable poses of a part in the corner, sorted by `theta` in `[0, 2π)`.
#[derive(Clone, Debug, PartialEq)]
pub struct CornerPoses {
    /// The push angle β (radians).
    pub beta: f64,
    /// The part's centre of mass in its own frame.
    pub centroid: Point,
    /// The stable poses.
    pub poses: Vec<CornerPose>,
    /// Breakpoint orientations that are equilibria with a zero one-sided slope (not stable; see the
    /// module documentation). Usually empty.
    pub marginal: Vec<f64>,
    /// The local maxima of `U` (unstable equilibria, the basin ends), in `[0, 2π)`, sorted.
    pub maxima: Vec<f64>,
}

impl CornerPoses {
    /// The poses alone, in order.
    pub fn pose_list(&self) -> Vec<Pose> {
        self.poses.iter().map(|p| p.pose).collect()
    }

    /// The index of the pose an initial orientation `theta` ends in (its basin), under the
    /// frictionless quasi-static push.
    pub fn outcome(&self, theta: f64) -> Option<usize> {
        self.poses.iter().position(|p| p.basin.contains(theta))
    }
}

/// A breakpoint: an orientation at which an edge is flush with one fence or both.
#[derive(Clone, Copy, Debug)]
struct Breakpoint {
    theta: f64,
    left_edge: Option<usize>,
    bottom_edge: Option<usize>,
}

/// The corner potential `U(θ)` of the part (brute force over the hull, O(n)): the height of the
/// centre of mass above the corner along the push, with the part touching both fences.
pub fn corner_potential(hull: &PushHull, beta: f64, theta: f64) -> f64 {
    beta.cos() * hull.radius_function(PI - theta)
        + beta.sin() * hull.radius_function(-FRAC_PI_2 - theta)
}

/// Every stable pose of `polygon` pushed into the fence corner along `−(cos β, sin β)`
/// (Jia & Erdmann 1994, §3.1, Fig. 7): the strict local minima of the potential `U(θ)`, found
/// exactly among the breakpoints (see the module documentation for the derivation), each with its
/// contacts, basin of attraction and congruent poses. Non-convex parts touch the fences with
/// their convex hull; their centre of mass is the true polygon's area centroid.
///
/// O(n) for a convex part after the hull (O(n log n) for a non-convex one); the symmetry check
/// adds O(n) per pair of poses whose centres of mass coincide.
///
/// Fails when β is not finite or not strictly inside (0, π/2).
///
/// ```
/// use tabletop::feeding::corner_stable_poses;
/// use tabletop::geometry::{pt, Polygon};
/// // A 2 × 1 rectangle rests in the corner on either side, in four orientations.
/// let r = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let c = corner_stable_poses(&r, std::f64::consts::FRAC_PI_4).unwrap();
/// assert_eq!(c.poses.len(), 4);
/// let p0 = &c.poses[0];
/// assert!(p0.pose.theta.abs() < 1e-12 && p0.pose.x.abs() < 1e-12 && p0.pose.y.abs() < 1e-12);
/// assert_eq!(p0.contacts.bottom, vec![0, 1]);
/// assert_eq!(p0.contacts.left, vec![0, 3]);
/// assert_eq!(c.poses[2].congruent_to, vec![0]); // a half turn gives the same region
/// ```
pub fn corner_stable_poses(polygon: &Polygon, beta: f64) -> Result<CornerPoses, FeedingError> {
    if !beta.is_finite() {
        return Err(FeedingError::NonFiniteAngle {
            what: "push angle β",
            value: beta,
        });
    }
    if !(beta > 0.0 && beta < FRAC_PI_2) {
        return Err(FeedingError::CornerPushAngle { beta });
    }
    let hull = PushHull::new(polygon);
    Ok(corner_stable_poses_of_hull(polygon, &hull, beta))
}

/// As [`corner_stable_poses`], reusing a computed hull (β already checked).
pub(crate) fn corner_stable_poses_of_hull(
    polygon: &Polygon,
    hull: &PushHull,
    beta: f64,
) -> CornerPoses {
    let (cb, sb) = (beta.cos(), beta.sin());
    let bps = breakpoints(hull);
    let m = bps.len();
    // Contact vertices just after each breakpoint; "before" is the previous breakpoint's "after".
    let mut left_after = vec![0usize; m];
    let mut bottom_after = vec![0usize; m];
    let last_left = bps
        .iter()
        .rev()
        .find_map(|b| b.left_edge)
        .expect("h ≥ 3 left events");
    let last_bottom = bps
        .iter()
        .rev()
        .find_map(|b| b.bottom_edge)
        .expect("h ≥ 3 bottom events");
    let (mut cur_l, mut cur_b) = (last_left, last_bottom);
    for (i, b) in bps.iter().enumerate() {
        if let Some(k) = b.left_edge {
            cur_l = k;
        }
        if let Some(k) = b.bottom_edge {
            cur_b = k;
        }
        left_after[i] = cur_l;
        bottom_after[i] = cur_b;
    }
    // U'(θ) = cos β·(R q_a)_y − sin β·(R q_b)_x, with (sin θ, cos θ) computed once a breakpoint.
    let slope = |(s, c): (f64, f64), a: usize, b: usize| {
        let (qa, qb) = (hull.q(a), hull.q(b));
        cb * (s * qa.x + c * qa.y) - sb * (c * qb.x - s * qb.y)
    };
    let tau = 1e-12 * hull.radius();
    let mut stable = Vec::new();
    let mut marginal = Vec::new();
    // Interval i runs from breakpoint i to i + 1 with the "after" vertices of i.
    let mut interval_max: Vec<Option<f64>> = vec![None; m];
    let mut right_slope = vec![0.0; m];
    let mut left_slope = vec![0.0; m];
    for i in 0..m {
        let prev = (i + m - 1) % m;
        let sc = bps[i].theta.sin_cos();
        left_slope[i] = slope(sc, left_after[prev], bottom_after[prev]);
        right_slope[i] = slope(sc, left_after[i], bottom_after[i]);
    }
    for i in 0..m {
        let (dl, dr) = (left_slope[i], right_slope[i]);
        if dl < -tau && dr > tau {
            stable.push(i);
        } else if dl <= tau && dr >= -tau && (dl.abs() <= tau || dr.abs() <= tau) {
            marginal.push(bps[i].theta);
        }
        let next = (i + 1) % m;
        if dr > 0.0 && left_slope[next] <= 0.0 {
            let (a, b) = (hull.q(left_after[i]), hull.q(bottom_after[i]));
            let big_a = -cb * a.x - sb * b.y;
            let big_b = cb * a.y - sb * b.x;
            let lo = bps[i].theta;
            let mut hi = bps[next].theta;
            if hi <= lo {
                hi += TAU;
            }
            let mut t = big_b.atan2(big_a);
            t = lo + wrap_angle(t - lo);
            if t > hi {
                // Rounding put the crest a hair outside its piece: clamp to the nearer end.
                t = if t - hi < TAU - (t - lo) { hi } else { lo };
            }
            interval_max[i] = Some(t);
        }
    }
    let basins = basins_of(&stable, &interval_max, &bps);
    let mut poses: Vec<CornerPose> = stable
        .iter()
        .zip(basins)
        .map(|(&i, basin)| {
            let b = &bps[i];
            let prev = (i + m - 1) % m;
            place(
                polygon,
                hull,
                b,
                [left_after[prev], left_after[i]],
                [bottom_after[prev], bottom_after[i]],
                basin,
                beta,
            )
        })
        .collect();
    let congruent = congruent_poses(
        polygon,
        &poses.iter().map(|p| p.pose).collect::<Vec<_>>(),
        1e-9 * hull.radius().max(f64::MIN_POSITIVE),
    );
    for (p, c) in poses.iter_mut().zip(congruent) {
        p.congruent_to = c;
    }
    let mut maxima: Vec<f64> = interval_max
        .iter()
        .flatten()
        .map(|&t| wrap_angle(t))
        .collect();
    maxima.sort_by(f64::total_cmp);
    CornerPoses {
        beta,
        centroid: hull.centroid(),
        poses,
        marginal,
        maxima,
    }
}

/// All breakpoints in increasing `θ ∈ [0, 2π)`, merged across fences (O(h)).
fn breakpoints(hull: &PushHull) -> Vec<Breakpoint> {
    let h = hull.len();
    // θ_L(k) = π − ν_k decreases with k cyclically: read it backwards from its smallest value.
    let family = |offset: f64| -> Vec<(f64, usize)> {
        let vals: Vec<f64> = (0..h)
            .map(|k| wrap_angle(offset - hull.normal_angle(k)))
            .collect();
        let start = (0..h)
            .min_by(|&a, &b| vals[a].total_cmp(&vals[b]))
            .unwrap_or(0);
        let mut out: Vec<(f64, usize)> = (0..h)
            .map(|s| {
                let k = (start + h - s) % h;
                (vals[k], k)
            })
            .collect();
        if out.windows(2).any(|w| w[1].0 < w[0].0) {
            // Only rounding of nearly parallel edges can break the order; sort to be safe.
            out.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        out
    };
    let left = family(PI);
    let bottom = family(3.0 * FRAC_PI_2);
    let mut bps: Vec<Breakpoint> = Vec::with_capacity(2 * h);
    let (mut i, mut j) = (0, 0);
    while i < h || j < h {
        let take_left = j >= h || (i < h && left[i].0 <= bottom[j].0);
        let bp = if take_left {
            i += 1;
            Breakpoint {
                theta: left[i - 1].0,
                left_edge: Some(left[i - 1].1),
                bottom_edge: None,
            }
        } else {
            j += 1;
            Breakpoint {
                theta: bottom[j - 1].0,
                left_edge: None,
                bottom_edge: Some(bottom[j - 1].1),
            }
        };
        if let Some(last) = bps.last_mut() {
            if bp.theta - last.theta <= BREAKPOINT_MERGE && merge(last, &bp) {
                continue;
            }
        }
        bps.push(bp);
    }
    // Across the wrap: a breakpoint just below 2π and one just above 0.
    if bps.len() > 2 {
        let first = bps[0];
        let last = *bps.last().unwrap();
        if first.theta + TAU - last.theta <= BREAKPOINT_MERGE {
            let mut merged = first;
            if merge(&mut merged, &last) {
                bps[0] = merged;
                bps.pop();
            }
        }
    }
    bps
}

/// Merges `b` into `a` when they flush edges on different fences.
fn merge(a: &mut Breakpoint, b: &Breakpoint) -> bool {
    match (a.left_edge, a.bottom_edge, b.left_edge, b.bottom_edge) {
        (Some(_), None, None, Some(e)) => {
            a.bottom_edge = Some(e);
            a.theta = 0.5 * (a.theta + b.theta);
            true
        }
        (None, Some(_), Some(e), None) => {
            a.left_edge = Some(e);
            a.theta = 0.5 * (a.theta + b.theta);
            true
        }
        _ => false,
    }
}

/// The basin of each stable breakpoint: from the last maximum before it to the first after it.
fn basins_of(stable: &[usize], interval_max: &[Option<f64>], bps: &[Breakpoint]) -> Vec<Basin> {
    let m = bps.len();
    stable
        .iter()
        .map(|&i| {
            let th = bps[i].theta;
            let mut hi = None;
            for s in 0..m {
                let j = (i + s) % m;
                if let Some(t) = interval_max[j] {
                    hi = Some(th + wrap_angle(t - th));
                    break;
                }
            }
            let mut lo = None;
            for s in 1..=m {
                let j = (i + m - s) % m;
                if let Some(t) = interval_max[j] {
                    let d = wrap_angle(th - t);
                    lo = Some(th - if d == 0.0 { TAU } else { d });
                    break;
                }
            }
            match (lo, hi) {
                (Some(lo), Some(hi)) if hi > lo => Basin {
                    lo,
                    hi: hi.min(lo + TAU),
                },
                _ => Basin {
                    lo: th - PI,
                    hi: th + PI,
                },
            }
        })
        .collect()
}

/// Places the part at a stable breakpoint touching both fences and names its contacts.
fn place(
    polygon: &Polygon,
    hull: &PushHull,
    b: &Breakpoint,
    left_vertices: [usize; 2],
    bottom_vertices: [usize; 2],
    basin: Basin,
    beta: f64,
) -> CornerPose {
    let theta = wrap_angle(b.theta);
    let rot = Pose::new(0.0, 0.0, theta);
    let contacts_of = |edge: Option<usize>, vertex: usize| -> (Vec<usize>, Option<[usize; 2]>) {
        match edge {
            Some(k) => (
                hull.edge_vertices(k).to_vec(),
                Some([hull.hull_index(k), hull.hull_index(k + 1)]),
            ),
            None => (vec![hull.hull_index(vertex)], None),
        }
    };
    let (mut left, left_flush_edge) = contacts_of(b.left_edge, left_vertices[1]);
    let (mut bottom, bottom_flush_edge) = contacts_of(b.bottom_edge, bottom_vertices[1]);
    let vs = polygon.vertices();
    // `0.0 −` rather than negation: no negative zeros in the output.
    let x = 0.0
        - left
            .iter()
            .map(|&i| rot.apply(&vs[i]).x)
            .fold(f64::INFINITY, f64::min);
    let y = 0.0
        - bottom
            .iter()
            .map(|&i| rot.apply(&vs[i]).y)
            .fold(f64::INFINITY, f64::min);
    let pose = Pose::new(x, y, theta);
    // Order along each fence: bottom by x, left by y (ascending).
    bottom.sort_by(|&a, &b| pose.apply(&vs[a]).x.total_cmp(&pose.apply(&vs[b]).x));
    left.sort_by(|&a, &b| pose.apply(&vs[a]).y.total_cmp(&pose.apply(&vs[b]).y));
    let c = pose.apply(&hull.centroid());
    let potential = beta.cos() * c.x + beta.sin() * c.y;
    CornerPose {
        pose,
        contacts: CornerContacts {
            bottom,
            left,
            bottom_flush_edge,
            left_flush_edge,
        },
        basin,
        potential,
        congruent_to: Vec::new(),
    }
}

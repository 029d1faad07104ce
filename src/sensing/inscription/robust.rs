//! Robustness (Jia & Erdmann 1994, §4): tolerances, and least-squares refinement of a candidate
//! pose on the cone constraints, with its residual and uncertainty.

use super::prepared::PreparedPart;
use super::{HalfPlane, InscriptionError};
use crate::geometry::{angle_diff, wrap_angle, Point, Pose, Vector};
use nalgebra::{Matrix3, Vector3};

/// Relative tolerance of exact readings: a pose is consistent when every ray (line) misses the
/// placed part by at most `EXACT_REL × scale`, where scale is the part's radius plus the spread
/// of the cone apexes.
pub const EXACT_REL: f64 = 1e-9;

/// How exact the readings are assumed to be.
///
/// `ray_sigma = 0` means exact cones: poses must satisfy every constraint to [`EXACT_REL`].
/// Otherwise each ray's direction is taken to carry Gaussian noise of standard deviation
/// `ray_sigma` radians about its apex (§4: "allowing some tolerance for intersecting locus
/// curves"); a pose is kept when its weighted least-squares residual passes a χ² test at
/// level `1e-4`, and its reported tolerance is `sigmas` standard deviations of the linearised
/// estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Standard deviation of each ray's angle (radians); 0 for exact readings.
    pub ray_sigma: f64,
    /// Half-width of the reported tolerance box, in standard deviations.
    pub sigmas: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance::exact()
    }
}

impl Tolerance {
    /// Exact readings.
    pub const fn exact() -> Tolerance {
        Tolerance {
            ray_sigma: 0.0,
            sigmas: 4.0,
        }
    }

    /// Readings whose ray angles carry Gaussian noise of `sigma` radians.
    pub const fn angular(sigma: f64) -> Tolerance {
        Tolerance {
            ray_sigma: sigma,
            sigmas: 4.0,
        }
    }

    /// Whether the readings are taken as exact.
    pub fn is_exact(&self) -> bool {
        self.ray_sigma == 0.0
    }

    pub(crate) fn validate(&self) -> Result<(), InscriptionError> {
        if !(self.ray_sigma.is_finite() && self.ray_sigma >= 0.0) {
            return Err(InscriptionError::BadTolerance(format!(
                "ray noise {} must be a finite number ≥ 0",
                self.ray_sigma
            )));
        }
        if self.ray_sigma >= 0.5 {
            return Err(InscriptionError::BadTolerance(format!(
                "ray noise {} rad is too large for cones to carry information",
                self.ray_sigma
            )));
        }
        if !(self.sigmas.is_finite() && self.sigmas > 0.0) {
            return Err(InscriptionError::BadTolerance(format!(
                "sigmas {} must be a finite number > 0",
                self.sigmas
            )));
        }
        Ok(())
    }
}

/// Half-widths of a pose's tolerance box.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct PoseTolerance {
    /// Orientation half-width (radians).
    pub theta: f64,
    /// x half-width (world units).
    pub x: f64,
    /// y half-width (world units).
    pub y: f64,
}

/// A pose consistent with the readings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseCandidate {
    /// The pose (DESIGN.md convention), θ in `[0, 2π)`.
    pub pose: Pose,
    /// Largest distance by which a ray (bounding line) misses or cuts the placed part.
    pub residual: f64,
    /// Weighted sum of squared residuals (χ² under the noise model; with exact readings the
    /// weights use the exact tolerance as the standard deviation).
    pub chi2: f64,
    /// Tolerance box about `pose` (`sigmas` standard deviations of the linearised estimate).
    pub tolerance: PoseTolerance,
}

impl PoseCandidate {
    /// Whether `p` lies in this candidate's tolerance box (orientation compared modulo 2π).
    pub fn contains(&self, p: &Pose) -> bool {
        angle_diff(p.theta, self.pose.theta).abs() <= self.tolerance.theta
            && (p.x - self.pose.x).abs() <= self.tolerance.x
            && (p.y - self.pose.y).abs() <= self.tolerance.y
    }
}

/// One support constraint: the part must touch `h` from inside. `apex` is where the ray starts
/// (for the noise model), if the line comes from a cone.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Constraint {
    pub h: HalfPlane,
    pub apex: Option<Point>,
    /// The direction angle of `h.normal`, computed once (the support search needs it at
    /// every evaluation).
    pub angle: f64,
}

impl Constraint {
    pub(crate) fn new(h: HalfPlane, apex: Option<Point>) -> Constraint {
        Constraint {
            h,
            apex,
            angle: h.normal_angle(),
        }
    }
}

/// Residuals and a Jacobian row: `r = max_k ⟨R(θ) v_k + t, n⟩ − c`.
fn residual_row(
    part: &PreparedPart,
    c: &Constraint,
    p: &Pose,
    (s, co): (f64, f64),
) -> (f64, [f64; 3], usize) {
    let n = c.h.normal;
    let (val, k) = part.support_sc(p.theta, (s, co), &n, c.angle);
    let r = val + p.x * n.x + p.y * n.y - c.h.offset;
    // d/dθ ⟨R(θ) v, n⟩ = ⟨R(θ) J v, n⟩ = ⟨−sin θ v + cos θ J v, n⟩.
    let dth = -s * part.v[k].dot(&n) + co * part.jv[k].dot(&n);
    (r, [dth, n.x, n.y], k)
}

/// The result of refining one pose.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Refined {
    pub pose: Pose,
    pub residual: f64,
    pub chi2: f64,
    pub tolerance: PoseTolerance,
}

/// Per-constraint standard deviations at `p`.
fn sigmas(
    part: &PreparedPart,
    cons: &[Constraint],
    p: &Pose,
    tol: &Tolerance,
    scale: f64,
) -> Vec<f64> {
    cons.iter()
        .map(|c| {
            if tol.is_exact() {
                return EXACT_REL * scale;
            }
            let rho = match c.apex {
                Some(o) => {
                    let (_, _, k) = residual_row(part, c, p, p.theta.sin_cos());
                    let x = part.placed(p, k);
                    (x - o.coords).norm()
                }
                None => scale,
            };
            tol.ray_sigma * rho.max(1e-3 * scale)
        })
        .collect()
}

/// Levenberg–Marquardt on the support constraints (§4: each ray tangent to the placed part),
/// from `start`. Returns the refined pose, its largest residual, χ² and tolerance box.
pub(crate) fn refine(
    part: &PreparedPart,
    cons: &[Constraint],
    start: Pose,
    tol: &Tolerance,
    scale: f64,
) -> Refined {
    let sig = sigmas(part, cons, &start, tol, scale);
    let eval = |p: &Pose| -> (f64, Matrix3<f64>, Vector3<f64>, f64) {
        let mut jtj = Matrix3::zeros();
        let mut jtr = Vector3::zeros();
        let mut cost = 0.0;
        let mut rmax: f64 = 0.0;
        let sc = p.theta.sin_cos();
        for (c, s) in cons.iter().zip(&sig) {
            let (r, row, _) = residual_row(part, c, p, sc);
            let j = Vector3::new(row[0] / s, row[1] / s, row[2] / s);
            let rw = r / s;
            jtj += j * j.transpose();
            jtr += j * rw;
            cost += rw * rw;
            rmax = rmax.max(r.abs());
        }
        (cost, jtj, jtr, rmax)
    };
    let mut p = start;
    let (mut cost, mut jtj, mut jtr, mut rmax) = eval(&p);
    let mut lambda = 1e-9;
    for _ in 0..60 {
        // Converged to rounding: nothing left to gain.
        if cost < 1e-24 || rmax <= 4.0 * f64::EPSILON * scale {
            break;
        }
        let mut a = jtj;
        for i in 0..3 {
            a[(i, i)] += lambda * jtj[(i, i)].max(1e-30);
        }
        let Some(delta) = a.cholesky().map(|ch| ch.solve(&(-jtr))) else {
            lambda *= 10.0;
            continue;
        };
        let q = Pose::new(p.x + delta[1], p.y + delta[2], p.theta + delta[0]);
        let (c2, j2, r2, m2) = eval(&q);
        let small = delta[0].abs() < 1e-15 && delta[1].abs().max(delta[2].abs()) < 1e-15 * scale;
        if c2 <= cost {
            let gain = cost - c2;
            p = q;
            (cost, jtj, jtr, rmax) = (c2, j2, r2, m2);
            lambda = (lambda / 10.0).max(1e-12);
            if small || gain <= 1e-12 * cost {
                break;
            }
        } else {
            lambda *= 10.0;
            if lambda > 1e4 || small {
                break;
            }
        }
    }
    p.theta = wrap_angle(p.theta);
    // Linearised covariance (Jᵀ W J)⁻¹; regularised if singular.
    let mut reg = jtj;
    let tr = jtj.trace().max(1e-300);
    for i in 0..3 {
        reg[(i, i)] += 1e-12 * tr;
    }
    let cov = reg.try_inverse().unwrap_or_else(Matrix3::zeros);
    let k = tol.sigmas;
    let tolerance = PoseTolerance {
        theta: k * cov[(0, 0)].max(0.0).sqrt(),
        x: k * cov[(1, 1)].max(0.0).sqrt(),
        y: k * cov[(2, 2)].max(0.0).sqrt(),
    };
    Refined {
        pose: p,
        residual: rmax,
        chi2: cost,
        tolerance,
    }
}

/// The χ² value exceeded with probability 1e-4 at `dof` degrees of freedom (Wilson–Hilferty).
pub(crate) fn chi2_gate(dof: usize) -> f64 {
    let k = dof.max(1) as f64;
    let z = 3.719; // standard normal quantile at 1 − 1e-4
    let h = 2.0 / (9.0 * k);
    k * (1.0 - h + z * h.sqrt()).powi(3)
}

/// Whether a refined pose is consistent with the readings.
pub(crate) fn accepted(r: &Refined, n_constraints: usize, tol: &Tolerance, scale: f64) -> bool {
    if tol.is_exact() {
        r.residual <= EXACT_REL * scale
    } else {
        r.chi2 <= chi2_gate(n_constraints.saturating_sub(3))
    }
}

/// Sorts candidates by θ and merges those that are the same pose: within `eps_theta` and
/// `eps_xy`, or within a twentieth of the smaller tolerance box. Keeps the one with the
/// smaller χ².
pub(crate) fn dedupe(mut v: Vec<PoseCandidate>, eps_theta: f64, eps_xy: f64) -> Vec<PoseCandidate> {
    v.sort_by(|a, b| a.pose.theta.total_cmp(&b.pose.theta));
    let same = |a: &PoseCandidate, b: &PoseCandidate| {
        let close = angle_diff(a.pose.theta, b.pose.theta).abs() <= eps_theta
            && (Vector::new(a.pose.x - b.pose.x, a.pose.y - b.pose.y)).norm() <= eps_xy;
        // Refinements from different starts that reach the same minimum agree far better than
        // their tolerance; distinct minima inside one box are kept apart.
        let (ta, tb) = (&a.tolerance, &b.tolerance);
        let near = angle_diff(a.pose.theta, b.pose.theta).abs() <= 0.05 * ta.theta.min(tb.theta)
            && (a.pose.x - b.pose.x).abs() <= 0.05 * ta.x.min(tb.x)
            && (a.pose.y - b.pose.y).abs() <= 0.05 * ta.y.min(tb.y);
        close || near
    };
    let mut out: Vec<PoseCandidate> = Vec::with_capacity(v.len());
    for c in v {
        match out.iter_mut().find(|o| same(o, &c)) {
            Some(o) => {
                if c.chi2 < o.chi2 {
                    *o = c;
                }
            }
            None => out.push(c),
        }
    }
    out.sort_by(|a, b| a.pose.theta.total_cmp(&b.pose.theta));
    out
}

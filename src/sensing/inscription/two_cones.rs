//! Two-cone inscription: intersecting two locus curves (Jia & Erdmann 1994, §2.2.3, proof of
//! Claim 1 and Corollary 1).

use super::locus::WedgeSolver;
use super::prepared::{Cells, PreparedPart};
use super::Cone;
use crate::geometry::{wrap_angle, Pose, Vector};

/// Where to look for intersections: `gate` bounds `|t₁(θ) − t₂(θ)|` at a candidate (world units)
/// and `margin` how far (radians) a candidate may fall outside its interval pair.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gate {
    pub gate: f64,
    pub margin: f64,
}

/// Candidate poses where the locus curves of `c1` and `c2` meet (or, with noise, come within
/// `gate.gate`): one pass over the at most `4n` cells where all four contact vertices are fixed
/// (the refinement of both cones' interval sequences, §2.2.3, Claim 1).
///
/// On a cell both curves have the form `o_i + a_i cos θ + b_i sin θ`, so they meet where
/// `D u = w` with `D = [a₁ − a₂, b₁ − b₂]`, `u = (cos θ, sin θ)` and `w = o₂ − o₁`. The paper
/// solves one coordinate (`θ = β − α`, `π − β − α`) and checks the other; we solve along the
/// principal axes of `D` instead, which is the same two-root construction but well conditioned
/// whatever the cones' orientation: with `v₁, v₂` the eigenvectors of `DᵀD` (eigenvalues
/// `σ₁² ≥ σ₂²`), `⟨u, v₁⟩ = ⟨D v₁, w⟩ / σ₁²` and `⟨u, v₂⟩ = ±√(1 − ⟨u, v₁⟩²)`. Both signs are
/// kept when they satisfy `D u = w` within the gate: that is the degenerate case (`D` of rank 1,
/// a line-segment locus difference, or two cones sharing a bounding line) in which a cell holds
/// two poses; tangential meetings (`⟨u, v₁⟩ = ±1`) give one double root. Candidates are then
/// refined and verified on the true support constraints by the caller, which also merges the
/// copies found on both sides of a cell boundary.
pub(crate) fn candidates(part: &PreparedPart, c1: &Cone, c2: &Cone, g: Gate, out: &mut Vec<Pose>) {
    let [l1, r1] = c1.half_planes();
    let [l2, r2] = c2.half_planes();
    let s1 = WedgeSolver::new(&l1, &r1);
    let s2 = WedgeSolver::new(&l2, &r2);
    let w = c2.apex - c1.apex;
    let wn = w.norm().max(f64::MIN_POSITIVE);
    let inv_wn = 1.0 / wn;
    let alphas = [
        l1.normal_angle(),
        r1.normal_angle(),
        l2.normal_angle(),
        r2.normal_angle(),
    ];
    let mut cache1 = (usize::MAX, usize::MAX, Vector::zeros(), Vector::zeros());
    let mut cache2 = cache1;
    for cell in Cells::new(part, alphas) {
        let [i1, j1, i2, j2] = cell.vertex;
        if (cache1.0, cache1.1) != (i1, j1) {
            let (a, b) = s1.coefficients(part, i1, j1);
            cache1 = (i1, j1, a, b);
        }
        if (cache2.0, cache2.1) != (i2, j2) {
            let (a, b) = s2.coefficients(part, i2, j2);
            cache2 = (i2, j2, a, b);
        }
        let d1 = cache1.2 - cache2.2;
        let d2 = cache1.3 - cache2.3;
        let p = d1.norm_squared();
        let r = d2.norm_squared();
        // A cheap exact exclusion before the eigen solve: for unit u and u* = D⁻¹w,
        // |Du − w| = |D(u − u*)| ≥ σ₂ |1 − |u*|| ≥ ||det D| − |adj(D) w|| / ‖D‖_F (by continuity
        // also for singular D). So no candidate of this cell passes the gate when
        // ||det D| − |adj(D) w|| > gate ‖D‖_F; `g_bound` ≥ gate ‖D‖_F by AM–GM
        // (√x ≤ (x/c + c)/2 for any c > 0, here c = |w|), so the test needs no square root.
        let det = (d1.x * d2.y - d1.y * d2.x).abs();
        let adj = Vector::new(d2.y * w.x - d2.x * w.y, d1.x * w.y - d1.y * w.x);
        let a2 = adj.norm_squared();
        let g_bound = 0.5 * g.gate * ((p + r) * inv_wn + wn);
        let (hi, lo) = (det + g_bound, det - g_bound);
        if a2 > hi * hi || (lo > 0.0 && a2 < lo * lo) {
            continue;
        }
        let q = d1.dot(&d2);
        let half = 0.5 * (p - r);
        let disc = (half * half + q * q).sqrt();
        let lam1 = 0.5 * (p + r) + disc;
        if lam1 <= 0.0 {
            continue;
        }
        // Eigenvector of DᵀD for λ₁, from the better conditioned of its two forms.
        let e_a = Vector::new(q, lam1 - p);
        let e_b = Vector::new(lam1 - r, q);
        let v1 = if e_a.norm_squared() >= e_b.norm_squared() {
            e_a
        } else {
            e_b
        };
        let v1n = v1.norm();
        let v1 = if v1n > 0.0 {
            v1 / v1n
        } else {
            Vector::new(1.0, 0.0)
        };
        let v2 = Vector::new(-v1.y, v1.x);
        let dv1 = d1 * v1.x + d2 * v1.y;
        let u1 = (dv1.dot(&w) / lam1).clamp(-1.0, 1.0);
        let u2 = (1.0 - u1 * u1).max(0.0).sqrt();
        for sign in [1.0, -1.0] {
            if sign < 0.0 && u2 == 0.0 {
                break;
            }
            let u = v1 * u1 + v2 * (sign * u2);
            let miss = (d1 * u.x + d2 * u.y - w).norm();
            if miss > g.gate {
                continue;
            }
            let theta = u.y.atan2(u.x);
            // Inside [lo − margin, hi + margin], modulo 2π.
            let rel = wrap_angle(theta - cell.lo + g.margin);
            if rel > cell.hi - cell.lo + 2.0 * g.margin {
                continue;
            }
            let (s, c) = theta.sin_cos();
            let t = c1.apex.coords + cache1.2 * c + cache1.3 * s;
            out.push(Pose::new(t.x, t.y, wrap_angle(theta)));
        }
    }
}

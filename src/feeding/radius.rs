//! Goldberg's radius function in the part's frame: its minima (stable edges) and maxima, and the
//! push function they define.

use super::hull::PushHull;
use crate::geometry::wrap_angle;
use std::f64::consts::TAU;

/// The critical points of the radius function `h(φ)` of a part (Goldberg 1993, §3: the distance from
/// the centre of mass to the supporting line with outward normal angle `φ`, in the part's frame).
///
/// `h` is strictly concave between edge normals and has convex kinks at them, so its local minima
/// are edge normals `ν_j` and its local maxima are vertex directions `∠q_k`. Edge `j` is a minimum
/// (a *stable edge*: resting on it, the part does not turn) exactly when the foot of the
/// perpendicular from the centroid to the edge's line falls strictly inside the edge; vertex `k` is a
/// maximum exactly when its direction lies strictly inside its normal cone. Decision, tested: when
/// the foot falls on a vertex (to `1e-12·R`), the edge is not stable (the part rolls off) and the
/// vertex is not a maximum; the two critical points have merged and vanished.
///
/// Minima and maxima alternate around the circle; pushing a part against a fence along the fence's
/// normal descends `h` from the initial contact direction to the minimum between the two maxima
/// around it (Goldberg's push function).
#[derive(Clone, Debug, PartialEq)]
pub struct RadiusFunction {
    /// Stable edges: `(ν_j, j)` with `ν_j` the edge's outward normal angle in `[0, 2π)`, sorted.
    pub(crate) minima: Vec<(f64, usize)>,
    /// Maxima: vertex directions in `[0, 2π)`, sorted.
    pub(crate) maxima: Vec<f64>,
    /// `h` at each minimum (the distance from the centroid to the stable edge), same order.
    pub(crate) min_values: Vec<f64>,
}

impl RadiusFunction {
    /// The critical points of the hull's radius function. O(h log h).
    pub fn new(hull: &PushHull) -> RadiusFunction {
        let h = hull.len();
        let tau = 1e-12 * hull.radius();
        let mut minima = Vec::new();
        let mut min_values = Vec::new();
        let mut maxima = Vec::new();
        for j in 0..h {
            let e = hull.q(j + 1) - hull.q(j);
            let t = e / e.norm();
            // h'(ν_j⁻) = ⟨q_j, t_j⟩, h'(ν_j⁺) = ⟨q_{j+1}, t_j⟩.
            if hull.q(j).dot(&t) < -tau && hull.q(j + 1).dot(&t) > tau {
                minima.push((hull.normal_angle(j), j));
            }
            let k = j + 1;
            let tn = {
                let e2 = hull.q(k + 1) - hull.q(k);
                e2 / e2.norm()
            };
            if hull.q(k).dot(&t) > tau && hull.q(k).dot(&tn) < -tau {
                let q = hull.q(k);
                maxima.push(wrap_angle(q.y.atan2(q.x)));
            }
        }
        minima.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, j) in &minima {
            min_values.push(hull.radius_function(hull.normal_angle(j)));
        }
        maxima.sort_by(f64::total_cmp);
        RadiusFunction {
            minima,
            maxima,
            min_values,
        }
    }

    /// Number of stable edges.
    pub fn stable_count(&self) -> usize {
        self.minima.len()
    }

    /// The stable edges' normal angles `ν` (sorted, in `[0, 2π)`) and hull edge indices.
    pub fn minima(&self) -> &[(f64, usize)] {
        &self.minima
    }

    /// The maxima (vertex directions), sorted, in `[0, 2π)`.
    pub fn maxima(&self) -> &[f64] {
        &self.maxima
    }

    /// Index into [`RadiusFunction::minima`] of the stable edge that contact direction `φ` descends
    /// to, and the distance from `φ` to the nearer basin end (a robustness margin). Each maximum
    /// belongs to the basin above it (half-open basins).
    pub fn settle(&self, phi: f64) -> (usize, f64) {
        let m = self.minima.len();
        if m == 1 || self.maxima.is_empty() {
            let margin = self
                .maxima
                .iter()
                .map(|&t| wrap_angle(phi - t).min(wrap_angle(t - phi)))
                .fold(f64::INFINITY, f64::min);
            return (0, margin);
        }
        let phi = wrap_angle(phi);
        let mx = self.maxima.len();
        // The maximum at or below φ (cyclically) opens φ's basin.
        let k = self.maxima.partition_point(|&t| t <= phi);
        let lo = if k == 0 {
            self.maxima[mx - 1] - TAU
        } else {
            self.maxima[k - 1]
        };
        let hi = if k == mx {
            self.maxima[0] + TAU
        } else {
            self.maxima[k]
        };
        // The minimum inside (lo, hi).
        let mid = self.minima.partition_point(|&(v, _)| v < lo.max(0.0));
        let idx = if lo < 0.0 {
            // The basin straddles 0: its minimum is either the last (near 2π) or the first.
            if self.minima[m - 1].0 - TAU > lo {
                m - 1
            } else {
                0
            }
        } else if mid < m && self.minima[mid].0 < hi {
            mid
        } else {
            0
        };
        (idx, (phi - lo).min(hi - phi))
    }

    /// The basin `(lo, hi)` (unwrapped around the minimum) of stable edge `i` (index into
    /// [`RadiusFunction::minima`]).
    pub fn basin(&self, i: usize) -> (f64, f64) {
        let v = self.minima[i].0;
        if self.maxima.is_empty() {
            return (v - std::f64::consts::PI, v + std::f64::consts::PI);
        }
        let m = self.maxima.len();
        let k = self.maxima.partition_point(|&t| t <= v);
        let lo = if k == 0 {
            self.maxima[m - 1] - TAU
        } else {
            self.maxima[k - 1]
        };
        let hi = if k == m {
            self.maxima[0] + TAU
        } else {
            self.maxima[k]
        };
        (lo, hi)
    }

    /// The smallest `s ≥ 1` such that turning the part by `2π·s/m` (`m` stable edges) maps the
    /// radius function's minima and maxima onto themselves: the push function then repeats `m/s`
    /// times around the circle, and stable edges `i` and `i + s` are indistinguishable by pushing
    /// (Goldberg 1993: parts are oriented "up to symmetry" of the push function). Tolerance
    /// `tol` radians.
    pub fn period(&self, tol: f64) -> usize {
        let m = self.minima.len();
        if m != self.maxima.len() {
            return m;
        }
        for s in 1..m {
            if !m.is_multiple_of(s) {
                continue;
            }
            let shift = TAU * s as f64 / m as f64;
            let close = |a: f64, b: f64| {
                let d = wrap_angle(a - b);
                d.min(TAU - d) <= tol
            };
            let ok = (0..m).all(|i| {
                close(self.minima[(i + s) % m].0, self.minima[i].0 + shift)
                    && close(self.maxima[(i + s) % m], self.maxima[i] + shift)
            });
            if ok {
                return s;
            }
        }
        m
    }
}

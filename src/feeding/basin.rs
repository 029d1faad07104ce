//! Basins of attraction: the orientations that descend to one stable pose.

use crate::geometry::wrap_angle;
use serde::Serialize;
use std::f64::consts::TAU;

/// An open interval of orientations `(lo, hi)` (radians, unwrapped so that `lo < theta < hi` for
/// the stable orientation `theta` it belongs to; `hi − lo ≤ 2π`). Every orientation strictly inside
/// descends to that stable orientation under the push; the ends are unstable equilibria (maxima of
/// the potential), where the outcome is undetermined.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Basin {
    /// Lower end (a maximum of the potential), radians.
    pub lo: f64,
    /// Upper end (the next maximum), radians.
    pub hi: f64,
}

impl Basin {
    /// The angular width `hi − lo`.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// Whether orientation `theta` (any winding) lies in the half-open interval `[lo, hi)` modulo
    /// 2π. The half-open convention assigns each maximum to the basin above it, so the basins of a
    /// fixture tile the circle exactly.
    pub fn contains(&self, theta: f64) -> bool {
        if self.width() >= TAU {
            return true;
        }
        let d = wrap_angle(theta - self.lo);
        d < self.width()
    }

    /// The fraction of the circle this basin covers: the probability of ending in its pose from
    /// an orientation drawn uniformly.
    pub fn fraction(&self) -> f64 {
        (self.width() / TAU).min(1.0)
    }
}

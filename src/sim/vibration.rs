//! A vibrated, tilted tray: the push that settles a part into the fence corner without being
//! held short of its stable pose by table friction.
//!
//! A steady tilt alone leaves a part wherever the push's torque about its contacts falls below
//! the support friction's torque: in a band on each side of every local maximum of the corner
//! potential U(θ), and near minima whose basin is narrow. At a tilt of accel/μg = 1.4 about half
//! of all random drops end in such a band. A steeper tilt narrows the bands but presses the part
//! into the compliant walls, which moves its resting pose off the analytic one. Vibratory feeders
//! solve the same problem by shaking: a shake that changes direction every step keeps the part
//! sliding, and a fading shake lets it find the bottom of its basin.

use crate::geometry::Vector;
use rand::Rng;

/// A fading vibration on top of a tilt push.
///
/// At step `k` of `steps`, with f = (1 − k/steps)², the push is `tilt` × (1 + `boost` f) plus a
/// shake of `shake` × |`tilt`| × f in a fresh uniformly random direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vibration {
    /// The steady tilt push (an acceleration).
    pub tilt: Vector,
    /// Shake amplitude at the start, as a multiple of |tilt|.
    pub shake: f64,
    /// Extra tilt at the start, as a multiple of the tilt.
    pub boost: f64,
    /// How many steps the vibration lasts.
    pub steps: usize,
}

impl Vibration {
    /// Default shake amplitude (× |tilt|): 5.
    pub const DEFAULT_SHAKE: f64 = 5.0;
    /// Default extra tilt at the start (× tilt): 2.
    pub const DEFAULT_BOOST: f64 = 2.0;

    /// The default vibration of `tilt` for `steps` steps.
    pub fn new(tilt: Vector, steps: usize) -> Vibration {
        Vibration {
            tilt,
            shake: Self::DEFAULT_SHAKE,
            boost: Self::DEFAULT_BOOST,
            steps,
        }
    }

    /// The push (acceleration) for step `k`; draws one direction from `rng`.
    pub fn push(&self, k: usize, rng: &mut impl Rng) -> Vector {
        let f = if self.steps == 0 {
            0.0
        } else {
            (1.0 - (k as f64 / self.steps as f64).min(1.0)).powi(2)
        };
        let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        self.tilt * (1.0 + self.boost * f)
            + Vector::new(phi.cos(), phi.sin()) * (self.shake * self.tilt.norm() * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn fades_to_the_plain_tilt() {
        let v = Vibration::new(Vector::new(-3.0, -4.0), 100);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        // At the start the push is tilt × 3 plus a shake of length 5 × |tilt| = 25.
        let p0 = v.push(0, &mut rng);
        assert!(((p0 - v.tilt * 3.0).norm() - 25.0).abs() < 1e-12);
        assert_eq!(v.push(100, &mut rng), v.tilt);
        assert_eq!(v.push(1000, &mut rng), v.tilt);
        // Halfway, f = 1/4.
        let p = v.push(50, &mut rng);
        assert!(((p - v.tilt * 1.5).norm() - 6.25).abs() < 1e-12);
    }
}

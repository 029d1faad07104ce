//! Rigid poses in the plane.

use super::{Point, Vector};
use serde::{Deserialize, Serialize};

/// A rigid pose `(x, y, theta)`: rotate a part's own vertices by `theta` about the part's origin,
/// then translate by `(x, y)` (DESIGN.md, Conventions).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Translation along x (world units).
    pub x: f64,
    /// Translation along y (world units).
    pub y: f64,
    /// Rotation (radians, counterclockwise).
    pub theta: f64,
}

impl Pose {
    /// A pose from its three numbers.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose { x, y, theta }
    }

    /// The identity pose.
    pub const fn identity() -> Self {
        Pose::new(0.0, 0.0, 0.0)
    }

    /// The translation as a vector.
    pub fn translation(&self) -> Vector {
        Vector::new(self.x, self.y)
    }

    /// Rotates a vector by `theta`.
    #[inline]
    pub fn rotate(&self, v: &Vector) -> Vector {
        let (s, c) = self.theta.sin_cos();
        Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// Maps a point from the part's frame to the world.
    #[inline]
    pub fn apply(&self, p: &Point) -> Point {
        let (s, c) = self.theta.sin_cos();
        Point::new(c * p.x - s * p.y + self.x, s * p.x + c * p.y + self.y)
    }

    /// Maps a world point into the part's frame.
    #[inline]
    pub fn apply_inverse(&self, p: &Point) -> Point {
        let (s, c) = self.theta.sin_cos();
        let (dx, dy) = (p.x - self.x, p.y - self.y);
        Point::new(c * dx + s * dy, -s * dx + c * dy)
    }

    /// `self ∘ other`: first `other`, then `self`.
    pub fn compose(&self, other: &Pose) -> Pose {
        let t = self.apply(&Point::new(other.x, other.y));
        Pose::new(t.x, t.y, self.theta + other.theta)
    }

    /// The inverse pose: `inverse().apply(apply(p)) == p`.
    pub fn inverse(&self) -> Pose {
        let t = self.apply_inverse(&Point::origin());
        Pose::new(t.x, t.y, -self.theta)
    }

    /// Whether all three numbers are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

impl std::fmt::Display for Pose {
    /// `(x, y, θ°)`, with θ in degrees for people.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {}, {}°)", self.x, self.y, self.theta.to_degrees())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_compose_round_trip() {
        let p = Pose::new(3.0, -2.0, 0.7);
        let q = Point::new(1.5, 4.0);
        let w = p.apply(&q);
        let back = p.apply_inverse(&w);
        assert!((back - q).norm() < 1e-12);
        let inv = p.inverse();
        assert!((inv.apply(&w) - q).norm() < 1e-12);
        let id = p.compose(&inv);
        assert!(id.x.abs() < 1e-12 && id.y.abs() < 1e-12 && id.theta.abs() < 1e-12);
    }
}

//! Coulomb support friction of a part sliding on the table under uniform pressure.
//!
//! Rapier has no friction for a top-down world (its damping is viscous), so each step we apply
//! the friction force and torque ourselves. The pressure is uniform, `p = m g / A`. The part's
//! area is represented by quadrature points (centroids of a regular subdivision of an ear-clipping
//! triangulation, each weighted by its area), so a point `r` slipping at `v_rel(r)` relative to
//! the table (or to a conveyor belt under it) feels `−μ p v_rel/|v_rel| dA`.
//!
//! The friction is applied after each Rapier step as a velocity change, `Δv = F dt / m` and
//! `Δω = τ dt / I`, where a change that would reverse the slip (of the centre of mass relative to
//! the belt under it, or of the rotation) stops it instead. This is the impulse form of Coulomb
//! friction: it holds a part still under any push below `μ g`, without the chatter of an explicit
//! force near zero speed, and lets contacts with fences act on the friction-corrected velocity.

use crate::geometry::{triangulate, Point, Polygon, Vector};

/// Quadrature of a part's area about its centre of mass, for support friction.
#[derive(Clone, Debug)]
pub struct SupportFriction {
    /// Sample offsets from the centre of mass, in the part's own frame (unrotated).
    pub samples: Vec<(Vector, f64)>,
    /// Part area.
    pub area: f64,
    /// ∫|r| dA about the centre of mass (for the largest friction torque).
    pub radial_moment: f64,
}

impl SupportFriction {
    /// Builds a quadrature with about `target` points for `poly` (part frame), about `com`.
    pub fn new(poly: &Polygon, com: &Point, target: usize) -> SupportFriction {
        let vs = poly.vertices();
        let tris = triangulate(poly);
        let area = poly.area();
        let mut samples = Vec::new();
        for t in &tris {
            let (a, b, c) = (vs[t[0]], vs[t[1]], vs[t[2]]);
            let ta = 0.5 * ((b - a).perp(&(c - a))).abs();
            // Subdivide into k² similar triangles, k from the triangle's share of the target.
            let k = ((target as f64 * ta / area).sqrt().ceil() as usize).max(1);
            let kf = k as f64;
            let w = ta / (kf * kf);
            for i in 0..k {
                for j in 0..(k - i) {
                    let (fi, fj) = (i as f64, j as f64);
                    // Upward sub-triangle centroid.
                    let u = (fi + 1.0 / 3.0) / kf;
                    let v = (fj + 1.0 / 3.0) / kf;
                    samples.push(((a + (b - a) * u + (c - a) * v) - com, w));
                    if i + j + 1 < k {
                        let u = (fi + 2.0 / 3.0) / kf;
                        let v = (fj + 2.0 / 3.0) / kf;
                        samples.push(((a + (b - a) * u + (c - a) * v) - com, w));
                    }
                }
            }
        }
        let radial_moment = samples.iter().map(|(r, w)| r.norm() * w).sum();
        SupportFriction {
            samples,
            area,
            radial_moment,
        }
    }

    /// Kinetic friction force and torque (about the centre of mass) on a part of mass `mass`,
    /// coefficient `mu`, gravity `g`, centre of mass `com`, orientation `theta`, moving at `v`
    /// (centre of mass) and `omega`; `belt(p)` is the table's velocity under world point `p`.
    #[allow(clippy::too_many_arguments)]
    pub fn force_torque(
        &self,
        mu: f64,
        g: f64,
        mass: f64,
        com: &Point,
        theta: f64,
        v: &Vector,
        omega: f64,
        belt: &dyn Fn(&Point) -> Vector,
    ) -> (Vector, f64) {
        if mu == 0.0 {
            return (Vector::zeros(), 0.0);
        }
        let p = mass * g / self.area;
        let (s, c) = theta.sin_cos();
        let scale = self.radial_moment / self.area;
        let eps = 1e-12 * (1.0 + v.norm() + omega.abs() * scale);
        let mut f = Vector::zeros();
        let mut t = 0.0;
        for (r0, w) in &self.samples {
            let r = Vector::new(c * r0.x - s * r0.y, s * r0.x + c * r0.y);
            let world = com + r;
            let vp = v + Vector::new(-omega * r.y, omega * r.x) - belt(&world);
            let n = vp.norm();
            if n > eps {
                let df = vp * (-mu * p * w / n);
                f += df;
                t += r.perp(&df);
            }
        }
        (f, t)
    }

    /// The velocities after one step of friction (see the module doc): `v`, `omega` changed by
    /// the kinetic force and torque over `dt`, with a slip that would reverse stopped instead.
    #[allow(clippy::too_many_arguments)]
    pub fn apply(
        &self,
        mu: f64,
        g: f64,
        mass: f64,
        inertia: f64,
        dt: f64,
        com: &Point,
        theta: f64,
        v: &Vector,
        omega: f64,
        belt: &dyn Fn(&Point) -> Vector,
    ) -> (Vector, f64) {
        let (f, t) = self.force_torque(mu, g, mass, com, theta, v, omega, belt);
        let vb = belt(com);
        let rel = v - vb;
        let mut v2 = v + f * (dt / mass);
        if (v2 - vb).dot(&rel) <= 0.0 {
            v2 = vb;
        }
        let mut w2 = omega + t * dt / inertia;
        if w2 * omega <= 0.0 {
            w2 = 0.0;
        }
        (v2, w2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;

    fn square() -> Polygon {
        Polygon::new(vec![
            pt(-1.0, -1.0),
            pt(1.0, -1.0),
            pt(1.0, 1.0),
            pt(-1.0, 1.0),
        ])
        .unwrap()
    }

    #[test]
    fn quadrature_weights_sum_to_area_and_centre_on_com() {
        let sq = square();
        let sf = SupportFriction::new(&sq, &pt(0.0, 0.0), 200);
        let a: f64 = sf.samples.iter().map(|(_, w)| w).sum();
        assert!((a - 4.0).abs() < 1e-12);
        let m: Vector = sf.samples.iter().map(|(r, w)| r * *w).sum();
        assert!(m.norm() < 1e-12);
        // ∫|r| dA over the square [-1,1]² is (4/3)(√2 + asinh 1) ≈ 3.0608 (closed form).
        let exact = 4.0 / 3.0 * (2f64.sqrt() + 1f64.asinh());
        assert!(
            (sf.radial_moment - exact).abs() < 0.02 * exact,
            "{}",
            sf.radial_moment
        );
    }

    #[test]
    fn sliding_friction_opposes_velocity_with_full_magnitude() {
        let sq = square();
        let sf = SupportFriction::new(&sq, &pt(0.0, 0.0), 200);
        let still = |_: &Point| Vector::zeros();
        let (f, t) = sf.force_torque(
            0.5,
            10.0,
            2.0,
            &pt(0.0, 0.0),
            0.3,
            &Vector::new(3.0, 0.0),
            0.0,
            &still,
        );
        assert!((f - Vector::new(-10.0, 0.0)).norm() < 1e-9, "{f}");
        assert!(t.abs() < 1e-9);
        // Pure rotation: no net force, torque = μ p ∫|r| dA.
        let (f, t) = sf.force_torque(
            0.5,
            10.0,
            2.0,
            &pt(0.0, 0.0),
            0.0,
            &Vector::zeros(),
            2.0,
            &still,
        );
        assert!(f.norm() < 1e-9);
        assert!((t + 0.5 * 5.0 * sf.radial_moment).abs() < 1e-9);
    }

    #[test]
    fn friction_stops_without_reversing_and_drags_toward_the_belt() {
        let sq = square();
        let sf = SupportFriction::new(&sq, &pt(0.0, 0.0), 50);
        let still = |_: &Point| Vector::zeros();
        // μ g dt = 0.05 > 0.01: a slow part stops in one step, exactly.
        let (v, w) = sf.apply(
            0.5,
            10.0,
            2.0,
            1.0,
            0.01,
            &pt(0.0, 0.0),
            0.0,
            &Vector::new(0.01, 0.0),
            0.0,
            &still,
        );
        assert_eq!((v, w), (Vector::zeros(), 0.0));
        // A fast one loses exactly μ g dt.
        let (v, _) = sf.apply(
            0.5,
            10.0,
            2.0,
            1.0,
            0.01,
            &pt(0.0, 0.0),
            0.0,
            &Vector::new(1.0, 0.0),
            0.0,
            &still,
        );
        assert!((v.x - 0.95).abs() < 1e-12);
        // On a belt moving at (1, 0), a part at rest is dragged toward the belt's speed.
        let belt = |_: &Point| Vector::new(1.0, 0.0);
        let (v, _) = sf.apply(
            0.5,
            10.0,
            2.0,
            1.0,
            0.01,
            &pt(0.0, 0.0),
            0.0,
            &Vector::zeros(),
            0.0,
            &belt,
        );
        assert!((v.x - 0.05).abs() < 1e-12 && v.y.abs() < 1e-12);
    }
}

//! Random inscription instances drawn as in the experiments of Jia & Erdmann 1994, §2.3.

use super::{Cone, HalfPlane};
use crate::geometry::{random, ConvexPolygon, Point, Pose, Vector};
use rand::Rng;
use std::f64::consts::TAU;

/// The seven data sources of Tables 1–3 (§2.3). Polygons are generated in the square
/// `[−1, 1]²` or the unit disc (the "bounding square (circle)" of the site regions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataSource {
    /// Convex hull of 10 uniform points in the square ("10 sq.").
    Square10,
    /// Convex hull of 10 uniform points in the disc ("10 cir.").
    Circle10,
    /// "100 sq."
    Square100,
    /// "100 cir."
    Circle100,
    /// "1000 sq."
    Square1000,
    /// "1000 cir."
    Circle1000,
    /// Circular march with a uniform number of vertices in 3..=15 ("cir. mar.";
    /// see [`random::circular_march`] for our reading of the paper).
    CircularMarch,
}

impl DataSource {
    /// All seven, in the tables' order.
    pub const ALL: [DataSource; 7] = [
        DataSource::Square10,
        DataSource::Circle10,
        DataSource::Square100,
        DataSource::Circle100,
        DataSource::Square1000,
        DataSource::Circle1000,
        DataSource::CircularMarch,
    ];

    /// The label used in the paper's tables.
    pub fn label(&self) -> &'static str {
        match self {
            DataSource::Square10 => "10 sq.",
            DataSource::Circle10 => "10 cir.",
            DataSource::Square100 => "100 sq.",
            DataSource::Circle100 => "100 cir.",
            DataSource::Square1000 => "1000 sq.",
            DataSource::Circle1000 => "1000 cir.",
            DataSource::CircularMarch => "cir. mar.",
        }
    }

    /// The paper's number of tests for this source (10,000 for the 10-point sources, else 1000).
    pub fn paper_tests(&self) -> usize {
        match self {
            DataSource::Square10 | DataSource::Circle10 => 10_000,
            _ => 1000,
        }
    }

    /// Whether sites are drawn between squares (otherwise between circles).
    pub fn square(&self) -> bool {
        matches!(
            self,
            DataSource::Square10 | DataSource::Square100 | DataSource::Square1000
        )
    }

    /// Draws a polygon.
    pub fn polygon<R: Rng + ?Sized>(&self, rng: &mut R) -> ConvexPolygon {
        match self {
            DataSource::Square10 => random::hull_of_points_in_square(rng, 10, 2.0),
            DataSource::Circle10 => random::hull_of_points_in_disc(rng, 10, 1.0),
            DataSource::Square100 => random::hull_of_points_in_square(rng, 100, 2.0),
            DataSource::Circle100 => random::hull_of_points_in_disc(rng, 100, 1.0),
            DataSource::Square1000 => random::hull_of_points_in_square(rng, 1000, 2.0),
            DataSource::Circle1000 => random::hull_of_points_in_disc(rng, 1000, 1.0),
            DataSource::CircularMarch => {
                let n = rng.random_range(3..=15);
                random::circular_march(rng, n, 1.0)
            }
        }
    }

    /// A cone site drawn uniformly between the bounding square `[−1, 1]²` (unit circle) and the
    /// one `ratio` times larger about the same centre (§2.3; the paper's ratio "1/2" is the
    /// inner-to-outer ratio, our `ratio = 2`).
    pub fn site<R: Rng + ?Sized>(&self, rng: &mut R, ratio: f64) -> Point {
        assert!(ratio > 1.0);
        loop {
            if self.square() {
                let p = Point::new(
                    rng.random_range(-ratio..ratio),
                    rng.random_range(-ratio..ratio),
                );
                if p.x.abs() > 1.0 || p.y.abs() > 1.0 {
                    return p;
                }
            } else {
                let p = random::point_in_disc(rng, ratio);
                if p.coords.norm() > 1.0 {
                    return p;
                }
            }
        }
    }
}

/// Three supporting half-planes drawn as §2.3 says: each line's outward normal is uniform on the
/// circle, so it passes through vertex `p_i` with probability `(π − φ_i)/2π` (`φ_i` the interior
/// angle); draws with all three lines at the same vertex (concurrent lines) are redrawn.
/// Decision: the paper's "not attached to the same vertex" is read as "not all three at one
/// vertex", the only case Theorem 1 excludes; two lines may share a vertex.
pub fn supporting_half_planes<R: Rng + ?Sized>(
    rng: &mut R,
    part: &ConvexPolygon,
) -> [HalfPlane; 3] {
    loop {
        let mut k = [0usize; 3];
        let mut h = [HalfPlane {
            normal: Vector::new(1.0, 0.0),
            offset: 0.0,
        }; 3];
        for j in 0..3 {
            let a: f64 = rng.random::<f64>() * TAU;
            let n = Vector::new(a.cos(), a.sin());
            let (p, n) = part.supporting_line(&n);
            k[j] = part.support_vertex(&n);
            h[j] = HalfPlane {
                normal: n,
                offset: p.coords.dot(&n),
            };
        }
        if !(k[0] == k[1] && k[1] == k[2]) {
            return h;
        }
    }
}

/// A random pose: θ uniform in `[0, 2π)`, translation uniform in `[−spread, spread]²`.
pub fn random_pose<R: Rng + ?Sized>(rng: &mut R, spread: f64) -> Pose {
    Pose::new(
        rng.random_range(-spread..=spread),
        rng.random_range(-spread..=spread),
        rng.random::<f64>() * TAU,
    )
}

/// The exact cone seen from `site` of `part` placed at `pose`, or `None` if the site is inside or
/// on the placed part.
pub fn cone_of(part: &ConvexPolygon, pose: &Pose, site: &Point) -> Option<Cone> {
    part.transformed(pose)
        .tangents_from(site)
        .map(|t| Cone::from_tangents(&t))
}

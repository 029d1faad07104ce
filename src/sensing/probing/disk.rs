//! The known disk D that contains the unknown polygon (Adler et al., §II.A).

use super::ProbingError;
use crate::geometry::{Point, Polygon};

/// A closed disk: the known region D with P ⊂ Int(D) (Adler et al., §II.A), also used for the
/// probe disks (p-disks) drawn in figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Centre.
    pub center: Point,
    /// Radius (> 0 for a known disk).
    pub radius: f64,
}

impl Disk {
    /// A disk with a finite centre and a positive finite radius.
    ///
    /// ```
    /// use tabletop::geometry::pt;
    /// use tabletop::sensing::probing::Disk;
    /// assert!(Disk::new(pt(0.0, 0.0), 2.0).is_ok());
    /// assert!(Disk::new(pt(0.0, 0.0), 0.0).is_err());
    /// ```
    pub fn new(center: Point, radius: f64) -> Result<Disk, ProbingError> {
        if !(center.x.is_finite() && center.y.is_finite() && radius.is_finite() && radius > 0.0) {
            return Err(ProbingError::BadDisk {
                x: center.x,
                y: center.y,
                radius,
            });
        }
        Ok(Disk { center, radius })
    }

    /// The smallest disk about the polygon's vertex centroid that holds it, grown by `margin`
    /// times its radius (the CLI default uses a margin of 0.5: D's radius is 1.5 times the
    /// polygon's circumradius about that centre).
    pub fn around(poly: &Polygon, margin: f64) -> Disk {
        let n = poly.len() as f64;
        let c = Point::from(
            poly.vertices()
                .iter()
                .fold(nalgebra::Vector2::zeros(), |s, v| s + v.coords)
                / n,
        );
        let r = poly
            .vertices()
            .iter()
            .map(|v| (v - c).norm())
            .fold(0.0, f64::max);
        Disk {
            center: c,
            radius: r * (1.0 + margin.max(0.0)),
        }
    }

    /// Whether the polygon lies strictly inside the disk.
    pub fn strictly_contains(&self, poly: &Polygon) -> bool {
        poly.vertices()
            .iter()
            .all(|v| (v - self.center).norm() < self.radius)
    }
}

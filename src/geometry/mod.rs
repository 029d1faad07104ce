//! Pure 2D geometry in f64: polygon types and their validation, poses, hulls, supporting lines and
//! tangents, distances, random polygon generators. No I/O, no Rapier types.

pub mod arrangement;
mod decompose;
mod distance;
mod hull;
pub mod inscribed_circle;
mod minimize;
mod polygon;
mod polygon_convex;
mod pose;
pub mod predicates;
pub mod random;

pub use decompose::{convex_decomposition, triangulate};
pub use distance::{point_segment_distance, point_segment_distance_accurate, project_on_segment};
pub use hull::convex_hull;
pub use minimize::golden_section_min;
pub use polygon::{Containment, Polygon, PolygonError, PolygonWarning};
pub use polygon_convex::{ConvexPolygon, Tangents};
pub use pose::Pose;

/// A point in the plane (world units).
pub type Point = nalgebra::Point2<f64>;
/// A vector in the plane (world units).
pub type Vector = nalgebra::Vector2<f64>;

/// Shorthand for [`Point::new`].
#[inline]
pub fn pt(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

/// 2D cross product `a × b` (the z component of the 3D cross product).
#[inline]
pub fn cross(a: &Vector, b: &Vector) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Wraps an angle into `[0, 2π)`.
pub fn wrap_angle(theta: f64) -> f64 {
    let t = theta.rem_euclid(std::f64::consts::TAU);
    // rem_euclid can return TAU itself for tiny negative inputs.
    if t >= std::f64::consts::TAU {
        0.0
    } else {
        t
    }
}

/// Signed difference `a − b` wrapped into `(−π, π]`.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = wrap_angle(a - b);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

//! The one place where our nalgebra types meet Rapier's glam types.

use crate::geometry::{Point, Pose, Vector};
use rapier2d_f64::prelude as rp;

#[inline]
pub(crate) fn vec_to_rapier(v: &Vector) -> rp::Vector {
    rp::Vector::new(v.x, v.y)
}

#[inline]
pub(crate) fn pt_to_rapier(p: &Point) -> rp::Vector {
    rp::Vector::new(p.x, p.y)
}

#[inline]
pub(crate) fn vec_from_rapier(v: rp::Vector) -> Vector {
    Vector::new(v.x, v.y)
}

#[inline]
pub(crate) fn pose_to_rapier(p: &Pose) -> rp::Pose {
    rp::Pose::new(rp::Vector::new(p.x, p.y), p.theta)
}

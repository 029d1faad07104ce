//! Value types shared by world and scenario files: angles with a `deg` suffix, points, poses.

use serde::{Deserialize, Deserializer};
use toml::Spanned;

/// An angle in radians, written as a number (radians) or a string with a `deg` suffix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angle(pub f64);

impl<'de> Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Num(f64),
            Int(i64),
            Str(String),
        }
        match Raw::deserialize(d).map_err(|_| {
            serde::de::Error::custom("expected an angle: radians, or a string like \"45deg\"")
        })? {
            Raw::Num(v) => Ok(Angle(v)),
            Raw::Int(v) => Ok(Angle(v as f64)),
            Raw::Str(s) => crate::units::parse_angle(&s)
                .map(Angle)
                .map_err(serde::de::Error::custom),
        }
    }
}

/// A pose written as `[x, y, theta]` (theta an angle: radians or "…deg").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseValue(pub crate::geometry::Pose);

impl<'de> Deserialize<'de> for PoseValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (x, y, t): (f64, f64, Angle) = Deserialize::deserialize(d).map_err(|_| {
            serde::de::Error::custom("expected a pose [x, y, theta] (theta in radians or \"…deg\")")
        })?;
        Ok(PoseValue(crate::geometry::Pose::new(x, y, t.0)))
    }
}

/// A number with its location, for validation errors.
pub type Num = Spanned<f64>;

/// A point `[x, y]` with its location.
pub type Pt = Spanned<[f64; 2]>;

/// Converts a spanned pair into a point.
pub fn point(p: &Pt) -> crate::geometry::Point {
    crate::geometry::Point::new(p.get_ref()[0], p.get_ref()[1])
}

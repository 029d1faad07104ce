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
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = PoseValue;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a pose [x, y, theta]")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<PoseValue, A::Error> {
                let x: Option<f64> = seq.next_element()?;
                let y: Option<f64> = seq.next_element()?;
                let t: Option<Angle> = seq.next_element()?;
                // serde's tuples would ignore a fourth element; a pose has exactly three.
                let extra = seq.next_element::<serde::de::IgnoredAny>()?;
                match (x, y, t, extra) {
                    (Some(x), Some(y), Some(t), None) => {
                        Ok(PoseValue(crate::geometry::Pose::new(x, y, t.0)))
                    }
                    _ => Err(serde::de::Error::custom("wrong length")),
                }
            }
        }
        d.deserialize_seq(V).map_err(|_| {
            serde::de::Error::custom("expected a pose [x, y, theta] (theta in radians or \"…deg\")")
        })
    }
}

/// Exactly two values `[a, b]`: serde's fixed-size arrays silently drop extra elements, so a
/// point written with three coordinates would be read as its first two.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair<T>(pub [T; 2]);

impl<T> std::ops::Deref for Pair<T> {
    type Target = [T; 2];
    fn deref(&self) -> &[T; 2] {
        &self.0
    }
}

impl<'de, T: Deserialize<'de> + Copy> Deserialize<'de> for Pair<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v: Vec<T> = Deserialize::deserialize(d)?;
        match v.as_slice() {
            [a, b] => Ok(Pair([*a, *b])),
            _ => Err(serde::de::Error::invalid_length(
                v.len(),
                &"an array of length 2",
            )),
        }
    }
}

/// A number with its location, for validation errors.
pub type Num = Spanned<f64>;

/// A point `[x, y]` with its location.
pub type Pt = Spanned<Pair<f64>>;

/// Converts a spanned pair into a point.
pub fn point(p: &Pt) -> crate::geometry::Point {
    crate::geometry::Point::new(p.get_ref()[0], p.get_ref()[1])
}

//! Cones and half-planes: the readings of a camera-like sensor and the constraints they impose
//! (Jia & Erdmann 1994, §2.1 and §2.2.3).

use super::InscriptionError;
use crate::geometry::{cross, Point, Tangents, Vector};

/// A cone view: the apex (the sensor's site) and the two outermost occluding rays
/// (Jia & Erdmann 1994, §2.1).
///
/// `left` is the counterclockwise-most ray as seen from the apex (the part lies to its right),
/// `right` the clockwise-most (the part lies to its left), the same convention as
/// [`Tangents`]. Directions need not be unit; [`Cone::new`] normalises them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// The apex.
    pub apex: Point,
    /// Unit direction of the left ray.
    pub left: Vector,
    /// Unit direction of the right ray.
    pub right: Vector,
}

/// A closed half-plane `{x : ⟨x, normal⟩ ≤ offset}` with unit outward `normal`. A part is
/// *embedded* in it when it lies inside and touches the bounding line (§2.2.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    /// Unit outward normal.
    pub normal: Vector,
    /// Offset: the bounding line is `⟨x, normal⟩ = offset`.
    pub offset: f64,
}

impl HalfPlane {
    /// The half-plane with outward `normal` (any nonzero length) whose line passes through `p`.
    /// Fails on a zero or non-finite normal (reported as half-plane `index`).
    pub fn through(p: Point, normal: Vector, index: usize) -> Result<HalfPlane, InscriptionError> {
        let len = normal.norm();
        if !(len.is_finite() && len > 0.0) {
            return Err(InscriptionError::BadHalfPlane { index });
        }
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(InscriptionError::NonFinite {
                what: format!("half-plane {index} point"),
            });
        }
        let n = normal / len;
        Ok(HalfPlane {
            normal: n,
            offset: p.coords.dot(&n),
        })
    }

    /// Signed distance of `p` beyond the bounding line (positive outside).
    pub fn excess(&self, p: &Point) -> f64 {
        p.coords.dot(&self.normal) - self.offset
    }

    /// The direction angle of the outward normal.
    pub fn normal_angle(&self) -> f64 {
        self.normal.y.atan2(self.normal.x)
    }
}

impl Cone {
    /// A validated cone: finite numbers, nonzero rays, `left` strictly counterclockwise of
    /// `right` by less than π. `index` names the cone in errors.
    ///
    /// ```
    /// use tabletop::geometry::{pt, Vector};
    /// use tabletop::sensing::inscription::Cone;
    /// let c = Cone::new(pt(0.0, 0.0), Vector::new(-1.0, 1.0), Vector::new(1.0, 1.0), 0).unwrap();
    /// assert!((c.opening() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    /// assert!(Cone::new(pt(0.0, 0.0), Vector::new(1.0, 1.0), Vector::new(-1.0, 1.0), 0).is_err());
    /// ```
    pub fn new(
        apex: Point,
        left: Vector,
        right: Vector,
        index: usize,
    ) -> Result<Cone, InscriptionError> {
        let finite = |v: &Vector| v.x.is_finite() && v.y.is_finite();
        if !(apex.x.is_finite() && apex.y.is_finite() && finite(&left) && finite(&right)) {
            return Err(InscriptionError::NonFinite {
                what: format!("cone {index}"),
            });
        }
        let (ln, rn) = (left.norm(), right.norm());
        if ln == 0.0 || rn == 0.0 {
            return Err(InscriptionError::BadCone {
                cone: index,
                reason: "a ray has zero direction".into(),
            });
        }
        let (l, r) = (left / ln, right / rn);
        let s = cross(&r, &l);
        if s <= 0.0 {
            return Err(InscriptionError::BadCone {
                cone: index,
                reason:
                    "the left ray must be counterclockwise of the right ray by an angle in (0, π)"
                        .into(),
            });
        }
        if s < 1e-12 {
            return Err(InscriptionError::BadCone {
                cone: index,
                reason: "the opening angle is too small to define a cone".into(),
            });
        }
        Ok(Cone {
            apex,
            left: l,
            right: r,
        })
    }

    /// The cone of a [`Tangents`] reading (already valid when it comes from
    /// [`crate::geometry::ConvexPolygon::tangents_from`]).
    pub fn from_tangents(t: &Tangents) -> Cone {
        Cone {
            apex: t.apex,
            left: t.left,
            right: t.right,
        }
    }

    /// The opening angle φ, in (0, π).
    pub fn opening(&self) -> f64 {
        cross(&self.right, &self.left).atan2(self.right.dot(&self.left))
    }

    /// The two half-planes whose intersection is the cone: `[left, right]` (§2.2.3: a part is
    /// inscribed in the cone iff it is embedded in both).
    pub fn half_planes(&self) -> [HalfPlane; 2] {
        // The part lies right of the left ray: ⟨x − o, (−l.y, l.x)⟩ ≤ 0.
        let nl = Vector::new(-self.left.y, self.left.x);
        // The part lies left of the right ray: ⟨x − o, (r.y, −r.x)⟩ ≤ 0.
        let nr = Vector::new(self.right.y, -self.right.x);
        [
            HalfPlane {
                normal: nl,
                offset: self.apex.coords.dot(&nl),
            },
            HalfPlane {
                normal: nr,
                offset: self.apex.coords.dot(&nr),
            },
        ]
    }

    /// The cones at the vertices of a convex polygon `q`, whose intersection is `q`
    /// (§2.2.4, polygon inscription): the cone at `q_i` is bounded by the rays along its two
    /// incident edges.
    pub fn at_vertices(q: &crate::geometry::ConvexPolygon) -> Vec<Cone> {
        let m = q.len();
        (0..m)
            .map(|i| {
                let a = q.vertex(i);
                let next = (q.vertex((i + 1) % m) - a).normalize();
                let prev = (q.vertex((i + m - 1) % m) - a).normalize();
                // Seen from q_i the polygon lies counterclockwise of the edge to q_{i+1}.
                Cone {
                    apex: a,
                    left: prev,
                    right: next,
                }
            })
            .collect()
    }
}

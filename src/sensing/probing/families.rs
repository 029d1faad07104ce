//! Random convex polygon families for the probing tests and experiments: the paper-style random
//! generators, polygons with exactly 1, 2 or 3 acute angles, and near-degenerate ones.

use crate::geometry::random::{circular_march, hull_of_points_in_disc, hull_of_points_in_square};
use crate::geometry::{ConvexPolygon, Point, Pose};
use rand::Rng;
use std::f64::consts::{PI, TAU};

/// A family of random convex polygons (all about unit size).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Hull of n points uniform in a disc.
    Disc,
    /// Hull of n points uniform in a square.
    Square,
    /// n points on a circle ("circular march").
    March,
    /// Exactly one acute angle: a circular sector of 60° (apex plus n − 1 arc points).
    Acute1,
    /// Exactly two acute angles: n points on a 150° arc (the chord's ends are acute).
    Acute2,
    /// Exactly three acute angles: an acute triangle whose edges bulge outwards through extra
    /// vertices.
    Acute3,
    /// Very short edges: points on a circle, some doubled 1e-4 rad apart.
    ShortEdges,
    /// Angles within 1e-3 rad of π: a polygon whose edges carry a midpoint pushed out so the
    /// angle there is π − 1e-3.
    NearFlat,
    /// Long thin triangles (aspect ratio 100 to 1000).
    Thin,
}

impl Family {
    /// Every family, in a fixed order.
    pub const ALL: [Family; 9] = [
        Family::Disc,
        Family::Square,
        Family::March,
        Family::Acute1,
        Family::Acute2,
        Family::Acute3,
        Family::ShortEdges,
        Family::NearFlat,
        Family::Thin,
    ];

    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            Family::Disc => "disc",
            Family::Square => "square",
            Family::March => "march",
            Family::Acute1 => "acute-1",
            Family::Acute2 => "acute-2",
            Family::Acute3 => "acute-3",
            Family::ShortEdges => "short-edges",
            Family::NearFlat => "near-flat",
            Family::Thin => "thin",
        }
    }

    /// A random member with about `n` vertices (exactly `n` where the family allows), at a
    /// random rotation and a random offset of up to 10 units.
    ///
    /// ```
    /// use rand::SeedableRng;
    /// use tabletop::sensing::probing::Family;
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    /// let p = Family::Acute3.sample(&mut rng, 9);
    /// assert_eq!(tabletop::sensing::probing::acute_angles(p.vertices()), 3);
    /// ```
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R, n: usize) -> ConvexPolygon {
        let n = n.max(3);
        let p = loop {
            if let Some(p) = self.raw(rng, n) {
                break p;
            }
        };
        let pose = Pose::new(
            rng.random_range(-10.0..10.0),
            rng.random_range(-10.0..10.0),
            rng.random::<f64>() * TAU,
        );
        p.transformed(&pose)
    }

    fn raw<R: Rng + ?Sized>(&self, rng: &mut R, n: usize) -> Option<ConvexPolygon> {
        let on_circle = |a: f64| Point::new(a.cos(), a.sin());
        let p = match self {
            Family::Disc => hull_of_points_in_disc(rng, n, 1.0),
            Family::Square => hull_of_points_in_square(rng, n, 2.0),
            Family::March => circular_march(rng, n, 1.0),
            Family::Acute1 => {
                let mut pts = vec![Point::origin()];
                let alpha = PI / 3.0;
                for i in 0..n - 1 {
                    pts.push(on_circle(alpha * i as f64 / (n - 2).max(1) as f64));
                }
                ConvexPolygon::new(pts).ok()?
            }
            Family::Acute2 => {
                let alpha = 150f64.to_radians();
                let pts = (0..n)
                    .map(|i| on_circle(alpha * i as f64 / (n - 1) as f64))
                    .collect();
                ConvexPolygon::new(pts).ok()?
            }
            Family::Acute3 => {
                // An acute triangle on the unit circle (every arc below π), then bulges.
                let a = [
                    0.0,
                    rng.random_range(0.75..0.95) * PI,
                    rng.random_range(1.1..1.25) * PI,
                ];
                let t: Vec<Point> = a.iter().map(|&x| on_circle(x)).collect();
                let mut pts = Vec::new();
                let extra = n.saturating_sub(3);
                for k in 0..3 {
                    let (p, q) = (t[k], t[(k + 1) % 3]);
                    pts.push(p);
                    let m = extra / 3 + usize::from(k < extra % 3);
                    let out = -crate::geometry::Vector::new(-(q - p).y, (q - p).x).normalize();
                    for j in 1..=m {
                        let s = j as f64 / (m + 1) as f64;
                        let h = 0.02 * (q - p).norm() * 4.0 * s * (1.0 - s);
                        pts.push(p + s * (q - p) + h * out);
                    }
                }
                ConvexPolygon::new(pts).ok()?
            }
            Family::ShortEdges => {
                let base = circular_march(rng, n.div_ceil(2).max(3), 1.0);
                let mut pts = Vec::new();
                for (i, v) in base.vertices().iter().enumerate() {
                    pts.push(*v);
                    if pts.len() < n && i % 2 == 0 {
                        pts.push(on_circle(v.y.atan2(v.x) + 1e-4));
                    }
                }
                ConvexPolygon::new(pts).ok()?
            }
            Family::NearFlat => {
                let base = circular_march(rng, n.div_ceil(2).max(3), 1.0);
                let vs = base.vertices();
                let mut pts = Vec::new();
                for i in 0..vs.len() {
                    let (p, q) = (vs[i], vs[(i + 1) % vs.len()]);
                    pts.push(p);
                    if pts.len() < n {
                        let e = q - p;
                        let out = crate::geometry::Vector::new(e.y, -e.x).normalize();
                        let h = 0.5 * e.norm() * (0.5e-3f64).tan() * rng.random_range(0.2..1.0);
                        pts.push(p + 0.5 * e + h * out);
                    }
                }
                ConvexPolygon::new(pts).ok()?
            }
            Family::Thin => {
                let h = 10f64.powf(rng.random_range(-3.0..-2.0));
                let x = rng.random_range(0.2..0.8);
                ConvexPolygon::new(vec![
                    Point::new(0.0, 0.0),
                    Point::new(1.0, 0.0),
                    Point::new(x, h),
                ])
                .ok()?
            }
        };
        Some(p)
    }
}

/// A random case for Algorithm 2: a set Γ and the member placed in the world.
#[derive(Clone, Debug)]
pub struct IdentifyCase {
    /// Γ, each member in its own frame.
    pub set: Vec<ConvexPolygon>,
    /// Index of the member that was placed.
    pub pick: usize,
    /// That member at its pose.
    pub placed: ConvexPolygon,
    /// A known disk around it.
    pub disk: super::Disk,
    /// Where on ∂D the first probe goes (radians).
    pub start: f64,
}

/// Draws an [`IdentifyCase`]: `m` members of 3 to 11 vertices, each from the family `family`
/// draws, one of them at a pose uniform in [−5, 5]² × [0, 2π), a disk around it with a
/// margin uniform in [0.2, 1) ([`super::Disk::around`]), and a start angle.
pub fn identify_case<R: Rng>(
    rng: &mut R,
    m: usize,
    mut family: impl FnMut(&mut R) -> Family,
) -> IdentifyCase {
    let set: Vec<ConvexPolygon> = (0..m)
        .map(|_| {
            let n = rng.random_range(3..12);
            family(rng).sample(rng, n)
        })
        .collect();
    let pick = rng.random_range(0..m);
    let pose = Pose::new(
        rng.random_range(-5.0..5.0),
        rng.random_range(-5.0..5.0),
        rng.random::<f64>() * TAU,
    );
    let placed = set[pick].transformed(&pose);
    let disk = super::Disk::around(&placed, rng.random_range(0.2..1.0));
    let start = rng.random::<f64>() * TAU;
    IdentifyCase {
        set,
        pick,
        placed,
        disk,
        start,
    }
}

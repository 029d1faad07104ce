//! What a sensor can observe: the exact polygons of the parts, in world coordinates.

use crate::geometry::{ConvexPolygon, Point, Polygon, Tangents};

/// A scene of parts that sensors can read. Implemented by the live Rapier world (`sim`) and by
/// [`StaticScene`] for tests and experiments.
pub trait Scene {
    /// Every part's polygon in world coordinates, in a fixed order.
    fn part_polygons(&self) -> Vec<Polygon>;
}

/// A plain list of world-frame polygons.
#[derive(Clone, Debug, Default)]
pub struct StaticScene {
    /// The parts, already placed in the world.
    pub parts: Vec<Polygon>,
}

impl Scene for StaticScene {
    fn part_polygons(&self) -> Vec<Polygon> {
        self.parts.clone()
    }
}

/// Why a sensor could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SensorError {
    /// The site lies inside or on the boundary of a part.
    #[error("site ({x}, {y}) is inside or on part {part}")]
    SiteInsidePart {
        /// Site x.
        x: f64,
        /// Site y.
        y: f64,
        /// Index of the part.
        part: usize,
    },
    /// The site is outside every part but inside the convex hull of what it would see (between
    /// parts, or in a pocket of a non-convex part), so no cone of extreme rays exists.
    #[error("site ({x}, {y}) lies within the convex hull of the parts: no cone")]
    SiteInsideHull {
        /// Site x.
        x: f64,
        /// Site y.
        y: f64,
    },
    /// No part is in the scene.
    #[error("the scene holds no part")]
    Empty,
}

/// A cone reading: the two outermost occluding rays of everything the site sees.
///
/// Computed from the convex hull of all parts (what a camera sees as the silhouette's extreme
/// rays). Fails if the site is inside or on any part.
pub fn read_cone(scene: &dyn Scene, site: &Point) -> Result<Tangents, SensorError> {
    let parts = scene.part_polygons();
    if parts.is_empty() {
        return Err(SensorError::Empty);
    }
    for (i, p) in parts.iter().enumerate() {
        if p.contains(site) {
            return Err(SensorError::SiteInsidePart {
                x: site.x,
                y: site.y,
                part: i,
            });
        }
    }
    let pts: Vec<Point> = parts.iter().flat_map(|p| p.vertices().to_vec()).collect();
    let hull = ConvexPolygon::hull_of(&pts).ok_or(SensorError::Empty)?;
    // A site outside every part can still be inside the hull of several parts (or of one
    // non-convex part); then there is no cone.
    hull.tangents_from(site).ok_or(SensorError::SiteInsideHull {
        x: site.x,
        y: site.y,
    })
}

/// A proximity-probe reading: the distance from `site` to the nearest part boundary, or −1 when
/// the site is inside a part (Adler et al., §I). Within a few units in the last place of the
/// distance itself ([`Polygon::boundary_distance`](crate::geometry::Polygon::boundary_distance)).
pub fn read_probe(scene: &dyn Scene, site: &Point) -> f64 {
    let parts = scene.part_polygons();
    let mut best = f64::INFINITY;
    for p in &parts {
        if p.containment(site) == crate::geometry::Containment::Inside {
            return -1.0;
        }
        best = best.min(p.boundary_distance(site));
    }
    best
}

/// A point-detector reading: whether any part covers `site` (boundary counts as covered).
pub fn read_detector(scene: &dyn Scene, site: &Point) -> bool {
    scene.part_polygons().iter().any(|p| p.contains(site))
}

/// A proximity probe over a scene, as Algorithm 1 of Adler et al. consumes it: every call reads
/// [`read_probe`] on the scene as it is now (for the live world, the exact distance to the
/// nearest part's collider polygon at its current pose, −1 inside a part).
///
/// ```
/// use tabletop::geometry::{pt, Polygon};
/// use tabletop::sensing::probing::ProbeOracle;
/// use tabletop::sensing::scene::{SceneProbe, StaticScene};
/// let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let scene = StaticScene { parts: vec![sq] };
/// let mut probe = SceneProbe::new(&scene);
/// assert_eq!(probe.probe(pt(1.0, 3.0)), 2.0);
/// assert_eq!(probe.probe(pt(0.5, 0.5)), -1.0);
/// ```
pub struct SceneProbe<'a> {
    scene: &'a dyn Scene,
}

impl<'a> SceneProbe<'a> {
    /// A probe that reads `scene`.
    pub fn new(scene: &'a dyn Scene) -> Self {
        SceneProbe { scene }
    }
}

impl crate::sensing::probing::ProbeOracle for SceneProbe<'_> {
    fn probe(&mut self, x: Point) -> f64 {
        read_probe(self.scene, &x)
    }
}

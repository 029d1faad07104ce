//! Arrangements of simple polygons: the planar subdivision they form, its bounded faces, and for
//! each face the set of polygons that contain it (Jia & Erdmann 1994, §3.1.2: the regions Ω and
//! the relation ω ⊑ P_i).
//!
//! The construction, in two steps:
//!
//! 1. *Split* (`split`): every pair of polygon edges whose bounding boxes meet is classified
//!    with exact orientation predicates — proper crossing, an endpoint on the other edge
//!    (touching vertices, T-junctions, shared and collinear overlapping edges), or disjoint.
//!    Proper crossings get a floating-point intersection point; endpoints keep their exact input
//!    coordinates. Points within the snapping tolerance `tol` are merged (an input vertex's
//!    coordinates win), and each edge is routed through every merged vertex within `tol` of it.
//!    Consecutive vertices along each edge become graph edges; an edge shared by several polygons
//!    is stored once with all of them.
//! 2. *Trace* (`faces`): half-edges sorted around each vertex by exact angular comparisons,
//!    face cycles, the outer boundary of each connected component (found combinatorially at the
//!    component's leftmost vertex), containing sets by toggling across edges from a seed found
//!    by exact point-in-polygon tests, and the attachment of each component as a hole of the
//!    smallest face around it.
//!
//! `tol` is `1e-10` times the scene's extent (or `1e-13` times its largest coordinate if that is
//! larger): faces thinner than that are not resolved. Invariants are checked on every build and
//! reported as [`ArrangementError::Degenerate`] if snapping ever broke them: Euler's formula
//! V − E + F = 1 + C (F counting the unbounded face), outer cycles clockwise and bounded ones
//! counterclockwise, containing sets consistent across every edge, and each component's
//! surroundings equal to the containing set of the face that holds it.

mod bitset;
mod faces;
mod split;

pub use bitset::PolySet;

use super::{Point, Polygon};

/// Why an arrangement could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ArrangementError {
    /// Snapping near-coincident features broke an invariant of the subdivision (features far
    /// below the snapping tolerance, or coordinates so large that rounding dominates).
    #[error("degenerate arrangement: {0}")]
    Degenerate(String),
}

/// A bounded face of the subdivision.
#[derive(Clone, Debug)]
pub struct Face {
    /// The outer boundary, counterclockwise, as vertex indices.
    pub outer: Vec<u32>,
    /// Boundaries of the components inside the face (clockwise), as vertex indices.
    pub holes: Vec<Vec<u32>>,
    /// The polygons that contain the face.
    pub containing: PolySet,
    /// The face's area (outer area minus the holes').
    pub area: f64,
}

/// The planar subdivision of a set of simple polygons.
///
/// ```
/// use tabletop::geometry::{arrangement::Arrangement, pt, Polygon};
/// let a = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)]).unwrap();
/// let b = Polygon::new(vec![pt(1.0, 1.0), pt(3.0, 1.0), pt(3.0, 3.0), pt(1.0, 3.0)]).unwrap();
/// let arr = Arrangement::new(&[a, b]).unwrap();
/// // a only, b only, and their intersection.
/// assert_eq!(arr.regions().count(), 3);
/// assert!(arr.euler_holds());
/// ```
#[derive(Clone, Debug)]
pub struct Arrangement {
    vertices: Vec<Point>,
    edge_count: usize,
    faces: Vec<Face>,
    components: usize,
    cycles: usize,
    polygons: usize,
    tol: f64,
}

impl Arrangement {
    /// Builds the subdivision of `polys` (any simple polygons, overlapping arbitrarily).
    pub fn new(polys: &[Polygon]) -> Result<Arrangement, ArrangementError> {
        let tol = snapping_tolerance(polys);
        let g = split::build_graph(polys, tol);
        let t = faces::trace(&g, polys)?;
        Ok(Arrangement {
            edge_count: g.edges.len(),
            vertices: g.vertices,
            faces: t.faces,
            components: t.components,
            cycles: t.cycles,
            polygons: polys.len(),
            tol,
        })
    }

    /// The vertices of the subdivision.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// Number of edges of the subdivision.
    pub fn edge_count(&self) -> usize {
        self.edge_count
    }

    /// Every bounded face, holes (faces contained in no polygon) included, largest first.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// The regions Ω of §3.1.2: bounded faces contained in at least one polygon, with their
    /// indices into [`Arrangement::faces`].
    pub fn regions(&self) -> impl Iterator<Item = (usize, &Face)> + '_ {
        self.faces
            .iter()
            .enumerate()
            .filter(|(_, f)| !f.containing.is_empty())
    }

    /// Number of connected components of the union of the polygons' boundaries.
    pub fn component_count(&self) -> usize {
        self.components
    }

    /// Number of polygons the arrangement was built from.
    pub fn polygon_count(&self) -> usize {
        self.polygons
    }

    /// The snapping tolerance used (world units).
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// The coordinates of a ring of vertex indices.
    pub fn ring_points(&self, ring: &[u32]) -> Vec<Point> {
        ring.iter().map(|&i| self.vertices[i as usize]).collect()
    }

    /// Euler's formula for a plane graph with C components: V − E + F = 1 + C, where F counts the
    /// bounded faces and the unbounded one.
    pub fn euler_holds(&self) -> bool {
        let f = self.faces.len() as i64 + 1;
        self.vertices.len() as i64 - self.edge_count as i64 + f == 1 + self.components as i64
            && self.cycles == self.faces.len() + self.components
    }
}

fn snapping_tolerance(polys: &[Polygon]) -> f64 {
    let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in polys {
        let (a, b) = p.aabb();
        lo = Point::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Point::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    if polys.is_empty() {
        return 0.0;
    }
    let extent = (hi.x - lo.x).max(hi.y - lo.y);
    let big = lo.x.abs().max(lo.y.abs()).max(hi.x.abs()).max(hi.y.abs());
    (1e-10 * extent).max(1e-13 * big)
}

#[cfg(test)]
mod tests;

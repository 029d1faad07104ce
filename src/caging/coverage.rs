//! The coverage diameter of a polygon and the boundary coverage that attains it
//! (Vongmasa & Sudsang, Definition 3, Lemma 2, §IV–V).

use super::search_implicit::search_implicit;
use super::{CagingError, Formulation, State};
use crate::geometry::{Point, Polygon};

/// Vertex count above which [`coverage_diameter`] refuses a polygon: the implicit search keeps one
/// byte for each of the `2n²` edge states (200 MB at this limit).
pub const MAX_VERTICES: usize = 10_000;

/// One waypoint of a boundary coverage: a state of G and its closest pair `⌊X⌋_in`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoverageStep {
    /// The state.
    pub state: State,
    /// The paper's point `a` (moves clockwise relative to `b`).
    pub a: Point,
    /// The paper's point `b`.
    pub b: Point,
    /// `‖a − b‖`, the state's minimum inner distance.
    pub distance: f64,
}

/// A polygon's coverage diameter with the boundary coverage that attains it (Lemma 2).
///
/// The coverage is a paired motion of two boundary points: both start at one vertex (`path[0]`,
/// an initial state, has `a = b`), `a` moves clockwise and `b` counterclockwise relative to each
/// other, and they meet again at a vertex (`path.last()`, a final state). Between consecutive
/// waypoints both points move linearly along one edge each (the two states share a closed square
/// `E_i × E_j` or one contains the other), so by Lemma 4 the largest distance over the whole
/// motion is the largest waypoint distance: [`Coverage::phi_cov`], attained at
/// [`Coverage::witness`]. [`Coverage::pair_at`] replays it.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// `φ_cov`, the coverage diameter (world units).
    pub phi_cov: f64,
    /// The pair of boundary points at distance `phi_cov` where the coverage is tightest.
    pub witness: [Point; 2],
    /// The state whose closest pair is the witness.
    pub witness_state: State,
    /// The boundary coverage, as the states of a path in G from an initial to a final node.
    pub path: Vec<CoverageStep>,
    /// Which graph was searched.
    pub formulation: Formulation,
    /// Nodes the search settled before it reached a final node.
    pub settled: usize,
}

impl Coverage {
    /// Builds the result from a path of states (initial to final).
    pub(crate) fn from_states(
        poly: &Polygon,
        states: &[State],
        formulation: Formulation,
        settled: usize,
    ) -> Coverage {
        let path: Vec<CoverageStep> = states
            .iter()
            .map(|&state| {
                let (a, b) = state.min_pair(poly);
                CoverageStep {
                    state,
                    a,
                    b,
                    distance: (a - b).norm(),
                }
            })
            .collect();
        let w = path
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.distance.total_cmp(&y.1.distance).then(y.0.cmp(&x.0)))
            .map(|(_, s)| *s)
            .expect("a coverage path has at least two states");
        Coverage {
            phi_cov: w.distance,
            witness: [w.a, w.b],
            witness_state: w.state,
            path,
            formulation,
            settled,
        }
    }

    /// The pair `(a, b)` at parameter `t ∈ [0, 1]` of the coverage, moving linearly between
    /// consecutive waypoints (each waypoint takes an equal share of `t`). `t` is clamped.
    pub fn pair_at(&self, t: f64) -> (Point, Point) {
        let segs = (self.path.len() - 1) as f64;
        let x = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        } * segs;
        let k = (x.floor() as usize).min(self.path.len() - 2);
        let f = x - k as f64;
        let (p, q) = (&self.path[k], &self.path[k + 1]);
        (p.a + (q.a - p.a) * f, p.b + (q.b - p.b) * f)
    }
}

/// The coverage diameter `φ_cov` of a simple polygon: the largest gap between two points that the
/// polygon cannot pass through (Vongmasa & Sudsang, Definition 3), with its witness pair and the
/// boundary coverage that attains it.
///
/// The search is Fig. 7's minimax Dijkstra over the graph G of §IV-D with the opposite-side edges
/// of [`Formulation::Complete`] (the paper's graph misses them; see there), run on an implicit
/// graph: the `2n²` states `V_iE_j`, `E_iV_j` are numbered, their neighbours and minimum inner
/// distances computed on the fly, and the `n² − n` states `V_iV_j` skipped, which changes no value
/// (the four edge states around a vertex state form a cycle of edges whose distances are at most
/// its own). O(n² log n) time in the worst case, 2n² bytes of memory.
///
/// "Inner distance" is the straight-line distance `‖a − b‖` (Definition 2), also for non-convex
/// polygons: the gap between two robots is a straight segment whether or not it crosses a pocket.
///
/// Fails only with [`CagingError::TooManyVertices`] beyond [`MAX_VERTICES`].
///
/// ```
/// use tabletop::caging::coverage_diameter;
/// use tabletop::geometry::{pt, Polygon};
/// // A 4 × 1 rectangle slides through any gap wider than its short side.
/// let rect = Polygon::new(vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(4.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let cov = coverage_diameter(&rect).unwrap();
/// assert!((cov.phi_cov - 1.0).abs() < 1e-12);
/// let [a, b] = cov.witness;
/// assert!(((a - b).norm() - cov.phi_cov).abs() < 1e-12);
/// ```
pub fn coverage_diameter(poly: &Polygon) -> Result<Coverage, CagingError> {
    coverage_diameter_with(poly, Formulation::Complete)
}

/// As [`coverage_diameter`], searching the given formulation of G (implicitly).
/// [`Formulation::Paper`] reproduces the paper's graph, flaw included.
pub fn coverage_diameter_with(
    poly: &Polygon,
    formulation: Formulation,
) -> Result<Coverage, CagingError> {
    let n = poly.len();
    if n > MAX_VERTICES {
        return Err(CagingError::TooManyVertices {
            n,
            max: MAX_VERTICES,
        });
    }
    let (states, settled) = search_implicit(poly, formulation);
    Ok(Coverage::from_states(poly, &states, formulation, settled))
}

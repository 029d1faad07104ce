//! The states of a polygon's pair space C² and their minimum inner distances
//! (Vongmasa & Sudsang, §IV-A).

use crate::geometry::{project_on_segment, Point, Polygon};
use serde::Serialize;

/// A state of C² for a polygon with vertices `V_0 … V_{n−1}` (counterclockwise) and edges
/// `E_i = V_i V_{i+1}` (Vongmasa & Sudsang, §IV-A). The first point of a pair is the paper's `a`,
/// the second `b`; in a boundary coverage `b` lies counterclockwise ahead of `a`.
///
/// The fourth kind of state, `E_iE_j = E_i × E_j`, is not a node of the graph G (§IV-D removes it)
/// and has no variant here: it appears only as the square whose sides the edges of G cross.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(tag = "kind", content = "ij")]
pub enum State {
    /// `V_iV_j = {(V_i, V_j)}`.
    VV(usize, usize),
    /// `V_iE_j = {V_i} × E_j`: `a` at vertex `i`, `b` on edge `j`.
    VE(usize, usize),
    /// `E_iV_j = E_i × {V_j}`: `a` on edge `i`, `b` at vertex `j`.
    EV(usize, usize),
}

impl State {
    /// The paper's notation, e.g. `V3E7`.
    pub fn label(&self) -> String {
        match *self {
            State::VV(i, j) => format!("V{i}V{j}"),
            State::VE(i, j) => format!("V{i}E{j}"),
            State::EV(i, j) => format!("E{i}V{j}"),
        }
    }

    /// `⌊X⌋_in`, the pair of the state with the smallest inner distance (§IV-A): for `V_iE_j` it is
    /// `(V_i, P_{i,j})` with `P_{i,j}` the projection of `V_i` on `E_j`; for `E_iV_j` it is
    /// `(P_{j,i}, V_j)`. (The paper prints `(P_{j,i}, V_i)`, a typo: the state fixes `b = V_j`.)
    pub fn min_pair(&self, poly: &Polygon) -> (Point, Point) {
        let n = poly.len();
        let v = |k: usize| poly.vertex(k % n);
        match *self {
            State::VV(i, j) => (v(i), v(j)),
            State::VE(i, j) => (v(i), project_on_segment(&v(i), &v(j), &v(j + 1))),
            State::EV(i, j) => (project_on_segment(&v(j), &v(i), &v(i + 1)), v(j)),
        }
    }

    /// `‖⌊X⌋‖_in`, the state's minimum inner distance: the Euclidean distance `‖a − b‖` of
    /// [`State::min_pair`] (Definition 2: the paper's "inner distance" of a pair is the straight-line
    /// distance between its two points, not a geodesic inside the polygon).
    pub fn min_inner_distance(&self, poly: &Polygon) -> f64 {
        let (a, b) = self.min_pair(poly);
        (a - b).norm()
    }
}

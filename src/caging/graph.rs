//! The state graph G of a polygon (Vongmasa & Sudsang, §IV-D), built explicitly with petgraph.

use super::State;
use crate::geometry::Polygon;
use petgraph::graph::{NodeIndex, UnGraph};
use serde::Serialize;

/// Which edges G has.
///
/// The paper (§IV-D) removes every state `E_iE_j` and keeps, of the transitions through the square
/// `E_i × E_j`, only those between two sides that meet at a corner, arguing that any other
/// transition "can be handled by similar arguments". That is wrong for the two pairs of
/// *opposite* sides (`V_iE_j ↔ V_{i+1}E_j`, `E_iV_j ↔ E_iV_{j+1}`): a motion that slides `a` along
/// `E_i` while `b` stays inside `E_j` cannot be replaced by one through a corner-adjacent side
/// without raising the maximum distance. The trapezoid `(0,0) (10,0) (15,1) (−5,1)` shows it: its
/// coverage diameter is its minimum width 1, but the paper's graph gives `√26` (the distance from
/// the top corners to the bottom edge). [`Formulation::Complete`] adds the opposite-side edges
/// (`2n² − 2n` of them) and is what [`super::coverage_diameter`] searches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// The paper's graph: `3n² − n` nodes, `8n² − 8n` edges.
    Paper,
    /// The paper's graph plus the opposite-side transitions of every square `E_i × E_j`, `i ≠ j`:
    /// `3n² − n` nodes, `10n² − 10n` edges. Its minimax value is the coverage diameter.
    Complete,
}

/// Whether a node of G starts or ends a boundary coverage (§IV-D).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// `V_iE_i` or `E_{i−1}V_i`: `a` and `b` split at `V_i`, `b` going counterclockwise.
    Initial,
    /// `V_iE_{i−1}` or `E_iV_i`: `a` and `b` meet again at `V_i`.
    Final,
    /// Neither.
    Internal,
}

/// The role of a state in G, for a polygon of `n` vertices.
pub fn role(state: State, n: usize) -> Role {
    match state {
        State::VE(i, j) if j == i => Role::Initial,
        State::EV(i, j) if (i + 1) % n == j => Role::Initial,
        State::VE(i, j) if (j + 1) % n == i => Role::Final,
        State::EV(i, j) if i == j => Role::Final,
        _ => Role::Internal,
    }
}

/// G as a petgraph graph: node weights are states, edges undirected (the search of Fig. 7 only
/// leaves initial nodes and only stops at final ones, so the paper's edge directions add nothing).
#[derive(Clone, Debug)]
pub struct StateGraph {
    /// The graph.
    pub graph: UnGraph<State, ()>,
    /// Which edges it has.
    pub formulation: Formulation,
    /// Vertices of the polygon.
    pub n: usize,
}

impl StateGraph {
    /// Builds G for `poly` (§IV-D). Nodes: `V_iV_j` (`i ≠ j`), `V_iE_j`, `E_iV_j`, in that order,
    /// `3n² − n` in all. Edges, derived from the cell structure of the torus `C × C` cut along its
    /// diagonal: each vertex state to the two edge states it ends, and each pair of sides of a
    /// square `E_i × E_j` that meet at a corner off the diagonal (`8n² − 8n` in all), plus, for
    /// [`Formulation::Complete`], the opposite sides of every square off the diagonal.
    ///
    /// Memory grows as n²: this is the reference formulation for tests and small parts;
    /// [`super::coverage_diameter`] searches the same graph implicitly.
    pub fn new(poly: &Polygon, formulation: Formulation) -> StateGraph {
        let n = poly.len();
        let mut graph = UnGraph::with_capacity(3 * n * n - n, 10 * n * n);
        let mut vv = vec![NodeIndex::end(); n * n];
        let mut ve = vec![NodeIndex::end(); n * n];
        let mut ev = vec![NodeIndex::end(); n * n];
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    vv[i * n + j] = graph.add_node(State::VV(i, j));
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                ve[i * n + j] = graph.add_node(State::VE(i, j));
            }
        }
        for i in 0..n {
            for j in 0..n {
                ev[i * n + j] = graph.add_node(State::EV(i, j));
            }
        }
        let m = |k: usize| k % n;
        // Vertex states to the edge states they end (the diagonal V_iV_i is cut away).
        for i in 0..n {
            for j in 0..n {
                for (p, q) in [(i, j), (i, m(j + 1))] {
                    if p != q {
                        graph.add_edge(ve[i * n + j], vv[p * n + q], ());
                    }
                }
                for (p, q) in [(i, j), (m(i + 1), j)] {
                    if p != q {
                        graph.add_edge(ev[i * n + j], vv[p * n + q], ());
                    }
                }
            }
        }
        // Sides of the square E_i × E_j: left V_iE_j, right V_{i+1}E_j, bottom E_iV_j, top E_iV_{j+1}.
        for i in 0..n {
            for j in 0..n {
                let (i1, j1) = (m(i + 1), m(j + 1));
                let (l, r) = (ve[i * n + j], ve[i1 * n + j]);
                let (b, t) = (ev[i * n + j], ev[i * n + j1]);
                for (x, y, corner) in [
                    (l, b, (i, j)),
                    (l, t, (i, j1)),
                    (r, b, (i1, j)),
                    (r, t, (i1, j1)),
                ] {
                    if corner.0 != corner.1 {
                        graph.add_edge(x, y, ());
                    }
                }
                if formulation == Formulation::Complete && i != j {
                    graph.add_edge(l, r, ());
                    graph.add_edge(b, t, ());
                }
            }
        }
        StateGraph {
            graph,
            formulation,
            n,
        }
    }

    /// The role of a node.
    pub fn role(&self, node: NodeIndex) -> Role {
        role(self.graph[node], self.n)
    }
}

/// Node count of G, `3n² − n` (§IV-D).
pub fn node_count(n: usize) -> usize {
    3 * n * n - n
}

/// Edge count of G: `8n² − 8n` for the paper's graph (§IV-D), `10n² − 10n` for the complete one.
pub fn edge_count(n: usize, formulation: Formulation) -> usize {
    match formulation {
        Formulation::Paper => 8 * n * n - 8 * n,
        Formulation::Complete => 10 * n * n - 10 * n,
    }
}

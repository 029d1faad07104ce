//! Fig. 7's minimax search on the explicit petgraph graph G: the reference formulation.

use super::coverage::Coverage;
use super::graph::{Role, StateGraph};
use super::{CagingError, Formulation};
use crate::geometry::Polygon;
use petgraph::graph::NodeIndex;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Vertex count above which [`coverage_diameter_reference`] refuses a polygon (its graph holds
/// about 13n² nodes and edges).
pub const MAX_REFERENCE_VERTICES: usize = 400;

/// The coverage diameter by the paper's own method: build G explicitly ([`StateGraph::new`]) and
/// run the pseudocode of Fig. 7 line by line (Vongmasa & Sudsang, §V). The heap's
/// "replace (e, t) by (m, t)" (line 14) is done by pushing `(m, t)` and skipping stale couples.
///
/// For tests and small polygons (at most [`MAX_REFERENCE_VERTICES`] vertices); use
/// [`super::coverage_diameter`] otherwise.
///
/// ```
/// use tabletop::caging::{coverage_diameter_reference, Formulation};
/// use tabletop::geometry::{pt, Polygon};
/// let tri = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(0.0, 2.0)]).unwrap();
/// let cov = coverage_diameter_reference(&tri, Formulation::Complete).unwrap();
/// assert!((cov.phi_cov - 2f64.sqrt()).abs() < 1e-12); // the altitude onto the hypotenuse
/// ```
pub fn coverage_diameter_reference(
    poly: &Polygon,
    formulation: Formulation,
) -> Result<Coverage, CagingError> {
    let n = poly.len();
    if n > MAX_REFERENCE_VERTICES {
        return Err(CagingError::TooManyVertices {
            n,
            max: MAX_REFERENCE_VERTICES,
        });
    }
    let g = StateGraph::new(poly, formulation);
    let cost: Vec<f64> = g
        .graph
        .node_weights()
        .map(|s| s.min_inner_distance(poly))
        .collect();
    let count = g.graph.node_count();
    let mut visited = vec![false; count];
    let mut best = vec![f64::INFINITY; count];
    let mut parent: Vec<Option<NodeIndex>> = vec![None; count];
    let mut heap: BinaryHeap<Reverse<(u64, NodeIndex)>> = BinaryHeap::new();
    // (3) For each initial node s, add (0, s) to H.
    for s in g.graph.node_indices() {
        if g.role(s) == Role::Initial {
            best[s.index()] = 0.0;
            heap.push(Reverse((0f64.to_bits(), s)));
        }
    }
    let mut settled = 0;
    // (4)–(6) Retrieve and remove the minimum couple (d, s) from H.
    while let Some(Reverse((d, s))) = heap.pop() {
        let d = f64::from_bits(d);
        if visited[s.index()] || d > best[s.index()] {
            continue;
        }
        // (7) Add s to Visited.
        visited[s.index()] = true;
        settled += 1;
        // (8) If s is a final node, report φ_cov = d.
        if g.role(s) == Role::Final {
            let mut states = vec![g.graph[s]];
            let mut x = s;
            while let Some(p) = parent[x.index()] {
                states.push(g.graph[p]);
                x = p;
            }
            states.reverse();
            return Ok(Coverage::from_states(poly, &states, formulation, settled));
        }
        // (9)–(17) Relax every unvisited t with an edge s → t.
        for t in g.graph.neighbors(s) {
            if visited[t.index()] {
                continue;
            }
            let m = d.max(cost[t.index()]);
            if m < best[t.index()] {
                best[t.index()] = m;
                parent[t.index()] = Some(s);
                heap.push(Reverse((m.to_bits(), t)));
            }
        }
    }
    unreachable!("the state graph of a polygon connects initial to final nodes")
}

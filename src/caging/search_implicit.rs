//! Fig. 7's minimax search on an implicit state graph (no graph in memory).

use super::{Formulation, State};
use crate::geometry::{project_on_segment, Point, Polygon};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Parent code of a node the search started from.
const SOURCE: u8 = 7;
/// Direction from a node back to the neighbour that reached it through direction `d`.
const REVERSE: [u8; 6] = [0, 3, 5, 1, 4, 2];

/// The edge states of G numbered `V_iE_j ↦ i·n + j`, `E_iV_j ↦ n² + i·n + j`, with the six
/// neighbours of each computed from the square `E_i × E_j` it bounds (see [`super::StateGraph`]):
///
/// | dir | from `V_iE_j` | from `E_iV_j` | through |
/// | --- | --- | --- | --- |
/// | 0 | `E_iV_j` | `V_iE_j` | corner `V_iV_j` |
/// | 1 | `E_iV_{j+1}` | `V_{i+1}E_j` | corner `V_iV_{j+1}` / `V_{i+1}V_j` |
/// | 2 | `V_{i+1}E_j` | `E_iV_{j+1}` | opposite side ([`Formulation::Complete`]) |
/// | 3 | `E_{i−1}V_j` | `V_iE_{j−1}` | corner `V_iV_j` |
/// | 4 | `E_{i−1}V_{j+1}` | `V_{i+1}E_{j−1}` | corner `V_iV_{j+1}` / `V_{i+1}V_j` |
/// | 5 | `V_{i−1}E_j` | `E_iV_{j−1}` | opposite side ([`Formulation::Complete`]) |
///
/// An edge through a corner on the diagonal, or across a square `E_i × E_i`, does not exist.
struct Implicit<'a> {
    v: &'a [Point],
    n: usize,
    nn: usize,
    complete: bool,
}

impl Implicit<'_> {
    #[inline]
    fn state(&self, id: usize) -> State {
        if id < self.nn {
            State::VE(id / self.n, id % self.n)
        } else {
            let k = id - self.nn;
            State::EV(k / self.n, k % self.n)
        }
    }

    #[inline]
    fn next(&self, k: usize) -> usize {
        if k + 1 == self.n {
            0
        } else {
            k + 1
        }
    }

    #[inline]
    fn prev(&self, k: usize) -> usize {
        if k == 0 {
            self.n - 1
        } else {
            k - 1
        }
    }

    /// Squared minimum inner distance of a node.
    #[inline]
    fn cost2(&self, id: usize) -> f64 {
        let (p, e) = if id < self.nn {
            (id / self.n, id % self.n)
        } else {
            let k = id - self.nn;
            (k % self.n, k / self.n)
        };
        let q = project_on_segment(&self.v[p], &self.v[e], &self.v[self.next(e)]);
        (self.v[p] - q).norm_squared()
    }

    #[inline]
    fn is_initial(&self, id: usize) -> bool {
        let (i, j) = self.ij(id);
        if id < self.nn {
            i == j
        } else {
            self.next(i) == j
        }
    }

    #[inline]
    fn is_final(&self, id: usize) -> bool {
        let (i, j) = self.ij(id);
        if id < self.nn {
            self.next(j) == i
        } else {
            i == j
        }
    }

    #[inline]
    fn ij(&self, id: usize) -> (usize, usize) {
        let k = if id < self.nn { id } else { id - self.nn };
        (k / self.n, k % self.n)
    }

    #[inline]
    fn ve(&self, i: usize, j: usize) -> usize {
        i * self.n + j
    }

    #[inline]
    fn ev(&self, i: usize, j: usize) -> usize {
        self.nn + i * self.n + j
    }

    /// The neighbour of `id` in direction `dir` (table above), if that edge exists.
    #[inline]
    fn neighbour(&self, id: usize, dir: u8) -> Option<usize> {
        let (i, j) = self.ij(id);
        let (i1, j1, i0, j0) = (self.next(i), self.next(j), self.prev(i), self.prev(j));
        if id < self.nn {
            match dir {
                0 if i != j => Some(self.ev(i, j)),
                1 if i != j1 => Some(self.ev(i, j1)),
                2 if self.complete && i != j => Some(self.ve(i1, j)),
                3 if i != j => Some(self.ev(i0, j)),
                4 if i != j1 => Some(self.ev(i0, j1)),
                5 if self.complete && i0 != j => Some(self.ve(i0, j)),
                _ => None,
            }
        } else {
            match dir {
                0 if i != j => Some(self.ve(i, j)),
                1 if i1 != j => Some(self.ve(i1, j)),
                2 if self.complete && i != j => Some(self.ev(i, j1)),
                3 if i != j => Some(self.ve(i, j0)),
                4 if i1 != j => Some(self.ve(i1, j0)),
                5 if self.complete && i != j0 => Some(self.ev(i, j0)),
                _ => None,
            }
        }
    }
}

/// Fig. 7 over the implicit graph. Returns the path of states (initial to final) and the number
/// of settled nodes.
///
/// With node weights, a node's first tentative value `max(d, ‖⌊t⌋‖)` is already its final one (`d`
/// never decreases as nodes are settled), so each node is discovered once and keeps a one-byte
/// code of the direction it was reached from: the heap of Fig. 7 needs no decrease-key, and
/// neighbours no farther apart than the current level go on a stack instead of the heap. Distances
/// are compared squared.
pub(crate) fn search_implicit(poly: &Polygon, formulation: Formulation) -> (Vec<State>, usize) {
    let n = poly.len();
    let g = Implicit {
        v: poly.vertices(),
        n,
        nn: n * n,
        complete: formulation == Formulation::Complete,
    };
    let total = 2 * n * n;
    let mut parent = vec![0u8; total];
    let mut stack: Vec<usize> = Vec::new();
    let mut heap: BinaryHeap<Reverse<(u64, usize)>> = BinaryHeap::new();
    for (id, code) in parent.iter_mut().enumerate() {
        if g.is_initial(id) {
            *code = SOURCE;
            stack.push(id);
        }
    }
    let mut level = 0.0f64;
    let mut settled = 0usize;
    let end = 'search: loop {
        let x = match stack.pop() {
            Some(x) => x,
            None => match heap.pop() {
                Some(Reverse((k, x))) => {
                    level = level.max(f64::from_bits(k));
                    x
                }
                // G is connected (every polygon has a coverage), so a final node is always found.
                None => unreachable!("the state graph of a polygon connects initial to final"),
            },
        };
        settled += 1;
        for dir in 0..6u8 {
            if let Some(y) = g.neighbour(x, dir) {
                if parent[y] != 0 {
                    continue;
                }
                parent[y] = dir + 1;
                if g.is_final(y) {
                    break 'search y;
                }
                let c = g.cost2(y);
                if c <= level {
                    stack.push(y);
                } else {
                    heap.push(Reverse((c.to_bits(), y)));
                }
            }
        }
    };
    let mut ids = vec![end];
    let mut x = end;
    while parent[x] != SOURCE {
        let d = parent[x] - 1;
        x = g
            .neighbour(x, REVERSE[d as usize])
            .expect("a parent edge exists both ways");
        ids.push(x);
    }
    ids.reverse();
    (ids.into_iter().map(|id| g.state(id)).collect(), settled)
}

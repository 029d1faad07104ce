//! Fig. 7's minimax search on an implicit state graph (no graph in memory).

use super::bucket_queue::BucketQueue;
use super::{Formulation, State};
use crate::geometry::Polygon;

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
struct Implicit {
    n: usize,
    nn: usize,
    complete: bool,
}

impl Implicit {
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
    let nn = n * n;
    let g = Implicit {
        n,
        nn,
        complete: formulation == Formulation::Complete,
    };
    let complete = g.complete;
    // Vertex coordinates relative to the first vertex (better conditioned for far-off parts),
    // edge vectors and their inverse squared lengths.
    let o = poly.vertex(0);
    let vx: Vec<f64> = poly.vertices().iter().map(|p| p.x - o.x).collect();
    let vy: Vec<f64> = poly.vertices().iter().map(|p| p.y - o.y).collect();
    let ex: Vec<f64> = (0..n).map(|e| vx[(e + 1) % n] - vx[e]).collect();
    let ey: Vec<f64> = (0..n).map(|e| vy[(e + 1) % n] - vy[e]).collect();
    let inv: Vec<f64> = (0..n)
        .map(|e| 1.0 / (ex[e] * ex[e] + ey[e] * ey[e]))
        .collect();
    // Squared distance from vertex p to edge e (the witness is recomputed in world coordinates).
    let cost2 = |p: usize, e: usize| {
        let (dx, dy) = (vx[p] - vx[e], vy[p] - vy[e]);
        let t = ((dx * ex[e] + dy * ey[e]) * inv[e]).clamp(0.0, 1.0);
        let (qx, qy) = (dx - t * ex[e], dy - t * ey[e]);
        qx * qx + qy * qy
    };
    let mut parent = vec![0u8; 2 * nn];
    let mut stack: Vec<u32> = Vec::new();
    // No node is farther apart than the bounding box's diagonal.
    let (lo, hi) = poly.aabb();
    let max_key = (hi - lo).norm_squared();
    let mut heap = BucketQueue::new(max_key, (nn / 4).clamp(1, 1 << 20));
    for i in 0..n {
        // The initial nodes V_iE_i and E_iV_{i+1}.
        for id in [g.ve(i, i), g.ev(i, g.next(i))] {
            parent[id] = SOURCE;
            stack.push(id as u32);
        }
    }
    let mut level = 0u64;
    let mut settled = 0usize;
    let mut found: Option<usize> = None;
    // Discovers node `y` (reached in direction `dir`) whose squared cost is the distance from
    // vertex `p` to edge `e`, and which is final when `fin`.
    macro_rules! visit {
        ($y:expr, $dir:expr, $p:expr, $e:expr, $fin:expr) => {{
            let y = $y;
            if parent[y] == 0 {
                parent[y] = $dir + 1;
                if $fin {
                    found = Some(y);
                }
                let c = cost2($p, $e).to_bits();
                if c <= level {
                    stack.push(y as u32);
                } else {
                    heap.push(c, y as u32);
                }
            }
        }};
    }
    let end = loop {
        let x = match stack.pop() {
            Some(x) => x as usize,
            None => match heap.pop() {
                Some((k, x)) => {
                    level = level.max(k);
                    x as usize
                }
                // G is connected (every polygon has a coverage), so a final node is always found.
                None => unreachable!("the state graph of a polygon connects initial to final"),
            },
        };
        settled += 1;
        let is_ev = x >= nn;
        let k = if is_ev { x - nn } else { x };
        let i = k / n;
        let j = k - i * n;
        let i1 = if i + 1 == n { 0 } else { i + 1 };
        let j1 = if j + 1 == n { 0 } else { j + 1 };
        let i0 = if i == 0 { n - 1 } else { i - 1 };
        let j0 = if j == 0 { n - 1 } else { j - 1 };
        // Finality: V_aE_b is final when b + 1 = a, E_aV_b when a = b.
        if !is_ev {
            if i != j {
                visit!(nn + i * n + j, 0, j, i, false);
                visit!(nn + i0 * n + j, 3, j, i0, i0 == j);
                if complete {
                    visit!(i1 * n + j, 2, i1, j, j1 == i1);
                }
            }
            if i != j1 {
                visit!(nn + i * n + j1, 1, j1, i, i == j1);
                visit!(nn + i0 * n + j1, 4, j1, i0, i0 == j1);
            }
            if complete && i0 != j {
                visit!(i0 * n + j, 5, i0, j, j1 == i0);
            }
        } else {
            if i != j {
                visit!(i * n + j, 0, i, j, j1 == i);
                visit!(i * n + j0, 3, i, j0, j == i);
                if complete {
                    visit!(nn + i * n + j1, 2, j1, i, i == j1);
                }
            }
            if i1 != j {
                visit!(i1 * n + j, 1, i1, j, j1 == i1);
                visit!(i1 * n + j0, 4, i1, j0, j == i1);
            }
            if complete && i != j0 {
                visit!(nn + i * n + j0, 5, j0, i, i == j0);
            }
        }
        if let Some(y) = found {
            break y;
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

//! A convex part prepared for inscription: its vertices, their quarter-turns and the sorted
//! outward edge-normal angles, so that support vertices are found by binary search and the
//! orientations where a supporting line changes vertex are listed in linear time.

use crate::geometry::{wrap_angle, ConvexPolygon, Pose, Vector};
use std::f64::consts::TAU;

/// A convex part with the tables the inscription algorithms share. Building it is O(n).
#[derive(Clone, Debug)]
pub struct PreparedPart {
    /// Vertices `v_k` in the part's frame (counterclockwise).
    pub(crate) v: Vec<Vector>,
    /// `J v_k`: each vertex turned a quarter counterclockwise, so `R(θ) v = cos θ v + sin θ J v`.
    pub(crate) jv: Vec<Vector>,
    /// Outward normal angle of edge `k` (from `v_k` to `v_{k+1}`), unwrapped so that
    /// `nu[0] ≤ nu[1] < … < nu[n−1] < nu[0] + 2π`.
    pub(crate) nu: Vec<f64>,
    /// Largest distance from the part's origin to a vertex (a length scale).
    pub(crate) radius: f64,
}

impl PreparedPart {
    /// Prepares `part`.
    pub fn new(part: &ConvexPolygon) -> PreparedPart {
        let v: Vec<Vector> = part.vertices().iter().map(|p| p.coords).collect();
        let n = v.len();
        let jv = v.iter().map(|p| Vector::new(-p.y, p.x)).collect();
        let mut nu = Vec::with_capacity(n);
        for k in 0..n {
            let e = v[(k + 1) % n] - v[k];
            let a = e.y.atan2(e.x) - std::f64::consts::FRAC_PI_2;
            let a = match nu.last() {
                None => a,
                Some(&prev) => prev + wrap_angle(a - prev),
            };
            nu.push(a);
        }
        let radius = v.iter().map(|p| p.norm()).fold(0.0, f64::max);
        PreparedPart { v, jv, nu, radius }
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.v.len()
    }

    /// Always false: a part has at least three vertices.
    pub fn is_empty(&self) -> bool {
        self.v.is_empty()
    }

    /// The vertex supporting direction angle `beta` (part frame): the `k` whose normal cone
    /// `[nu[k−1], nu[k]]` holds `beta`. O(log n) binary search on the sorted normal angles
    /// (Jia & Erdmann 1994, §2.2.4, Step 3: the supporting cone by binary search).
    pub fn support_vertex_at(&self, beta: f64) -> usize {
        let b = self.nu[0] + wrap_angle(beta - self.nu[0]);
        let k = self.nu.partition_point(|&x| x < b);
        if k == self.nu.len() {
            0
        } else {
            k
        }
    }

    /// `max_k ⟨R(θ) v_k, n⟩` and the maximising vertex, for the world direction `n` (unit),
    /// found in O(log n). The neighbours are also compared, which makes the answer exact to
    /// rounding even when `beta` falls on a breakpoint.
    pub fn support(&self, theta: f64, n: &Vector) -> (f64, usize) {
        let beta = n.y.atan2(n.x) - theta;
        let k0 = self.support_vertex_at(beta);
        let (s, c) = theta.sin_cos();
        let len = self.len();
        let val = |k: usize| c * self.v[k].dot(n) + s * self.jv[k].dot(n);
        let mut best = (val(k0), k0);
        for k in [(k0 + 1) % len, (k0 + len - 1) % len] {
            let x = val(k);
            if x > best.0 {
                best = (x, k);
            }
        }
        best
    }

    /// The world position of vertex `k` at `pose`.
    pub fn placed(&self, pose: &Pose, k: usize) -> Vector {
        let (s, c) = pose.theta.sin_cos();
        c * self.v[k] + s * self.jv[k] + Vector::new(pose.x, pose.y)
    }

    /// The orientations `θ ∈ [0, 2π)` at which the vertex supporting the world direction of
    /// angle `alpha` changes, sorted, each with the vertex that supports just after it (as θ
    /// grows the support moves clockwise, `k → k−1`, as in Algorithm 1, §2.2.2). O(n).
    pub fn breakpoints(&self, alpha: f64) -> Vec<(f64, usize)> {
        let n = self.len();
        // At θ = alpha − nu[k] the support passes from vertex k+1 to vertex k. Listing k
        // downwards gives increasing θ with one wrap; rotate it to start at the smallest.
        let mut ev: Vec<(f64, usize)> = (0..n)
            .rev()
            .map(|k| (wrap_angle(alpha - self.nu[k]), k))
            .collect();
        let start = (1..n).find(|&i| ev[i].0 < ev[i - 1].0).unwrap_or(0);
        ev.rotate_left(start);
        debug_assert!(ev.windows(2).all(|w| w[0].0 <= w[1].0 && w[1].0 < TAU));
        ev
    }
}

/// A maximal orientation interval over which every constraint keeps its supporting vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell<const K: usize> {
    /// Start of the interval.
    pub lo: f64,
    /// End of the interval (`lo ≤ hi ≤ 2π`).
    pub hi: f64,
    /// For each constraint, the supporting vertex over the interval.
    pub vertex: [usize; K],
}

/// Partitions `[0, 2π)` into the cells where each of the `K` supporting directions (world
/// angles `alphas`) keeps its vertex: a linear-time merge of the `K` sorted breakpoint lists,
/// the interval refinement of Jia & Erdmann 1994, §2.2.2 (Algorithm 1, K = 2), §2.2.3
/// (Claim 1, K = 4; Theorem 1, K = 3). Empty cells (simultaneous breakpoints, Algorithm 1's
/// Case 3) are skipped. At most `K·n + 1` cells; the first and last share their vertices.
pub fn cells<const K: usize>(part: &PreparedPart, alphas: [f64; K]) -> Vec<Cell<K>> {
    let lists: Vec<Vec<(f64, usize)>> = alphas.iter().map(|&a| part.breakpoints(a)).collect();
    let mut vertex = [0usize; K];
    for (j, a) in alphas.iter().enumerate() {
        vertex[j] = part.support_vertex_at(*a);
    }
    let mut ptr = [0usize; K];
    let mut out = Vec::with_capacity(K * part.len() + 1);
    let mut lo = 0.0;
    loop {
        // The next breakpoint among the lists.
        let mut next: Option<(f64, usize)> = None;
        for j in 0..K {
            if let Some(&(t, _)) = lists[j].get(ptr[j]) {
                if next.is_none_or(|(bt, _)| t < bt) {
                    next = Some((t, j));
                }
            }
        }
        let Some((t, j)) = next else {
            if lo < TAU {
                out.push(Cell {
                    lo,
                    hi: TAU,
                    vertex,
                });
            }
            return out;
        };
        if t > lo {
            out.push(Cell { lo, hi: t, vertex });
            lo = t;
        }
        vertex[j] = lists[j][ptr[j]].1;
        ptr[j] += 1;
    }
}

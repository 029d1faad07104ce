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
        let b = self.nu[0] + wrap_near(beta - self.nu[0]);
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
        self.support_at_angle(theta, n, n.y.atan2(n.x))
    }

    /// [`PreparedPart::support`] with the direction angle of `n` already known.
    #[inline]
    pub(crate) fn support_at_angle(&self, theta: f64, n: &Vector, angle: f64) -> (f64, usize) {
        let (s, c) = theta.sin_cos();
        self.support_sc(theta, (s, c), n, angle)
    }

    /// [`PreparedPart::support`] with `(sin θ, cos θ)` and the direction angle of `n` known
    /// (one evaluation of several constraints at the same θ shares them).
    #[inline]
    pub(crate) fn support_sc(
        &self,
        theta: f64,
        (s, c): (f64, f64),
        n: &Vector,
        angle: f64,
    ) -> (f64, usize) {
        let k0 = self.support_vertex_at(angle - theta);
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

/// `x` wrapped into `[0, 2π)` by adding or subtracting 2π: for the few-turn arguments of the
/// support searches this avoids a floating-point remainder (a library call) per search.
#[inline]
fn wrap_near(mut x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 8.0 * TAU {
        return wrap_angle(x);
    }
    while x < 0.0 {
        x += TAU;
    }
    while x >= TAU {
        x -= TAU;
    }
    x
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
    let mut out = Vec::with_capacity(K * part.len() + 1);
    out.extend(Cells::new(part, alphas));
    out
}

/// One direction's breakpoints, generated in increasing θ without building the list: the
/// `c`-th is at `base − nu[k]` (plus 2π once the sequence has wrapped past vertex 0), where
/// `base` is the direction's angle unwrapped into `[nu[0], nu[0] + 2π)` and the support passes
/// to vertex `k`, counting down from `k0`, the last normal at or before `base`.
#[derive(Clone, Copy, Debug)]
struct Stream {
    base: f64,
    k0: usize,
    c: usize,
}

impl Stream {
    fn new(part: &PreparedPart, alpha: f64) -> Stream {
        let base = part.nu[0] + wrap_near(alpha - part.nu[0]);
        // nu[0] ≤ base, so at least one normal is at or before it.
        let k0 = part.nu.partition_point(|&x| x <= base) - 1;
        Stream { base, k0, c: 0 }
    }

    /// The next breakpoint `(θ, vertex after)` without consuming it.
    #[inline]
    fn peek(&self, nu: &[f64]) -> Option<(f64, usize)> {
        let n = nu.len();
        if self.c >= n {
            return None;
        }
        Some(if self.c <= self.k0 {
            let k = self.k0 - self.c;
            (self.base - nu[k], k)
        } else {
            let k = n + self.k0 - self.c;
            (self.base - (nu[k] - TAU), k)
        })
    }
}

/// The cells of [`cells`] as an iterator (no allocation).
pub(crate) struct Cells<'a, const K: usize> {
    nu: &'a [f64],
    streams: [Stream; K],
    heads: [f64; K],
    vertex: [usize; K],
    lo: f64,
    done: bool,
}

impl<'a, const K: usize> Cells<'a, K> {
    pub(crate) fn new(part: &'a PreparedPart, alphas: [f64; K]) -> Self {
        let streams = alphas.map(|a| Stream::new(part, a));
        let heads = streams.map(|s| s.peek(&part.nu).map_or(f64::INFINITY, |(t, _)| t));
        Cells {
            nu: &part.nu,
            streams,
            heads,
            vertex: alphas.map(|a| part.support_vertex_at(a)),
            lo: 0.0,
            done: false,
        }
    }
}

impl<const K: usize> Iterator for Cells<'_, K> {
    type Item = Cell<K>;

    #[inline]
    fn next(&mut self) -> Option<Cell<K>> {
        while !self.done {
            // The next breakpoint among the streams (the lowest index wins ties).
            let mut j = 0;
            for i in 1..K {
                if self.heads[i] < self.heads[j] {
                    j = i;
                }
            }
            let t = self.heads[j];
            if t == f64::INFINITY {
                self.done = true;
                if self.lo < TAU {
                    return Some(Cell {
                        lo: self.lo,
                        hi: TAU,
                        vertex: self.vertex,
                    });
                }
                return None;
            }
            let (_, k) = self.streams[j].peek(self.nu).expect("a finite head");
            self.streams[j].c += 1;
            self.heads[j] = self.streams[j]
                .peek(self.nu)
                .map_or(f64::INFINITY, |(t, _)| t);
            let before = self.vertex;
            self.vertex[j] = k;
            if t > self.lo {
                let cell = Cell {
                    lo: self.lo,
                    hi: t,
                    vertex: before,
                };
                self.lo = t;
                return Some(cell);
            }
        }
        None
    }
}

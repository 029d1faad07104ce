//! An independent estimate of the coverage diameter: a bottleneck search over a fine sampling of
//! the two points' positions on the boundary. The oracle against which the state graph is tested.

use super::CagingError;
use crate::geometry::{Point, Polygon};

/// Most boundary samples [`coverage_diameter_sampled`] accepts (its grid has N² nodes).
pub const MAX_SAMPLES: usize = 3000;

/// A sampled coverage diameter with its proven error bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledCoverage {
    /// The bottleneck value over the sampled configuration space.
    pub value: f64,
    /// `h`, the largest arc length between consecutive samples: the true coverage diameter lies
    /// in `[value − h, value]`.
    pub error_bound: f64,
    /// Boundary samples used.
    pub samples: usize,
}

/// The coverage diameter of `poly` estimated without the state graph: sample the boundary at
/// arc-length spacing at most `step` (every vertex is a sample), and find, by Kruskal-style
/// union–find over the grid of pairs `(p_i, p_{i+u})`, `0 ≤ u ≤ N`, sorted by distance, the smallest
/// level at which the row `u = 0` (the two points together, `b` about to leave counterclockwise)
/// connects to the row `u = N` (together again, `b` having gone all the way round). Grid moves
/// step `a`, `b` or both by one sample.
///
/// Error bound (stated in [`SampledCoverage::error_bound`]): any grid path is a boundary coverage
/// whose points move linearly along one edge between samples, so by Lemma 4 its maximum distance
/// is its largest node distance and `value ≥ φ_cov`. Conversely, rounding both points of an
/// optimal coverage to their nearest samples moves each by at most `h/2` along the boundary and
/// gives a grid path, so `value ≤ φ_cov + h`.
///
/// ```
/// use tabletop::caging::coverage_diameter_sampled;
/// use tabletop::geometry::{pt, Polygon};
/// let rect = Polygon::new(vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(4.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let s = coverage_diameter_sampled(&rect, 0.05).unwrap();
/// assert!(s.value - s.error_bound <= 1.0 && 1.0 <= s.value);
/// ```
pub fn coverage_diameter_sampled(
    poly: &Polygon,
    step: f64,
) -> Result<SampledCoverage, CagingError> {
    if !(step.is_finite() && step > 0.0) {
        return Err(CagingError::BadStep { step });
    }
    let mut samples = 0usize;
    for (a, b) in poly.edges() {
        samples = samples.saturating_add(((b - a).norm() / step).ceil().max(1.0) as usize);
    }
    if samples > MAX_SAMPLES {
        return Err(CagingError::TooManySamples {
            step,
            samples,
            max: MAX_SAMPLES,
        });
    }
    let mut p: Vec<Point> = Vec::with_capacity(samples);
    let mut h = 0.0f64;
    for (a, b) in poly.edges() {
        let m = ((b - a).norm() / step).ceil().max(1.0) as usize;
        for k in 0..m {
            p.push(a + (b - a) * (k as f64 / m as f64));
        }
        h = h.max((b - a).norm() / m as f64);
    }
    let n = p.len();
    let w = n + 1;
    let id = |i: usize, u: usize| i * w + u;
    let count = n * w;
    let dist2 = |k: usize| {
        let (i, u) = (k / w, k % w);
        (p[i] - p[(i + u) % n]).norm_squared()
    };
    let mut order: Vec<(f64, u32)> = (0..count).map(|k| (dist2(k), k as u32)).collect();
    order.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    // Two extra sets: the start row (index `count`) and the end row (`count + 1`).
    let (start, end) = (count, count + 1);
    let mut uf = UnionFind::new(count + 2);
    let mut active = vec![false; count];
    for &(d2, k) in &order {
        let k = k as usize;
        active[k] = true;
        let (i, u) = (k / w, k % w);
        if u == 0 {
            uf.union(k, start);
        }
        if u == n {
            uf.union(k, end);
        }
        for ds in -1i64..=1 {
            for dt in -1i64..=1 {
                if ds == 0 && dt == 0 {
                    continue;
                }
                let u2 = u as i64 + dt - ds;
                if u2 < 0 || u2 > n as i64 {
                    continue;
                }
                let i2 = (i as i64 + ds).rem_euclid(n as i64) as usize;
                let k2 = id(i2, u2 as usize);
                if active[k2] {
                    uf.union(k, k2);
                }
            }
        }
        if uf.find(start) == uf.find(end) {
            return Ok(SampledCoverage {
                value: d2.sqrt(),
                error_bound: h,
                samples: n,
            });
        }
    }
    unreachable!("the full sampled grid connects its two rows")
}

/// Disjoint sets with path halving and union by size.
struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }
    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let g = self.parent[self.parent[x] as usize];
            self.parent[x] = g;
            x = g as usize;
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a as u32;
        self.size[a] += self.size[b];
    }
}

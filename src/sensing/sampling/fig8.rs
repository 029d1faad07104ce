//! The two constructions of Fig. 8 (Jia & Erdmann 1994, §3.1.2) whose minimum region bases reach
//! the bounds of Lemma 1 exactly.

use crate::geometry::{Point, Polygon};

/// Fig. 8(a): `n ≥ 1` polygons with a minimum region basis of exactly `⌈log₂ n⌉` regions.
///
/// Unit squares in a row `[j−1, j] × [0, 1]`, `j = 1 … n`, are the regions `L+1 … L+n`
/// (`L = ⌈log₂ n⌉`), and unit squares `[k−1, k] × [1, 2]`, `k = 1 … L`, on top are the regions
/// `1 … L`. Polygon `P_i` is the boundary of the union of bottom squares `1 … i` and of the top
/// squares `k` for which bit `k` of `i − 1` is set (a top square `k` only occurs when
/// `i − 1 ≥ 2^(k−1)`, so `k ≤ i` and it rests on the bottom row: the union is a simple polygon).
pub fn fig8_lower(n: usize) -> Vec<Polygon> {
    let l = super::instance::ceil_log2(n);
    (1..=n)
        .map(|i| {
            let height = |c: usize| -> f64 {
                if c <= l && ((i - 1) >> (c - 1)) & 1 == 1 {
                    2.0
                } else {
                    1.0
                }
            };
            let mut pts = vec![Point::new(0.0, 0.0), Point::new(i as f64, 0.0)];
            for c in (1..=i).rev() {
                pts.push(Point::new(c as f64, height(c)));
                pts.push(Point::new(c as f64 - 1.0, height(c)));
            }
            pts.dedup();
            if pts.first() == pts.last() {
                pts.pop();
            }
            // Drop the zero-length steps between equal heights (collinear vertices are dropped by
            // validation; exact repeats are not allowed, so remove them here).
            let mut clean: Vec<Point> = Vec::new();
            for p in pts {
                if !clean.contains(&p) {
                    clean.push(p);
                }
            }
            Polygon::new(clean).expect("Fig. 8(a) polygons are simple")
        })
        .collect()
}

/// Fig. 8(b): `n ≥ 1` nested squares `P_1 ⊂ P_2 ⊂ … ⊂ P_n` (side `2i`, concentric), whose
/// minimum region basis has exactly `n − 1` regions: each annulus tells apart only the pair of
/// consecutive polygons around it.
pub fn fig8_upper(n: usize) -> Vec<Polygon> {
    (1..=n)
        .map(|i| {
            let h = i as f64;
            Polygon::new(vec![
                Point::new(-h, -h),
                Point::new(h, -h),
                Point::new(h, h),
                Point::new(-h, h),
            ])
            .expect("a square")
        })
        .collect()
}

//! The Discriminating Set instance of a region-basis problem (Jia & Erdmann 1994, §3.1.2–3.2).

use crate::geometry::arrangement::Arrangement;

/// A Discriminating Set instance `(X, C)`: `n` subsets `S_0 … S_{n−1}` (the polygons, or poses)
/// of a ground set of elements `0 … m−1` (the regions Ω). A discriminating set is a subset
/// `D ⊆ X` whose intersections with any two subsets differ; for regions of an arrangement it is
/// a *region basis* (§3.1.2).
#[derive(Clone, Debug)]
pub struct DiscriminatingSet {
    n: usize,
    /// For each subset, its elements in increasing order.
    rows: Vec<Vec<u32>>,
    /// For each element, the subsets that contain it, in increasing order.
    cols: Vec<Vec<u32>>,
}

impl DiscriminatingSet {
    /// An instance from its columns: `cols[e]` lists the subsets (in `0..n`) containing element
    /// `e`. Out-of-range or repeated subset indices are ignored.
    pub fn from_columns(n: usize, cols: Vec<Vec<u32>>) -> DiscriminatingSet {
        let mut cols = cols;
        let mut rows = vec![Vec::new(); n];
        for (e, c) in cols.iter_mut().enumerate() {
            c.retain(|&s| (s as usize) < n);
            c.sort_unstable();
            c.dedup();
            for &s in c.iter() {
                rows[s as usize].push(e as u32);
            }
        }
        DiscriminatingSet { n, rows, cols }
    }

    /// The instance of an arrangement: one element per region (a face contained in at least one
    /// polygon), in the order of [`Arrangement::regions`]; also returns each element's face index.
    pub fn from_arrangement(arr: &Arrangement) -> (DiscriminatingSet, Vec<usize>) {
        let mut faces = Vec::new();
        let mut cols = Vec::new();
        for (i, f) in arr.regions() {
            faces.push(i);
            cols.push(f.containing.iter().map(|p| p as u32).collect());
        }
        (
            DiscriminatingSet::from_columns(arr.polygon_count(), cols),
            faces,
        )
    }

    /// Number of subsets `n`.
    pub fn subsets(&self) -> usize {
        self.n
    }

    /// Number of elements `m`.
    pub fn elements(&self) -> usize {
        self.cols.len()
    }

    /// The elements of subset `s`, increasing.
    pub fn row(&self, s: usize) -> &[u32] {
        &self.rows[s]
    }

    /// The subsets containing element `e`, increasing.
    pub fn col(&self, e: usize) -> &[u32] {
        &self.cols[e]
    }

    /// How many pairs of subsets element `e` tells apart: `|C_e| · (n − |C_e|)`.
    pub fn pairs_split(&self, e: usize) -> u64 {
        let k = self.cols[e].len() as u64;
        k * (self.n as u64 - k)
    }

    /// Total size `Σ |S_i △ S_j|` of the Hitting Set instance of §3.4.
    pub fn hitting_set_size(&self) -> u64 {
        (0..self.elements()).map(|e| self.pairs_split(e)).sum()
    }

    /// The first pair of subsets (in lexicographic order) that no element tells apart.
    pub fn indistinguishable_pair(&self) -> Option<(usize, usize)> {
        let mut order: Vec<usize> = (0..self.n).collect();
        order.sort_by(|&a, &b| self.rows[a].cmp(&self.rows[b]).then(a.cmp(&b)));
        let mut best: Option<(usize, usize)> = None;
        let mut k = 0;
        while k < order.len() {
            let mut m = k + 1;
            while m < order.len() && self.rows[order[m]] == self.rows[order[k]] {
                m += 1;
            }
            if m - k >= 2 {
                let mut g: Vec<usize> = order[k..m].to_vec();
                g.sort_unstable();
                let pair = (g[0], g[1]);
                if best.is_none_or(|b| pair < b) {
                    best = Some(pair);
                }
            }
            k = m;
        }
        best
    }

    /// The signature of subset `s` on the chosen elements: which of them it contains.
    pub fn signature(&self, s: usize, chosen: &[usize]) -> Vec<bool> {
        chosen
            .iter()
            .map(|&e| self.cols[e].binary_search(&(s as u32)).is_ok())
            .collect()
    }

    /// Whether `chosen` tells every pair of subsets apart (distinct signatures).
    pub fn discriminates(&self, chosen: &[usize]) -> bool {
        let mut sigs: Vec<Vec<bool>> = (0..self.n).map(|s| self.signature(s, chosen)).collect();
        sigs.sort();
        sigs.windows(2).all(|w| w[0] != w[1])
    }
}

/// `⌈log₂ n⌉` (0 for `n ≤ 1`): the lower bound of Lemma 1.
pub fn ceil_log2(n: usize) -> usize {
    if n <= 1 {
        0
    } else {
        (usize::BITS - (n - 1).leading_zeros()) as usize
    }
}

/// Lemma 1 (Jia & Erdmann 1994, §3.1.2): a region basis of `n` polygons found by any method that
/// adds only elements splitting some still-unsplit pair — the minimum, or the greedy heuristic —
/// has `⌈log₂ n⌉ ≤ size ≤ n − 1`. Returns a message naming the violated bound.
pub fn check_lemma1(n: usize, size: usize) -> Result<(), String> {
    let lo = ceil_log2(n);
    let hi = n.saturating_sub(1);
    if size < lo {
        return Err(format!("basis of size {size} is below ⌈log₂ {n}⌉ = {lo}"));
    }
    if size > hi {
        return Err(format!("basis of size {size} exceeds n − 1 = {hi}"));
    }
    Ok(())
}

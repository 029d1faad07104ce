//! A minimum discriminating set by branch and bound, for small instances: the yardstick against
//! which the greedy ratio is measured (Region Basis is NP-complete, Jia & Erdmann 1994, Thm. 3).

use super::instance::{ceil_log2, DiscriminatingSet};
use std::collections::BTreeMap;

/// The result of an exact search.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExactResult {
    /// A minimum discriminating set (element indices), proven minimum.
    Optimal(Vec<usize>),
    /// The node budget ran out; the best set found so far, if any, is not proven minimum.
    Unknown(Option<Vec<usize>>),
    /// The usable elements cannot tell every pair apart.
    Infeasible,
}

/// Largest number of subsets the exact search handles (subsets are 64-bit masks).
pub const EXACT_MAX_SUBSETS: usize = 64;

/// A minimum discriminating set among the elements for which `usable(e)` holds.
///
/// Elements are reduced to distinct *patterns* (the set of subsets containing them, identified
/// with its complement, which splits the same pairs). The search keeps the classes of subsets
/// not yet told apart; it branches on a pair `(i, j)` of one class with the fewest patterns that
/// split it — one branch per such pattern, each later branch forbidding the earlier patterns, so
/// no set is visited twice — and prunes with the bound `|chosen| + ⌈log₂ (largest class)⌉` (each
/// further element at most halves a class). `incumbent`, if given, must be a discriminating set
/// of usable elements (the greedy result); it seeds the upper bound. At most `budget` nodes are
/// explored. Returns [`ExactResult::Unknown`] without searching when `n > 64`.
///
/// ```
/// use tabletop::sensing::sampling::{exact_minimum, DiscriminatingSet, ExactResult};
/// // Four subsets with the binary codes of 0..4 on elements 0, 1, plus a useless element 2.
/// let inst = DiscriminatingSet::from_columns(4, vec![vec![1, 3], vec![2, 3], vec![3]]);
/// assert_eq!(exact_minimum(&inst, |_| true, None, 10_000), ExactResult::Optimal(vec![0, 1]));
/// ```
pub fn exact_minimum(
    inst: &DiscriminatingSet,
    usable: impl Fn(usize) -> bool,
    incumbent: Option<&[usize]>,
    budget: u64,
) -> ExactResult {
    let n = inst.subsets();
    if n > EXACT_MAX_SUBSETS {
        return ExactResult::Unknown(incumbent.map(|s| s.to_vec()));
    }
    if n <= 1 {
        return ExactResult::Optimal(Vec::new());
    }
    let full: u64 = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
    let mut by_pattern: BTreeMap<u64, usize> = BTreeMap::new();
    for e in 0..inst.elements() {
        if !usable(e) {
            continue;
        }
        let mask = inst.col(e).iter().fold(0u64, |m, &s| m | (1u64 << s));
        let canon = mask.min(full ^ mask);
        if canon != 0 {
            by_pattern.entry(canon).or_insert(e);
        }
    }
    let pats: Vec<(u64, usize)> = by_pattern.into_iter().collect();
    let mut search = Search {
        pats: &pats,
        forbidden: vec![false; pats.len()],
        chosen: Vec::new(),
        best: None,
        nodes: 0,
        budget,
        aborted: false,
    };
    if let Some(inc) = incumbent {
        search.best = Some(inc.to_vec());
    }
    let live: Vec<usize> = (0..pats.len()).collect();
    search.run(&[full], &live);
    match (search.best, search.aborted) {
        (Some(b), false) => ExactResult::Optimal(b),
        (None, false) => ExactResult::Infeasible,
        (b, true) => ExactResult::Unknown(b),
    }
}

struct Search<'a> {
    pats: &'a [(u64, usize)],
    forbidden: Vec<bool>,
    chosen: Vec<usize>,
    best: Option<Vec<usize>>,
    nodes: u64,
    budget: u64,
    aborted: bool,
}

fn splits(classes: &[u64], p: u64) -> u64 {
    classes
        .iter()
        .map(|&c| ((c & p).count_ones() as u64) * ((c & !p).count_ones() as u64))
        .sum()
}

impl Search<'_> {
    fn bound(&self) -> usize {
        self.best.as_ref().map_or(usize::MAX, |b| b.len())
    }

    /// `live`: the patterns that may still split something here (a superset of the useful ones).
    fn run(&mut self, classes: &[u64], live: &[usize]) {
        if self.aborted {
            return;
        }
        self.nodes += 1;
        if self.nodes > self.budget {
            self.aborted = true;
            return;
        }
        let open: Vec<u64> = classes
            .iter()
            .copied()
            .filter(|c| c.count_ones() >= 2)
            .collect();
        if open.is_empty() {
            if self.chosen.len() < self.bound() {
                self.best = Some(
                    self.chosen
                        .iter()
                        .map(|&k| self.pats[k].1)
                        .collect::<Vec<_>>(),
                );
            }
            return;
        }
        let largest = open.iter().map(|c| c.count_ones()).max().unwrap_or(1) as usize;
        if self.chosen.len() + ceil_log2(largest) >= self.bound() {
            return;
        }
        // Only patterns that still split an open pair are worth passing down.
        let live: Vec<usize> = live
            .iter()
            .copied()
            .filter(|&k| !self.forbidden[k] && splits(&open, self.pats[k].0) > 0)
            .collect();
        // The most constrained pair among the two lowest members of each class.
        let mut pick: Option<Vec<usize>> = None;
        for &c in &open {
            let i = c.trailing_zeros();
            let j = (c & (c - 1)).trailing_zeros();
            let cands: Vec<usize> = live
                .iter()
                .copied()
                .filter(|&k| {
                    !self.forbidden[k] && ((self.pats[k].0 >> i) ^ (self.pats[k].0 >> j)) & 1 == 1
                })
                .collect();
            if cands.is_empty() {
                return; // this pair can no longer be told apart
            }
            if pick.as_ref().is_none_or(|p| cands.len() < p.len()) {
                pick = Some(cands);
            }
        }
        let mut cands = pick.expect("open classes exist");
        cands.sort_by_key(|&k| std::cmp::Reverse(splits(&open, self.pats[k].0)));
        for (idx, &k) in cands.iter().enumerate() {
            let p = self.pats[k].0;
            let refined: Vec<u64> = open
                .iter()
                .flat_map(|&c| [c & p, c & !p])
                .filter(|c| c.count_ones() >= 2)
                .collect();
            self.chosen.push(k);
            self.run(&refined, &live);
            self.chosen.pop();
            if self.aborted {
                for &q in &cands[..idx] {
                    self.forbidden[q] = false;
                }
                return;
            }
            self.forbidden[k] = true;
        }
        for &q in &cands {
            self.forbidden[q] = false;
        }
    }
}

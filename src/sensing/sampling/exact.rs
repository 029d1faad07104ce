//! A minimum discriminating set by branch and bound: the yardstick against which the greedy ratio
//! is measured (Region Basis is NP-complete, Jia & Erdmann 1994, Thm. 3).

use super::greedy_partition::greedy_partition;
use super::instance::{ceil_log2, DiscriminatingSet};
use std::collections::BTreeMap;

/// The result of an exact search.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExactResult {
    /// A minimum discriminating set (element indices), proven minimum.
    Optimal(Vec<usize>),
    /// The node budget ran out before the minimum was proven.
    Unknown {
        /// The smallest discriminating set known (the incumbent, or one found by the search).
        best: Option<Vec<usize>>,
        /// A proven lower bound on the minimum size (every smaller size was refuted).
        lower_bound: usize,
    },
    /// The usable elements cannot tell every pair apart.
    Infeasible,
}

/// Largest number of subsets the exact search handles (subsets are 64-bit masks).
pub const EXACT_MAX_SUBSETS: usize = 64;

/// A minimum discriminating set among the elements for which `usable(e)` holds.
///
/// Elements are first reduced to distinct *patterns* (the set of subsets containing an element,
/// identified with its complement, which splits the same pairs). Then, for `L = ⌈log₂ n⌉, …`
/// up to one less than the incumbent (`incumbent`, if given, must be a discriminating set of
/// usable elements; otherwise the greedy of §3.4 supplies it), a depth-first search decides
/// whether `L` patterns suffice; the first `L` that does is the minimum. A node holds the
/// classes of subsets not yet told apart and `r` patterns still to choose; it is refuted by:
///
/// - the *log bound*: a class of more than `2^r` subsets (Lemma 1 within a class);
/// - the *balance filter*: every pattern of a completion must leave at most `2^(r−1)` subsets of
///   each class on either side (the other `r − 1` patterns must tell each side apart), so the
///   other patterns are dropped; a pair no remaining pattern splits refutes the node;
/// - *pair packing*: pairs whose splitting patterns are pairwise disjoint each need their own
///   pattern, so more than `r` of them refute the node.
///
/// Patterns are reduced at every node by *dominance*: two patterns that cut every class the same
/// way (up to complement within the class) are interchangeable below it, so one is kept; a
/// pattern that cuts the classes as a pattern excluded by an earlier sibling branch is dropped
/// too (any completion using it was already met in that branch, with the sibling in its place).
/// The search branches on the open pair with the fewest splitting patterns, one branch per
/// pattern, each later branch excluding the earlier ones, so no set is visited twice.
///
/// The cap is `budget` search nodes in total — deterministic, independent of the machine. When
/// it runs out the result is [`ExactResult::Unknown`] with the best set known and the sizes
/// refuted so far. More than 64 subsets also give `Unknown`, without searching.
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
    let lower = ceil_log2(n);
    if n > EXACT_MAX_SUBSETS {
        return ExactResult::Unknown {
            best: incumbent.map(|s| s.to_vec()),
            lower_bound: lower,
        };
    }
    if n <= 1 {
        return ExactResult::Optimal(Vec::new());
    }
    let best: Vec<usize> = match incumbent {
        Some(s) => s.to_vec(),
        None => {
            let g = greedy_partition(inst, &usable);
            if !g.unresolved.is_empty() {
                return ExactResult::Infeasible;
            }
            g.chosen
        }
    };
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
    // Patterns that split the most pairs first: the depth-first search meets good sets early.
    let mut pats: Vec<(u64, usize)> = by_pattern.into_iter().collect();
    pats.sort_by_key(|&(p, e)| (std::cmp::Reverse(splits(&[full], p)), e));
    let masks: Vec<u64> = pats.iter().map(|p| p.0).collect();
    let mut search = Search {
        pats: &masks,
        chosen: Vec::new(),
        nodes: 0,
        budget,
    };
    let all: Vec<u32> = (0..masks.len() as u32).collect();
    for l in lower..best.len() {
        match search.feasible(&[full], l, &all, &[]) {
            Some(true) => {
                return ExactResult::Optimal(search.chosen.iter().map(|&k| pats[k].1).collect())
            }
            Some(false) => {}
            None => {
                return ExactResult::Unknown {
                    best: Some(best),
                    lower_bound: l,
                }
            }
        }
    }
    // Every size below the incumbent's is refuted (and a pair no usable element splits would
    // have made the incumbent impossible).
    ExactResult::Optimal(best)
}

/// Pairs of the classes that pattern `p` tells apart.
fn splits(classes: &[u64], p: u64) -> u64 {
    classes
        .iter()
        .map(|&c| ((c & p).count_ones() as u64) * ((c & !p).count_ones() as u64))
        .sum()
}

/// How `p` cuts the classes, up to complement within each class: equal keys mean the same
/// effect on every pair still open (and below this node). Zero: `p` splits nothing.
fn cut_key(classes: &[u64], p: u64) -> u64 {
    classes.iter().fold(0, |k, &c| {
        let a = c & p;
        k | a.min(c ^ a)
    })
}

struct Search<'a> {
    pats: &'a [u64],
    /// The patterns chosen on the current path (on success: the set found).
    chosen: Vec<usize>,
    nodes: u64,
    budget: u64,
}

/// A set of candidate patterns as a bitset over their positions in a candidate list.
fn bitset_words(len: usize) -> usize {
    len.div_ceil(64)
}

impl Search<'_> {
    /// Whether `r` more patterns from `cand` (none of `forb`) tell apart every pair within the
    /// classes: `Some(true)` with the set in `chosen`, `Some(false)` refuted, `None` the budget
    /// ran out.
    fn feasible(&mut self, classes: &[u64], r: usize, cand: &[u32], forb: &[u32]) -> Option<bool> {
        self.nodes += 1;
        if self.nodes > self.budget {
            return None;
        }
        let open: Vec<u64> = classes
            .iter()
            .copied()
            .filter(|c| c.count_ones() >= 2)
            .collect();
        if open.is_empty() {
            return Some(true);
        }
        if r == 0 {
            return Some(false);
        }
        let largest = open.iter().map(|c| c.count_ones()).max().unwrap_or(0) as usize;
        if ceil_log2(largest) > r {
            return Some(false);
        }
        // Balance filter and dominance (equal cuts, or the cut of an excluded pattern).
        let half: u32 = if r > 7 { u32::MAX } else { 1 << (r - 1) };
        let mut forb_here: Vec<u32> = Vec::new();
        let mut forb_keys: Vec<u64> = Vec::new();
        for &f in forb {
            let k = cut_key(&open, self.pats[f as usize]);
            if k != 0 {
                forb_keys.push(k);
                forb_here.push(f);
            }
        }
        forb_keys.sort_unstable();
        let mut keyed: Vec<(u64, u32)> = Vec::with_capacity(cand.len());
        for (pos, &q) in cand.iter().enumerate() {
            let p = self.pats[q as usize];
            let balanced = open.iter().all(|&c| {
                let a = (c & p).count_ones();
                a <= half && c.count_ones() - a <= half
            });
            if !balanced {
                continue;
            }
            let k = cut_key(&open, p);
            if k != 0 && forb_keys.binary_search(&k).is_err() {
                keyed.push((k, pos as u32));
            }
        }
        keyed.sort_unstable();
        keyed.dedup_by_key(|x| x.0);
        let mut firsts: Vec<u32> = keyed.iter().map(|x| x.1).collect();
        firsts.sort_unstable();
        let live: Vec<u32> = firsts.iter().map(|&pos| cand[pos as usize]).collect();
        // Which live patterns split each open pair, as bitsets over `live`.
        let words = bitset_words(live.len());
        let members: u64 = open.iter().fold(0, |m, &c| m | c);
        let mut contains = vec![0u64; 64 * words];
        for (idx, &q) in live.iter().enumerate() {
            let p = self.pats[q as usize] & members;
            for s in bits(p) {
                contains[s * words + idx / 64] |= 1 << (idx % 64);
            }
        }
        let mut pairs: Vec<(u32, usize, usize)> = Vec::new();
        let mut splitters: Vec<u64> = Vec::new();
        for &c in &open {
            let m: Vec<usize> = bits(c).collect();
            for (x, &i) in m.iter().enumerate() {
                for &j in &m[x + 1..] {
                    let mut count = 0;
                    for w in 0..words {
                        let v = contains[i * words + w] ^ contains[j * words + w];
                        count += v.count_ones();
                        splitters.push(v);
                    }
                    if count == 0 {
                        return Some(false);
                    }
                    pairs.push((count, i, j));
                }
            }
        }
        // Pair packing: pairs with pairwise disjoint splitters need one pattern each.
        let mut order: Vec<usize> = (0..pairs.len()).collect();
        order.sort_by_key(|&k| (pairs[k].0, pairs[k].1, pairs[k].2));
        let mut used = vec![0u64; words];
        let mut packed = 0;
        for &k in &order {
            let s = &splitters[k * words..(k + 1) * words];
            if s.iter().zip(&used).all(|(a, b)| a & b == 0) {
                packed += 1;
                if packed > r {
                    return Some(false);
                }
                for (u, w) in used.iter_mut().zip(s) {
                    *u |= w;
                }
            }
        }
        // Branch on the pair with the fewest splitters.
        let pick = &splitters[order[0] * words..(order[0] + 1) * words];
        let mut branch: Vec<usize> = (0..live.len())
            .filter(|&idx| pick[idx / 64] >> (idx % 64) & 1 == 1)
            .collect();
        branch.sort_by_key(|&idx| std::cmp::Reverse(splits(&open, self.pats[live[idx] as usize])));
        let mut excluded = vec![0u64; words];
        for (k, &idx) in branch.iter().enumerate() {
            excluded[idx / 64] |= 1 << (idx % 64);
            let q = live[idx];
            let p = self.pats[q as usize];
            let refined: Vec<u64> = open
                .iter()
                .flat_map(|&c| [c & p, c & !p])
                .filter(|c| c.count_ones() >= 2)
                .collect();
            self.chosen.push(q as usize);
            let child_cand: Vec<u32> = (0..live.len())
                .filter(|&x| excluded[x / 64] >> (x % 64) & 1 == 0)
                .map(|x| live[x])
                .collect();
            let mut child_forb = forb_here.clone();
            child_forb.extend(branch[..k].iter().map(|&x| live[x]));
            match self.feasible(&refined, r - 1, &child_cand, &child_forb) {
                Some(true) => return Some(true),
                Some(false) => {}
                None => return None,
            }
            self.chosen.pop();
        }
        Some(false)
    }
}

/// The positions of the set bits of `m`, increasing.
fn bits(mut m: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        if m == 0 {
            None
        } else {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            Some(i)
        }
    })
}

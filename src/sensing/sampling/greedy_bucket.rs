//! The greedy hitting set over pairwise symmetric differences, with the bucket structure that
//! makes it run in time `O(Σ |S_i △ S_j|)` (Jia & Erdmann 1994, §3.4; Johnson 1974, Lovász 1975).

use super::instance::DiscriminatingSet;

/// What a greedy run chose, and the pairs it could not tell apart.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GreedyOutcome {
    /// Chosen elements, in the order chosen.
    pub chosen: Vec<usize>,
    /// Pairs `(i, j)`, `i < j`, that no usable element tells apart (empty on success).
    pub unresolved: Vec<(usize, usize)>,
}

const NIL: u32 = u32::MAX;

/// The greedy heuristic of §3.4 on the Hitting Set instance `{S_i △ S_j}`: repeatedly take the
/// usable element that hits the most pairs not yet hit. `usable(e)` is asked at most once per
/// element, when `e` first reaches the top (so expensive tests, such as a clearance check, run
/// only for candidates); an unusable element is dropped.
///
/// The instance is built explicitly (one list per pair, and the inverted lists) and elements sit
/// in buckets indexed by their current count, as doubly linked lists; taking an element walks
/// its pairs and moves each other element of a newly hit pair down one bucket. Ties go to the
/// element at the head of the top bucket: initially the lowest index, later the one most
/// recently moved there. Memory is `2 Σ |S_i △ S_j|` indices; for instances beyond a few
/// million entries use [`greedy_partition`](super::greedy_partition), which makes the same
/// greedy choices up to ties without building the pairs.
///
/// The ratio to a minimum is at most `H(max_e #pairs hit by e) ≤ ln⌊n²/4⌋ + 1 < 2 ln n`.
///
/// ```
/// use tabletop::sensing::sampling::{greedy_hitting_set, DiscriminatingSet};
/// // Subsets {0}, {1}, {0,1}, {} over elements 0 and 1: both elements are needed.
/// let inst = DiscriminatingSet::from_columns(4, vec![vec![0, 2], vec![1, 2]]);
/// let g = greedy_hitting_set(&inst, |_| true);
/// assert_eq!(g.chosen.len(), 2);
/// assert!(g.unresolved.is_empty() && inst.discriminates(&g.chosen));
/// ```
pub fn greedy_hitting_set(
    inst: &DiscriminatingSet,
    mut usable: impl FnMut(usize) -> bool,
) -> GreedyOutcome {
    let n = inst.subsets();
    let m = inst.elements();
    // Pairs and their symmetric differences (CSR).
    let mut pair_of: Vec<(u32, u32)> = Vec::new();
    let mut pair_off: Vec<usize> = vec![0];
    let mut pair_el: Vec<u32> = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (inst.row(i), inst.row(j));
            let (mut x, mut y) = (0, 0);
            while x < a.len() || y < b.len() {
                if y == b.len() || (x < a.len() && a[x] < b[y]) {
                    pair_el.push(a[x]);
                    x += 1;
                } else if x == a.len() || b[y] < a[x] {
                    pair_el.push(b[y]);
                    y += 1;
                } else {
                    x += 1;
                    y += 1;
                }
            }
            pair_of.push((i as u32, j as u32));
            pair_off.push(pair_el.len());
        }
    }
    let np = pair_of.len();
    // Inverted lists: the pairs each element hits.
    let mut el_off = vec![0usize; m + 1];
    for &e in &pair_el {
        el_off[e as usize + 1] += 1;
    }
    for e in 0..m {
        el_off[e + 1] += el_off[e];
    }
    let mut fill = el_off.clone();
    let mut el_pairs = vec![0u32; pair_el.len()];
    for p in 0..np {
        for &e in &pair_el[pair_off[p]..pair_off[p + 1]] {
            el_pairs[fill[e as usize]] = p as u32;
            fill[e as usize] += 1;
        }
    }
    let mut count: Vec<usize> = (0..m).map(|e| el_off[e + 1] - el_off[e]).collect();
    let top = count.iter().copied().max().unwrap_or(0);
    let mut head = vec![NIL; top + 1];
    let mut next = vec![NIL; m];
    let mut prev = vec![NIL; m];
    let mut alive = vec![true; m];
    let push = |e: usize, c: usize, head: &mut [u32], next: &mut [u32], prev: &mut [u32]| {
        next[e] = head[c];
        prev[e] = NIL;
        if head[c] != NIL {
            prev[head[c] as usize] = e as u32;
        }
        head[c] = e as u32;
    };
    let unlink = |e: usize, c: usize, head: &mut [u32], next: &mut [u32], prev: &mut [u32]| {
        if prev[e] != NIL {
            next[prev[e] as usize] = next[e];
        } else {
            head[c] = next[e];
        }
        if next[e] != NIL {
            prev[next[e] as usize] = prev[e];
        }
    };
    for e in (0..m).rev() {
        push(e, count[e], &mut head, &mut next, &mut prev);
    }
    let mut hit = vec![false; np];
    let mut unhit = np;
    let mut cur = top;
    let mut chosen = Vec::new();
    while unhit > 0 {
        while cur > 0 && head[cur] == NIL {
            cur -= 1;
        }
        if cur == 0 {
            break;
        }
        let e = head[cur] as usize;
        unlink(e, cur, &mut head, &mut next, &mut prev);
        alive[e] = false;
        if !usable(e) {
            continue;
        }
        chosen.push(e);
        for &p in &el_pairs[el_off[e]..el_off[e + 1]] {
            let p = p as usize;
            if hit[p] {
                continue;
            }
            hit[p] = true;
            unhit -= 1;
            for &f in &pair_el[pair_off[p]..pair_off[p + 1]] {
                let f = f as usize;
                if alive[f] {
                    unlink(f, count[f], &mut head, &mut next, &mut prev);
                    count[f] -= 1;
                    push(f, count[f], &mut head, &mut next, &mut prev);
                }
            }
        }
    }
    let unresolved = (0..np)
        .filter(|&p| !hit[p])
        .map(|p| (pair_of[p].0 as usize, pair_of[p].1 as usize))
        .collect();
    GreedyOutcome { chosen, unresolved }
}

//! The same greedy heuristic as [`greedy_hitting_set`](super::greedy_hitting_set), computed by
//! partition refinement and lazy evaluation instead of an explicit pair list, for instances
//! whose Hitting Set form is too large to build (hundreds of polygons and more).

use super::greedy_bucket::GreedyOutcome;
use super::instance::DiscriminatingSet;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Greedy region basis by partition refinement (Jia & Erdmann 1994, §3.4, the heuristic "that
/// selects at each step a region discriminating the most remaining pairs of polygons").
///
/// The subsets not yet told apart form classes of equal signature; the number of remaining
/// pairs an element hits is `Σ_classes a·(|class| − a)` with `a` the number of its subsets in
/// the class, computed in `O(|C_e|)`. Counts only fall as classes split, so a stored count is an
/// upper bound and a max-heap with lazy re-evaluation finds the true maximum: pop, recompute,
/// take it if it still beats the next stored bound. Ties go to the lowest element index, so the
/// result is canonical. `usable(e)` is asked once, when `e` is about to be taken; unusable
/// elements are dropped. Memory is `O(n + m)`.
///
/// ```
/// use tabletop::sensing::sampling::{greedy_partition, DiscriminatingSet};
/// let inst = DiscriminatingSet::from_columns(4, vec![vec![0, 2], vec![1, 2]]);
/// let g = greedy_partition(&inst, |_| true);
/// assert_eq!(g.chosen, vec![0, 1]);
/// ```
pub fn greedy_partition(
    inst: &DiscriminatingSet,
    mut usable: impl FnMut(usize) -> bool,
) -> GreedyOutcome {
    let n = inst.subsets();
    let m = inst.elements();
    let mut class_of = vec![0u32; n];
    let mut class_size: Vec<u64> = vec![n as u64];
    let mut remaining: u64 = (n as u64) * (n as u64).saturating_sub(1) / 2;
    let mut heap: BinaryHeap<(u64, Reverse<u32>)> = (0..m)
        .map(|e| (inst.pairs_split(e), Reverse(e as u32)))
        .filter(|&(c, _)| c > 0)
        .collect();
    // Scratch: per class, how many of the element's subsets fall in it.
    let mut tally: Vec<u64> = vec![0];
    let mut touched: Vec<u32> = Vec::new();
    let mut chosen = Vec::new();
    let fresh_count = |e: usize,
                       class_of: &[u32],
                       class_size: &[u64],
                       tally: &mut Vec<u64>,
                       touched: &mut Vec<u32>|
     -> u64 {
        touched.clear();
        for &s in inst.col(e) {
            let c = class_of[s as usize];
            if tally[c as usize] == 0 {
                touched.push(c);
            }
            tally[c as usize] += 1;
        }
        let mut total = 0;
        for &c in touched.iter() {
            let a = tally[c as usize];
            total += a * (class_size[c as usize] - a);
        }
        total
    };
    while remaining > 0 {
        let Some((stored, Reverse(e))) = heap.pop() else {
            break;
        };
        let e = e as usize;
        let fresh = fresh_count(e, &class_of, &class_size, &mut tally, &mut touched);
        let beats_next = heap
            .peek()
            .is_none_or(|&(c, Reverse(f))| (fresh, Reverse(e as u32)) > (c, Reverse(f)));
        if fresh == 0 || (fresh < stored && !beats_next) {
            for &c in &touched {
                tally[c as usize] = 0;
            }
            if fresh > 0 {
                heap.push((fresh, Reverse(e as u32)));
            }
            continue;
        }
        if !usable(e) {
            for &c in &touched {
                tally[c as usize] = 0;
            }
            continue;
        }
        chosen.push(e);
        remaining -= fresh;
        // Split every touched class: the element's subsets move to a new class.
        let mut new_id = vec![u32::MAX; 0];
        for &c in &touched {
            let a = tally[c as usize];
            if a < class_size[c as usize] {
                new_id.push(class_size.len() as u32);
                class_size[c as usize] -= a;
                class_size.push(a);
                tally.push(0);
            } else {
                new_id.push(c);
            }
        }
        for &s in inst.col(e) {
            let c = class_of[s as usize];
            let k = touched.iter().position(|&t| t == c).expect("touched");
            class_of[s as usize] = new_id[k];
        }
        for &c in &touched {
            tally[c as usize] = 0;
        }
    }
    let mut unresolved = Vec::new();
    if remaining > 0 {
        for i in 0..n {
            for j in i + 1..n {
                if class_of[i] == class_of[j] {
                    unresolved.push((i, j));
                }
            }
        }
    }
    GreedyOutcome { chosen, unresolved }
}

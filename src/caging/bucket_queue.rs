//! A monotone priority queue for the minimax search: coarse buckets by value, exact order within
//! the bucket being drained.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A min-priority queue of `(key, value)` for keys that never fall below the last key popped
/// (true of Fig. 7's search, whose level never decreases). Keys are non-negative `f64` as bit
/// patterns (which keeps their order). Entries go into one of `B` buckets by value in
/// `[0, max_key]`; only the bucket being drained is kept as a binary heap, so pops are exact and
/// cheap, and pushes to later buckets are O(1).
#[derive(Debug)]
pub(crate) struct BucketQueue {
    buckets: Vec<Vec<(u64, u32)>>,
    scale: f64,
    current: usize,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

impl BucketQueue {
    /// A queue for keys in `[0, max_key]` (larger keys share the last bucket) with `count`
    /// buckets.
    pub(crate) fn new(max_key: f64, count: usize) -> Self {
        let count = count.max(1);
        let scale = if max_key > 0.0 && max_key.is_finite() {
            count as f64 / max_key
        } else {
            0.0
        };
        BucketQueue {
            buckets: (0..count).map(|_| Vec::new()).collect(),
            scale,
            current: 0,
            heap: BinaryHeap::new(),
        }
    }

    #[inline]
    fn index(&self, key: u64) -> usize {
        let b = (f64::from_bits(key) * self.scale) as usize;
        b.min(self.buckets.len() - 1)
    }

    /// Pushes an entry whose key is at least the last key popped.
    #[inline]
    pub(crate) fn push(&mut self, key: u64, value: u32) {
        let b = self.index(key);
        if b <= self.current {
            self.heap.push(Reverse((key, value)));
        } else {
            self.buckets[b].push((key, value));
        }
    }

    /// Removes and returns an entry of smallest key.
    pub(crate) fn pop(&mut self) -> Option<(u64, u32)> {
        while self.heap.is_empty() {
            if self.current + 1 >= self.buckets.len() {
                return None;
            }
            self.current += 1;
            let items = std::mem::take(&mut self.buckets[self.current]);
            self.heap = items.into_iter().map(Reverse).collect();
        }
        self.heap.pop().map(|Reverse(e)| e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn pops_in_the_order_of_a_binary_heap() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut q = BucketQueue::new(100.0, 64);
        let mut binary = BinaryHeap::new();
        let mut last = 0.0f64;
        for _ in 0..20_000 {
            if rng.random_bool(0.6) {
                // Some keys beyond max_key, to exercise the last bucket.
                let k = last + rng.random_range(0.0..20.0f64).powi(2) / 3.0;
                q.push(k.to_bits(), 0);
                binary.push(Reverse(k.to_bits()));
            } else {
                let a = q.pop().map(|e| e.0);
                let b = binary.pop().map(|e| e.0);
                assert_eq!(a, b);
                if let Some(k) = a {
                    last = f64::from_bits(k);
                }
            }
        }
    }
}

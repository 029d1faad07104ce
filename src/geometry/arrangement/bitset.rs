//! A fixed-width bitset: the set of polygons that contain a face.

/// A set of polygon indices `0..width`, stored as 64-bit words. All sets built for one
/// arrangement have the same width, so equality and hashing compare the polygons only.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PolySet {
    words: Vec<u64>,
}

impl PolySet {
    /// The empty set over `width` polygons.
    pub fn new(width: usize) -> PolySet {
        PolySet {
            words: vec![0; width.div_ceil(64)],
        }
    }

    /// The set of the listed polygons.
    pub fn from_indices(width: usize, items: impl IntoIterator<Item = usize>) -> PolySet {
        let mut s = PolySet::new(width);
        for i in items {
            s.insert(i);
        }
        s
    }

    /// Adds polygon `i`.
    #[inline]
    pub fn insert(&mut self, i: usize) {
        self.words[i / 64] |= 1 << (i % 64);
    }

    /// Removes polygon `i`.
    #[inline]
    pub fn remove(&mut self, i: usize) {
        self.words[i / 64] &= !(1 << (i % 64));
    }

    /// Flips membership of polygon `i` (crossing its boundary).
    #[inline]
    pub fn toggle(&mut self, i: usize) {
        self.words[i / 64] ^= 1 << (i % 64);
    }

    /// Whether polygon `i` is in the set.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.words
            .get(i / 64)
            .is_some_and(|w| (w >> (i % 64)) & 1 == 1)
    }

    /// Number of polygons in the set.
    pub fn len(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// The polygons in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words.iter().enumerate().flat_map(|(k, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let b = w.trailing_zeros() as usize;
                w &= w - 1;
                Some(k * 64 + b)
            })
        })
    }

    /// The underlying words (bit `i % 64` of word `i / 64` is polygon `i`).
    pub fn words(&self) -> &[u64] {
        &self.words
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_operations_match_a_vec_of_bools() {
        let width = 200;
        let mut s = PolySet::new(width);
        let mut oracle = vec![false; width];
        let mut x = 12345u64;
        for _ in 0..2000 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let i = (x >> 33) as usize % width;
            match (x >> 20) % 3 {
                0 => {
                    s.insert(i);
                    oracle[i] = true;
                }
                1 => {
                    s.remove(i);
                    oracle[i] = false;
                }
                _ => {
                    s.toggle(i);
                    oracle[i] = !oracle[i];
                }
            }
        }
        let expect: Vec<usize> = (0..width).filter(|&i| oracle[i]).collect();
        assert_eq!(s.iter().collect::<Vec<_>>(), expect);
        assert_eq!(s.len(), expect.len());
        assert!((0..width).all(|i| s.contains(i) == oracle[i]));
        assert_eq!(PolySet::from_indices(width, expect.iter().copied()), s);
    }
}

//! The best-first heap entry that every open list of the crate built on `BinaryHeap`
//! uses (the generic searches, the grid searcher's binary heap, the LPA*/D* Lite queue).
//!
//! `BinaryHeap` is a max-heap and `f64` has no total order, so each search used to write
//! its own entry type with a reversed `Ord` over `total_cmp`. Here the order is stated
//! once: an entry's key is a tuple compared lexicographically, [`Total`] makes an `f64`
//! a key component, `Reverse` flips one component (a larger `g` first), and
//! [`MinFirst`] turns the max-heap into a min-heap on the key.

use std::cmp::{Ordering, Reverse};

/// An `f64` ordered by [`f64::total_cmp`]: the usual order on the finite, non-negative
/// costs the searches store (they reject NaN and negative costs before pushing).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Total(pub(crate) f64);

impl PartialEq for Total {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Total {}
impl PartialOrd for Total {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Total {
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// A heap entry that `BinaryHeap` pops smallest `key` first; `value` rides along and is
/// not compared (entries with equal keys are equal).
#[derive(Clone, Copy, Debug)]
pub(crate) struct MinFirst<K, V = ()> {
    pub(crate) key: K,
    pub(crate) value: V,
}

impl<K: Ord, V> PartialEq for MinFirst<K, V> {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}
impl<K: Ord, V> Eq for MinFirst<K, V> {}
impl<K: Ord, V> PartialOrd for MinFirst<K, V> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<K: Ord, V> Ord for MinFirst<K, V> {
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        other.key.cmp(&self.key)
    }
}

/// The key of the A*-style searches: smaller `f`, then larger `g` (the deeper node, which
/// reaches the goal sooner among equal `f`), then the smaller tie-breaker `T` (insertion
/// number or cell).
pub(crate) type FgKey<T> = (Total, Reverse<Total>, T);

impl<T, V> MinFirst<FgKey<T>, V> {
    /// The entry of a node with total estimate `f` and cost so far `g`.
    #[inline(always)]
    pub(crate) fn fg(f: f64, g: f64, tie: T, value: V) -> Self {
        Self {
            key: (Total(f), Reverse(Total(g)), tie),
            value,
        }
    }

    /// The entry's `g` (for the stale-entry check).
    #[inline(always)]
    pub(crate) fn g(&self) -> f64 {
        (self.key.1).0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BinaryHeap;

    /// The heap pops in the order of the definition: smallest f, then largest g, then
    /// smallest tie; equal keys compare equal whatever their values.
    #[test]
    fn pops_smallest_f_then_largest_g_then_smallest_tie() {
        let entries = [
            (2.0, 1.0, 0u32),
            (1.0, 0.0, 5),
            (1.0, 0.5, 7),
            (1.0, 0.5, 3),
            (0.0, 0.0, 9),
            (f64::INFINITY, 0.0, 1),
            (1.0, 1.0, 8),
        ];
        let mut heap: BinaryHeap<_> = entries
            .iter()
            .map(|&(f, g, t)| MinFirst::fg(f, g, t, ()))
            .collect();
        let popped: Vec<u32> = std::iter::from_fn(|| heap.pop().map(|e| e.key.2)).collect();
        assert_eq!(popped, [9, 8, 3, 7, 5, 0, 1]);
        assert_eq!(
            MinFirst::fg(1.0, 2.0, 3u8, 'a'),
            MinFirst::fg(1.0, 2.0, 3, 'b')
        );
        assert_eq!(MinFirst::fg(1.0, 2.5, 3u8, ()).g(), 2.5);
        // −0 and +0 are different keys under total_cmp (−0 first); the searches never
        // produce −0 (sums of non-negative costs starting from +0).
        assert!(Total(-0.0) < Total(0.0));
    }
}

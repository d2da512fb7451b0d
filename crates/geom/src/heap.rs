//! The best-first heap entry of piano's searches: floating-point keys with a total order
//! and a stated tie rule, for `std::collections::BinaryHeap`.
//!
//! `BinaryHeap` is a max-heap and `f64` has no total order, so every best-first search
//! would otherwise write its own entry type with a reversed `Ord` over `total_cmp` (and
//! each would pick its own tie rule). Here the order is stated once:
//!
//! * an entry's key is a value compared by `Ord`, usually a tuple (lexicographic);
//! * [`TotalF64`] makes an `f64` a key component, ordered by [`f64::total_cmp`];
//! * `std::cmp::Reverse` flips one component (a larger `g` first);
//! * [`MinFirst`] turns the max-heap into a min-heap on the key, carrying a value that is
//!   not compared;
//! * [`FgKey`] / [`MinFirst::fg`] is the A* order: smallest `f`, then largest `g`, then
//!   the smallest tie-breaker.
//!
//! # Example
//! ```
//! use piano_geom::heap::MinFirst;
//! use std::collections::BinaryHeap;
//!
//! let mut open = BinaryHeap::new();
//! open.push(MinFirst::fg(2.0, 1.0, 7u32, "far"));
//! open.push(MinFirst::fg(1.5, 0.5, 3u32, "shallow"));
//! open.push(MinFirst::fg(1.5, 1.0, 9u32, "deep"));
//! // Equal f: the deeper node (larger g) first.
//! assert_eq!(open.pop().unwrap().value, "deep");
//! assert_eq!(open.pop().unwrap().value, "shallow");
//! assert_eq!(open.pop().unwrap().g(), 1.0);
//! ```

use std::cmp::{Ordering, Reverse};

/// An `f64` ordered by [`f64::total_cmp`]: the usual order on finite numbers and
/// infinities, with `-0 < +0` and NaNs at the ends. Searches store costs that they have
/// checked to be non-negative and not NaN, where this is the order of the numbers.
#[derive(Clone, Copy, Debug)]
pub struct TotalF64(pub f64);

impl PartialEq for TotalF64 {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for TotalF64 {}
impl PartialOrd for TotalF64 {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for TotalF64 {
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// A heap entry that `BinaryHeap` pops smallest `key` first; `value` rides along and is
/// not compared (entries with equal keys are equal whatever their values, so the key must
/// hold the tie-breaker that makes pops deterministic).
#[derive(Clone, Copy, Debug)]
pub struct MinFirst<K, V = ()> {
    /// What the heap orders by (smallest first).
    pub key: K,
    /// The payload, not compared.
    pub value: V,
}

impl<K, V> MinFirst<K, V> {
    /// The entry of `value` under `key`.
    #[inline(always)]
    pub fn new(key: K, value: V) -> Self {
        Self { key, value }
    }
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
/// reaches the goal sooner among equal `f`), then the smaller tie-breaker `T` (an
/// insertion number or a node index).
pub type FgKey<T> = (TotalF64, Reverse<TotalF64>, T);

impl<T, V> MinFirst<FgKey<T>, V> {
    /// The entry of a node with total estimate `f` and cost so far `g`.
    #[inline(always)]
    pub fn fg(f: f64, g: f64, tie: T, value: V) -> Self {
        Self {
            key: (TotalF64(f), Reverse(TotalF64(g)), tie),
            value,
        }
    }

    /// The entry's `f`.
    #[inline(always)]
    pub fn f(&self) -> f64 {
        self.key.0.0
    }

    /// The entry's `g` (for the stale-entry check).
    #[inline(always)]
    pub fn g(&self) -> f64 {
        (self.key.1).0.0
    }

    /// The entry's tie-breaker.
    #[inline(always)]
    pub fn tie(&self) -> &T {
        &self.key.2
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
        let popped: Vec<u32> = std::iter::from_fn(|| heap.pop().map(|e| *e.tie())).collect();
        assert_eq!(popped, [9, 8, 3, 7, 5, 0, 1]);
        assert_eq!(
            MinFirst::fg(1.0, 2.0, 3u8, 'a'),
            MinFirst::fg(1.0, 2.0, 3, 'b')
        );
        let e = MinFirst::fg(1.5, 2.5, 3u8, ());
        assert_eq!((e.f(), e.g(), *e.tie()), (1.5, 2.5, 3));
        // −0 and +0 are different keys under total_cmp (−0 first); the searches never
        // produce −0 (sums of non-negative costs starting from +0).
        assert!(TotalF64(-0.0) < TotalF64(0.0));
    }

    /// Any `Ord` key works, with `MinFirst::new`: a plain tuple pops lexicographically.
    #[test]
    fn any_ord_key_pops_smallest_first() {
        let mut heap = BinaryHeap::new();
        for (k, v) in [((2, 0), 'c'), ((1, 5), 'b'), ((1, 2), 'a'), ((3, 0), 'd')] {
            heap.push(MinFirst::new(k, v));
        }
        let popped: String = std::iter::from_fn(|| heap.pop().map(|e| e.value)).collect();
        assert_eq!(popped, "abcd");
    }
}

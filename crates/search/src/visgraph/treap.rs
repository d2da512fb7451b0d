//! The balanced search tree of the rotational sweep: a treap (Seidel and Aragon 1996)
//! of edge indices, ordered by a comparator supplied with each operation, because the
//! order of the edges cut by the sweep ray depends on the sweep's centre, not on the
//! keys alone. Operations are split and merge by a monotone predicate, O(log n) expected
//! for n keys; the priorities come from a fixed SplitMix64 stream, so the shape (and
//! every run) is reproducible.

use std::cmp::Ordering;

/// A treap of edge indices ordered by a comparator, with split/merge by predicate.
pub(super) struct Treap {
    key: Vec<usize>,
    prio: Vec<u64>,
    left: Vec<u32>,
    right: Vec<u32>,
    root: u32,
    counter: u64,
}

const NIL: u32 = u32::MAX;

impl Treap {
    pub(super) fn new() -> Self {
        Self {
            key: Vec::new(),
            prio: Vec::new(),
            left: Vec::new(),
            right: Vec::new(),
            root: NIL,
            counter: 0x9E37_79B9_7F4A_7C15,
        }
    }

    fn node(&mut self, key: usize) -> u32 {
        // SplitMix64 on a counter: deterministic, well-spread priorities.
        self.counter = self.counter.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.counter;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        self.key.push(key);
        self.prio.push(z ^ (z >> 31));
        self.left.push(NIL);
        self.right.push(NIL);
        (self.key.len() - 1) as u32
    }

    /// Splits `t` into (nodes with `goes_left(key)`, the rest); `goes_left` must be
    /// monotone in tree order (true then false).
    fn split(&mut self, t: u32, goes_left: &mut dyn FnMut(usize) -> bool) -> (u32, u32) {
        if t == NIL {
            return (NIL, NIL);
        }
        let ti = t as usize;
        if goes_left(self.key[ti]) {
            let (a, b) = self.split(self.right[ti], goes_left);
            self.right[ti] = a;
            (t, b)
        } else {
            let (a, b) = self.split(self.left[ti], goes_left);
            self.left[ti] = b;
            (a, t)
        }
    }

    fn merge(&mut self, a: u32, b: u32) -> u32 {
        if a == NIL {
            return b;
        }
        if b == NIL {
            return a;
        }
        if self.prio[a as usize] > self.prio[b as usize] {
            let r = self.merge(self.right[a as usize], b);
            self.right[a as usize] = r;
            a
        } else {
            let l = self.merge(a, self.left[b as usize]);
            self.left[b as usize] = l;
            b
        }
    }

    fn first(&self, mut t: u32) -> Option<usize> {
        if t == NIL {
            return None;
        }
        while self.left[t as usize] != NIL {
            t = self.left[t as usize];
        }
        Some(self.key[t as usize])
    }

    /// Inserts `key` at its place under `less` (a total order on the keys).
    pub(super) fn insert(&mut self, key: usize, less: &mut dyn FnMut(usize, usize) -> Ordering) {
        let n = self.node(key);
        let root = self.root;
        let (a, b) = self.split(root, &mut |k| less(k, key) == Ordering::Less);
        let m = self.merge(a, n);
        self.root = self.merge(m, b);
    }

    /// Removes `key`; nothing changes when it is absent. `cmp` must order the stored
    /// keys as they were ordered when inserted.
    pub(super) fn remove(&mut self, key: usize, cmp: &mut dyn FnMut(usize, usize) -> Ordering) {
        let root = self.root;
        let (a, rest) = self.split(root, &mut |k| cmp(k, key) == Ordering::Less);
        let (mid, c) = self.split(rest, &mut |k| cmp(k, key) != Ordering::Greater);
        // `mid` holds the keys equal to `key` under the comparator: only `key` itself,
        // since ties are broken by edge index.
        let mid = if mid != NIL && self.key[mid as usize] == key {
            let (l, r) = (self.left[mid as usize], self.right[mid as usize]);
            self.merge(l, r)
        } else {
            mid
        };
        let m = self.merge(a, mid);
        self.root = self.merge(m, c);
    }

    /// The smallest key, `None` for an empty treap.
    pub(super) fn min(&self) -> Option<usize> {
        self.first(self.root)
    }

    /// The first key for which `beyond` holds (monotone: false then true).
    pub(super) fn first_where(&mut self, beyond: &mut dyn FnMut(usize) -> bool) -> Option<usize> {
        let root = self.root;
        let (a, b) = self.split(root, &mut |k| !beyond(k));
        let r = self.first(b);
        self.root = self.merge(a, b);
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Treap {
        /// The keys in tree order.
        fn keys(&self) -> Vec<usize> {
            fn walk(t: &Treap, n: u32, out: &mut Vec<usize>) {
                if n != NIL {
                    walk(t, t.left[n as usize], out);
                    out.push(t.key[n as usize]);
                    walk(t, t.right[n as usize], out);
                }
            }
            let mut out = Vec::new();
            walk(self, self.root, &mut out);
            out
        }

        /// The number of nodes on the longest root-to-leaf path.
        fn depth(&self) -> usize {
            fn d(t: &Treap, n: u32) -> usize {
                if n == NIL {
                    0
                } else {
                    1 + d(t, t.left[n as usize]).max(d(t, t.right[n as usize]))
                }
            }
            d(self, self.root)
        }

        /// Whether every node's priority is at least its children's (the heap property).
        fn heap_ordered(&self) -> bool {
            (0..self.key.len()).all(|n| {
                [self.left[n], self.right[n]]
                    .iter()
                    .all(|&c| c == NIL || self.prio[c as usize] <= self.prio[n])
            })
        }
    }

    /// Random inserts and removes under an order that is not the key order (a value per
    /// key, ties by key, as the sweep breaks them by edge index): the treap stays sorted
    /// and heap-ordered, and `min` and `first_where` agree with a sorted vector.
    #[test]
    fn agrees_with_a_sorted_vector() {
        let mut next = crate::testutil::lcg(11);
        let values: Vec<u64> = (0..300).map(|_| next() % 50).collect();
        let mut cmp = |a: usize, b: usize| values[a].cmp(&values[b]).then(a.cmp(&b));
        let mut tree = Treap::new();
        let mut reference: Vec<usize> = Vec::new();
        for step in 0..3000 {
            let k = (next() % 300) as usize;
            if reference.contains(&k) {
                tree.remove(k, &mut cmp);
                reference.retain(|&r| r != k);
            } else {
                tree.insert(k, &mut cmp);
                reference.push(k);
            }
            reference.sort_by(|&a, &b| cmp(a, b));
            if step % 97 == 0 {
                assert_eq!(tree.keys(), reference, "step {step}");
                assert!(tree.heap_ordered(), "step {step}");
            }
            assert_eq!(tree.min(), reference.first().copied());
            let bound = next() % 50;
            let want = reference.iter().copied().find(|&r| values[r] >= bound);
            assert_eq!(tree.first_where(&mut |r| values[r] >= bound), want);
        }
        assert_eq!(tree.keys(), reference);
    }

    #[test]
    fn removing_an_absent_key_changes_nothing() {
        let mut cmp = |a: usize, b: usize| a.cmp(&b);
        let mut tree = Treap::new();
        assert_eq!(tree.min(), None);
        tree.remove(3, &mut cmp);
        for k in [5, 1, 9] {
            tree.insert(k, &mut cmp);
        }
        tree.remove(4, &mut cmp);
        assert_eq!(tree.keys(), [1, 5, 9]);
        assert_eq!(tree.first_where(&mut |k| k > 9), None);
    }

    /// Keys inserted in sorted order (the worst case of an unbalanced tree: depth n)
    /// give a logarithmic depth. For 10 000 keys the expected height of a random treap
    /// is about 4.3·ln n ≈ 40 (that of a random binary search tree, Devroye 1986); these
    /// fixed priorities give 30, and the bound 60 still fails any unbalanced tree.
    #[test]
    fn sorted_inserts_stay_shallow() {
        let mut cmp = |a: usize, b: usize| a.cmp(&b);
        let mut tree = Treap::new();
        for k in 0..10_000 {
            tree.insert(k, &mut cmp);
        }
        assert!(tree.depth() <= 60, "depth {}", tree.depth());
        assert_eq!(tree.keys(), (0..10_000).collect::<Vec<_>>());
    }
}

//! The open lists of the grid searches.
//!
//! * `BinaryHeap<Open>`: any keys (weighted A*, inconsistent heuristics); smallest `f`,
//!   then largest `g`.
//! * [`BucketRing`]: A* and Dijkstra with a consistent heuristic on a grid, where every
//!   key in the open list lies within `2·√2` of the smallest (see its docs).
//! * [`RadixHeap`]: monotone keys without a bound on their spread (jump point search,
//!   whose jumps can be long).

use piano_geom::heap::{FgKey, MinFirst};
use std::collections::BinaryHeap;

/// An open-list entry of the grid searches; `BinaryHeap` pops the smallest `f`, then the
/// largest `g`, then the smaller cell.
pub(crate) type Open = MinFirst<FgKey<u32>>;

/// An open list of the grid searches: `pop` returns the entry's `g` (for the stale
/// check; the radix heap returns −∞ and relies on the closed stamps) and the cell.
pub(crate) trait OpenList {
    fn push(&mut self, f: f64, g: f64, cell: u32);
    fn pop(&mut self) -> Option<(f64, u32)>;
}

impl OpenList for BinaryHeap<Open> {
    #[inline(always)]
    fn push(&mut self, f: f64, g: f64, cell: u32) {
        BinaryHeap::push(self, Open::fg(f, g, cell, ()));
    }
    #[inline(always)]
    fn pop(&mut self) -> Option<(f64, u32)> {
        BinaryHeap::pop(self).map(|o| (o.g(), o.key.2))
    }
}

/// A radix heap (Ahuja, Mehlhorn, Orlin, Tarjan 1990) on the bit patterns of
/// non-negative `f64` keys, which order like the numbers. It needs monotone keys (no key
/// below the last one popped), which a consistent heuristic guarantees up to rounding;
/// a key one rounding step below the last popped one is raised to it. Pushes are O(1),
/// pops amortised O(log C) over 64 buckets (bucket `i > 0` holds the keys whose highest
/// bit differing from the last popped key is bit `i − 1`; the sign bit never differs);
/// among equal keys the last pushed pops first (LIFO), which favours the deeper node like
/// the binary heap's larger-g rule.
///
/// An entry whose cell was later reached more cheaply is popped after the cheaper entry
/// (its key is larger, or equal and pushed earlier), when the cell is already closed, so
/// the closed stamps alone discard it.
#[derive(Clone, Debug)]
pub(crate) struct RadixHeap {
    last: u64,
    /// Bit i set: bucket i is not empty (bucket 0 is `current`).
    occupied: u64,
    /// The entries whose key equals `last`, popped last-in first-out.
    current: Vec<u32>,
    buckets: [Vec<(u64, u32)>; 64],
}

impl Default for RadixHeap {
    fn default() -> Self {
        Self::new()
    }
}

impl RadixHeap {
    pub(crate) fn new() -> Self {
        Self {
            last: 0,
            occupied: 0,
            current: Vec::new(),
            buckets: std::array::from_fn(|_| Vec::new()),
        }
    }

    pub(crate) fn clear(&mut self) {
        self.current.clear();
        let mut occ = self.occupied;
        while occ != 0 {
            let i = occ.trailing_zeros() as usize;
            self.buckets[i].clear();
            occ &= occ - 1;
        }
        self.occupied = 0;
        self.last = 0;
    }

    #[inline(always)]
    fn bucket(last: u64, key: u64) -> usize {
        (64 - (key ^ last).leading_zeros()) as usize
    }

    /// Refills `current` from the lowest non-empty bucket; false when the heap is empty.
    #[inline(never)]
    fn refill(&mut self) -> bool {
        if self.occupied == 0 {
            return false;
        }
        let i = self.occupied.trailing_zeros() as usize;
        self.occupied &= !(1u64 << i);
        let mut moved = std::mem::take(&mut self.buckets[i]);
        let min = moved.iter().map(|e| e.0).min().expect("non-empty bucket");
        self.last = min;
        // Keep the push order within each target bucket (stable LIFO among equals).
        for &(key, cell) in &moved {
            if key == min {
                self.current.push(cell);
            } else {
                let b = Self::bucket(min, key);
                self.buckets[b].push((key, cell));
                self.occupied |= 1u64 << b;
            }
        }
        moved.clear();
        self.buckets[i] = moved;
        true
    }
}

impl OpenList for RadixHeap {
    #[inline(always)]
    fn push(&mut self, f: f64, _g: f64, cell: u32) {
        let key = f.to_bits();
        if key <= self.last {
            self.current.push(cell);
        } else {
            let b = Self::bucket(self.last, key);
            self.buckets[b].push((key, cell));
            self.occupied |= 1u64 << b;
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<(f64, u32)> {
        if self.current.is_empty() && !self.refill() {
            return None;
        }
        self.current.pop().map(|cell| (f64::NEG_INFINITY, cell))
    }
}

/// Buckets per unit of `f` in a [`BucketRing`].
const SCALE: f64 = 16.0;
/// Buckets in a [`BucketRing`]; the ring spans `RING / SCALE` = 4 units of `f`.
const RING: u64 = 64;
/// 2^52: adding it to a non-negative `f64` below 2^52 leaves the value rounded to an
/// integer in the low mantissa bits.
const ROUND: f64 = 4_503_599_627_370_496.0;

/// A bucket queue for A* and Dijkstra on grids with a consistent heuristic, exact in
/// its order: `f` is cut into buckets of width 1/16, held in a ring of 64 buckets (4
/// units of `f`); the bucket being popped is kept sorted.
///
/// It relies on a property of grid search with a consistent heuristic that is also
/// 1-Lipschitz (octile, Euclidean, Manhattan on 4-connected grids, zero): a child's `f`
/// exceeds its parent's by at most twice the step cost, so every key in the open list
/// lies within `2·√2 < 4` of the smallest one and the ring never wraps onto itself.
/// Keys beyond the ring are nevertheless handled exactly (they wait in a side list that
/// is merged in when the ring reaches them), so the order is exact in every case.
///
/// Pushes are O(1) (an append), except into the bucket being popped (a binary-search
/// insertion into a short sorted run); a pop is O(1) until the bucket empties, then the
/// next non-empty bucket is found with one bit scan and sorted. Compared with a radix
/// heap on the `f64` bit patterns, entries are never redistributed (the radix heap moved
/// each entry through several buckets, about 40 % of A*'s time on the maze map).
/// Among equal keys the last pushed pops first (LIFO), favouring the deeper node.
///
/// Keys below the last popped one by a rounding error are popped next, as the radix
/// heap raised them to it.
#[derive(Clone, Debug)]
pub(crate) struct BucketRing {
    /// The absolute index ([`BucketRing::index`]) of the bucket being popped.
    base: u64,
    /// The entries of bucket `base` as `(f bits, cell)`, sorted by decreasing key with
    /// equal keys in push order, so `pop` from the end gives the smallest key and, among
    /// equals, the last pushed.
    current: Vec<(u64, u32)>,
    /// Bucket `i mod RING` holds the entries of absolute index `i`, for
    /// `base < i < base + RING`, in push order.
    buckets: Vec<Vec<(u64, u32)>>,
    /// Bit `j` set: `buckets[j]` is not empty.
    occupied: u64,
    /// Entries at `base + RING` or beyond (empty in grid search, see above).
    far: Vec<(u64, u32)>,
}

impl Default for BucketRing {
    fn default() -> Self {
        Self::new()
    }
}

impl BucketRing {
    pub(crate) fn new() -> Self {
        Self {
            base: 0,
            current: Vec::new(),
            buckets: vec![Vec::new(); RING as usize],
            occupied: 0,
            far: Vec::new(),
        }
    }

    pub(crate) fn clear(&mut self) {
        self.current.clear();
        let mut occ = self.occupied;
        while occ != 0 {
            self.buckets[occ.trailing_zeros() as usize].clear();
            occ &= occ - 1;
        }
        self.occupied = 0;
        self.far.clear();
        self.base = 0;
    }

    /// The bucket index of a key: `f·SCALE` rounded to an integer. Only monotonicity
    /// matters (a larger `f` never gets a smaller index), and it holds for every
    /// non-negative `f`: below 2^52 the index is the rounded value, above it the bit
    /// pattern, which grows with the value.
    #[inline(always)]
    fn index(f: f64) -> u64 {
        (f * SCALE + ROUND).to_bits() - ROUND.to_bits()
    }

    /// Inserts into `current`, keeping its order.
    #[inline(always)]
    fn insert_current(&mut self, key: u64, cell: u32) {
        match self.current.last() {
            Some(&(k, _)) if k < key => {
                let at = self.current.partition_point(|e| e.0 >= key);
                self.current.insert(at, (key, cell));
            }
            _ => self.current.push((key, cell)),
        }
    }

    /// Moves on to the next non-empty bucket: makes it `current` and sorts it; false
    /// when the queue is empty.
    #[inline(never)]
    fn refill(&mut self) -> bool {
        debug_assert!(self.current.is_empty());
        let mut next = if self.occupied != 0 {
            let from = (self.base + 1) % RING;
            self.base + 1 + self.occupied.rotate_right(from as u32).trailing_zeros() as u64
        } else if self.far.is_empty() {
            return false;
        } else {
            u64::MAX
        };
        if !self.far.is_empty() {
            let far_min = self
                .far
                .iter()
                .map(|e| Self::index(f64::from_bits(e.0)))
                .min();
            next = next.min(far_min.expect("non-empty"));
            let mut k = 0;
            while k < self.far.len() {
                let e = self.far[k];
                let i = Self::index(f64::from_bits(e.0));
                if i < next + RING {
                    self.far.swap_remove(k);
                    let j = i % RING;
                    self.buckets[j as usize].push(e);
                    self.occupied |= 1 << j;
                } else {
                    k += 1;
                }
            }
        }
        self.base = next;
        let j = next % RING;
        self.occupied &= !(1 << j);
        std::mem::swap(&mut self.current, &mut self.buckets[j as usize]);
        if self.current.len() > 1 {
            // Stable: equal keys stay in push order.
            self.current.sort_by_key(|e| std::cmp::Reverse(e.0));
        }
        true
    }
}

impl OpenList for BucketRing {
    #[inline(always)]
    fn push(&mut self, f: f64, _g: f64, cell: u32) {
        let key = f.to_bits();
        let i = Self::index(f);
        if i <= self.base {
            self.insert_current(key, cell);
        } else if i - self.base < RING {
            let j = i % RING;
            self.buckets[j as usize].push((key, cell));
            self.occupied |= 1 << j;
        } else {
            self.far.push((key, cell));
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<(f64, u32)> {
        if let Some((_, cell)) = self.current.pop() {
            return Some((f64::NEG_INFINITY, cell));
        }
        if !self.refill() {
            return None;
        }
        self.current
            .pop()
            .map(|(_, cell)| (f64::NEG_INFINITY, cell))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pops everything, checking the order against the definition: smallest key first,
    /// among equal keys the last pushed.
    fn drain_in_order(q: &mut BucketRing, pushed: &mut Vec<(f64, u32, usize)>) {
        while let Some((_, cell)) = q.pop() {
            let best = pushed
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.0.total_cmp(&b.1.0).then(b.1.2.cmp(&a.1.2)))
                .map(|(i, _)| i)
                .expect("the queue returned more than was pushed");
            assert_eq!(pushed[best].1, cell, "popped out of order");
            pushed.swap_remove(best);
        }
        assert!(pushed.is_empty());
    }

    #[test]
    fn bucket_ring_pops_in_exact_order_with_lifo_ties() {
        let mut lcg = crate::testutil::lcg(7);
        let mut next = move || lcg() as u32;
        let mut q = BucketRing::new();
        for round in 0..20 {
            q.clear();
            let mut pushed = Vec::new();
            let mut floor = 0.0f64;
            // Monotone use as in A*: pushes at most 3 above the last popped key, some
            // equal to it, some far beyond the ring (every 10th round).
            for step in 0..400 {
                let k = next();
                let f = match k % 7 {
                    0 => floor,
                    1 if round % 10 == 0 => floor + 50.0 + (k % 100) as f64,
                    _ => floor + (k % 3000) as f64 / 1000.0,
                };
                pushed.push((f, step as u32, step));
                q.push(f, 0.0, step as u32);
                if k % 3 == 0 {
                    let (_, cell) = q.pop().expect("non-empty");
                    let best = pushed
                        .iter()
                        .enumerate()
                        .min_by(|a, b| a.1.0.total_cmp(&b.1.0).then(b.1.2.cmp(&a.1.2)))
                        .map(|(i, _)| i)
                        .unwrap();
                    assert_eq!(pushed[best].1, cell);
                    floor = pushed[best].0;
                    pushed.swap_remove(best);
                }
            }
            drain_in_order(&mut q, &mut pushed);
        }
    }

    #[test]
    fn bucket_ring_starts_far_from_zero() {
        let mut q = BucketRing::new();
        let mut pushed = vec![(1e6, 1, 0), (1e6 + 0.5, 2, 1), (3e9, 3, 2), (1e6, 4, 3)];
        for &(f, c, _) in &pushed {
            q.push(f, 0.0, c);
        }
        drain_in_order(&mut q, &mut pushed);
    }
}

//! The incremental search core shared by [LPA*](crate::lpa_star) and
//! [D* Lite](crate::dstar_lite) on 8-connected grids.
//!
//! Both keep, per cell, `g` (the distance found so far from the *source*) and `rhs` (the
//! one-step lookahead `min over neighbours s of c(u, s) + g(s)`) and a queue of the cells
//! where the two differ, ordered by the key `[min(g, rhs) + h(target, u) + k_m;
//! min(g, rhs)]`. LPA* is this core with the source at the start and the target at the
//! goal; D* Lite runs it backwards (source: the goal, target: the moving robot) and grows
//! `k_m` as the robot moves.
//!
//! # Why lengths are exact
//! Every length on the grid, every octile heuristic value and every `k_m` is `a + b√2`
//! with integers `a`, `b`, so the core stores them as such pairs ([`Oct`]) and compares
//! them exactly. With `f64` the termination test `top key < key(target)` decided ties by
//! rounding: on a straight diagonal the heuristic is exact, the first key components of
//! an inconsistent cell and of the target agree in exact arithmetic and differ by an ulp
//! in floating point, the search stopped early and left underestimated distances behind
//! (the robot of `piano grid --algo dstar-lite` then drove in circles). With exact keys
//! the second key component breaks the tie as the algorithm intends.

use crate::SearchError;
use crate::grid::{Grid, SQRT2, offset};
use piano_geom::heap::MinFirst;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A length `a + b√2` (`a` straight units, `b` diagonal units), compared exactly, or
/// infinity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Oct {
    a: i64,
    b: i64,
}

impl Oct {
    pub(crate) const ZERO: Oct = Oct { a: 0, b: 0 };
    pub(crate) const INF: Oct = Oct {
        a: i64::MAX,
        b: i64::MAX,
    };
    const STRAIGHT: Oct = Oct { a: 1, b: 0 };
    const DIAGONAL: Oct = Oct { a: 0, b: 1 };

    #[inline]
    pub(crate) fn is_inf(self) -> bool {
        self == Oct::INF
    }

    /// The octile distance between two cells `dx`, `dy` apart.
    #[inline]
    fn octile(dx: usize, dy: usize) -> Oct {
        let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
        Oct {
            a: (hi - lo) as i64,
            b: lo as i64,
        }
    }

    /// The nearest `f64` (∞ for [`Oct::INF`]).
    #[inline]
    pub(crate) fn to_f64(self) -> f64 {
        if self.is_inf() {
            f64::INFINITY
        } else {
            self.a as f64 + self.b as f64 * SQRT2
        }
    }

    #[inline]
    pub(crate) fn add(self, o: Oct) -> Oct {
        if self.is_inf() || o.is_inf() {
            Oct::INF
        } else {
            // Grids are at most MAX_CELLS cells, so sums of path lengths and of k_m stay
            // far below 2^62; saturate anyway rather than wrap.
            Oct {
                a: self.a.saturating_add(o.a),
                b: self.b.saturating_add(o.b),
            }
        }
    }
}

impl Ord for Oct {
    #[inline]
    fn cmp(&self, o: &Self) -> Ordering {
        match (self.is_inf(), o.is_inf()) {
            (true, true) => return Ordering::Equal,
            (true, false) => return Ordering::Greater,
            (false, true) => return Ordering::Less,
            (false, false) => {}
        }
        // Fast path: floating point decides unless the two values are within a margin
        // far above its rounding error (relative 1e-16 per operation).
        let (x, y) = (self.to_f64(), o.to_f64());
        let margin = 1e-9 + 1e-12 * (x.abs() + y.abs());
        if x > y + margin {
            return Ordering::Greater;
        }
        if x < y - margin {
            return Ordering::Less;
        }
        // Exactly: the sign of (a1 - a2) + (b1 - b2)√2 = p - q√2 with q = b2 - b1.
        let p = self.a as i128 - o.a as i128;
        let q = o.b as i128 - self.b as i128;
        match (p.signum(), q.signum()) {
            (0, 0) => Ordering::Equal,
            (1, -1) | (1, 0) | (0, -1) => Ordering::Greater,
            (-1, 1) | (-1, 0) | (0, 1) => Ordering::Less,
            // Both positive: compare p² with 2q²; both negative: the reverse.
            (1, 1) => (p * p).cmp(&(2 * q * q)),
            _ => (2 * q * q).cmp(&(p * p)),
        }
    }
}

impl PartialOrd for Oct {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// A queue key, ordered lexicographically.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Key(Oct, Oct);

/// A queue entry: the smallest key first, ties by the smaller cell index.
type Entry = MinFirst<(Key, u32)>;

/// The shared state of an LPA*-style search on a grid the caller may change.
#[derive(Clone, Debug)]
pub(crate) struct Core {
    pub(crate) known: Grid,
    g: Vec<Oct>,
    rhs: Vec<Oct>,
    /// The key each cell is queued with (`None`: not in the queue). Heap entries whose
    /// key differs are stale and skipped.
    queued: Vec<Option<Key>>,
    heap: BinaryHeap<Entry>,
    pub(crate) km: Oct,
    /// The cell whose distance is 0 (`rhs = 0`).
    pub(crate) source: usize,
    /// The cell whose distance the search computes.
    pub(crate) target: usize,
    pub(crate) expansions: usize,
}

/// Checks that a cell is on the grid; `what` names it in the error.
pub(crate) fn check_cell(
    grid: &Grid,
    what: &'static str,
    (x, y): (usize, usize),
) -> Result<(), SearchError> {
    if grid.in_bounds(x, y) {
        Ok(())
    } else {
        Err(SearchError::OutOfBounds {
            what,
            x,
            y,
            width: grid.width(),
            height: grid.height(),
        })
    }
}

impl Core {
    /// A search whose distances start at `source` and which computes the distance of
    /// `target`; both must be on the grid (checked by the callers).
    pub(crate) fn new(known: Grid, source: (usize, usize), target: (usize, usize)) -> Self {
        let n = known.padded_len();
        let s = known.index(source.0, source.1);
        let t = known.index(target.0, target.1);
        let mut c = Self {
            known,
            g: vec![Oct::INF; n],
            rhs: vec![Oct::INF; n],
            queued: vec![None; n],
            heap: BinaryHeap::new(),
            km: Oct::ZERO,
            source: s,
            target: t,
            expansions: 0,
        };
        c.rhs[s] = Oct::ZERO;
        let k = c.key(s);
        c.push(s, k);
        c
    }

    #[inline]
    pub(crate) fn h(&self, a: usize, b: usize) -> Oct {
        let pw = self.known.pw;
        Oct::octile((a % pw).abs_diff(b % pw), (a / pw).abs_diff(b / pw))
    }

    #[inline]
    fn key(&self, s: usize) -> Key {
        let m = self.g[s].min(self.rhs[s]);
        Key(m.add(self.h(self.target, s)).add(self.km), m)
    }

    fn push(&mut self, s: usize, k: Key) {
        self.queued[s] = Some(k);
        self.heap.push(Entry {
            key: (k, s as u32),
            value: (),
        });
    }

    /// The smallest valid key in the queue.
    fn top(&mut self) -> Option<(Key, usize)> {
        while let Some(&Entry {
            key: (key, cell), ..
        }) = self.heap.peek()
        {
            let c = cell as usize;
            if self.queued[c] == Some(key) {
                return Some((key, c));
            }
            self.heap.pop();
        }
        None
    }

    /// The index offsets of the eight directions of `grid::DIRS` (E, W, S, N, SE, NE, SW,
    /// NW). Grid cells have all eight neighbours in the padded array.
    #[inline]
    fn offsets(&self) -> [isize; 8] {
        let pw = self.known.pw;
        std::array::from_fn(|k| offset(pw, k))
    }

    /// The legal steps from `u` on the known map with their costs (the grid is
    /// undirected, so these are also the steps into `u`), from the grid's move bits.
    #[inline]
    fn steps(&self, u: usize) -> impl Iterator<Item = (usize, Oct)> + use<> {
        let m = self.known.moves[u];
        let off = self.offsets();
        (0..8).filter(move |k| m & (1 << k) != 0).map(move |k| {
            let c = if k < 4 { Oct::STRAIGHT } else { Oct::DIAGONAL };
            ((u as isize + off[k]) as usize, c)
        })
    }

    /// All eight neighbours of a grid cell in the padded array (border cells included:
    /// they are blocked, so updating them is a no-op).
    fn neighbours(&self, u: usize) -> [usize; 8] {
        let off = self.offsets();
        std::array::from_fn(|k| (u as isize + off[k]) as usize)
    }

    /// Recomputes `rhs(u)` from all of `u`'s steps.
    fn recompute_rhs(&mut self, u: usize) {
        if u != self.source {
            let mut best = Oct::INF;
            for (s, c) in self.steps(u) {
                best = best.min(c.add(self.g[s]));
            }
            self.rhs[u] = best;
        }
    }

    /// Queues `u` with its current key when inconsistent, dequeues it otherwise.
    fn requeue(&mut self, u: usize) {
        self.queued[u] = None;
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            self.push(u, k);
        }
    }

    /// Brings the target's distance up to date; returns the expansions of this call.
    ///
    /// The optimised form of the papers: after `g(u)` falls, a neighbour's `rhs` can only
    /// fall to `c + g(u)` (one comparison); after it rises, only the neighbours whose
    /// `rhs` came through `u` (exact equality, lengths being exact) are recomputed.
    pub(crate) fn compute(&mut self) -> usize {
        let before = self.expansions;
        while let Some((k_old, u)) = self.top() {
            let t = self.target;
            if k_old >= self.key(t) && self.rhs[t] == self.g[t] {
                break;
            }
            self.expansions += 1;
            let k_new = self.key(u);
            if k_old < k_new {
                self.push(u, k_new);
            } else if self.g[u] > self.rhs[u] {
                let g = self.rhs[u];
                self.g[u] = g;
                self.queued[u] = None;
                for (s, c) in self.steps(u) {
                    let v = c.add(g);
                    if s != self.source && v < self.rhs[s] {
                        self.rhs[s] = v;
                        self.requeue(s);
                    }
                }
            } else {
                let g_old = self.g[u];
                self.g[u] = Oct::INF;
                for (s, c) in self.steps(u) {
                    if s != self.source && self.rhs[s] == c.add(g_old) {
                        self.recompute_rhs(s);
                        self.requeue(s);
                    }
                }
                self.recompute_rhs(u);
                self.requeue(u);
            }
        }
        self.expansions - before
    }

    /// The target's distance after [`Core::compute`] (∞ when unreachable).
    pub(crate) fn distance(&self) -> Oct {
        self.g[self.target].min(self.rhs[self.target])
    }

    /// The neighbour of `at` on a shortest path to the source (`None` at the source or
    /// when none is known).
    pub(crate) fn step_towards_source(&self, at: usize) -> Option<usize> {
        if at == self.source {
            return None;
        }
        let mut best = (Oct::INF, None);
        for (s, c) in self.steps(at) {
            let v = c.add(self.g[s]);
            if v < best.0 {
                best = (v, Some(s));
            }
        }
        best.1
    }

    /// The greedy path from the target to the source (just the target when the source is
    /// unreachable).
    pub(crate) fn trace(&self) -> Vec<(usize, usize)> {
        let mut at = self.target;
        let mut path = vec![self.known.cell(at)];
        if self.distance().is_inf() {
            return path;
        }
        // On the greedy trace every g is exact and strictly decreasing, so it ends at the
        // source within as many steps as there are cells; the bound guards the invariant.
        while let Some(n) = self.step_towards_source(at) {
            at = n;
            path.push(self.known.cell(at));
            if path.len() > self.known.padded_len() {
                break;
            }
        }
        path
    }

    /// Changes a cell of the known map and updates every vertex whose lookahead depends
    /// on it. Returns whether the map changed.
    pub(crate) fn set_cell(&mut self, (x, y): (usize, usize), free: bool) -> bool {
        if self.known.is_free(x, y) == free {
            return false;
        }
        self.known.set_free(x, y, free);
        let c = self.known.index(x, y);
        // Every edge whose cost depends on `c` joins two cells of {c} ∪ N8(c) (a diagonal
        // past the corner c joins two of its neighbours).
        for s in std::iter::once(c).chain(self.neighbours(c)) {
            self.recompute_rhs(s);
            self.requeue(s);
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_comparison_orders_like_the_reals() {
        let vals: Vec<Oct> = (-6..=6)
            .flat_map(|a| (-6..=6).map(move |b| Oct { a, b }))
            .collect();
        for &x in &vals {
            for &y in &vals {
                let (fx, fy) = (x.to_f64(), y.to_f64());
                // √2 is irrational: equal values have equal coefficients.
                let want = if x == y {
                    Ordering::Equal
                } else {
                    fx.partial_cmp(&fy).unwrap()
                };
                assert_eq!(x.cmp(&y), want, "{x:?} vs {y:?}");
            }
            assert_eq!(x.cmp(&Oct::INF), Ordering::Less);
        }
        // The pair that decides the classic near-tie: 7 vs 5√2 (7.07).
        assert!(Oct { a: 7, b: 0 } < Oct { a: 0, b: 5 });
        assert!(Oct { a: 41, b: 0 } < Oct { a: 0, b: 29 });
        assert!(Oct { a: 99, b: 0 } > Oct { a: 0, b: 70 });
    }
}

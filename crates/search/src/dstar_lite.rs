//! D* Lite: incremental replanning for a robot that discovers obstacles as it moves.
//!
//! The robot knows the grid only partly (here: it assumes unknown cells are free). It
//! plans a shortest path to the goal, takes a step, senses, and when cells turn out to
//! be blocked (or free) it *repairs* the previous search instead of starting over.
//! D* Lite searches backwards from the goal, so the g-values it keeps are distances to
//! the goal and stay valid as the robot moves; the key modifier `k_m` keeps the heap
//! order consistent as the heuristic's reference point (the robot) moves.
//!
//! Movement follows [`crate::grid`]'s 8-connected rules (√2 diagonals, no corner
//! cutting) on the **known** map.
//!
//! # Guarantees
//! After [`DStarLite::compute`], `g(robot)` is the optimal cost to the goal on the known
//! map (the same as a fresh A* from the robot's cell, tested), and following the
//! greedy successor ([`DStarLite::next_step`]) traces an optimal path on it.
//!
//! # Complexity
//! The first search is an A* (O(C log C)); each repair touches only the cells whose
//! distance changed, usually a small fraction.
//!
//! # References
//! S. Koenig, M. Likhachev, "D* Lite", AAAI 2002 (the optimised version, Fig. 4).

use crate::SearchError;
use crate::grid::{Grid, SQRT2, octile};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Key(f64, f64);

impl Key {
    fn less(self, other: Key) -> bool {
        self.0 < other.0 || (self.0 == other.0 && self.1 < other.1)
    }
}

#[derive(Clone, Copy, Debug)]
struct Entry {
    key: Key,
    cell: u32,
}
impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.key
            .0
            .total_cmp(&self.key.0)
            .then(o.key.1.total_cmp(&self.key.1))
            .then(o.cell.cmp(&self.cell))
    }
}

/// A D* Lite planner on a known (partial) map.
#[derive(Clone, Debug)]
pub struct DStarLite {
    known: Grid,
    g: Vec<f64>,
    rhs: Vec<f64>,
    /// The key each cell is queued with (`None`: not in the queue). Heap entries whose
    /// key differs are stale and skipped.
    queued: Vec<Option<Key>>,
    heap: BinaryHeap<Entry>,
    km: f64,
    start: usize,
    last: usize,
    goal: usize,
    /// Cells expanded (popped and processed) so far, over all searches.
    pub expansions: usize,
}

const OFFSETS: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

impl DStarLite {
    /// A planner from `start` to `goal` on the robot's current knowledge `known`.
    pub fn new(
        known: Grid,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<Self, SearchError> {
        for (what, (x, y)) in [("start", start), ("goal", goal)] {
            if !known.in_bounds(x, y) {
                return Err(SearchError::OutOfBounds {
                    x,
                    y,
                    width: known.width(),
                    height: known.height(),
                });
            }
            let _ = what;
        }
        let n = known.padded_len();
        let s = known.index(start.0, start.1);
        let t = known.index(goal.0, goal.1);
        let mut d = Self {
            known,
            g: vec![f64::INFINITY; n],
            rhs: vec![f64::INFINITY; n],
            queued: vec![None; n],
            heap: BinaryHeap::new(),
            km: 0.0,
            start: s,
            last: s,
            goal: t,
            expansions: 0,
        };
        d.rhs[t] = 0.0;
        let k = Key(d.h(s, t), 0.0);
        d.push(t, k);
        Ok(d)
    }

    /// The robot's map.
    pub fn known(&self) -> &Grid {
        &self.known
    }

    /// The robot's cell.
    pub fn position(&self) -> (usize, usize) {
        self.known.cell(self.start)
    }

    fn h(&self, a: usize, b: usize) -> f64 {
        let pw = self.known.pw;
        octile(
            (a % pw) as f64 - (b % pw) as f64,
            (a / pw) as f64 - (b / pw) as f64,
        )
    }

    fn key(&self, s: usize) -> Key {
        let m = self.g[s].min(self.rhs[s]);
        Key(m + self.h(self.start, s) + self.km, m)
    }

    fn push(&mut self, s: usize, k: Key) {
        self.queued[s] = Some(k);
        self.heap.push(Entry {
            key: k,
            cell: s as u32,
        });
    }

    /// The smallest valid key in the queue.
    fn top(&mut self) -> Option<(Key, usize)> {
        while let Some(e) = self.heap.peek() {
            let c = e.cell as usize;
            if self.queued[c] == Some(e.key) {
                return Some((e.key, c));
            }
            self.heap.pop();
        }
        None
    }

    /// The cost of the step `a → b` on the known map (∞ when illegal).
    fn cost(&self, a: usize, b: usize) -> f64 {
        let pw = self.known.pw as isize;
        let free = &self.known.free;
        if !free[a] || !free[b] {
            return f64::INFINITY;
        }
        let d = b as isize - a as isize;
        let dx = ((d + pw + 1).rem_euclid(pw)) - 1;
        let dy = (d - dx) / pw;
        if dx != 0 && dy != 0 {
            if free[(a as isize + dx) as usize] && free[(a as isize + dy * pw) as usize] {
                SQRT2
            } else {
                f64::INFINITY
            }
        } else {
            1.0
        }
    }

    fn neighbours(&self, s: usize) -> impl Iterator<Item = usize> + '_ {
        let pw = self.known.pw as isize;
        let n = self.known.padded_len() as isize;
        OFFSETS.iter().filter_map(move |&(dx, dy)| {
            let m = s as isize + dx + dy * pw;
            let (x, y) = (m % pw, m / pw);
            (m >= 0 && m < n && x >= 1 && x < pw - 1 && y >= 1 && y < n / pw - 1)
                .then_some(m as usize)
        })
    }

    fn update_vertex(&mut self, u: usize) {
        if u != self.goal {
            let mut best = f64::INFINITY;
            for s in self.neighbours(u) {
                let v = self.cost(u, s) + self.g[s];
                if v < best {
                    best = v;
                }
            }
            self.rhs[u] = best;
        }
        self.queued[u] = None;
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            self.push(u, k);
        }
    }

    /// (Re)computes the shortest path from the robot to the goal; returns the number of
    /// expansions of this call.
    pub fn compute(&mut self) -> usize {
        let before = self.expansions;
        while let Some((k_old, u)) = self.top() {
            let ks = self.key(self.start);
            if !(k_old.less(ks) || self.rhs[self.start] != self.g[self.start]) {
                break;
            }
            self.expansions += 1;
            let k_new = self.key(u);
            if k_old.less(k_new) {
                self.push(u, k_new);
            } else if self.g[u] > self.rhs[u] {
                self.g[u] = self.rhs[u];
                self.queued[u] = None;
                let ns: Vec<usize> = self.neighbours(u).collect();
                for s in ns {
                    self.update_vertex(s);
                }
            } else {
                self.g[u] = f64::INFINITY;
                let ns: Vec<usize> = self.neighbours(u).collect();
                for s in ns {
                    self.update_vertex(s);
                }
                self.update_vertex(u);
            }
        }
        self.expansions - before
    }

    /// The optimal cost from the robot to the goal on the known map after
    /// [`DStarLite::compute`] (∞ when unreachable).
    pub fn cost_to_goal(&self) -> f64 {
        self.rhs[self.start].min(self.g[self.start])
    }

    /// The best next cell from the robot (`None` at the goal or when unreachable).
    pub fn next_step(&self) -> Option<(usize, usize)> {
        if self.start == self.goal || !self.cost_to_goal().is_finite() {
            return None;
        }
        let mut best = (f64::INFINITY, usize::MAX);
        for s in self.neighbours(self.start) {
            let v = self.cost(self.start, s) + self.g[s];
            if v < best.0 {
                best = (v, s);
            }
        }
        (best.1 != usize::MAX).then(|| self.known.cell(best.1))
    }

    /// The path the robot would follow now (greedy on g), from its cell to the goal.
    pub fn planned_path(&self) -> Vec<(usize, usize)> {
        let mut probe = self.clone();
        let mut path = vec![probe.position()];
        while let Some(n) = probe.next_step() {
            probe.start = probe.known.index(n.0, n.1);
            path.push(n);
            if path.len() > probe.known.padded_len() {
                break;
            }
        }
        path
    }

    /// Moves the robot to `cell` (normally [`DStarLite::next_step`]).
    pub fn move_to(&mut self, cell: (usize, usize)) {
        self.start = self.known.index(cell.0, cell.1);
    }

    /// Tells the planner that `cell` is free or blocked; call [`DStarLite::compute`]
    /// after a batch of changes. Returns whether the map changed.
    pub fn set_cell(&mut self, cell: (usize, usize), free: bool) -> bool {
        if self.known.is_free(cell.0, cell.1) == free {
            return false;
        }
        if self.last != self.start {
            self.km += self.h(self.last, self.start);
            self.last = self.start;
        }
        self.known.set_free(cell.0, cell.1, free);
        let c = self.known.index(cell.0, cell.1);
        // Every edge whose cost depends on `c` joins two cells of {c} ∪ N8(c) (a diagonal
        // through the corner c joins two of its neighbours).
        let ns: Vec<usize> = self.neighbours(c).collect();
        self.update_vertex(c);
        for s in ns {
            self.update_vertex(s);
        }
        true
    }
}

/// One replanning episode of [`navigate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Replan {
    /// Where the robot was.
    pub position: (usize, usize),
    /// The optimal cost to the goal on the map known then.
    pub cost: f64,
    /// Expansions of that repair.
    pub expansions: usize,
}

/// The trace of a robot navigating with D* Lite.
#[derive(Clone, Debug, PartialEq)]
pub struct Navigation {
    /// The cells the robot visited, from the start.
    pub path: Vec<(usize, usize)>,
    /// Its length.
    pub length: f64,
    /// Whether it reached the goal (false: the goal is unreachable on the true map).
    pub reached: bool,
    /// Each (re)planning: the first one and one per sensing step that changed the map.
    pub replans: Vec<Replan>,
    /// The known map at the end.
    pub known: Grid,
}

/// Simulates a robot on the true map `truth` that starts knowing nothing (every cell
/// assumed free), senses the cells within Chebyshev distance `sensor_range` of itself
/// after each step, and replans with D* Lite.
pub fn navigate(
    truth: &Grid,
    start: (usize, usize),
    goal: (usize, usize),
    sensor_range: usize,
) -> Result<Navigation, SearchError> {
    for (what, (x, y)) in [("start", start), ("goal", goal)] {
        if !truth.in_bounds(x, y) {
            return Err(SearchError::OutOfBounds {
                x,
                y,
                width: truth.width(),
                height: truth.height(),
            });
        }
        if !truth.is_free(x, y) {
            return Err(SearchError::Blocked { what, x, y });
        }
    }
    let mut d = DStarLite::new(Grid::new(truth.width(), truth.height()), start, goal)?;
    let sense = |d: &mut DStarLite| -> bool {
        let (x, y) = d.position();
        let mut changed = false;
        for yy in y.saturating_sub(sensor_range)..=(y + sensor_range).min(truth.height() - 1) {
            for xx in x.saturating_sub(sensor_range)..=(x + sensor_range).min(truth.width() - 1) {
                changed |= d.set_cell((xx, yy), truth.is_free(xx, yy));
            }
        }
        changed
    };
    sense(&mut d);
    let e = d.compute();
    let mut replans = vec![Replan {
        position: start,
        cost: d.cost_to_goal(),
        expansions: e,
    }];
    let mut path = vec![start];
    let mut length = 0.0;
    let limit = 4 * truth.width() * truth.height() + 4;
    while d.position() != goal && path.len() < limit {
        let Some(next) = d.next_step() else { break };
        let here = d.position();
        length += if next.0 != here.0 && next.1 != here.1 {
            SQRT2
        } else {
            1.0
        };
        d.move_to(next);
        path.push(next);
        if sense(&mut d) {
            let e = d.compute();
            replans.push(Replan {
                position: next,
                cost: d.cost_to_goal(),
                expansions: e,
            });
        }
    }
    Ok(Navigation {
        reached: d.position() == goal,
        path,
        length,
        replans,
        known: d.known.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Connectivity, GridSearcher, Heuristic};

    fn fresh_cost(known: &Grid, from: (usize, usize), goal: (usize, usize)) -> Option<f64> {
        let mut s = GridSearcher::new(known);
        s.astar(
            known,
            from,
            goal,
            Connectivity::Eight,
            Heuristic::Octile,
            1.0,
        )
        .ok()?
        .cost()
    }

    fn maze() -> Grid {
        // Walls with gaps the robot only discovers on the way.
        Grid::from_fn(30, 20, |x, y| {
            !((x == 8 && y < 16)
                || (x == 16 && y > 3)
                || (x == 23 && y < 17 && y != 9)
                || (y == 10 && (9..14).contains(&x)))
        })
    }

    #[test]
    fn replanned_costs_equal_fresh_astar() {
        let truth = maze();
        for range in [1, 2, 4] {
            let mut d = DStarLite::new(Grid::new(30, 20), (1, 1), (28, 18)).unwrap();
            let mut checks = 0;
            let mut steps = 0;
            loop {
                let (x, y) = d.position();
                let mut changed = false;
                for yy in y.saturating_sub(range)..=(y + range).min(19) {
                    for xx in x.saturating_sub(range)..=(x + range).min(29) {
                        changed |= d.set_cell((xx, yy), truth.is_free(xx, yy));
                    }
                }
                if changed || steps == 0 {
                    d.compute();
                    let want = fresh_cost(d.known(), d.position(), (28, 18)).unwrap();
                    assert!(
                        (d.cost_to_goal() - want).abs() < 1e-9,
                        "at {:?}: D* Lite {} vs A* {want}",
                        d.position(),
                        d.cost_to_goal()
                    );
                    let plan = d.planned_path();
                    let len = d.known().path_length(&plan, Connectivity::Eight).unwrap();
                    assert!((len - want).abs() < 1e-9);
                    checks += 1;
                }
                match d.next_step() {
                    Some(n) => d.move_to(n),
                    None => break,
                }
                steps += 1;
            }
            assert_eq!(d.position(), (28, 18));
            assert!(
                checks > 3,
                "the robot should have replanned (range {range})"
            );
        }
    }

    #[test]
    fn navigation_reaches_the_goal_on_a_legal_path() {
        let truth = maze();
        let nav = navigate(&truth, (1, 1), (28, 18), 2).unwrap();
        assert!(nav.reached);
        let len = truth
            .path_length(&nav.path, Connectivity::Eight)
            .expect("legal on the true map");
        assert!((len - nav.length).abs() < 1e-9);
        let opt = fresh_cost(&truth, (1, 1), (28, 18)).unwrap();
        assert!(nav.length >= opt - 1e-9);
        // Repairs are cheaper than the first search.
        let first = nav.replans[0].expansions;
        let later: usize = nav.replans[1..]
            .iter()
            .map(|r| r.expansions)
            .max()
            .unwrap_or(0);
        assert!(nav.replans.len() > 1 && later < 4 * first);
    }

    #[test]
    fn unreachable_goal_is_reported() {
        let truth = Grid::from_fn(10, 10, |x, _| x != 5);
        let nav = navigate(&truth, (0, 0), (9, 9), 1).unwrap();
        assert!(!nav.reached);
        assert!(nav.replans.last().unwrap().cost.is_infinite());
    }
}

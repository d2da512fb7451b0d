//! Jump point search on 8-connected grids **without corner cutting**, online (JPS) and
//! with precomputed jump distances (JPS+).
//!
//! JPS is A* over a sparse set of successors: from a node reached in direction `d` it
//! only considers the directions an optimal path could continue in (the *natural* and
//! *forced* neighbours), and instead of stepping to a neighbour it *jumps* along each
//! direction until something interesting happens (the goal, a forced neighbour, or, on
//! a diagonal, a straight jump that finds one). Only those jump points enter the open
//! list, so far fewer nodes are pushed and popped than with A*.
//!
//! # The rules for the no-corner-cutting movement model
//! A diagonal step needs both side cells free, so a diagonal move never has forced
//! neighbours. A straight move east into `(x, y)` has a forced neighbour above when
//! `(x, y−1)` is free but `(x−1, y−1)` is blocked: the parent could not reach `(x, y−1)`
//! by a diagonal, so the path through `(x, y)` may be the only optimal one; then both
//! `(x, y−1)` (north) and `(x+1, y−1)` (north-east) become successor directions. The same
//! holds below and for the other directions. This is the variant of Harabor and Grastien
//! for the rules of the Grid-Based Path Planning Competition.
//!
//! # JPS+: the jumps looked up instead of scanned
//! Where a straight jump stops depends only on the cells it passes, not on where the
//! search came from, so it can be computed once per map: a [`JumpTable`] stores, for
//! every cell and each of the eight directions, the number of steps to the next jump
//! point in that direction (positive), or minus the number of free steps before the
//! wall (no jump point). A diagonal entry counts the steps to the first diagonal cell
//! whose horizontal or vertical jump finds a jump point. The goal, which the online scan
//! checks cell by cell, is found by arithmetic: on a straight ray when it lies within
//! the entry's reach; on a diagonal at the cell that shares the goal's row or column,
//! when the straight entry of that cell reaches it. This makes every jump O(1) and, by
//! construction, gives exactly the jump points of the online scan, so
//! [`GridSearcher::jps_plus`] expands the same nodes in the same order as
//! [`GridSearcher::jps`] (the tests check that paths, expansion counts and orders
//! agree). The table is built in one sweep per direction, O(cells), and takes 16 bytes
//! per cell of the padded grid.
//!
//! # Guarantees
//! Optimal: the same lengths as A* with the octile heuristic (tested against every
//! scenario of the fixture maps, and in the benchmark against all 29 274 scenarios of
//! the Moving AI set).
//!
//! # Complexity
//! Worst case as A* (each cell is scanned O(1) times per jump direction through it), in
//! practice far fewer heap operations. JPS+: O(1) per jump after an O(cells)
//! precomputation.
//!
//! # References
//! D. Harabor, A. Grastien, "Online graph pruning for pathfinding on grid maps", AAAI
//! 2011; "Improving jump point search", ICAPS 2014 (the no-corner-cutting rules and
//! JPS+); S. Rabin, "JPS+: an extreme A* speed optimization for static uniform cost
//! grids", Game AI Pro 2, 2015 (the goal tests on looked-up jumps).

use crate::SearchError;
use crate::grid::{
    DIR_BITS, DIRS, Grid, GridPath, GridResult, GridSearcher, OpenList, SQRT2, octile, offset,
};

/// The straight direction (index into `DIRS`) with horizontal component `dx`.
#[inline(always)]
fn horizontal(dx: isize) -> usize {
    if dx > 0 { 0 } else { 1 }
}

/// The straight direction with vertical component `dy` (S is +y).
#[inline(always)]
fn vertical(dy: isize) -> usize {
    if dy > 0 { 2 } else { 3 }
}

/// The diagonal direction `(dx, dy)`.
#[inline(always)]
fn diagonal(dx: isize, dy: isize) -> usize {
    4 + 2 * (dx < 0) as usize + (dy < 0) as usize
}

/// Does cell `x`, entered by the straight move `k`, have a forced neighbour (a free side
/// cell whose counterpart behind the move is blocked)?
#[inline(always)]
fn forced(free: &[bool], pw: usize, x: usize, k: usize) -> bool {
    let (dx, dy) = DIRS[k];
    let (x, pw) = (x as isize, pw as isize);
    let f = |i: isize| free[i as usize];
    if dy == 0 {
        (f(x - pw) && !f(x - dx - pw)) || (f(x + pw) && !f(x - dx + pw))
    } else {
        let d = dy * pw;
        (f(x - 1) && !f(x - 1 - d)) || (f(x + 1) && !f(x + 1 - d))
    }
}

/// The directions to try from cell `c` entered by move `k` (the natural and forced
/// ones), in the order they are tried, written to `out`; returns how many.
#[inline(always)]
fn successor_dirs(free: &[bool], pw: usize, c: usize, k: usize, out: &mut [usize; 8]) -> usize {
    let (dx, dy) = DIRS[k];
    if dx != 0 && dy != 0 {
        *out = [horizontal(dx), vertical(dy), k, 0, 0, 0, 0, 0];
        return 3;
    }
    out[0] = k;
    let mut n = 1;
    let (c, pwi) = (c as isize, pw as isize);
    let f = |i: isize| free[i as usize];
    for side in [-1isize, 1] {
        let open_side = if dy == 0 {
            f(c + side * pwi) && !f(c - dx + side * pwi)
        } else {
            f(c + side) && !f(c + side - dy * pwi)
        };
        if open_side {
            if dy == 0 {
                out[n] = vertical(side);
                out[n + 1] = diagonal(dx, side);
            } else {
                out[n] = horizontal(side);
                out[n + 1] = diagonal(side, dy);
            }
            n += 2;
        }
    }
    n
}

/// How the search finds the jump point in a direction.
trait Jumper {
    /// From cell `c` at padded coordinates `(cx, cy)` in direction `k`: the jump point
    /// and the number of steps to it, or `None` when the jump runs into a wall.
    fn jump(&self, c: usize, cx: isize, cy: isize, k: usize) -> Option<(usize, u32)>;
}

/// Online JPS: scan the grid cell by cell.
struct Scan<'a> {
    free: &'a [bool],
    moves: &'a [u8],
    pw: usize,
    goal: usize,
}

impl Scan<'_> {
    #[inline]
    fn straight(&self, mut x: usize, k: usize) -> Option<(usize, u32)> {
        let o = offset(self.pw, k);
        let mut n = 0;
        loop {
            let next = (x as isize + o) as usize;
            if !self.free[next] {
                return None;
            }
            x = next;
            n += 1;
            if x == self.goal || forced(self.free, self.pw, x, k) {
                return Some((x, n));
            }
        }
    }
}

impl Jumper for Scan<'_> {
    #[inline]
    fn jump(&self, c: usize, _cx: isize, _cy: isize, k: usize) -> Option<(usize, u32)> {
        if k < 4 {
            return self.straight(c, k);
        }
        let (dx, dy) = DIRS[k];
        let (kh, kv) = (horizontal(dx), vertical(dy));
        let o = offset(self.pw, k);
        let (mut x, mut n) = (c, 0);
        loop {
            if self.moves[x] & (1 << k) == 0 {
                return None;
            }
            x = (x as isize + o) as usize;
            n += 1;
            if x == self.goal || self.straight(x, kh).is_some() || self.straight(x, kv).is_some() {
                return Some((x, n));
            }
        }
    }
}

/// The precomputed jump distances of a grid, for [`GridSearcher::jps_plus`] (JPS+).
///
/// Entry `k` of a cell (direction `k` in the order E, W, S, N, SE, NE, SW, NW; S is
/// +y) is the number of steps to the next jump point in that direction, or minus the
/// number of legal steps before the way is blocked when there is none (see the
/// [module documentation](crate::jps)). The table borrows its grid, so the grid cannot
/// change while the table is in use.
///
/// # Guarantees
/// Every entry is what the online scan of [`GridSearcher::jps`] would find from that
/// cell in that direction, ignoring the goal (which [`GridSearcher::jps_plus`] handles
/// by arithmetic): the jump point's distance when there is one, otherwise the number of
/// legal steps before the wall. Checked against the online scan by the equal expansion
/// counts of both searches on every fixture scenario and on random grids.
///
/// # Complexity
/// [`JumpTable::new`] is O(cells): one sweep per direction, each entry from the entry of
/// the next cell in its direction. Memory: 16 bytes per cell of the padded grid.
///
/// # References
/// D. Harabor, A. Grastien, "Improving jump point search", ICAPS 2014 (JPS+: jump points
/// precomputed offline); S. Rabin, "JPS+: an extreme A* speed optimization for static
/// uniform cost grids", Game AI Pro 2, 2015 (distance tables with negative wall
/// distances, the goal tests).
///
/// # Example
/// ```
/// use piano_search::grid::{Grid, GridSearcher};
/// use piano_search::jps::JumpTable;
/// let mut grid = Grid::new(10, 10);
/// for y in 0..9 { grid.set_free(5, y, false); }
/// let table = JumpTable::new(&grid).unwrap();
/// let mut s = GridSearcher::new(&grid);
/// let plus = s.jps_plus(&table, (0, 0), (9, 0)).unwrap();
/// let online = s.jps(&grid, (0, 0), (9, 0)).unwrap();
/// assert_eq!(plus.cost(), online.cost());
/// assert_eq!(plus.expansions, online.expansions);
/// ```
#[derive(Clone, Debug)]
pub struct JumpTable<'g> {
    grid: &'g Grid,
    dist: Vec<[i16; 8]>,
}

impl<'g> JumpTable<'g> {
    /// Precomputes the jump distances of `grid`: one sweep over the cells per direction.
    ///
    /// # Errors
    /// [`SearchError::GridTooLarge`] when a side exceeds 32 767 cells (the distances are
    /// 16-bit).
    ///
    /// # Complexity
    /// O(cells) time, 16 bytes per (padded) cell.
    pub fn new(grid: &'g Grid) -> Result<Self, SearchError> {
        if grid.width() > i16::MAX as usize || grid.height() > i16::MAX as usize {
            return Err(SearchError::GridTooLarge {
                width: grid.width(),
                height: grid.height(),
            });
        }
        let (free, moves, pw) = (&grid.free[..], &grid.moves[..], grid.pw);
        let n = free.len();
        let mut dist = vec![[0i16; 8]; n];
        // Each entry extends the entry of the next cell in its direction, so the cells
        // are visited against the direction (decreasing index for positive offsets).
        let extend = |v: i16| if v > 0 { v + 1 } else { v - 1 };
        for k in 0..8 {
            let o = offset(pw, k);
            let (dx, dy) = DIRS[k];
            for step in 0..n {
                let x = if o > 0 { n - 1 - step } else { step };
                if !free[x] {
                    continue;
                }
                let next = (x as isize + o) as usize;
                dist[x][k] = if k < 4 {
                    if !free[next] {
                        0
                    } else if forced(free, pw, next, k) {
                        1
                    } else {
                        extend(dist[next][k])
                    }
                } else if moves[x] & (1 << k) == 0 {
                    0
                } else if dist[next][horizontal(dx)] > 0 || dist[next][vertical(dy)] > 0 {
                    1
                } else {
                    extend(dist[next][k])
                };
            }
        }
        Ok(Self { grid, dist })
    }

    /// The grid the table was built for.
    pub fn grid(&self) -> &'g Grid {
        self.grid
    }

    /// The jump distances of cell `(x, y)` in the order E, W, S, N, SE, NE, SW, NW
    /// (all 0 for a blocked cell); `None` outside the grid.
    pub fn distances(&self, x: usize, y: usize) -> Option<[i16; 8]> {
        self.grid
            .in_bounds(x, y)
            .then(|| self.dist[self.grid.index(x, y)])
    }
}

/// JPS+: jumps looked up in a [`JumpTable`], the goal found by arithmetic.
struct Lookup<'a> {
    dist: &'a [[i16; 8]],
    pw: usize,
    goal: usize,
    gx: isize,
    gy: isize,
}

impl Jumper for Lookup<'_> {
    #[inline]
    fn jump(&self, c: usize, cx: isize, cy: isize, k: usize) -> Option<(usize, u32)> {
        let v = self.dist[c][k] as isize;
        let (dx, dy) = DIRS[k];
        let o = offset(self.pw, k);
        // How far the goal lies ahead along each axis of the move (≤ 0: not ahead).
        let (ex, ey) = ((self.gx - cx) * dx, (self.gy - cy) * dy);
        if k < 4 {
            // The goal on the ray, no farther than the jump point or the wall.
            let t = if dy == 0 {
                if self.gy == cy { ex } else { 0 }
            } else if self.gx == cx {
                ey
            } else {
                0
            };
            if t > 0 && t <= v.abs() {
                return Some((self.goal, t as u32));
            }
        } else if ex > 0 && ey > 0 {
            // The diagonal meets the goal's row or column after `i` steps; the online
            // scan stops there when that cell's straight jump reaches the goal.
            let i = ex.min(ey);
            if i <= v.abs() && (v <= 0 || i < v) {
                let y = (c as isize + i * o) as usize;
                let t = ex.max(ey) - i;
                let ks = if ex > ey {
                    horizontal(dx)
                } else {
                    vertical(dy)
                };
                if t == 0 || t <= -(self.dist[y][ks] as isize) {
                    return Some((y, i as u32));
                }
            }
        }
        (v > 0).then(|| ((c as isize + v * o) as usize, v as u32))
    }
}

impl GridSearcher {
    /// Jump point search from `start` to `goal` under the Moving AI rules (8-connected,
    /// √2 diagonals, no corner cutting). `expansions` counts expanded jump points; with
    /// [`GridSearcher::record_order`] the order lists them.
    ///
    /// See the [module documentation](crate::jps) for guarantees and references.
    pub fn jps(
        &mut self,
        grid: &Grid,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<GridResult, SearchError> {
        Self::check_endpoints(grid, start, goal)?;
        let jumper = Scan {
            free: &grid.free,
            moves: &grid.moves,
            pw: grid.pw,
            goal: grid.index(goal.0, goal.1),
        };
        Ok(self.run_jps(grid, &jumper, start, goal))
    }

    /// JPS+: jump point search with the jumps looked up in `table` (built once per
    /// map with [`JumpTable::new`]). Same rules, results and expansions as
    /// [`GridSearcher::jps`], each jump O(1).
    ///
    /// # Guarantees
    /// Optimal under the Moving AI rules, like [`GridSearcher::jps`]; the same jump points
    /// are generated in the same order, so the path, its cost and the expansion count
    /// equal those of the online search (tested on every fixture scenario, and with
    /// `PIANO_MOVINGAI` on a full benchmark set).
    ///
    /// # Errors
    /// [`SearchError::OutOfBounds`] / [`SearchError::Blocked`] for a bad start or goal
    /// (checked against the table's grid).
    ///
    /// # Complexity
    /// O(1) per jump (a table read and, towards the goal, one more); the number of jumps
    /// and heap operations is that of JPS. The table's O(cells) build is not included.
    ///
    /// # References
    /// D. Harabor, A. Grastien, "Improving jump point search", ICAPS 2014; S. Rabin,
    /// "JPS+: an extreme A* speed optimization for static uniform cost grids", Game AI
    /// Pro 2, 2015. See also the [module documentation](crate::jps).
    pub fn jps_plus(
        &mut self,
        table: &JumpTable<'_>,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<GridResult, SearchError> {
        let grid = table.grid;
        Self::check_endpoints(grid, start, goal)?;
        let jumper = Lookup {
            dist: &table.dist,
            pw: grid.pw,
            goal: grid.index(goal.0, goal.1),
            gx: goal.0 as isize + 1,
            gy: goal.1 as isize + 1,
        };
        Ok(self.run_jps(grid, &jumper, start, goal))
    }

    /// The search shared by JPS and JPS+: A* over jump points with the radix heap (the
    /// jumps can be long, so the bucket ring's bound on the spread of `f` does not hold).
    fn run_jps<J: Jumper>(
        &mut self,
        grid: &Grid,
        jumper: &J,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> GridResult {
        self.begin(grid);
        let pw = grid.pw;
        let s = grid.index(start.0, start.1);
        let t = grid.index(goal.0, goal.1);
        let (tx, ty) = (goal.0 as f64 + 1.0, goal.1 as f64 + 1.0);
        let (reached, closed) = self.stamps();
        let nodes = &mut self.nodes;
        nodes.mark[s] = reached << DIR_BITS;
        nodes.g[s] = 0.0;
        nodes.parent[s] = u32::MAX;
        let mut open = std::mem::take(&mut self.radix);
        open.push(
            octile(start.0 as f64 + 1.0 - tx, start.1 as f64 + 1.0 - ty),
            0.0,
            s as u32,
        );
        let mut expansions = 0usize;
        let mut order = Vec::new();
        let mut dirs = [0usize; 8];
        while let Some((_, cell)) = open.pop() {
            let c = cell as usize;
            if nodes.mark[c] >> DIR_BITS == closed {
                continue;
            }
            let g = nodes.g[c];
            nodes.mark[c] |= 1 << DIR_BITS;
            expansions += 1;
            if self.record_order {
                order.push(grid.cell(c));
            }
            if c == t {
                let mut jumps = vec![grid.cell(t)];
                let mut k = t;
                while nodes.parent[k] != u32::MAX {
                    k = nodes.parent[k] as usize;
                    jumps.push(grid.cell(k));
                }
                jumps.reverse();
                self.radix = open;
                return GridResult {
                    path: Some(GridPath {
                        cells: fill_in(&jumps),
                        cost: g,
                    }),
                    expansions,
                    order,
                };
            }
            let ndirs = if c == s {
                dirs = [0, 1, 2, 3, 4, 5, 6, 7];
                8
            } else {
                let k_in = (nodes.mark[c] & ((1 << DIR_BITS) - 1)) as usize;
                successor_dirs(&grid.free, pw, c, k_in, &mut dirs)
            };
            let (cx, cy) = ((cell % pw as u32) as isize, (cell / pw as u32) as isize);
            for &k in &dirs[..ndirs] {
                let Some((j, steps)) = jumper.jump(c, cx, cy, k) else {
                    continue;
                };
                let ng = g + if k >= 4 {
                    steps as f64 * SQRT2
                } else {
                    steps as f64
                };
                let stamp = nodes.mark[j] >> DIR_BITS;
                if stamp == closed || (stamp == reached && ng >= nodes.g[j]) {
                    continue;
                }
                nodes.mark[j] = (reached << DIR_BITS) | k as u16;
                nodes.g[j] = ng;
                nodes.parent[j] = c as u32;
                let (dx, dy) = DIRS[k];
                let (jx, jy) = (cx + dx * steps as isize, cy + dy * steps as isize);
                open.push(ng + octile(jx as f64 - tx, jy as f64 - ty), ng, j as u32);
            }
        }
        self.radix = open;
        GridResult {
            path: None,
            expansions,
            order,
        }
    }
}

/// Expands a list of jump points (each pair on one straight or diagonal line) into
/// the full cell path.
fn fill_in(jumps: &[(usize, usize)]) -> Vec<(usize, usize)> {
    let mut out = vec![jumps[0]];
    for w in jumps.windows(2) {
        let (mut x, mut y) = (w[0].0 as isize, w[0].1 as isize);
        let (bx, by) = (w[1].0 as isize, w[1].1 as isize);
        let (dx, dy) = ((bx - x).signum(), (by - y).signum());
        while (x, y) != (bx, by) {
            x += dx;
            y += dy;
            out.push((x as usize, y as usize));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::JumpTable;
    use crate::SearchError;
    use crate::grid::{Connectivity, Grid, GridSearcher, Heuristic};

    /// Pseudo-random grids (a fixed linear congruential stream): JPS and A* agree on every
    /// pair of a sample, JPS's filled-in path is legal and as long as reported, and JPS+
    /// expands exactly what JPS expands.
    #[test]
    fn jps_equals_astar_on_random_grids() {
        let mut lcg = crate::testutil::lcg(12345);
        let mut next = move || lcg() as usize;
        for density in [10, 25, 35] {
            let g = Grid::from_fn(40, 30, |_, _| next() % 100 >= density);
            let mut s = GridSearcher::new(&g);
            let table = JumpTable::new(&g).unwrap();
            let cells: Vec<(usize, usize)> = (0..30)
                .flat_map(|y| (0..40).map(move |x| (x, y)))
                .filter(|&(x, y)| g.is_free(x, y))
                .collect();
            for k in 0..200 {
                let a = cells[next() % cells.len()];
                let b = cells[(next() + k) % cells.len()];
                let r = s
                    .astar(&g, a, b, Connectivity::Eight, Heuristic::Octile, 1.0)
                    .unwrap();
                let j = s.jps(&g, a, b).unwrap();
                let plus = s.jps_plus(&table, a, b).unwrap();
                assert_eq!(plus.cost(), j.cost(), "{a:?} -> {b:?}: JPS+ vs JPS");
                assert_eq!(plus.expansions, j.expansions, "{a:?} -> {b:?}: JPS+ vs JPS");
                assert_eq!(plus.path, j.path);
                match (r.cost(), j.cost()) {
                    (Some(x), Some(y)) => {
                        assert!((x - y).abs() < 1e-9, "{a:?} -> {b:?}: A* {x}, JPS {y}");
                        let p = j.path.unwrap();
                        let len = g
                            .path_length(&p.cells, Connectivity::Eight)
                            .expect("legal path");
                        assert!((len - y).abs() < 1e-9);
                        assert_eq!((p.cells[0], *p.cells.last().unwrap()), (a, b));
                    }
                    (None, None) => {}
                    other => panic!("{a:?} -> {b:?}: {other:?}"),
                }
            }
        }
    }

    /// The table of a small map, checked by hand: a corridor row with one opening.
    #[test]
    fn jump_table_by_hand() {
        // 6 x 3:   ......
        //          @@.@@@
        //          ......
        let g = Grid::from_fn(6, 3, |x, y| y != 1 || x == 2);
        let t = JumpTable::new(&g).unwrap();
        // From (0, 0) east: (1, 0) has a free cell below (1, 1)? No, blocked; (2, 0)
        // has (2, 1) free below and (1, 1) blocked behind it: forced, 2 steps.
        assert_eq!(t.distances(0, 0).unwrap()[0], 2);
        // From (3, 0) east: no forced cell up to the wall, 2 free steps: -2.
        assert_eq!(t.distances(3, 0).unwrap()[0], -2);
        // West from (0, 0): the wall at once.
        assert_eq!(t.distances(0, 0).unwrap()[1], 0);
        // South from (2, 0): (2, 1) has no free side cells, (2, 2) has free sides whose
        // cells behind, (1, 1) and (3, 1), are blocked: forced, 2 steps.
        assert_eq!(t.distances(2, 0).unwrap()[2], 2);
        // Diagonals need both side cells: SE from (1, 0) is blocked by (1, 1).
        assert_eq!(t.distances(1, 0).unwrap()[4], 0);
        assert_eq!(t.distances(1, 1), Some([0; 8]));
        assert_eq!(t.distances(6, 0), None);
    }

    #[test]
    fn jump_table_rejects_huge_grids() {
        let g = Grid::new(40_000, 1);
        assert!(matches!(
            JumpTable::new(&g),
            Err(SearchError::GridTooLarge { width: 40_000, .. })
        ));
    }
}

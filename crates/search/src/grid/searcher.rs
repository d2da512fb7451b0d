//! The grid searcher: A*, weighted A*, Dijkstra and BFS over one grid size, and their
//! result types.

use super::open::{BucketRing, Open, OpenList, RadixHeap};
use super::{Connectivity, Grid, Heuristic, SQRT2, octile, offset};
use crate::SearchError;
use std::collections::{BinaryHeap, VecDeque};

/// A path on a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    /// Cells from start to goal (both included), each step to an adjacent cell.
    pub cells: Vec<(usize, usize)>,
    /// Its length (sum of 1 and √2 steps).
    pub cost: f64,
}

/// The outcome of a grid search.
#[derive(Clone, Debug, PartialEq)]
pub struct GridResult {
    /// The path found, `None` when the goal is unreachable.
    pub path: Option<GridPath>,
    /// Expanded nodes (cells for A*, Dijkstra and BFS; jump points for JPS).
    pub expansions: usize,
    /// The expanded cells in order, when [`GridSearcher::record_order`] is set.
    pub order: Vec<(usize, usize)>,
}

impl GridResult {
    /// The path length, `None` when no path was found.
    pub fn cost(&self) -> Option<f64> {
        self.path.as_ref().map(|p| p.cost)
    }
}

/// Bits of a [`Nodes::mark`] entry that hold the parent direction.
pub(crate) const DIR_BITS: u32 = 3;
/// The largest generation a 16-bit mark can hold (`2·g + 1` must fit in 13 bits).
const MAX_GENERATION: u16 = (1 << (16 - DIR_BITS - 1)) - 1;

/// The searcher's node table, split by how often each part is read.
///
/// * `mark`: 2 bytes per cell, read for every neighbour of every expansion: a stamp
///   (`2·generation`: reached in this query, `2·generation + 1`: expanded in this query,
///   anything else: untouched) and, in the low [`DIR_BITS`] bits, the direction (index
///   into [`DIRS`](super::DIRS)) in which the cell was reached from its parent.
/// * `g`: the cost from the start (8 bytes), written when a cell is reached and read
///   only when it is reached again or expanded.
/// * `parent`: the parent's index, used only by jump point search, whose parents are
///   not adjacent (A* and BFS recover the parent from the direction).
///
/// On a 512 × 512 map the marks take 0.5 MB and fit in the L2 cache, where a 16-byte
/// record per cell (4 MB) did not: most of A*'s time on mazes went to those misses.
#[derive(Clone, Debug)]
pub(crate) struct Nodes {
    pub(crate) mark: Vec<u16>,
    pub(crate) g: Vec<f64>,
    pub(crate) parent: Vec<u32>,
}

/// A reusable grid searcher: A*, weighted A*, Dijkstra, BFS and jump point search
/// over one grid size, its node table reused across queries (generation stamps).
///
/// # Example
/// ```
/// use piano_search::grid::{Connectivity, Grid, GridSearcher, Heuristic};
/// let mut grid = Grid::new(10, 10);
/// for y in 0..9 { grid.set_free(5, y, false); } // a wall with a gap at the bottom
/// let mut s = GridSearcher::new(&grid);
/// let r = s.astar(&grid, (0, 0), (9, 0), Connectivity::Eight, Heuristic::Octile, 1.0).unwrap();
/// let jps = s.jps(&grid, (0, 0), (9, 0)).unwrap();
/// assert!((r.cost().unwrap() - jps.cost().unwrap()).abs() < 1e-9);
/// assert!(jps.expansions < r.expansions);
/// ```
#[derive(Clone, Debug)]
pub struct GridSearcher {
    /// The node table, reused across queries (generation stamps, see [`Nodes`]).
    pub(crate) nodes: Nodes,
    /// The current query's generation, 1..=[`MAX_GENERATION`].
    pub(crate) generation: u16,
    pub(crate) heap: BinaryHeap<Open>,
    pub(crate) radix: RadixHeap,
    pub(crate) ring: BucketRing,
    /// Record the expansion order (for pictures); off by default (it costs time).
    pub record_order: bool,
}

impl GridSearcher {
    /// A searcher for grids of `grid`'s size.
    pub fn new(grid: &Grid) -> Self {
        let n = grid.padded_len();
        Self {
            nodes: Nodes {
                mark: vec![0; n],
                g: vec![f64::INFINITY; n],
                parent: vec![u32::MAX; n],
            },
            generation: 0,
            heap: BinaryHeap::with_capacity(1024),
            radix: RadixHeap::new(),
            ring: BucketRing::new(),
            record_order: false,
        }
    }

    /// Starts a new query: bumps the generation (clearing the marks only when the
    /// 13-bit stamp wraps around, once every 4095 queries).
    pub(crate) fn begin(&mut self, grid: &Grid) {
        if self.nodes.mark.len() != grid.padded_len() {
            *self = Self {
                record_order: self.record_order,
                ..Self::new(grid)
            };
        }
        self.heap.clear();
        self.radix.clear();
        self.ring.clear();
        if self.generation >= MAX_GENERATION {
            self.nodes.mark.fill(0);
            self.generation = 0;
        }
        self.generation += 1;
    }

    /// The stamps of the current query: (reached, expanded).
    #[inline(always)]
    pub(crate) fn stamps(&self) -> (u16, u16) {
        (2 * self.generation, 2 * self.generation + 1)
    }

    pub(crate) fn check_endpoints(
        grid: &Grid,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<(), SearchError> {
        for (what, (x, y)) in [("start", start), ("goal", goal)] {
            if !grid.in_bounds(x, y) {
                return Err(SearchError::OutOfBounds {
                    what,
                    x,
                    y,
                    width: grid.width(),
                    height: grid.height(),
                });
            }
            if !grid.is_free(x, y) {
                return Err(SearchError::Blocked { what, x, y });
            }
        }
        Ok(())
    }

    /// The cells from `start` to `cell` by the parent directions of the marks (A*, BFS).
    pub(crate) fn unwind_dirs(
        &self,
        grid: &Grid,
        start: usize,
        cell: usize,
    ) -> Vec<(usize, usize)> {
        let mut cells = vec![grid.cell(cell)];
        let mut c = cell;
        while c != start {
            let k = (self.nodes.mark[c] & ((1 << DIR_BITS) - 1)) as usize;
            c = (c as isize - offset(grid.pw, k)) as usize;
            cells.push(grid.cell(c));
        }
        cells.reverse();
        cells
    }

    /// A* with `f = g + weight·h` (weight 1: A*; heuristic [`Heuristic::Zero`]:
    /// Dijkstra).
    ///
    /// # Guarantees
    /// Optimal when `weight = 1` and the heuristic is admissible for `conn` (octile or
    /// Euclidean for [`Connectivity::Eight`]; any of them for [`Connectivity::Four`]);
    /// within `weight ×` the optimum otherwise (admissible `h`). Manhattan with
    /// diagonals is inadmissible and gives no guarantee. Cells are not reopened, which
    /// is exact for the consistent heuristics (all of the above when admissible) and
    /// bounded by `weight` for weighted A*.
    ///
    /// # Complexity
    /// With a consistent heuristic and weight 1: O(C + B) for the C cells touched and the
    /// sorting of the B entries that share a bucket of width 1/16 (O(1) per push and
    /// pop otherwise); with the binary heap O(C log C). No per-query allocation beyond
    /// the open list's growth.
    ///
    /// # References
    /// Hart, Nilsson, Raphael 1968; Pohl 1970 (weighted A*).
    pub fn astar(
        &mut self,
        grid: &Grid,
        start: (usize, usize),
        goal: (usize, usize),
        conn: Connectivity,
        heuristic: Heuristic,
        weight: f64,
    ) -> Result<GridResult, SearchError> {
        Self::check_endpoints(grid, start, goal)?;
        if !(weight.is_finite() && weight >= 1.0) {
            return Err(SearchError::BadWeight(weight));
        }
        self.begin(grid);
        let s = grid.index(start.0, start.1);
        let t = grid.index(goal.0, goal.1);
        // A consistent heuristic gives monotone keys, so the bucket ring can serve as the
        // open list; weighted A* and Manhattan-with-diagonals use the binary heap.
        let monotone =
            weight == 1.0 && !(conn == Connectivity::Eight && heuristic == Heuristic::Manhattan);
        let mut ring = std::mem::take(&mut self.ring);
        let mut heap = std::mem::take(&mut self.heap);
        let r = match (conn, heuristic, monotone) {
            // The hot case gets its own monomorphised loop with the octile heuristic inlined.
            (Connectivity::Eight, Heuristic::Octile, true) => {
                self.run_astar::<true, _>(grid, s, t, 1.0, octile, &mut ring)
            }
            (Connectivity::Eight, h, true) => {
                self.run_astar::<true, _>(grid, s, t, 1.0, move |dx, dy| h.eval(dx, dy), &mut ring)
            }
            (Connectivity::Four, h, true) => {
                self.run_astar::<false, _>(grid, s, t, 1.0, move |dx, dy| h.eval(dx, dy), &mut ring)
            }
            (Connectivity::Eight, h, false) => self.run_astar::<true, _>(
                grid,
                s,
                t,
                weight,
                move |dx, dy| h.eval(dx, dy),
                &mut heap,
            ),
            (Connectivity::Four, h, false) => self.run_astar::<false, _>(
                grid,
                s,
                t,
                weight,
                move |dx, dy| h.eval(dx, dy),
                &mut heap,
            ),
        };
        self.ring = ring;
        self.heap = heap;
        Ok(r)
    }

    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn run_astar<const EIGHT: bool, Q: OpenList>(
        &mut self,
        grid: &Grid,
        s: usize,
        t: usize,
        weight: f64,
        h: impl Fn(f64, f64) -> f64,
        open: &mut Q,
    ) -> GridResult {
        let (reached, closed) = self.stamps();
        let pw = grid.pw;
        let moves = &grid.moves[..];
        let (tx, ty) = (
            ((t as u32) % pw as u32) as f64,
            ((t as u32) / pw as u32) as f64,
        );
        let mark = &mut self.nodes.mark[..];
        let gs = &mut self.nodes.g[..];
        mark[s] = reached << DIR_BITS;
        gs[s] = 0.0;
        let (sx, sy) = (
            ((s as u32) % pw as u32) as f64,
            ((s as u32) / pw as u32) as f64,
        );
        open.push(weight * h(sx - tx, sy - ty), 0.0, s as u32);
        let mut expansions = 0usize;
        let mut order = Vec::new();
        while let Some((g_entry, cell)) = open.pop() {
            let c = cell as usize;
            if mark[c] >> DIR_BITS == closed || g_entry > gs[c] {
                continue;
            }
            mark[c] |= 1 << DIR_BITS; // reached (even) -> expanded (odd)
            let g = gs[c];
            expansions += 1;
            if self.record_order {
                order.push(grid.cell(c));
            }
            if c == t {
                let cells = self.unwind_dirs(grid, s, t);
                return GridResult {
                    path: Some(GridPath { cells, cost: g }),
                    expansions,
                    order,
                };
            }
            // The displacement to the goal of this cell; neighbours differ by ±1.
            let (hx, hy) = (
                ((cell % pw as u32) as f64) - tx,
                ((cell / pw as u32) as f64) - ty,
            );
            let legal = moves[c] & if EIGHT { 0xFF } else { 0x0F };
            // A macro rather than a closure, so the relaxation is always inlined. `$k` is
            // the direction (index into DIRS) from `c` to the neighbour `c + $off`.
            macro_rules! relax {
                ($k:expr, $off:expr, $cost:expr, $dx:expr, $dy:expr) => {{
                    if legal & (1 << $k) != 0 {
                        let m = (c as isize + $off) as usize;
                        let stamp = mark[m] >> DIR_BITS;
                        if stamp != closed {
                            let ng = g + $cost;
                            if stamp != reached || ng < gs[m] {
                                mark[m] = (reached << DIR_BITS) | $k;
                                gs[m] = ng;
                                open.push(ng + weight * h(hx + $dx, hy + $dy), ng, m as u32);
                            }
                        }
                    }
                }};
            }
            let p = pw as isize;
            relax!(0, 1, 1.0, 1.0, 0.0);
            relax!(1, -1, 1.0, -1.0, 0.0);
            relax!(2, p, 1.0, 0.0, 1.0);
            relax!(3, -p, 1.0, 0.0, -1.0);
            if EIGHT {
                relax!(4, p + 1, SQRT2, 1.0, 1.0);
                relax!(5, 1 - p, SQRT2, 1.0, -1.0);
                relax!(6, p - 1, SQRT2, -1.0, 1.0);
                relax!(7, -1 - p, SQRT2, -1.0, -1.0);
            }
        }
        GridResult {
            path: None,
            expansions,
            order,
        }
    }

    /// Breadth-first search: the path with the fewest steps (under `conn`); its `cost`
    /// is the geometric length of that path (not optimal with diagonals).
    ///
    /// # Guarantees
    /// Fewest steps; complete.
    ///
    /// # Complexity
    /// O(C) for the C cells touched.
    pub fn bfs(
        &mut self,
        grid: &Grid,
        start: (usize, usize),
        goal: (usize, usize),
        conn: Connectivity,
    ) -> Result<GridResult, SearchError> {
        Self::check_endpoints(grid, start, goal)?;
        self.begin(grid);
        let (reached, _) = self.stamps();
        let pw = grid.pw;
        let s = grid.index(start.0, start.1);
        let t = grid.index(goal.0, goal.1);
        let mut queue = VecDeque::from([s]);
        self.nodes.mark[s] = reached << DIR_BITS;
        let mut expansions = 0;
        let mut order = Vec::new();
        let ndirs = if conn == Connectivity::Eight { 8 } else { 4 };
        while let Some(c) = queue.pop_front() {
            expansions += 1;
            if self.record_order {
                order.push(grid.cell(c));
            }
            if c == t {
                let cells = self.unwind_dirs(grid, s, t);
                let cost = grid.path_length(&cells, conn).expect("BFS steps are legal");
                return Ok(GridResult {
                    path: Some(GridPath { cells, cost }),
                    expansions,
                    order,
                });
            }
            for k in 0..ndirs {
                let m = (c as isize + offset(pw, k)) as usize;
                if grid.moves[c] & (1 << k) != 0 && self.nodes.mark[m] >> DIR_BITS != reached {
                    self.nodes.mark[m] = (reached << DIR_BITS) | k as u16;
                    queue.push_back(m);
                }
            }
        }
        Ok(GridResult {
            path: None,
            expansions,
            order,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_corner_cutting() {
        let mut g = Grid::new(2, 2);
        g.set_free(1, 0, false);
        assert!(!g.step_allowed((0, 0), (1, 1), Connectivity::Eight));
        assert!(g.step_allowed((0, 0), (0, 1), Connectivity::Eight));
        let mut s = GridSearcher::new(&g);
        let r = s
            .astar(
                &g,
                (0, 0),
                (1, 1),
                Connectivity::Eight,
                Heuristic::Octile,
                1.0,
            )
            .unwrap();
        assert_eq!(r.cost(), Some(2.0));
        let j = s.jps(&g, (0, 0), (1, 1)).unwrap();
        assert_eq!(j.cost(), Some(2.0));
    }

    #[test]
    fn unreachable_and_blocked_endpoints() {
        let mut g = Grid::new(5, 5);
        for y in 0..5 {
            g.set_free(2, y, false);
        }
        let mut s = GridSearcher::new(&g);
        let r = s
            .astar(
                &g,
                (0, 0),
                (4, 4),
                Connectivity::Eight,
                Heuristic::Octile,
                1.0,
            )
            .unwrap();
        assert!(r.path.is_none());
        assert_eq!(r.expansions, 10);
        assert!(s.jps(&g, (0, 0), (4, 4)).unwrap().path.is_none());
        assert!(
            s.bfs(&g, (0, 0), (4, 4), Connectivity::Four)
                .unwrap()
                .path
                .is_none()
        );
        assert_eq!(
            s.astar(
                &g,
                (2, 2),
                (4, 4),
                Connectivity::Four,
                Heuristic::Manhattan,
                1.0
            ),
            Err(SearchError::Blocked {
                what: "start",
                x: 2,
                y: 2
            })
        );
        assert!(matches!(
            s.astar(
                &g,
                (0, 0),
                (9, 4),
                Connectivity::Four,
                Heuristic::Manhattan,
                1.0
            ),
            Err(SearchError::OutOfBounds { .. })
        ));
    }

    #[test]
    fn four_connected_and_heuristics_agree_with_dijkstra() {
        let g = Grid::from_fn(20, 15, |x, y| {
            (x * 7 + y * 3) % 5 != 0 || x == 0 || y == 0 || x == 19 || y == 14
        });
        let mut s = GridSearcher::new(&g);
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let d = s
                .astar(&g, (0, 0), (19, 14), conn, Heuristic::Zero, 1.0)
                .unwrap();
            for h in [Heuristic::Euclidean, Heuristic::natural(conn)] {
                let a = s.astar(&g, (0, 0), (19, 14), conn, h, 1.0).unwrap();
                assert!((a.cost().unwrap() - d.cost().unwrap()).abs() < 1e-9);
                assert!(a.expansions <= d.expansions);
                let p = a.path.unwrap();
                assert!((g.path_length(&p.cells, conn).unwrap() - p.cost).abs() < 1e-9);
            }
            let w = s
                .astar(&g, (0, 0), (19, 14), conn, Heuristic::natural(conn), 2.0)
                .unwrap();
            assert!(w.cost().unwrap() <= 2.0 * d.cost().unwrap() + 1e-9);
        }
        // Generic A* over the same grid agrees with the fast one.
        let generic = crate::astar(
            &(0usize, 0usize),
            |&(x, y)| g.neighbors(x, y, Connectivity::Eight),
            |&(x, y)| octile(x as f64 - 19.0, y as f64 - 14.0),
            |&c| c == (19, 14),
        )
        .unwrap();
        let fast = s
            .astar(
                &g,
                (0, 0),
                (19, 14),
                Connectivity::Eight,
                Heuristic::Octile,
                1.0,
            )
            .unwrap();
        assert!((generic.cost().unwrap() - fast.cost().unwrap()).abs() < 1e-9);
    }

    #[test]
    fn bfs_fewest_steps() {
        let g = Grid::new(6, 4);
        let mut s = GridSearcher::new(&g);
        s.record_order = true;
        let r = s.bfs(&g, (0, 0), (5, 3), Connectivity::Eight).unwrap();
        let p = r.path.unwrap();
        assert_eq!(p.cells.len(), 6);
        assert_eq!(r.order[0], (0, 0));
        let r4 = s.bfs(&g, (0, 0), (5, 3), Connectivity::Four).unwrap();
        assert_eq!(r4.cost(), Some(8.0));
    }
}

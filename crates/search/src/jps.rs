//! Jump point search on 8-connected grids **without corner cutting**.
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
//! # Guarantees
//! Optimal: the same lengths as A* with the octile heuristic (tested against every
//! scenario of the fixture maps).
//!
//! # Complexity
//! Worst case as A* (each cell is scanned O(1) times per jump direction through it), in
//! practice far fewer heap operations.
//!
//! # References
//! D. Harabor, A. Grastien, "Online graph pruning for pathfinding on grid maps", AAAI
//! 2011; "Improving jump point search", ICAPS 2014 (the no-corner-cutting rules).

use crate::SearchError;
use crate::grid::{
    DIR_BITS, DIRS, Grid, GridPath, GridResult, GridSearcher, OpenList, SQRT2, octile,
};

struct Ctx<'a> {
    free: &'a [bool],
    pw: isize,
    goal: isize,
}

impl Ctx<'_> {
    #[inline(always)]
    fn f(&self, i: isize) -> bool {
        self.free[i as usize]
    }

    /// Jumps horizontally from `c` (exclusive) in direction `dx`.
    #[inline]
    fn jump_h(&self, mut c: isize, dx: isize) -> Option<isize> {
        let pw = self.pw;
        loop {
            let n = c + dx;
            if !self.f(n) {
                return None;
            }
            c = n;
            if c == self.goal {
                return Some(c);
            }
            if (self.f(c - pw) && !self.f(c - dx - pw)) || (self.f(c + pw) && !self.f(c - dx + pw))
            {
                return Some(c);
            }
        }
    }

    /// Jumps vertically from `c` (exclusive) in direction `dy`.
    #[inline]
    fn jump_v(&self, mut c: isize, dy: isize) -> Option<isize> {
        let d = dy * self.pw;
        loop {
            let n = c + d;
            if !self.f(n) {
                return None;
            }
            c = n;
            if c == self.goal {
                return Some(c);
            }
            if (self.f(c - 1) && !self.f(c - 1 - d)) || (self.f(c + 1) && !self.f(c + 1 - d)) {
                return Some(c);
            }
        }
    }

    /// Jumps diagonally from `c` (exclusive).
    #[inline]
    fn jump_d(&self, mut c: isize, dx: isize, dy: isize) -> Option<isize> {
        let d = dy * self.pw;
        loop {
            if !(self.f(c + dx) && self.f(c + d) && self.f(c + dx + d)) {
                return None;
            }
            c += dx + d;
            if c == self.goal {
                return Some(c);
            }
            if self.jump_h(c, dx).is_some() || self.jump_v(c, dy).is_some() {
                return Some(c);
            }
        }
    }

    #[inline]
    fn jump(&self, c: isize, dx: isize, dy: isize) -> Option<isize> {
        match (dx, dy) {
            (_, 0) => self.jump_h(c, dx),
            (0, _) => self.jump_v(c, dy),
            _ => self.jump_d(c, dx, dy),
        }
    }
}

const ALL: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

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
        self.begin(grid);
        let pw = grid.pw;
        let s = grid.index(start.0, start.1);
        let t = grid.index(goal.0, goal.1);
        let ctx = Ctx {
            free: &grid.free,
            pw: pw as isize,
            goal: t as isize,
        };
        let (tx, ty) = ((t % pw) as f64, (t / pw) as f64);
        let h = |c: usize| octile((c % pw) as f64 - tx, (c / pw) as f64 - ty);
        let (reached, closed) = self.stamps();
        let nodes = &mut self.nodes;
        nodes.mark[s] = reached << DIR_BITS;
        nodes.g[s] = 0.0;
        nodes.parent[s] = u32::MAX;
        let mut open = std::mem::take(&mut self.radix);
        open.push(h(s), 0.0, s as u32);
        let mut expansions = 0usize;
        let mut order = Vec::new();
        let mut dirs: [(isize, isize); 8] = [(0, 0); 8];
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
                let cells = fill_in(&jumps);
                self.radix = open;
                return Ok(GridResult {
                    path: Some(GridPath { cells, cost: g }),
                    expansions,
                    order,
                });
            }
            let ci = c as isize;
            let ndirs = if c == s {
                dirs = ALL;
                8
            } else {
                let (dx, dy) = DIRS[(nodes.mark[c] & ((1 << DIR_BITS) - 1)) as usize];
                let mut k = 0;
                let mut push = |d: (isize, isize)| {
                    dirs[k] = d;
                    k += 1;
                };
                let pwi = pw as isize;
                if dx != 0 && dy != 0 {
                    push((dx, 0));
                    push((0, dy));
                    push((dx, dy));
                } else if dx != 0 {
                    push((dx, 0));
                    for side in [-1isize, 1] {
                        if ctx.f(ci + side * pwi) && !ctx.f(ci - dx + side * pwi) {
                            push((0, side));
                            push((dx, side));
                        }
                    }
                } else {
                    push((0, dy));
                    for side in [-1isize, 1] {
                        if ctx.f(ci + side) && !ctx.f(ci + side - dy * pwi) {
                            push((side, 0));
                            push((side, dy));
                        }
                    }
                }
                k
            };
            for &(dx, dy) in &dirs[..ndirs] {
                let Some(j) = ctx.jump(ci, dx, dy) else {
                    continue;
                };
                let j = j as usize;
                let (jx, jy) = ((j % pw) as f64, (j / pw) as f64);
                let (cx, cy) = ((c % pw) as f64, (c / pw) as f64);
                let steps = (jx - cx).abs().max((jy - cy).abs());
                let ng = g + if dx != 0 && dy != 0 {
                    steps * SQRT2
                } else {
                    steps
                };
                let stamp = nodes.mark[j] >> DIR_BITS;
                if stamp == closed || (stamp == reached && ng >= nodes.g[j]) {
                    continue;
                }
                nodes.mark[j] = (reached << DIR_BITS) | dir_index(dx, dy);
                nodes.g[j] = ng;
                nodes.parent[j] = c as u32;
                open.push(ng + h(j), ng, j as u32);
            }
        }
        self.radix = open;
        Ok(GridResult {
            path: None,
            expansions,
            order,
        })
    }
}

/// The index into [`DIRS`] of the direction `(dx, dy)`.
#[inline]
fn dir_index(dx: isize, dy: isize) -> u16 {
    DIRS.iter()
        .position(|&d| d == (dx, dy))
        .expect("a unit direction") as u16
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
    use crate::grid::{Connectivity, Grid, GridSearcher, Heuristic};

    /// Pseudo-random grids (a fixed linear congruential stream): JPS and A* agree on every
    /// pair of a sample, and JPS's filled-in path is legal and as long as reported.
    #[test]
    fn jps_equals_astar_on_random_grids() {
        let mut state = 12345u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as usize
        };
        for density in [10, 25, 35] {
            let g = Grid::from_fn(40, 30, |_, _| next() % 100 >= density);
            let mut s = GridSearcher::new(&g);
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
}

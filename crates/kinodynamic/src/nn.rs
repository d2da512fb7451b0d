//! Nearest neighbours for planar systems: a uniform grid over the robot's position that
//! supports removal (SST deletes the nodes it prunes).
//!
//! Every built-in system's metric is at least the Euclidean distance of the positions
//! (`d(a, b) ≥ ‖p(a) − p(b)‖`, see [`ControlSystem`](crate::ControlSystem)'s contract),
//! so a search may skip every cell whose nearest point is farther from the query's
//! position than the best distance found so far. Searching rings of cells outwards from
//! the query's cell and stopping when the unsearched region is provably too far gives the
//! **exact** nearest neighbour in the system's own metric — weighted SE(2), SE(2) × R²,
//! Dubins or Reeds–Shepp lengths alike — while computing that metric only for states in
//! the few cells around the query.
//!
//! # Complexity
//! Insertion and removal O(1) (amortised: the grid doubles its resolution when cells
//! hold more than 8 states on average, which rebuilds it in O(n)). A nearest query
//! computes the metric for the states of the cells it visits.
//!
//! # Guarantees
//! Exact: results equal the linear scan's, ties broken by the smaller id (tested with
//! proptest against the linear scan).

use piano_cspace::Real;

const ABSENT: u32 = u32::MAX;

/// A grid index over ids with planar positions.
#[derive(Clone, Debug)]
pub struct PlanarGrid {
    low: [Real; 2],
    high: [Real; 2],
    cell: Real,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
    /// Per id: (cell, slot in the cell), `ABSENT` when not stored.
    loc: Vec<(u32, u32)>,
    pos: Vec<[Real; 2]>,
    len: usize,
}

impl PlanarGrid {
    /// An empty grid over the box `[low, high]` (positions outside are stored in the
    /// border cells; results stay exact).
    pub fn new(low: [Real; 2], high: [Real; 2]) -> Self {
        let mut g = Self {
            low,
            high,
            cell: 1.0,
            nx: 1,
            ny: 1,
            cells: Vec::new(),
            loc: Vec::new(),
            pos: Vec::new(),
            len: 0,
        };
        g.set_resolution(8);
        g
    }

    fn set_resolution(&mut self, per_side: usize) {
        let w = (self.high[0] - self.low[0]).max(1e-9);
        let h = (self.high[1] - self.low[1]).max(1e-9);
        self.cell = w.max(h) / per_side as Real;
        self.nx = ((w / self.cell).ceil() as usize).max(1);
        self.ny = ((h / self.cell).ceil() as usize).max(1);
        self.cells = vec![Vec::new(); self.nx * self.ny];
        for id in 0..self.loc.len() {
            if self.loc[id].0 != ABSENT {
                let c = self.cell_of(self.pos[id]);
                self.loc[id] = (c as u32, self.cells[c].len() as u32);
                self.cells[c].push(id as u32);
            }
        }
    }

    #[inline]
    fn coords(&self, p: [Real; 2]) -> (usize, usize) {
        let fx = ((p[0] - self.low[0]) / self.cell).floor();
        let fy = ((p[1] - self.low[1]) / self.cell).floor();
        let i = if fx.is_nan() || fx < 0.0 {
            0
        } else {
            (fx as usize).min(self.nx - 1)
        };
        let j = if fy.is_nan() || fy < 0.0 {
            0
        } else {
            (fy as usize).min(self.ny - 1)
        };
        (i, j)
    }

    #[inline]
    fn cell_of(&self, p: [Real; 2]) -> usize {
        let (i, j) = self.coords(p);
        j * self.nx + i
    }

    /// The number of stored ids.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Removes everything.
    pub fn clear(&mut self) {
        self.loc.clear();
        self.pos.clear();
        self.len = 0;
        self.set_resolution(8);
    }

    /// Whether `id` is stored.
    pub fn contains(&self, id: u32) -> bool {
        self.loc.get(id as usize).is_some_and(|l| l.0 != ABSENT)
    }

    /// Stores `id` at position `p` (replacing an earlier entry of the same id).
    pub fn insert(&mut self, id: u32, p: [Real; 2]) {
        if self.contains(id) {
            self.remove(id);
        }
        let k = id as usize;
        if self.loc.len() <= k {
            self.loc.resize(k + 1, (ABSENT, 0));
            self.pos.resize(k + 1, [0.0; 2]);
        }
        let c = self.cell_of(p);
        self.pos[k] = p;
        self.loc[k] = (c as u32, self.cells[c].len() as u32);
        self.cells[c].push(id);
        self.len += 1;
        if self.len > 8 * self.cells.len() && self.nx.max(self.ny) < 1024 {
            let per_side = 2 * self.nx.max(self.ny);
            self.set_resolution(per_side);
        }
    }

    /// Removes `id` (nothing happens when it is not stored).
    pub fn remove(&mut self, id: u32) {
        if !self.contains(id) {
            return;
        }
        let (c, slot) = self.loc[id as usize];
        let cell = &mut self.cells[c as usize];
        cell.swap_remove(slot as usize);
        if let Some(&moved) = cell.get(slot as usize) {
            self.loc[moved as usize].1 = slot;
        }
        self.loc[id as usize] = (ABSENT, 0);
        self.len -= 1;
    }

    /// The stored id nearest to the query in the metric `dist` (which must be at least
    /// the Euclidean distance between `p` and the stored positions), with its distance;
    /// ties go to the smaller id.
    pub fn nearest(&self, p: [Real; 2], mut dist: impl FnMut(u32) -> Real) -> Option<(u32, Real)> {
        if self.len == 0 {
            return None;
        }
        let (ci, cj) = self.coords(p);
        let mut best: Option<(u32, Real)> = None;
        let max_r = self.nx.max(self.ny);
        for r in 0..=max_r {
            let (i0, i1) = (ci as isize - r as isize, ci as isize + r as isize);
            let (j0, j1) = (cj as isize - r as isize, cj as isize + r as isize);
            let mut visit = |i: isize, j: isize, best: &mut Option<(u32, Real)>| {
                if i < 0 || j < 0 || i >= self.nx as isize || j >= self.ny as isize {
                    return;
                }
                for &id in &self.cells[j as usize * self.nx + i as usize] {
                    let d = dist(id);
                    match *best {
                        Some((bid, bd)) if d > bd || (d == bd && id > bid) => {}
                        _ => *best = Some((id, d)),
                    }
                }
            };
            if r == 0 {
                visit(ci as isize, cj as isize, &mut best);
            } else {
                for i in i0..=i1 {
                    visit(i, j0, &mut best);
                    visit(i, j1, &mut best);
                }
                for j in (j0 + 1)..j1 {
                    visit(i0, j, &mut best);
                    visit(i1, j, &mut best);
                }
            }
            // Everything not yet visited lies outside the square of rings 0..=r.
            let covers_all =
                i0 <= 0 && j0 <= 0 && i1 >= self.nx as isize - 1 && j1 >= self.ny as isize - 1;
            if covers_all {
                break;
            }
            if let Some((_, bd)) = best {
                let left = p[0] - (self.low[0] + i0 as Real * self.cell);
                let right = self.low[0] + (i1 + 1) as Real * self.cell - p[0];
                let down = p[1] - (self.low[1] + j0 as Real * self.cell);
                let up = self.low[1] + (j1 + 1) as Real * self.cell - p[1];
                let mut bound = Real::INFINITY;
                if i0 > 0 {
                    bound = bound.min(left);
                }
                if i1 < self.nx as isize - 1 {
                    bound = bound.min(right);
                }
                if j0 > 0 {
                    bound = bound.min(down);
                }
                if j1 < self.ny as isize - 1 {
                    bound = bound.min(up);
                }
                if bd < bound {
                    break;
                }
            }
        }
        best
    }

    /// Every stored id within `radius` of the query (inclusive) in the metric `dist`,
    /// closest first (ties by id), into `out` (cleared first).
    pub fn within_radius(
        &self,
        p: [Real; 2],
        radius: Real,
        mut dist: impl FnMut(u32) -> Real,
        out: &mut Vec<(u32, Real)>,
    ) {
        out.clear();
        if self.len == 0 || radius.is_nan() || radius < 0.0 {
            return;
        }
        let (i0, j0) = self.coords([p[0] - radius, p[1] - radius]);
        let (i1, j1) = self.coords([p[0] + radius, p[1] + radius]);
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &id in &self.cells[j * self.nx + i] {
                    let d = dist(id);
                    if d <= radius {
                        out.push((id, d));
                    }
                }
            }
        }
        out.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn se2(a: &[Real; 3], b: &[Real; 3]) -> Real {
        let d = piano_geom::angle_difference(a[2], b[2]).abs();
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() + 0.5 * d
    }

    proptest! {
        #[test]
        fn nearest_and_radius_agree_with_the_linear_scan(
            pts in proptest::collection::vec((-12.0..12.0f64, -12.0..12.0f64, -3.0..3.0f64), 1..400),
            queries in proptest::collection::vec((-14.0..14.0f64, -14.0..14.0f64, -3.0..3.0f64), 1..20),
            removals in proptest::collection::vec(0usize..400, 0..100),
            radius in 0.0..6.0f64,
        ) {
            let states: Vec<[Real; 3]> = pts.iter().map(|&(x, y, t)| [x, y, t]).collect();
            let mut g = PlanarGrid::new([-10.0, -10.0], [10.0, 10.0]);
            let mut alive = vec![true; states.len()];
            for (i, s) in states.iter().enumerate() {
                g.insert(i as u32, [s[0], s[1]]);
            }
            for r in removals {
                if r < states.len() {
                    g.remove(r as u32);
                    alive[r] = false;
                }
            }
            prop_assert_eq!(g.len(), alive.iter().filter(|&&a| a).count());
            let mut out = Vec::new();
            for &(x, y, t) in &queries {
                let q = [x, y, t];
                let want = states.iter().enumerate().filter(|(i, _)| alive[*i])
                    .map(|(i, s)| (i as u32, se2(&q, s)))
                    .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
                let got = g.nearest([x, y], |id| se2(&q, &states[id as usize]));
                prop_assert_eq!(got, want);
                g.within_radius([x, y], radius, |id| se2(&q, &states[id as usize]), &mut out);
                let mut want: Vec<(u32, Real)> = states.iter().enumerate().filter(|(i, _)| alive[*i])
                    .map(|(i, s)| (i as u32, se2(&q, s))).filter(|p| p.1 <= radius).collect();
                want.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
                prop_assert_eq!(&out, &want);
            }
        }
    }
}

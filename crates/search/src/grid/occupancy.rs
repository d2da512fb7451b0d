//! The occupancy grid: free and blocked cells, their legal steps, and the movement rules.

/// √2, the cost of a diagonal step.
pub const SQRT2: f64 = std::f64::consts::SQRT_2;

/// Which steps are allowed on the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Connectivity {
    /// North, south, east, west; cost 1.
    Four,
    /// Also the diagonals (cost √2), without corner cutting (Moving AI rules).
    Eight,
}

/// A rectangular occupancy grid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid {
    width: usize,
    height: usize,
    /// Padded width (`width + 2`).
    pub(crate) pw: usize,
    /// `(width + 2) × (height + 2)` cells, the border blocked.
    pub(crate) free: Vec<bool>,
    /// Per padded cell, the legal 8-connected steps (bit `k` for direction `DIRS[k]`,
    /// the diagonals only when both side cells are free; 0 for a blocked cell), kept up
    /// to date by [`Grid::set_free`]. One byte replaces the eight neighbour tests of an
    /// expansion.
    pub(crate) moves: Vec<u8>,
}

impl Grid {
    /// A grid of `width × height` free cells.
    ///
    /// It allocates two bytes per cell of the `(width + 2) × (height + 2)` padded grid,
    /// whatever the sizes: input-driven sizes go through the readers, which cap them
    /// at [`MAX_CELLS`](super::MAX_CELLS) and at the input's length.
    pub fn new(width: usize, height: usize) -> Self {
        let pw = width + 2;
        let mut free = vec![false; pw * (height + 2)];
        for y in 0..height {
            for x in 0..width {
                free[(y + 1) * pw + x + 1] = true;
            }
        }
        let mut g = Self {
            width,
            height,
            pw,
            moves: vec![0; free.len()],
            free,
        };
        g.rebuild_moves();
        g
    }

    /// Recomputes the legal steps of padded cell `i` from the free flags.
    fn update_moves(&mut self, i: usize) {
        let pw = self.pw;
        let (x, y) = (i % pw, i / pw);
        if x == 0 || y == 0 || x == pw - 1 || y * pw + pw >= self.free.len() || !self.free[i] {
            self.moves[i] = 0;
            return;
        }
        let f = |k: usize| self.free[(i as isize + offset(pw, k)) as usize];
        let mut m = 0u8;
        for k in 0..4 {
            m |= (f(k) as u8) << k;
        }
        // SE needs E and S, NE needs E and N, SW needs W and S, NW needs W and N.
        for (k, (a, b)) in [(4, (0, 2)), (5, (0, 3)), (6, (1, 2)), (7, (1, 3))] {
            m |= ((f(k) && f(a) && f(b)) as u8) << k;
        }
        self.moves[i] = m;
    }

    /// A grid whose cell `(x, y)` is free when `is_free(x, y)`.
    pub fn from_fn(
        width: usize,
        height: usize,
        mut is_free: impl FnMut(usize, usize) -> bool,
    ) -> Self {
        let mut g = Self::new(width, height);
        for y in 0..height {
            for x in 0..width {
                let i = g.index(x, y);
                g.free[i] = is_free(x, y);
            }
        }
        g.rebuild_moves();
        g
    }

    /// Recomputes every cell's legal steps (after writing `free` directly).
    pub(super) fn rebuild_moves(&mut self) {
        for i in 0..self.free.len() {
            self.update_moves(i);
        }
    }

    /// Number of columns.
    #[inline]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    #[inline]
    pub fn height(&self) -> usize {
        self.height
    }

    /// Whether `(x, y)` is inside the grid.
    #[inline]
    pub fn in_bounds(&self, x: usize, y: usize) -> bool {
        x < self.width && y < self.height
    }

    /// Whether `(x, y)` is inside the grid and free (outside cells count as blocked).
    #[inline]
    pub fn is_free(&self, x: usize, y: usize) -> bool {
        self.in_bounds(x, y) && self.free[self.index(x, y)]
    }

    /// Marks `(x, y)` free or blocked.
    ///
    /// # Panics
    /// If `(x, y)` is outside the grid.
    pub fn set_free(&mut self, x: usize, y: usize, free: bool) {
        assert!(self.in_bounds(x, y), "cell ({x}, {y}) outside the grid");
        let i = self.index(x, y);
        if self.free[i] == free {
            return;
        }
        self.free[i] = free;
        for dy in [-(self.pw as isize), 0, self.pw as isize] {
            for dx in [-1, 0, 1] {
                self.update_moves((i as isize + dx + dy) as usize);
            }
        }
    }

    /// The legal steps from `(x, y)` as a bit set over the eight directions E, W, S, N,
    /// SE, NE, SW, NW (bit 0 is E; diagonals only without corner cutting; 0 for a blocked
    /// or outside cell).
    #[inline]
    pub fn moves(&self, x: usize, y: usize) -> u8 {
        if self.in_bounds(x, y) {
            self.moves[self.index(x, y)]
        } else {
            0
        }
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.free.iter().filter(|&&f| f).count()
    }

    /// The internal (padded) index of a cell.
    #[inline]
    pub(crate) fn index(&self, x: usize, y: usize) -> usize {
        (y + 1) * self.pw + x + 1
    }

    /// The cell of an internal index.
    #[inline]
    pub(crate) fn cell(&self, i: usize) -> (usize, usize) {
        (i % self.pw - 1, i / self.pw - 1)
    }

    /// Number of internal (padded) indices.
    #[inline]
    pub(crate) fn padded_len(&self) -> usize {
        self.free.len()
    }

    /// Whether a single step from `a` to `b` is legal under `conn` (adjacent, both free,
    /// and for a diagonal both side cells free).
    pub fn step_allowed(&self, a: (usize, usize), b: (usize, usize), conn: Connectivity) -> bool {
        let dx = b.0 as isize - a.0 as isize;
        let dy = b.1 as isize - a.1 as isize;
        if !self.is_free(a.0, a.1) || !self.is_free(b.0, b.1) || dx.abs() > 1 || dy.abs() > 1 {
            return false;
        }
        match (dx, dy) {
            (0, 0) => false,
            (0, _) | (_, 0) => true,
            _ => conn == Connectivity::Eight && self.is_free(b.0, a.1) && self.is_free(a.0, b.1),
        }
    }

    /// The length of a cell path (sum of 1 and √2 steps), or `None` when a step is
    /// illegal under `conn`.
    pub fn path_length(&self, path: &[(usize, usize)], conn: Connectivity) -> Option<f64> {
        let mut len = 0.0;
        for w in path.windows(2) {
            if !self.step_allowed(w[0], w[1], conn) {
                return None;
            }
            len += if w[0].0 != w[1].0 && w[0].1 != w[1].1 {
                SQRT2
            } else {
                1.0
            };
        }
        Some(len)
    }

    /// The legal neighbours of a cell with their step costs, in the fixed order E, W, S,
    /// N, then SE, NE, SW, NW (S is +y).
    pub fn neighbors(&self, x: usize, y: usize, conn: Connectivity) -> Vec<((usize, usize), f64)> {
        let mut out = Vec::with_capacity(8);
        if !self.is_free(x, y) {
            return out;
        }
        let i = self.index(x, y) as isize;
        let pw = self.pw as isize;
        let f = |j: isize| self.free[j as usize];
        for d in [1, -1, pw, -pw] {
            if f(i + d) {
                out.push((self.cell((i + d) as usize), 1.0));
            }
        }
        if conn == Connectivity::Eight {
            for (a, b) in [(1, pw), (1, -pw), (-1, pw), (-1, -pw)] {
                if f(i + a) && f(i + b) && f(i + a + b) {
                    out.push((self.cell((i + a + b) as usize), SQRT2));
                }
            }
        }
        out
    }
}

/// The eight step directions `(dx, dy)` in the order the node table stores parent
/// directions: E, W, S, N, SE, NE, SW, NW (S is +y).
pub(crate) const DIRS: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

/// The index offset of direction `k` of [`DIRS`] on a grid of padded width `pw`.
#[inline(always)]
pub(crate) fn offset(pw: usize, k: usize) -> isize {
    DIRS[k].0 + DIRS[k].1 * pw as isize
}

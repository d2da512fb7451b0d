//! Occupancy grids, their heuristics, the Moving AI file formats, and fast grid search.
//!
//! A [`Grid`] stores one `bool` per cell (free or blocked) in a flat array with a blocked
//! border of one cell, so neighbour tests need no bounds checks, and one byte per cell
//! with its legal steps (a bit per direction, corner cutting already excluded), so an
//! expansion reads one byte instead of testing eight neighbours. Cells are addressed by
//! `(x, y)` with `(0, 0)` the upper-left cell, x the column and y the row, as in the
//! Moving AI files.
//!
//! # Movement rules
//! * [`Connectivity::Four`]: the four cardinal steps, cost 1.
//! * [`Connectivity::Eight`]: also the diagonal steps, cost √2, **without corner
//!   cutting**: a diagonal step from `(x, y)` to `(x+dx, y+dy)` is legal only when the
//!   target and both side cells `(x+dx, y)` and `(x, y+dy)` are free. These are the
//!   rules that reproduce the optimal lengths of the Moving AI scenarios.
//!
//! # The fast searcher
//! [`GridSearcher`] keeps its node table in flat arrays indexed by cell and **reuses it
//! across queries**: each query bumps a generation counter instead of clearing the
//! arrays, so a query costs only what it touches. The table is split by how often each
//! part is read: a 2-byte mark per cell (stamp and parent direction, read for every
//! neighbour) apart from the 8-byte g-values (read only when a cell is reached again),
//! so the hot part of a 512 × 512 map (0.5 MB) stays in the L2 cache. With a consistent
//! heuristic (A*, Dijkstra) the open list is a ring of buckets of width 1/16 covering
//! the 2√2 spread of `f` values that grid search can have open at once, the bucket
//! being popped kept sorted (exact order; among equal `f` the last generated, deeper node
//! first); weighted A* and the inconsistent Manhattan-with-diagonals use a binary heap of
//! `(f, g, cell)` with the generic searches' tie-breaking (smaller f, then larger g).
//!
//! Measured on the Moving AI set (`docs/benchmarks.md`): these three changes (compact
//! marks, step masks, the bucket ring) made grid A* about twice as fast as with a
//! 16-byte node record and a radix heap.

mod open;

use crate::SearchError;
pub(crate) use open::{BucketRing, Open, OpenList, RadixHeap};
use std::collections::{BinaryHeap, VecDeque};
use std::path::{Path, PathBuf};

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

/// A heuristic on grid cells (distances in cells).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Heuristic {
    /// Always 0 (A* becomes Dijkstra).
    Zero,
    /// `|dx| + |dy|`: exact on an empty 4-connected grid; inadmissible with diagonals.
    Manhattan,
    /// `max + (√2 − 1)·min`: exact on an empty 8-connected grid.
    Octile,
    /// `√(dx² + dy²)`: admissible for both connectivities, weaker than the others.
    Euclidean,
}

/// `|dx| + |dy|`.
#[inline]
pub fn manhattan(dx: f64, dy: f64) -> f64 {
    dx.abs() + dy.abs()
}

/// The octile distance: `max(|dx|, |dy|) + (√2 − 1)·min(|dx|, |dy|)`, the length of the
/// shortest 8-connected path on an empty grid.
#[inline]
pub fn octile(dx: f64, dy: f64) -> f64 {
    let (a, b) = (dx.abs(), dy.abs());
    let (hi, lo) = if a > b { (a, b) } else { (b, a) };
    hi + (SQRT2 - 1.0) * lo
}

/// The Euclidean distance `√(dx² + dy²)`.
#[inline]
pub fn euclidean(dx: f64, dy: f64) -> f64 {
    (dx * dx + dy * dy).sqrt()
}

impl Heuristic {
    /// The estimate for a displacement `(dx, dy)`.
    #[inline]
    pub fn eval(self, dx: f64, dy: f64) -> f64 {
        match self {
            Heuristic::Zero => 0.0,
            Heuristic::Manhattan => manhattan(dx, dy),
            Heuristic::Octile => octile(dx, dy),
            Heuristic::Euclidean => euclidean(dx, dy),
        }
    }

    /// The heuristic that is exact on an empty grid of this connectivity.
    pub fn natural(conn: Connectivity) -> Self {
        match conn {
            Connectivity::Four => Heuristic::Manhattan,
            Connectivity::Eight => Heuristic::Octile,
        }
    }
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
    /// at [`MAX_CELLS`] and at the input's length.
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
    fn rebuild_moves(&mut self) {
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

    /// Parses a Moving AI `.map` file's text (`type octile`, `height H`, `width W`,
    /// `map`, then H rows). `.`, `G` and `S` are free; `@`, `O`, `T` and `W` blocked.
    /// `file` names the text in error messages.
    ///
    /// # Limits
    /// `H` and `W` are at least 1 and `H × W` at most [`MAX_CELLS`]; the declared size is
    /// checked against the text's length (every cell needs a character) before anything
    /// is allocated, so memory stays proportional to the input. Each error names the
    /// file and the 1-based line and echoes at most 60 characters of the input.
    pub fn parse_movingai(text: &str, file: &Path) -> Result<Self, SearchError> {
        let err = |line: usize, message: String| SearchError::Parse {
            file: file.to_path_buf(),
            line,
            message,
        };
        let last_line = text.lines().count().max(1);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
        let mut header = |want: &str| -> Result<(usize, String), SearchError> {
            match lines.next() {
                Some((n, l)) => {
                    let mut parts = l.split_whitespace();
                    if parts.next() != Some(want) {
                        return Err(err(n, format!("expected `{want} ...`, found {}", echo(l))));
                    }
                    Ok((n, parts.collect::<Vec<_>>().join(" ")))
                }
                None => Err(err(
                    last_line,
                    format!("the file ends before the `{want}` line"),
                )),
            }
        };
        let (n, ty) = header("type")?;
        if ty != "octile" {
            return Err(err(
                n,
                format!("unsupported map type {} (only `octile`)", echo(&ty)),
            ));
        }
        let mut side = |what: &str| -> Result<(usize, usize), SearchError> {
            let (n, v) = header(what)?;
            match v.parse::<usize>() {
                Ok(x) if (1..=MAX_CELLS).contains(&x) => Ok((n, x)),
                _ => Err(err(
                    n,
                    format!(
                        "{what} {} is not a whole number from 1 to {MAX_CELLS}",
                        echo(&v)
                    ),
                )),
            }
        };
        let (_, height) = side("height")?;
        let (n, width) = side("width")?;
        match width.checked_mul(height) {
            Some(c) if c <= MAX_CELLS => {}
            _ => {
                return Err(err(
                    n,
                    format!(
                        "a {width} x {height} map has more than {MAX_CELLS} cells (the most this reader accepts)"
                    ),
                ));
            }
        }
        // Every cell needs a character: reject a header that promises more than the text
        // holds before allocating the grid.
        if width * height > text.len() {
            return Err(err(
                n,
                format!(
                    "the header declares a {width} x {height} map ({} cells) but the file has only {} bytes",
                    width * height,
                    text.len()
                ),
            ));
        }
        let (n, rest) = header("map")?;
        if !rest.is_empty() {
            return Err(err(
                n,
                format!("unexpected text {} after `map`", echo(&rest)),
            ));
        }
        let mut grid = Grid::new(width, height);
        for y in 0..height {
            let Some((n, row)) = lines.next() else {
                return Err(err(
                    last_line,
                    format!("the map has {y} rows, the header says height {height}"),
                ));
            };
            if row.len() != width {
                return Err(err(
                    n,
                    format!(
                        "row {y} has {} characters, the header says width {width}",
                        row.len()
                    ),
                ));
            }
            for (x, c) in row.bytes().enumerate() {
                let free = match c {
                    b'.' | b'G' | b'S' => true,
                    b'@' | b'O' | b'T' | b'W' => false,
                    _ => {
                        let ch = row[x..].chars().next().unwrap_or('?');
                        return Err(err(
                            n,
                            format!(
                                "column {}: unknown terrain character {ch:?} (allowed: . G S @ O T W)",
                                x + 1
                            ),
                        ));
                    }
                };
                let i = grid.index(x, y);
                grid.free[i] = free;
            }
        }
        grid.rebuild_moves();
        for (n, l) in lines {
            if !l.trim().is_empty() {
                return Err(err(n, "text after the last map row".into()));
            }
        }
        Ok(grid)
    }

    /// [`Grid::parse_movingai`] on raw bytes (the entry point for fuzzing): text that is
    /// not UTF-8 is an error naming its line.
    pub fn parse_movingai_bytes(bytes: &[u8], file: &Path) -> Result<Self, SearchError> {
        Self::parse_movingai(utf8(bytes, file)?, file)
    }

    /// Reads a Moving AI `.map` file.
    pub fn load_movingai(path: &Path) -> Result<Self, SearchError> {
        Self::parse_movingai_bytes(&read(path)?, path)
    }
}

/// The most cells a `.map` (and a `.map.scen`'s declared map) may have: 2^26, an
/// 8192 × 8192 map (the largest Moving AI maps have about 1.5 million cells), so cell
/// indices fit in 32 bits. Memory per cell: 2 bytes for the grid, 14 for
/// [`GridSearcher`]'s table, 16 more for a JPS+ jump table, 72 for LPA* / D* Lite (at
/// the cap: about 1 GiB for A*, 4.5 GiB for D* Lite).
pub const MAX_CELLS: usize = 1 << 26;

/// How many characters of an input token an error message repeats.
const ECHO_CHARS: usize = 60;

/// A token quoted for an error message, cut to [`ECHO_CHARS`] characters with `…`.
pub(crate) fn echo(s: &str) -> String {
    if s.chars().count() <= ECHO_CHARS {
        format!("{s:?}")
    } else {
        let cut: String = s.chars().take(ECHO_CHARS).collect();
        format!("{:?}…", cut)
    }
}

/// The largest `.map` or `.map.scen` file the loaders read: 256 MiB (a map of
/// [`MAX_CELLS`] cells takes 64 MiB). Larger inputs (or endless ones such as `/dev/zero`)
/// are refused after reading one byte more than this.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Reads a file's bytes (at most [`MAX_INPUT_BYTES`]), naming it in the error.
fn read(path: &Path) -> Result<Vec<u8>, SearchError> {
    use std::io::Read as _;
    let io = |e: std::io::Error| SearchError::Io {
        file: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(SearchError::Io {
            file: path.to_path_buf(),
            message: format!(
                "larger than {MAX_INPUT_BYTES} bytes (256 MiB), the most the Moving AI readers accept"
            ),
        });
    }
    Ok(bytes)
}

/// The text of `bytes`, or an error naming the line of the first byte that is not UTF-8.
fn utf8<'a>(bytes: &'a [u8], file: &Path) -> Result<&'a str, SearchError> {
    std::str::from_utf8(bytes).map_err(|e| SearchError::Parse {
        file: file.to_path_buf(),
        line: 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count(),
        message: "the text is not UTF-8".into(),
    })
}

/// One problem of a Moving AI `.map.scen` file.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The bucket (`floor(optimal / 4)` in the official files).
    pub bucket: usize,
    /// The map name as written (a relative path; look up its file name next to the scen).
    pub map: String,
    /// Map width as written.
    pub map_width: usize,
    /// Map height as written.
    pub map_height: usize,
    /// Start cell `(x, y)`.
    pub start: (usize, usize),
    /// Goal cell `(x, y)`.
    pub goal: (usize, usize),
    /// The optimal length as written.
    pub optimal: f64,
    /// How many decimals the optimal length was printed with.
    pub decimals: usize,
    /// The 1-based line in the file.
    pub line: usize,
}

impl Scenario {
    /// How close a computed length must be to [`Scenario::optimal`]: 1e-4, or one unit
    /// of the last printed digit when the file printed fewer than 4 decimals (some
    /// scenario files print 6 significant digits, truncated rather than rounded: the
    /// optimum 378.764502 appears as `378.764`).
    pub fn tolerance(&self) -> f64 {
        let printed = 10f64.powi(-(self.decimals as i32)) + 1e-9;
        printed.max(1e-4)
    }

    /// Whether `length` matches the optimum within [`Scenario::tolerance`].
    pub fn matches(&self, length: f64) -> bool {
        (length - self.optimal).abs() <= self.tolerance()
    }
}

/// Parses the text of a Moving AI `.map.scen` file (`version 1` then tab- or
/// space-separated lines of 9 fields). `file` names the text in error messages.
///
/// # Limits
/// The declared map has sides of at least 1 and at most [`MAX_CELLS`] cells; start and
/// goal lie inside it; the optimal length is finite, non-negative and at most twice the
/// map's cells (longer than any path). Memory is proportional to the text. Errors name
/// the file and the 1-based line and echo at most 60 characters of a token.
pub fn parse_scenarios(text: &str, file: &Path) -> Result<Vec<Scenario>, SearchError> {
    let err = |line: usize, message: String| SearchError::Parse {
        file: file.to_path_buf(),
        line,
        message,
    };
    let mut out = Vec::new();
    let mut seen_version = false;
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        if !seen_version {
            let mut p = line.split_whitespace();
            if p.next() != Some("version") {
                return Err(err(
                    n,
                    format!("expected `version 1`, found {}", echo(line)),
                ));
            }
            match p.next() {
                Some("1") | Some("1.0") => {}
                v => {
                    return Err(err(
                        n,
                        format!(
                            "unsupported scenario version {} (only 1)",
                            echo(v.unwrap_or(""))
                        ),
                    ));
                }
            }
            seen_version = true;
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 9 {
            return Err(err(n, format!("expected 9 fields, found {}", f.len())));
        }
        let num = |k: usize, what: &str| -> Result<usize, SearchError> {
            f[k].parse().map_err(|_| {
                err(
                    n,
                    format!(
                        "field {} ({what}) {} is not a whole number",
                        k + 1,
                        echo(f[k])
                    ),
                )
            })
        };
        let optimal: f64 = f[8].parse().map_err(|_| {
            err(
                n,
                format!("field 9 (optimal length) {} is not a number", echo(f[8])),
            )
        })?;
        if !(optimal.is_finite() && optimal >= 0.0) {
            return Err(err(
                n,
                format!("optimal length {optimal:?} is not a non-negative number"),
            ));
        }
        let s = Scenario {
            bucket: num(0, "bucket")?,
            map: f[1].to_string(),
            map_width: num(2, "map width")?,
            map_height: num(3, "map height")?,
            start: (num(4, "start x")?, num(5, "start y")?),
            goal: (num(6, "goal x")?, num(7, "goal y")?),
            optimal,
            decimals: f[8].split('.').nth(1).map_or(0, str::len).min(17),
            line: n,
        };
        match s.map_width.checked_mul(s.map_height) {
            Some(c) if (1..=MAX_CELLS).contains(&c) => {}
            _ => {
                return Err(err(
                    n,
                    format!(
                        "a {} x {} map: both sides must be at least 1 and the map at most {MAX_CELLS} cells",
                        s.map_width, s.map_height
                    ),
                ));
            }
        }
        // A shortest path visits each cell at most once, in steps of at most √2.
        let bound = 2.0 * (s.map_width * s.map_height) as f64;
        if s.optimal > bound {
            return Err(err(
                n,
                format!(
                    "optimal length {:?} exceeds {bound}, twice the map's cells (no path is that long)",
                    s.optimal
                ),
            ));
        }
        for (what, (x, y)) in [("start", s.start), ("goal", s.goal)] {
            if x >= s.map_width || y >= s.map_height {
                return Err(err(
                    n,
                    format!(
                        "{what} ({x}, {y}) is outside the {} x {} map",
                        s.map_width, s.map_height
                    ),
                ));
            }
        }
        out.push(s);
    }
    if !seen_version {
        return Err(err(1, "empty scenario file (no `version` line)".into()));
    }
    Ok(out)
}

/// [`parse_scenarios`] on raw bytes (the entry point for fuzzing): text that is not
/// UTF-8 is an error naming its line.
pub fn parse_scenarios_bytes(bytes: &[u8], file: &Path) -> Result<Vec<Scenario>, SearchError> {
    parse_scenarios(utf8(bytes, file)?, file)
}

/// Reads a Moving AI `.map.scen` file.
pub fn load_scenarios(path: &Path) -> Result<Vec<Scenario>, SearchError> {
    parse_scenarios_bytes(&read(path)?, path)
}

/// The map file a scenario file refers to: the file name of its first scenario's `map`
/// field, next to the scenario file (`None` for a file without scenarios).
pub fn scenario_map_path(scen_path: &Path, scenarios: &[Scenario]) -> Option<PathBuf> {
    let first = scenarios.first()?;
    let name = Path::new(&first.map).file_name()?;
    Some(scen_path.parent().unwrap_or(Path::new(".")).join(name))
}

/// Checks that the scenarios fit the grid (same size, start and goal free).
pub fn check_scenarios(
    grid: &Grid,
    scenarios: &[Scenario],
    scen_file: &Path,
) -> Result<(), SearchError> {
    for s in scenarios {
        let err = |message: String| SearchError::Parse {
            file: scen_file.to_path_buf(),
            line: s.line,
            message,
        };
        if s.map_width != grid.width() || s.map_height != grid.height() {
            return Err(err(format!(
                "the scenario says a {} x {} map, the map is {} x {}",
                s.map_width,
                s.map_height,
                grid.width(),
                grid.height()
            )));
        }
        for (what, (x, y)) in [("start", s.start), ("goal", s.goal)] {
            if !grid.is_free(x, y) {
                return Err(err(format!("{what} ({x}, {y}) is a blocked cell")));
            }
        }
    }
    Ok(())
}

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

/// Bits of a [`Marks`] entry that hold the parent direction.
pub(crate) const DIR_BITS: u32 = 3;
/// The largest generation a 16-bit mark can hold (`2·g + 1` must fit in 13 bits).
const MAX_GENERATION: u16 = (1 << (16 - DIR_BITS - 1)) - 1;

/// The searcher's node table, split by how often each part is read.
///
/// * `mark`: 2 bytes per cell, read for every neighbour of every expansion: a stamp
///   (`2·generation`: reached in this query, `2·generation + 1`: expanded in this query,
///   anything else: untouched) and, in the low [`DIR_BITS`] bits, the direction (index
///   into [`DIRS`]) in which the cell was reached from its parent.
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
    fn parse_errors_name_the_line() {
        let f = Path::new("x.map");
        let bad = "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n";
        match Grid::parse_movingai(bad, f) {
            Err(SearchError::Parse { line, message, .. }) => {
                assert_eq!(line, 6);
                assert!(message.contains("unknown terrain"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        let short = "type octile\nheight 2\nwidth 3\nmap\n...\n..\n";
        assert!(matches!(
            Grid::parse_movingai(short, f),
            Err(SearchError::Parse { line: 6, .. })
        ));
        let e = parse_scenarios(
            "version 1\n0\ta.map\t3\t3\t0\t0\t1\tz\t1.0\n",
            Path::new("a.scen"),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.scen:2: field 8 (goal y) \"z\" is not a whole number"
        );
        assert!(parse_scenarios("0 a.map 3 3 0 0 1 1 1\n", f).is_err());
    }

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

//! The Moving AI `.map` and `.map.scen` readers and their size limits.

use super::Grid;
use crate::SearchError;
use std::path::{Path, PathBuf};

impl Grid {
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
/// [`GridSearcher`](super::GridSearcher)'s table, 16 more for a JPS+ jump table, 72 for LPA* / D* Lite (at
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
}

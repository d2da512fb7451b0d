//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong in `piano-search`: malformed input files, impossible
/// queries, and bad graph data (negative or NaN costs).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// A Moving AI `.map` or `.scen` file is malformed.
    #[error("{file}:{line}: {message}")]
    Parse {
        /// The file (or the name given to the parser).
        file: PathBuf,
        /// The 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// An edge cost is negative, NaN or infinite.
    #[error("edge cost {cost:?} is not a finite non-negative number")]
    BadCost {
        /// The offending cost.
        cost: f64,
    },
    /// A heuristic value is negative or NaN.
    #[error("heuristic value {value:?} is not a non-negative number")]
    BadHeuristic {
        /// The offending value.
        value: f64,
    },
    /// A weighted-A* weight below 1 or not finite.
    #[error("weighted A* needs a finite weight >= 1, got {0:?}")]
    BadWeight(f64),
    /// A cell outside the grid.
    #[error(
        "the {what} cell ({x}, {y}) is outside the {width} x {height} grid (x < {width}, y < {height})"
    )]
    OutOfBounds {
        /// Which cell: `"start"`, `"goal"`, `"changed"`, ...
        what: &'static str,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
        /// Grid width.
        width: usize,
        /// Grid height.
        height: usize,
    },
    /// A query endpoint on a blocked cell.
    #[error("{what} cell ({x}, {y}) is blocked")]
    Blocked {
        /// `"start"` or `"goal"`.
        what: &'static str,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
    },
    /// A grid too large for a [`crate::jps::JumpTable`] (jump distances are stored in 16
    /// bits, so both sides must be at most 32 767 cells).
    #[error("a {width} x {height} grid is too large for a jump table (at most 32767 per side)")]
    GridTooLarge {
        /// Grid width.
        width: usize,
        /// Grid height.
        height: usize,
    },
    /// A node index that is not in the graph.
    #[error("node {0} is not in the graph")]
    NoSuchNode(usize),
    /// A polygon that is not simple (visibility graphs need simple polygons).
    #[error("obstacle {index}: {message}")]
    BadPolygon {
        /// Index of the polygon.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// A query point strictly inside an obstacle.
    #[error("the {what} ({x:?}, {y:?}) is inside obstacle {obstacle}")]
    InsideObstacle {
        /// `"start"` or `"goal"`.
        what: &'static str,
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
        /// Index of the obstacle.
        obstacle: usize,
    },
    /// A coordinate outside the range visibility graphs accept (see
    /// [`crate::visgraph::MAX_COORD`]).
    #[error("{what} = {value:?} is outside the coordinate range (0, or 1e-100 <= |c| <= 1e6)")]
    BadCoordinate {
        /// Which coordinate, e.g. `start x` or `obstacle 2 vertex 5 y`.
        what: String,
        /// Its value.
        value: f64,
    },
    /// A parameter outside its documented range.
    #[error("{name} = {value} is outside {range}")]
    OutOfRange {
        /// The parameter.
        name: &'static str,
        /// Its value, as given.
        value: String,
        /// The allowed range.
        range: &'static str,
    },
}

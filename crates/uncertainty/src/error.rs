//! The crate's one error type.

use std::fmt;

/// A place in an input file: 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column (in characters), from 1.
    pub column: usize,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

fn at(file: &str, position: &Option<Position>) -> String {
    match position {
        Some(p) => format!("{file}:{p}"),
        None => file.to_string(),
    }
}

/// Everything that can go wrong in `piano-uncertainty`: malformed model or policy files,
/// models that are not probability distributions, inconsistent inputs.
#[derive(Debug, thiserror::Error)]
pub enum UncertaintyError {
    /// A syntax or reference error in a model or policy file.
    #[error("{file}:{position}: {message}")]
    Parse {
        /// The file (or source name) being read.
        file: String,
        /// Where the offending token starts.
        position: Position,
        /// What is wrong.
        message: String,
    },
    /// A probability row (transition, observation or start distribution) that does not
    /// sum to one within the tolerance.
    #[error(
        "{}: {row} sums to {sum} instead of 1 (tolerance {tolerance}){}",
        at(.file, .position),
        if *.sum == 0.0 { "; no entry gives this row any probability (use the row-repair option to make such states terminal)" } else { "" }
    )]
    RowSum {
        /// The file (or source name) being read.
        file: String,
        /// The last line that wrote into this row, when one did.
        position: Option<Position>,
        /// The row, as the file would name it (for example `T: open-left : tiger-left`).
        row: String,
        /// Its sum.
        sum: f64,
        /// The tolerance that was applied.
        tolerance: f64,
    },
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A model built in code (or a field of a JSON model) is inconsistent; the message
    /// names the field.
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// A policy or value function does not fit the model it is used with.
    #[error("policy does not fit the model: {0}")]
    PolicyMismatch(String),
    /// Policy iteration met a policy whose evaluation is singular (with discount 1 a policy
    /// that never reaches a terminal state).
    #[error("policy evaluation failed: {0}")]
    Singular(String),
    /// A solver name that [`crate::pomdp::registry::SOLVERS`] does not hold.
    #[error("unknown POMDP solver `{name}`; known: {known}")]
    UnknownSolver {
        /// The name asked for.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// An online solver (POMCP) asked for an offline policy.
    #[error(
        "{0} is an online planner: it plans while acting and has no policy to return, load or save"
    )]
    OnlineSolver(String),
    /// A solver setting outside its allowed range.
    #[error("{solver}: {parameter} = {value} is out of range: give {expected}")]
    BadParameter {
        /// The solver.
        solver: String,
        /// The setting's name.
        parameter: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        expected: &'static str,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = UncertaintyError> = std::result::Result<T, E>;

//! The crate's one error type.

/// Everything that can go wrong in `piano-tamp`: malformed or unsupported PDDL, a plan
/// that does not parse or does not fit the task.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TampError {
    /// The text is not well-formed PDDL (or refers to something undeclared).
    #[error("{file}:{line}:{column}: {message}")]
    Parse {
        /// The file (as given by the caller).
        file: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// What is wrong, usually "expected ..., found ...".
        message: String,
    },
    /// Well-formed PDDL that uses a feature this planner does not support (yet).
    #[error("{file}:{line}:{column}: unsupported PDDL feature: {feature}")]
    Unsupported {
        /// The file.
        file: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// The feature and, where useful, what is supported instead.
        feature: String,
    },
    /// A plan names an action that is not a ground action of the task.
    #[error("plan step {step}: {message}")]
    Plan {
        /// 1-based step of the plan.
        step: usize,
        /// What is wrong.
        message: String,
    },
}

//! One error type for the crate: bad input names its file, line and field.

use piano_task::TaskError;

/// Everything that can go wrong in piano-tamp.
#[derive(Debug, thiserror::Error)]
pub enum TampError {
    /// The PDDL domain or problem (parse or grounding), from piano-task.
    #[error(transparent)]
    Task(#[from] TaskError),
    /// The scene file: JSON that does not follow the format, or a value out of range.
    #[error("{file}: line {line}: {field}: {message}")]
    Scene {
        /// The scene file's name.
        file: String,
        /// The line (1-based) of the offending value, or of its field's name.
        line: usize,
        /// The field, as a JSON path (`blocks.a.size`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The task planner's options do not fit together (a constraint kind the planner cannot
    /// express).
    #[error("{0}")]
    Options(String),
}

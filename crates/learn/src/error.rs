//! The crate's one error type.

use thiserror::Error;

/// What can go wrong reading, writing or using an experience database.
#[derive(Debug, Error)]
pub enum LearnError {
    /// A file does not follow the JSON schema; `field` is the path of the offending
    /// field (`entries[3].critical[0].q`).
    #[error("{file}: {field}: {message}")]
    Json {
        /// The file.
        file: String,
        /// The JSON path of the field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A value is out of range or inconsistent with the rest of the file.
    #[error("{file}: {field}: {message}")]
    BadField {
        /// The file.
        file: String,
        /// The JSON path of the field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The database is for another robot or another number of joints.
    #[error(
        "{file}: dof: the database holds {found}-joint configurations, the problem has {expected} joints"
    )]
    DofMismatch {
        /// The file.
        file: String,
        /// The problem's joints.
        expected: usize,
        /// The database's.
        found: usize,
    },
    /// Reading or writing a file failed.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
}

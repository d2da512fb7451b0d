//! The crate's one error type, and the helper that keeps echoed input short.

use std::time::Duration;

/// Everything that can go wrong in `piano-task`: malformed or unsupported PDDL, a plan
/// that does not parse or does not fit the task, a grounding that outgrows its budget.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TaskError {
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
    /// A plan's steps all apply, but the goal does not hold after the last one.
    #[error("the goal does not hold after the plan's {steps} step(s){missing}")]
    GoalNotReached {
        /// Number of steps of the plan.
        steps: usize,
        /// `; missing: ...` with the unmet goal facts (shortened), or empty.
        missing: String,
    },
    /// The time budget of [`crate::Limits::time`] ran out while grounding.
    #[error(
        "time limit of {} s reached during grounding ({operators} operators so far)",
        .limit.as_secs_f64()
    )]
    GroundingTimeLimit {
        /// The budget.
        limit: Duration,
        /// Ground operators found when it ran out.
        operators: usize,
    },
    /// The memory budget of [`crate::Limits::max_memory_bytes`] was exceeded while
    /// grounding (an estimate of the bytes held by facts, operators and indices).
    #[error(
        "memory limit of {} exceeded during grounding ({operators} operators so far)",
        megabytes(*.limit_bytes)
    )]
    GroundingMemoryLimit {
        /// The budget in bytes.
        limit_bytes: usize,
        /// Ground operators found when it was exceeded.
        operators: usize,
    },
    /// [`crate::dimacs`] output would exceed its size limit.
    #[error(
        "the DIMACS CNF for horizon {horizon} would exceed {} (at {} after {layers} of {horizon} steps); give a smaller horizon or a larger limit",
        megabytes(*.limit_bytes), megabytes(*.written_bytes)
    )]
    DimacsTooLarge {
        /// The horizon asked for.
        horizon: usize,
        /// The size limit in bytes.
        limit_bytes: usize,
        /// Bytes produced when the limit was hit.
        written_bytes: usize,
        /// Steps encoded by then.
        layers: usize,
    },
}

/// `N MB` (1 MB = 2^20 bytes), with one decimal below 10 MB.
pub(crate) fn megabytes(bytes: usize) -> String {
    let mb = bytes as f64 / (1u64 << 20) as f64;
    if mb < 10.0 && mb.fract() != 0.0 {
        format!("{mb:.1} MB")
    } else {
        format!("{mb:.0} MB")
    }
}

/// How many characters of one token of input a message repeats.
pub const ECHO_LIMIT: usize = 60;

/// `s` cut to [`ECHO_LIMIT`] characters with a trailing `…`, so that a message about
/// a 100 KB token stays one readable line.
pub fn clip(s: &str) -> std::borrow::Cow<'_, str> {
    clip_to(s, ECHO_LIMIT)
}

/// `s` cut to `max` characters with a trailing `…`.
pub(crate) fn clip_to(s: &str, max: usize) -> std::borrow::Cow<'_, str> {
    match s.char_indices().nth(max) {
        None => std::borrow::Cow::Borrowed(s),
        Some((cut, _)) => std::borrow::Cow::Owned(format!("{}…", &s[..cut])),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_keeps_short_text_and_cuts_long_text_at_a_character_boundary() {
        assert_eq!(clip("abc"), "abc");
        let long = "é".repeat(100);
        let c = clip(&long);
        assert_eq!(c.chars().count(), ECHO_LIMIT + 1);
        assert!(c.ends_with('…'));
        assert_eq!(megabytes(4096 << 20), "4096 MB");
        assert_eq!(megabytes(3 << 19), "1.5 MB");
    }
}

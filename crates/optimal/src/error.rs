//! The crate's error type.

use piano_cspace::Real;

/// Everything that can go wrong in piano-optimal: certifying an optimum, or configuring
/// a planner by name.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptimalError {
    /// The visibility graph could not be built (an obstacle is not simple, or the start
    /// or goal lies inside a grown obstacle).
    #[error("visibility graph: {0}")]
    VisibilityGraph(#[from] piano_search::SearchError),
    /// The goal cannot be reached (no path at all).
    #[error("the goal cannot be reached from the start")]
    Unreachable,
    /// The robot radius is negative or not finite.
    #[error("robot radius {0} is not a finite non-negative number")]
    BadRadius(Real),
    /// No planner of this name.
    #[error("unknown planner {name}; the optimal planners are: {known}")]
    UnknownPlanner {
        /// The name asked for.
        name: String,
        /// The names known, comma-separated.
        known: String,
    },
    /// A planner has no parameter of this name.
    #[error("planner {planner} has no parameter {key}; its parameters are: {known}")]
    UnknownParameter {
        /// The planner.
        planner: String,
        /// The parameter asked for.
        key: String,
        /// Its parameters, comma-separated.
        known: String,
    },
    /// A sampler was given to a planner that draws its own samples.
    #[error(
        "planner {planner} draws its own samples and would ignore a valid-state sampler; samplers apply to prm-star and fmt-star"
    )]
    SamplerIgnored {
        /// The planner.
        planner: String,
    },
    /// A parameter value cannot be read or is outside its range.
    #[error("planner {planner}: parameter {key} must be {expected}, got {value}")]
    BadParameter {
        /// The planner.
        planner: String,
        /// The parameter.
        key: String,
        /// The value given.
        value: String,
        /// What it must be.
        expected: &'static str,
    },
}

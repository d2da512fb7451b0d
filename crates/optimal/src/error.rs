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
    /// Configuring a planner by name: unknown planner or parameter, a value outside its
    /// range (planner, parameter, value and range named), a sampler the planner would
    /// ignore.
    #[error(transparent)]
    Param(#[from] piano_sampling::param::ParamError),
    /// A piano-sampling planner or sampler could not be made by name.
    #[error(transparent)]
    Sampling(#[from] piano_sampling::SamplingError),
}

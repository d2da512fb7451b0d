//! Samplers: where planners draw their random states from.
//!
//! A [`Sampler`] returns the next state a planner should try. [`UniformSampler`] draws
//! uniformly from the space (valid or not), as OMPL's tree planners do; valid-state
//! samplers (Gaussian, bridge test, obstacle-based, learned ones) implement the same
//! trait and plug into every planner through its `with_parts` constructor.

use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Rng, StateSpace};

/// A source of states for a planner.
pub trait Sampler<S: StateSpace>: Send + Sync {
    /// The next state to try, or `None` when this attempt produced nothing (the planner
    /// then moves on to its next iteration).
    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State>;

    /// A short name (`"uniform"`).
    fn name(&self) -> &'static str;
}

/// Uniform samples from the whole space, valid or not.
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformSampler;

impl<S: StateSpace> Sampler<S> for UniformSampler {
    #[inline]
    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State> {
        Some(si.space().sample_uniform(rng))
    }

    fn name(&self) -> &'static str {
        "uniform"
    }
}

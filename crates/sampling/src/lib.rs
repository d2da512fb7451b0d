//! # piano-sampling — sampling-based motion planners
//!
//! Planners that explore a configuration space by drawing random states and connecting
//! them with motions the collision checker approves: RRT-Connect (more planners arrive
//! with the sampling-based planning module). They are generic over
//! [`StateSpace`](piano_cspace::StateSpace) and see the world only through
//! [`SpaceInformation`](piano_cspace::validity::SpaceInformation): a planner never knows
//! whether it moves a point among boxes or a mesh through a puzzle.
//!
//! ## The key decision: planners are values with typed parameters
//!
//! A planner is a struct holding its parameters (public fields, OMPL's names and
//! defaults) and its data (trees, roadmaps). [`Planner::solve`] takes the problem, a
//! [`Termination`] and the random generator, and returns a [`PlannerOutcome`]: status,
//! path and counters. Nothing is written into the problem; the only clock is the
//! termination condition, the only randomness the generator passed in, so a seed fixes
//! the result. Nearest neighbours ([`nn`]) and samplers ([`sampler`]) are trait objects
//! that plug into every planner.
//!
//! ## Example
//!
//! ```
//! use piano_collision::scene::Scene;
//! use piano_sampling::{Planner, RrtConnect, Termination};
//! use piano_cspace::seeded_rng;
//!
//! let scene = Scene::parse(r#"{"space": "R2", "bounds": {"min": [0, 0], "max": [10, 10]},
//!     "robot": {"type": "disc", "radius": 0.3},
//!     "obstacles": [{"type": "box", "center": [5, 4], "size": [1, 8]}],
//!     "start": [1, 1], "goal": [9, 1]}"#, "doc", None).unwrap();
//! let problem = scene.r2_problem().unwrap();
//! let mut planner = RrtConnect::new(Default::default());
//! let outcome = planner.solve(&problem, &mut Termination::iterations(20_000), &mut seeded_rng(42));
//! assert!(outcome.status.is_exact());
//! ```

pub mod contract;
mod est;
pub mod gnat;
pub mod nn;
pub mod parallel;
pub mod param;
pub mod pdf;
pub mod planner;
pub mod portfolio;
pub mod prm;
pub mod record;
pub mod registry;
mod rrt;
mod rrt_connect;
pub mod sampler;
pub mod simplify;
mod termination;
pub mod tree;

pub use est::{BiEst, Est, EstParams, EstWeight};
pub use planner::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, ProgressPoint,
};
pub use prm::{LazyPrm, PRM_MAX_ROUND, Prm, PrmParams, RoadmapFile};
pub use rrt::{Rrt, RrtParams};
pub use rrt_connect::{RrtConnect, RrtConnectParams};
pub use termination::{Clock, ManualClock, StopReason, Stopwatch, Termination};

/// Everything that can go wrong in piano-sampling: configuring a planner by name
/// ([`registry`]) or loading a roadmap ([`Prm::load_roadmap`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SamplingError {
    /// Configuring a planner by name: unknown planner or parameter, a value outside its
    /// range, a sampler the planner would ignore.
    #[error(transparent)]
    Param(#[from] param::ParamError),
    /// No valid-state sampler of this name.
    #[error("unknown sampler {name}; known samplers: {known}")]
    UnknownSampler {
        /// The name asked for (quoted, capped).
        name: String,
        /// The samplers known.
        known: String,
    },
    /// The roadmap file is for another space.
    #[error("the roadmap is for space {found}, this planner plans in {expected}")]
    WrongSpace {
        /// The planner's space.
        expected: String,
        /// The file's space.
        found: String,
    },
    /// A roadmap state cannot be read.
    #[error("state {index}: {source}")]
    BadState {
        /// Which state.
        index: usize,
        /// Why.
        source: piano_cspace::CspaceError,
    },
    /// A roadmap edge names a state that does not exist.
    #[error("edge {index} refers to state {state}, but there are {count} states")]
    BadEdge {
        /// Which edge.
        index: usize,
        /// The missing state.
        state: usize,
        /// How many there are.
        count: usize,
    },
}

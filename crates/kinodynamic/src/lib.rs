//! # piano-kinodynamic — planning for robots that cannot move sideways
//!
//! A car cannot slide into a parking space, a quadrotor cannot stop at once: their
//! motions must obey differential constraints `ẋ = f(x, u)`. This crate plans such
//! motions.
//!
//! * **Systems** ([`system`], [`systems`]): the [`ControlSystem`] trait (state space,
//!   bounded controls, dynamics) with the kinematic car of the course slides, the
//!   unicycle, the second-order car and the planar double integrator.
//! * **Propagation** ([`propagate`]): explicit Euler and RK4 with a fixed step; a control
//!   is held for a whole number of propagation steps, validity is checked at every step
//!   end.
//! * **Steering** ([`dubins`], [`reeds_shepp`], [`shooting`]): the shortest paths of a car
//!   with a minimum turning radius, forward only (Dubins) and with reverse
//!   (Reeds–Shepp), as one curvature-constrained space over a path family
//!   ([`curvature`]), a [`StateSpace`](piano_cspace::StateSpace) that the geometric
//!   planners of piano-sampling use unchanged; and a shooting method for the two-point
//!   boundary-value problem.
//! * **Planners** ([`KinoRrt`] with one random control or the best of `m`, [`Kpiece`]
//!   (KPIECE1), [`Sst`] (Stable Sparse RRT)), which return [`Trajectory`]s — a start and
//!   the controls applied from it — that [`replay`] re-integrates and re-checks.
//! * **Problems** (`spec`, behind the default `collision` feature, the only part that
//!   needs piano-collision and parry): the `"system"` field of scene files and OMPL.app's
//!   control problems (`Maze_kcar`, `BugTrap_dcar`) with OMPL.app's exact models.
//!
//! ## The key decision: a trajectory is its controls
//!
//! A planner's answer is the list of (control, duration) pairs from the start, not a list
//! of states. States can be recomputed from controls, never the other way round; so the
//! answer is something a robot can execute, and anyone can check it by integrating it
//! again ([`replay`]). For that check to be meaningful across implementations, piano's
//! integrator reproduces OMPL's (boost odeint's RK4, its order of floating-point
//! operations, its whole-substep rule and its angle wrapping) bit for bit: a trajectory
//! piano finds on an OMPL.app problem replays identically in OMPL.
//!
//! ## Example
//!
//! ```
//! use piano_kinodynamic::{ControlSystem, KinematicCar, KinoPlanner, KinoProblem, KinoRrt,
//!     Propagation, replay};
//! use piano_cspace::{SE2Space, Se2, seeded_rng, validity::SpaceInformation};
//! use piano_sampling::Termination;
//! use std::sync::Arc;
//!
//! // A car in an empty 20 × 20 lot must drive from the left edge to the right edge.
//! let space = SE2Space::new([0.0, 0.0], [20.0, 20.0]);
//! let car = Arc::new(KinematicCar::new(space.clone(), 1.0, 1.0, 0.6).unwrap());
//! let si = Arc::new(SpaceInformation::new(space, Arc::new(|_: &Se2| true)));
//! let problem = KinoProblem {
//!     system: car,
//!     si: si.clone(),
//!     propagation: Propagation { step: 0.5, ..Propagation::ompl_default(1.0) },
//!     start: Se2::new(2.0, 10.0, 0.0),
//!     goal: Se2::new(18.0, 10.0, 0.0),
//!     goal_tolerance: 1.0,
//! };
//! let mut planner = KinoRrt::new(Default::default());
//! let outcome = planner.solve(&problem, &mut Termination::iterations(20_000), &mut seeded_rng(3));
//! assert!(outcome.status.is_exact());
//! let trajectory = outcome.trajectory.unwrap();
//! // Integrating the controls again reproduces a valid trajectory into the goal region.
//! assert!(replay(&problem, &si, &trajectory).solves());
//! ```

pub mod contract;
pub mod curvature;
pub mod dubins;
pub mod kpiece;
pub mod nn;
pub mod planner;
pub mod problem;
pub mod propagate;
pub mod reeds_shepp;
pub mod registry;
pub mod rrt;
pub mod shooting;
#[cfg(feature = "collision")]
pub mod spec;
pub mod sst;
pub mod system;
pub mod systems;

pub use curvature::{CurvaturePath, CurvatureSpace, PathFamily};
pub use dubins::{DubinsPath, DubinsSpace, DubinsWord};
pub use kpiece::{Kpiece, KpieceParams};
pub use planner::{ControlTree, KinoOutcome, KinoPlanner};
pub use problem::{KinoProblem, ReplayReport, Segment, Trajectory, replay};
pub use propagate::{Integrator, Propagation, Propagator, StateOf};
pub use reeds_shepp::{ReedsSheppPath, ReedsSheppSpace};
pub use rrt::{Extension, KinoRrt, KinoRrtParams};
pub use shooting::{ShootingError, ShootingParams, ShootingSolution, shoot};
pub use sst::{Sst, SstCost, SstParams};
pub use system::{ControlBounds, ControlSystem};
pub use systems::{DoubleIntegrator, DynamicCar, KinematicCar, Unicycle};

/// What can go wrong building a kinodynamic problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinoError {
    /// A mistake in a scene file's `system` field (the file and the field are named).
    #[error("{file}: {field}: {message}")]
    Spec {
        /// The scene file.
        file: String,
        /// The field path, e.g. `system.controls.max`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A propagation setting out of range (the field of [`Propagation`] is named).
    #[error("{field}: {message}")]
    Propagation {
        /// `step`, `integration_step` or `duration`.
        field: &'static str,
        /// What is wrong and the allowed range.
        message: String,
    },
    /// Configuring a planner by name ([`registry`]): unknown planner or parameter, a value
    /// outside its range (planner, parameter, value and range named).
    #[error(transparent)]
    Param(#[from] piano_sampling::param::ParamError),
    /// A problem that is not a kinodynamic one, or a robot a system cannot drive.
    #[error("{0}")]
    Unsupported(String),
}

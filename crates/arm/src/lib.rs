//! # piano-arm — robot arms: URDF kinematics, sphere models, SIMD collision checking
//!
//! This crate lets every piano planner plan for a real robot arm. It reads a robot the
//! way any user's robot is given — kinematics from a URDF, collision spheres from a
//! spherised URDF, the link pairs not to check from an SRDF — and answers the two
//! questions planners ask: *is this configuration valid?* and *is this straight motion
//! valid?*
//!
//! * [`urdf`]: serial and tree-shaped chains (revolute, continuous, prismatic, fixed
//!   and mimic joints, limits), sphere models, SRDF disabled pairs; errors name the file
//!   and the line.
//! * [`model`]: the compiled [`ArmModel`] and the scalar f64 forward kinematics, the
//!   reference everything else is tested against.
//! * [`collision`]: boxes, spheres, capsules and cylinders; the f64 checks.
//! * [`lanes`]: forward kinematics and collision of 8 configurations at once in f32
//!   SIMD lanes, VAMP's layout; hierarchical early exit (a bounding sphere per link).
//! * [`checker`]: [`ArmChecker`], the [`StateValidityChecker`](piano_cspace::validity::StateValidityChecker)
//!   with VAMP's raked motion check, and the
//!   [`SpaceInformation`](piano_cspace::validity::SpaceInformation) that plugs it into
//!   every planner.
//! * [`mbm`]: the MotionBenchMaker problem format, also for a user's own problems.
//! * [`rrtc`]: [`ArmRrtConnect`], a specialised RRT-Connect for speed (VAMP's shape);
//!   the generic planners need no such thing to plan for arms.
//! * [`check`]: [`check_problem_files`], one call that validates a robot's URDF,
//!   spherised URDF and SRDF with a problem file (for `piano check`).
//! * [`ik`]: [`Ik`], seeded inverse kinematics of a link (damped least squares with
//!   joint limits and random restarts, optionally collision-free through the checker).
//! * [`draw`]: pictures of a path — three orthographic views as SVG and a
//!   self-contained HTML page that plays it in 3D; both returned as text.
//!
//! ## The key decision: one checker, two precisions
//!
//! A configuration is checked in f64, one at a time, by straightforward code: that is
//! the truth, and it is what tests compare with outside fixtures. Motions are where the
//! time goes, so a motion is checked VAMP's way: 8 configurations spread along it go
//! through the forward kinematics and the sphere tests together in f32 lanes, the lanes
//! step back along the motion together ("the rake"), and the check stops at the first
//! lane that collides. f32 can flip a verdict only where some sphere is within a few
//! micrometres of touching; the tests count those cases and bound their margin, and
//! every planned path can be re-checked in f64 ([`ArmChecker::check_path_f64`]).
//!
//! The kinematics is interpreted from the compiled model rather than generated as code
//! per robot (VAMP's tracing compiler): only the frames of moving joints are computed,
//! rigidly attached links (the Panda's hand and fingers) are folded into their moving
//! ancestor when the model is compiled, and rotations about a coordinate axis take a
//! two-column fast path.
//!
//! URDF and SRDF are read with `roxmltree`, a small XML tree parser that keeps source
//! positions (`urdf-rs` pulls in three XML parsers and reports no lines).
//!
//! ## SIMD dispatch
//!
//! The lane checks pick their instructions at run time, once per [`LaneRobot`]
//! ([`SimdLevel::detect`]): on an x86_64 CPU with AVX2 and FMA they run in functions
//! compiled for AVX2 (one register per 8 lanes) even in a default build; elsewhere on
//! `wide`'s `f32x8` as the build compiled it (SSE2 or NEON halves). Both paths round
//! every operation alike (no fused multiply-add, one sine polynomial), so they return
//! bit-identical results and a seeded plan does not depend on the CPU. That dispatch is
//! the crate's only `unsafe` code (the workspace denies it elsewhere).
//!
//! ## Example
//!
//! ```
//! use piano_arm::{ArmChecker, ArmModel, Environment, Obstacle};
//! use piano_cspace::{problem::PlanningProblem, seeded_rng};
//! use piano_sampling::{Planner, RrtConnect, Termination};
//! use glam::DVec3;
//! use std::sync::Arc;
//!
//! // A planar two-link arm made of spheres, turning about z.
//! let urdf = r#"<robot name="two">
//!   <link name="base"/>
//!   <link name="upper"><collision><geometry><sphere radius="0.1"/></geometry>
//!     <origin xyz="0.5 0 0"/></collision></link>
//!   <link name="fore"><collision><geometry><sphere radius="0.1"/></geometry>
//!     <origin xyz="0.5 0 0"/></collision></link>
//!   <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
//!     <axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1"/></joint>
//!   <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
//!     <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5"/></joint>
//! </robot>"#;
//! let model = ArmModel::from_texts((urdf, "two.urdf"), (urdf, "two.urdf"), None).unwrap();
//! // A post the straight sweep of the stretched arm would hit: the elbow must bend.
//! let post = Obstacle::Sphere { center: DVec3::new(0.0, 1.5, 0.0), radius: 0.3 };
//! let checker = Arc::new(ArmChecker::<2>::new(model, Environment::new(vec![post]), 32.0).unwrap());
//! let si = Arc::new(checker.clone().space_information());
//! let problem = PlanningProblem::new(si, [0.0, 0.0], [3.0, 0.0]);
//! let outcome = RrtConnect::new(Default::default())
//!     .solve(&problem, &mut Termination::iterations(10_000), &mut seeded_rng(1));
//! let path = outcome.path.unwrap();
//! // Re-checked in f64 at the planner's resolution and at 4x that.
//! assert!(checker.check_path_f64(&path, 32.0));
//! assert!(checker.check_path_f64(&path, 128.0));
//! ```

pub mod check;
pub mod checker;
pub mod collision;
pub mod draw;
mod error;
pub mod ik;
mod jsonpos;
pub mod lanes;
pub mod mbm;
pub mod model;
pub mod rrtc;
mod simd;
pub mod urdf;

pub use check::{ProblemFilesReport, check_problem_files};
pub use checker::{ArmChecker, PANDA_RESOLUTION, RakeCounts};
pub use collision::{Environment, Obstacle, Verdict};
pub use error::ArmError;
pub use ik::{Ik, IkError, IkParams, IkSolution, IkTarget};
pub use lanes::{LANES, LaneEnvironment, LaneRobot};
pub use mbm::{CylinderRule, GoalSet, MbmProblem, ObstacleSpec, ProblemSet};
pub use model::{ArmModel, Transform};
pub use rrtc::{ArmRrtConnect, ArmRrtConnectParams, DEFAULT_RANGE};
pub use simd::SimdLevel;
pub use urdf::{DisabledPairs, Joint, JointKind, Robot, Sphere, SphereModel};
/// The lane type: 8 f32 values.
pub use wide::f32x8;

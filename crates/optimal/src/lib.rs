//! # piano-optimal — asymptotically optimal motion planning
//!
//! A feasible path is not a good path. The planners of this crate keep improving their
//! solution as they run, and converge to the optimal one: RRT* ([`RrtStar`]), Informed
//! RRT* ([`InformedRrtStar`]), PRM* ([`PrmStar`]), BIT* ([`BitStar`]) and FMT*
//! ([`FmtStar`]). They implement the same [`Planner`](piano_sampling::Planner) trait as
//! piano-sampling's planners, so the CLI and the benchmarks run them interchangeably,
//! and they report every improvement of the best cost with its time and iteration
//! ([`Planner::progress`](piano_sampling::Planner::progress)), so a run can be drawn as a
//! convergence curve.
//!
//! ## The key decision: one objective interface, costs compared only through it
//!
//! What "optimal" means is an [`Objective`]: path length,
//! maximum minimum clearance, or the integral of a state cost. Planners never compare
//! costs with `<`; they ask the objective which of two costs is better and how two
//! costs combine. So one RRT* minimises length and maximises clearance, the informed
//! set and pruning follow from the objective's admissible heuristic, and a cost
//! threshold stops any planner the same way. The connection constants of every planner
//! are written down once, with their theorems, in [`connection`].
//!
//! ## Certified gaps
//!
//! For a point or disc robot among polygons the optimum is known exactly: the shortest
//! path in the visibility graph ([`certify`]). The tests hold the planners to within 5%
//! of it on fixed seeds and iteration budgets, and `piano plan --json` prints the gap.
//!
//! ## Example
//!
//! ```
//! use piano_collision::scene::Scene;
//! use piano_cspace::seeded_rng;
//! use piano_optimal::{InformedRrtStar, RrtStarParams};
//! use piano_sampling::{Planner, Termination};
//!
//! // A point must go around a wall; the optimum hugs its top corners.
//! let scene = Scene::parse(r#"{"space": "R2", "bounds": {"min": [0, 0], "max": [10, 10]},
//!     "robot": {"type": "point"},
//!     "obstacles": [{"type": "box", "center": [5, 4], "size": [1, 8]}],
//!     "start": [1, 1], "goal": [9, 1]}"#, "wall", None).unwrap();
//! let problem = scene.r2_problem().unwrap();
//! let mut planner = InformedRrtStar::new(RrtStarParams::default());
//! let out = planner.solve(&problem, &mut Termination::iterations(5000), &mut seeded_rng(7));
//! assert!(out.status.is_exact());
//! let history = planner.progress();
//! // The best cost only ever improves ...
//! assert!(history.windows(2).all(|w| w[1].best_cost < w[0].best_cost));
//! // ... towards the optimum 2·√(4² + 7²) + 1 = 17.125.
//! let optimum = 2.0 * (16.0f64 + 49.0).sqrt() + 1.0;
//! assert!(history.last().unwrap().best_cost < 1.05 * optimum);
//! ```

mod bit_star;
pub mod certify;
mod common;
pub mod connection;
mod error;
mod fmt_star;
pub mod informed;
pub mod objective;
mod prm_star;
pub mod registry;
mod rrt_star;
pub mod solve;

pub use bit_star::{BitStar, BitStarParams};
pub use error::OptimalError;
pub use fmt_star::{FmtStar, FmtStarParams};
pub use objective::{Cost, MaxMinClearance, Objective, PathLength, StateCostIntegral};
pub use prm_star::{PrmStar, PrmStarParams};
pub use rrt_star::{InformedRrtStar, RrtStar, RrtStarParams};

//! # piano-uncertainty — planning under uncertainty
//!
//! When actions have uncertain outcomes, a plan becomes a *policy*: what to do in each
//! situation. This crate computes policies for the two standard models:
//!
//! * **MDPs** ([`mdp`]): the state is known, outcomes are random. An explicit sparse
//!   model, [`value_iteration`](mdp::value_iteration) with the Bellman-residual stopping
//!   rule and its error bounds, [`policy_iteration`](mdp::policy_iteration),
//!   [`modified_policy_iteration`](mdp::modified_policy_iteration), and
//!   [`lrtdp`](mdp::lrtdp) for goal-directed problems too large to enumerate; the
//!   course's [`GridWorld`](mdp::GridWorld) with slip (Russell & Norvig's 4×3 world) and
//!   its policy picture; a JSON file format.
//! * **POMDPs** ([`pomdp`]): the state is hidden and known only through noisy
//!   observations, so the agent acts on its *belief*. A complete reader of Tony
//!   Cassandra's `.pomdp` format, the Bayes filter, Monte Carlo evaluation with
//!   confidence intervals, and solvers: QMDP and FIB (upper bounds), the blind policy
//!   (lower bound), PBVI and Perseus, a SARSOP-style solver with both bounds, and online
//!   POMCP. Policies are α-vector sets saved in SARSOP's `.policy` XML format.
//!
//! ## The key decision: everything is sparse, and bounds are always valid
//!
//! Transition and observation tables are compressed sparse rows
//! ([`sparse::SparseMatrix`]) and beliefs are sparse vectors ([`pomdp::Belief`]). The
//! benchmark models that matter are large but sparse — RockSample(7,8) has 12,545
//! states, one successor per state and action, and beliefs over at most 256 of them — so
//! dense storage would cost gigabytes and dense products would waste almost every
//! multiplication. With sparse rows, reading RockSample(7,8) takes a third of a second
//! and a belief update touches only the states it must.
//!
//! Every offline solver keeps its bounds valid at every moment (initialised from the
//! trivial `R/(1−γ)` bounds and improved only by monotone operators), so a solver stopped
//! by its budget reports a true interval around the optimal value, and its α-vectors
//! guarantee the lower end.
//!
//! All randomness comes from caller-supplied generators (seeded with
//! `piano_cspace::seeded_rng`), and solvers read the clock only through their
//! [`Budget`]; the tests use iteration budgets, so their results do not depend on the
//! machine.
//!
//! ## Example
//!
//! ```
//! use piano_uncertainty::Budget;
//! use piano_uncertainty::mdp::{GridWorld, ValueIterationParams, value_iteration};
//! use piano_uncertainty::pomdp::{AlphaController, SarsopParams, SimulationParams, examples, sarsop, simulate};
//!
//! // The 4×3 world: the utility of the start (1,1) is 0.705 (AIMA, Figure 17.3).
//! let grid = GridWorld::russell_norvig().to_mdp();
//! let sol = value_iteration(&grid.mdp, &ValueIterationParams::default());
//! let start = grid.mdp.state_names().iter().position(|n| n == "(1,1)").unwrap();
//! assert!((sol.values[start] - 0.705).abs() < 5e-4);
//!
//! // Tiger: bound the optimal value to within 1e-3, then simulate the policy.
//! let tiger = examples::tiger();
//! let params = SarsopParams { budget: Budget::iterations(10_000), ..SarsopParams::default() };
//! let (solution, _) = sarsop(&tiger, &params).unwrap();
//! let (lb, ub) = (solution.lower_bound.unwrap(), solution.upper_bound.unwrap());
//! assert!(lb <= 19.3721 && ub >= 19.3711 && ub - lb <= 1e-3);
//! let mut controller = AlphaController::new(&tiger, &solution.policy);
//! let estimate = simulate(&tiger, &mut controller, &SimulationParams { runs: 100, steps: 50, seed: 1 });
//! assert!(estimate.mean > 0.0);
//! ```

pub mod budget;
pub mod error;
pub mod mdp;
pub mod pomdp;
pub mod sparse;

pub use budget::{Budget, thread_cpu_time};
pub use error::{Position, Result, UncertaintyError};

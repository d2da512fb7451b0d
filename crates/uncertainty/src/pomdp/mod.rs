//! Partially observable MDPs: the model and its `.pomdp` reader, beliefs and the Bayes
//! filter, simulation and Monte Carlo evaluation, α-vector policies and their files, and
//! the solvers.
//!
//! | solver | kind | bound at b₀ | module item |
//! |---|---|---|---|
//! | QMDP | offline, MDP relaxation | upper | [`qmdp`] |
//! | FIB | offline, fast informed bound | upper | [`fib`] |
//! | blind | offline, "always the same action" | lower | [`blind`] |
//! | PBVI | offline, point-based, expanding belief set | lower | [`pbvi`] |
//! | Perseus | offline, point-based, randomised backups | lower | [`perseus`] |
//! | SARSOP-style | offline, point-based with both bounds | lower and upper | [`sarsop`] |
//! | POMCP | online Monte-Carlo tree search | none | [`Pomcp`] |

mod alpha;
mod backup;
mod belief;
mod bounds;
pub(crate) mod cassandra;
pub mod draw;
pub mod examples;
mod model;
mod pbvi;
mod pomcp;
pub mod registry;
mod sarsop;
mod simulate;
mod solution;

pub use alpha::{
    AlphaPolicy, AlphaVector, MAX_POLICY_TEXT_BYTES, MAX_POLICY_VALUES, PolicyEncoding,
};
pub use belief::{Belief, BeliefUpdater, MIN_OBSERVATION_PROBABILITY, Successor};
pub use bounds::{
    BoundParams, BoundVectors, blind, blind_vectors, fib, fib_vectors, qmdp, qmdp_vectors,
};
pub use cassandra::{
    MAX_ACTIONS, MAX_ENTRIES, MAX_OBSERVATIONS, MAX_ROWS, MAX_STATES, MAX_TEXT_BYTES, parse_pomdp,
    parse_pomdp_bytes, read_pomdp_file,
};
pub use model::{ModelOptions, Pomdp, PomdpBuilder};
pub use pbvi::{PbviParams, PerseusParams, pbvi, perseus};
pub use pomcp::{Pomcp, PomcpParams, Rollout};
pub use sarsop::{SarsopParams, SarsopStats, sarsop};
pub use simulate::{
    AlphaController, Controller, MonteCarloEstimate, SimulationParams, run_episode, simulate,
};
pub use solution::{PomdpSolution, TracePoint};

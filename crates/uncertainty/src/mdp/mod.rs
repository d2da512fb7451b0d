//! Fully observable Markov decision processes: the model, value iteration, policy
//! iteration, modified policy iteration, labelled RTDP, and the course's grid world.

mod format;
pub(crate) mod grid_world;
mod lrtdp;
mod model;
mod policy_iteration;
mod random;
mod value_iteration;

pub use format::{MdpModel, parse_mdp, parse_mdp_bytes, parse_mdp_json, read_mdp_file};
pub use grid_world::{Cell, GridMdp, GridWorld, MOVES, SVG_CELL, SVG_MARGIN};
pub use lrtdp::{LrtdpParams, LrtdpSolution, ShortestPathProblem, lrtdp};
pub use model::{Mdp, ROW_TOLERANCE, Transition};
pub use policy_iteration::{
    ModifiedPolicyIterationParams, PolicyIterationParams, evaluate_policy,
    modified_policy_iteration, policy_iteration, proper_policy,
};
pub use random::random_mdp;
pub use value_iteration::{
    MdpSolution, ValueIterationParams, residual_bounds, value_iteration, value_iteration_observed,
};

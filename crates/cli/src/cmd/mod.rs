//! One module per subcommand. Each has an `Args` (clap) and a `run(Args)`.

pub mod bug;
pub mod check;
pub mod cspace;
pub mod demo;
pub mod mdp;
pub mod grid;
pub mod plan;
pub mod pddl;
pub mod pomdp;
pub mod visgraph;

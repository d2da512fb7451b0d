//! One module per subcommand. Each has an `Args` (clap) and a `run(Args)`.

pub mod arm;
pub mod bug;
pub mod check;
pub mod cspace;
pub mod demo;
pub mod grid;
pub mod kino;
pub mod learn;
pub mod mdp;
pub mod pddl;
pub mod plan;
pub mod pomdp;
pub mod serve;
pub mod tamp;
pub mod visgraph;

//! # piano-task — task planning
//!
//! Classical planning from PDDL files to validated plans: a hand-written PDDL front end
//! ([`pddl`]), grounding with relaxed reachability ([`ground()`]), a compact STRIPS
//! [`Task`], heuristic search ([`search()`]: BFS, A*, GBFS, weighted A*; heuristics
//! blind, h_max, h_add, h_FF and LM-cut in [`heuristic`]), planning as satisfiability
//! ([`sat`]), a plan validator ([`validate()`], and [`validate_pddl`] which checks a plan
//! against the PDDL itself), and pictures ([`draw`]).
//!
//! ## The key decision: ground first, then search bitsets
//!
//! Everything after the front end works on one ground STRIPS [`Task`] in which facts are
//! dense indices and states are bitsets of `u64` words. Lifted planning would avoid
//! grounding, but the course's algorithms (relaxation heuristics, landmark cuts, SAT
//! encodings) are all defined on ground tasks, and a ground task makes the inner loop of
//! search a handful of word operations: applying an operator is clearing and setting
//! bits, a duplicate check is hashing a few words, and a state of a 500-fact task takes
//! 64 bytes. Grounding stays cheap because it instantiates only what the delete
//! relaxation can reach, never every type-correct combination of objects.
//!
//! ## Example
//!
//! ```
//! use piano_task::{ground, pddl, search, validate, SearchAlgorithm, SearchParams, HeuristicKind};
//!
//! let domain = pddl::parse_domain(
//!     "(define (domain switch) (:predicates (on) (off))
//!        (:action flip :parameters () :precondition (off) :effect (and (on) (not (off)))))",
//!     "switch.pddl",
//! )?;
//! let problem = pddl::parse_problem(
//!     "(define (problem p) (:domain switch) (:init (off)) (:goal (on)))",
//!     "p.pddl",
//!     &domain,
//! )?;
//! let task = ground(&domain, &problem)?;
//! let params = SearchParams { algorithm: SearchAlgorithm::Astar, heuristic: HeuristicKind::LmCut, ..Default::default() };
//! let result = search(&task, &params);
//! assert_eq!(result.plan.len(), 1);
//! assert_eq!(task.operators[result.plan[0]].name, "(flip)");
//! validate(&task, &result.plan)?;
//! # Ok::<(), piano_task::TaskError>(())
//! ```

pub mod draw;
mod error;
mod ground;
pub mod heuristic;
pub mod pddl;
pub mod sat;
pub mod search;
pub mod state;
pub mod task;
mod validate;

pub use error::{ECHO_LIMIT, TaskError, clip};
pub use ground::{ground, ground_with};
pub use heuristic::{Heuristic, HeuristicKind};
pub use sat::{
    PlanConstraint, SatEncoding, SatParams, SatResult, SatSession, SatStatus, dimacs,
    dimacs_limited, satplan,
};
pub use search::{
    Limit, Limits, SearchAlgorithm, SearchParams, SearchResult, SearchStats, SearchStatus, search,
    search_pruned,
};
pub use task::{Operator, Task};
pub use validate::{PlanReport, plan_indices, plan_steps, validate, validate_pddl};

/// Parses a domain and a problem and grounds them: the usual first step.
///
/// # Errors
/// Any parse or grounding error, naming the file, line and column.
pub fn load(
    domain_text: &str,
    domain_file: &str,
    problem_text: &str,
    problem_file: &str,
) -> Result<Task, TaskError> {
    let d = pddl::parse_domain(domain_text, domain_file)?;
    let p = pddl::parse_problem(problem_text, problem_file, &d)?;
    ground(&d, &p)
}

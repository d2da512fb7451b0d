//! # piano-tamp — task and motion planning
//!
//! A task planner (piano-task's SATPlan or heuristic search) proposes a plan over
//! symbols; each action is then refined by a motion planner (piano-sampling's
//! RRT-Connect) in the real scene; when refinement fails ("Motion Planning Failed!") the
//! failure becomes a constraint for the task planner, which proposes another plan. This
//! is the loop of TMKit (Dantam, Kingston, Chaudhuri and Kavraki, "Incremental Task and
//! Motion Planning: A Constraint-Based Approach", RSS 2016): an incremental encoding
//! deepened step by step ([`piano_task::SatSession`]), actions refined in order, refined
//! prefixes cached, and three kinds of failure constraint ([`ConstraintKind`]).
//!
//! The problem is three files: a PDDL domain, a PDDL problem, and a scene that binds
//! them to geometry ([`scene`]): which objects are blocks and how big, where each
//! location symbol puts a block (a table grid, as TMKit discretises placements), which
//! actions pick and place. The first family is the planar one of PDDLStream's
//! `continuous_tamp` (blocks on a table, a gripper above, regions).
//!
//! ## The key decision: the task model knows no geometry
//!
//! The PDDL says only which slot holds which block. Slots closer than a block's width,
//! obstacles in the way, a region already occupied: the motion planner finds these out,
//! and what it finds is fed back as a clause over the task's facts and actions. So the
//! task planner stays a plain classical planner (piano-task needs no geometry) and the
//! geometry stays exact (boxes sweeping boxes) without a symbolic copy of it.
//!
//! ## Example
//!
//! ```
//! use piano_tamp::{Problem, Params, Status, solve};
//!
//! let domain = "(define (domain line) (:requirements :strips :typing) (:types block slot)
//!   (:predicates (at ?b - block ?s - slot) (free ?s - slot) (holding ?b - block) (handempty))
//!   (:action pick :parameters (?b - block ?s - slot) :precondition (and (at ?b ?s) (handempty))
//!     :effect (and (holding ?b) (free ?s) (not (at ?b ?s)) (not (handempty))))
//!   (:action place :parameters (?b - block ?s - slot) :precondition (and (holding ?b) (free ?s))
//!     :effect (and (at ?b ?s) (handempty) (not (free ?s)) (not (holding ?b)))))";
//! // s1 and s2 are 0.5 apart, closer than a block is wide: a and b cannot share them.
//! let problem = "(define (problem p) (:domain line) (:objects a b - block s0 s1 s2 s3 - slot)
//!   (:init (at a s0) (at b s2) (free s1) (free s3) (handempty)) (:goal (at a s1)))";
//! let scene = r#"{"bounds": {"min": [-1, 0], "max": [6, 4]},
//!   "gripper": {"size": [0.6, 0.3], "home": [0, 3]},
//!   "blocks": {"a": {"size": [1, 1]}, "b": {"size": [1, 1]}},
//!   "slots": {"s0": 0, "s1": 3, "s2": 3.5, "s3": 5},
//!   "binding": {"at": "at", "holding": "holding",
//!     "pick": {"action": "pick", "block": 1, "slot": 2},
//!     "place": {"action": "place", "block": 1, "slot": 2}}}"#;
//! let p = Problem::parse(domain, "line.pddl", problem, "p.pddl", scene, "scene.json")?;
//! let r = solve(&p, &Params::default())?;
//! assert_eq!(r.status, Status::Solved);
//! assert!(r.motion_failures >= 1); // placing a at s1 next to b fails at first
//! # Ok::<(), piano_tamp::TampError>(())
//! ```

pub mod arm;
pub mod draw;
mod error;
pub mod scene;
pub mod solve;
pub mod world;

pub use error::TampError;
pub use scene::Scene;
pub use solve::{
    ConstraintKind, Event, Params, Problem, RefinedStep, Refiner, Status, Symbols, TampResult,
    TaskPlanner, Times, final_world, solve, solve_with,
};

//! The planner interface every planner implements, and what a planner returns.

use crate::Termination;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{Real, Rng, StateSpace};

/// How a planning attempt ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlannerStatus {
    /// A valid path from the start to the goal (within its tolerance) was found.
    ExactSolution,
    /// No path reaches the goal, but the returned path ends as close to it as the
    /// planner got (only planners that report approximate solutions).
    ApproximateSolution,
    /// The termination condition fired before a solution was found.
    Timeout,
    /// The start state is invalid (out of bounds or in collision).
    InvalidStart,
    /// The goal state is invalid (out of bounds or in collision).
    InvalidGoal,
}

impl PlannerStatus {
    /// Whether a path that reaches the goal was found.
    pub fn is_exact(self) -> bool {
        self == PlannerStatus::ExactSolution
    }
}

/// Counters a planner reports after a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct PlannerStats {
    /// Planner iterations (samples drawn, for the sampling-based planners).
    pub iterations: u64,
    /// States in the planner's graph (tree vertices, roadmap milestones).
    pub graph_states: usize,
    /// Edges in the planner's graph.
    pub graph_motions: usize,
}

/// The result of [`Planner::solve`].
#[derive(Clone, Debug)]
pub struct PlannerOutcome<State> {
    /// How it ended.
    pub status: PlannerStatus,
    /// The path, start first, when a solution (exact or approximate) was found.
    pub path: Option<Vec<State>>,
    /// For approximate solutions, the distance from the path's end to the goal; 0 for exact.
    pub goal_distance: Real,
    /// Counters.
    pub stats: PlannerStats,
}

impl<State> PlannerOutcome<State> {
    /// An outcome without a path.
    pub fn failure(status: PlannerStatus, stats: PlannerStats) -> Self {
        Self {
            status,
            path: None,
            goal_distance: Real::INFINITY,
            stats,
        }
    }

    /// An exact solution.
    pub fn exact(path: Vec<State>, stats: PlannerStats) -> Self {
        Self {
            status: PlannerStatus::ExactSolution,
            path: Some(path),
            goal_distance: 0.0,
            stats,
        }
    }
}

/// The planner's graph for drawing: its vertices, its edges, and which tree (or roadmap
/// component) each vertex belongs to.
#[derive(Clone, Debug)]
pub struct PlannerGraph<State> {
    /// The vertices.
    pub states: Vec<State>,
    /// Edges as pairs of indices into `states`.
    pub edges: Vec<(usize, usize)>,
    /// A small label per vertex: 0 for the start tree, 1 for the goal tree, or a
    /// component number.
    pub labels: Vec<u32>,
}

impl<State> Default for PlannerGraph<State> {
    fn default() -> Self {
        Self {
            states: Vec::new(),
            edges: Vec::new(),
            labels: Vec::new(),
        }
    }
}

/// One improvement of an anytime planner's best solution.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ProgressPoint {
    /// Seconds since `solve` started.
    pub time: Real,
    /// Planner iterations done by then.
    pub iterations: u64,
    /// The best solution cost from then on.
    pub best_cost: Real,
}

/// A motion planner for state space `S`.
///
/// # Contract
/// Every planner passes the shared contract test (`tests/contract.rs`):
/// * `solve` returns [`PlannerStatus::InvalidStart`] / [`PlannerStatus::InvalidGoal`]
///   rather than panicking, and [`PlannerStatus::Timeout`] when the budget runs out;
/// * it stops promptly when `termination` fires (it polls it every iteration);
/// * every edge it adds has passed the motion validator, so returned paths are valid at
///   the problem's resolution;
/// * the same problem, parameters and seed give the same path;
/// * `clear` forgets all planner data, and a second `solve` after it behaves like the first.
pub trait Planner<S: StateSpace>: Send {
    /// The planner's name as the CLI and benchmarks print it (`"rrt-connect"`).
    fn name(&self) -> &'static str;

    /// Plans from the problem's start to its goal until a solution is found or
    /// `termination` fires. Random draws come only from `rng`.
    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State>;

    /// Forgets everything learnt about the last problem.
    fn clear(&mut self);

    /// The current graph, for pictures and statistics.
    fn graph(&self) -> PlannerGraph<S::State>;

    /// For optimising (anytime) planners: every improvement of the best solution cost
    /// during the last `solve`, in order; empty for planners that stop at their first
    /// solution.
    fn progress(&self) -> Vec<ProgressPoint> {
        Vec::new()
    }

    /// Records every change of the graph into `recorder` from now on (`None` stops);
    /// returns whether this planner records (false: it ignores the recorder). See
    /// [`crate::record`].
    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) -> bool {
        let _ = recorder;
        false
    }
}

/// Checks the start and goal of a problem; `Some(status)` when one is invalid.
pub fn check_start_and_goal<S: StateSpace>(problem: &PlanningProblem<S>) -> Option<PlannerStatus> {
    if !problem.si.is_valid(&problem.start) {
        return Some(PlannerStatus::InvalidStart);
    }
    if let Some(goal) = problem.goal.state()
        && !problem.si.is_valid(goal)
    {
        return Some(PlannerStatus::InvalidGoal);
    }
    None
}

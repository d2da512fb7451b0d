//! A planning task as the learning code sees it: the planner's space information, the
//! start and goals, the workspace description, and the robot's distance to each obstacle.

use crate::workspace::{PrimitiveFrame, WorkspaceBox};
use piano_arm::GoalSet;
use piano_cspace::RealVectorSpace;
use piano_cspace::problem::{Goal, PlanningProblem};
use piano_cspace::validity::SpaceInformation;
use std::sync::Arc;

/// The robot's signed distance to every obstacle (in [`Task::workspace`] order) at a
/// configuration: negative in collision.
pub type Separations<const N: usize> = Arc<dyn Fn(&[f64; N]) -> Vec<f64> + Send + Sync>;

/// The configurations checked so far on a task's checker (cumulative; differences
/// measure one run).
pub type CheckCounter = Arc<dyn Fn() -> u64 + Send + Sync>;

/// One problem, with what the learning code needs besides the planner's view.
#[derive(Clone)]
pub struct Task<const N: usize> {
    /// A name for reports and for the experience's `source` (`bookshelf_small#3`).
    pub name: String,
    /// The space, its validity checker and motion resolution.
    pub si: Arc<SpaceInformation<RealVectorSpace<N>>>,
    /// The start.
    pub start: [f64; N],
    /// The goals; reaching any one solves the task.
    pub goals: Vec<[f64; N]>,
    /// One box per obstacle.
    pub workspace: Vec<WorkspaceBox>,
    /// The frame local primitives are described in, and how configurations relate to
    /// it.
    pub frame: PrimitiveFrame,
    /// Distances from the robot to each obstacle.
    pub separations: Separations<N>,
    /// Configurations checked so far: the space information's state checks, or, for
    /// checkers that test a motion as one call (piano-arm's rake), every configuration
    /// the motion checks tested.
    pub checks: CheckCounter,
}

impl<const N: usize> Task<N> {
    /// The planning problem: from the start to the goal, or to any of several goals.
    ///
    /// # Panics
    /// When the task has no goal (the constructors in this crate never make one).
    pub fn planning_problem(&self) -> PlanningProblem<RealVectorSpace<N>> {
        assert!(!self.goals.is_empty(), "a task has at least one goal");
        if self.goals.len() == 1 {
            return PlanningProblem::new(self.si.clone(), self.start, self.goals[0]);
        }
        PlanningProblem {
            si: self.si.clone(),
            start: self.start,
            goal: Goal::Region {
                region: Arc::new(GoalSet {
                    goals: self.goals.clone(),
                }),
                tolerance: 0.0,
            },
        }
    }
}

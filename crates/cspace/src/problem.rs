//! A planning problem: where the robot may go, where it starts, and where it must end.

use crate::validity::SpaceInformation;
use crate::{Real, StateSpace};
use std::sync::Arc;

/// A set of goal states given by a membership test and a distance (OMPL's `GoalRegion`),
/// for goals that are not a single state.
pub trait GoalRegion<S: StateSpace>: Send + Sync {
    /// The distance from `state` to the region (0 inside).
    fn distance(&self, space: &S, state: &S::State) -> Real;
    /// A state of the region to steer towards (goal biasing, bidirectional planners).
    fn sample(&self, space: &S, rng: &mut dyn rand::Rng) -> S::State;
}

/// Where a path must end.
#[derive(Clone)]
pub enum Goal<S: StateSpace> {
    /// Within `tolerance` (in the space's metric) of `state`; a tolerance of 0 asks for
    /// the state itself (planners then connect to it exactly).
    State {
        /// The goal state.
        state: S::State,
        /// The accepted distance.
        tolerance: Real,
    },
    /// Anywhere in a region, within `tolerance` of it.
    Region {
        /// The region.
        region: Arc<dyn GoalRegion<S>>,
        /// The accepted distance.
        tolerance: Real,
    },
}

impl<S: StateSpace> Goal<S> {
    /// The distance from `state` to the goal.
    pub fn distance(&self, space: &S, state: &S::State) -> Real {
        match self {
            Goal::State { state: g, .. } => space.distance(state, g),
            Goal::Region { region, .. } => region.distance(space, state),
        }
    }

    /// Whether `state` satisfies the goal.
    pub fn is_satisfied(&self, space: &S, state: &S::State) -> bool {
        self.distance(space, state) <= self.tolerance()
    }

    /// The accepted distance.
    pub fn tolerance(&self) -> Real {
        match self {
            Goal::State { tolerance, .. } | Goal::Region { tolerance, .. } => *tolerance,
        }
    }

    /// A goal state to steer towards.
    pub fn sample(&self, space: &S, rng: &mut dyn rand::Rng) -> S::State {
        match self {
            Goal::State { state, .. } => state.clone(),
            Goal::Region { region, .. } => region.sample(space, rng),
        }
    }

    /// The goal state, when the goal is a single state.
    pub fn state(&self) -> Option<&S::State> {
        match self {
            Goal::State { state, .. } => Some(state),
            Goal::Region { .. } => None,
        }
    }
}

/// A planning problem: the space with its validity checker, the start and the goal.
#[derive(Clone)]
pub struct PlanningProblem<S: StateSpace> {
    /// The space, validity checker and motion resolution.
    pub si: Arc<SpaceInformation<S>>,
    /// The start state.
    pub start: S::State,
    /// The goal.
    pub goal: Goal<S>,
}

impl<S: StateSpace> PlanningProblem<S> {
    /// A problem from `start` to the single state `goal` (tolerance 0).
    pub fn new(si: Arc<SpaceInformation<S>>, start: S::State, goal: S::State) -> Self {
        Self {
            si,
            start,
            goal: Goal::State {
                state: goal,
                tolerance: 0.0,
            },
        }
    }

    /// The same problem with a goal tolerance.
    pub fn with_goal_tolerance(mut self, tolerance: Real) -> Self {
        match &mut self.goal {
            Goal::State { tolerance: t, .. } | Goal::Region { tolerance: t, .. } => *t = tolerance,
        }
        self
    }

    /// The state space.
    pub fn space(&self) -> &S {
        self.si.space()
    }
}

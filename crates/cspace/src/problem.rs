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

/// Something done with a planning problem whatever its space: plan it, check its end
/// states, wrap it in a benchmark. Sources that build problems of several space types —
/// a scene file, whose space is known only once it is read — hand their typed problem to
/// a visitor (Rust has no generic closures, so this is a trait with one generic method).
///
/// ```
/// use piano_cspace::problem::{PlanningProblem, ProblemVisitor};
/// use piano_cspace::validity::SpaceInformation;
/// use piano_cspace::{RealVectorSpace, StateSpace};
/// use std::sync::Arc;
///
/// /// The start's coordinates, in any space.
/// struct StartCoordinates;
/// impl ProblemVisitor for StartCoordinates {
///     type Output = Vec<f64>;
///     fn visit<S: StateSpace + Clone + 'static>(self, p: PlanningProblem<S>) -> Vec<f64> {
///         p.space().coordinates(&p.start)
///     }
/// }
///
/// let space = RealVectorSpace::new([0.0; 2], [1.0; 2]).unwrap();
/// let si = Arc::new(SpaceInformation::new(space, Arc::new(|_: &[f64; 2]| true)));
/// let problem = PlanningProblem::new(si, [0.25, 0.5], [1.0, 1.0]);
/// assert_eq!(StartCoordinates.visit(problem), vec![0.25, 0.5]);
/// ```
pub trait ProblemVisitor {
    /// What a visit gives back (the same type for every space).
    type Output;
    /// Does the work on a problem in the space `S`.
    fn visit<S: StateSpace + Clone + 'static>(self, problem: PlanningProblem<S>) -> Self::Output;
}

//! A kinodynamic problem, the trajectories planners return, and their replay.

use crate::propagate::{Propagation, Propagator, StateOf};
use crate::system::ControlSystem;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, StateSpace};
use std::sync::Arc;

/// A kinodynamic planning problem: a system, where it may be (validity), how controls
/// are applied, the start, and a goal state with a tolerance.
///
/// The goal is reached by a state `s` with `distance(s, goal) < goal_tolerance` (strictly,
/// as OMPL's `GoalRegion`), tested at every propagation step end.
pub struct KinoProblem<Sys: ControlSystem> {
    /// The dynamics.
    pub system: Arc<Sys>,
    /// The state space with its validity checker (counts every check).
    pub si: Arc<SpaceInformation<Sys::Space>>,
    /// Step length, control durations, integrator.
    pub propagation: Propagation,
    /// The start state.
    pub start: StateOf<Sys>,
    /// The goal state.
    pub goal: StateOf<Sys>,
    /// The goal tolerance, in the space's metric.
    pub goal_tolerance: Real,
}

impl<Sys: ControlSystem> Clone for KinoProblem<Sys> {
    fn clone(&self) -> Self {
        Self {
            system: self.system.clone(),
            si: self.si.clone(),
            propagation: self.propagation,
            start: self.start.clone(),
            goal: self.goal.clone(),
            goal_tolerance: self.goal_tolerance,
        }
    }
}

impl<Sys: ControlSystem> KinoProblem<Sys> {
    /// A propagator for this problem.
    pub fn propagator(&self) -> Propagator<'_, Sys> {
        Propagator::new(&self.system, self.propagation)
    }

    /// The distance from `state` to the goal.
    #[inline]
    pub fn goal_distance(&self, state: &StateOf<Sys>) -> Real {
        self.si.space().distance(state, &self.goal)
    }

    /// Whether a goal distance is within the tolerance (strictly).
    #[inline]
    pub fn reaches(&self, goal_distance: Real) -> bool {
        goal_distance < self.goal_tolerance
    }

    /// The same problem with fresh check counters (for benchmarks).
    pub fn with_fresh_counters(&self) -> Self
    where
        Sys::Space: Clone,
    {
        Self {
            si: Arc::new(self.si.at_resolution(self.si.resolution())),
            ..self.clone()
        }
    }
}

/// One piece of a trajectory: a control held for a number of propagation steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment<C> {
    /// The control.
    pub control: C,
    /// How many propagation steps it is held (its duration is `steps × Δ`).
    pub steps: u32,
}

/// A trajectory: a start and the controls applied from it, with the state at the end of
/// every segment.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory<State, C> {
    /// The start state.
    pub start: State,
    /// The segments, in order.
    pub segments: Vec<Segment<C>>,
    /// `states[i]` is the state at the end of segment `i`.
    pub states: Vec<State>,
}

impl<State: Clone, C> Trajectory<State, C> {
    /// The final state (the start for an empty trajectory).
    pub fn end(&self) -> &State {
        self.states.last().unwrap_or(&self.start)
    }

    /// The total number of propagation steps.
    pub fn steps(&self) -> u64 {
        self.segments.iter().map(|s| s.steps as u64).sum()
    }

    /// The total duration, `Σ steps × Δ` (OMPL's "solution length" of a control path).
    pub fn duration(&self, step: Real) -> Real {
        self.segments.iter().map(|s| s.steps as Real * step).sum()
    }

    /// The start followed by every segment end.
    pub fn waypoints(&self) -> Vec<State> {
        let mut v = Vec::with_capacity(self.states.len() + 1);
        v.push(self.start.clone());
        v.extend(self.states.iter().cloned());
        v
    }
}

/// What replaying a trajectory found.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayReport<State> {
    /// Whether the start state is valid.
    pub start_valid: bool,
    /// Step ends that failed the validity check (propagation continues past them).
    pub invalid_states: usize,
    /// The index of the first segment with an invalid step end.
    pub first_invalid_segment: Option<usize>,
    /// Controls outside the control bounds.
    pub controls_out_of_bounds: usize,
    /// Segments shorter than the minimum or longer than the maximum duration.
    pub durations_out_of_range: usize,
    /// Segment end states that differ from the recorded ones by more than `1e-9`.
    pub recorded_state_mismatches: usize,
    /// The state the replay ends in.
    pub final_state: State,
    /// Its distance to the goal.
    pub goal_distance: Real,
    /// Whether it is within the goal tolerance.
    pub reached: bool,
}

impl<State> ReplayReport<State> {
    /// Valid start, no invalid step end, controls and durations in range, and the recorded
    /// states reproduced (the goal need not be reached; see [`ReplayReport::solves`]).
    pub fn is_valid(&self) -> bool {
        self.start_valid
            && self.invalid_states == 0
            && self.controls_out_of_bounds == 0
            && self.durations_out_of_range == 0
            && self.recorded_state_mismatches == 0
    }

    /// Valid and reaching the goal.
    pub fn solves(&self) -> bool {
        self.is_valid() && self.reached
    }
}

/// Replays a trajectory: integrates its controls from its start, checks every step end
/// with `si` (a checker independent of the planner's counters may be passed), and measures
/// the distance of the end to the goal.
pub fn replay<Sys: ControlSystem>(
    problem: &KinoProblem<Sys>,
    si: &SpaceInformation<Sys::Space>,
    trajectory: &Trajectory<StateOf<Sys>, Sys::Control>,
) -> ReplayReport<StateOf<Sys>> {
    let prop = problem.propagator();
    let space = si.space();
    let bounds = problem.system.control_bounds();
    let mut report = ReplayReport {
        start_valid: si.is_valid(&trajectory.start),
        invalid_states: 0,
        first_invalid_segment: None,
        controls_out_of_bounds: 0,
        durations_out_of_range: 0,
        recorded_state_mismatches: 0,
        final_state: trajectory.start.clone(),
        goal_distance: Real::INFINITY,
        reached: false,
    };
    let mut s = trajectory.start.clone();
    for (i, seg) in trajectory.segments.iter().enumerate() {
        if !bounds.contains(&seg.control) {
            report.controls_out_of_bounds += 1;
        }
        if seg.steps < problem.propagation.min_steps || seg.steps > problem.propagation.max_steps {
            report.durations_out_of_range += 1;
        }
        for _ in 0..seg.steps {
            s = prop.step(&s, &seg.control);
            if !si.is_valid(&s) {
                report.invalid_states += 1;
                report.first_invalid_segment.get_or_insert(i);
            }
        }
        if let Some(rec) = trajectory.states.get(i)
            && space.distance(rec, &s) > 1e-9
        {
            report.recorded_state_mismatches += 1;
        }
    }
    report.goal_distance = problem.goal_distance(&s);
    report.reached = problem.reaches(report.goal_distance);
    report.final_state = s;
    report
}

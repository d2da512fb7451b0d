//! The kinodynamic planner contract as a test kit: piano-sampling's planner contract
//! (`piano_sampling::contract`) with what planning under differential constraints needs
//! instead — a goal *region*, controls and durations in range, and motions that are the
//! integrated controls, not straight lines. The problems need no collision library
//! (their obstacles are closures). Run it on your own planner as piano runs it on its own:
//!
//! ```
//! use piano_kinodynamic::contract::{KinoContractSettings, check_kino_planner, unicycle_case};
//! use piano_kinodynamic::{KinoPlanner, KinoRrt, Unicycle};
//! let make = || Box::new(KinoRrt::<Unicycle>::new(Default::default())) as Box<dyn KinoPlanner<_>>;
//! check_kino_planner(&make, &unicycle_case(), &KinoContractSettings::default()).unwrap();
//! ```
//!
//! The promises ([`check_kino_planner`]):
//! 1. an easy problem (a wall with a wide gap) is solved exactly within the iteration
//!    budget;
//! 2. the trajectory starts at the start, and its end lies in the goal region (strictly
//!    within the tolerance, as the planner reported it);
//! 3. replayed from its start, the trajectory's controls lie in the control bounds, its
//!    durations in the propagation's range, it reproduces the recorded segment ends, and
//!    every state is valid against the true obstacles at every tenth of a propagation step
//!    (the planner plans against the obstacles grown by [`MARGIN`], more than half the
//!    distance a system moves in one step, as step-end checks allow);
//! 4. an impossible problem (the goal enclosed by an obstacle shell) is never reported
//!    solved;
//! 5. the same seed gives the same trajectory, from a fresh planner and after `clear`;
//! 6. an invalid start is reported as [`PlannerStatus::InvalidStart`].

use crate::problem::{KinoProblem, Trajectory, replay};
use crate::propagate::{Propagation, Propagator, StateOf};
use crate::system::ControlSystem;
use crate::{DoubleIntegrator, KinematicCar, KinoPlanner, Unicycle};
use piano_cspace::validity::{SpaceInformation, StateValidityChecker};
use piano_cspace::{Real, SE2Space, Se2, StateSpace, seeded_rng};
use piano_sampling::{PlannerStatus, Termination};
use std::sync::Arc;

/// One system with its contract problems.
pub struct KinoContractCase<Sys: ControlSystem> {
    /// The case's name in messages (`unicycle`, `double_integrator`, …).
    pub name: &'static str,
    /// A problem every planner solves: a wall with a wide gap between start and goal
    /// (the wall grown by [`MARGIN`]).
    pub easy: KinoProblem<Sys>,
    /// The easy problem's true obstacles, which re-checks use.
    pub truth: Arc<SpaceInformation<Sys::Space>>,
    /// A problem without solution: the goal is valid but enclosed by an obstacle shell.
    pub impossible: KinoProblem<Sys>,
    /// A state in collision, used as an invalid start.
    pub invalid: StateOf<Sys>,
}

/// The budgets and the seed of a contract run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KinoContractSettings {
    /// Iterations allowed on the easy problem.
    pub easy_iterations: u64,
    /// Iterations spent on the impossible problem.
    pub impossible_iterations: u64,
    /// The seed of every run.
    pub seed: u64,
}

impl Default for KinoContractSettings {
    fn default() -> Self {
        Self {
            easy_iterations: 30_000,
            impossible_iterations: 1_000,
            seed: 7,
        }
    }
}

/// A broken promise: which planner, on which case, which rule and what happened.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("planner {planner} on {case}: {rule}: {detail}")]
pub struct KinoContractViolation {
    /// The planner's name.
    pub planner: String,
    /// The case.
    pub case: &'static str,
    /// The promise broken, in words.
    pub rule: &'static str,
    /// What happened.
    pub detail: String,
}

/// Whether two trajectories are the same: the same controls and durations, and the same
/// states (distance 0).
fn same_trajectory<Sys: ControlSystem>(
    space: &Sys::Space,
    a: &Trajectory<StateOf<Sys>, Sys::Control>,
    b: &Trajectory<StateOf<Sys>, Sys::Control>,
) -> bool {
    a.segments == b.segments
        && a.states.len() == b.states.len()
        && space.distance(&a.start, &b.start) == 0.0
        && a.states
            .iter()
            .zip(&b.states)
            .all(|(x, y)| space.distance(x, y) == 0.0)
}

/// The first segment whose motion, integrated at a tenth of the propagation step from the
/// recorded start of the segment, enters an invalid state of `truth`.
fn first_invalid_fine_segment<Sys: ControlSystem>(
    problem: &KinoProblem<Sys>,
    truth: &SpaceInformation<Sys::Space>,
    trajectory: &Trajectory<StateOf<Sys>, Sys::Control>,
) -> Option<usize> {
    let coarse = problem.propagation;
    let fine = Propagation {
        step: coarse.step / 10.0,
        min_steps: coarse.min_steps.saturating_mul(10),
        max_steps: coarse.max_steps.saturating_mul(10),
        integration_step: coarse.integration_step.min(coarse.step / 10.0),
        ..coarse
    };
    let prop = Propagator::new(problem.system.as_ref(), fine);
    let mut from = trajectory.start.clone();
    for (i, seg) in trajectory.segments.iter().enumerate() {
        let mut s = from.clone();
        for _ in 0..seg.steps.saturating_mul(10) {
            s = prop.step(&s, &seg.control);
            if !truth.is_valid(&s) {
                return Some(i);
            }
        }
        // The next segment starts where the planner's own propagation ended.
        from = trajectory.states.get(i).cloned().unwrap_or(s);
    }
    None
}

/// Checks the contract of the kinodynamic planners `make` builds on `case` (see the
/// module's list).
///
/// # Errors
/// The first [`KinoContractViolation`] found.
pub fn check_kino_planner<Sys: ControlSystem>(
    make: &dyn Fn() -> Box<dyn KinoPlanner<Sys>>,
    case: &KinoContractCase<Sys>,
    settings: &KinoContractSettings,
) -> Result<(), KinoContractViolation> {
    let mut planner = make();
    let name = planner.name().to_string();
    let fail = |rule: &'static str, detail: String| KinoContractViolation {
        planner: name.clone(),
        case: case.name,
        rule,
        detail,
    };
    let run = |planner: &mut dyn KinoPlanner<Sys>, problem: &KinoProblem<Sys>, iterations| {
        planner.solve(
            problem,
            &mut Termination::iterations(iterations),
            &mut seeded_rng(settings.seed),
        )
    };
    let easy = &case.easy;
    let space = easy.si.space();
    let first = run(planner.as_mut(), easy, settings.easy_iterations);
    if first.status != PlannerStatus::ExactSolution {
        return Err(fail(
            "an easy problem is solved",
            format!(
                "status {:?} after {} iterations",
                first.status, settings.easy_iterations
            ),
        ));
    }
    let Some(trajectory) = first.trajectory.as_ref() else {
        return Err(fail(
            "an exact solution has a trajectory",
            "no trajectory".into(),
        ));
    };
    if space.distance(&trajectory.start, &easy.start) != 0.0 {
        return Err(fail(
            "the trajectory starts at the start",
            format!(
                "its start at distance {}",
                space.distance(&trajectory.start, &easy.start)
            ),
        ));
    }
    let end_distance = easy.goal_distance(trajectory.end());
    if !easy.reaches(end_distance) {
        return Err(fail(
            "the trajectory ends in the goal region",
            format!(
                "its end at distance {end_distance}, tolerance {}",
                easy.goal_tolerance
            ),
        ));
    }
    let report = replay(easy, &case.truth, trajectory);
    if report.controls_out_of_bounds > 0 || report.durations_out_of_range > 0 {
        return Err(fail(
            "controls and durations are in range",
            format!(
                "{} controls out of bounds, {} durations out of range",
                report.controls_out_of_bounds, report.durations_out_of_range
            ),
        ));
    }
    if report.recorded_state_mismatches > 0 || !report.reached {
        return Err(fail(
            "the replayed controls reproduce the trajectory",
            format!(
                "{} segment ends differ; replayed end at distance {} from the goal",
                report.recorded_state_mismatches, report.goal_distance
            ),
        ));
    }
    if let Some(i) = report
        .first_invalid_segment
        .or_else(|| first_invalid_fine_segment(easy, &case.truth, trajectory))
    {
        return Err(fail(
            "every state of the motion is valid at a tenth of the step",
            format!("segment {i} of {} collides", trajectory.segments.len()),
        ));
    }
    // The same seed: after clear, and from a fresh planner.
    planner.clear();
    let again = run(planner.as_mut(), easy, settings.easy_iterations);
    let fresh = run(make().as_mut(), easy, settings.easy_iterations);
    for (what, other) in [("after clear", &again), ("from a fresh planner", &fresh)] {
        let same = other.status == first.status
            && other
                .trajectory
                .as_ref()
                .is_some_and(|t| same_trajectory::<Sys>(space, t, trajectory));
        if !same {
            return Err(fail(
                "the same seed gives the same result",
                format!("{what}: status {:?}, another trajectory", other.status),
            ));
        }
    }
    // The impossible problem.
    let mut planner = make();
    let none = run(
        planner.as_mut(),
        &case.impossible,
        settings.impossible_iterations,
    );
    let reached = none.trajectory.as_ref().is_some_and(|t| {
        case.impossible
            .reaches(case.impossible.goal_distance(t.end()))
    });
    if none.status == PlannerStatus::ExactSolution || reached {
        return Err(fail(
            "an impossible problem is not reported solved",
            format!("status {:?}", none.status),
        ));
    }
    // An invalid start.
    let invalid = KinoProblem {
        start: case.invalid.clone(),
        ..easy.clone()
    };
    let mut planner = make();
    let bad = run(planner.as_mut(), &invalid, settings.impossible_iterations);
    if bad.status != PlannerStatus::InvalidStart {
        return Err(fail(
            "an invalid start is reported",
            format!("status {:?}", bad.status),
        ));
    }
    Ok(())
}

/// How much the easy problems' wall is grown for the planner: more than half of what any
/// case's system travels in one propagation step (steps of at most 0.16 time units at
/// speeds up to √2, the double integrator's diagonal: 0.11), so that a motion clipping a
/// corner between two checked step ends stays outside the true wall.
pub const MARGIN: Real = 0.15;

/// The wall of the easy problems grown by `m`: the slab `4 ≤ x ≤ 6` below `y = 6`.
fn in_wall(x: Real, y: Real, m: Real) -> bool {
    (4.0 - m..=6.0 + m).contains(&x) && y <= 6.0 + m
}

/// The obstacle shell around the goal of the impossible problems: distances 1 to 2.
fn in_shell(d: Real) -> bool {
    (1.0..=2.0).contains(&d)
}

const GOAL: [Real; 2] = [9.0, 1.5];
const GOAL_TOLERANCE: Real = 0.5;

/// The three problems of a case whose positions are `position(state)`.
fn problems<Sys: ControlSystem>(
    name: &'static str,
    system: Sys,
    position: fn(&StateOf<Sys>) -> [Real; 2],
    start: StateOf<Sys>,
    goal: StateOf<Sys>,
    invalid: StateOf<Sys>,
) -> KinoContractCase<Sys>
where
    Sys::Space: Clone,
{
    let space = system.space().clone();
    let propagation = Propagation::ompl_default(space.maximum_extent());
    let si = |checker: Arc<dyn StateValidityChecker<StateOf<Sys>>>| {
        Arc::new(SpaceInformation::new(space.clone(), checker))
    };
    let wall = |m: Real| {
        si(Arc::new(move |s: &StateOf<Sys>| {
            let p = position(s);
            !in_wall(p[0], p[1], m)
        }))
    };
    let shell = si(Arc::new(move |s: &StateOf<Sys>| {
        let p = position(s);
        !in_shell((p[0] - GOAL[0]).hypot(p[1] - GOAL[1]))
    }));
    let system = Arc::new(system);
    let problem = |si| KinoProblem {
        system: system.clone(),
        si,
        propagation,
        start: start.clone(),
        goal: goal.clone(),
        goal_tolerance: GOAL_TOLERANCE,
    };
    KinoContractCase {
        name,
        easy: problem(wall(MARGIN)),
        truth: wall(0.0),
        impossible: problem(shell),
        invalid,
    }
}

fn plane() -> SE2Space {
    SE2Space::new([0.0; 2], [10.0; 2])
}

/// A unicycle (speed up to 1, turn rate up to 1) in `[0, 10]²` from (1, 1) facing +x to
/// (9, 1.5) facing +y, past a wall; goal tolerance 0.5.
pub fn unicycle_case() -> KinoContractCase<Unicycle> {
    let system = Unicycle::new(plane(), 1.0, 1.0).expect("speed and turn bounds are positive");
    let goal = Se2::new(GOAL[0], GOAL[1], std::f64::consts::FRAC_PI_2);
    problems(
        "unicycle",
        system,
        |s| [s.x, s.y],
        Se2::new(1.0, 1.0, 0.0),
        goal,
        Se2::new(5.0, 1.0, 0.0),
    )
}

/// A kinematic car (wheelbase 0.5, speed up to 1, steering up to 30°) in `[0, 10]²`, the
/// same start, goal and wall as [`unicycle_case`].
pub fn kinematic_car_case() -> KinoContractCase<KinematicCar> {
    let goal = Se2::new(GOAL[0], GOAL[1], std::f64::consts::FRAC_PI_2);
    let car = KinematicCar::new(plane(), 0.5, 1.0, std::f64::consts::PI / 6.0)
        .expect("wheelbase, speed and steering bounds are positive");
    problems(
        "kinematic_car",
        car,
        |s| [s.x, s.y],
        Se2::new(1.0, 1.0, 0.0),
        goal,
        Se2::new(5.0, 1.0, 0.0),
    )
}

/// A double integrator (speed up to 1 per axis, acceleration up to 1) in `[0, 10]²` from
/// rest at (1, 1) to rest at (9, 1.5), past a wall; goal tolerance 0.5.
pub fn double_integrator_case() -> KinoContractCase<DoubleIntegrator> {
    let system = DoubleIntegrator::new([0.0; 2], [10.0; 2], 1.0, 1.0, 0.5)
        .expect("the box, speed and acceleration bounds are valid");
    problems(
        "double_integrator",
        system,
        |s| s.0,
        ([1.0, 1.0], [0.0; 2]),
        (GOAL, [0.0; 2]),
        ([5.0, 1.0], [0.0; 2]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{ControlTree, KinoOutcome};
    use crate::problem::Segment;
    use piano_cspace::Rng;
    use piano_sampling::PlannerStats;

    /// A planner that ignores the obstacles: it drives straight ahead at full speed until
    /// it is within the tolerance of the goal's position, and calls that a solution.
    struct Straight;

    impl KinoPlanner<Unicycle> for Straight {
        fn name(&self) -> &'static str {
            "straight"
        }
        fn solve(
            &mut self,
            problem: &KinoProblem<Unicycle>,
            _: &mut Termination,
            _: &mut dyn Rng,
        ) -> KinoOutcome<Se2, [Real; 2]> {
            let stats = PlannerStats::default();
            if !problem.si.is_valid(&problem.start) {
                return KinoOutcome::failure(PlannerStatus::InvalidStart, stats);
            }
            let prop = problem.propagator();
            let mut trajectory = Trajectory {
                start: problem.start,
                segments: Vec::new(),
                states: Vec::new(),
            };
            let mut s = problem.start;
            while !problem.reaches(problem.goal_distance(&s)) && s.x < 10.0 {
                s = prop.propagate(&s, &[1.0, 0.0], 1);
                trajectory.segments.push(Segment {
                    control: [1.0, 0.0],
                    steps: 1,
                });
                trajectory.states.push(s);
            }
            let goal_distance = problem.goal_distance(&s);
            KinoOutcome {
                status: if problem.reaches(goal_distance) {
                    PlannerStatus::ExactSolution
                } else {
                    PlannerStatus::Timeout
                },
                trajectory: Some(trajectory),
                goal_distance,
                stats,
                first_solution_time: None,
                cost: None,
            }
        }
        fn clear(&mut self) {}
        fn tree(&self) -> ControlTree<Se2, [Real; 2]> {
            ControlTree::default()
        }
    }

    #[test]
    fn a_planner_that_drives_through_the_wall_breaks_the_contract() {
        let mut case = unicycle_case();
        // A goal straight ahead, behind the wall.
        case.easy.goal = Se2::new(9.0, 1.0, 0.0);
        let make = || Box::new(Straight) as Box<dyn KinoPlanner<Unicycle>>;
        let e = check_kino_planner(&make, &case, &KinoContractSettings::default()).unwrap_err();
        assert_eq!(
            e.rule, "every state of the motion is valid at a tenth of the step",
            "{e}"
        );
        // With the goal of the case (facing +y), its end is not in the goal region.
        let e = check_kino_planner(&make, &unicycle_case(), &KinoContractSettings::default())
            .unwrap_err();
        assert_eq!(e.rule, "an easy problem is solved", "{e}");
    }
}

//! The planner contract as a test kit: what every planner of piano promises, checked on
//! problems in R², SE(2) and SE(3) that need no collision library (their obstacles are
//! closures). Run it on your own planner as piano runs it on its own:
//!
//! ```
//! use piano_sampling::contract::{ContractSettings, check_planner, r2_case, se2_case};
//! use piano_sampling::{Planner, RrtConnect};
//! let make = || Box::new(RrtConnect::new(Default::default())) as Box<dyn Planner<_>>;
//! check_planner(&make, &r2_case(), &ContractSettings::default()).unwrap();
//! let make = || Box::new(RrtConnect::new(Default::default())) as Box<dyn Planner<_>>;
//! check_planner(&make, &se2_case(), &ContractSettings::default()).unwrap();
//! ```
//!
//! The promises ([`check_planner`]):
//! 1. an easy problem (a wall with a wide gap) is solved exactly within the iteration
//!    budget;
//! 2. the path starts at the start and ends in the goal;
//! 3. every motion of the path is valid when re-checked at a tenth of the resolution
//!    against the true obstacles (the planner plans against the obstacles grown by
//!    [`MARGIN`], a little more than half the motion resolution, so a motion may pass
//!    within the margin of an obstacle, as discrete motion checks allow, but never into
//!    it);
//! 4. an impossible problem (the goal enclosed by an obstacle shell) is never reported
//!    solved;
//! 5. the same seed gives the same result, from a fresh planner and after `clear`;
//! 6. an invalid start is reported as [`PlannerStatus::InvalidStart`].
//!
//! [`record_run`] keeps everything one seeded run reports as exact values, for checks that
//! two runs agree bit for bit (the same answer on any number of threads, for instance).

use crate::{Planner, PlannerOutcome, PlannerStats, PlannerStatus, Termination};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::{SpaceInformation, ValidityCounts};
use piano_cspace::{Real, RealVectorSpace, SE2Space, SE3Space, Se2, Se3, StateSpace, seeded_rng};
use piano_geom::{Quat, Vec3};
use std::sync::Arc;

/// One kind of space with its contract problems.
pub struct ContractCase<S: StateSpace> {
    /// The space's name in messages (`R2`, `SE2`, `SE3`).
    pub name: &'static str,
    /// A problem every planner solves: a wall with a wide gap between start and goal
    /// (the wall grown by [`MARGIN`]).
    pub easy: PlanningProblem<S>,
    /// The easy problem's true obstacles, which re-checks use.
    pub truth: Arc<SpaceInformation<S>>,
    /// A problem without solution: the goal is valid but enclosed by an obstacle shell.
    pub impossible: PlanningProblem<S>,
    /// A state in collision, used as an invalid start.
    pub invalid: S::State,
}

/// The budgets and the seed of a contract run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ContractSettings {
    /// Iterations allowed on the easy problem.
    pub easy_iterations: u64,
    /// Iterations spent on the impossible problem.
    pub impossible_iterations: u64,
    /// The seed of every run.
    pub seed: u64,
}

impl Default for ContractSettings {
    fn default() -> Self {
        Self {
            easy_iterations: 20_000,
            impossible_iterations: 1_000,
            seed: 7,
        }
    }
}

/// A broken promise: which planner, on which space, which rule and what happened.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("planner {planner} on {case}: {rule}: {detail}")]
pub struct ContractViolation {
    /// The planner's name.
    pub planner: String,
    /// The case (`R2`, `SE2`, `SE3`).
    pub case: &'static str,
    /// The promise broken, in words.
    pub rule: &'static str,
    /// What happened.
    pub detail: String,
}

/// Everything one seeded run of a planner reports, as exact values (coordinates and costs
/// as their bits), so that two records are equal exactly when the runs agree bit for bit.
/// Times are left out: they are the one thing two runs never share.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunRecord {
    /// The run's status.
    pub status: PlannerStatus,
    /// The path's states, each as the bits of its coordinates.
    pub path: Option<Vec<Vec<u64>>>,
    /// The anytime progress: (iterations, bits of the best cost) per improvement.
    pub costs: Vec<(u64, u64)>,
    /// The planner's counters.
    pub stats: PlannerStats,
    /// The planner's graph afterwards: (states, edges).
    pub graph: (usize, usize),
    /// The validity checks the run made (the problem's counters are reset first).
    pub checks: ValidityCounts,
}

/// Runs `planner` on `problem` for `iterations` iterations from `seed` and records what it
/// reports (see [`RunRecord`]). The problem's check counters are reset before the run.
pub fn record_run<S: StateSpace>(
    problem: &PlanningProblem<S>,
    planner: &mut dyn Planner<S>,
    iterations: u64,
    seed: u64,
) -> RunRecord {
    problem.si.reset_counts();
    let out = planner.solve(
        problem,
        &mut Termination::iterations(iterations),
        &mut seeded_rng(seed),
    );
    let checks = problem.si.counts();
    let space = problem.si.space();
    let path = out.path.map(|p| {
        p.iter()
            .map(|s| space.coordinates(s).iter().map(|x| x.to_bits()).collect())
            .collect()
    });
    let costs = planner
        .progress()
        .iter()
        .map(|p| (p.iterations, p.best_cost.to_bits()))
        .collect();
    let g = planner.graph();
    RunRecord {
        status: out.status,
        path,
        costs,
        stats: out.stats,
        graph: (g.states.len(), g.edges.len()),
        checks,
    }
}

/// Whether two paths are the same state for state (distance 0 between each pair).
fn same_path<S: StateSpace>(space: &S, a: &[S::State], b: &[S::State]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| space.distance(x, y) == 0.0)
}

/// Checks the contract of the planners `make` builds on `case` (see the module's list).
///
/// # Errors
/// The first [`ContractViolation`] found.
pub fn check_planner<S: StateSpace + Clone>(
    make: &dyn Fn() -> Box<dyn Planner<S>>,
    case: &ContractCase<S>,
    settings: &ContractSettings,
) -> Result<(), ContractViolation> {
    let mut planner = make();
    let name = planner.name().to_string();
    let fail = |rule: &'static str, detail: String| ContractViolation {
        planner: name.clone(),
        case: case.name,
        rule,
        detail,
    };
    let run = |planner: &mut dyn Planner<S>, problem: &PlanningProblem<S>, iterations: u64| {
        planner.solve(
            problem,
            &mut Termination::iterations(iterations),
            &mut seeded_rng(settings.seed),
        )
    };
    let easy = &case.easy;
    let space = easy.space();
    let first: PlannerOutcome<S::State> = run(planner.as_mut(), easy, settings.easy_iterations);
    if first.status != PlannerStatus::ExactSolution {
        return Err(fail(
            "an easy problem is solved",
            format!(
                "status {:?} after {} iterations",
                first.status, settings.easy_iterations
            ),
        ));
    }
    let Some(path) = first.path.as_deref().filter(|p| !p.is_empty()) else {
        return Err(fail("an exact solution has a path", "no path".into()));
    };
    if space.distance(&path[0], &easy.start) != 0.0 {
        return Err(fail(
            "the path starts at the start",
            format!(
                "first state at distance {}",
                space.distance(&path[0], &easy.start)
            ),
        ));
    }
    let last = &path[path.len() - 1];
    if !easy.goal.is_satisfied(space, last) {
        return Err(fail(
            "the path ends in the goal",
            format!(
                "last state at distance {} from the goal",
                easy.goal.distance(space, last)
            ),
        ));
    }
    let fine = case.truth.at_resolution(easy.si.resolution() / 10.0);
    if let Some(i) = path
        .windows(2)
        .position(|w| !fine.check_motion(&w[0], &w[1]))
    {
        return Err(fail(
            "every motion is valid at a tenth of the resolution",
            format!("motion {i} of {} collides", path.len() - 1),
        ));
    }
    // The same seed: after clear, and from a fresh planner.
    planner.clear();
    let again = run(planner.as_mut(), easy, settings.easy_iterations);
    let fresh = run(make().as_mut(), easy, settings.easy_iterations);
    for (what, other) in [("after clear", &again), ("from a fresh planner", &fresh)] {
        let same = other.status == first.status
            && other
                .path
                .as_deref()
                .is_some_and(|p| same_path(space, p, path));
        if !same {
            return Err(fail(
                "the same seed gives the same result",
                format!("{what}: status {:?}, another path", other.status),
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
    let reached = none.path.as_deref().and_then(<[_]>::last).is_some_and(|s| {
        case.impossible
            .goal
            .is_satisfied(case.impossible.space(), s)
    });
    if none.status == PlannerStatus::ExactSolution || reached {
        return Err(fail(
            "an impossible problem is not reported solved",
            format!("status {:?}", none.status),
        ));
    }
    // An invalid start.
    let invalid = PlanningProblem {
        si: easy.si.clone(),
        start: case.invalid.clone(),
        goal: easy.goal.clone(),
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

/// How much the easy problems' wall is grown for the planner: more than half of the
/// longest unchecked segment in every case (1% of the maximum extent: 0.14 in R², at most
/// 0.18 in SE(3)), so that a segment clipping a corner between two checked states stays
/// outside the true wall.
pub const MARGIN: Real = 0.15;

/// The wall of the easy problems grown by `m`: the slab `4 ≤ x ≤ 6` below `y = 6` (and,
/// in 3D, below `z = 6` as well: the gap is a corner of the slab).
fn in_wall(x: Real, y: Real, z: Real, m: Real) -> bool {
    (4.0 - m..=6.0 + m).contains(&x) && y <= 6.0 + m && z <= 6.0 + m
}

/// The obstacle shell around the goal of the impossible problems: distances 1 to 2.
fn in_shell(d: Real) -> bool {
    (1.0..=2.0).contains(&d)
}

/// R² in `[0, 10]²`: from (1, 1) to (9, 1) past a wall; the impossible goal is enclosed.
pub fn r2_case() -> ContractCase<RealVectorSpace<2>> {
    let space = RealVectorSpace::<2>::new([0.0; 2], [10.0; 2])
        .expect("[0, 10]² is a valid box (finite, ordered bounds)");
    let goal = [9.0, 1.5];
    let wall = |m: Real| {
        Arc::new(SpaceInformation::new(
            space.clone(),
            Arc::new(move |q: &[Real; 2]| !in_wall(q[0], q[1], 0.0, m)),
        ))
    };
    let (easy, truth) = (wall(MARGIN), wall(0.0));
    let shell = Arc::new(SpaceInformation::new(
        space,
        Arc::new(move |q: &[Real; 2]| !in_shell((q[0] - goal[0]).hypot(q[1] - goal[1]))),
    ));
    ContractCase {
        name: "R2",
        easy: PlanningProblem::new(easy, [1.0, 1.0], goal),
        truth,
        impossible: PlanningProblem::new(shell, [1.0, 1.0], goal),
        invalid: [5.0, 1.0],
    }
}

/// SE(2) in `[0, 10]²`: a point robot that must also turn (θ from 0 to π/2).
pub fn se2_case() -> ContractCase<SE2Space> {
    let space = SE2Space::new([0.0; 2], [10.0; 2]);
    let goal = Se2::new(9.0, 1.5, std::f64::consts::FRAC_PI_2);
    let wall = |m: Real| {
        Arc::new(SpaceInformation::new(
            space.clone(),
            Arc::new(move |q: &Se2| !in_wall(q.x, q.y, 0.0, m)),
        ))
    };
    let (easy, truth) = (wall(MARGIN), wall(0.0));
    let shell = Arc::new(SpaceInformation::new(
        space,
        Arc::new(move |q: &Se2| !in_shell((q.x - goal.x).hypot(q.y - goal.y))),
    ));
    ContractCase {
        name: "SE2",
        easy: PlanningProblem::new(easy, Se2::new(1.0, 1.0, 0.0), goal).with_goal_tolerance(0.1),
        truth,
        impossible: PlanningProblem::new(shell, Se2::new(1.0, 1.0, 0.0), goal)
            .with_goal_tolerance(0.1),
        invalid: Se2::new(5.0, 1.0, 0.0),
    }
}

/// SE(3) in `[0, 10]³`: a point robot that must also turn (a quarter turn about z).
pub fn se3_case() -> ContractCase<SE3Space> {
    let space = SE3Space::new([0.0; 3], [10.0; 3]);
    let goal_position = Vec3::new(9.0, 1.5, 1.0);
    let goal = Se3::new(
        goal_position,
        Quat::from_rotation_z(std::f64::consts::FRAC_PI_2),
    );
    let start = Se3::new(Vec3::new(1.0, 1.0, 1.0), Quat::IDENTITY);
    let wall = |m: Real| {
        Arc::new(SpaceInformation::new(
            space.clone(),
            Arc::new(move |q: &Se3| !in_wall(q.position.x, q.position.y, q.position.z, m)),
        ))
    };
    let (easy, truth) = (wall(MARGIN), wall(0.0));
    let shell = Arc::new(SpaceInformation::new(
        space,
        Arc::new(move |q: &Se3| !in_shell(q.position.distance(goal_position))),
    ));
    ContractCase {
        name: "SE3",
        easy: PlanningProblem::new(easy, start, goal).with_goal_tolerance(0.1),
        truth,
        impossible: PlanningProblem::new(shell, start, goal).with_goal_tolerance(0.1),
        invalid: Se3::new(Vec3::new(5.0, 1.0, 1.0), Quat::IDENTITY),
    }
}

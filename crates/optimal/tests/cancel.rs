//! Nothing is lost when a planner is cancelled from another thread: a watcher thread sets
//! the termination's cancel flag once the planner has spent a number of state checks
//! (read live from the problem's counters), and the planner — running on a two-thread
//! pool, so its parallel parts are on — stops at its next look at the termination,
//! reports that the cancel stopped it, and returns its best result so far.
//!
//! The cancel comes after a fixed amount of work, and the runs are seeded, so whether a
//! solution exists by then does not depend on timing: every anytime planner here solves
//! its fixture well before the cancel (its first solution needs a small part of the
//! checks). The returned path is re-checked at a four times finer motion resolution.

mod common;

use piano_cspace::problem::PlanningProblem;
use piano_cspace::{StateSpace, seeded_rng};
use piano_optimal::{
    BitStar, BitStarParams, FmtStar, FmtStarParams, PathLength, PrmStar, PrmStarParams, RrtStar,
    RrtStarParams,
};
use piano_sampling::{Planner, PlannerOutcome, Prm, PrmParams, StopReason, Termination};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// What a cancelled run gave: the outcome, why it stopped, the state checks spent.
struct Cancelled<State> {
    outcome: PlannerOutcome<State>,
    stopped_by: Option<StopReason>,
    state_checks: u64,
}

/// Runs `planner` on two threads with no budget but a cancel flag, which a watcher
/// thread sets once `after` state checks have been spent. (A time limit of two minutes
/// only keeps a broken cancel from hanging the test; it would show as the stop reason.)
fn cancelled_after<S: StateSpace>(
    problem: &PlanningProblem<S>,
    planner: &mut dyn Planner<S>,
    after: u64,
    seed: u64,
) -> Cancelled<S::State> {
    problem.si.reset_counts();
    let cancel = Arc::new(AtomicBool::new(false));
    let finished = AtomicBool::new(false);
    let mut termination = Termination::time(120.0).with_cancel(cancel.clone());
    let outcome = std::thread::scope(|scope| {
        scope.spawn(|| {
            while !finished.load(Ordering::SeqCst) {
                if problem.si.counts().state_checks >= after {
                    cancel.store(true, Ordering::SeqCst);
                    return;
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        });
        let outcome = piano_sampling::parallel::with_threads(2, || {
            planner.solve(problem, &mut termination, &mut seeded_rng(seed))
        })
        .expect("two threads");
        finished.store(true, Ordering::SeqCst);
        outcome
    });
    Cancelled {
        outcome,
        stopped_by: termination.stop_reason(),
        state_checks: problem.si.counts().state_checks,
    }
}

/// Cancels an anytime planner after `after` state checks and checks that it returns a
/// solution, valid at a finer resolution, that is its best so far.
fn returns_its_best_path_when_cancelled<S: StateSpace + Clone>(
    what: &str,
    problem: &PlanningProblem<S>,
    planner: &mut dyn Planner<S>,
    after: u64,
) {
    let run = cancelled_after(problem, planner, after, 3);
    assert_eq!(
        run.stopped_by,
        Some(StopReason::Cancelled),
        "{what}: the cancel stopped it"
    );
    assert!(
        run.state_checks >= after,
        "{what}: stopped before the cancel"
    );
    assert!(
        run.outcome.status.is_exact(),
        "{what}: {:?} after {} state checks",
        run.outcome.status,
        run.state_checks
    );
    let path = run.outcome.path.expect("an exact solution has a path");
    let space = problem.si.space();
    assert_eq!(space.distance(&path[0], &problem.start), 0.0, "{what}");
    assert!(
        problem.goal.is_satisfied(space, path.last().unwrap()),
        "{what}: the path ends in the goal"
    );
    let finer = problem.si.at_resolution(problem.si.resolution() / 4.0);
    assert!(finer.check_path(&path), "{what}: invalid at 4x resolution");
    let history = planner.progress();
    let best = history.last().expect("a solution was reported").best_cost;
    let cost = piano_optimal::Objective::path_cost(&PathLength::new(), &problem.si, &path);
    assert!(
        (cost - best).abs() <= 1e-9 * best.max(1.0),
        "{what}: the path costs {cost}, its best so far was {best}"
    );
}

#[test]
fn anytime_planners_return_their_best_path_when_cancelled() {
    let problem = common::scene("scenes/point_maze.scene.json")
        .r2_problem()
        .unwrap();
    let after = 400_000;
    returns_its_best_path_when_cancelled(
        "RRT*",
        &problem,
        &mut RrtStar::new(RrtStarParams::default()),
        after,
    );
    returns_its_best_path_when_cancelled(
        "FMT*",
        &problem,
        &mut FmtStar::new(FmtStarParams::default()),
        after,
    );
    returns_its_best_path_when_cancelled(
        "BIT*",
        &problem,
        &mut BitStar::new(BitStarParams::default()),
        after,
    );
    returns_its_best_path_when_cancelled(
        "PRM*",
        &problem,
        &mut PrmStar::new(PrmStarParams::default()),
        after,
    );
}

#[test]
fn prm_cancelled_in_its_parallel_rounds_keeps_a_valid_roadmap() {
    // No path exists, so only the cancel stops PRM; what it has is its roadmap, kept for
    // the next query.
    let problem = common::scene("scenes/unsolvable/enclosed_goal.scene.json")
        .r2_problem()
        .unwrap();
    let mut prm = Prm::new(PrmParams::default());
    let after = 200_000;
    let run = cancelled_after(&problem, &mut prm, after, 3);
    assert_eq!(run.stopped_by, Some(StopReason::Cancelled));
    assert!(run.state_checks >= after);
    assert!(run.outcome.path.is_none());
    let graph = prm.graph();
    assert!(
        graph.states.len() > 100 && !graph.edges.is_empty(),
        "the roadmap grew: {} milestones",
        graph.states.len()
    );
    let finer = problem.si.at_resolution(problem.si.resolution() / 4.0);
    for &(a, b) in &graph.edges {
        assert!(
            finer.check_motion(&graph.states[a], &graph.states[b]),
            "roadmap edge {a}-{b} invalid at 4x resolution"
        );
    }
    assert_eq!(run.outcome.stats.graph_states, graph.states.len());
}

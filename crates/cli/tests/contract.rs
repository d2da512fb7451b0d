//! The planner contract: every planner of `piano plan` passes the same checks.
//!
//! * solve, clear, solve again: the same path for the same seed;
//! * fresh planners with the same seed give the same path;
//! * an iteration budget is respected and an exhausted or signalled termination condition
//!   stops the planner before it does any work;
//! * an invalid start, an invalid goal and an unreachable goal are reported as statuses;
//! * returned paths start at the start, end at the goal and are valid.
//!
//! And probabilistic completeness, shown: on the narrow-passage fixture, over fixed seeds,
//! the success rate at an iteration budget never falls as the budget grows (each seed's
//! run is the same up to the budget, so the successes are nested) and reaches at least
//! 95%.

use piano_cli::planners::{geometric_planners, make_planner};
use piano_collision::scene::Scene;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{RealVectorSpace, seeded_rng};
use piano_sampling::{PlannerStatus, Termination};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

fn scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes")
            .join(name),
    )
    .unwrap()
}

fn planners() -> Vec<&'static str> {
    geometric_planners().map(|(n, _)| n).collect()
}

/// The planners that stop at their first solution (the anytime planners of piano-optimal
/// keep improving until their budget is spent, so "iterations needed" means something
/// else for them; their own tests cover convergence).
const FIRST_SOLUTION_PLANNERS: &[&str] = &["rrt-connect", "rrt", "est", "biest", "prm", "lazy-prm"];

type Problem = PlanningProblem<RealVectorSpace<2>>;

fn with_start(p: &Problem, start: [f64; 2]) -> Problem {
    PlanningProblem {
        si: p.si.clone(),
        start,
        goal: p.goal.clone(),
    }
}

#[test]
fn every_planner_keeps_the_contract() {
    let forest = scene("disc_forest.scene.json").r2_problem().unwrap();
    let enclosed = scene("unsolvable/enclosed_goal.scene.json")
        .r2_problem()
        .unwrap();
    for name in planners() {
        let mut planner = make_planner(name, &[]).unwrap();
        // Solve, clear, solve again.
        let first = planner.solve(
            &forest,
            &mut Termination::iterations(20_000),
            &mut seeded_rng(11),
        );
        assert_eq!(first.status, PlannerStatus::ExactSolution, "{name}");
        let path = first.path.clone().unwrap();
        assert_eq!(
            path.first(),
            Some(&forest.start),
            "{name}: the path must start at the start"
        );
        assert!(
            forest
                .goal
                .is_satisfied(forest.space(), path.last().unwrap()),
            "{name}: the path must reach the goal"
        );
        assert!(
            forest.si.check_path(&path),
            "{name}: the path must be valid"
        );
        assert!(first.stats.iterations <= 20_000, "{name}: budget exceeded");
        planner.clear();
        let again = planner.solve(
            &forest,
            &mut Termination::iterations(20_000),
            &mut seeded_rng(11),
        );
        assert_eq!(
            again.path.as_ref(),
            Some(&path),
            "{name}: solve, clear, solve again changed the path"
        );
        let fresh = make_planner(name, &[]).unwrap().solve(
            &forest,
            &mut Termination::iterations(20_000),
            &mut seeded_rng(11),
        );
        assert_eq!(
            fresh.path.as_ref(),
            Some(&path),
            "{name}: the same seed gave another path"
        );

        // Termination fires before any work.
        planner.clear();
        let none = planner.solve(&forest, &mut Termination::iterations(0), &mut seeded_rng(1));
        assert_eq!(none.status, PlannerStatus::Timeout, "{name}");
        assert_eq!(none.stats.iterations, 0, "{name}");
        let signal = Arc::new(AtomicBool::new(true));
        let stopped = planner.solve(
            &forest,
            &mut Termination::unlimited().with_cancel(signal),
            &mut seeded_rng(1),
        );
        assert_eq!(
            stopped.status,
            PlannerStatus::Timeout,
            "{name}: a raised signal must stop the planner"
        );

        // Invalid start, invalid goal, unreachable goal.
        let bad_start = planner.solve(
            &with_start(&forest, [2.0, 2.0]),
            &mut Termination::iterations(100),
            &mut seeded_rng(1),
        );
        assert_eq!(bad_start.status, PlannerStatus::InvalidStart, "{name}");
        let out_of_bounds = planner.solve(
            &with_start(&forest, [-1.0, 2.0]),
            &mut Termination::iterations(100),
            &mut seeded_rng(1),
        );
        assert_eq!(out_of_bounds.status, PlannerStatus::InvalidStart, "{name}");
        let mut bad_goal = forest.clone();
        bad_goal.goal = piano_cspace::problem::Goal::State {
            state: [5.5, 2.5],
            tolerance: 0.0,
        };
        let bad = planner.solve(
            &bad_goal,
            &mut Termination::iterations(100),
            &mut seeded_rng(1),
        );
        assert_eq!(bad.status, PlannerStatus::InvalidGoal, "{name}");
        let unreachable = planner.solve(
            &enclosed,
            &mut Termination::iterations(3_000),
            &mut seeded_rng(1),
        );
        assert!(
            matches!(
                unreachable.status,
                PlannerStatus::Timeout | PlannerStatus::ApproximateSolution
            ),
            "{name}: an unreachable goal gave {:?}",
            unreachable.status
        );
        if let Some(p) = &unreachable.path {
            assert!(
                unreachable.goal_distance > 0.0 && enclosed.si.check_path(p),
                "{name}: approximate paths are valid and say how far they end"
            );
        }
    }
}

#[test]
fn success_rate_rises_to_one_with_the_budget() {
    let narrow = scene("narrow_passage.scene.json").r2_problem().unwrap();
    let budgets = [
        3u64, 10, 30, 100, 300, 1_000, 3_000, 10_000, 30_000, 100_000,
    ];
    let max = *budgets.last().unwrap();
    for &name in FIRST_SOLUTION_PLANNERS {
        // One run per seed at the largest budget tells, for every smaller budget, whether
        // that seed succeeds within it: a run is the same up to any budget, so it succeeds
        // within b iterations exactly when it needed at most b. Three seeds are re-run just
        // below and at their need, to check that this nesting really holds.
        let needed: Vec<Option<u64>> = (0..20u64)
            .map(|seed| {
                let o = make_planner(name, &[]).unwrap().solve(
                    &narrow,
                    &mut Termination::iterations(max),
                    &mut seeded_rng(seed),
                );
                o.status.is_exact().then_some(o.stats.iterations)
            })
            .collect();
        for (seed, n) in needed
            .iter()
            .enumerate()
            .filter(|(_, n)| n.is_some())
            .take(3)
        {
            let Some(n) = *n else { continue };
            for b in [n.saturating_sub(1), n] {
                let o = make_planner(name, &[]).unwrap().solve(
                    &narrow,
                    &mut Termination::iterations(b),
                    &mut seeded_rng(seed as u64),
                );
                assert_eq!(
                    o.status.is_exact(),
                    b >= n,
                    "{name}: seed {seed} needed {n} iterations but the budget {b} gave {:?}",
                    o.status
                );
            }
        }
        let rates: Vec<f64> = budgets
            .iter()
            .map(|&b| {
                needed.iter().filter(|n| n.is_some_and(|n| n <= b)).count() as f64
                    / needed.len() as f64
            })
            .collect();
        assert!(rates.windows(2).all(|w| w[0] <= w[1]), "{name}: {rates:?}");
        assert!(
            *rates.last().unwrap() >= 0.95,
            "{name}: success rate {rates:?} does not approach 1"
        );
        assert!(
            rates[0] < 1.0,
            "{name}: the smallest budget already always succeeds ({rates:?}); the test would show nothing"
        );
        eprintln!("{name}: success rates over budgets {budgets:?}: {rates:?}");
    }
}

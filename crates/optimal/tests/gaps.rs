//! Certified gaps: on point and disc robots among polygons the exact optimum is known
//! (visibility graph, `piano_optimal::certify`; its lengths agree with the pyvisgraph
//! reference lengths of `fixtures/visgraph`), so each planner's cost is held to within
//! 5% of it on fixed seeds and iteration budgets, and its history to never get worse.
//! In free space the cost must converge to the straight-line distance.

mod common;

use piano_cspace::problem::PlanningProblem;
use piano_cspace::{RealVectorSpace, StateSpace, seeded_rng};
use piano_optimal::registry::make_planner;
use piano_optimal::{Objective, PathLength};
use piano_sampling::{Planner, Termination};

/// The planners and the iteration budget each gets on the fixtures.
const BUDGETS: &[(&str, u64)] = &[
    ("rrt-star", 3000),
    ("informed-rrt-star", 3000),
    ("prm-star", 2000),
    ("bit-star", 6000),
    ("fmt-star", 4000),
];

/// Fixtures with their reference lengths (from fixtures/visgraph/*.json, pyvisgraph);
/// `None` for the disc scene, whose optimum only piano's certificate gives.
const FIXTURES: &[(&str, Option<f64>)] = &[
    ("u_trap", Some(13.841619252964)),
    ("two_blocks", Some(11.478708664619)),
    ("mixed", Some(11.578471156776)),
    ("disc_boxes", None),
];

const SEEDS: [u64; 2] = [1, 2];

/// Runs a planner and checks what every run must satisfy; returns the best cost.
fn run<S: StateSpace + 'static>(
    planner: &mut dyn Planner<S>,
    problem: &PlanningProblem<S>,
    budget: u64,
    seed: u64,
) -> f64 {
    let name = planner.name();
    let out = planner.solve(
        problem,
        &mut Termination::iterations(budget),
        &mut seeded_rng(seed),
    );
    assert!(
        out.status.is_exact(),
        "{name}: no solution in {budget} iterations"
    );
    let path = out.path.expect("a path");
    assert!(problem.si.check_path(&path), "{name}: invalid path");
    let history = planner.progress();
    assert!(!history.is_empty(), "{name}: no progress reported");
    for w in history.windows(2) {
        assert!(
            w[1].best_cost < w[0].best_cost
                && w[1].time >= w[0].time
                && w[1].iterations >= w[0].iterations,
            "{name}: the history {w:?} is not an improvement"
        );
    }
    let best = history.last().unwrap().best_cost;
    let cost = PathLength::new().path_cost(&problem.si, &path);
    assert!(
        (cost - best).abs() <= 1e-9 * best.max(1.0),
        "{name}: the returned path costs {cost}, the reported best is {best}"
    );
    best
}

#[test]
fn certificates_match_the_reference_lengths() {
    for &(name, reference) in FIXTURES {
        let scene = common::scene(&format!("visgraph/{name}.scene.json"));
        let c = common::optimum(&scene);
        assert!(
            c.lower <= c.upper && c.upper <= c.lower * 1.002,
            "{name}: {c:?}"
        );
        if let Some(want) = reference {
            assert!(
                (c.lower - want).abs() < 1e-9,
                "{name}: {} vs {want}",
                c.lower
            );
        }
    }
}

#[test]
fn every_planner_gets_within_five_percent_of_the_optimum() {
    for &(fixture, _) in FIXTURES {
        let scene = common::scene(&format!("visgraph/{fixture}.scene.json"));
        let optimum = common::optimum(&scene);
        let problem = scene.r2_problem().unwrap();
        for &(name, budget) in BUDGETS {
            for seed in SEEDS {
                let mut planner = make_planner::<RealVectorSpace<2>>(name, &[], None).unwrap();
                let best = run(planner.as_mut(), &problem, budget, seed);
                let gap = optimum.gap(best);
                assert!(
                    best >= optimum.lower - 1e-9,
                    "{fixture}/{name}/seed {seed}: cost {best} below the certified optimum {optimum:?}"
                );
                assert!(
                    gap <= 0.05,
                    "{fixture}/{name}/seed {seed}: gap {:.2}% after {budget} iterations",
                    100.0 * gap
                );
            }
        }
    }
}

#[test]
fn in_free_space_the_cost_converges_to_the_straight_line() {
    let scene = common::scene("visgraph/visible.scene.json");
    let mut problem = scene.r2_problem().unwrap();
    // Clear the obstacle away: the same bounds, no obstacles.
    let space = problem.space().clone();
    problem.si = std::sync::Arc::new(piano_cspace::validity::SpaceInformation::new(
        space,
        std::sync::Arc::new(|_: &[f64; 2]| true),
    ));
    let line = problem
        .space()
        .distance(&problem.start, problem.goal.state().unwrap());
    for &(name, _) in BUDGETS {
        let mut gaps = Vec::new();
        for budget in [3000u64, 8000] {
            let mut planner = make_planner::<RealVectorSpace<2>>(name, &[], None).unwrap();
            let best = run(planner.as_mut(), &problem, budget, 5);
            assert!(
                best >= line - 1e-12,
                "{name}: shorter than the straight line"
            );
            gaps.push(best / line - 1.0);
        }
        assert!(gaps[1] <= gaps[0], "{name}: {gaps:?}");
        assert!(
            gaps[1] < 0.002,
            "{name}: {:.4}% above the straight line",
            100.0 * gaps[1]
        );
    }
}

#[test]
fn in_free_se2_the_cost_converges_to_the_distance() {
    use piano_cspace::{SE2Space, Se2};
    let space = SE2Space::new([0.0, 0.0], [10.0, 10.0]);
    let si = std::sync::Arc::new(piano_cspace::validity::SpaceInformation::new(
        space,
        std::sync::Arc::new(|_: &Se2| true),
    ));
    let problem = PlanningProblem::new(si, Se2::new(1.0, 1.0, 0.0), Se2::new(9.0, 8.0, 2.5));
    let d = problem
        .space()
        .distance(&problem.start, problem.goal.state().unwrap());
    for name in ["rrt-star", "informed-rrt-star", "bit-star"] {
        let mut planner = make_planner::<SE2Space>(name, &[], None).unwrap();
        let best = run(planner.as_mut(), &problem, 4000, 3);
        assert!(
            best >= d - 1e-12 && best < 1.02 * d,
            "{name}: {best} vs {d}"
        );
    }
}

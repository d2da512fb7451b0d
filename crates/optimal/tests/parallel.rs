//! The optimal planners with parallel parts (FMT*'s expansions, PRM*'s motion checks) give
//! the same answer on any number of threads: the same path (as bits), cost history,
//! iterations, graph and number of collision checks on 1, 2, 3 and 8 threads (more threads
//! than this machine has cores included).

use piano_collision::scene::Scene;
use piano_cspace::StateSpace;
use piano_cspace::problem::PlanningProblem;
use piano_optimal::{BitStar, BitStarParams, FmtStar, FmtStarParams, PrmStar, PrmStarParams};
use piano_sampling::Planner;
use piano_sampling::contract::record_run;
use std::path::Path;

fn scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes")
            .join(name),
    )
    .unwrap()
}

/// Runs the planners `make` builds on `problem` from each seed on 1, 2, 3 and 8 threads
/// and asserts that every run solves it and that all of them report the same.
fn same_on_any_threads<S: StateSpace + 'static>(
    what: &str,
    problem: &PlanningProblem<S>,
    make: &(dyn Fn() -> Box<dyn Planner<S>> + Sync),
    iterations: u64,
    seeds: &[u64],
) {
    piano_testkit::threads::same_on_any_threads(what, seeds, |seed| {
        let record = record_run(problem, make().as_mut(), iterations, seed);
        assert!(
            record.path.is_some(),
            "{what}: the planner solves the fixture"
        );
        record
    });
}

#[test]
fn fmt_star_gives_the_same_tree_path_and_costs_on_any_number_of_threads() {
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    let params = FmtStarParams {
        num_samples: 500,
        ..FmtStarParams::default()
    };
    let p = params.clone();
    let make = move || Box::new(FmtStar::new(p.clone())) as Box<dyn Planner<_>>;
    same_on_any_threads("FMT*, R2", &r2, &make, 3_000, &[1, 2]);
    let radius = FmtStarParams {
        nearest_k: false,
        ..params.clone()
    };
    let make = move || Box::new(FmtStar::new(radius.clone())) as Box<dyn Planner<_>>;
    same_on_any_threads("FMT* (radius), R2", &r2, &make, 3_000, &[1, 2]);
    let make = move || Box::new(FmtStar::new(params.clone())) as Box<dyn Planner<_>>;
    same_on_any_threads("FMT*, SE2", &se2, &make, 3_000, &[1, 2]);
}

#[test]
fn prm_star_gives_the_same_roadmap_path_and_costs_on_any_number_of_threads() {
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    let make = || Box::new(PrmStar::new(PrmStarParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("PRM*, R2", &r2, &make, 1_500, &[1, 2]);
    let make = || Box::new(PrmStar::new(PrmStarParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("PRM*, SE2", &se2, &make, 1_500, &[1, 2]);
}

#[test]
fn bit_star_gives_the_same_tree_path_and_costs_on_any_number_of_threads() {
    // Its batches are drawn in parallel (one seed per draw); several batches and a
    // pruning happen within the budget.
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    let make = || Box::new(BitStar::new(BitStarParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("BIT*, R2", &r2, &make, 3_000, &[1, 2]);
    let make = || Box::new(BitStar::new(BitStarParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("BIT*, SE2", &se2, &make, 15_000, &[1, 2]);
}

//! The optimal planners with parallel parts (FMT*'s expansions, PRM*'s motion checks) give
//! the same answer on any number of threads: the same path (as bits), cost history,
//! iterations, graph and number of collision checks on 1, 2, 3 and 8 threads (more threads
//! than this machine has cores included).

use piano_collision::scene::Scene;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{StateSpace, seeded_rng};
use piano_optimal::{FmtStar, FmtStarParams, PrmStar, PrmStarParams};
use piano_sampling::parallel::with_threads;
use piano_sampling::{Planner, Termination};
use std::path::Path;

fn scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes")
            .join(name),
    )
    .unwrap()
}

/// Everything a run reports, as bits.
fn run<S: StateSpace + 'static>(
    problem: &PlanningProblem<S>,
    make: &(dyn Fn() -> Box<dyn Planner<S>> + Sync),
    iterations: u64,
    seed: u64,
    threads: usize,
) -> String {
    with_threads(threads, || {
        problem.si.reset_counts();
        let mut planner = make();
        let out = planner.solve(
            problem,
            &mut Termination::iterations(iterations),
            &mut seeded_rng(seed),
        );
        let checks = problem.si.counts();
        let path: Vec<Vec<u64>> = out
            .path
            .expect("the planner solves the fixture")
            .iter()
            .map(|s| {
                let c = problem.si.space().coordinates(s);
                c.iter().map(|x| x.to_bits()).collect()
            })
            .collect();
        let costs: Vec<(u64, u64)> = planner
            .progress()
            .iter()
            .map(|p| (p.iterations, p.best_cost.to_bits()))
            .collect();
        let g = planner.graph();
        format!(
            "{:?} {path:?} costs {costs:?} stats {:?} graph {} {} checks {checks:?}",
            out.status,
            out.stats,
            g.states.len(),
            g.edges.len(),
        )
    })
    .unwrap()
}

fn same_on_any_threads<S: StateSpace + 'static>(
    what: &str,
    problem: &PlanningProblem<S>,
    make: &(dyn Fn() -> Box<dyn Planner<S>> + Sync),
    iterations: u64,
) {
    for seed in [1, 2] {
        let reference = run(problem, make, iterations, seed, 1);
        for threads in [2, 3, 8] {
            assert_eq!(
                reference,
                run(problem, make, iterations, seed, threads),
                "{what}, seed {seed}, {threads} threads"
            );
        }
    }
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
    same_on_any_threads("FMT*, R2", &r2, &make, 3_000);
    let radius = FmtStarParams {
        nearest_k: false,
        ..params.clone()
    };
    let make = move || Box::new(FmtStar::new(radius.clone())) as Box<dyn Planner<_>>;
    same_on_any_threads("FMT* (radius), R2", &r2, &make, 3_000);
    let make = move || Box::new(FmtStar::new(params.clone())) as Box<dyn Planner<_>>;
    same_on_any_threads("FMT*, SE2", &se2, &make, 3_000);
}

#[test]
fn prm_star_gives_the_same_roadmap_path_and_costs_on_any_number_of_threads() {
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    let make = || Box::new(PrmStar::new(PrmStarParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("PRM*, R2", &r2, &make, 1_500);
    let make = || Box::new(PrmStar::new(PrmStarParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("PRM*, SE2", &se2, &make, 1_500);
}

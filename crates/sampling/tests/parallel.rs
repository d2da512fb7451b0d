//! Planners that check motions in parallel give the same answer on any number of threads:
//! the same path, the same roadmap size and the same number of collision checks on 1, 2, 3
//! and 8 threads (more threads than this machine has cores included).

use piano_collision::scene::Scene;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{StateSpace, seeded_rng};
use piano_sampling::{Planner, Prm, PrmParams, Termination};
use std::path::Path;

fn scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes")
            .join(name),
    )
    .unwrap()
}

/// Everything a run reports, as bits: path coordinates, counts.
fn run<S: StateSpace + 'static>(problem: &PlanningProblem<S>, seed: u64, threads: usize) -> String {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            problem.si.reset_counts();
            let mut prm = Prm::new(PrmParams::default());
            let out = prm.solve(
                problem,
                &mut Termination::iterations(20_000),
                &mut seeded_rng(seed),
            );
            let checks = problem.si.counts();
            let path: Vec<Vec<u64>> = out
                .path
                .expect("PRM solves the fixture")
                .iter()
                .map(|s| {
                    problem
                        .si
                        .space()
                        .coordinates(s)
                        .iter()
                        .map(|x| x.to_bits())
                        .collect()
                })
                .collect();
            format!(
                "{path:?} milestones {} edges {} iterations {} checks {:?}",
                prm.milestone_count(),
                prm.edge_count(),
                out.stats.iterations,
                checks
            )
        })
}

#[test]
fn prm_gives_the_same_roadmap_and_path_on_any_number_of_threads() {
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    for seed in [1, 2] {
        let reference = run(&r2, seed, 1);
        for threads in [2, 3, 8] {
            assert_eq!(
                reference,
                run(&r2, seed, threads),
                "R2, seed {seed}, {threads} threads"
            );
        }
        let reference = run(&se2, seed, 1);
        for threads in [2, 3, 8] {
            assert_eq!(
                reference,
                run(&se2, seed, threads),
                "SE2, seed {seed}, {threads} threads"
            );
        }
    }
}

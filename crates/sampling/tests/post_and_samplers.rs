//! Path post-processing keeps paths valid and never longer; samplers return what they
//! promise; PRM answers several queries from one roadmap and survives a save and load.

use piano_collision::scene::Scene;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{StateSpace, seeded_rng};
use piano_sampling::prm::RoadmapFile;
use piano_sampling::sampler::{
    BridgeTestSampler, GaussianSampler, ObstacleBasedSampler, Sampler, UniformValidSampler,
};
use piano_sampling::simplify::{reduce_vertices, shortcut, simplify, smooth_bspline};
use piano_sampling::{Planner, Prm, PrmParams, Rrt, RrtParams, Termination};
use std::path::Path;

fn scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes")
            .join(name),
    )
    .unwrap()
}

#[test]
fn simplification_keeps_paths_valid_and_never_longer() {
    let problems = [scene("piano_movers.scene.json").se2_problem().unwrap()];
    for problem in &problems {
        for seed in 0..5 {
            let mut rrt = Rrt::new(RrtParams::default());
            let out = rrt.solve(
                problem,
                &mut Termination::iterations(50_000),
                &mut seeded_rng(seed),
            );
            let path = out.path.expect("RRT solves the piano movers' scene");
            let length = problem.si.path_length(&path);
            let mut rng = seeded_rng(100 + seed);
            #[allow(clippy::type_complexity)]
            let steps: [(&str, &dyn Fn(&mut Vec<_>, &mut dyn piano_cspace::Rng)); 4] = [
                ("reduce_vertices", &|p, r| {
                    let n = p.len();
                    reduce_vertices(&problem.si, p, n, n, r);
                }),
                ("shortcut", &|p, r| {
                    let n = p.len();
                    shortcut(&problem.si, p, 2 * n, n, r);
                }),
                ("smooth_bspline", &|p, _| {
                    smooth_bspline(&problem.si, p, 3, 0.01)
                }),
                ("simplify", &|p, r| {
                    simplify(&problem.si, p, &mut Termination::iterations(200), r)
                }),
            ];
            for (name, step) in steps {
                let mut p = path.clone();
                step(&mut p, &mut rng);
                assert!(
                    problem.si.check_path(&p),
                    "{name} broke the path (seed {seed})"
                );
                assert_eq!(p.first(), path.first(), "{name} moved the start");
                assert_eq!(p.last(), path.last(), "{name} moved the goal");
                let l = problem.si.path_length(&p);
                if name != "smooth_bspline" {
                    assert!(
                        l <= length + 1e-9,
                        "{name} made the path longer: {l} > {length}"
                    );
                }
            }
            let mut p = path.clone();
            simplify(
                &problem.si,
                &mut p,
                &mut Termination::iterations(200),
                &mut rng,
            );
            assert!(
                problem.si.path_length(&p) < length,
                "simplify found nothing to shorten on a raw RRT path (seed {seed})"
            );
        }
    }
}

/// The mean distance to the nearest obstacle of a sampler's states.
fn mean_clearance<S: StateSpace>(
    problem: &PlanningProblem<S>,
    sampler: &mut dyn Sampler<S>,
    n: usize,
) -> f64 {
    let mut rng = seeded_rng(3);
    let mut total = 0.0;
    let mut count = 0;
    while count < n {
        let Some(s) = sampler.sample(&problem.si, &mut rng) else {
            continue;
        };
        assert!(
            problem.si.is_valid(&s),
            "{} returned an invalid state",
            sampler.name()
        );
        total += problem.si.checker().clearance(&s).unwrap();
        count += 1;
    }
    total / n as f64
}

#[test]
fn valid_samplers_return_valid_states_where_they_promise() {
    let forest = scene("disc_forest.scene.json").r2_problem().unwrap();
    let uniform = mean_clearance(&forest, &mut UniformValidSampler::default(), 400);
    let gaussian = mean_clearance(&forest, &mut GaussianSampler::default(), 400);
    let tight = mean_clearance(
        &forest,
        &mut GaussianSampler {
            std_dev: Some(0.25),
            ..Default::default()
        },
        400,
    );
    let obstacle = mean_clearance(&forest, &mut ObstacleBasedSampler::default(), 400);
    // Gaussian and obstacle-based samples hug the obstacles, Gaussian ones the more so the
    // smaller the pair's spread (OMPL's default spread is a tenth of the space's extent).
    assert!(
        gaussian < 0.9 * uniform,
        "gaussian {gaussian} vs uniform {uniform}"
    );
    assert!(
        tight < 0.5 * uniform,
        "gaussian (σ = 0.25) {tight} vs uniform {uniform}"
    );
    assert!(
        obstacle < 0.2 * uniform,
        "obstacle-based {obstacle} vs uniform {uniform}"
    );
    // The bridge test finds the narrow passage: its samples crowd the gap's column.
    let narrow = scene("narrow_passage.scene.json").r2_problem().unwrap();
    let mut bridge = BridgeTestSampler::default();
    let mut rng = seeded_rng(8);
    let mut in_gap = 0;
    let mut n = 0;
    while n < 200 {
        let Some(s) = bridge.sample(&narrow.si, &mut rng) else {
            continue;
        };
        assert!(narrow.si.is_valid(&s));
        n += 1;
        if (s[0] - 5.0).abs() < 0.6 && (s[1] - 6.45).abs() < 0.6 {
            in_gap += 1;
        }
    }
    // The gap region is under 1% of the free space; bridge samples land there far more often.
    assert!(
        in_gap > 20,
        "only {in_gap} of 200 bridge samples near the gap"
    );
}

#[test]
fn prm_answers_several_queries_and_survives_save_and_load() {
    let problem = scene("disc_forest.scene.json").r2_problem().unwrap();
    let mut prm = Prm::new(PrmParams::default());
    let first = prm.solve(
        &problem,
        &mut Termination::iterations(20_000),
        &mut seeded_rng(1),
    );
    assert!(first.status.is_exact());
    let grown = prm.milestone_count();
    // A second query between two other free states reuses the roadmap.
    let second = PlanningProblem::new(problem.si.clone(), [11.4, 0.6], [0.6, 7.4]);
    let out = prm.solve(
        &second,
        &mut Termination::iterations(20_000),
        &mut seeded_rng(2),
    );
    assert!(out.status.is_exact());
    // (A first query solved in a handful of iterations gives no scale: at least 16.)
    assert!(
        out.stats.iterations < first.stats.iterations.max(16) * 2,
        "the second query rebuilt the roadmap: {} iterations after {}",
        out.stats.iterations,
        first.stats.iterations
    );
    assert!(prm.milestone_count() >= grown + 2);
    // Save, load into a fresh planner, and answer a query without growing.
    let space = problem.space();
    let file: RoadmapFile = prm.roadmap(space);
    let json = serde_json::to_string(&file).unwrap();
    let back: RoadmapFile = serde_json::from_str(&json).unwrap();
    let mut loaded = Prm::new(PrmParams::default());
    loaded.load_roadmap(space, &back).unwrap();
    assert_eq!(loaded.milestone_count(), prm.milestone_count());
    assert_eq!(loaded.edge_count(), prm.edge_count());
    let third = PlanningProblem::new(problem.si.clone(), [0.6, 7.4], [11.4, 0.6]);
    let out = loaded.solve(&third, &mut Termination::iterations(0), &mut seeded_rng(3));
    assert!(
        out.status.is_exact(),
        "the loaded roadmap answers without sampling: {:?}",
        out.status
    );
    assert!(problem.si.check_path(out.path.as_ref().unwrap()));
    // Bad files are refused with a reason.
    let mut broken = back.clone();
    broken.edges.push((0, broken.states.len() + 5));
    assert!(
        loaded
            .load_roadmap(space, &broken)
            .unwrap_err()
            .to_string()
            .contains("refers to state")
    );
    let mut wrong = back;
    wrong.space = "SE(3)".into();
    assert!(loaded.load_roadmap(space, &wrong).is_err());
}

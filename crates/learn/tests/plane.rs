//! The learned samplers on the planar narrow-passage family (fixtures/learn): the
//! fixtures are the generator's output, the mixture keeps completeness, runs are
//! reproducible, and learned sampling needs fewer collision checks than uniform.

use piano_cspace::{RealVectorSpace, seeded_rng};
use piano_learn::sampler::{experience_centres, local_centres};
use piano_learn::{CollectParams, Critical, ExperienceDb, MixtureSampler, Task, collect, plane};
use piano_sampling::sampler::{Sampler, UniformSampler};
use piano_sampling::{Planner, RrtConnect, Termination};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/learn");

fn family(name: &str) -> plane::PlaneFamily {
    let file = format!("{FIXTURES}/{name}");
    plane::PlaneFamily::parse(&std::fs::read_to_string(&file).unwrap(), &file).unwrap()
}

fn tasks(f: &plane::PlaneFamily, name: &str) -> Vec<Task<2>> {
    f.problems.iter().map(|p| plane::task(p, name)).collect()
}

fn trained() -> ExperienceDb {
    let mut db = ExperienceDb::new("point2d", 2, plane::PARAMS);
    let params = CollectParams {
        iterations: 50_000,
        seed: 1,
        shortcut_steps: 200,
    };
    let results = collect(
        &mut db,
        &tasks(&family("passages_train.json"), "train"),
        &params,
    );
    assert!(
        results
            .iter()
            .all(|r| matches!(r, piano_learn::Collected::Stored { .. }))
    );
    db
}

/// (solved, state checks) of RRT-Connect with this sampler.
fn run(
    task: &Task<2>,
    sampler: Box<dyn Sampler<RealVectorSpace<2>>>,
    seed: u64,
    iterations: u64,
) -> (bool, u64) {
    let problem = task.planning_problem();
    problem.si.reset_counts();
    let mut planner = RrtConnect::with_parts(
        Default::default(),
        sampler,
        piano_sampling::nn::default_nearest,
    );
    let outcome = planner.solve(
        &problem,
        &mut Termination::iterations(iterations),
        &mut seeded_rng(seed),
    );
    if outcome.status.is_exact() {
        assert!(problem.si.check_path(outcome.path.as_ref().unwrap()));
    }
    (outcome.status.is_exact(), problem.si.counts().state_checks)
}

fn mixture(centres: Vec<[f64; 2]>, bias: f64) -> Box<MixtureSampler<2>> {
    Box::new(MixtureSampler {
        centres,
        sigma: plane::PARAMS.sigma,
        bias,
        valid_only: false,
        label: "local",
    })
}

#[test]
fn fixtures_are_the_generators_output() {
    assert_eq!(family("passages_train.json"), plane::generate(1, 30));
    assert_eq!(family("passages_test.json"), plane::generate(2, 10));
}

#[test]
fn critical_configurations_lie_in_the_gap_region() {
    let db = trained();
    // Every shortcut path crosses the wall through its gap, and the critical states
    // near the wall are in the gap: their height is within the gap's span.
    for e in &db.entries {
        let gap_lo = e.workspace[0].center[1] + e.workspace[0].half[1];
        let gap_hi = e.workspace[1].center[1] - e.workspace[1].half[1];
        let in_wall: Vec<&Critical> = e
            .critical
            .iter()
            .filter(|c| (c.q[0] - 0.5).abs() < plane::WALL / 2.0)
            .collect();
        assert!(
            !in_wall.is_empty(),
            "{}: no critical state in the wall's band",
            e.source
        );
        for c in in_wall {
            assert!(
                c.q[1] > gap_lo && c.q[1] < gap_hi,
                "{}: {:?}",
                e.source,
                c.q
            );
            let mut pair = c.obstacles;
            pair.sort_unstable();
            assert_eq!(
                pair,
                [0, 1],
                "{}: the gap's two wall pieces are nearest",
                e.source
            );
        }
    }
}

#[test]
fn same_seed_same_database_and_same_plan() {
    let (a, b) = (trained(), trained());
    assert_eq!(a.to_json(), b.to_json());
    let test = tasks(&family("passages_test.json"), "test");
    let centres = local_centres::<2>(&a, &test[0].workspace);
    assert!(!centres.is_empty());
    let r1 = run(&test[0], mixture(centres.clone(), 0.5), 9, 50_000);
    let r2 = run(&test[0], mixture(centres, 0.5), 9, 50_000);
    assert_eq!(r1, r2);
}

#[test]
fn the_mixture_keeps_completeness() {
    // A database whose every configuration is in the bottom-left corner, far from
    // every solution of the test problems (which must cross the wall at its gap).
    let test = tasks(&family("passages_test.json"), "test");
    let corner = vec![[0.01, 0.01]; 50];
    for task in &test {
        // λ = 1: every sample comes from the corner; the trees cannot cross the wall
        // (σ = 0.02: the wall is 0.40 away) within this budget.
        let (solved_all_learned, _) = run(task, mixture(corner.clone(), 1.0), 3, 3_000);
        assert!(!solved_all_learned, "{}", task.name);
        // λ = 0.9: one uniform draw in ten suffices.
        let (solved, _) = run(task, mixture(corner.clone(), 0.9), 3, 200_000);
        assert!(solved, "{}", task.name);
    }
}

fn median(mut v: Vec<u64>) -> u64 {
    v.sort_unstable();
    v[v.len() / 2]
}

#[test]
fn learned_sampling_needs_fewer_collision_checks_than_uniform() {
    let db = trained();
    let test = tasks(&family("passages_test.json"), "test");
    let (mut uniform, mut local, mut experience) = (Vec::new(), Vec::new(), Vec::new());
    for task in &test {
        let lc = local_centres::<2>(&db, &task.workspace);
        let (ec, _) = experience_centres::<2>(&db, &task.start, &task.goals, &task.workspace);
        for seed in 1..=10 {
            let (ok, n) = run(task, Box::new(UniformSampler), seed, 200_000);
            assert!(ok);
            uniform.push(n);
            let (ok, n) = run(task, mixture(lc.clone(), 0.5), seed, 200_000);
            assert!(ok);
            local.push(n);
            let (ok, n) = run(task, mixture(ec.clone(), 0.5), seed, 200_000);
            assert!(ok);
            experience.push(n);
        }
    }
    let (u, l, e) = (median(uniform), median(local), median(experience));
    eprintln!("test family, median state checks: uniform {u}, local {l}, experience {e}");
    assert!(
        2 * l < u,
        "local-primitive sampling: median {l} checks, uniform {u}"
    );
}

#[test]
fn experience_retrieval_pays_on_a_repeated_scene() {
    // Lightning's case: a problem like one already solved. The retrieved path runs
    // through the same gap, so the trees follow it (other seeds than the training run).
    let db = trained();
    let train = tasks(&family("passages_train.json"), "train");
    let (mut uniform, mut experience) = (Vec::new(), Vec::new());
    for task in train.iter().take(10) {
        let (ec, i) = experience_centres::<2>(&db, &task.start, &task.goals, &task.workspace);
        assert_eq!(
            db.entries[i.unwrap()].source,
            task.name,
            "the same problem is the most similar"
        );
        for seed in 100..110 {
            let (ok, n) = run(task, Box::new(UniformSampler), seed, 200_000);
            assert!(ok);
            uniform.push(n);
            let (ok, n) = run(task, mixture(ec.clone(), 0.5), seed, 200_000);
            assert!(ok);
            experience.push(n);
        }
    }
    let (u, e) = (median(uniform), median(experience));
    eprintln!("repeated scenes, median state checks: uniform {u}, experience {e}");
    assert!(
        2 * e < u,
        "experience sampling: median {e} checks, uniform {u}"
    );
}

#[test]
fn lightning_repairs_a_stored_path_and_races_fairly() {
    use piano_learn::lightning::{Winner, race};
    let db = trained();
    let train = tasks(&family("passages_train.json"), "train");
    let test = tasks(&family("passages_test.json"), "test");
    // A problem already solved: its stored path is valid as it is, so the repair needs
    // no iteration and wins every race.
    for task in train.iter().take(5) {
        for seed in [1, 2] {
            let r = race(task, &db, 200_000, seed);
            assert_eq!(r.winner, Some(Winner::Repair), "{}", task.name);
            assert_eq!((r.replanned, r.iterations), (0, 0), "{}", task.name);
        }
    }
    // New scenes: the gap has moved, so the old path crosses the wall and is repaired.
    let mut repaired = 0;
    for task in &test {
        let problem = task.planning_problem();
        for seed in 1..=5 {
            let r = race(task, &db, 200_000, seed);
            let again = race(task, &db, 200_000, seed);
            let key = |r: &piano_learn::lightning::RaceOutcome<2>| {
                (
                    r.path.clone(),
                    r.winner,
                    r.iterations,
                    r.checks,
                    r.replanned,
                )
            };
            assert_eq!(key(&r), key(&again), "same seed, same race (but the time)");
            let path = r.path.as_ref().expect("solved within the budget");
            assert_eq!(path[0], task.start);
            assert_eq!(path.last(), task.goals.last());
            assert!(problem.si.check_path(path), "{}: a valid path", task.name);
            // The scratch side is the uniform baseline of the same seed: when it wins,
            // it won in as many iterations as uniform RRT-Connect alone needs.
            if r.winner == Some(Winner::Scratch) {
                let mut alone = RrtConnect::<RealVectorSpace<2>>::new(Default::default());
                let o = alone.solve(
                    &problem,
                    &mut Termination::iterations(200_000),
                    &mut seeded_rng(seed),
                );
                assert_eq!(o.path.as_ref(), Some(path));
            } else {
                repaired += usize::from(r.replanned > 0);
            }
        }
    }
    assert!(repaired > 0, "some races are won by a repaired path");
}

//! Learned sampling on MotionBenchMaker's bookshelves (needs ../shared/benchmarks/mbm):
//! trained on `bookshelf_small` 1–80, tested on 81–100, RRT-Connect, 10 seeds each.

use piano_arm::{ArmChecker, ArmModel, PANDA_RESOLUTION, ProblemSet};
use piano_learn::eval::{EvalParams, PlannerKind, SamplerKind, evaluate, summarize};
use piano_learn::{CollectParams, Collected, DbParams, ExperienceDb, Task, collect};
use std::path::PathBuf;
use std::sync::Arc;

const MBM: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/benchmarks/mbm"
);

fn tasks(set: &ProblemSet, model: &ArmModel, range: std::ops::RangeInclusive<u32>) -> Vec<Task<7>> {
    set.problems
        .iter()
        .filter(|p| range.contains(&p.index) && p.valid)
        .map(|p| {
            let checker = Arc::new(
                ArmChecker::<7>::new(model.clone(), set.environment(p), PANDA_RESOLUTION).unwrap(),
            );
            let goals = p
                .goals::<7>()
                .unwrap()
                .into_iter()
                .filter(|g| checker.is_valid_f64(g))
                .collect();
            let name = format!("{}#{}", set.set, p.index);
            piano_learn::arm::arm_task(name, checker, p.start::<7>().unwrap(), goals)
        })
        .collect()
}

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn experience_retrieval_cuts_the_tail_within_the_class() {
    let file = PathBuf::from(MBM).join("panda/problems/bookshelf_small.json");
    assert!(file.exists(), "{} is missing", file.display());
    let set = ProblemSet::load(&file).unwrap();
    let panda = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/arm/panda"
    ));
    let urdf = panda.join("panda_spherized.urdf");
    let model = ArmModel::from_files(&urdf, &urdf, Some(&panda.join("panda.srdf"))).unwrap();
    let mut db = ExperienceDb::new("panda", 7, DbParams::ARM);
    let results = collect(
        &mut db,
        &tasks(&set, &model, 1..=80),
        &CollectParams::default(),
    );
    assert!(
        results
            .iter()
            .all(|r| matches!(r, Collected::Stored { .. }))
    );
    let test = tasks(&set, &model, 81..=100);
    assert_eq!(test.len(), 20);
    let kinds = [SamplerKind::Uniform, SamplerKind::Experience];
    let params = EvalParams {
        planner: PlannerKind::RrtConnect,
        bias: 0.5,
        seeds: (1..=10).collect(),
        iterations: 100_000,
    };
    let runs = evaluate(&test, &db, &kinds, &params);
    let s = summarize(&runs, &kinds);
    let (u, e) = (&s[0], &s[1]);
    eprintln!("uniform {u:?}\nexperience {e:?}");
    assert_eq!((u.solved, e.solved), (200, 200));
    assert!(
        e.median_checks <= u.median_checks,
        "median: experience {} vs uniform {}",
        e.median_checks,
        u.median_checks
    );
    assert!(
        2 * e.p95_checks < u.p95_checks,
        "p95: experience {} vs uniform {}",
        e.p95_checks,
        u.p95_checks
    );
}

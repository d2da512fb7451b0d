//! Simplifying arm paths through the rake (piano-sampling's pipelines with
//! [`ArmChecker`] as the motion checker): the result keeps the endpoints, is never
//! longer, repeats itself from the same seed, and passes the scalar f64 re-check at the
//! planning resolution.

mod common;

use common::{fixture, fixture_panda, mbm_dir, mbm_panda};
use piano_arm::{ArmChecker, ArmModel, ArmRrtConnect, DEFAULT_RANGE, PANDA_RESOLUTION, ProblemSet};
use piano_cspace::seeded_rng;
use piano_sampling::Termination;
use piano_sampling::simplify::{Pipeline, simplify_with};
use std::sync::Arc;

/// A simplification routine applied to a Panda path in place.
type Simplifier<'a> = dyn Fn(&mut Vec<[f64; 7]>) + 'a;

fn length(path: &[[f64; 7]]) -> f64 {
    path.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

/// Plans every valid problem of `set` (seeds `seeds`), simplifies with VAMP's pipeline
/// and OMPL's sequence, and checks the results; returns (paths simplified, paths that
/// got shorter or were straight, simplified paths failing the f64 re-check at 4× the resolution).
fn check_set(
    model: &Arc<ArmModel>,
    set: &ProblemSet,
    problems: usize,
    seeds: std::ops::Range<u64>,
) -> (usize, usize, usize) {
    let (mut n, mut shorter, mut bad128) = (0, 0, 0);
    for p in set.problems.iter().filter(|p| p.valid).take(problems) {
        let checker =
            ArmChecker::<7>::new(model.clone(), set.environment(p), PANDA_RESOLUTION).unwrap();
        let start = p.start::<7>().unwrap();
        let goals = p.goals::<7>().unwrap();
        for seed in seeds.clone() {
            let planned = ArmRrtConnect::new(Default::default())
                .solve(
                    &checker,
                    &start,
                    &goals,
                    &mut Termination::iterations(100_000),
                    &mut seeded_rng(seed),
                )
                .path
                .expect("solved");
            let simplified: [(&str, &Simplifier); 2] = [
                ("vamp", &|path| {
                    Pipeline::vamp().run(
                        &checker,
                        path,
                        &mut Termination::time(10.0),
                        &mut seeded_rng(seed),
                    );
                }),
                ("ompl", &|path| {
                    simplify_with(
                        &checker,
                        path,
                        &mut Termination::time(10.0),
                        &mut seeded_rng(seed),
                    )
                }),
            ];
            for (name, run) in simplified {
                let what = format!("{} #{} seed {seed} {name}", set.set, p.index);
                let mut path = planned.clone();
                run(&mut path);
                let mut again = planned.clone();
                run(&mut again);
                assert_eq!(path, again, "{what}: same seed, same path");
                assert_eq!(path[0], planned[0], "{what}");
                assert_eq!(path.last(), planned.last(), "{what}");
                assert!(
                    length(&path) <= length(&planned) + 1e-9,
                    "{what}: {} > {}",
                    length(&path),
                    length(&planned)
                );
                assert!(
                    path.windows(2)
                        .all(|w| checker.check_motion_rake(&w[0], &w[1])),
                    "{what}: a motion the rake refuses"
                );
                assert!(
                    checker.check_path_f64(&path, PANDA_RESOLUTION),
                    "{what}: f64 re-check at the planning resolution"
                );
                n += 1;
                // A planner path that is the straight motion cannot get shorter.
                shorter +=
                    usize::from(planned.len() == 2 || length(&path) < length(&planned) - 1e-9);
                bad128 += usize::from(!checker.check_path_f64(&path, 4.0 * PANDA_RESOLUTION));
            }
        }
    }
    (n, shorter, bad128)
}

#[test]
fn simplified_fixture_paths_are_valid_shorter_and_reproducible() {
    let model = Arc::new(fixture_panda());
    let mut total = (0, 0);
    for file in ["box.json", "bookshelf_small.json", "table_pick.json"] {
        let set = ProblemSet::load(&fixture(&format!("panda/{file}"))).unwrap();
        let (n, shorter, _) = check_set(&model, &set, usize::MAX, 1..6);
        total = (total.0 + n, total.1 + shorter);
    }
    // 3 valid problems × 5 seeds × 2 simplifiers: nearly every path that is not already
    // the straight motion gets shorter (27 of 30 at the time of writing).
    assert_eq!(total.0, 30);
    assert!(total.1 >= 25, "{} of 30 shorter or straight", total.1);
}

#[test]
fn the_default_range_is_vamps_panda_range() {
    assert_eq!(DEFAULT_RANGE, 1.0);
    assert_eq!(
        piano_arm::ArmRrtConnectParams::default().range,
        DEFAULT_RANGE
    );
}

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn simplified_mbm_paths_recheck_valid_in_f64() {
    let model = Arc::new(mbm_panda());
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(mbm_dir().join("panda/index.json")).unwrap())
            .unwrap();
    let (mut n, mut bad128) = (0, 0);
    for (_, entry) in index["sets"].as_object().unwrap() {
        let file = mbm_dir()
            .join("panda")
            .join(entry["file"].as_str().unwrap());
        let set = ProblemSet::load(&file).unwrap();
        let (k, _, b) = check_set(&model, &set, 15, 1..2);
        n += k;
        bad128 += b;
    }
    assert_eq!(n, 7 * 15 * 2);
    // At 4x the resolution the f64 check sees configurations no planning check saw; a
    // few planner paths fail there too (docs/benchmarks.md), so only a bound is asked.
    assert!(
        bad128 * 10 <= n,
        "{bad128} of {n} fail at 4x the resolution"
    );
}

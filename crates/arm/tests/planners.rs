//! Every piano planner plans for the Panda through the same SpaceInformation, and every
//! returned path passes the scalar f64 re-check at the planner's resolution.

mod common;

use common::fixture_panda;
use piano_arm::{ArmChecker, Environment, Obstacle};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{RealVectorSpace, seeded_rng};
use piano_optimal::{BitStar, FmtStar, FmtStarParams, InformedRrtStar, RrtStar};
use piano_sampling::{BiEst, Est, LazyPrm, Planner, Prm, Rrt, RrtConnect, Termination};
use std::sync::Arc;

const START: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
const GOAL: [f64; 7] = [2.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// The Panda turning its base by 2 rad, with a box where the hand would pass halfway:
/// the straight motion is blocked, so the planner must lift or lower the arm around it.
fn problem() -> (Arc<ArmChecker<7>>, PlanningProblem<RealVectorSpace<7>>) {
    let m = Arc::new(fixture_panda());
    let mid: [f64; 7] = std::array::from_fn(|i| 0.5 * (START[i] + GOAL[i]));
    // Sphere 45 is on the hand.
    let hand = m.world_spheres(&mid)[45].0;
    let wall = Obstacle::Cuboid {
        center: hand,
        rotation: glam::DMat3::from_rotation_z(1.0),
        half_extents: glam::DVec3::new(0.05, 0.05, 0.08),
    };
    let c = Arc::new(ArmChecker::<7>::new(m, Environment::new(vec![wall]), 32.0).unwrap());
    assert!(c.is_valid_f64(&START) && c.is_valid_f64(&GOAL));
    assert!(
        !c.check_motion_f64(&START, &GOAL, 32.0),
        "the straight motion is blocked"
    );
    let si = Arc::new(c.clone().space_information());
    (c, PlanningProblem::new(si, START, GOAL))
}

fn planners() -> Vec<(Box<dyn Planner<RealVectorSpace<7>>>, u64)> {
    vec![
        (Box::new(RrtConnect::new(Default::default())), 20_000),
        (Box::new(Rrt::new(Default::default())), 20_000),
        (Box::new(Prm::new(Default::default())), 3_000),
        (Box::new(LazyPrm::new(Default::default())), 3_000),
        (Box::new(Est::new(Default::default())), 20_000),
        (Box::new(BiEst::new(Default::default())), 20_000),
        (Box::new(RrtStar::new(Default::default())), 1_500),
        (Box::new(InformedRrtStar::new(Default::default())), 1_500),
        (Box::new(BitStar::new(Default::default())), 600),
        (
            Box::new(FmtStar::new(FmtStarParams {
                num_samples: 400,
                ..Default::default()
            })),
            3_000,
        ),
    ]
}

#[test]
fn every_planner_solves_an_arm_problem_with_paths_valid_in_f64() {
    let (checker, problem) = problem();
    for (mut planner, budget) in planners() {
        let name = planner.name();
        let out = planner.solve(
            &problem,
            &mut Termination::iterations(budget),
            &mut seeded_rng(3),
        );
        assert!(out.status.is_exact(), "{name}: {:?}", out.status);
        let path = out.path.unwrap();
        assert_eq!(path.first(), Some(&START), "{name}");
        assert_eq!(path.last(), Some(&GOAL), "{name}");
        assert!(
            problem.si.check_path(&path),
            "{name}: SpaceInformation re-check"
        );
        assert!(
            checker.check_path_f64(&path, 32.0),
            "{name}: f64 re-check at 32"
        );
    }
    assert!(
        checker.rake_counts().blocks > 0,
        "motions went through the rake"
    );
}

#[test]
fn seeded_runs_are_reproducible() {
    let (_, problem) = problem();
    for (mut planner, budget) in planners().into_iter().take(2) {
        let mut run = |seed| {
            planner.clear();
            planner
                .solve(
                    &problem,
                    &mut Termination::iterations(budget),
                    &mut seeded_rng(seed),
                )
                .path
                .unwrap()
        };
        let (a, b, c) = (run(9), run(9), run(10));
        assert_eq!(a, b, "same seed, same path");
        assert_ne!(a, c, "another seed, another path");
    }
}

#[test]
fn specialised_rrt_connect_solves_reproducibly_with_paths_valid_in_f64() {
    let (checker, _) = problem();
    let run = |seed| {
        piano_arm::ArmRrtConnect::new(Default::default())
            .solve(
                &checker,
                &START,
                &[GOAL],
                &mut Termination::iterations(20_000),
                &mut seeded_rng(seed),
            )
            .path
            .expect("solved")
    };
    let (a, b, c) = (run(4), run(4), run(5));
    assert_eq!(a, b);
    assert_ne!(a, c);
    for path in [&a, &c] {
        assert_eq!((path.first(), path.last()), (Some(&START), Some(&GOAL)));
        assert!(checker.check_path_f64(path, 32.0));
    }
}

//! piano_arm::ik against forward kinematics: poses of random Panda configurations are
//! reached again (round trips), answers stay within the limits, repeat from a seed, avoid
//! obstacles when asked, and a two-link arm's answers are the ones its geometry allows.

mod common;

use common::{fixture, fixture_panda, json};
use glam::{DMat3, DVec3};
use piano_arm::{ArmChecker, Environment, Ik, IkError, IkParams, IkTarget, Obstacle};
use piano_cspace::seeded_rng;
use rand::RngExt;
use std::sync::Arc;

const HAND: &str = "panda_grasptarget";

fn random_q(model: &piano_arm::ArmModel, rng: &mut impl rand::Rng) -> Vec<f64> {
    model
        .lower()
        .iter()
        .zip(model.upper())
        .map(|(lo, hi)| rng.random_range(*lo..=*hi))
        .collect()
}

fn angle_between(a: DMat3, b: DMat3) -> f64 {
    let c = ((a * b.transpose()).to_cols_array()[0]
        + (a * b.transpose()).to_cols_array()[4]
        + (a * b.transpose()).to_cols_array()[8]
        - 1.0)
        / 2.0;
    c.clamp(-1.0, 1.0).acos()
}

#[test]
fn panda_poses_of_random_configurations_are_reached_again() {
    let model = Arc::new(fixture_panda());
    let ik = Ik::new(model.clone(), HAND).unwrap();
    let params = IkParams::default();
    let mut rng = seeded_rng(11);
    for case in 0..20 {
        let q0 = random_q(&model, &mut rng);
        let pose = ik.pose(&q0);
        let target = IkTarget::from_transform(&pose);
        let s = ik
            .solve(&target, &params, None, &mut seeded_rng(100 + case))
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert!(model.within_limits(&s.q), "case {case}: {:?}", s.q);
        // Checked by forward kinematics, not by the solver's own report.
        let got = ik.pose(&s.q);
        assert!(
            (got.translation - pose.translation).length() <= params.position_tolerance,
            "case {case}"
        );
        assert!(
            angle_between(got.rotation, pose.rotation) <= params.orientation_tolerance * 1.01,
            "case {case}"
        );
    }
}

#[test]
fn a_seed_near_the_answer_is_kept_near() {
    // From the fixture configuration nudged a little, the first descent lands back on
    // (nearly) that configuration rather than on another branch.
    let model = Arc::new(fixture_panda());
    let ik = Ik::new(model.clone(), HAND).unwrap();
    let fk = json(&fixture("panda/fk.json"));
    let q0 = common::floats(&fk["fixtures"][0]["q"]);
    let target = IkTarget::from_transform(&ik.pose(&q0));
    let seed: Vec<f64> = q0.iter().map(|v| v + 0.05).collect();
    let s = ik
        .solve(
            &target,
            &IkParams::default(),
            Some(&seed),
            &mut seeded_rng(1),
        )
        .unwrap();
    assert_eq!(s.attempt, 0);
    let farthest =
        s.q.iter()
            .zip(&q0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    assert!(farthest < 0.1, "{:?} vs {q0:?}", s.q);
}

#[test]
fn same_seed_same_answer() {
    let model = Arc::new(fixture_panda());
    let ik = Ik::new(model.clone(), HAND).unwrap();
    let target = IkTarget::pose(
        DVec3::new(0.5, 0.1, 0.3),
        // Gripper pointing down: the hand's z axis along -z of the world.
        DMat3::from_cols(DVec3::X, -DVec3::Y, -DVec3::Z),
    );
    let a = ik
        .solve(&target, &IkParams::default(), None, &mut seeded_rng(5))
        .unwrap();
    let b = ik
        .solve(&target, &IkParams::default(), None, &mut seeded_rng(5))
        .unwrap();
    assert_eq!(a, b);
    assert!((ik.pose(&a.q).translation - target.position).length() <= 1e-4);
}

#[test]
fn collision_free_answers_avoid_the_obstacle() {
    // A top-down grasp pose just above a table top; a wall next to the target rules out
    // the answers whose elbow swings through it.
    let model = Arc::new(fixture_panda());
    let ik = Ik::new(model.clone(), HAND).unwrap();
    let table = Obstacle::Cuboid {
        center: DVec3::new(0.5, 0.0, 0.1),
        half_extents: DVec3::new(0.3, 0.5, 0.1),
        rotation: DMat3::IDENTITY,
    };
    let wall = Obstacle::Cuboid {
        center: DVec3::new(0.5, 0.35, 0.6),
        half_extents: DVec3::new(0.3, 0.02, 0.4),
        rotation: DMat3::IDENTITY,
    };
    let checker =
        ArmChecker::<7>::new(model.clone(), Environment::new(vec![table, wall]), 32.0).unwrap();
    let target = IkTarget::pose(
        DVec3::new(0.5, 0.0, 0.32),
        DMat3::from_cols(DVec3::X, -DVec3::Y, -DVec3::Z),
    );
    let params = IkParams::default();
    let mut found_colliding = 0;
    for seed in 0..8 {
        let s = ik
            .solve_collision_free(&checker, &target, &params, None, &mut seeded_rng(seed))
            .unwrap();
        let q: [f64; 7] = std::array::from_fn(|i| s.q[i]);
        assert!(checker.is_valid_f64(&q), "seed {seed}");
        assert!((ik.pose(&s.q).translation - target.position).length() <= 1e-4);
        // Without the requirement, some seeds' answers do collide: the check matters.
        let plain = ik
            .solve(&target, &params, None, &mut seeded_rng(seed))
            .unwrap();
        let q: [f64; 7] = std::array::from_fn(|i| plain.q[i]);
        if !checker.is_valid_f64(&q) {
            found_colliding += 1;
        }
    }
    assert!(found_colliding > 0);
}

#[test]
fn out_of_reach_and_bad_input_are_typed_errors() {
    let model = Arc::new(fixture_panda());
    let ik = Ik::new(model.clone(), HAND).unwrap();
    let params = IkParams {
        restarts: 3,
        ..IkParams::default()
    };
    // The Panda reaches about 0.855 m from its shoulder; 3 m is far out of reach.
    let far = IkTarget::position(DVec3::new(3.0, 0.0, 0.3));
    match ik.solve(&far, &params, None, &mut seeded_rng(1)) {
        Err(IkError::Unreachable {
            attempts,
            best_position_error,
            ..
        }) => {
            assert_eq!(attempts, 4);
            assert!(best_position_error > 1.5, "{best_position_error}");
        }
        other => panic!("{other:?}"),
    }
    let nan = IkTarget::position(DVec3::new(f64::NAN, 0.0, 0.0));
    let e = ik
        .solve(&nan, &params, None, &mut seeded_rng(1))
        .unwrap_err();
    assert!(e.to_string().contains("target.position"), "{e}");
    let skew = IkTarget::pose(DVec3::ZERO, DMat3::from_diagonal(DVec3::new(2.0, 1.0, 1.0)));
    let e = ik
        .solve(&skew, &params, None, &mut seeded_rng(1))
        .unwrap_err();
    assert!(e.to_string().contains("target.orientation"), "{e}");
    let e = ik
        .solve(&far, &params, Some(&[0.0; 3]), &mut seeded_rng(1))
        .unwrap_err();
    assert!(
        matches!(
            e,
            IkError::SeedLength {
                expected: 7,
                found: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = Ik::new(model.clone(), "panda_nose").unwrap_err();
    assert_eq!(e.to_string(), "robot \"panda\" has no link \"panda_nose\"");
    let e = Ik::new(model, "panda_link0").unwrap_err();
    assert!(matches!(e, IkError::FixedLink { .. }), "{e}");
}

#[test]
fn two_link_answers_match_the_law_of_cosines() {
    // Links of 1 and 0.5: for a target at distance d the elbow angle is ±acos((d² − 1.25)/1).
    let urdf = r#"<robot name="two">
      <link name="base"/><link name="upper"/><link name="fore"/><link name="tip"/>
      <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
        <axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1"/></joint>
      <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
        <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1"/></joint>
      <joint name="end" type="fixed"><parent link="fore"/><child link="tip"/>
        <origin xyz="0.5 0 0"/></joint>
    </robot>"#;
    let model =
        piano_arm::ArmModel::from_texts((urdf, "two.urdf"), (urdf, "two.urdf"), None).unwrap();
    let ik = Ik::new(model, "tip").unwrap();
    let mut rng = seeded_rng(3);
    for _ in 0..20 {
        let d: f64 = rng.random_range(0.6..1.45);
        let phi: f64 = rng.random_range(-3.0..3.0);
        let target = IkTarget::position(DVec3::new(d * phi.cos(), d * phi.sin(), 0.0));
        let s = ik
            .solve(&target, &IkParams::default(), None, &mut rng)
            .unwrap();
        let elbow = ((d * d - 1.25) / 1.0).clamp(-1.0, 1.0).acos();
        assert!((s.q[1].abs() - elbow).abs() < 1e-3, "{d}: {:?}", s.q);
    }
}

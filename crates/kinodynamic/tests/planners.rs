//! Every planner on every system: over fixed seeds, returned trajectories replay valid
//! (controls re-integrated from the start, every step end re-checked) and exact ones end
//! within the goal tolerance; the same seed gives the same trajectory.
#![cfg(feature = "collision")]

use piano_collision::scene::Scene;
use piano_cspace::seeded_rng;
use piano_kinodynamic::spec::{AnyProblem, problem_from_scene};
use piano_kinodynamic::{
    ControlSystem, Extension, KinoPlanner, KinoProblem, KinoRrt, KinoRrtParams, Kpiece,
    KpieceParams, Sst, SstParams, replay,
};
use piano_sampling::{PlannerStatus, Termination};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/kinodynamic")
        .join(name)
}

fn load(name: &str, system: Option<serde_json::Value>) -> AnyProblem {
    let path = fixture(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    if let Some(s) = system {
        doc["system"] = s;
    }
    let scene = Scene::parse(&doc.to_string(), name, path.parent()).unwrap();
    problem_from_scene(&scene).unwrap().unwrap()
}

fn planners<Sys: ControlSystem>() -> Vec<(Box<dyn KinoPlanner<Sys>>, u64)> {
    vec![
        (
            Box::new(KinoRrt::<Sys>::new(KinoRrtParams::default())),
            40_000,
        ),
        (
            Box::new(KinoRrt::<Sys>::new(KinoRrtParams {
                extension: Extension::BestOfM(5),
                ..Default::default()
            })),
            12_000,
        ),
        (
            Box::new(Kpiece::<Sys>::new(KpieceParams::default())),
            40_000,
        ),
        (Box::new(Sst::<Sys>::new(SstParams::default())), 30_000),
    ]
}

/// Runs every planner on `problem` for `seeds`; returns (planner, exact solutions).
fn check_all<Sys: ControlSystem>(
    problem: &KinoProblem<Sys>,
    seeds: &[u64],
) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for (mut planner, iterations) in planners::<Sys>() {
        let mut solved = 0;
        for &seed in seeds {
            let outcome = planner.solve(
                problem,
                &mut Termination::iterations(iterations),
                &mut seeded_rng(seed),
            );
            let name = planner.name();
            match outcome.status {
                PlannerStatus::ExactSolution | PlannerStatus::ApproximateSolution => {
                    let t = outcome
                        .trajectory
                        .as_ref()
                        .expect("a solution has a trajectory");
                    let r = replay(problem, &problem.si, t);
                    assert!(r.is_valid(), "{name}, seed {seed}: replay found {r:?}");
                    assert!(
                        (r.goal_distance - outcome.goal_distance).abs() < 1e-9,
                        "{name}, seed {seed}"
                    );
                    if outcome.status.is_exact() {
                        assert!(
                            r.reached,
                            "{name}, seed {seed}: exact but ends {} from the goal",
                            r.goal_distance
                        );
                        solved += 1;
                    }
                }
                other => panic!("{name}, seed {seed}: {other:?}"),
            }
            // Same seed, same trajectory.
            let again = planner.solve(
                problem,
                &mut Termination::iterations(iterations),
                &mut seeded_rng(seed),
            );
            assert_eq!(
                again.trajectory, outcome.trajectory,
                "{name}, seed {seed}: not reproducible"
            );
            assert!(!planner.tree().states.is_empty());
        }
        eprintln!("{}: {solved}/{}", planner.name(), seeds.len());
        out.push((planner.name().to_string(), solved));
    }
    out
}

fn assert_mostly_solved(results: &[(String, usize)], seeds: usize, what: &str) {
    for (name, solved) in results {
        assert!(
            2 * solved >= seeds,
            "{what}: {name} solved {solved} of {seeds}"
        );
    }
}

#[test]
fn kinematic_car_in_the_parking_lot() {
    let AnyProblem::KinematicCar(p) = load("parking_lot.scene.json", None) else {
        panic!()
    };
    let r = check_all(&p, &[1, 2, 3]);
    assert_mostly_solved(&r, 3, "parking lot");
}

#[test]
fn kinematic_car_in_the_maze() {
    let AnyProblem::KinematicCar(p) = load("car_maze.scene.json", None) else {
        panic!()
    };
    let r = check_all(&p, &[1, 2, 3]);
    assert_mostly_solved(&r, 3, "car maze");
}

#[test]
fn double_integrator_through_the_corridor() {
    let AnyProblem::DoubleIntegrator(p) = load("double_integrator_corridor.scene.json", None)
    else {
        panic!()
    };
    let r = check_all(&p, &[1, 2, 3]);
    assert_mostly_solved(&r, 3, "corridor");
}

#[test]
fn unicycle_and_second_order_car_in_the_maze() {
    let unicycle = serde_json::json!({"type": "unicycle", "controls": {"min": [-1, -1], "max": [1, 1]},
        "propagation": {"step": 0.25, "duration": [1, 10]}});
    let AnyProblem::Unicycle(p) = load("car_maze.scene.json", Some(unicycle)) else {
        panic!()
    };
    let r = check_all(&p, &[1, 2, 3]);
    assert_mostly_solved(&r, 3, "unicycle maze");
    let second_order = serde_json::json!({"type": "dynamic_car", "wheelbase": 0.8, "max_speed": 1.0,
        "max_steer": 0.6, "controls": {"min": [-0.5, -0.5], "max": [0.5, 0.5]},
        "propagation": {"step": 0.25, "duration": [1, 10]}});
    let AnyProblem::DynamicCar(p) = load("car_maze.scene.json", Some(second_order)) else {
        panic!()
    };
    // Checked for valid replays and reproducibility; the slower car gets no success quota.
    let _ = check_all(&p, &[1, 2]);
}

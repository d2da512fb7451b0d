//! `piano plan` on kinodynamic scenes end to end: the JSON's controls, integrated again
//! here from the start with piano-kinodynamic's models, stay valid and end within the goal
//! tolerance; bad `system` fields are input errors naming the field.

use piano_collision::scene::Scene;
use piano_kinodynamic::spec::{AnyProblem, problem_from_scene};
use piano_kinodynamic::{ControlSystem, KinoProblem, Segment, Trajectory, replay};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn piano(args: &[&str]) -> (i32, Value, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run piano");
    let code = out.status.code().unwrap_or(-1);
    let json = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
    (code, json, String::from_utf8_lossy(&out.stderr).to_string())
}

/// Re-integrates the JSON's controls from the problem's start.
fn check<Sys: ControlSystem<Control = [f64; 2]>>(p: &KinoProblem<Sys>, v: &Value) {
    let segments: Vec<Segment<[f64; 2]>> = v["controls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let u = c["control"].as_array().unwrap();
            let steps = c["steps"].as_u64().unwrap() as u32;
            let d = c["duration"].as_f64().unwrap();
            assert!((d - steps as f64 * p.propagation.step).abs() < 1e-9);
            Segment {
                control: [u[0].as_f64().unwrap(), u[1].as_f64().unwrap()],
                steps,
            }
        })
        .collect();
    let t = Trajectory {
        start: p.start.clone(),
        segments,
        states: vec![],
    };
    let r = replay(p, &p.si, &t);
    assert!(r.is_valid() && r.reached, "{r:?}");
    assert!((r.goal_distance - v["goal_distance"].as_f64().unwrap()).abs() < 1e-9);
}

#[test]
fn every_planner_on_every_fixture_replays() {
    for scene in ["parking_lot", "car_maze", "double_integrator_corridor"] {
        let file = format!("fixtures/kinodynamic/{scene}.scene.json");
        let problem = problem_from_scene(&Scene::load(&root().join(&file)).unwrap())
            .unwrap()
            .unwrap();
        for planner in ["kino-rrt", "kino-rrt-best", "kpiece", "sst"] {
            let (code, v, err) = piano(&[
                "plan",
                &file,
                "--planner",
                planner,
                "--iterations",
                "20000",
                "--seed",
                "2",
                "--json",
            ]);
            assert_eq!(code, 0, "{scene} {planner}: {err}");
            assert_eq!(v["solved"], true);
            assert_eq!(v["replay"]["valid"], true);
            match &problem {
                AnyProblem::KinematicCar(p) => check(p, &v),
                AnyProblem::DoubleIntegrator(p) => check(p, &v),
                _ => unreachable!(),
            }
        }
    }
}

#[test]
fn bad_input_names_the_field() {
    let dir = std::env::temp_dir().join("piano-kino-cli-test");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("fixtures/kinodynamic/parking_lot.scene.json"))
        .unwrap();
    let mut doc: Value = serde_json::from_str(&text).unwrap();
    doc["system"]["controls"]["max"] = serde_json::json!([1.0, "fast"]);
    let bad = dir.join("bad.scene.json");
    std::fs::write(&bad, doc.to_string()).unwrap();
    let (code, _, err) = piano(&["plan", bad.to_str().unwrap(), "--planner", "sst"]);
    assert_eq!(code, 2);
    assert!(err.contains("system.controls.max"), "{err}");
    // A geometric planner on a kinodynamic scene, a kinodynamic planner on a geometric one.
    let (code, _, err) = piano(&[
        "plan",
        "fixtures/kinodynamic/car_maze.scene.json",
        "--planner",
        "rrt-connect",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("kino-rrt"), "{err}");
    let (code, _, err) = piano(&[
        "plan",
        "fixtures/scenes/piano_movers.scene.json",
        "--planner",
        "sst",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("system"), "{err}");
    // No goal tolerance.
    doc["system"]["controls"]["max"] = serde_json::json!([1.0, 0.6]);
    doc.as_object_mut().unwrap().remove("goal_tolerance");
    std::fs::write(&bad, doc.to_string()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(["check", bad.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).contains("goal_tolerance"));
}

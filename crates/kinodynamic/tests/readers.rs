//! The kinodynamic scene reader (`Scene::parse` then
//! `piano_kinodynamic::spec::problem_from_scene`) never panics and never accepts a
//! setting whose planning would need unbounded memory, on the fixtures mutated at random;
//! and the 96 GB duration of issue 11 is refused at load time, naming the field.
#![cfg(feature = "collision")]

use piano_collision::scene::Scene;
use piano_kinodynamic::Propagation;
use piano_kinodynamic::spec::{AnyProblem, problem_from_scene};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const FIXTURES: &[&str] = &[
    "fixtures/kinodynamic/parking_lot.scene.json",
    "fixtures/kinodynamic/car_maze.scene.json",
    "fixtures/kinodynamic/double_integrator_corridor.scene.json",
];

fn fixture(i: usize) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(root().join(FIXTURES[i])).unwrap()).unwrap()
}

/// Loads a scene text as `piano plan` and `piano check` do; the error text if it fails.
fn load(text: &str) -> Result<AnyProblem, String> {
    let scene = Scene::parse(text, "k.scene.json", None).map_err(|e| e.to_string())?;
    problem_from_scene(&scene)
        .map_err(|e| e.to_string())?
        .ok_or_else(|| "no system".to_string())
}

/// Values that provoke the reader.
fn wild() -> impl Strategy<Value = serde_json::Value> {
    use serde_json::json;
    prop_oneof![
        Just(json!(0)),
        Just(json!(-1)),
        Just(json!(1e300)),
        Just(json!(-1e-300)),
        Just(json!(4_000_000_000u64)),
        Just(json!(u64::MAX)),
        Just(json!("rk4")),
        Just(json!("euler")),
        Just(json!("x".repeat(1000))),
        Just(json!(null)),
        Just(json!([])),
        Just(json!([1, 4_000_000_000u64])),
        Just(json!([0, 0])),
        Just(json!([1e300, -1e300])),
        Just(json!({})),
        (-1e3f64..1e3).prop_map(|x| json!(x)),
        (0u32..2_000_000).prop_map(|n| json!([1, n])),
    ]
}

/// Every place in the `system` object a value can be replaced at (paths of keys).
fn paths(v: &serde_json::Value, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    if let Some(o) = v.as_object() {
        for (k, child) in o {
            prefix.push(k.clone());
            out.push(prefix.clone());
            paths(child, prefix, out);
            prefix.pop();
        }
    }
}

fn set(v: &mut serde_json::Value, path: &[String], value: serde_json::Value) {
    match path {
        [] => *v = value,
        [k, rest @ ..] => {
            if let Some(child) = v.get_mut(k) {
                set(child, rest, value);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn system_reader_survives_wild_values(
        which in 0..FIXTURES.len(),
        picks in prop::collection::vec((any::<prop::sample::Index>(), wild()), 1..4),
    ) {
        let mut doc = fixture(which);
        let mut all = Vec::new();
        paths(&doc["system"], &mut vec!["system".to_string()], &mut all);
        for (i, value) in picks {
            let path = i.get(&all).clone();
            set(&mut doc, &path, value);
        }
        match load(&doc.to_string()) {
            Ok(p) => {
                // Whatever loads is bounded: durations and substeps within the limits.
                let prop = p.propagation();
                prop_assert!(prop.validate().is_ok());
                prop_assert!(prop.max_steps <= Propagation::MAX_STEPS);
            }
            Err(e) => {
                // Errors name the file, stay short and never print `?` for a place.
                prop_assert!(e.starts_with("k.scene.json: "), "{}", e);
                prop_assert!(e.len() < 500, "{} bytes: {}", e.len(), e);
                prop_assert!(!e.contains(": ?"), "{}", e);
            }
        }
    }

    #[test]
    fn system_reader_survives_mutated_text(
        which in 0..FIXTURES.len(),
        cut in any::<prop::sample::Index>(),
        junk in "[\\[\\]{}:,\"0-9a-z .-]{0,12}",
    ) {
        let text = std::fs::read_to_string(root().join(FIXTURES[which])).unwrap();
        let at = cut.index(text.len() + 1);
        let at = (0..=at).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        let mutated = format!("{}{junk}{}", &text[..at], &text[at..]);
        let _ = load(&mutated);
    }
}

#[test]
fn every_fixture_loads() {
    for i in 0..FIXTURES.len() {
        load(&fixture(i).to_string()).unwrap();
    }
}

/// Issue 11: `"duration": [1, 4000000000]` loaded (and `piano check` passed it), then the
/// planners reserved one state per step — 96 GB — and aborted.
#[test]
fn a_duration_of_four_billion_steps_is_refused_naming_the_field() {
    let mut doc = fixture(0);
    doc["system"]["propagation"]["duration"] = serde_json::json!([1, 4_000_000_000u64]);
    let e = load(&doc.to_string()).err().expect("refused");
    assert_eq!(
        e,
        "k.scene.json: system.propagation.duration: control durations must satisfy 1 ≤ min ≤ max ≤ 1000000 steps, got [1, 4000000000]"
    );
    doc["system"]["propagation"]["duration"] = serde_json::json!([0, 10]);
    assert!(
        load(&doc.to_string())
            .err()
            .unwrap()
            .contains("system.propagation.duration")
    );
    // The other limit: a step of 10^4 in substeps of 2·10^-3 is 5·10^6 substeps per
    // step, 5·10^9 for a control of 1000 steps.
    doc["system"]["propagation"]["duration"] = serde_json::json!([1, 1000]);
    doc["system"]["propagation"]["step"] = serde_json::json!(1e4);
    doc["system"]["propagation"]["integration_step"] = serde_json::json!(2e-3);
    let e = load(&doc.to_string()).err().unwrap();
    assert!(
        e.contains("system.propagation.duration") && e.contains("10^9"),
        "{e}"
    );
    doc["system"]["propagation"]["step"] = serde_json::json!(-1);
    let e = load(&doc.to_string()).err().unwrap();
    assert_eq!(
        e,
        "k.scene.json: system.propagation.step: must be a positive number, got -1"
    );
}

// ---------- OMPL.app control cfgs, without IO ----------

use piano_collision::TriangleMesh;
use piano_collision::omplapp::{CfgFile, OmplAppProblem};
use piano_kinodynamic::spec::problem_from_parsed_cfg;

/// A control problem in OMPL.app's format (the cart among the fixture pillars).
const CONTROL_CFG: &str = "[problem]
name = car
robot = cart.dae
world = pillars.dae
control = kinematic_car
start.x = -4
start.y = -4
goal.x = 4
goal.y = 4
volume.min.x = -5
volume.max.x = 5
volume.min.y = -5
volume.max.y = 5
threshold = 0.5
propagation_step_size = 0.1
min_control_duration = 1
max_control_duration = 20
";

fn load_cfg(text: &str) -> Result<AnyProblem, String> {
    let mesh = |m: &str| TriangleMesh::load_obj(&root().join("fixtures/meshes").join(m)).unwrap();
    let cfg = CfgFile::parse(text, "c.cfg").map_err(|e| e.to_string())?;
    let problem = OmplAppProblem::from_cfg(
        &cfg,
        "c.cfg",
        mesh("cart.obj"),
        mesh("pillars.obj"),
        piano_geom::Vec3::ZERO,
    )
    .map_err(|e| e.to_string())?;
    problem_from_parsed_cfg(&problem, &cfg, None).map_err(|e| e.to_string())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn control_cfg_reader_survives_wild_values(
        key in prop::sample::select(vec![
            "propagation_step_size", "min_control_duration", "max_control_duration",
            "threshold", "control", "volume.min.x", "start.x",
        ]),
        value in prop::sample::select(vec![
            "0", "-1", "1e300", "1e-300", "4000000000", "2.5", "nan", "inf", "", "dynamic_car",
            "18446744073709551616", "x",
        ]),
    ) {
        let text: String = CONTROL_CFG
            .lines()
            .map(|l| if l.starts_with(&format!("{key} =")) { format!("{key} = {value}") } else { l.to_string() })
            .collect::<Vec<_>>()
            .join("\n");
        match load_cfg(&text) {
            Ok(p) => prop_assert!(p.propagation().validate().is_ok()),
            Err(e) => {
                prop_assert!(e.starts_with("c.cfg"), "{}", e);
                prop_assert!(e.len() < 400, "{}", e);
            }
        }
    }
}

#[test]
fn control_cfg_durations_must_be_whole_numbers_in_range() {
    load_cfg(CONTROL_CFG).unwrap();
    for bad in ["4000000000", "2.5", "0", "-3"] {
        let text = CONTROL_CFG.replace(
            "max_control_duration = 20",
            &format!("max_control_duration = {bad}"),
        );
        let e = load_cfg(&text).err().unwrap();
        assert!(
            e.starts_with("c.cfg: problem.max_control_duration: expected a whole number of steps from 1 to 1000000"),
            "{e}"
        );
    }
}

//! `piano plan` on MotionBenchMaker problem files (robot arms): exit statuses, the JSON
//! contract, paths that start at the start and end at a goal and that the f64 checker of
//! piano-arm accepts when the test re-checks them itself, and reproducibility by seed.

use piano_arm::{ArmChecker, ArmModel, PANDA_RESOLUTION, ProblemSet};
use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn panda_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/arm/panda"
    ))
}

fn fixture(name: &str) -> String {
    panda_dir().join(name).display().to_string()
}

/// Runs `piano`: (exit status, stdout, stderr).
fn piano(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .output()
        .expect("the piano binary runs");
    (
        out.status.code().expect("piano exits with a status"),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn plan_json(args: &[&str]) -> Value {
    let (code, out, err) = piano(args);
    assert_eq!(code, 0, "piano {args:?} failed: {err}");
    serde_json::from_str(&out).expect("one JSON object")
}

fn path_of(report: &Value) -> Vec<[f64; 7]> {
    report["path"]
        .as_array()
        .expect("a path")
        .iter()
        .map(|q| {
            let v: Vec<f64> = q
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            v.try_into().expect("7 joints")
        })
        .collect()
}

/// Checks a solved report against the problem file itself: the path starts at the
/// start, ends at the goal it names, and piano-arm's f64 checker accepts it at the
/// planning resolution. Returns the path.
fn check_solution(file: &str, index: u32, report: &Value) -> Vec<[f64; 7]> {
    for field in [
        "solved",
        "status",
        "planner",
        "time_s",
        "path",
        "length",
        "collision_checks",
        "motion_checks",
        "iterations",
        "graph_states",
        "seed",
        "invalid_motions",
        "invalid_motions_4x",
    ] {
        assert!(report.get(field).is_some(), "no field {field} in {report}");
    }
    assert_eq!(report["solved"], true);
    assert_eq!(report["invalid_motions"], 0);
    assert!(report["iterations"].as_u64().unwrap() > 0);
    let set = ProblemSet::load(std::path::Path::new(file)).unwrap();
    let problem = set.problems.iter().find(|p| p.index == index).unwrap();
    let path = path_of(report);
    assert_eq!(path[0].to_vec(), problem.start);
    let goal = report["goal_index"].as_u64().expect("a goal index") as usize;
    assert_eq!(path.last().unwrap().to_vec(), problem.goals[goal]);
    let urdf = panda_dir().join("panda_spherized.urdf");
    let model = ArmModel::from_files(&urdf, &urdf, Some(&panda_dir().join("panda.srdf"))).unwrap();
    let checker = ArmChecker::<7>::new(model, set.environment(problem), PANDA_RESOLUTION).unwrap();
    assert!(checker.check_path_f64(&path, PANDA_RESOLUTION));
    let length: f64 = path
        .windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .sum();
    assert!((length - report["length"].as_f64().unwrap()).abs() < 1e-9);
    path
}

#[test]
fn generic_and_specialised_planners_solve_the_box_problem_reproducibly() {
    let file = fixture("box.json");
    for planner in ["rrt-connect", "arm-rrt-connect", "prm"] {
        let args = [
            "plan",
            &file,
            "--problem",
            "1",
            "--planner",
            planner,
            "--iterations",
            "20000",
            "--seed",
            "7",
            "--json",
        ];
        let first = plan_json(&args);
        assert_eq!(first["seed"], 7);
        let path = check_solution(&file, 1, &first);
        let again = plan_json(&args);
        assert_eq!(path_of(&again), path, "{planner}: same seed, same path");
        assert_eq!(first["iterations"], again["iterations"]);
    }
}

#[test]
fn table_pick_problem_one_is_solved() {
    let file = fixture("table_pick.json");
    let report = plan_json(&[
        "plan",
        &file,
        "--problem",
        "1",
        "--iterations",
        "20000",
        "--json",
    ]);
    check_solution(&file, 1, &report);
}

#[test]
fn svg_of_an_arm_plan() {
    let file = fixture("box.json");
    let svg = std::env::temp_dir().join(format!("piano-arm-cli-{}.svg", std::process::id()));
    let svg_arg = svg.display().to_string();
    let (code, out, err) = piano(&[
        "plan",
        &file,
        "--problem",
        "1",
        "--iterations",
        "20000",
        "--svg",
        &svg_arg,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("picture written"), "{out}");
    let text = std::fs::read_to_string(&svg).unwrap();
    std::fs::remove_file(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.contains("box #1"),
        "{text:.200}"
    );
}

#[test]
fn a_problem_set_needs_a_valid_problem_index() {
    let file = fixture("table_pick.json");
    let (code, _, err) = piano(&["plan", &file, "--json"]);
    assert_eq!(code, 2);
    assert!(err.contains("--problem") && err.contains("1, 41"), "{err}");
    let (code, _, err) = piano(&["plan", &file, "--problem", "2"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--problem 2") && err.contains("1, 41"),
        "{err}"
    );
}

#[test]
fn an_invalid_problem_is_bad_input() {
    // table_pick #41's goal is in collision (the file marks it invalid too).
    let (code, out, err) = piano(&["plan", &fixture("table_pick.json"), "--problem", "41"]);
    assert_eq!(code, 2, "{out}");
    assert!(
        err.contains("problem 41") && err.contains("goal") && err.contains("in collision"),
        "{err}"
    );
}

#[test]
fn arm_flags_are_refused_on_other_files() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenes");
    let scene = std::fs::read_dir(scene)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().ends_with(".scene.json"))
        .expect("a scene fixture");
    let scene = scene.display().to_string();
    let (code, _, err) = piano(&["plan", &scene, "--problem", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--problem"), "{err}");
    let (code, _, err) = piano(&["plan", &scene, "--planner", "arm-rrt-connect"]);
    assert_eq!(code, 2);
    assert!(err.contains("arm-rrt-connect"), "{err}");
}

/// A user's own MBM-style file: no set name VAMP knows, a sphere obstacle, a goal
/// outside the joint limits and one inside; the path must end at the valid one.
#[test]
fn a_users_own_problem_file_with_an_explicit_robot() {
    let start = "[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]";
    let text = format!(
        r#"{{"set": "mine", "robot": "panda",
  "joint_names": ["panda_joint1","panda_joint2","panda_joint3","panda_joint4","panda_joint5","panda_joint6","panda_joint7"],
  "problems": [{{"index": 5, "start": {start},
    "goals": [[3.5, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785], [1.2, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]],
    "obstacles": [{{"type": "sphere", "name": "ball", "position": [0.45, 0.25, 0.45], "radius": 0.12}}]}}]}}"#
    );
    let dir = std::env::temp_dir().join(format!("piano-arm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("mine.json");
    std::fs::write(&file, text).unwrap();
    let file = file.display().to_string();
    let urdf = fixture("panda_spherized.urdf");
    let srdf = fixture("panda.srdf");
    let report = plan_json(&[
        "plan",
        &file,
        "--problem",
        "5",
        "--robot-urdf",
        &urdf,
        "--robot-srdf",
        &srdf,
        "--iterations",
        "20000",
        "--json",
    ]);
    assert_eq!(report["goal_index"], 1);
    check_solution(&file, 5, &report);
    // Another robot's name without its URDF: say which flag names it.
    let other = std::fs::read_to_string(&file)
        .unwrap()
        .replace("\"robot\": \"panda\"", "\"robot\": \"ur5\"");
    std::fs::write(dir.join("ur5.json"), other).unwrap();
    let (code, _, err) = piano(&[
        "plan",
        &dir.join("ur5.json").display().to_string(),
        "--problem",
        "5",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--robot-urdf") && err.contains("ur5"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn cage_problem_17_from_the_shared_set() {
    let dir = std::env::var("PIANO_MBM_DIR").unwrap_or_else(|_| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/benchmarks/mbm"
        )
        .to_string()
    });
    let file = format!("{dir}/panda/problems/cage.json");
    assert!(
        std::path::Path::new(&file).is_file(),
        "{file} is missing: the MBM data set is needed"
    );
    for planner in ["rrt-connect", "arm-rrt-connect"] {
        let report = plan_json(&[
            "plan",
            &file,
            "--problem",
            "17",
            "--planner",
            planner,
            "--iterations",
            "200000",
            "--json",
        ]);
        check_solution(&file, 17, &report);
        assert!(report["invalid_motions_4x"].as_u64().is_some());
    }
}

#[test]
fn piano_check_reads_mbm_sets_urdf_and_srdf_and_names_the_line_of_a_bad_field() {
    let set = fixture("box.json");
    let urdf = fixture("panda_spherized.urdf");
    let srdf = fixture("panda.srdf");
    let (code, out, _) = piano(&["check", &set, &urdf, &srdf]);
    assert_eq!(code, 0, "{out}");
    assert!(
        out.contains("MBM problem set \"box\"") && out.contains("59 spheres"),
        "{out}"
    );
    assert!(out.contains("59 collision spheres"), "{out}");
    assert!(out.contains("SRDF: 34 disabled collision pairs"), "{out}");
    // A start outside the joint limits: FAIL naming the file, line and field.
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&set).unwrap()).unwrap();
    v["problems"][0]["start"][0] = serde_json::json!(9.5);
    let bad = serde_json::to_string_pretty(&v).unwrap();
    let dir = std::env::temp_dir().join(format!("piano-check-arm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("box.json");
    std::fs::write(&file, &bad).unwrap();
    let (code, out, _) = piano(&["check", file.to_str().unwrap()]);
    assert_ne!(code, 0, "{out}");
    assert!(
        out.contains("FAIL") && out.contains("box.json:") && out.contains("start[0]"),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_html_writes_the_offline_player_and_is_refused_on_other_files() {
    let dir = std::env::temp_dir().join(format!("piano-html-arm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let html = dir.join("box.html");
    let set = fixture("box.json");
    let (code, out, err) = piano(&[
        "plan",
        &set,
        "--problem",
        "1",
        "--seed",
        "3",
        "--html",
        html.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") || page.starts_with("<!doctype html>"));
    assert!(page.contains(piano_arm::draw::PLAYER_DATA_ID));
    // Self-contained: nothing loaded from anywhere.
    assert!(!page.contains("http://") && !page.contains("https://") && !page.contains("src="));
    // A scene file is no arm problem set: --html is refused, naming the flag.
    let scene =
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join("scenes");
    let first = std::fs::read_dir(&scene)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.to_string_lossy().ends_with(".scene.json"))
        .expect("a scene fixture");
    let (code, out, err) = piano(&["plan", first.to_str().unwrap(), "--html", "x.html"]);
    assert_ne!(code, 0, "{out}");
    assert!(err.contains("--html"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

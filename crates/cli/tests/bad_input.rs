//! Bad input to `piano` is exit status 2 with a message naming the file and the field or
//! flag and what is allowed: one named test per case of issue 11 ("No panic, no runaway
//! memory, no silent nonsense") for `plan`, `check` and `cspace`, and the safe writer.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs piano in the workspace root: (exit code, stdout, stderr).
fn piano(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run piano");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Exit 2 and every `needle` in stderr.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let (code, out, err) = piano(args);
    assert_eq!(code, 2, "{args:?}: exit {code}\n{out}{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: no {n:?} in\n{err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!err.contains("piano: piano"), "double prefix: {err}");
    err
}

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("piano-bad-input-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// An OMPL.app-style problem in `dir`: the cart among the pillars, with `volume`.
fn cfg_problem(dir: &Path, three_d: bool, volume: &str) -> PathBuf {
    for m in ["cart.obj", "pillars.obj"] {
        std::fs::copy(root().join("fixtures/meshes").join(m), dir.join(m)).unwrap();
    }
    std::fs::write(
        dir.join("problems.json"),
        r#"[{"cfg": "t.cfg", "name": "t", "robot": "cart.dae", "robot_centre": [0, 0, 0]}]"#,
    )
    .unwrap();
    let z = if three_d {
        "start.z = 0\ngoal.z = 0\n"
    } else {
        ""
    };
    let text = format!(
        "[problem]\nname = t\nrobot = cart.dae\nworld = pillars.dae\nstart.x = -4\nstart.y = -4\n\
         goal.x = 4\ngoal.y = 4.2\n{z}{volume}"
    );
    let path = dir.join("t.cfg");
    std::fs::write(&path, text).unwrap();
    path
}

const MAZE: &str = "fixtures/scenes/point_maze.scene.json";

#[test]
fn cfg_volume_min_above_max_is_bad_input_not_a_panic() {
    let d = scratch("cfg-volume");
    let se2 = cfg_problem(
        &d,
        false,
        "volume.min.x = 5\nvolume.max.x = -5\nvolume.min.y = -5\nvolume.max.y = 5\n",
    );
    let f = se2.to_str().unwrap();
    refused(
        &["plan", f, "--iterations", "100"],
        &[
            f,
            "problem.volume.min.x = 5 must be below problem.volume.max.x = -5",
        ],
    );
    let se3 = cfg_problem(
        &d,
        true,
        "volume.min.x = -5\nvolume.max.x = 5\nvolume.min.y = -5\nvolume.max.y = 5\n\
         volume.min.z = 1\nvolume.max.z = -1\n",
    );
    let f = se3.to_str().unwrap();
    refused(
        &["plan", f, "--iterations", "100"],
        &[f, "problem.volume.min.z = 1 must be below"],
    );
    // `piano check` knows cfgs and runs the same validation.
    let (code, out, _) = piano(&["check", f]);
    assert_eq!(code, 2);
    assert!(
        out.contains("FAIL") && out.contains("problem.volume.min.z"),
        "{out}"
    );
}

#[test]
fn a_good_cfg_plans_and_checks() {
    let d = scratch("cfg-good");
    let cfg = cfg_problem(
        &d,
        false,
        "volume.min.x = -5\nvolume.max.x = 5\nvolume.min.y = -5\nvolume.max.y = 5\n",
    );
    let f = cfg.to_str().unwrap();
    let (code, out, err) = piano(&["check", f]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("1 files checked, 0 failed"), "{out}");
    let (code, out, err) = piano(&["plan", f, "--iterations", "20000", "--json"]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn cfg_start_outside_the_volume_is_bad_input() {
    let d = scratch("cfg-start");
    let cfg = cfg_problem(
        &d,
        false,
        "volume.min.x = -3\nvolume.max.x = 5\nvolume.min.y = -5\nvolume.max.y = 5\n",
    );
    let f = cfg.to_str().unwrap();
    refused(
        &["plan", f, "--iterations", "100"],
        &[f, "start: [-4, -4, 0] is outside the bounds"],
    );
}

#[test]
fn a_duration_of_four_billion_steps_is_refused_by_plan_and_check() {
    let d = scratch("kino-duration");
    let text = std::fs::read_to_string(root().join("fixtures/kinodynamic/parking_lot.scene.json"))
        .unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["system"]["propagation"]["duration"] = serde_json::json!([1, 4_000_000_000u64]);
    let path = d.join("huge.scene.json");
    std::fs::write(&path, doc.to_string()).unwrap();
    let f = path.to_str().unwrap();
    refused(
        &["plan", f, "--planner", "kino-rrt", "--iterations", "10"],
        &[f, "system.propagation.duration", "≤ 1000000 steps"],
    );
    let (code, out, _) = piano(&["check", f]);
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("system.propagation.duration"), "{out}");
}

#[test]
fn planner_parameters_outside_their_range_are_refused() {
    for (planner, param, needle) in [
        (
            "rrt-connect",
            "range=-1",
            "parameter range must be a positive number",
        ),
        (
            "rrt-connect",
            "range=0",
            "parameter range must be a positive number",
        ),
        (
            "rrt",
            "goal_bias=2",
            "parameter goal_bias must be a number in [0, 1]",
        ),
        (
            "rrt-star",
            "goal_bias=2",
            "parameter goal_bias must be a number in [0, 1]",
        ),
        ("prm", "max_nearest_neighbors=0", "must be a whole number"),
    ] {
        refused(
            &[
                "plan",
                MAZE,
                "--planner",
                planner,
                "--param",
                param,
                "--iterations",
                "10",
            ],
            &[planner, needle],
        );
    }
    // Kinodynamic planners too.
    refused(
        &[
            "plan",
            "fixtures/kinodynamic/parking_lot.scene.json",
            "--planner",
            "sst",
            "--param",
            "goal_bias=2",
            "--iterations",
            "10",
        ],
        &["goal_bias must be a number in [0, 1]"],
    );
}

#[test]
fn a_sampler_for_a_planner_that_ignores_it_is_refused() {
    refused(
        &["plan", MAZE, "--sampler", "gaussian", "--iterations", "10"],
        &["--sampler", "rrt-connect", "draws its own samples"],
    );
    refused(
        &[
            "plan",
            MAZE,
            "--planner",
            "rrt-star",
            "--sampler",
            "gaussian",
            "--iterations",
            "10",
        ],
        &["--sampler", "rrt-star"],
    );
    refused(
        &[
            "plan",
            MAZE,
            "--planner",
            "prm",
            "--sampler",
            "nope",
            "--iterations",
            "10",
        ],
        &["unknown sampler \"nope\"", "gaussian"],
    );
    let (code, out, err) = piano(&[
        "plan",
        MAZE,
        "--planner",
        "prm",
        "--sampler",
        "gaussian",
        "--iterations",
        "2000",
    ]);
    assert!(code == 0 || code == 1, "{out}{err}");
}

/// Writes `doc` (a scene) to a scratch file.
fn scene_file(name: &str, doc: &serde_json::Value) -> PathBuf {
    let path = scratch(name).join("s.scene.json");
    std::fs::write(&path, doc.to_string()).unwrap();
    path
}

fn maze() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(root().join(MAZE)).unwrap()).unwrap()
}

#[test]
fn bounds_with_min_equal_to_max_are_refused() {
    let mut doc = maze();
    let lo = doc["bounds"]["min"][0].clone();
    doc["bounds"]["max"][0] = lo;
    let f = scene_file("min-eq-max", &doc);
    let f = f.to_str().unwrap();
    refused(&["plan", f], &[f, "bounds: min[0]", "positive width"]);
}

#[test]
fn bounds_too_large_to_sample_are_refused_not_a_panic() {
    let mut doc = maze();
    doc["bounds"]["min"] = serde_json::json!([-1e308, -1e308]);
    doc["bounds"]["max"] = serde_json::json!([1e308, 1e308]);
    let f = scene_file("huge-bounds", &doc);
    let f = f.to_str().unwrap();
    refused(
        &["plan", f, "--iterations", "100"],
        &[f, "bounds.min[0]", "10^12"],
    );
}

#[test]
fn a_resolution_too_fine_to_check_is_refused_not_an_overflow() {
    let text =
        std::fs::read_to_string(root().join("fixtures/scenes/piano_movers.scene.json")).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["resolution"] = serde_json::json!(1e-300);
    let f = scene_file("resolution", &doc);
    let f = f.to_str().unwrap();
    refused(
        &["plan", f, "--iterations", "100"],
        &[f, "resolution", "[1e-6, 1]"],
    );
}

#[test]
fn a_start_outside_the_bounds_is_bad_input_not_no_path() {
    let mut doc = maze();
    doc["start"][0] = serde_json::json!(-100.0);
    let f = scene_file("start-out", &doc);
    let f = f.to_str().unwrap();
    refused(&["plan", f], &[f, "start[0]: -100 is outside the bounds"]);
    let (code, out, _) = piano(&["check", f]);
    assert_eq!(code, 2);
    assert!(out.contains("start[0]"), "{out}");
}

#[test]
fn a_start_in_collision_is_bad_input() {
    // The point maze's walls: find the first obstacle's centre and start there.
    let mut doc = maze();
    let centre = doc["obstacles"][0]["center"].clone();
    doc["start"] = centre;
    let f = scene_file("start-hit", &doc);
    let f = f.to_str().unwrap();
    refused(
        &["plan", f, "--iterations", "100"],
        &[f, "start:", "in collision"],
    );
}

#[test]
fn check_refuses_files_it_does_not_know_and_counts_once() {
    let (code, out, err) = piano(&["check", "README.md"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        out.contains("README.md: not a kind of file piano check knows"),
        "{out}"
    );
    assert!(out.contains("1 files checked, 1 failed"), "{out}");
    assert!(err.contains("1 of 1 files failed"), "{err}");
    let (code, out, err) = piano(&["check", MAZE, "README.md"]);
    assert_eq!(code, 2);
    assert!(out.contains("2 files checked, 1 failed"), "{out}");
    assert!(err.contains("1 of 2 files failed"), "{err}");
    // A folder without any known file is no success either.
    let d = scratch("check-empty");
    std::fs::write(d.join("notes.txt"), "nothing to check").unwrap();
    refused(
        &["check", "--all", d.to_str().unwrap()],
        &[d.to_str().unwrap(), "no input files"],
    );
}

#[test]
fn cspace_theta_must_be_finite() {
    refused(
        &[
            "cspace",
            "fixtures/scenes/piano_movers.scene.json",
            "--theta",
            "nan",
        ],
        &["--theta", "finite"],
    );
    refused(
        &["cspace", MAZE, "--theta", "1"],
        &["--theta", "polygon robot"],
    );
}

#[test]
fn messages_cap_echoed_tokens_and_print_numbers_readably() {
    let long = format!("range={}", "7".repeat(100_000));
    let err = refused(&["plan", MAZE, "--param", &long], &["parameter range"]);
    assert!(err.len() < 400, "{} bytes", err.len());
    let err = refused(&["plan", MAZE, "--time=-1e300"], &["--time", "-1e300"]);
    assert!(err.len() < 200, "{err}");
    // A limit beyond 1e9 s would be capped silently: refused, with the range.
    refused(
        &["plan", MAZE, "--time", "1e300"],
        &["--time", "<= 1e9", "1e300"],
    );
    let err = refused(&["plan", MAZE, "--goal-tolerance=-1e300"], &["-1e300"]);
    assert!(err.len() < 200, "{err}");
    let mut doc = maze();
    doc["start"][0] = serde_json::json!(1e300);
    let f = scene_file("big-number", &doc);
    let err = refused(&["plan", f.to_str().unwrap()], &["1e300 is outside"]);
    assert!(err.len() < 300, "{err}");
}

#[test]
fn svg_writer_replaces_a_symlink_instead_of_writing_through_it() {
    let d = scratch("symlink");
    let target = d.join("precious.txt");
    std::fs::write(&target, "keep me").unwrap();
    let link = d.join("picture.svg");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let (code, out, err) = piano(&[
        "plan",
        MAZE,
        "--iterations",
        "20000",
        "--svg",
        link.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    let meta = std::fs::symlink_metadata(&link).unwrap();
    assert!(meta.file_type().is_file(), "the link was not replaced");
    assert!(std::fs::read_to_string(&link).unwrap().contains("<svg"));
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    // A folder that does not exist: the error names the file.
    let missing = d.join("no/such/dir/p.svg");
    refused(
        &[
            "plan",
            MAZE,
            "--iterations",
            "20000",
            "--svg",
            missing.to_str().unwrap(),
        ],
        &["p.svg"],
    );
}

#[test]
fn an_endless_input_is_refused_not_read_forever() {
    // `piano plan /dev/zero` used to read until memory ran out.
    refused(&["plan", "/dev/zero"], &["/dev/zero", "256 MiB"]);
    // A sparse file of 1 GiB is refused by its size, without reading it.
    let d = scratch("sparse");
    let big = d.join("big.scene.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(1 << 30)
        .unwrap();
    refused(
        &["plan", big.to_str().unwrap()],
        &["big.scene.json", "256 MiB"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_huge_neighbour_count_reserves_no_memory_for_it() {
    // PRM with max_nearest_neighbors=4294967295 asked for 64 GB up front and aborted.
    let (code, out, err) = piano(&[
        "plan",
        MAZE,
        "--planner",
        "prm",
        "--param",
        "max_nearest_neighbors=4294967295",
        "--iterations",
        "300",
    ]);
    assert!(code == 0 || code == 1, "{out}{err}");
    refused(
        &[
            "plan",
            "fixtures/kinodynamic/parking_lot.scene.json",
            "--planner",
            "kino-rrt-best",
            "--param",
            "controls_tried=4294967295",
        ],
        &["controls_tried", "from 1 to 10000"],
    );
}

#[test]
fn an_unknown_cfg_sampler_names_the_file_and_key() {
    let d = scratch("cfg-sampler");
    let cfg = cfg_problem(
        &d,
        false,
        "volume.min.x = -5\nvolume.max.x = 5\nvolume.min.y = -5\nvolume.max.y = 5\nsampler = magic\n",
    );
    let f = cfg.to_str().unwrap();
    refused(
        &["plan", f, "--planner", "prm", "--iterations", "100"],
        &[f, "problem.sampler = \"magic\"", "obstacle_based"],
    );
}

//! `piano grid`, `piano visgraph` and `piano bug` end to end: the binary run on the
//! fixtures, its JSON checked against the ground truth (Moving AI optima, reference
//! visibility-graph lengths, the bug algorithms' bounds) and its exit status.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn piano(args: &[&str]) -> (i32, Value) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run piano");
    let code = out.status.code().unwrap_or(-1);
    let text = String::from_utf8_lossy(&out.stdout);
    let json = serde_json::from_str(&text).unwrap_or(Value::Null);
    (code, json)
}

#[test]
fn grid_matches_every_fixture_optimum() {
    for algo in ["astar", "jps", "dijkstra"] {
        let (code, v) = piano(&[
            "grid",
            "fixtures/movingai/den312d.map",
            "--scen",
            "fixtures/movingai/den312d.map.scen",
            "--algo",
            algo,
            "--json",
        ]);
        assert_eq!(code, 0, "{algo}");
        assert_eq!(v["scenarios"], 320);
        assert_eq!(v["matches"], 320, "{algo}");
        assert!(v["search_time_s"].as_f64().unwrap() >= 0.0);
        let r = &v["results"][0];
        for key in ["start", "goal", "length", "expected", "expansions"] {
            assert!(!r[key].is_null(), "{key} missing");
        }
    }
    // BFS finds paths (fewest steps), not all of optimal length.
    let (code, v) = piano(&[
        "grid",
        "fixtures/movingai/arena.map",
        "--scen",
        "fixtures/movingai/arena.map.scen",
        "--algo",
        "bfs",
        "--json",
    ]);
    assert_eq!(code, 0);
    assert!(v["matches"].as_u64().unwrap() < 130);
}

/// JPS+ (looked-up jumps) finds every optimum and expands exactly the jump points JPS
/// expands, scenario by scenario; its table build time is reported apart.
#[test]
fn grid_jps_plus_matches_jps() {
    let run = |algo: &str| {
        piano(&[
            "grid",
            "fixtures/movingai/ht_chantry.map",
            "--scen",
            "fixtures/movingai/ht_chantry.map.scen",
            "--algo",
            algo,
            "--json",
        ])
    };
    let (code, plus) = run("jps-plus");
    assert_eq!(code, 0);
    assert_eq!(plus["algorithm"], "jps-plus");
    assert_eq!(plus["scenarios"], 470);
    assert_eq!(plus["matches"], 470);
    assert!(plus["table_time_s"].as_f64().unwrap() >= 0.0);
    let (_, jps) = run("jps");
    assert!(jps["table_time_s"].is_null());
    let (a, b) = (
        plus["results"].as_array().unwrap(),
        jps["results"].as_array().unwrap(),
    );
    assert_eq!(a.len(), b.len());
    for (p, j) in a.iter().zip(b) {
        assert_eq!(p["length"], j["length"]);
        assert_eq!(p["expansions"], j["expansions"]);
    }
    // Like JPS, JPS+ is defined for 8-connected moves only.
    let (code, _) = piano(&[
        "grid",
        "fixtures/movingai/arena.map",
        "--start",
        "1,1",
        "--goal",
        "5,5",
        "--algo",
        "jps-plus",
        "--four",
    ]);
    assert_eq!(code, 2);
}

#[test]
fn grid_reports_bad_input_with_exit_2() {
    let (code, _) = piano(&[
        "grid",
        "fixtures/movingai/arena.map",
        "--start",
        "0,0",
        "--goal",
        "40,40",
    ]);
    assert_eq!(code, 2, "a blocked start is bad input");
    let (code, _) = piano(&["grid", "fixtures/movingai/arena.map.scen"]);
    assert_eq!(code, 2, "a .scen given as the map");
}

#[test]
fn visgraph_matches_the_reference_lengths() {
    for name in ["mixed", "square", "two_blocks", "u_trap", "visible"] {
        let file = format!("fixtures/visgraph/{name}.json");
        let (code, v) = piano(&["visgraph", &file, "--json"]);
        assert_eq!(code, 0, "{name}");
        let (len, want) = (
            v["length"].as_f64().unwrap(),
            v["expected"].as_f64().unwrap(),
        );
        assert!((len - want).abs() < 1e-9, "{name}: {len} vs {want}");
        assert_eq!(v["method"], "sweep");
        assert!(!v["edges"].as_array().unwrap().is_empty());
        // The scene-file version of the same world gives the same length.
        let (_, s) = piano(&[
            "visgraph",
            &format!("fixtures/visgraph/{name}.scene.json"),
            "--json",
        ]);
        assert!(
            (s["length"].as_f64().unwrap() - want).abs() < 1e-9,
            "{name}.scene.json"
        );
    }
    // A disc robot's path is longer than the point robot's on the same boxes.
    let (code, disc) = piano(&[
        "visgraph",
        "fixtures/visgraph/disc_boxes.scene.json",
        "--json",
    ]);
    assert_eq!(code, 0);
    assert!(disc["length"].as_f64().unwrap() > 11.0);
}

#[test]
fn bug_statuses_and_bounds() {
    let (code, v) = piano(&[
        "bug",
        "fixtures/bug/bug0_trap.scene.json",
        "--algo",
        "bug0",
        "--json",
    ]);
    assert_eq!(code, 1, "Bug0 is trapped");
    assert_eq!(v["reached"], false);
    assert_eq!(v["status"], "loop detected");
    for (algo, bound) in [
        ("bug1", "bug1_bound"),
        ("bug2", "bug2_bound"),
        ("tangent", "bug1_bound"),
    ] {
        for scene in [
            "fixtures/bug/bug0_trap.scene.json",
            "fixtures/bug/bug_field.scene.json",
            "fixtures/bug/bug_spiral.scene.json",
        ] {
            let (code, v) = piano(&["bug", scene, "--algo", algo, "--json"]);
            assert_eq!(code, 0, "{algo} on {scene}");
            assert_eq!(v["reached"], true);
            let len = v["path_length"].as_f64().unwrap();
            assert!(
                len <= v[bound].as_f64().unwrap() + 1e-9,
                "{algo} on {scene}: {len}"
            );
            assert!(len >= v["straight_distance"].as_f64().unwrap() - 1e-9);
            assert!(v["trace"].as_array().unwrap().len() >= 2);
        }
    }
}

/// Exit status and stderr of a run.
fn piano_err(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run piano");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A scratch folder for this test binary's input files.
fn scratch(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("piano-search-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn grid_dstar_lite_reaches_the_goal_on_den312d() {
    // Issue 11: reported `length none (unreachable)` after 701 expansions; A* finds
    // 40.556349.
    let args = [
        "grid",
        "fixtures/movingai/den312d.map",
        "--start",
        "10,12",
        "--goal",
        "41,10",
        "--json",
    ];
    let (code, v) = piano(&[&args[..], &["--algo", "dstar-lite"]].concat());
    assert_eq!(code, 0);
    let driven = v["results"][0]["length"].as_f64().expect("reached");
    let (_, a) = piano(&args);
    let opt = a["results"][0]["length"].as_f64().unwrap();
    assert!((opt - 40.556349).abs() < 1e-6);
    assert!(driven >= opt - 1e-9 && driven < 2.0 * opt, "{driven}");
    // Knowing the whole map at once, the robot drives the optimum of every scenario.
    let (code, v) = piano(&[
        "grid",
        "fixtures/movingai/den312d.map",
        "--scen",
        "fixtures/movingai/den312d.map.scen",
        "--algo",
        "dstar-lite",
        "--sensor",
        "100",
        "--json",
    ]);
    assert_eq!(code, 0);
    assert_eq!(v["matches"], 320);
}

#[test]
fn grid_flags_outside_their_ranges_are_bad_input() {
    let map = "fixtures/movingai/den312d.map";
    let q = ["grid", map, "--start", "10,12", "--goal", "41,10"];
    let svg = std::env::temp_dir().join(format!("piano-pic-{}.svg", std::process::id()));
    let svg = svg.display().to_string();
    let (code, err) = piano_err(&[&q[..], &["--picture", "9999", "--svg", &svg]].concat());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--picture 9999 is outside 0..=0"), "{err}");
    assert!(!Path::new(&svg).exists());
    let (code, err) = piano_err(&[&q[..], &["--picture", "0"]].concat());
    assert!(code == 2 && err.contains("--svg"), "{err}");
    let (code, err) = piano_err(&["grid", map, "--start", "500,12", "--goal", "41,10"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--start 500,12 is outside the 65 x 81 grid of fixtures/movingai/den312d.map"),
        "{err}"
    );
    let (code, err) = piano_err(&[&q[..], &["--algo", "dstar-lite", "--sensor", "0"]].concat());
    assert!(code == 2 && err.contains("--sensor 0"), "{err}");
    let (code, err) = piano_err(&[&q[..], &["--algo", "wastar", "--weight", "0.5"]].concat());
    assert!(code == 2 && err.contains("--weight 0.5"), "{err}");
    let long = format!("1,{}", "9".repeat(100_000));
    let (code, err) = piano_err(&["grid", map, "--start", &long, "--goal", "41,10"]);
    assert!(
        code == 2 && err.contains("--start") && err.len() < 300,
        "{err:.400}"
    );
}

#[test]
fn huge_or_empty_maps_are_rejected_before_allocating() {
    // Issue 11: a 50-byte .map declaring 100000 x 100000 took 10 GB (also in check).
    let huge = scratch(
        "huge.map",
        "type octile\nheight 100000\nwidth 100000\nmap\n..\n",
    );
    let t0 = std::time::Instant::now();
    let (code, err) = piano_err(&["grid", &huge, "--start", "0,0", "--goal", "1,0"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("huge.map:3:") && err.contains("67108864 cells"),
        "{err}"
    );
    let (code, err) = piano_err(&["check", &huge]);
    assert_eq!(code, 2, "{err}");
    assert!(t0.elapsed().as_secs() < 20);
    // A 0 x 0 map passed `piano check`.
    let zero = scratch("zero.map", "type octile\nheight 0\nwidth 0\nmap\n");
    let (code, _) = piano_err(&["check", &zero]);
    assert_eq!(code, 2);
    let (code, err) = piano_err(&["grid", &zero, "--start", "0,0", "--goal", "0,0"]);
    assert!(
        code == 2 && err.contains("zero.map:2: height \"0\""),
        "{err}"
    );
}

#[test]
fn visgraph_and_bug_reject_coordinates_outside_the_range() {
    // Issue 11: a start at 1e308 panicked in visgraph ("finite lengths") and was
    // "reached after inf" (exit 0) in bug; a goal there panicked in a sort.
    let square = "[[0, 0], [1, 0], [1, 1], [0, 1]]";
    for (file, field) in [
        (
            scratch(
                "far_start.json",
                &format!(r#"{{"obstacles": [{square}], "start": [1e308, 1e308], "goal": [5, 5]}}"#),
            ),
            "start x = 1e308",
        ),
        (
            scratch(
                "far_goal.json",
                &format!(
                    r#"{{"obstacles": [{square}], "start": [-1, 2], "goal": [1e308, 1e308]}}"#
                ),
            ),
            "goal x = 1e308",
        ),
    ] {
        for cmd in ["visgraph", "bug"] {
            let (code, err) = piano_err(&[cmd, &file]);
            assert_eq!(code, 2, "{cmd} {file}: {err}");
            assert!(err.contains(field) && !err.contains("panicked"), "{err}");
            assert!(err.contains(".json"), "names the file: {err}");
        }
    }
}

#[test]
fn segments_and_tangent_bug_steps_are_bounded() {
    let (code, err) = piano_err(&[
        "visgraph",
        "fixtures/visgraph/disc_boxes.scene.json",
        "--segments",
        "0",
    ]);
    assert!(
        code == 2 && err.contains("--segments 0 is outside 3..=1024"),
        "{err}"
    );
    let (code, err) = piano_err(&[
        "bug",
        "fixtures/bug/bug_field.scene.json",
        "--segments",
        "10000000",
    ]);
    assert!(code == 2 && err.contains("--segments 10000000"), "{err}");
    let t0 = std::time::Instant::now();
    let (code, err) = piano_err(&[
        "bug",
        "fixtures/bug/bug_field.scene.json",
        "--algo",
        "tangent",
        "--step",
        "1e-9",
    ]);
    assert!(
        code == 2 && err.contains("--step") && err.contains("at least"),
        "{err}"
    );
    assert!(t0.elapsed().as_secs() < 20);
    let (code, err) = piano_err(&["bug", "fixtures/bug/bug_field.scene.json", "--range=-1"]);
    assert!(code == 2 && err.contains("--range -1.0"), "{err}");
}

#[test]
fn a_start_outside_the_scene_bounds_is_bad_input() {
    let text = std::fs::read_to_string(root().join("fixtures/bug/bug_field.scene.json")).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let mut v = v;
    v["start"] = serde_json::json!([500.0, 1.0]);
    let file = scratch("outside.scene.json", &v.to_string());
    for cmd in ["visgraph", "bug"] {
        let (code, err) = piano_err(&[cmd, &file]);
        assert_eq!(code, 2, "{cmd}: {err}");
        assert!(
            err.contains("outside.scene.json") && err.contains("start"),
            "{err}"
        );
    }
}

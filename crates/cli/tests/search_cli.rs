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

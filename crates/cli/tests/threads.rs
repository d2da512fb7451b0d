//! `--threads N`: the same answer on any number of threads (the JSON, timings aside), and
//! a clear error outside 1..=1024; the portfolio by name.

use std::process::Command;

fn piano(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .output()
        .expect("piano runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The JSON with the fields that measure time removed (the time of each entry of a
/// `cost_history` too: its `[seconds, cost]` pairs keep only the cost).
fn without_times(json: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(json).expect("JSON output");
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(map) => {
                map.retain(|k, _| !k.contains("time"));
                if let Some(serde_json::Value::Array(history)) = map.get_mut("cost_history") {
                    for entry in history.iter_mut() {
                        if let serde_json::Value::Array(pair) = entry {
                            let cost = pair.pop().expect("a [seconds, cost] pair");
                            *entry = cost;
                        }
                    }
                }
                map.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

#[test]
fn plan_gives_the_same_json_on_1_2_3_and_8_threads() {
    // Every planner with parallel parts, with budgets that reach them: PRM's rounds,
    // FMT*'s expansions, PRM*'s prefetched samples and motion checks, BIT*'s batches, the
    // portfolio's members (both rules; members that fail their budget included).
    let maze = "fixtures/scenes/point_maze.scene.json";
    let movers = "fixtures/scenes/piano_movers.scene.json";
    for (scene, planner, iterations, params) in [
        (maze, "prm", "20000", &[][..]),
        (movers, "prm", "20000", &[]),
        (
            "fixtures/scenes/narrow_passage.scene.json",
            "rrt-connect",
            "20000",
            &[],
        ),
        (maze, "fmt-star", "3000", &["num_samples=500"]),
        (maze, "prm-star", "1500", &[]),
        (maze, "bit-star", "3000", &[]),
        (
            movers,
            "portfolio",
            "1000000",
            &["members=6", "member_iterations=1500"],
        ),
        (
            maze,
            "portfolio",
            "1000000",
            &["planner=prm", "members=3", "winner=shortest"],
        ),
    ] {
        let run = |threads: &str| {
            let mut args = vec![
                "plan",
                scene,
                "--planner",
                planner,
                "--seed",
                "4",
                "--iterations",
                iterations,
                "--json",
                "--threads",
                threads,
            ];
            for p in params {
                args.extend(["--param", p]);
            }
            let (code, out, err) = piano(&args);
            assert_eq!(code, 0, "{scene} {planner} on {threads} threads: {err}");
            without_times(&out)
        };
        let one = run("1");
        for threads in ["2", "3", "8"] {
            assert_eq!(
                one,
                run(threads),
                "{scene} {planner} {params:?}: {threads} threads differ"
            );
        }
    }
}

#[test]
fn the_portfolio_lists_its_parameters_and_refuses_bad_ones() {
    let (code, out, err) = piano(&["plan", "--planner", "portfolio", "--list-params"]);
    assert_eq!(code, 0, "{err}");
    for name in ["planner", "members", "member_iterations", "winner"] {
        assert!(out.contains(name), "{out}");
    }
    let (code, _, err) = piano(&[
        "plan",
        "fixtures/scenes/point_maze.scene.json",
        "--planner",
        "portfolio",
        "--param",
        "winner=fastest",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("winner") && err.contains("first_solved, shortest"),
        "{err}"
    );
}

#[test]
fn threads_outside_the_range_are_refused() {
    for bad in ["0", "1025"] {
        let (code, _, err) = piano(&["--threads", bad, "demo"]);
        assert_eq!(code, 2);
        assert!(
            err.contains("--threads must be between 1 and 1024"),
            "{err}"
        );
    }
}

#[test]
fn clap_errors_do_not_echo_a_whole_huge_value() {
    let huge = "9".repeat(5000);
    let (code, _, err) = piano(&[
        "plan",
        "fixtures/scenes/point_maze.scene.json",
        "--seed",
        &huge,
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--seed"), "{err}");
    assert!(err.len() < 600, "the error echoes {} bytes", err.len());
}

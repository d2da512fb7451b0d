//! `piano serve`'s views of the later modules: the Panda on MotionBenchMaker problems
//! (`/api/arm`), the learned sampling density of piano-learn (`/api/learn`) and TMKit's
//! loop on the table setting (`/api/tamp`) — each compared with the CLI's JSON for the
//! same input and seed, with checks against the fixtures themselves, and bad requests
//! answered 400 with a message naming the field.

mod serve_common;

use serde_json::{Value, json};
use serve_common::{Server, fixture, piano_json, post, root};

/// Writes under the test's scratch directory; the path.
fn scratch(name: &str) -> String {
    std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(name)
        .display()
        .to_string()
}

/// Asserts `/api/PATH` answers `body` with 400 and a message containing every `words`.
fn refused(server: &Server, path: &str, body: &Value, words: &[&str]) {
    let a = post(server.addr, path, body);
    assert_eq!(a.status, 400, "{path} {body}: {}", a.body);
    let message = a.json()["error"].as_str().unwrap_or_default().to_string();
    for w in words {
        assert!(
            message.contains(w),
            "{path} {body}: {message:?} lacks {w:?}"
        );
    }
}

/// The JSON data embedded in piano-arm's player page.
fn player_data(html: &str) -> Value {
    let open = format!(
        r#"<script type="application/json" id="{}">"#,
        "piano-arm-data"
    );
    let from = html.find(&open).expect("the player's data element") + open.len();
    let to = from + html[from..].find("</script>").expect("its end");
    serde_json::from_str(&html[from..to].replace("<\\/", "</")).expect("JSON data")
}

#[test]
fn arm_plans_equal_piano_plan_and_the_player_shows_the_path() {
    let server = Server::start(&[]);
    for (set, index, planner, seed) in [
        ("bookshelf_small", 1, "arm-rrt-connect", 1),
        ("box", 1, "rrt-connect", 7),
        ("table_pick", 1, "arm-rrt-connect", 3),
    ] {
        let a = post(
            server.addr,
            "/api/arm",
            &json!({ "set": set, "problem": index, "planner": planner, "seed": seed,
                     "iterations": 50000, "frames": 30 }),
        );
        assert_eq!(a.status, 200, "{set}: {}", a.body);
        let api = a.json();
        let file = format!("fixtures/arm/panda/{set}.json");
        let cli = piano_json(&[
            "plan",
            &file,
            "--problem",
            &index.to_string(),
            "--planner",
            planner,
            "--seed",
            &seed.to_string(),
            "--iterations",
            "50000",
            "--json",
        ]);
        for key in [
            "solved",
            "status",
            "planner",
            "problem",
            "space",
            "path",
            "length",
            "collision_checks",
            "motion_checks",
            "iterations",
            "graph_states",
            "seed",
            "set",
            "index",
            "robot",
            "goal_index",
            "resolution",
            "invalid_motions",
            "invalid_motions_4x",
        ] {
            assert_eq!(api[key], cli[key], "{set} {planner}: {key}");
        }
        assert_eq!(api["solved"], true, "{set}: solved");
        // The path runs from the file's start to one of its goals.
        let problems: Value = serde_json::from_str(&fixture(&file)).unwrap();
        let p = problems["problems"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["index"] == index)
            .unwrap();
        let path = api["path"].as_array().unwrap();
        assert_eq!(path[0], p["start"], "{set}: starts at the start");
        let goal = api["goal_index"].as_u64().unwrap() as usize;
        assert_eq!(
            path.last().unwrap(),
            &p["goals"][goal],
            "{set}: ends at a goal"
        );
        // The player holds the same path, the frames asked for and the file's obstacles.
        let data = player_data(api["player_html"].as_str().unwrap());
        assert_eq!(data["path"], api["path"], "{set}: the player's path");
        assert_eq!(
            data["frames"].as_array().unwrap().len(),
            30,
            "{set}: frames"
        );
        assert_eq!(
            data["obstacles"].as_array().unwrap().len(),
            p["obstacles"].as_array().unwrap().len(),
            "{set}: the player's obstacles"
        );
    }
}

#[test]
fn bad_arm_requests_get_400_naming_the_field() {
    let server = Server::start(&[]);
    refused(
        &server,
        "/api/arm",
        &json!({ "set": "kitchen" }),
        &["field set", "bookshelf_small"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "problem": 2 }),
        &["field problem", "1"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "set": "table_pick", "problem": 41 }),
        &["field problem", "goals", "marks this problem invalid"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "frames": 1 }),
        &["field frames"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "frames": 100000 }),
        &["field frames"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "planner": "teleport" }),
        &["field planner"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "iterations": 0 }),
        &["field iterations"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "time": 1e9 }),
        &["field time"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "params": { "range": -1 } }),
        &["field params.range"],
    );
    refused(
        &server,
        "/api/arm",
        &json!({ "colour": "red" }),
        &["colour"],
    );
    let a = serve_common::request(server.addr, "POST", "/api/arm", b"{\"set\": ").unwrap();
    assert_eq!(a.status, 400, "{}", a.body);
}

#[test]
fn learned_density_and_runs_equal_piano_learn_eval() {
    let server = Server::start(&[]);
    let db = scratch("serve_course_passages.db.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_piano"))
        .args([
            "learn",
            "collect",
            "fixtures/learn/passages_train.json",
            "--out",
            &db,
        ])
        .current_dir(root())
        .output()
        .expect("run piano learn collect");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for (problem, sampler, seed) in [(1, "local", 2), (4, "experience", 1)] {
        let a = post(
            server.addr,
            "/api/learn",
            &json!({ "problem": problem, "sampler": sampler, "seed": seed, "draws": 6000,
                     "bias": 0.5, "iterations": 100000 }),
        );
        assert_eq!(a.status, 200, "{}", a.body);
        let api = a.json();
        let cli = piano_json(&[
            "learn",
            "eval",
            "fixtures/learn/passages_test.json",
            "--db",
            &db,
            "--problems",
            &problem.to_string(),
            "--samplers",
            &format!("uniform,{sampler}"),
            "--bias",
            "0.5",
            "--seeds",
            &seed.to_string(),
            "--iterations",
            "100000",
            "--json",
        ]);
        let cli_runs: Vec<&Value> = cli["runs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["seed"] == seed)
            .collect();
        let api_runs = api["runs"].as_array().unwrap();
        assert_eq!(api_runs.len(), 2);
        assert_eq!(cli_runs.len(), 2);
        for (a, c) in api_runs.iter().zip(&cli_runs) {
            for key in [
                "task",
                "sampler",
                "seed",
                "solved",
                "checks",
                "iterations",
                "length",
                "retrieved",
            ] {
                assert_eq!(a[key], c[key], "problem {problem} {sampler}: {key}");
            }
        }
        // The paths drawn are those runs' paths: same length, from start to goal.
        for (run, path) in api_runs.iter().zip(api["paths"].as_array().unwrap()) {
            let pts: Vec<[f64; 2]> = serde_json::from_value(path.clone()).expect("a path");
            assert_eq!(json!(pts[0]), api["start"]);
            assert_eq!(json!(pts.last().unwrap()), api["goal"]);
            let len: f64 = pts
                .windows(2)
                .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                .sum();
            let want = run["length"].as_f64().unwrap();
            assert!(
                (len - want).abs() < 1e-9,
                "path length {len} vs the run's {want}"
            );
        }
        // The density: every draw binned once; the learned draws crowd the gap, where
        // uniform draws land in proportion to its area (0.1 × 0.03 of the square).
        for side in ["learned", "uniform"] {
            let total: u64 = api[side]["bins"]
                .as_array()
                .unwrap()
                .iter()
                .map(|b| b.as_u64().unwrap())
                .sum();
            assert_eq!(total, 6000, "{side}: every draw in a bin");
            assert_eq!(api[side]["dots"].as_array().unwrap().len(), 6000);
        }
        let gap = api["gap"].as_array().unwrap();
        let area = (gap[2].as_f64().unwrap() - gap[0].as_f64().unwrap())
            * (gap[3].as_f64().unwrap() - gap[1].as_f64().unwrap());
        let uniform = api["uniform"]["in_gap"].as_u64().unwrap() as f64;
        let learned = api["learned"]["in_gap"].as_u64().unwrap() as f64;
        let expected = 6000.0 * area;
        // Binomial: mean 18, sd about 4.2; 5 sd either side.
        assert!(
            (uniform - expected).abs() < 5.0 * expected.sqrt() + 1.0,
            "uniform in the gap {uniform} vs {expected}"
        );
        // Local primitives match this problem's own wall pieces, so their centres sit at
        // its gap (whole experiences come from another problem's gap).
        if sampler == "local" {
            assert!(
                learned > 4.0 * uniform.max(1.0),
                "learned {learned} vs uniform {uniform} in the gap"
            );
        }
    }
}

#[test]
fn bad_learn_requests_get_400_naming_the_field() {
    let server = Server::start(&[]);
    refused(
        &server,
        "/api/learn",
        &json!({ "bias": 1.5 }),
        &["field bias"],
    );
    refused(
        &server,
        "/api/learn",
        &json!({ "sampler": "lightning" }),
        &["field sampler"],
    );
    refused(
        &server,
        "/api/learn",
        &json!({ "problem": 11 }),
        &["field problem", "1..=10"],
    );
    refused(
        &server,
        "/api/learn",
        &json!({ "draws": 0 }),
        &["field draws"],
    );
    refused(
        &server,
        "/api/learn",
        &json!({ "draws": 10_000_000 }),
        &["field draws"],
    );
    refused(
        &server,
        "/api/learn",
        &json!({ "iterations": 0 }),
        &["field iterations"],
    );
    refused(&server, "/api/learn", &json!({ "seed": "one" }), &["seed"]);
}

#[test]
fn tamp_loop_equals_piano_tamp_and_the_storyboard_is_its_svg() {
    let server = Server::start(&[]);
    for (example, dir, problem, scene, planner) in [
        (
            "table-setting",
            "table",
            "setting-1.pddl",
            "table.tamp.json",
            "sat",
        ),
        (
            "table-setting",
            "table",
            "setting-1.pddl",
            "table.tamp.json",
            "search",
        ),
        (
            "tight-2",
            "tight",
            "tight-2.pddl",
            "tight-2.tamp.json",
            "sat",
        ),
    ] {
        let a = post(
            server.addr,
            "/api/tamp",
            &json!({ "example": example, "planner": planner }),
        );
        assert_eq!(a.status, 200, "{example}: {}", a.body);
        let api = a.json();
        let d = |f: &str| format!("fixtures/tamp/{dir}/{f}");
        let svg = scratch(&format!("serve_course_{example}_{planner}.svg"));
        let cli = piano_json(&[
            "tamp",
            &d("domain.pddl"),
            &d(problem),
            &d(scene),
            "--planner",
            planner,
            "--json",
            "--svg",
            &svg,
        ]);
        for key in [
            "status",
            "plan",
            "steps",
            "task_plans",
            "motion_failures",
            "constraints_added",
            "constraints",
            "cached_actions",
        ] {
            assert_eq!(api[key], cli[key], "{example} {planner}: {key}");
        }
        let boards = api["storyboards"].as_array().unwrap();
        let steps = api["steps"].as_array().unwrap().len();
        assert_eq!(boards.len(), steps + 1, "one board per prefix");
        assert_eq!(
            boards[steps].as_str().unwrap(),
            std::fs::read_to_string(&svg).unwrap(),
            "{example}: the full board is --svg's picture"
        );
        // The log: one plan event per task plan, one failure event per motion failure,
        // one constraint event per constraint, and the final plan's actions refined.
        let events = api["events"].as_array().unwrap();
        let count = |k: &str| events.iter().filter(|e| e["kind"] == k).count() as u64;
        assert_eq!(count("plan"), api["task_plans"].as_u64().unwrap());
        assert_eq!(
            count("motion_failed"),
            api["motion_failures"].as_u64().unwrap()
        );
        assert_eq!(
            count("constraint"),
            api["constraints_added"].as_u64().unwrap()
        );
        if example == "table-setting" {
            // The fixture's story: setting the cup down first leaves no room for the
            // plate; the loop learns it and sets the plate on the mat before the cup.
            assert_eq!(api["status"], "solved");
            assert!(api["motion_failures"].as_u64().unwrap() >= 1);
            let plan: Vec<&str> = api["plan"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| a.as_str().unwrap())
                .collect();
            let plate = plan
                .iter()
                .position(|a| a.starts_with("(place plate mat"))
                .unwrap();
            let cup = plan
                .iter()
                .position(|a| a.starts_with("(place cup saucer"))
                .unwrap();
            assert!(plate < cup, "{plan:?}");
        }
    }
}

#[test]
fn bad_tamp_requests_get_400_naming_the_field() {
    let server = Server::start(&[]);
    refused(
        &server,
        "/api/tamp",
        &json!({ "example": "kitchen" }),
        &["field example", "table-setting"],
    );
    refused(
        &server,
        "/api/tamp",
        &json!({ "planner": "astar" }),
        &["field planner"],
    );
    refused(
        &server,
        "/api/tamp",
        &json!({ "constraint": "none" }),
        &["field constraint"],
    );
    refused(
        &server,
        "/api/tamp",
        &json!({ "max_steps": 0 }),
        &["field max_steps"],
    );
    refused(
        &server,
        "/api/tamp",
        &json!({ "max_plans": 1_000_000 }),
        &["field max_plans"],
    );
    refused(
        &server,
        "/api/tamp",
        &json!({ "max_plans": -1 }),
        &["max_plans"],
    );
}

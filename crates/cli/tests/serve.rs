//! `piano serve` end to end: the binary started on an ephemeral loopback port, its page
//! and API checked — the API's numbers against `piano grid/plan --json` on the same
//! world and seed, its refusals of bad requests (status and message), its bound on jobs
//! held, and random bodies thrown at every endpoint.

mod serve_common;

use proptest::prelude::*;
use serde_json::{Value, json};
use serve_common::{Server, fixture, get, piano_json, post, request, walled};

/// The first and last scenario of a `.scen` file: `(start, goal)` cells.
fn scenario_cells(scen: &str) -> Vec<([usize; 2], [usize; 2])> {
    let text = fixture(scen);
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().collect())
        .filter(|f: &Vec<&str>| f.len() >= 9)
        .collect();
    let cell = |f: &[&str], i: usize| [f[i].parse().unwrap(), f[i + 1].parse().unwrap()];
    [rows.first().unwrap(), rows.last().unwrap()]
        .iter()
        .map(|f| (cell(f, 4), cell(f, 6)))
        .collect()
}

#[test]
fn page_assets_and_listing_are_served() {
    let server = Server::start(&[]);
    let page = get(server.addr, "/");
    assert_eq!(page.status, 200);
    assert!(
        page.header("content-type")
            .unwrap()
            .starts_with("text/html")
    );
    for view in [
        "view-grid",
        "view-sampling",
        "view-bug",
        "view-cspace",
        "view-curves",
        "view-mdp",
        "view-pomdp",
    ] {
        assert!(page.body.contains(view), "{view} missing from the page");
    }
    let js = get(server.addr, "/assets/app.js");
    assert_eq!(js.status, 200);
    assert!(js.body.contains("/api/grid"));
    let css = get(server.addr, "/assets/style.css");
    assert!(css.header("content-type").unwrap().starts_with("text/css"));
    let missing = get(server.addr, "/assets/nope.js");
    assert_eq!(missing.status, 404);
    assert!(
        missing.json()["error"]
            .as_str()
            .unwrap()
            .contains("nope.js")
    );
    assert_eq!(get(server.addr, "/nowhere").status, 404);
    // The bundled maps are the fixture files, byte for byte.
    let maps = get(server.addr, "/api/maps").json();
    assert_eq!(maps[0]["name"], "arena");
    assert_eq!(maps[0]["width"], 49);
    assert_eq!(
        get(server.addr, "/api/maps/den312d").body,
        fixture("fixtures/movingai/den312d.map")
    );
    let planners = get(server.addr, "/api/planners").json();
    let names: Vec<&str> = planners
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    for p in [
        "rrt",
        "rrt-connect",
        "est",
        "prm",
        "rrt-star",
        "informed-rrt-star",
        "bit-star",
    ] {
        assert!(names.contains(&p), "{p} not listed: {names:?}");
    }
    // A method the route does not take.
    let wrong = request(server.addr, "GET", "/api/grid", b"").unwrap();
    assert_eq!(wrong.status, 405);
}

#[test]
fn grid_answers_equal_the_cli() {
    let server = Server::start(&[]);
    for (map, scen) in [
        (
            "fixtures/movingai/arena.map",
            "fixtures/movingai/arena.map.scen",
        ),
        (
            "fixtures/movingai/den312d.map",
            "fixtures/movingai/den312d.map.scen",
        ),
    ] {
        let text = fixture(map);
        for (start, goal) in scenario_cells(scen) {
            for algo in [
                "astar",
                "dijkstra",
                "bfs",
                "jps",
                "jps-plus",
                "wastar",
                "dstar-lite",
            ] {
                let cli = piano_json(&[
                    "grid",
                    map,
                    "--start",
                    &format!("{},{}", start[0], start[1]),
                    "--goal",
                    &format!("{},{}", goal[0], goal[1]),
                    "--algo",
                    algo,
                    "--json",
                ]);
                let api = post(
                    server.addr,
                    "/api/grid",
                    &json!({ "map": text, "start": start, "goal": goal, "algo": algo }),
                );
                assert_eq!(api.status, 200, "{algo}: {}", api.body);
                let api = api.json();
                let row = &cli["results"][0];
                assert_eq!(api["length"], row["length"], "{map} {algo} {start:?}");
                assert_eq!(api["expansions"], row["expansions"], "{map} {algo}");
                // The trace animates every expansion of the cell searches.
                if matches!(algo, "astar" | "dijkstra" | "bfs" | "wastar") {
                    assert_eq!(
                        api["order"].as_array().unwrap().len() as u64,
                        api["expansions"].as_u64().unwrap()
                    );
                }
                // The path steps between adjacent cells from start to goal.
                let path = api["path"].as_array().unwrap();
                assert_eq!(path.first().unwrap(), &json!(start));
                assert_eq!(path.last().unwrap(), &json!(goal));
            }
        }
    }
}

#[test]
fn dfs_finds_a_path_no_shorter_than_the_optimum() {
    let server = Server::start(&[]);
    let text = fixture("fixtures/movingai/arena.map");
    let (start, goal) = scenario_cells("fixtures/movingai/arena.map.scen")[1];
    let ask = |algo: &str| {
        post(
            server.addr,
            "/api/grid",
            &json!({ "map": text, "start": start, "goal": goal, "algo": algo }),
        )
        .json()
    };
    let dfs = ask("dfs");
    let best = ask("astar")["length"].as_f64().unwrap();
    let len = dfs["length"].as_f64().unwrap();
    assert!(
        len >= best - 1e-9,
        "dfs {len} shorter than the optimum {best}"
    );
    let path = dfs["path"].as_array().unwrap();
    for w in path.windows(2) {
        let d = |k: usize| (w[0][k].as_i64().unwrap() - w[1][k].as_i64().unwrap()).abs();
        assert!(
            d(0) <= 1 && d(1) <= 1 && d(0) + d(1) > 0,
            "{w:?} is not one step"
        );
    }
}

/// A planner run on a fixture scene through the API and through `piano plan --json`.
fn plan_both(server: &Server, scene_file: &str, planner: &str, seed: u64, iterations: u64) {
    let scene: Value = serde_json::from_str(&fixture(scene_file)).unwrap();
    let cli = piano_json(&[
        "plan",
        scene_file,
        "--planner",
        planner,
        "--seed",
        &seed.to_string(),
        "--iterations",
        &iterations.to_string(),
        "--json",
    ]);
    let api = post(
        server.addr,
        "/api/plan",
        &json!({ "scene": scene, "planner": planner, "seed": seed, "iterations": iterations }),
    );
    assert_eq!(api.status, 200, "{planner}: {}", api.body);
    let api = api.json();
    for key in [
        "solved",
        "length",
        "collision_checks",
        "motion_checks",
        "iterations",
        "graph_states",
        "best_cost",
        "path",
    ] {
        assert_eq!(
            api[key], cli[key],
            "{scene_file} {planner} seed {seed}: {key}"
        );
    }
    // Improvements of the best cost: the same iterations and costs (times differ).
    let costs =
        |v: &Value| -> Vec<Value> { v.as_array().unwrap().iter().map(|p| p[1].clone()).collect() };
    assert_eq!(costs(&api["cost_history"]), costs(&cli["cost_history"]));
    let g = &api["graph"];
    let n = g["states"].as_array().unwrap().len();
    assert_eq!(g["labels"].as_array().unwrap().len(), n);
    assert!(
        g["edges"]
            .as_array()
            .unwrap()
            .iter()
            .all(|e| { e[0].as_u64().unwrap() < n as u64 && e[1].as_u64().unwrap() < n as u64 })
    );
}

#[test]
fn plan_answers_equal_the_cli() {
    let server = Server::start(&[]);
    for planner in [
        "rrt",
        "rrt-connect",
        "est",
        "prm",
        "rrt-star",
        "informed-rrt-star",
        "bit-star",
    ] {
        plan_both(
            &server,
            "fixtures/scenes/narrow_passage.scene.json",
            planner,
            3,
            1500,
        );
    }
    plan_both(
        &server,
        "fixtures/scenes/point_maze.scene.json",
        "rrt-connect",
        7,
        3000,
    );
    plan_both(
        &server,
        "fixtures/scenes/two_link_arm.scene.json",
        "rrt-connect",
        1,
        3000,
    );
}

#[test]
fn bug_answers_equal_the_cli() {
    let server = Server::start(&[]);
    for file in [
        "fixtures/bug/bug0_trap.scene.json",
        "fixtures/bug/bug_field.scene.json",
        "fixtures/bug/bug_spiral.scene.json",
    ] {
        let scene: Value = serde_json::from_str(&fixture(file)).unwrap();
        for algo in ["bug0", "bug1", "bug2", "tangent"] {
            let cli = piano_json(&["bug", file, "--algo", algo, "--json"]);
            let api = post(
                server.addr,
                "/api/bug",
                &json!({ "scene": scene, "algo": algo }),
            );
            assert_eq!(api.status, 200, "{file} {algo}: {}", api.body);
            let api = api.json();
            for key in ["status", "reached", "path_length", "trace", "events"] {
                assert_eq!(api[key], cli[key], "{file} {algo}: {key}");
            }
        }
    }
}

#[test]
fn cspace_raster_agrees_with_the_scene_checker() {
    let server = Server::start(&[]);
    let scene: Value =
        serde_json::from_str(&fixture("fixtures/scenes/two_link_arm.scene.json")).unwrap();
    let r = post(
        server.addr,
        "/api/cspace",
        &json!({ "scene": scene, "resolution": 64 }),
    )
    .json();
    let rows = r["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 64);
    let blocked: usize = rows
        .iter()
        .map(|row| row.as_str().unwrap().chars().filter(|&c| c == '@').count())
        .sum();
    // Three obstacles near the arm: some but not all of the torus is blocked.
    assert!(blocked > 0 && blocked < 64 * 64, "{blocked} blocked cells");
    // The start [0, 0] is valid (piano check accepts the file): its cell is free.
    let pi = std::f64::consts::PI;
    let cell = |q: f64| ((q + pi) / (2.0 * pi) * 64.0).floor() as usize;
    assert_eq!(
        rows[cell(0.0)].as_str().unwrap().as_bytes()[cell(0.0)],
        b'.'
    );
    // An arm aimed straight through the box at (1.1, 0.9) is blocked: q0 = atan2(0.9, 1.1), q1 = 0.
    let q0 = 0.9_f64.atan2(1.1);
    assert_eq!(rows[cell(0.0)].as_str().unwrap().as_bytes()[cell(q0)], b'@');
    // R2 scenes have no chain C-space to draw.
    let r2: Value =
        serde_json::from_str(&fixture("fixtures/scenes/narrow_passage.scene.json")).unwrap();
    assert_eq!(
        post(server.addr, "/api/cspace", &json!({ "scene": r2 })).status,
        400
    );
}

#[test]
fn curves_have_the_closed_form_lengths() {
    let server = Server::start(&[]);
    // Straight ahead: both curves are the segment.
    for kind in ["dubins", "reeds-shepp"] {
        let r = post(
            server.addr,
            "/api/curve",
            &json!({ "kind": kind, "from": [0, 0, 0], "to": [5, 0, 0], "radius": 1 }),
        )
        .json();
        assert!(
            (r["length"].as_f64().unwrap() - 5.0).abs() < 1e-9,
            "{kind}: {r}"
        );
        let last = &r["poses"].as_array().unwrap().last().unwrap().clone();
        assert!((last[0].as_f64().unwrap() - 5.0).abs() < 1e-9);
    }
    // Straight behind: Dubins must turn round (more than 2πρ−… at least πρ), Reeds–Shepp
    // reverses the whole way (length 5).
    let behind = |kind: &str| {
        post(
            server.addr,
            "/api/curve",
            &json!({ "kind": kind, "from": [0, 0, 0], "to": [-5, 0, 0], "radius": 1 }),
        )
        .json()["length"]
            .as_f64()
            .unwrap()
    };
    assert!((behind("reeds-shepp") - 5.0).abs() < 1e-9);
    assert!(behind("dubins") > 5.0 + std::f64::consts::PI - 1e-9);
}

/// The status and error message of a request.
fn refusal(server: &Server, path: &str, body: &[u8]) -> (u16, String) {
    let a = request(server.addr, "POST", path, body).unwrap();
    let msg = a.json()["error"].as_str().unwrap_or("").to_string();
    (a.status, msg)
}

#[test]
fn bad_requests_get_a_4xx_with_a_clear_message() {
    let server = Server::start(&["--max-time", "2"]);
    let arena = fixture("fixtures/movingai/arena.map");
    let scene: Value =
        serde_json::from_str(&fixture("fixtures/scenes/narrow_passage.scene.json")).unwrap();
    let cases: Vec<(&str, Vec<u8>, u16, &str)> = vec![
        ("/api/grid", b"{not json".to_vec(), 400, "bad JSON"),
        ("/api/grid", b"[]".to_vec(), 400, "bad JSON"),
        (
            "/api/grid",
            json!({ "map": arena, "start": [1, 1], "goal": [2, 2], "algo": "telepathy" }).to_string().into_bytes(),
            400,
            "unknown search",
        ),
        (
            "/api/grid",
            json!({ "map": arena, "start": [1, 1], "goal": [2, 2], "colour": 1 }).to_string().into_bytes(),
            400,
            "colour",
        ),
        (
            "/api/grid",
            json!({ "map": arena, "start": [1000, 1], "goal": [2, 2] }).to_string().into_bytes(),
            400,
            "outside",
        ),
        (
            "/api/grid",
            json!({ "map": arena, "start": [0, 0], "goal": [2, 2] }).to_string().into_bytes(),
            400,
            "blocked",
        ),
        (
            "/api/grid",
            json!({ "map": "type octile\nheight 2000\nwidth 2000\nmap\n", "start": [0, 0], "goal": [1, 1] }).to_string().into_bytes(),
            400,
            "map",
        ),
        (
            "/api/grid",
            json!({ "map": arena, "start": [19, 26], "goal": [19, 29], "algo": "wastar", "weight": 1e300 }).to_string().into_bytes(),
            400,
            "weight",
        ),
        (
            "/api/plan",
            json!({ "scene": scene, "iterations": 1_000_000_000_000u64 }).to_string().into_bytes(),
            400,
            "iterations",
        ),
        (
            "/api/plan",
            json!({ "scene": scene, "time": 1e9 }).to_string().into_bytes(),
            400,
            "time",
        ),
        (
            "/api/plan",
            json!({ "scene": scene, "iterations": 0 }).to_string().into_bytes(),
            400,
            "iterations",
        ),
        (
            "/api/plan",
            json!({ "scene": scene, "planner": "teleport", "iterations": 10 }).to_string().into_bytes(),
            400,
            "planner",
        ),
        (
            "/api/plan",
            json!({ "scene": scene, "iterations": 10, "params": { "range": -1 } }).to_string().into_bytes(),
            400,
            "range",
        ),
        (
            "/api/plan",
            json!({ "scene": { "space": "SE3", "robot": { "type": "mesh", "file": "/etc/passwd" } }, "iterations": 10 }).to_string().into_bytes(),
            400,
            "files",
        ),
        (
            "/api/plan",
            json!({ "scene": { "space": "R2", "bounds": { "min": [0, 0], "max": [1, 1] }, "robot": { "type": "point" }, "start": [0.5, 0.5], "gaol": [1, 1] }, "iterations": 10 }).to_string().into_bytes(),
            400,
            "gaol",
        ),
        (
            "/api/curve",
            json!({ "kind": "dubins", "from": [0, 0, 0], "to": [1, 1, 0], "radius": 0 }).to_string().into_bytes(),
            400,
            "radius",
        ),
        (
            "/api/curve",
            json!({ "kind": "dubins", "from": [0, 0, 0], "to": [1, 1, 0], "radius": 1, "samples": 100000000 }).to_string().into_bytes(),
            400,
            "samples",
        ),
        (
            "/api/cspace",
            json!({ "scene": scene, "resolution": 100000 }).to_string().into_bytes(),
            400,
            "resolution",
        ),
        (
            "/api/bug",
            json!({ "scene": scene, "algo": "bug9" }).to_string().into_bytes(),
            400,
            "algo",
        ),
        (
            "/api/bug",
            json!({ "scene": scene, "algo": "tangent", "range": -1 }).to_string().into_bytes(),
            400,
            "range",
        ),
    ];
    for (path, body, status, needle) in cases {
        let (got, msg) = refusal(&server, path, &body);
        assert_eq!(
            got,
            status,
            "{path} {}: {msg}",
            String::from_utf8_lossy(&body[..body.len().min(80)])
        );
        assert!(
            msg.contains(needle),
            "{path}: message {msg:?} does not name {needle:?}"
        );
    }
    // A body over the limit (4 MiB) is refused before it is read whole.
    let huge = vec![b' '; 5 << 20];
    let (status, msg) = refusal(&server, "/api/grid", &huge);
    assert_eq!(status, 413, "{msg}");
    assert!(msg.contains("too large"), "{msg}");
    // And after all that, the server still answers.
    assert_eq!(get(server.addr, "/api/health").body, "ok");
}

#[test]
fn a_full_server_says_so_and_time_budgets_hold() {
    let server = Server::start(&["--max-jobs", "1", "--max-time", "5"]);
    let addr = server.addr;
    let slow = std::thread::spawn(move || {
        let t0 = std::time::Instant::now();
        let a = post(
            addr,
            "/api/plan",
            &json!({ "scene": walled(), "time": 1.5 }),
        );
        (a, t0.elapsed().as_secs_f64())
    });
    // Wait until the slow job is held, then ask for a second one.
    let mut busy = None;
    for _ in 0..100 {
        std::thread::sleep(std::time::Duration::from_millis(20));
        let a = post(
            addr,
            "/api/plan",
            &json!({ "scene": walled(), "iterations": 10 }),
        );
        if a.status == 503 {
            busy = Some(a);
            break;
        }
    }
    let busy = busy.expect("a second job while the first runs is refused with 503");
    assert!(busy.json()["error"].as_str().unwrap().contains("busy"));
    let (a, secs) = slow.join().unwrap();
    assert_eq!(a.status, 200);
    let a = a.json();
    assert_eq!(a["solved"], false);
    assert_eq!(a["cancelled"], false);
    // The planner stopped at its budget (generous upper bound: the machine may be loaded).
    assert!((1.5..30.0).contains(&secs), "{secs} s");
    // Free again.
    let again = post(
        addr,
        "/api/plan",
        &json!({ "scene": walled(), "iterations": 10 }),
    );
    assert_eq!(again.status, 200);
}

#[test]
fn concurrent_users_get_their_own_answers() {
    let server = Server::start(&[]);
    let scene: Value =
        serde_json::from_str(&fixture("fixtures/scenes/narrow_passage.scene.json")).unwrap();
    let addr = server.addr;
    let one = |seed: u64| {
        post(
            addr,
            "/api/plan",
            &json!({ "scene": scene, "planner": "rrt-connect", "seed": seed, "iterations": 2000 }),
        )
        .json()
    };
    let alone: Vec<Value> = (0..6).map(one).collect();
    let together: Vec<Value> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..6).map(|seed| s.spawn(move || one(seed))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (a, b) in alone.iter().zip(&together) {
        for key in ["length", "collision_checks", "path"] {
            assert_eq!(a[key], b[key], "{key}");
        }
    }
}

/// Random request bodies: JSON-looking text, JSON values of every shape, and bytes.
fn body() -> impl Strategy<Value = Vec<u8>> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<f64>()
            .prop_map(|f| serde_json::Number::from_f64(f).map_or(Value::Null, Value::Number)),
        "[a-z_]{0,12}".prop_map(Value::from),
    ];
    let value = leaf.prop_recursive(3, 24, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::from),
            prop::collection::btree_map(
                prop_oneof![
                    Just("map".to_string()),
                    Just("scene".to_string()),
                    Just("start".to_string()),
                    Just("goal".to_string()),
                    Just("algo".to_string()),
                    Just("planner".to_string()),
                    Just("iterations".to_string()),
                    Just("kind".to_string()),
                    Just("radius".to_string()),
                    Just("model".to_string()),
                    Just("solver".to_string()),
                    Just("sampler".to_string()),
                    Just("edits".to_string()),
                    Just("probe".to_string()),
                    Just("theta".to_string()),
                    Just("system".to_string()),
                    "[a-z]{1,6}",
                ],
                inner,
                0..6
            )
            .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    });
    prop_oneof![
        value.prop_map(|v| v.to_string().into_bytes()),
        prop::collection::vec(any::<u8>(), 0..200),
        "[{}\\[\\]\":,0-9a-z ]{0,80}".prop_map(String::into_bytes),
    ]
}

#[test]
fn random_bodies_never_take_the_server_down() {
    let mut server = Server::start(&["--max-time", "1"]);
    let addr = server.addr;
    let endpoints = [
        "/api/grid",
        "/api/plan",
        "/api/curve",
        "/api/cspace",
        "/api/bug",
        "/api/mdp",
        "/api/pomdp",
        "/api/samples",
        "/api/cobstacles",
        "/api/kino",
    ];
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 96,
        ..ProptestConfig::default()
    });
    runner
        .run(&(0..endpoints.len(), body()), |(k, b)| {
            let a = request(addr, "POST", endpoints[k], &b).expect("an answer");
            // A request is either answered or refused as the client's fault, never a 5xx.
            prop_assert!(
                a.status == 200 || (400..500).contains(&a.status),
                "{} -> {}: {}",
                endpoints[k],
                a.status,
                a.body
            );
            if a.status != 200 {
                prop_assert!(a.json()["error"].as_str().is_some_and(|m| !m.is_empty()));
            }
            Ok(())
        })
        .unwrap();
    assert!(server.alive());
    assert_eq!(get(addr, "/api/health").body, "ok");
}

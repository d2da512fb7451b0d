//! `piano serve`'s worlds beyond the first views, end to end: the live best cost of a
//! streamed plan, the samplers' dots, a translating polygon's C-obstacles, the car's
//! kinodynamic plans and D* Lite driving while the map changes. Each answer is compared
//! with the CLI's on the same world and seed where the CLI has one, and with facts from
//! outside (the scene's own checker, the definition of a C-obstacle, A* on the map the
//! robot knows).

mod serve_common;

use piano_collision::scene::Scene;
use serde_json::{Value, json};
use serve_common::{Server, fixture, piano_json, post};

/// Writes `text` under the test's scratch directory and returns the path.
fn scratch(name: &str, text: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, text).expect("write a scratch file");
    path.display().to_string()
}

/// The events of a server-sent event stream: `(name, data as JSON)`.
fn events(body: &str) -> Vec<(String, Value)> {
    body.split("\n\n")
        .filter_map(|block| {
            let mut name = None;
            let mut data = String::new();
            for line in block.lines() {
                if let Some(n) = line.strip_prefix("event:") {
                    name = Some(n.trim().to_string());
                } else if let Some(d) = line.strip_prefix("data:") {
                    data.push_str(d.trim_start());
                }
            }
            Some((name?, serde_json::from_str(&data).unwrap_or(Value::Null)))
        })
        .collect()
}

fn scene_json(rel: &str) -> Value {
    serde_json::from_str(&fixture(rel)).expect("fixture JSON")
}

/// A 400 whose message names `want`.
fn refused(server: &Server, path: &str, body: &Value, want: &str) {
    let a = post(server.addr, path, body);
    let msg = a.json()["error"].as_str().unwrap_or("").to_string();
    assert_eq!(a.status, 400, "{path} {body}: {} {}", a.status, a.body);
    assert!(msg.contains(want), "{path}: {msg:?} lacks {want:?}");
}

#[test]
fn streamed_best_costs_are_the_runs_improvements() {
    let server = Server::start(&[]);
    // One box in an open square: RRT* finds a path at once and keeps improving it.
    let scene = json!({
        "space": "R2",
        "bounds": { "min": [0, 0], "max": [10, 10] },
        "robot": { "type": "point" },
        "obstacles": [ { "type": "box", "center": [5, 5], "size": [2, 2] } ],
        "start": [1, 1],
        "goal": [9, 9],
    });
    let req = json!({ "scene": scene, "planner": "rrt-star", "seed": 3, "time": 1.0 });
    let evs = events(&post(server.addr, "/api/plan/stream", &req).body);
    let (last, result) = evs.last().expect("a result event");
    assert_eq!(last, "result", "{evs:?}");
    let history: Vec<f64> = result["cost_history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[1].as_f64().unwrap())
        .collect();
    let mut streamed = Vec::new();
    for (name, data) in &evs {
        if name != "progress" {
            continue;
        }
        assert_eq!(data["recording"], true, "rrt-star records its growth");
        assert!(data["graph_states"].as_u64().is_some());
        for p in data["best"].as_array().unwrap() {
            streamed.push(p[1].as_f64().unwrap());
        }
    }
    assert!(
        !streamed.is_empty(),
        "no best cost streamed in a 1 s RRT* run"
    );
    // Every live cost is one of the run's recorded improvements, in the same order.
    assert!(
        streamed.windows(2).all(|w| w[1] < w[0]),
        "not improving: {streamed:?}"
    );
    let mut at = 0;
    for c in &streamed {
        let k = history[at..]
            .iter()
            .position(|h| h == c)
            .unwrap_or_else(|| panic!("streamed cost {c} is not in the history {history:?}"));
        at += k + 1;
    }
    // The straight line is a lower bound of every cost.
    let straight = (8.0f64 * 8.0 * 2.0).sqrt();
    assert!(streamed.iter().all(|&c| c >= straight - 1e-9));
    // A planner that does not record (PRM) streams its counts only.
    let req = json!({ "scene": scene, "planner": "prm", "seed": 3, "time": 0.5 });
    let evs = events(&post(server.addr, "/api/plan/stream", &req).body);
    for (name, data) in &evs {
        if name == "progress" {
            assert_eq!(data["recording"], false);
            assert_eq!(data["graph_states"], Value::Null);
            assert_eq!(data["best"], json!([]));
        }
    }
}

/// The fraction of `points` inside the box `[x0, x1] × [y0, y1]`.
fn fraction_in(points: &[Value], x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let n = points
        .iter()
        .filter(|p| {
            let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
            (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
        })
        .count();
    n as f64 / points.len().max(1) as f64
}

#[test]
fn sampler_dots_are_valid_states_where_each_sampler_puts_them() {
    let server = Server::start(&[]);
    let file = "fixtures/scenes/narrow_passage.scene.json";
    let scene = scene_json(file);
    let problem = Scene::load(&serve_common::root().join(file))
        .unwrap()
        .r2_problem()
        .unwrap();
    let checker = problem.si.checker().clone();
    let mut clearance = std::collections::BTreeMap::new();
    let mut in_gap = std::collections::BTreeMap::new();
    for sampler in ["uniform", "gaussian", "bridge_test"] {
        let req = json!({ "scene": scene, "sampler": sampler, "count": 3000, "seed": 7 });
        let a = post(server.addr, "/api/samples", &req);
        assert_eq!(a.status, 200, "{}", a.body);
        let a = a.json();
        let points = a["points"].as_array().unwrap().clone();
        assert_eq!(a["returned"].as_u64().unwrap() as usize, points.len());
        // A call that finds nothing in its attempts gives no dot (bridges are rare).
        assert!(
            points.len() <= 3000 && points.len() > 20,
            "{sampler}: {}",
            points.len()
        );
        // Every dot is a valid state of the world, by the scene's own checker.
        let mut sum = 0.0;
        for p in &points {
            let q = [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()];
            assert!(checker.is_valid(&q), "{sampler}: {q:?} is in collision");
            sum += checker.clearance(&q).expect("discs have a clearance");
        }
        clearance.insert(sampler, sum / points.len() as f64);
        // The gap in the wall: x 4.7..5.3, y 6.2..6.7.
        in_gap.insert(sampler, fraction_in(&points, 4.7, 5.3, 6.2, 6.7));
        // Same seed, same dots; another seed, others.
        assert_eq!(
            post(server.addr, "/api/samples", &req).json()["points"],
            a["points"]
        );
        let other = json!({ "scene": scene, "sampler": sampler, "count": 3000, "seed": 8 });
        assert_ne!(
            post(server.addr, "/api/samples", &other).json()["points"],
            a["points"]
        );
    }
    // Gaussian dots hug the obstacles (Boor et al.); bridge-test dots gather in the narrow
    // passage (Hsu et al.), where uniform dots almost never fall (0.3 × 0.1 of ~94 free
    // units², about 0.03 %).
    assert!(
        clearance["gaussian"] < 0.5 * clearance["uniform"],
        "{clearance:?}"
    );
    assert!(in_gap["uniform"] < 0.01, "{in_gap:?}");
    assert!(in_gap["bridge_test"] > 0.1, "{in_gap:?}");
    // Bad requests name the field.
    refused(
        &server,
        "/api/samples",
        &json!({ "scene": scene, "sampler": "sobol" }),
        "field sampler",
    );
    refused(
        &server,
        "/api/samples",
        &json!({ "scene": scene, "sampler": "uniform", "count": 0 }),
        "field count",
    );
    refused(
        &server,
        "/api/samples",
        &json!({ "scene": scene_json("fixtures/scenes/piano_movers.scene.json"), "sampler": "uniform" }),
        "field scene.space",
    );
}

/// The `points` of every `<polygon>` of `svg` filled with `fill`.
fn svg_polygons(svg: &str, fill: &str) -> Vec<Vec<[f64; 2]>> {
    let doc = roxmltree::Document::parse(svg).expect("the picture parses as XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("polygon") && n.attribute("fill") == Some(fill))
        .map(|n| {
            n.attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    [x.parse().unwrap(), y.parse().unwrap()]
                })
                .collect()
        })
        .collect()
}

fn area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
        .sum::<f64>()
        .abs()
        / 2.0
}

#[test]
fn cobstacles_are_piano_cspaces_and_hold_exactly_the_colliding_translations() {
    let server = Server::start(&[]);
    // The same pieces as `piano cspace --theta`: count, and areas up to the picture's
    // one scale factor.
    let file = "fixtures/scenes/piano_movers.scene.json";
    let theta = 0.7;
    let a = post(
        server.addr,
        "/api/cobstacles",
        &json!({ "scene": scene_json(file), "theta": theta }),
    );
    assert_eq!(a.status, 200, "{}", a.body);
    let a = a.json();
    let pieces: Vec<Vec<[f64; 2]>> = a["cobstacles"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|sum| sum.as_array().unwrap().clone())
        .map(|p| serde_json::from_value(p).unwrap())
        .collect();
    let svg_file = scratch("cobstacles.svg", "");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(["cspace", file, "--theta", "0.7", "--svg", &svg_file])
        .current_dir(serve_common::root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let drawn = svg_polygons(&std::fs::read_to_string(&svg_file).unwrap(), "#8c96a3");
    assert_eq!(drawn.len(), pieces.len(), "one drawn polygon per piece");
    let scale = area(&drawn[0]) / area(&pieces[0]);
    for (d, p) in drawn.iter().zip(&pieces) {
        assert_eq!(d.len(), p.len());
        let r = area(d) / area(p) / scale;
        assert!((r - 1.0).abs() < 1e-2, "area ratio {r}");
    }
    // By definition q is in a C-obstacle exactly when the robot translated to q touches
    // an obstacle: the answer agrees with the scene's checker at (q, θ) on a lattice of
    // probes (boxes and a non-convex polygon, so the sums are exact).
    let scene = json!({
        "space": "SE2",
        "bounds": { "min": [0, 0], "max": [10, 10] },
        "robot": { "type": "polygon", "vertices": [[-0.4, -0.3], [0.6, -0.3], [0.6, 0.0], [0.0, 0.0], [0.0, 0.5], [-0.4, 0.5]] },
        "obstacles": [
            { "type": "box", "center": [3.5, 3.25], "size": [1, 6.5] },
            { "type": "polygon", "vertices": [[6, 4], [8, 4], [8, 8], [7.3, 8], [7.3, 4.7], [6, 4.7]] },
        ],
        "start": [5, 5, 0.3],
        "goal": [5, 5, 0.3],
    });
    let (mut inside, mut outside) = (0, 0);
    for i in 0..13 {
        for j in 0..13 {
            let q = [1.5 + 0.53 * i as f64, 1.5 + 0.53 * j as f64];
            let a = post(
                server.addr,
                "/api/cobstacles",
                &json!({ "scene": scene, "theta": 0.3, "probe": q }),
            )
            .json();
            let p = &a["probe"];
            assert_eq!(p["in_cobstacle"], p["collides"], "at {q:?}");
            if p["collides"] == true {
                inside += 1;
            } else {
                outside += 1;
            }
        }
    }
    assert!(
        inside > 10 && outside > 10,
        "{inside} inside, {outside} outside"
    );
    refused(
        &server,
        "/api/cobstacles",
        &json!({ "scene": scene_json("fixtures/scenes/narrow_passage.scene.json") }),
        "field scene.robot",
    );
    refused(
        &server,
        "/api/cobstacles",
        &json!({ "scene": scene, "theta": 1e9 }),
        "field theta",
    );
}

#[test]
fn kino_answers_equal_the_cli() {
    let server = Server::start(&[]);
    let file = "fixtures/kinodynamic/car_maze.scene.json";
    let scene = scene_json(file);
    for (planner, seed, iterations) in [("kino-rrt", 2, 3000), ("sst", 1, 400)] {
        let req =
            json!({ "scene": scene, "planner": planner, "seed": seed, "iterations": iterations });
        let a = post(server.addr, "/api/kino", &req);
        assert_eq!(a.status, 200, "{}", a.body);
        let a = a.json();
        let cli = piano_json(&[
            "plan",
            file,
            "--planner",
            planner,
            "--seed",
            &seed.to_string(),
            "--iterations",
            &iterations.to_string(),
            "--json",
        ]);
        for key in [
            "solved",
            "length",
            "collision_checks",
            "motion_checks",
            "iterations",
            "graph_states",
            "controls",
            "duration",
            "goal_distance",
            "cost",
            "path",
            "replay",
            "system",
        ] {
            assert_eq!(a[key], cli[key], "{planner}: {key}");
        }
        // The drawn tree: one traced motion per node but the root, each starting where
        // its parent is; the drawn trajectory starts at the start and replays valid.
        let edges = a["tree"]["edges"].as_array().unwrap();
        assert!(!edges.is_empty());
        if let Some(t) = a["trajectory"].as_array() {
            assert_eq!(t[0], a["start"]);
            assert_eq!(a["replay"]["valid"], true);
            let end = t.last().unwrap();
            let goal = &a["goal"];
            let d = (end[0].as_f64().unwrap() - goal[0].as_f64().unwrap())
                .hypot(end[1].as_f64().unwrap() - goal[1].as_f64().unwrap());
            if a["solved"] == true {
                assert!(d <= a["goal_tolerance"].as_f64().unwrap() + 1e-9, "{d}");
            }
        }
    }
    refused(
        &server,
        "/api/kino",
        &json!({ "scene": scene_json("fixtures/scenes/piano_movers.scene.json") }),
        "field scene.system",
    );
    refused(
        &server,
        "/api/kino",
        &json!({ "scene": scene, "planner": "rrt-connect" }),
        "field planner",
    );
    refused(
        &server,
        "/api/kino",
        &json!({ "scene": scene, "iterations": 0 }),
        "field iterations",
    );
}

/// A Moving AI map of `w` × `h` free cells with `walls` blocked.
fn map(w: usize, h: usize, walls: &[(usize, usize)]) -> String {
    let mut s = format!("type octile\nheight {h}\nwidth {w}\nmap\n");
    for y in 0..h {
        for x in 0..w {
            s.push(if walls.contains(&(x, y)) { '@' } else { '.' });
        }
        s.push('\n');
    }
    s
}

#[test]
fn dstar_lite_repairs_its_plan_when_the_map_changes_under_it() {
    let server = Server::start(&[]);
    // Without edits: the robot drives as `piano grid --algo dstar-lite` does.
    let wall: Vec<(usize, usize)> = (2..28).map(|y| (10, y)).collect();
    let text = map(40, 30, &wall);
    let file = scratch("dstar.map", &text);
    let plain = json!({ "map": text, "start": [3, 15], "goal": [30, 4], "algo": "dstar-lite", "sensor": 2 });
    let a = post(server.addr, "/api/grid", &plain).json();
    let cli = &piano_json(&[
        "grid",
        &file,
        "--start",
        "3,15",
        "--goal",
        "30,4",
        "--algo",
        "dstar-lite",
        "--json",
    ])["results"][0];
    for key in ["length", "expansions", "path"] {
        assert_eq!(a[key], cli[key], "{key}");
    }
    // A robot that senses the whole map: each repair's cost is the optimum on the true
    // map of that moment from where the robot stands (A* on that map, outside truth).
    let text = map(30, 10, &[]);
    let column: Vec<Value> = (1..10)
        .map(|y| json!({ "step": 4, "cell": [15, y] }))
        .collect();
    let req = json!({ "map": text, "start": [1, 5], "goal": [28, 5], "algo": "dstar-lite",
        "sensor": 100, "edits": column });
    let a = post(server.addr, "/api/grid", &req);
    assert_eq!(a.status, 200, "{}", a.body);
    let a = a.json();
    assert_eq!(a["edits_applied"], 9);
    assert_eq!(a["reached"], true);
    let replans = a["replans"].as_array().unwrap();
    assert_eq!(
        replans.len(),
        2,
        "the first plan and one repair: {replans:?}"
    );
    assert_eq!(replans[1]["step"], 4);
    let walled: Vec<(usize, usize)> = (1..10).map(|y| (15, y)).collect();
    for (r, world) in [
        (&replans[0], map(30, 10, &[])),
        (&replans[1], map(30, 10, &walled)),
    ] {
        let pos = &r["position"];
        let astar = post(
            server.addr,
            "/api/grid",
            &json!({ "map": world, "start": pos, "goal": [28, 5], "algo": "astar" }),
        )
        .json();
        let (c, want) = (
            r["cost"].as_f64().unwrap(),
            astar["length"].as_f64().unwrap(),
        );
        assert!((c - want).abs() < 1e-9, "repair at {pos}: {c} vs A* {want}");
        // The plan kept with the repair starts where the robot is and ends at the goal.
        let plan = r["plan"].as_array().unwrap();
        assert_eq!(&plan[0], pos);
        assert_eq!(plan.last().unwrap(), &json!([28, 5]));
    }
    // The robot's moves are legal on the map of their moment: never onto the new wall.
    let path = a["path"].as_array().unwrap();
    for (k, c) in path.iter().enumerate() {
        let (x, y) = (c[0].as_u64().unwrap(), c[1].as_u64().unwrap());
        assert!(
            k < 4 || !(x == 15 && y >= 1),
            "step {k} on the wall at {x},{y}"
        );
    }
    assert_eq!(path[4], replans[1]["position"]);
    // An edit blocking the robot's own cell is not made (it stands there).
    let req = json!({ "map": map(30, 10, &[]), "start": [1, 5], "goal": [28, 5], "algo": "dstar-lite",
        "edits": [ { "step": 0, "cell": [1, 5] } ] });
    let a = post(server.addr, "/api/grid", &req).json();
    assert_eq!(
        (a["edits_applied"].clone(), a["edits_ignored"].clone()),
        (json!(0), json!(1))
    );
    refused(
        &server,
        "/api/grid",
        &json!({ "map": map(30, 10, &[]), "start": [1, 5], "goal": [28, 5], "algo": "astar",
            "edits": [ { "step": 1, "cell": [3, 3] } ] }),
        "field edits",
    );
    refused(
        &server,
        "/api/grid",
        &json!({ "map": map(30, 10, &[]), "start": [1, 5], "goal": [28, 5], "algo": "dstar-lite",
            "edits": [ { "step": 1, "cell": [30, 3] } ] }),
        "field edits[0].cell",
    );
}

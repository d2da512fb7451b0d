//! `piano serve`'s later views end to end: value iteration sweep by sweep and the POMDP
//! solvers' bounds, α-vectors and episode — each compared with the CLI's JSON on the same
//! model, and with facts from outside (Russell & Norvig's 4×3 utilities, Bayes' rule on
//! the tiger problem).

mod serve_common;

use serde_json::{Value, json};
use serve_common::{Server, fixture, piano_json, post, walled};

/// Writes `text` under the test's scratch directory and returns the path.
fn scratch(name: &str, text: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, text).expect("write a scratch file");
    path.display().to_string()
}

/// `/api/mdp` on `model`, checked against `piano mdp FILE --json` (final values, policy,
/// sweeps) and against `piano mdp FILE --iterations k --json` for some sweeps `k`.
fn mdp_both(server: &Server, file: &str, model: &Value) -> Value {
    let api = post(server.addr, "/api/mdp", &json!({ "model": model }));
    assert_eq!(api.status, 200, "{file}: {}", api.body);
    let api = api.json();
    let cli = piano_json(&["mdp", file, "--json"]);
    for key in ["values", "policy", "iterations", "converged", "residual"] {
        assert_eq!(api[key], cli[key], "{file}: {key}");
    }
    let sweeps = api["sweeps"].as_array().unwrap();
    let n = api["iterations"].as_u64().unwrap() as usize;
    assert_eq!(sweeps.len(), n, "{file}: every sweep kept");
    assert_eq!(
        sweeps[n - 1]["values"],
        api["values"],
        "{file}: the last sweep is the answer"
    );
    for k in [1, 2, n / 2, n - 1] {
        if k == 0 {
            continue;
        }
        let stopped = piano_json(&["mdp", file, "--iterations", &k.to_string(), "--json"]);
        assert_eq!(
            sweeps[k - 1]["values"],
            stopped["values"],
            "{file}: sweep {k}"
        );
        assert_eq!(
            sweeps[k - 1]["residual"],
            stopped["residual"],
            "{file}: residual {k}"
        );
        // The arrows are the greedy policy of that sweep's values, by action index.
        let names = api["actions"].as_array().unwrap();
        let arrows: Vec<Value> = sweeps[k - 1]["policy"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| {
                a.as_u64()
                    .map_or(Value::Null, |i| names[i as usize].clone())
            })
            .collect();
        assert_eq!(Value::from(arrows), stopped["policy"], "{file}: policy {k}");
    }
    api
}

#[test]
fn value_iteration_sweeps_equal_the_cli() {
    let server = Server::start(&[]);
    for file in [
        "fixtures/mdp/russell_norvig_4x3.mdp.json",
        "fixtures/mdp/maze_slip.mdp.json",
    ] {
        let model: Value = serde_json::from_str(&fixture(file)).unwrap();
        let api = mdp_both(&server, file, &model);
        if file.contains("4x3") {
            // AIMA (3rd ed.) Figure 17.3: U(1,1) = 0.705, U(3,1) = 0.611, U(1,3) = 0.812.
            let states: Vec<&str> = api["states"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s.as_str().unwrap())
                .collect();
            for (cell, want) in [("(1,1)", 0.705), ("(3,1)", 0.611), ("(1,3)", 0.812)] {
                let s = states.iter().position(|n| *n == cell).unwrap();
                let got = api["values"][s].as_f64().unwrap();
                assert!((got - want).abs() < 5e-4, "{cell}: {got} vs {want}");
            }
        }
    }
    // A world painted on the page: the 4×3 world with its wall moved and a second exit.
    let painted = json!({
        "discount": 0.9,
        "grid": { "rows": ["...+", "..#-", "S.+."], "terminals": { "+": 1.0, "-": -1.0 },
                  "success_probability": 0.7, "step_reward": -0.1 }
    });
    let file = scratch("painted.mdp.json", &painted.to_string());
    let api = mdp_both(&server, &file, &painted);
    // γ < 1: the residual bound is reported, and the cells say what they are.
    assert!(api["value_error_bound"].as_f64().unwrap() >= 0.0);
    assert_eq!(api["cells"][6]["kind"], "wall");
    assert_eq!(api["cells"][10]["reward"], 1.0);
    assert_eq!(api["start"], json!([0, 2]));
}

#[test]
fn bundled_worlds_are_the_fixture_files() {
    let server = Server::start(&[]);
    let worlds = serve_common::get(server.addr, "/api/mdp/worlds").json();
    for w in worlds.as_array().unwrap() {
        let file = w["file"].as_str().unwrap();
        let want: Value = serde_json::from_str(&fixture(file)).unwrap();
        assert_eq!(w["model"], want, "{file}");
    }
    let models = serve_common::get(server.addr, "/api/pomdp/models").json();
    let tiger = &models[0];
    assert_eq!(tiger["name"], "tiger");
    assert_eq!(tiger["states"], 2);
    assert_eq!(tiger["actions"], 3);
    for m in models.as_array().unwrap() {
        assert!(
            m["states"].as_u64().is_some(),
            "{m}: the bundled model reads"
        );
    }
}

/// `/api/pomdp` and `piano pomdp --json` on the same bundled model, solver and seed.
fn pomdp_both(server: &Server, model: &str, solver: &str, iterations: usize, seed: u64) -> Value {
    let api = post(
        server.addr,
        "/api/pomdp",
        &json!({ "model": model, "solver": solver, "iterations": iterations, "seed": seed,
                 "runs": 50, "steps": 25 }),
    );
    assert_eq!(api.status, 200, "{model} {solver}: {}", api.body);
    let api = api.json();
    let file = api_file(server, model);
    let cli = piano_json(&[
        "pomdp",
        &file,
        "--solver",
        solver,
        "--iterations",
        &iterations.to_string(),
        "--seed",
        &seed.to_string(),
        "--simulate",
        "50",
        "--steps",
        "25",
        "--json",
    ]);
    for key in [
        "lower_bound",
        "upper_bound",
        "vectors",
        "pruned",
        "converged",
    ] {
        assert_eq!(api[key], cli[key], "{model} {solver}: {key}");
    }
    // SARSOP may stop before its cap (the target gap): the same count either way.
    assert_eq!(api["iterations"], cli["iterations"], "{model} {solver}");
    for key in ["mean", "ci95", "runs", "steps"] {
        assert_eq!(
            api["simulated"][key], cli["simulated"][key],
            "{model} {solver}: simulated {key}"
        );
    }
    // The bound history: lower bounds never fall, upper bounds never rise.
    let h = api["bound_history"].as_array().unwrap();
    for w in h.windows(2) {
        if let (Some(a), Some(b)) = (w[0]["lower"].as_f64(), w[1]["lower"].as_f64()) {
            assert!(
                b >= a - 1e-9,
                "{model} {solver}: lower bound fell {a} -> {b}"
            );
        }
        if let (Some(a), Some(b)) = (w[0]["upper"].as_f64(), w[1]["upper"].as_f64()) {
            assert!(
                b <= a + 1e-9,
                "{model} {solver}: upper bound rose {a} -> {b}"
            );
        }
    }
    api
}

fn api_file(server: &Server, model: &str) -> String {
    let models = serve_common::get(server.addr, "/api/pomdp/models").json();
    models
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == model)
        .and_then(|m| m["file"].as_str())
        .unwrap()
        .to_string()
}

#[test]
fn pomdp_answers_equal_the_cli() {
    let server = Server::start(&[]);
    let api = pomdp_both(&server, "tiger", "sarsop", 500, 3);
    // Tiger's optimal value at the uniform belief is 19.3713 (SARSOP's literature
    // figure; the crate's doc test): the bounds must bracket it.
    let (lb, ub) = (
        api["lower_bound"].as_f64().unwrap(),
        api["upper_bound"].as_f64().unwrap(),
    );
    assert!(lb <= 19.3721 && ub >= 19.3705, "[{lb}, {ub}]");
    // The first episode's first return equals a one-episode simulation's mean.
    let one = piano_json(&[
        "pomdp",
        "fixtures/pomdp/tiger.95.POMDP",
        "--solver",
        "sarsop",
        "--iterations",
        "500",
        "--seed",
        "3",
        "--simulate",
        "1",
        "--steps",
        "25",
        "--json",
    ]);
    assert_eq!(api["simulated"]["first_return"], one["simulated"]["mean"]);
    // The recorded beliefs follow Bayes' rule: listening hears the tiger's side with
    // probability 0.85 (Kaelbling, Littman & Cassandra 1998); opening a door resets to
    // the uniform belief.
    let steps = api["episode"].as_array().unwrap();
    assert_eq!(steps.len(), 25, "tiger never ends an episode early");
    let mut b = 0.5; // P(tiger-left)
    for (i, s) in steps.iter().enumerate() {
        let got = s["belief"][0].as_f64().unwrap();
        b = if s["action"] == "listen" {
            let left = s["observation"] == "tiger-left";
            let (pl, pr) = if left { (0.85, 0.15) } else { (0.15, 0.85) };
            pl * b / (pl * b + pr * (1.0 - b))
        } else {
            0.5
        };
        assert!((got - b).abs() < 1e-12, "step {i}: belief {got}, Bayes {b}");
        assert!((s["belief"][1].as_f64().unwrap() - (1.0 - b)).abs() < 1e-12);
    }
    // α-vectors: two entries each, and the best one at b₀ is the lower bound.
    let alpha = api["alpha"].as_array().unwrap();
    assert_eq!(alpha.len(), api["vectors"].as_u64().unwrap() as usize);
    let best = alpha
        .iter()
        .map(|a| 0.5 * a["values"][0].as_f64().unwrap() + 0.5 * a["values"][1].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (best - lb).abs() < 1e-9,
        "max α·b₀ {best} vs lower bound {lb}"
    );
    pomdp_both(&server, "tiger", "pbvi", 30, 2);
    pomdp_both(&server, "paint", "perseus", 20, 1);
    pomdp_both(&server, "cheese", "qmdp", 1000, 1);
}

#[test]
fn bad_uncertainty_requests_get_a_4xx_naming_the_field() {
    let server = Server::start(&["--max-time", "2"]);
    let four: Value =
        serde_json::from_str(&fixture("fixtures/mdp/russell_norvig_4x3.mdp.json")).unwrap();
    let big_row = ".".repeat(100);
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "/api/mdp",
            json!({ "model": { "discount": 1.0 } }),
            "model.grid",
        ),
        (
            "/api/mdp",
            json!({ "model": { "discount": 1.0, "grid": { "rows": vec![big_row; 100] } } }),
            "more than the playground's",
        ),
        (
            "/api/mdp",
            json!({ "model": four, "epsilon": -1 }),
            "epsilon",
        ),
        (
            "/api/mdp",
            json!({ "model": four, "iterations": 0 }),
            "iterations",
        ),
        (
            "/api/mdp",
            json!({ "model": { "discount": 1.0, "grid": { "rows": ["..", "..."] } } }),
            "grid.rows[1]",
        ),
        (
            "/api/mdp",
            json!({ "model": { "discount": 7.0, "grid": { "rows": ["S."] } } }),
            "discount",
        ),
        ("/api/pomdp", json!({ "model": "lion" }), "no bundled model"),
        ("/api/pomdp", json!({}), "field model"),
        (
            "/api/pomdp",
            json!({ "model": "tiger", "solver": "pomcp" }),
            "online",
        ),
        (
            "/api/pomdp",
            json!({ "model": "tiger", "solver": "magic" }),
            "unknown POMDP solver",
        ),
        (
            "/api/pomdp",
            json!({ "model": "tiger", "steps": 0 }),
            "field steps",
        ),
        (
            "/api/pomdp",
            json!({ "model": "tiger", "time": 60 }),
            "field time",
        ),
        (
            "/api/pomdp",
            json!({ "text": "discount: 0.9\nstates: 2\nactions: a\nT: a\nbogus" }),
            "field text",
        ),
    ];
    for (path, body, want) in cases {
        let a = post(server.addr, path, &body);
        let msg = a.json()["error"].as_str().unwrap_or("").to_string();
        assert_eq!(a.status, 400, "{path} {body}: {} {}", a.status, a.body);
        assert!(msg.contains(want), "{path} {body}: {msg:?} lacks {want:?}");
    }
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

#[test]
fn streamed_plans_report_progress_then_the_plan_answer() {
    let server = Server::start(&[]);
    let scene: Value =
        serde_json::from_str(&fixture("fixtures/scenes/narrow_passage.scene.json")).unwrap();
    // The same request through both endpoints: the stream's result is /api/plan's answer.
    let req = json!({ "scene": scene, "planner": "rrt-star", "seed": 4, "iterations": 3000 });
    let streamed = post(server.addr, "/api/plan/stream", &req);
    assert_eq!(streamed.status, 200, "{}", streamed.body);
    assert!(
        streamed
            .header("content-type")
            .unwrap()
            .starts_with("text/event-stream")
    );
    let evs = events(&streamed.body);
    let (last, result) = evs.last().expect("at least the result event");
    assert_eq!(last, "result");
    let plain = post(server.addr, "/api/plan", &req).json();
    for key in [
        "solved",
        "length",
        "collision_checks",
        "iterations",
        "graph_states",
        "best_cost",
        "path",
    ] {
        assert_eq!(result[key], plain[key], "{key}");
    }
    // A run of a second: progress events before the result, their check counts never
    // falling and never above the final count.
    let req = json!({ "scene": walled(), "planner": "rrt", "time": 1.0 });
    let evs = events(&post(server.addr, "/api/plan/stream", &req).body);
    let (last, result) = evs.last().unwrap();
    assert_eq!(last, "result");
    assert_eq!(result["solved"], false);
    let progress: Vec<u64> = evs
        .iter()
        .filter(|(n, _)| n == "progress")
        .map(|(_, d)| d["collision_checks"].as_u64().unwrap())
        .collect();
    assert!(!progress.is_empty(), "no progress event in a 1 s run");
    assert!(progress.windows(2).all(|w| w[0] <= w[1]), "{progress:?}");
    assert!(*progress.last().unwrap() <= result["collision_checks"].as_u64().unwrap());
    // A bad request is refused before any stream starts.
    let bad = post(server.addr, "/api/plan/stream", &json!({ "scene": 3 }));
    assert_eq!(bad.status, 400);
}

#[test]
fn a_stream_whose_client_leaves_is_cancelled() {
    use std::io::{BufRead, BufReader, Write};
    // One job at a time, up to 10 s each: a new job gets in only once the first ends.
    let server = Server::start(&["--max-jobs", "1", "--max-time", "10"]);
    let body = json!({ "scene": walled(), "planner": "rrt", "time": 10.0 }).to_string();
    let mut s = std::net::TcpStream::connect(server.addr).unwrap();
    write!(
        s,
        "POST /api/plan/stream HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut reader = BufReader::new(s.try_clone().unwrap());
    let mut line = String::new();
    while !line.starts_with("event: progress") {
        line.clear();
        assert!(
            reader.read_line(&mut line).unwrap() > 0,
            "stream ended early"
        );
    }
    // Held: a second job is refused.
    let small = json!({ "scene": walled(), "iterations": 10 });
    assert_eq!(post(server.addr, "/api/plan", &small).status, 503);
    drop(reader);
    drop(s);
    // Gone: the planner is cancelled and the server takes jobs again well before the
    // first job's 10 s would have run out.
    let t0 = std::time::Instant::now();
    loop {
        let a = post(server.addr, "/api/plan", &small);
        if a.status == 200 {
            break;
        }
        assert_eq!(a.status, 503);
        assert!(
            t0.elapsed().as_secs_f64() < 8.0,
            "the abandoned stream's job still holds the server"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

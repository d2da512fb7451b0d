//! The load test of `piano serve`: 50 clients on loopback hammer it with a grid query and
//! then with an RRT-Connect query, each phase bounded in requests and in time. It asserts
//! only what must hold under load — every request answered, 200 or a 503 that says the
//! server is busy, the same numbers as when the server is idle, the server still up — and
//! prints requests per second and latency percentiles for docs/benchmarks.md (timings are
//! reported, never asserted). Run by hand, optimised:
//!
//! ```text
//! cargo test --release -p piano-cli --test serve_load -- --ignored --nocapture
//! ```

mod serve_common;

use serde_json::{Value, json};
use serve_common::{Server, fixture, get, post, request};
use std::time::{Duration, Instant};

/// Clients at once.
const CLIENTS: usize = 50;
/// Requests per client per phase (at most).
const PER_CLIENT: usize = 20;
/// Wall-time bound of one phase: clients stop sending after it.
const PHASE_S: f64 = 60.0;

/// One phase: every client sends `body` to `path` up to [`PER_CLIENT`] times.
fn phase(server: &Server, name: &str, path: &'static str, body: Value, key: &str) {
    let idle = post(server.addr, path, &body).json();
    let want = idle[key].clone();
    assert!(
        !want.is_null(),
        "{name}: the idle answer has no {key}: {idle}"
    );
    let addr = server.addr;
    let bytes = body.to_string().into_bytes();
    let t0 = Instant::now();
    let per_client: Vec<(Vec<f64>, usize)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..CLIENTS)
            .map(|_| {
                let (bytes, want) = (&bytes, &want);
                s.spawn(move || {
                    let mut lat = Vec::new();
                    let mut busy = 0;
                    for _ in 0..PER_CLIENT {
                        if t0.elapsed().as_secs_f64() > PHASE_S {
                            break;
                        }
                        let t = Instant::now();
                        let a = request(addr, "POST", path, bytes).expect("an answer under load");
                        match a.status {
                            200 => {
                                lat.push(t.elapsed().as_secs_f64());
                                assert_eq!(
                                    &a.json()[key],
                                    want,
                                    "{path}: a different answer under load"
                                );
                            }
                            503 => {
                                assert!(a.body.contains("busy"), "{}", a.body);
                                busy += 1;
                            }
                            s => panic!("{path}: status {s} under load: {}", a.body),
                        }
                    }
                    (lat, busy)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let wall = t0.elapsed().as_secs_f64();
    let mut lat: Vec<f64> = per_client
        .iter()
        .flat_map(|(l, _)| l.iter().copied())
        .collect();
    let busy: usize = per_client.iter().map(|(_, b)| b).sum();
    lat.sort_by(f64::total_cmp);
    let pct = |p: f64| lat[((p * lat.len() as f64).ceil() as usize).clamp(1, lat.len()) - 1];
    assert!(!lat.is_empty(), "{name}: nothing answered");
    println!(
        "{name}: {CLIENTS} clients, {} answered (200) + {busy} busy (503) in {wall:.2} s: {:.1} requests/s, latency p50 {:.1} ms, p90 {:.1} ms, p99 {:.1} ms, max {:.1} ms",
        lat.len(),
        lat.len() as f64 / wall,
        1e3 * pct(0.50),
        1e3 * pct(0.90),
        1e3 * pct(0.99),
        1e3 * lat.last().unwrap()
    );
}

#[test]
#[ignore = "load test: 50 clients for up to 2 minutes; figures go in docs/benchmarks.md"]
fn load_50_clients_grid_then_rrt_connect() {
    let mut server = Server::start(&[]);
    let arena = fixture("fixtures/movingai/arena.map");
    phase(
        &server,
        "grid A* (arena.map 49x49, (19,26)->(44,30))",
        "/api/grid",
        json!({ "map": arena, "start": [19, 26], "goal": [44, 30], "algo": "astar" }),
        "length",
    );
    let scene: Value =
        serde_json::from_str(&fixture("fixtures/scenes/narrow_passage.scene.json")).unwrap();
    phase(
        &server,
        "RRT-Connect (narrow_passage, seed 3, at most 20000 iterations)",
        "/api/plan",
        json!({ "scene": scene, "planner": "rrt-connect", "seed": 3, "iterations": 20000 }),
        "collision_checks",
    );
    std::thread::sleep(Duration::from_millis(100));
    assert!(server.alive());
    assert_eq!(get(server.addr, "/api/health").body, "ok");
}

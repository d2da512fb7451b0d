//! `POST /api/plan`: a geometric planner (piano-sampling's and piano-optimal's registries)
//! on a planar scene sent as scene JSON (docs/scene-format.md), with the planner's graph
//! for the page to draw; `GET /api/planners`: the planners by name.
//!
//! The numbers equal `piano plan SCENE --planner P --seed S --iterations N --json` on the
//! same scene: the same registry, the same seeded generator, the same termination.

use super::stream::{Events, PROGRESS_EVERY, Reporter, event};
use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::sse::{KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use piano_collision::scene::{ChainVisitor, Robot, Scene, SceneProblem, SpaceKind};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{RealVectorSpace, StateSpace, TorusSpace, seeded_rng};
use piano_optimal::registry::{PlannerSetup, geometric_planners, make_geometric_planner};
use piano_sampling::Termination;
use piano_sampling::record::{GraphEvent, Recorder};
use serde::Deserialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// The most graph vertices sent back (the count is always exact).
const MAX_GRAPH: usize = 200_000;

/// A planning request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanRequest {
    /// The scene, as a scene file's JSON (no meshes).
    scene: Value,
    /// The planner's name (`rrt-connect`, `rrt-star`, …).
    #[serde(default = "rrt_connect")]
    planner: String,
    /// The generator's seed.
    #[serde(default = "one")]
    seed: u64,
    /// The iteration budget.
    iterations: Option<u64>,
    /// The time budget in seconds.
    time: Option<f64>,
    /// Planner parameters by OMPL's names (`range`, `goal_bias`, …).
    #[serde(default)]
    params: BTreeMap<String, Value>,
    /// The valid-state sampler of PRM/EST (`uniform`, `gaussian`, `bridge_test`, …).
    sampler: Option<String>,
}

fn rrt_connect() -> String {
    "rrt-connect".into()
}
fn one() -> u64 {
    1
}

/// `GET /api/planners`: names and one line each.
pub(crate) async fn planners() -> Response {
    let list: Vec<Value> = geometric_planners()
        .map(|p| json!({ "name": p.name, "doc": p.doc }))
        .collect();
    axum::Json(Value::Array(list)).into_response()
}

/// `POST /api/plan`.
pub(crate) async fn plan(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let (req, termination) = planning_request(&app, body)?;
    let out = app
        .job(move |cancel| run(&req, termination.with_cancel(cancel), None))
        .await?;
    Ok(axum::Json(out).into_response())
}

/// `POST /api/plan/stream`: the same request as `/api/plan`, answered as server-sent
/// events (see [`super::stream`]): `progress` while the planner runs, then `result`
/// (the `/api/plan` JSON) or `error` (`{"error": message}`). A refused request (bad
/// body, full server) is answered before the stream starts, with its 4xx or 503.
pub(crate) async fn plan_stream(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let (req, termination) = planning_request(&app, body)?;
    let held = app.admit()?;
    let cancel = held.cancel.clone();
    let (tx, rx) = tokio::sync::mpsc::channel(64);
    let reporter = Reporter(tx.clone());
    tokio::spawn(async move {
        let out = app
            .run_blocking(cancel, move |cancel| {
                run(&req, termination.with_cancel(cancel), Some(reporter))
            })
            .await;
        let last = match out {
            Ok(v) => event("result", &v),
            Err(e) => event("error", &json!({ "error": e.message })),
        };
        let _ = tx.send(last).await;
    });
    Ok(Sse::new(Events::new(rx, held))
        .keep_alive(KeepAlive::default())
        .into_response())
}

/// The request of `/api/plan` and `/api/plan/stream`, read and checked before any work
/// starts: its body, its budget within the server's limits, and its scene (a scene that
/// does not read is a 400 here, before a stream would have begun).
fn planning_request(
    app: &App,
    body: Result<Bytes, BytesRejection>,
) -> Result<(PlanRequest, Termination), ApiError> {
    let req: PlanRequest = parse_body(body)?;
    let termination = budget(
        req.time,
        req.iterations,
        app.limits.time_s,
        app.limits.iterations,
    )?;
    scene_of(&req.scene)?;
    Ok((req, termination))
}

/// The termination a request asks for (`time` in seconds, `iterations`), within the
/// server's limits: a time budget of at most `max_time` s (the default when none is
/// given), at most `max_iterations`.
pub(crate) fn budget(
    time: Option<f64>,
    iterations: Option<u64>,
    max_time: f64,
    max_iterations: u64,
) -> Result<Termination, ApiError> {
    if let Some(t) = time
        && !(t > 0.0 && t <= max_time)
    {
        return Err(ApiError::bad(format!(
            "field time: {t} s is outside (0, {max_time}] (the server's time budget)"
        )));
    }
    if let Some(n) = iterations
        && !(1..=max_iterations).contains(&n)
    {
        return Err(ApiError::bad(format!(
            "field iterations: {n} is outside 1..={max_iterations} (the server's budget)"
        )));
    }
    let t = Termination::time(time.unwrap_or(max_time));
    Ok(match iterations {
        Some(n) => t.with_iterations(n),
        None => t,
    })
}

/// Planner parameters sent as JSON values, as the registries read them (text).
pub(crate) fn param_texts(
    params: &BTreeMap<String, Value>,
) -> Result<Vec<(String, String)>, ApiError> {
    params
        .iter()
        .map(|(k, v)| {
            let v = match v {
                Value::String(s) => s.clone(),
                Value::Number(n) => n.to_string(),
                Value::Bool(b) => b.to_string(),
                _ => {
                    return Err(ApiError::bad(format!(
                        "field params.{k}: expected a number, string or boolean"
                    )));
                }
            };
            Ok((k.clone(), v))
        })
        .collect()
}

/// Refuses what the playground does not plan: files (meshes), spaces other than R2 and
/// chains in Rn/Tn.
pub(crate) fn scene_of(value: &Value) -> Result<Scene, ApiError> {
    let scene = read_scene(value)?;
    if !matches!(scene.kind(), SpaceKind::R2 | SpaceKind::Rn | SpaceKind::Tn) {
        return Err(ApiError::bad(format!(
            "field scene.space: the playground plans in R2 (a point or disc) and in a chain's Rn/Tn, not {:?}",
            scene.kind()
        )));
    }
    Ok(scene)
}

/// The request's `scene` as a scene file's JSON, refusing files (meshes): the server
/// reads nothing from its disk for a request.
pub(crate) fn read_scene(value: &Value) -> Result<Scene, ApiError> {
    fn has_file(v: &Value) -> bool {
        match v {
            Value::Object(m) => m.contains_key("file") || m.values().any(has_file),
            Value::Array(a) => a.iter().any(has_file),
            _ => false,
        }
    }
    if !value.is_object() {
        return Err(ApiError::bad("field scene: expected a scene object"));
    }
    if has_file(value) {
        return Err(ApiError::bad(
            "field scene: the playground takes no files (meshes); use boxes, circles and polygons",
        ));
    }
    Scene::parse(&value.to_string(), "scene", None).map_err(|e| ApiError::bad(format!("field {e}")))
}

fn run(
    req: &PlanRequest,
    termination: Termination,
    progress: Option<Reporter>,
) -> Result<Value, ApiError> {
    let scene = scene_of(&req.scene)?;
    let params = param_texts(&req.params)?;
    let job = Job {
        planner: &req.planner,
        setup: PlannerSetup {
            params,
            sampler: req.sampler.clone(),
        },
        seed: req.seed,
        termination,
        progress,
    };
    let problem = scene
        .problem()
        .map_err(|e| ApiError::bad(format!("field {e}")))?;
    match (problem, scene.robot()) {
        (SceneProblem::R2(p), Robot::Point(_) | Robot::Disc(_)) => job.run(p),
        (SceneProblem::Chain(p), Robot::Chain(_)) => p.visit_chain(job),
        _ => Err(ApiError::bad(
            "field scene.robot: the playground plans for a point or disc in R2, or a chain",
        )),
    }
}

/// One planning run's settings.
struct Job<'a> {
    planner: &'a str,
    setup: PlannerSetup,
    seed: u64,
    termination: Termination,
    /// Where to report progress while the planner runs (the streaming endpoint).
    progress: Option<Reporter>,
}

impl ChainVisitor for Job<'_> {
    type Output = Result<Value, ApiError>;
    fn rn<const N: usize>(self, problem: PlanningProblem<RealVectorSpace<N>>) -> Self::Output {
        self.run(problem)
    }
    fn tn<const N: usize>(self, problem: PlanningProblem<TorusSpace<N>>) -> Self::Output {
        self.run(problem)
    }
}

impl Job<'_> {
    fn run<S: StateSpace + Clone + 'static>(
        mut self,
        problem: PlanningProblem<S>,
    ) -> Result<Value, ApiError> {
        let mut planner = make_geometric_planner::<S>(self.planner, &self.setup)
            .map_err(|e| ApiError::bad(format!("field planner: {e}")))?;
        let space = problem.space();
        for (what, state) in [
            ("start", Some(&problem.start)),
            ("goal", problem.goal.state()),
        ] {
            let Some(state) = state else { continue };
            if !space.satisfies_bounds(state) {
                return Err(ApiError::bad(format!(
                    "field scene.{what}: outside the bounds"
                )));
            }
            // The checker itself, so the collision-check counts stay the planner's.
            if !problem.si.checker().is_valid(state) {
                return Err(ApiError::bad(format!("field scene.{what}: in collision")));
            }
        }
        let mut rng = seeded_rng(self.seed);
        let clock = Instant::now();
        let outcome = match &self.progress {
            None => planner.solve(&problem, &mut self.termination, &mut rng),
            // A second thread reads the problem's check counters while the planner runs,
            // and, from planners that record their growth, the graph's size and each new
            // best cost (the event log is emptied at every report, so it stays small).
            Some(reporter) => {
                let recorder = Recorder::new();
                let recording = planner.set_recorder(Some(recorder.clone()));
                let done = AtomicBool::new(false);
                let (done, si) = (&done, &problem.si);
                std::thread::scope(|scope| {
                    let watcher = scope.spawn(move || {
                        let mut live = LiveGraph::default();
                        loop {
                            std::thread::park_timeout(PROGRESS_EVERY);
                            if done.load(Ordering::Acquire) {
                                break;
                            }
                            let elapsed = clock.elapsed().as_secs_f64();
                            let best = live.absorb(recorder.take(), elapsed);
                            let c = si.counts();
                            reporter.progress(&json!({
                                "elapsed_s": elapsed,
                                "collision_checks": c.state_checks,
                                "motion_checks": c.motion_checks,
                                "recording": recording,
                                "graph_states": recording.then_some(live.states),
                                "best": best,
                            }));
                        }
                    });
                    let out = planner.solve(&problem, &mut self.termination, &mut rng);
                    done.store(true, Ordering::Release);
                    watcher.thread().unpark();
                    out
                })
            }
        };
        let time_s = clock.elapsed().as_secs_f64();
        let cancelled = self.termination.stop_reason().map(|r| r.as_str()) == Some("cancelled");
        let counts = problem.si.counts();
        let length = outcome
            .path
            .as_ref()
            .map(|p| problem.si.path_length(p) + 0.0);
        let solved = outcome.status.is_exact();
        let progress = planner.progress();
        let best_cost = match progress.last() {
            Some(p) => Some(p.best_cost),
            None if solved => length,
            None => None,
        };
        let graph = planner.graph();
        let coords = |s: &S::State| space.coordinates(s);
        let n = graph.states.len().min(MAX_GRAPH);
        let edges: Vec<[usize; 2]> = graph
            .edges
            .iter()
            .filter(|(a, b)| *a < n && *b < n)
            .map(|&(a, b)| [a, b])
            .collect();
        Ok(json!({
            "solved": solved,
            "status": outcome.status,
            "planner": planner.name(),
            "space": space.name(),
            "time_s": time_s,
            "cancelled": cancelled,
            "path": outcome.path.as_ref().map(|p| p.iter().map(coords).collect::<Vec<_>>()),
            "length": length,
            "collision_checks": counts.state_checks,
            "motion_checks": counts.motion_checks,
            "iterations": outcome.stats.iterations,
            "graph_states": outcome.stats.graph_states,
            "seed": self.seed,
            "best_cost": best_cost,
            "cost_history": progress.iter().map(|p| [p.time, p.best_cost]).collect::<Vec<_>>(),
            "cost_by_iteration": progress.iter().map(|p| json!([p.iterations, p.best_cost])).collect::<Vec<_>>(),
            "graph": {
                "states": graph.states.iter().take(n).map(coords).collect::<Vec<_>>(),
                "edges": edges,
                "labels": graph.labels.iter().take(n).collect::<Vec<_>>(),
                "truncated": graph.states.len() > n,
            },
        }))
    }
}

/// What a streamed run knows of its planner's graph from the recorded events.
#[derive(Default)]
struct LiveGraph {
    /// States in the graph now (added minus removed).
    states: usize,
}

impl LiveGraph {
    /// Takes in the events since the last report; returns the new best costs, each as
    /// `[elapsed_s, cost]` with the time of this report (the exact times come with the
    /// result's `cost_history`).
    fn absorb<State>(&mut self, events: Vec<GraphEvent<State>>, elapsed_s: f64) -> Vec<[f64; 2]> {
        let mut best = Vec::new();
        for e in events {
            match e {
                GraphEvent::Add { .. } => self.states += 1,
                GraphEvent::Remove { .. } => self.states = self.states.saturating_sub(1),
                GraphEvent::Rewire { .. } | GraphEvent::Link { .. } | GraphEvent::Unlink { .. } => {
                }
                GraphEvent::Best { cost, .. } => best.push([elapsed_s, cost]),
            }
        }
        best
    }
}

/// The finest C-space raster `/api/cspace` draws (cells per joint).
const MAX_RASTER: usize = 256;

/// A C-space raster request: a 2-joint chain's scene.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CspaceRequest {
    /// The scene (space `Tn` or `Rn`, a chain of 2 links).
    scene: Value,
    /// Cells per joint (default 128).
    #[serde(default = "one_two_eight")]
    resolution: usize,
}

fn one_two_eight() -> usize {
    128
}

/// `POST /api/cspace`: which joint pairs of a 2-link chain are free, on a raster whose
/// cell `(i, j)` centre is `q = lo + (i + ½, j + ½)·(hi − lo)/resolution` (joint space
/// `[-π, π)²` for `Tn`, the scene's bounds for `Rn`), checked by the scene's own validity
/// checker.
pub(crate) async fn cspace(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: CspaceRequest = parse_body(body)?;
    if !(2..=MAX_RASTER).contains(&req.resolution) {
        return Err(ApiError::bad(format!(
            "field resolution: {} is outside 2..={MAX_RASTER}",
            req.resolution
        )));
    }
    let out = app
        .job(move |_| {
            let scene = scene_of(&req.scene)?;
            let problem = scene
                .problem()
                .map_err(|e| ApiError::bad(format!("field {e}")))?;
            let SceneProblem::Chain(p) = problem else {
                return Err(ApiError::bad(
                    "field scene: the C-space raster is for a chain of 2 links (space Tn or Rn)",
                ));
            };
            p.visit_chain(Raster {
                n: req.resolution,
                lo: scene.bounds_min().to_vec(),
                hi: scene.bounds_max().to_vec(),
            })
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

/// Rasterises a 2-joint chain's C-space.
struct Raster {
    n: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Raster {
    fn run<S: StateSpace>(
        &self,
        problem: &PlanningProblem<S>,
        lo: [f64; 2],
        hi: [f64; 2],
    ) -> Result<Value, ApiError> {
        let space = problem.space();
        if space.dimension() != 2 {
            return Err(ApiError::bad(format!(
                "field scene.robot.links: the C-space raster is for 2 links, not {}",
                space.dimension()
            )));
        }
        let n = self.n;
        let mut rows = Vec::with_capacity(n);
        for j in 0..n {
            let q1 = lo[1] + (j as f64 + 0.5) * (hi[1] - lo[1]) / n as f64;
            let mut row = String::with_capacity(n);
            for i in 0..n {
                let q0 = lo[0] + (i as f64 + 0.5) * (hi[0] - lo[0]) / n as f64;
                let state = space
                    .state_from_coordinates(&[q0, q1])
                    .map_err(|e| ApiError::bad(e.to_string()))?;
                row.push(if problem.si.checker().is_valid(&state) {
                    '.'
                } else {
                    '@'
                });
            }
            rows.push(row);
        }
        Ok(json!({ "resolution": n, "lo": lo, "hi": hi, "rows": rows }))
    }
}

impl ChainVisitor for Raster {
    type Output = Result<Value, ApiError>;
    fn rn<const N: usize>(self, problem: PlanningProblem<RealVectorSpace<N>>) -> Self::Output {
        let (lo, hi) = match (self.lo.as_slice(), self.hi.as_slice()) {
            ([a, b, ..], [c, d, ..]) => ([*a, *b], [*c, *d]),
            _ => return Err(ApiError::bad("field scene.bounds: two joint limits needed")),
        };
        self.run(&problem, lo, hi)
    }
    fn tn<const N: usize>(self, problem: PlanningProblem<TorusSpace<N>>) -> Self::Output {
        let pi = std::f64::consts::PI;
        self.run(&problem, [-pi, -pi], [pi, pi])
    }
}

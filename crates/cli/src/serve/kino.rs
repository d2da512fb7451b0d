//! `POST /api/kino`: a kinodynamic planner (piano-kinodynamic's `kino-rrt`,
//! `kino-rrt-best`, `kpiece`, `sst`) on a scene with a `system` (the kinematic car, the
//! unicycle, the second-order car, the double integrator), with the tree of propagated
//! controls traced along the dynamics and the trajectory's poses for the page to draw.
//!
//! The numbers equal `piano plan SCENE --planner P --seed S --iterations N --json` on the
//! same scene: the same registry, seeded generator, termination and replay.

use super::plan::{budget, param_texts, read_scene};
use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_cspace::{StateSpace, seeded_rng};
use piano_kinodynamic::registry::make_planner;
use piano_kinodynamic::spec::{AnyProblem, problem_from_scene};
use piano_kinodynamic::{ControlSystem, KinoProblem, StateOf, replay};
use piano_sampling::Termination;
use serde::Deserialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::time::Instant;

/// The most tree nodes whose motions are traced back (the count is always exact).
const MAX_TREE: usize = 20_000;
/// Points per propagation step in the traced tree and trajectory.
const TRACE_PER_STEP: usize = 2;

/// A kinodynamic planning request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct KinoRequest {
    /// The scene, with its `system` (docs/scene-format.md), no meshes.
    scene: Value,
    /// The planner's name.
    #[serde(default = "kino_rrt")]
    planner: String,
    /// The generator's seed.
    #[serde(default = "one")]
    seed: u64,
    /// The iteration budget.
    iterations: Option<u64>,
    /// The time budget in seconds.
    time: Option<f64>,
    /// Planner parameters by name.
    #[serde(default)]
    params: BTreeMap<String, Value>,
}

fn kino_rrt() -> String {
    "kino-rrt".into()
}
fn one() -> u64 {
    1
}

/// `POST /api/kino`.
pub(crate) async fn kino(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: KinoRequest = parse_body(body)?;
    let termination = budget(
        req.time,
        req.iterations,
        app.limits.time_s,
        app.limits.iterations,
    )?;
    let params = param_texts(&req.params)?;
    let scene = read_scene(&req.scene)?;
    let any = problem_from_scene(&scene)
        .map_err(|e| ApiError::bad(format!("field scene.system: {e}")))?
        .ok_or_else(|| {
            ApiError::bad("field scene.system: a kinodynamic scene needs a \"system\" field")
        })?;
    let out = app
        .job(move |cancel| {
            let job = KinoJob {
                planner: &req.planner,
                params: &params,
                seed: req.seed,
                termination: termination.with_cancel(cancel),
            };
            match &any {
                AnyProblem::KinematicCar(p) => job.run(p),
                AnyProblem::Unicycle(p) => job.run(p),
                AnyProblem::DynamicCar(p) => job.run(p),
                AnyProblem::DoubleIntegrator(p) => job.run(p),
            }
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

/// One kinodynamic run's settings.
struct KinoJob<'a> {
    planner: &'a str,
    params: &'a [(String, String)],
    seed: u64,
    termination: Termination,
}

impl KinoJob<'_> {
    fn run<Sys: ControlSystem>(mut self, problem: &KinoProblem<Sys>) -> Result<Value, ApiError> {
        let mut planner = make_planner::<Sys>(self.planner, self.params)
            .map_err(|e| ApiError::bad(format!("field planner: {e}")))?;
        let space = problem.si.space();
        for (what, s) in [("start", &problem.start), ("goal", &problem.goal)] {
            if !space.satisfies_bounds(s) {
                return Err(ApiError::bad(format!(
                    "field scene.{what}: outside the bounds of {} (velocities included)",
                    space.name()
                )));
            }
            if !problem.si.checker().is_valid(s) {
                return Err(ApiError::bad(format!("field scene.{what}: in collision")));
            }
        }
        let mut rng = seeded_rng(self.seed);
        let clock = Instant::now();
        let outcome = planner.solve(problem, &mut self.termination, &mut rng);
        let time_s = clock.elapsed().as_secs_f64();
        let counts = problem.si.counts();
        let sys = &*problem.system;
        let step = problem.propagation.step;
        let prop = problem.propagator();
        let traj = outcome.trajectory.as_ref();
        let replayed = traj.map(|t| replay(problem, &problem.si, t));
        let waypoints = traj.map(|t| t.waypoints());
        let pose = |s: &StateOf<Sys>| {
            let p = sys.pose(s);
            [p.x, p.y, p.theta]
        };
        // The tree: each node's motion from its parent, traced along the dynamics.
        let tree = planner.tree();
        let shown = tree.states.len().min(MAX_TREE);
        let edges: Vec<Vec<[f64; 2]>> = (0..shown)
            .filter_map(|i| {
                let p = tree.parents[i]?;
                let from = pose(&tree.states[p]);
                let mut line = vec![[from[0], from[1]]];
                for s in prop.trace(
                    &tree.states[p],
                    &tree.controls[i],
                    tree.steps[i],
                    TRACE_PER_STEP,
                ) {
                    let q = pose(&s);
                    line.push([q[0], q[1]]);
                }
                Some(line)
            })
            .collect();
        // The trajectory, densely: the robot's footprint is drawn along it.
        let dense = traj.map(|t| {
            let mut out = vec![pose(&t.start)];
            let mut s = t.start.clone();
            for seg in &t.segments {
                let pts = prop.trace(&s, &seg.control, seg.steps, TRACE_PER_STEP);
                s = pts.last().cloned().unwrap_or(s);
                out.extend(pts.iter().map(pose));
            }
            out
        });
        Ok(json!({
            "solved": outcome.status.is_exact(),
            "status": outcome.status,
            "planner": planner.name(),
            "space": space.name(),
            "system": sys.name(),
            "time_s": time_s,
            "cancelled": self.termination.stop_reason().map(|r| r.as_str()) == Some("cancelled"),
            "path": waypoints.as_ref().map(|w| w.iter().map(|s| space.coordinates(s)).collect::<Vec<_>>()),
            "length": waypoints.as_ref().map(|w| problem.si.path_length(w)),
            "collision_checks": counts.state_checks,
            "motion_checks": counts.motion_checks,
            "iterations": outcome.stats.iterations,
            "graph_states": outcome.stats.graph_states,
            "seed": self.seed,
            "controls": traj.map(|t| t.segments.iter().map(|s| json!({
                "control": s.control.as_ref().to_vec(),
                "steps": s.steps,
                "duration": s.steps as f64 * step,
            })).collect::<Vec<_>>()),
            "duration": traj.map(|t| t.duration(step)),
            "goal_distance": traj.map(|_| outcome.goal_distance),
            "goal_tolerance": problem.goal_tolerance,
            "propagation_step": step,
            "cost": outcome.cost,
            "cost_history": planner.progress().iter().map(|p| [p.time, p.best_cost]).collect::<Vec<_>>(),
            "replay": replayed.as_ref().map(|r| json!({
                "valid": r.is_valid(),
                "reached": r.reached,
                "goal_distance": r.goal_distance,
                "invalid_states": r.invalid_states,
            })),
            "start": pose(&problem.start),
            "goal": pose(&problem.goal),
            "tree": { "edges": edges, "truncated": tree.states.len() > shown },
            "trajectory": dense,
        }))
    }
}

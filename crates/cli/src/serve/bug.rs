//! `POST /api/bug`: a bug algorithm (piano-bug) on a planar scene sent as scene JSON, as
//! `piano bug SCENE --json` runs it: its trace, events and length.

use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_bug::{Algorithm, BugParams, EventKind, FollowSide, World, simulate};
use piano_collision::scene::{Robot, Workspace};
use piano_geom::Vec2;
use serde::Deserialize;
use serde_json::{Value, json};

/// Sides of the polygon standing for a circle (as `piano bug`'s default `--segments`).
const SEGMENTS: usize = 32;
/// The most trace points sent back.
const MAX_TRACE: usize = 200_000;

/// A bug request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BugRequest {
    /// The scene: R2, a point or disc robot (a disc's obstacles are grown by its radius).
    scene: Value,
    /// `bug0`, `bug1`, `bug2` or `tangent`.
    #[serde(default = "bug2")]
    algo: String,
    /// `right` (default) or `left`: which side the obstacle is on while following it.
    #[serde(default = "right")]
    side: String,
    /// TangentBug's sensor range.
    #[serde(default = "two")]
    range: f64,
    /// TangentBug's step.
    #[serde(default = "step")]
    step: f64,
}

fn bug2() -> String {
    "bug2".into()
}
fn right() -> String {
    "right".into()
}
fn two() -> f64 {
    2.0
}
fn step() -> f64 {
    0.05
}

/// `POST /api/bug`.
pub(crate) async fn bug(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: BugRequest = parse_body(body)?;
    let out = app.job(move |_| run(&req)).await?;
    Ok(axum::Json(out).into_response())
}

fn run(req: &BugRequest) -> Result<Value, ApiError> {
    let algorithm = match req.algo.as_str() {
        "bug0" => Algorithm::Bug0,
        "bug1" => Algorithm::Bug1,
        "bug2" => Algorithm::Bug2,
        "tangent" | "tangentbug" => Algorithm::TangentBug,
        other => {
            return Err(ApiError::bad(format!(
                "field algo: unknown bug algorithm {other:?} (bug0, bug1, bug2, tangent)"
            )));
        }
    };
    let side = match req.side.as_str() {
        "right" => FollowSide::Right,
        "left" => FollowSide::Left,
        other => {
            return Err(ApiError::bad(format!(
                "field side: {other:?} is neither right nor left"
            )));
        }
    };
    for (what, v) in [("step", req.step), ("range", req.range)] {
        if !(v > 0.0 && v <= piano_bug::MAX_COORD) {
            return Err(ApiError::bad(format!(
                "field {what}: {v} is outside (0, 1e6]"
            )));
        }
    }
    let scene = super::plan::scene_of(&req.scene)?;
    let Workspace::Planar(world) = scene.workspace() else {
        return Err(ApiError::bad("field scene: needs a planar workspace"));
    };
    if scene.start().len() != 2 || scene.goal().len() != 2 {
        return Err(ApiError::bad(
            "field scene.space: bug algorithms need an R2 scene",
        ));
    }
    let mut obstacles: Vec<_> = world
        .obstacles()
        .iter()
        .map(|o| {
            o.shape
                .to_polygon()
                .unwrap_or_else(|| o.shape.to_polygon_approx(SEGMENTS))
        })
        .collect();
    match scene.robot() {
        Robot::Point(_) => {}
        Robot::Disc(d) => {
            obstacles = piano_search::visgraph::grow_obstacles(&obstacles, d.radius, SEGMENTS)
                .map_err(|e| ApiError::bad(format!("field scene.robot: {e}")))?;
        }
        _ => {
            return Err(ApiError::bad(
                "field scene.robot: bug algorithms move a point or a disc",
            ));
        }
    }
    let world = World::new(obstacles).map_err(|e| ApiError::bad(format!("field scene: {e}")))?;
    let (start, goal) = (
        Vec2::new(scene.start()[0], scene.start()[1]),
        Vec2::new(scene.goal()[0], scene.goal()[1]),
    );
    let params = BugParams {
        side,
        sensor_range: req.range,
        step: req.step,
        max_length: None,
    };
    let run = simulate(&world, start, goal, algorithm, &params)
        .map_err(|e| ApiError::bad(e.to_string()))?;
    let events: Vec<Value> = run
        .events
        .iter()
        .map(|e| {
            let (kind, obstacle) = match e.kind {
                EventKind::Hit { obstacle } => ("hit", Some(obstacle)),
                EventKind::Leave { obstacle } => ("leave", Some(obstacle)),
                EventKind::End => ("end", None),
            };
            json!({ "kind": kind, "obstacle": obstacle, "at": [e.at.x, e.at.y], "index": e.index })
        })
        .collect();
    Ok(json!({
        "algorithm": algorithm.name(),
        "reached": run.status == piano_bug::Status::Reached,
        "status": run.status.name(),
        "path_length": run.length,
        "straight_distance": start.distance(goal),
        "trace": run.trace.iter().take(MAX_TRACE).map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        "trace_truncated": run.trace.len() > MAX_TRACE,
        "events": events,
        "obstacles": world.obstacles().iter().map(|p| p.vertices().iter().map(|v| [v.x, v.y]).collect::<Vec<_>>()).collect::<Vec<_>>(),
    }))
}

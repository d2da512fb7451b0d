//! `POST /api/tamp`: task and motion planning (piano-tamp, TMKit's loop) on the planar
//! problems of `fixtures/tamp` (the table setting, the blocked and the tight families),
//! with the loop's log event by event and the storyboard of the refined plan.
//!
//! The numbers equal `piano tamp DOMAIN PROBLEM SCENE --planner P --constraint C
//! --max-steps K --max-plans N --json` on the same files: the same reader, loop and
//! report fields. The storyboard is `--svg`'s picture, once for each prefix of the
//! refined plan (the start alone, then after each action), so the page can fill it in
//! as it steps through the log.

use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_tamp::{ConstraintKind, Event, Params, Problem, Status, TaskPlanner, draw, solve};
use serde::Deserialize;
use serde_json::{Value, json};

/// The domain of every planar problem offered (the blocks over slots and regions).
const DOMAIN: (&str, &str) = (
    "fixtures/tamp/blocked/domain.pddl",
    include_str!("../../../../fixtures/tamp/blocked/domain.pddl"),
);

/// One problem the view offers: its name, its PDDL problem and its scene (file, text).
struct Example {
    name: &'static str,
    problem: (&'static str, &'static str),
    scene: (&'static str, &'static str),
}

macro_rules! example {
    ($name:literal, $dir:literal, $problem:literal, $scene:literal) => {
        Example {
            name: $name,
            problem: (
                concat!("fixtures/tamp/", $dir, "/", $problem),
                include_str!(concat!("../../../../fixtures/tamp/", $dir, "/", $problem)),
            ),
            scene: (
                concat!("fixtures/tamp/", $dir, "/", $scene),
                include_str!(concat!("../../../../fixtures/tamp/", $dir, "/", $scene)),
            ),
        }
    };
}

const EXAMPLES: [Example; 7] = [
    example!(
        "table-setting",
        "table",
        "setting-1.pddl",
        "table.tamp.json"
    ),
    example!(
        "blocked-2",
        "blocked",
        "blocked-2.pddl",
        "blocked-2.tamp.json"
    ),
    example!(
        "blocked-4",
        "blocked",
        "blocked-4.pddl",
        "blocked-4.tamp.json"
    ),
    example!(
        "blocked-8",
        "blocked",
        "blocked-8.pddl",
        "blocked-8.tamp.json"
    ),
    example!("tight-2", "tight", "tight-2.pddl", "tight-2.tamp.json"),
    example!("tight-4", "tight", "tight-4.pddl", "tight-4.tamp.json"),
    example!("tight-8", "tight", "tight-8.pddl", "tight-8.tamp.json"),
];

/// The largest SATPlan horizon a request may ask for.
pub(crate) const MAX_STEPS: usize = 200;
/// The most task plans a request may ask for.
pub(crate) const MAX_PLANS: usize = 5_000;

/// A TAMP request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TampRequest {
    /// The problem's name (see `GET /api/tamp/examples`).
    #[serde(default = "table")]
    example: String,
    /// `sat` or `search`.
    #[serde(default = "sat")]
    planner: String,
    /// `state`, `plan` or `objects`.
    #[serde(default = "state")]
    constraint: String,
    /// SATPlan's largest horizon.
    #[serde(default = "forty")]
    max_steps: usize,
    /// The most task plans proposed.
    #[serde(default = "five_hundred")]
    max_plans: usize,
}

fn table() -> String {
    "table-setting".into()
}
fn sat() -> String {
    "sat".into()
}
fn state() -> String {
    "state".into()
}
fn forty() -> usize {
    40
}
fn five_hundred() -> usize {
    500
}

/// `GET /api/tamp/examples`: the problems' names and files.
pub(crate) async fn examples() -> Response {
    axum::Json(json!(
        EXAMPLES
            .iter()
            .map(|e| json!({
                "name": e.name, "domain": DOMAIN.0, "problem": e.problem.0, "scene": e.scene.0,
            }))
            .collect::<Vec<_>>()
    ))
    .into_response()
}

/// One event of the loop's log, for the page.
fn event_json(e: &Event) -> Value {
    match e {
        Event::Plan(p) => json!({ "kind": "plan", "plan": p }),
        Event::Cached(n) => json!({ "kind": "cached", "actions": n }),
        Event::Refined(a) => json!({ "kind": "refined", "action": a }),
        Event::MotionFailed {
            action,
            reason,
            colliding,
        } => {
            json!({ "kind": "motion_failed", "action": action, "reason": reason, "colliding": colliding })
        }
        Event::Constraint(c) => json!({ "kind": "constraint", "constraint": c }),
    }
}

/// `POST /api/tamp`.
pub(crate) async fn tamp(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: TampRequest = parse_body(body)?;
    let Some(example) = EXAMPLES.iter().find(|e| e.name == req.example) else {
        return Err(ApiError::bad(format!(
            "field example: unknown problem {:?} (known: {})",
            req.example,
            EXAMPLES
                .iter()
                .map(|e| e.name)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    let planner = match req.planner.as_str() {
        "sat" => TaskPlanner::Sat,
        "search" => TaskPlanner::Search,
        other => {
            return Err(ApiError::bad(format!(
                "field planner: unknown task planner {other:?} (known: sat, search)"
            )));
        }
    };
    let Some(constraint) = ConstraintKind::parse(&req.constraint) else {
        return Err(ApiError::bad(format!(
            "field constraint: unknown kind {:?} (known: state, plan, objects)",
            req.constraint
        )));
    };
    if !(1..=MAX_STEPS).contains(&req.max_steps) {
        return Err(ApiError::bad(format!(
            "field max_steps: {} is outside 1..={MAX_STEPS}",
            req.max_steps
        )));
    }
    if !(1..=MAX_PLANS).contains(&req.max_plans) {
        return Err(ApiError::bad(format!(
            "field max_plans: {} is outside 1..={MAX_PLANS}",
            req.max_plans
        )));
    }
    let problem = Problem::parse(
        DOMAIN.1,
        DOMAIN.0,
        example.problem.1,
        example.problem.0,
        example.scene.1,
        example.scene.0,
    )
    .map_err(|e| ApiError::bad(e.to_string()))?;
    let params = Params {
        planner,
        constraint,
        max_steps: req.max_steps,
        max_plans: req.max_plans,
    };
    let name = example.name;
    let out = app
        .job(move |_cancel| {
            let r = solve(&problem, &params).map_err(|e| ApiError::bad(e.to_string()))?;
            let (status, message) = match &r.status {
                Status::Solved => ("solved", None),
                Status::NoPlan(m) => ("no_plan", Some(m.clone())),
                Status::GaveUp(m) => ("gave_up", Some(m.clone())),
            };
            let storyboards: Vec<String> = (0..=r.steps.len())
                .map(|k| draw::storyboard(&problem, &r.steps[..k]))
                .collect();
            Ok::<Value, ApiError>(json!({
                "example": name,
                "status": status,
                "message": message,
                "planner": req.planner,
                "constraint": req.constraint,
                "plan": r.steps.iter().map(|s| s.action.clone()).collect::<Vec<_>>(),
                "steps": r.steps.iter().map(|s| json!({
                    "action": s.action, "held": s.held, "trajectory": s.trajectory,
                })).collect::<Vec<_>>(),
                "task_plans": r.task_plans,
                "motion_failures": r.motion_failures,
                "constraints_added": r.constraints.len(),
                "constraints": r.constraints,
                "cached_actions": r.cache_hits,
                "times": {
                    "total_s": r.times.total,
                    "task_s": r.times.task,
                    "motion_s": r.times.motion,
                    "integration_s": r.times.integration,
                },
                "events": r.events.iter().map(event_json).collect::<Vec<_>>(),
                "story": r.story(),
                "storyboards": storyboards,
            }))
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

//! `POST /api/arm`: the Panda on a MotionBenchMaker problem of the repository's fixtures
//! (`fixtures/arm/panda`), planned by piano-arm's specialised RRT-Connect or any
//! registered geometric planner, with the 3D player of piano-arm's
//! [`player_html`](piano_arm::draw::player_html) for the page to show.
//!
//! The numbers equal `piano plan fixtures/arm/panda/SET.json --problem N --planner P
//! --seed S --iterations K --json`: the same bundled robot, checker, resolution, valid
//! goals, seeded generator and counts, and the same f64 re-check of the path (a path the
//! scalar checker rejects is reported unsolved, as the CLI does).

use super::plan::{budget, param_texts};
use super::{ApiError, App, parse_body};
use crate::planners::{PlannerSetup, make_planner_with};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_arm::{
    ArmChecker, ArmModel, ArmRrtConnect, ArmRrtConnectParams, LANES, PANDA_RESOLUTION, ProblemSet,
};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{RealVectorSpace, StateSpace, seeded_rng};
use piano_sampling::{PlannerStatus, StopReason, Termination};
use serde::Deserialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

/// The problem files the view offers, by name, with their text (compiled in).
const SETS: [(&str, &str); 3] = [
    (
        "bookshelf_small",
        include_str!("../../../../fixtures/arm/panda/bookshelf_small.json"),
    ),
    (
        "box",
        include_str!("../../../../fixtures/arm/panda/box.json"),
    ),
    (
        "table_pick",
        include_str!("../../../../fixtures/arm/panda/table_pick.json"),
    ),
];
/// The bundled Panda's spherised URDF and SRDF (the CLI's `fixtures/arm/panda`).
const PANDA_URDF: &str = include_str!("../../../../fixtures/arm/panda/panda_spherized.urdf");
const PANDA_SRDF: &str = include_str!("../../../../fixtures/arm/panda/panda.srdf");
/// The name of piano-arm's specialised planner (as on the command line).
const ARM_RRT_CONNECT: &str = "arm-rrt-connect";
/// The most player frames one answer may hold.
pub(crate) const MAX_FRAMES: usize = 400;

/// An arm planning request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmRequest {
    /// The problem file: `bookshelf_small`, `box` or `table_pick`.
    #[serde(default = "bookshelf")]
    set: String,
    /// The problem's index in the file.
    #[serde(default = "one")]
    problem: u32,
    /// `arm-rrt-connect` or a registered geometric planner.
    #[serde(default = "arm_rrt_connect")]
    planner: String,
    /// The generator's seed.
    #[serde(default = "one_u64")]
    seed: u64,
    /// The iteration budget.
    iterations: Option<u64>,
    /// The time budget in seconds.
    time: Option<f64>,
    /// Planner parameters by name.
    #[serde(default)]
    params: BTreeMap<String, Value>,
    /// Frames of the 3D player (2 to [`MAX_FRAMES`]).
    #[serde(default = "seventy_two")]
    frames: usize,
}

fn bookshelf() -> String {
    "bookshelf_small".into()
}
fn one() -> u32 {
    1
}
fn one_u64() -> u64 {
    1
}
fn arm_rrt_connect() -> String {
    ARM_RRT_CONNECT.into()
}
fn seventy_two() -> usize {
    72
}

/// `GET /api/arm/problems`: the problem files and their problems' indices.
pub(crate) async fn problems() -> Result<Response, ApiError> {
    let mut out = Vec::new();
    for (name, text) in SETS {
        let set = parse_set(name, text)?;
        out.push(json!({
            "set": name,
            "robot": set.robot,
            "problems": set.problems.iter().map(|p| json!({
                "index": p.index,
                "valid": p.valid,
                "obstacles": p.obstacles.len(),
            })).collect::<Vec<_>>(),
        }));
    }
    Ok(axum::Json(
        json!({ "sets": out, "planners": [ARM_RRT_CONNECT, "rrt-connect", "rrt", "prm", "est"] }),
    )
    .into_response())
}

fn parse_set(name: &str, text: &str) -> Result<ProblemSet, ApiError> {
    ProblemSet::parse(text, &format!("fixtures/arm/panda/{name}.json")).map_err(|e| {
        ApiError::new(
            axum::http::StatusCode::INTERNAL_SERVER_ERROR,
            format!("the bundled problem file is broken: {e}"),
        )
    })
}

/// `POST /api/arm`.
pub(crate) async fn arm(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: ArmRequest = parse_body(body)?;
    let Some((_, text)) = SETS.iter().find(|(n, _)| *n == req.set) else {
        return Err(ApiError::bad(format!(
            "field set: unknown problem file {:?} (known: {})",
            req.set,
            SETS.map(|s| s.0).join(", ")
        )));
    };
    if !(2..=MAX_FRAMES).contains(&req.frames) {
        return Err(ApiError::bad(format!(
            "field frames: {} is outside 2..={MAX_FRAMES}",
            req.frames
        )));
    }
    let termination = budget(
        req.time,
        req.iterations,
        app.limits.time_s,
        app.limits.iterations,
    )?;
    let params = param_texts(&req.params)?;
    let set = parse_set(&req.set, text)?;
    let indices = set
        .problems
        .iter()
        .map(|p| p.index.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    if !set.problems.iter().any(|p| p.index == req.problem) {
        return Err(ApiError::bad(format!(
            "field problem: {} has no problem {}; its indices are {indices}",
            req.set, req.problem
        )));
    }
    let out = app
        .job(move |cancel| run(&set, &req, &params, termination.with_cancel(cancel)))
        .await?;
    Ok(axum::Json(out).into_response())
}

/// The status as `piano plan --json` names it.
fn status_name(status: PlannerStatus, stop: Option<StopReason>) -> &'static str {
    match status {
        PlannerStatus::ExactSolution => "exact_solution",
        PlannerStatus::ApproximateSolution => "approximate_solution",
        PlannerStatus::Timeout => stop.map_or("no_solution", StopReason::as_str),
        PlannerStatus::InvalidStart => "invalid_start",
        PlannerStatus::InvalidGoal => "invalid_goal",
    }
}

/// Invalid pieces of `path` under the f64 checker at `resolution` (an invalid start
/// counts one, each invalid segment one), as `piano plan` counts them.
fn invalid_pieces<const N: usize>(checker: &ArmChecker<N>, path: &[[f64; N]], r: f64) -> usize {
    let start = usize::from(path.first().is_some_and(|q| !checker.is_valid_f64(q)));
    start
        + path
            .windows(2)
            .filter(|w| !checker.check_motion_f64(&w[0], &w[1], r))
            .count()
}

fn run(
    set: &ProblemSet,
    req: &ArmRequest,
    params: &[(String, String)],
    mut termination: Termination,
) -> Result<Value, ApiError> {
    const N: usize = 7;
    let robot = |e: piano_arm::ArmError| {
        ApiError::new(
            axum::http::StatusCode::INTERNAL_SERVER_ERROR,
            format!("the bundled Panda: {e}"),
        )
    };
    let model = ArmModel::from_texts(
        (PANDA_URDF, "panda_spherized.urdf"),
        (PANDA_URDF, "panda_spherized.urdf"),
        Some((PANDA_SRDF, "panda.srdf")),
    )
    .map_err(robot)?;
    let bad = |e: piano_arm::ArmError| ApiError::bad(format!("problem {}: {e}", req.problem));
    set.check_robot(&model).map_err(bad)?;
    let problem = set
        .problems
        .iter()
        .find(|p| p.index == req.problem)
        .expect("checked by the handler");
    let checker = Arc::new(
        ArmChecker::<N>::new(model, set.environment(problem), PANDA_RESOLUTION).map_err(bad)?,
    );
    let space = checker.space();
    let start = problem.start::<N>().map_err(bad)?;
    let goals = problem.goals::<N>().map_err(bad)?;
    let ok = |q: &[f64; N]| checker.model().within_limits(q) && checker.is_valid_f64(q);
    let marked = if problem.valid {
        ""
    } else {
        " (the file marks this problem invalid)"
    };
    if !ok(&start) {
        return Err(ApiError::bad(format!(
            "field problem: {} #{}: the start is in collision or outside the joint limits{marked}",
            set.set, problem.index
        )));
    }
    let valid_goals: Vec<usize> = (0..goals.len()).filter(|&i| ok(&goals[i])).collect();
    if valid_goals.is_empty() {
        return Err(ApiError::bad(format!(
            "field problem: {} #{}: none of its {} goals is valid{marked}",
            set.set,
            problem.index,
            goals.len()
        )));
    }
    let mut rng = seeded_rng(req.seed);
    let (outcome, planner_name, time_s, counts) = if req.planner == ARM_RRT_CONNECT {
        let mut p = ArmRrtConnectParams::default();
        for (k, v) in params {
            match k.as_str() {
                "range" => {
                    p.range = v
                        .parse::<f64>()
                        .ok()
                        .filter(|r| r.is_finite() && *r > 0.0)
                        .ok_or_else(|| {
                            ApiError::bad(format!(
                                "field params.range: {v} is not a positive joint-space distance (radians)"
                            ))
                        })?
                }
                _ => {
                    return Err(ApiError::bad(format!(
                        "field params.{k}: {ARM_RRT_CONNECT} has one parameter, range"
                    )));
                }
            }
        }
        let goal_states: Vec<[f64; N]> = valid_goals.iter().map(|&i| goals[i]).collect();
        let mut planner = ArmRrtConnect::<N>::new(p);
        let clock = Instant::now();
        let outcome = planner.solve(&checker, &start, &goal_states, &mut termination, &mut rng);
        let time_s = clock.elapsed().as_secs_f64();
        let rake = checker.rake_counts();
        // The specialised planner checks states only in blocks of lanes.
        let counts = (rake.blocks * LANES as u64, rake.motions);
        (outcome, ARM_RRT_CONNECT.to_string(), time_s, counts)
    } else {
        let setup = PlannerSetup {
            params: params.to_vec(),
            sampler: None,
        };
        let mut planner = make_planner_with::<RealVectorSpace<N>>(&req.planner, &setup)
            .map_err(|e| {
                ApiError::bad(format!(
                    "field planner: {e}; for arms also {ARM_RRT_CONNECT} (piano-arm's specialised RRT-Connect)"
                ))
            })?;
        let si = Arc::new(checker.clone().space_information());
        let mut only_valid = problem.clone();
        only_valid.goals = valid_goals
            .iter()
            .map(|&i| problem.goals[i].clone())
            .collect();
        let planning: PlanningProblem<RealVectorSpace<N>> =
            only_valid.planning_problem(si).map_err(bad)?;
        let clock = Instant::now();
        let outcome = planner.solve(&planning, &mut termination, &mut rng);
        let time_s = clock.elapsed().as_secs_f64();
        let c = planning.si.counts();
        (
            outcome,
            planner.name().to_string(),
            time_s,
            (c.state_checks, c.motion_checks),
        )
    };
    let exact = outcome.status.is_exact();
    let stop = termination.stop_reason();
    let path = outcome.path.as_deref();
    let invalid = path.map(|p| invalid_pieces(&checker, p, PANDA_RESOLUTION));
    let invalid_4x = path.map(|p| invalid_pieces(&checker, p, 4.0 * PANDA_RESOLUTION));
    let solved = exact && invalid == Some(0);
    let goal_index = path
        .and_then(|p| p.last())
        .and_then(|end| goals.iter().position(|g| g == end));
    let length = path.map(|p| {
        p.windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .sum::<f64>()
            + 0.0
    });
    // The player: the path when there is one, else the start and the first valid goal.
    let shown: Vec<[f64; N]> = match path {
        Some(p) => p.to_vec(),
        None => vec![start, goals[valid_goals[0]]],
    };
    let options = piano_arm::draw::DrawOptions {
        title: format!(
            "{} #{}: {}",
            set.set,
            problem.index,
            if solved {
                format!("{planner_name}, length {:.3}", length.unwrap_or(0.0))
            } else {
                "no solution (start and goal)".to_string()
            }
        ),
        frames: req.frames,
        ..Default::default()
    };
    let player =
        piano_arm::draw::player_html(checker.model(), checker.environment(), &shown, &options)
            .map_err(robot)?;
    Ok(json!({
        "solved": solved,
        "status": status_name(outcome.status, stop),
        "stopped_by": stop.map(StopReason::as_str),
        "cancelled": stop == Some(StopReason::Cancelled),
        "planner": planner_name,
        "problem": format!("{} #{}", set.set, problem.index),
        "space": space.name(),
        "time_s": time_s,
        "path": path.map(|p| p.iter().map(|q| q.to_vec()).collect::<Vec<_>>()),
        "length": length,
        "collision_checks": counts.0,
        "motion_checks": counts.1,
        "iterations": outcome.stats.iterations,
        "graph_states": outcome.stats.graph_states,
        "seed": req.seed,
        "set": set.set,
        "index": problem.index,
        "robot": checker.model().name(),
        "goal_index": goal_index,
        "resolution": PANDA_RESOLUTION,
        "invalid_motions": invalid,
        "invalid_motions_4x": invalid_4x,
        "obstacles": checker.environment().obstacles.len(),
        "frames": req.frames,
        "player_html": player,
    }))
}

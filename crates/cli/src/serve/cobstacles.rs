//! `POST /api/cobstacles`: the C-obstacles `O ⊕ (−A(θ))` of a polygon robot translating
//! at a fixed heading among planar obstacles (piano-cspace's exact Minkowski sums), the
//! same pieces `piano cspace SCENE --theta θ` draws, and optionally whether one
//! translation `q` lies in them and whether the scene's own checker finds the robot
//! at `(q, θ)` in collision (the two agree: that is what a C-obstacle is).

use super::plan::read_scene;
use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_collision::scene::{Robot, SceneProblem, Workspace};
use piano_cspace::StateSpace;
use piano_cspace::cobstacle::translating_cobstacle;
use piano_geom::{Vec2, pose2};
use serde::Deserialize;
use serde_json::{Value, json};

/// Segments of a circle obstacle's polygon (as `piano cspace` draws it).
const CIRCLE_SEGMENTS: usize = 48;
/// The most obstacles one request may have (each sum is O(n + m) per convex pair).
const MAX_OBSTACLES: usize = 200;

/// A C-obstacle request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CobstacleRequest {
    /// The scene: space SE2, a polygon robot, planar obstacles.
    scene: Value,
    /// The robot's fixed heading in radians (default: the start's).
    theta: Option<f64>,
    /// A translation `[x, y]` to test.
    probe: Option<[f64; 2]>,
}

/// `POST /api/cobstacles`.
pub(crate) async fn cobstacles(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: CobstacleRequest = parse_body(body)?;
    if let Some(t) = req.theta
        && !(t.is_finite() && t.abs() <= 1e3)
    {
        return Err(ApiError::bad(format!(
            "field theta: {t} is not a finite angle within ±1000 rad"
        )));
    }
    if let Some(q) = req.probe
        && q.iter().any(|c| !c.is_finite())
    {
        return Err(ApiError::bad("field probe: coordinates must be finite"));
    }
    let scene = read_scene(&req.scene)?;
    let (Robot::Polygon(robot), Workspace::Planar(world)) = (scene.robot(), scene.workspace())
    else {
        return Err(ApiError::bad(
            "field scene.robot: C-obstacles are drawn for a polygon robot in a planar (SE2) scene",
        ));
    };
    if world.obstacles().len() > MAX_OBSTACLES {
        return Err(ApiError::bad(format!(
            "field scene.obstacles: {} obstacles is more than the playground's {MAX_OBSTACLES}",
            world.obstacles().len()
        )));
    }
    let (robot, world) = (robot.clone(), world.clone());
    let out = app
        .job(move |_| {
            let theta = req.theta.unwrap_or(scene.start()[2]);
            let shape = robot.polygon.transformed(&pose2(0.0, 0.0, theta));
            let xy = |v: &[Vec2]| v.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>();
            let mut obstacles = Vec::new();
            let mut sums = Vec::new();
            for (i, o) in world.obstacles().iter().enumerate() {
                let polygon = o.shape.to_polygon_approx(CIRCLE_SEGMENTS);
                let sum = translating_cobstacle(&shape, &polygon)
                    .map_err(|e| ApiError::bad(format!("field scene.obstacles[{i}]: {e}")))?;
                obstacles.push(xy(polygon.vertices()));
                sums.push(sum);
            }
            let probe = match req.probe {
                None => Value::Null,
                Some(q) => {
                    let at = Vec2::new(q[0], q[1]);
                    let inside = sums.iter().flatten().any(|p| p.contains(at));
                    let SceneProblem::SE2(problem) = scene
                        .problem()
                        .map_err(|e| ApiError::bad(format!("field {e}")))?
                    else {
                        return Err(ApiError::bad("field scene.space: expected SE2"));
                    };
                    let state = problem
                        .space()
                        .state_from_coordinates(&[q[0], q[1], theta])
                        .map_err(|e| ApiError::bad(format!("field probe: {e}")))?;
                    json!({
                        "at": q,
                        "in_cobstacle": inside,
                        "collides": !problem.si.checker().is_valid(&state),
                    })
                }
            };
            Ok(json!({
                "theta": theta,
                "robot": xy(shape.vertices()),
                "obstacles": obstacles,
                "cobstacles": sums
                    .iter()
                    .map(|sum| sum.iter().map(|p| xy(p.vertices())).collect::<Vec<_>>())
                    .collect::<Vec<_>>(),
                "probe": probe,
            }))
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

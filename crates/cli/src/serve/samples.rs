//! `POST /api/samples`: the valid-state samplers (uniform, Gaussian, bridge test,
//! obstacle-based, maximum clearance) drawn on a planar scene, as dots for the page.
//!
//! Each of `count` calls asks the sampler once, with one generator seeded by `seed`, as
//! PRM and EST ask theirs; a call that finds nothing within its attempts gives no dot, so
//! the answer says how many calls there were and how many states came back.

use super::plan::scene_of;
use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_collision::scene::SceneProblem;
use piano_cspace::{StateSpace, seeded_rng};
use piano_sampling::registry::sampler_by_name;
use piano_sampling::sampler::SAMPLER_NAMES;
use serde::Deserialize;
use serde_json::json;

/// The most sampler calls one request may make.
pub(crate) const MAX_SAMPLES: usize = 20_000;

/// A sampling request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SamplesRequest {
    /// The scene (space R2, a point or disc robot), as `/api/plan` takes it.
    scene: serde_json::Value,
    /// The sampler's name (see `piano_sampling::sampler::SAMPLER_NAMES`).
    sampler: String,
    /// How many times the sampler is asked.
    #[serde(default = "five_hundred")]
    count: usize,
    /// The generator's seed.
    #[serde(default)]
    seed: u64,
}

fn five_hundred() -> usize {
    500
}

/// `POST /api/samples`.
pub(crate) async fn samples(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: SamplesRequest = parse_body(body)?;
    if !(1..=MAX_SAMPLES).contains(&req.count) {
        return Err(ApiError::bad(format!(
            "field count: {} is outside 1..={MAX_SAMPLES}",
            req.count
        )));
    }
    if !SAMPLER_NAMES.contains(&req.sampler.as_str()) {
        return Err(ApiError::bad(format!(
            "field sampler: unknown sampler {:?} ({})",
            req.sampler,
            SAMPLER_NAMES.join(", ")
        )));
    }
    let scene = scene_of(&req.scene)?;
    let out = app
        .job(move |cancel| {
            let problem = scene
                .problem()
                .map_err(|e| ApiError::bad(format!("field {e}")))?;
            let SceneProblem::R2(problem) = problem else {
                return Err(ApiError::bad(
                    "field scene.space: the samplers are drawn in R2 scenes (a point or disc robot)",
                ));
            };
            let mut sampler = sampler_by_name(&req.sampler)
                .map_err(|e| ApiError::bad(format!("field sampler: {e}")))?;
            let mut rng = seeded_rng(req.seed);
            let space = problem.space();
            let mut points = Vec::new();
            for _ in 0..req.count {
                if cancel.load(std::sync::atomic::Ordering::Relaxed) {
                    break;
                }
                if let Some(s) = sampler.sample(&problem.si, &mut rng) {
                    points.push(space.coordinates(&s));
                }
            }
            let counts = problem.si.counts();
            Ok(json!({
                "sampler": req.sampler,
                "seed": req.seed,
                "calls": req.count,
                "returned": points.len(),
                "collision_checks": counts.state_checks,
                "points": points,
            }))
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

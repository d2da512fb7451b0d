//! `POST /api/curve`: the shortest Dubins or Reeds–Shepp path between two poses
//! (piano-kinodynamic's closed forms), with its word, length and sampled poses.

use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_cspace::Se2;
use piano_kinodynamic::{dubins, reeds_shepp};
use serde::Deserialize;
use serde_json::json;

/// The largest coordinate or radius accepted.
const MAX_COORD: f64 = 1e6;
/// The most sampled poses sent back.
const MAX_SAMPLES: usize = 10_000;

/// A curve request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CurveRequest {
    /// `dubins` (forwards only) or `reeds-shepp` (forwards and backwards).
    kind: String,
    /// The start pose `[x, y, theta]` (radians).
    from: [f64; 3],
    /// The goal pose.
    to: [f64; 3],
    /// The turning radius.
    radius: f64,
    /// How many poses to sample along the path (default 200).
    #[serde(default = "two_hundred")]
    samples: usize,
}

fn two_hundred() -> usize {
    200
}

/// `POST /api/curve`.
pub(crate) async fn curve(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: CurveRequest = parse_body(body)?;
    for (what, v) in [("from", req.from), ("to", req.to)] {
        if v.iter().any(|c| !c.is_finite() || c.abs() > MAX_COORD) {
            return Err(ApiError::bad(format!(
                "field {what}: coordinates must be finite and within ±{MAX_COORD:e}"
            )));
        }
    }
    if !(req.radius > 0.0 && req.radius <= MAX_COORD) {
        return Err(ApiError::bad(format!(
            "field radius: {} is outside (0, {MAX_COORD:e}]",
            req.radius
        )));
    }
    if !(2..=MAX_SAMPLES).contains(&req.samples) {
        return Err(ApiError::bad(format!(
            "field samples: {} is outside 2..={MAX_SAMPLES}",
            req.samples
        )));
    }
    let out = app
        .job(move |_| {
            let a = Se2::new(req.from[0], req.from[1], req.from[2]);
            let b = Se2::new(req.to[0], req.to[1], req.to[2]);
            let (length, word, sample): (f64, String, Box<dyn Fn(f64) -> Se2>) = match req
                .kind
                .as_str()
            {
                "dubins" => {
                    let p = dubins::shortest(&a, &b, req.radius);
                    (
                        p.length(),
                        format!("{:?}", p.word),
                        Box::new(move |s| p.sample(s)),
                    )
                }
                "reeds-shepp" => {
                    let p = reeds_shepp::shortest(&a, &b, req.radius);
                    let word = p
                        .word
                        .pieces()
                        .iter()
                        .map(|(piece, l)| format!("{piece:?}{}", if *l < 0.0 { "-" } else { "+" }))
                        .collect::<Vec<_>>()
                        .join(" ");
                    (p.length(), word, Box::new(move |s| p.sample(s)))
                }
                other => {
                    return Err(ApiError::bad(format!(
                        "field kind: unknown curve {other:?} (dubins, reeds-shepp)"
                    )));
                }
            };
            let n = req.samples;
            let poses: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let q = sample(length * i as f64 / (n - 1) as f64);
                    [q.x, q.y, q.theta]
                })
                .collect();
            Ok(json!({ "kind": req.kind, "length": length, "word": word, "poses": poses }))
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

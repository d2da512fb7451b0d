//! `piano serve`: the browser playground — a single-page app and a JSON API over the
//! library crates, on axum and tokio.
//!
//! The page's assets (`crates/cli/assets/playground/`) are compiled into the binary, so
//! the server needs nothing but itself. The API calls the library crates directly
//! (piano-search's grid searches and D* Lite, the planner registries and samplers of
//! piano-sampling and piano-optimal, piano-cspace's Minkowski C-obstacles,
//! piano-kinodynamic's planners and its Dubins and Reeds–Shepp curves, piano-arm's Panda
//! and its 3D player, piano-learn's learned samplers, piano-tamp's loop) and answers with the
//! same numbers `piano … --json` prints for the same world and seed, plus the traces the
//! page animates (expansion order, the planner's graph).
//!
//! # Budgets
//! Every request is bounded by the server, whatever it asks for ([`Limits`]): the body
//! size (413 beyond it), the planner's time and iteration budget and the world's size
//! (400 with the field named), and the number of planning jobs held at once (running
//! plus waiting; 503 with a message when full). Work runs on tokio's blocking pool, at
//! most [`Limits::running`] jobs at a time; a job whose client goes away is cancelled
//! through its termination condition's cancel flag. Requests share no state: each
//! builds its own world, planner and generator from its body.
//!
//! ```no_run
//! # async fn run() -> std::io::Result<()> {
//! let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await?;
//! println!("listening on http://{}", listener.local_addr()?);
//! piano_cli::serve::serve(listener, piano_cli::serve::Limits::default()).await
//! # }
//! ```

mod arm;
mod assets;
mod bug;
mod cobstacles;
mod curves;
mod grid;
mod kino;
mod learn;
mod mdp;
mod plan;
mod samples;
mod stream;
mod tamp;

use axum::Router;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::de::DeserializeOwned;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;
use tokio::sync::Semaphore;

/// What the server allows one request and all of them together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The largest request body, in bytes (413 beyond it).
    pub body_bytes: usize,
    /// The longest planner time budget a request may ask for, in seconds.
    pub time_s: f64,
    /// The most planner iterations a request may ask for.
    pub iterations: u64,
    /// Planning jobs running at once (the rest wait their turn).
    pub running: usize,
    /// Planning jobs held at once, running or waiting; beyond it: 503.
    pub held: usize,
    /// How long a job may wait for a free worker before the server gives up (503).
    pub queue_wait_s: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            body_bytes: 4 << 20,
            time_s: 10.0,
            iterations: 1_000_000,
            running: std::thread::available_parallelism().map_or(2, |n| n.get()),
            held: 64,
            queue_wait_s: 30.0,
        }
    }
}

/// The server's shared state: its limits and its job counters (no user data).
#[derive(Clone)]
struct App {
    limits: Limits,
    workers: Arc<Semaphore>,
    held: Arc<AtomicUsize>,
}

/// The router of the playground: the page, its assets and the API.
pub fn router(limits: Limits) -> Router {
    let app = App {
        limits,
        workers: Arc::new(Semaphore::new(limits.running.max(1))),
        held: Arc::new(AtomicUsize::new(0)),
    };
    Router::new()
        .route("/", get(assets::index))
        .route("/assets/{name}", get(assets::asset))
        .route("/api/health", get(health))
        .route("/api/limits", get(limits_of))
        .route("/api/maps", get(grid::maps))
        .route("/api/maps/{name}", get(grid::map))
        .route("/api/planners", get(plan::planners))
        .route("/api/grid", post(grid::search))
        .route("/api/plan", post(plan::plan))
        .route("/api/plan/stream", post(plan::plan_stream))
        .route("/api/curve", post(curves::curve))
        .route("/api/cspace", post(plan::cspace))
        .route("/api/cobstacles", post(cobstacles::cobstacles))
        .route("/api/samples", post(samples::samples))
        .route("/api/kino", post(kino::kino))
        .route("/api/arm", post(arm::arm))
        .route("/api/arm/problems", get(arm::problems))
        .route("/api/learn", post(learn::learn))
        .route("/api/learn/problems", get(learn::problems))
        .route("/api/tamp", post(tamp::tamp))
        .route("/api/tamp/examples", get(tamp::examples))
        .route("/api/bug", post(bug::bug))
        .route("/api/mdp", post(mdp::mdp))
        .route("/api/mdp/worlds", get(mdp::worlds))
        .route("/api/pomdp", post(mdp::pomdp))
        .route("/api/pomdp/models", get(mdp::pomdp_models))
        .fallback(not_found)
        .layer(DefaultBodyLimit::max(limits.body_bytes))
        .with_state(app)
}

/// Serves the playground on `listener` until the process ends.
///
/// # Errors
/// The listener's IO errors.
pub async fn serve(listener: tokio::net::TcpListener, limits: Limits) -> std::io::Result<()> {
    axum::serve(listener, router(limits)).await
}

async fn health() -> &'static str {
    "ok"
}

async fn limits_of(State(app): State<App>) -> Response {
    let l = app.limits;
    axum::Json(serde_json::json!({
        "body_bytes": l.body_bytes,
        "time_s": l.time_s,
        "iterations": l.iterations,
        "running": l.running,
        "held": l.held,
        "grid_cells": grid::MAX_GRID_CELLS,
        "mdp_cells": mdp::MAX_MDP_CELLS,
        "samples": samples::MAX_SAMPLES,
        "arm_frames": arm::MAX_FRAMES,
        "learn_draws": learn::MAX_DRAWS,
        "tamp_steps": tamp::MAX_STEPS,
        "tamp_plans": tamp::MAX_PLANS,
    }))
    .into_response()
}

async fn not_found() -> ApiError {
    ApiError::new(StatusCode::NOT_FOUND, "no such page or endpoint")
}

/// An error answer: a status and a message, sent as `{"error": message}`.
#[derive(Debug)]
pub(crate) struct ApiError {
    status: StatusCode,
    pub(crate) message: String,
}

impl ApiError {
    pub(crate) fn new(status: StatusCode, message: impl Into<String>) -> Self {
        Self {
            status,
            message: piano_cspace::text::cap_tokens(&message.into()),
        }
    }

    /// 400: the request is wrong (the message says how).
    pub(crate) fn bad(message: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, message)
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = serde_json::json!({ "error": self.message }).to_string();
        (
            self.status,
            [(header::CONTENT_TYPE, "application/json")],
            body,
        )
            .into_response()
    }
}

/// The body as a `T`: a syntax or type error is a 400 naming the field and position; a
/// body over the limit a 413.
pub(crate) fn parse_body<T: DeserializeOwned>(
    body: Result<Bytes, BytesRejection>,
) -> Result<T, ApiError> {
    let bytes = body.map_err(|e| {
        let status = e.status();
        let message = if status == StatusCode::PAYLOAD_TOO_LARGE {
            "request body too large (see /api/limits for the largest accepted)".to_string()
        } else {
            format!("cannot read the request body: {e}")
        };
        ApiError::new(status, message)
    })?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| ApiError::bad(format!("request body is not UTF-8: {e}")))?;
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if path.is_empty() || path == "." || path == "?" {
            ApiError::bad(format!("bad JSON request: {inner}"))
        } else {
            ApiError::bad(format!("bad JSON request: field {path}: {inner}"))
        }
    })
}

/// Releases a held job and cancels its work when the request ends (answered, or dropped
/// because the client went away).
pub(crate) struct Held {
    held: Arc<AtomicUsize>,
    /// Set when the request ends; the job's termination condition watches it.
    pub(crate) cancel: Arc<AtomicBool>,
}

impl Drop for Held {
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
        self.held.fetch_sub(1, Ordering::AcqRel);
    }
}

impl App {
    /// Counts a new job in, or 503 when the server holds its most jobs already. The job
    /// stays held (and uncancelled) until the returned guard is dropped.
    pub(crate) fn admit(&self) -> Result<Held, ApiError> {
        let before = self.held.fetch_add(1, Ordering::AcqRel);
        let held = Held {
            held: self.held.clone(),
            cancel: Arc::new(AtomicBool::new(false)),
        };
        if before >= self.limits.held {
            return Err(ApiError::new(
                StatusCode::SERVICE_UNAVAILABLE,
                format!(
                    "server busy: it holds its most planning jobs ({}); try again shortly",
                    self.limits.held
                ),
            ));
        }
        Ok(held)
    }

    /// Runs `work` on the blocking pool once a worker is free, handing it `cancel`. 503
    /// when no worker frees up in time.
    pub(crate) async fn run_blocking<T: Send + 'static>(
        &self,
        cancel: Arc<AtomicBool>,
        work: impl FnOnce(Arc<AtomicBool>) -> Result<T, ApiError> + Send + 'static,
    ) -> Result<T, ApiError> {
        let wait = Duration::from_secs_f64(self.limits.queue_wait_s);
        let permit = match tokio::time::timeout(wait, self.workers.clone().acquire_owned()).await {
            Ok(Ok(p)) => p,
            _ => {
                return Err(ApiError::new(
                    StatusCode::SERVICE_UNAVAILABLE,
                    "server busy: no worker became free in time; try again shortly",
                ));
            }
        };
        let handle = tokio::task::spawn_blocking(move || {
            let _permit = permit;
            work(cancel)
        });
        match handle.await {
            Ok(r) => r,
            Err(e) => Err(ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("the job failed: {e}"),
            )),
        }
    }

    /// Runs `work` on the blocking pool once a worker is free, with a cancel flag that is
    /// set when the request goes away. 503 when the server holds its most jobs already or
    /// no worker frees up in time.
    async fn job<T: Send + 'static>(
        &self,
        work: impl FnOnce(Arc<AtomicBool>) -> Result<T, ApiError> + Send + 'static,
    ) -> Result<T, ApiError> {
        let held = self.admit()?;
        self.run_blocking(held.cancel.clone(), work).await
    }
}

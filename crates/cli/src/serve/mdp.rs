//! `POST /api/mdp`: value iteration on a grid world sent in piano's MDP JSON format,
//! sweep by sweep (values and greedy policy after every sweep); `POST /api/pomdp`: an
//! offline POMDP solver on a bundled Cassandra model (or one sent as text), with its
//! bounds over the iterations, its α-vectors, a Monte Carlo estimate and one simulated
//! episode's beliefs; `GET /api/pomdp/models`: the bundled models.
//!
//! The numbers equal `piano mdp FILE --json` and `piano pomdp FILE --solver S
//! --iterations N --simulate RUNS --steps K --seed SEED --json` on the same model.

use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::response::{IntoResponse, Response};
use piano_cspace::Rng;
use piano_uncertainty::Budget;
use piano_uncertainty::mdp::{
    Cell, MdpModel, ValueIterationParams, parse_mdp_json, value_iteration,
};
use piano_uncertainty::pomdp::registry::{SolverKind, SolverSettings, find_solver, solve_by_name};
use piano_uncertainty::pomdp::{
    AlphaController, Belief, Controller, ModelOptions, Pomdp, SimulationParams, parse_pomdp,
    simulate,
};
use serde::Deserialize;
use serde_json::{Value, json};
use std::time::Instant;

/// The most cells of a playground grid world (a 64 × 64 world).
pub(crate) const MAX_MDP_CELLS: usize = 4096;
/// The most sweeps value iteration may run.
const MAX_SWEEPS: usize = 100_000;
/// The most values (sweeps × states) of the sweep-by-sweep history sent back; later
/// sweeps are left out of it (the final values are always sent).
const MAX_HISTORY_VALUES: usize = 2_000_000;

/// A value-iteration request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MdpRequest {
    /// The model as an MDP file's JSON (`discount` and `grid`; docs/uncertainty).
    model: Value,
    /// Target accuracy ε (as `piano mdp --epsilon`).
    #[serde(default = "epsilon")]
    epsilon: f64,
    /// The most sweeps (as `piano mdp --iterations`).
    iterations: Option<usize>,
}

fn epsilon() -> f64 {
    ValueIterationParams::default().epsilon
}

/// `POST /api/mdp`.
pub(crate) async fn mdp(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: MdpRequest = parse_body(body)?;
    if !(req.epsilon.is_finite() && req.epsilon > 0.0) {
        return Err(ApiError::bad(format!(
            "field epsilon: {} is not a finite number above 0",
            req.epsilon
        )));
    }
    if let Some(n) = req.iterations
        && !(1..=MAX_SWEEPS).contains(&n)
    {
        return Err(ApiError::bad(format!(
            "field iterations: {n} is outside 1..={MAX_SWEEPS}"
        )));
    }
    let out = app.job(move |_| run_mdp(&req)).await?;
    Ok(axum::Json(out).into_response())
}

fn run_mdp(req: &MdpRequest) -> Result<Value, ApiError> {
    if req.model.get("grid").is_none() {
        return Err(ApiError::bad(
            "field model.grid: the playground draws grid worlds (give `grid` with its rows)",
        ));
    }
    // Refuse a huge world before building its MDP.
    let rows = req.model["grid"]["rows"].as_array().map_or(0, Vec::len);
    let width = req.model["grid"]["rows"][0]
        .as_str()
        .map_or(0, |r| r.chars().count());
    if rows.saturating_mul(width) > MAX_MDP_CELLS {
        return Err(ApiError::bad(format!(
            "field model.grid.rows: {width} x {rows} cells is more than the playground's {MAX_MDP_CELLS}"
        )));
    }
    let model = parse_mdp_json(&req.model.to_string(), "model")
        .map_err(|e| ApiError::bad(format!("field {e}")))?;
    let MdpModel::Grid(grid, gm) = &model else {
        return Err(ApiError::bad("field model: not a grid world"));
    };
    let mdp = &gm.mdp;
    let params = ValueIterationParams {
        epsilon: req.epsilon,
        max_iterations: req
            .iterations
            .unwrap_or(ValueIterationParams::default().max_iterations),
    };
    let t0 = Instant::now();
    let solution = value_iteration(mdp, &params);
    let time_s = t0.elapsed().as_secs_f64();
    if solution.values.iter().any(|v| !v.is_finite()) || !solution.residual.is_finite() {
        return Err(ApiError::bad(
            "field model: the values overflow to infinity (rewards too large for floating point); scale the rewards down",
        ));
    }
    // The sweeps again, one at a time, for the page to play: the same synchronous
    // Bellman backups value iteration makes (`Mdp::backup` on the previous sweep's
    // values), so sweep k's values are those of value iteration stopped after k sweeps.
    let n = mdp.num_states();
    let kept = solution
        .iterations
        .min(MAX_HISTORY_VALUES / n.max(1))
        .max(1);
    let mut sweeps = Vec::with_capacity(kept);
    let mut v = vec![0.0; n];
    for _ in 0..kept {
        let next: Vec<f64> = (0..n).map(|s| mdp.backup(s, &v).0).collect();
        let residual = next
            .iter()
            .zip(&v)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        v = next;
        sweeps.push(json!({
            "values": v,
            "policy": mdp.greedy_policy(&v),
            "residual": residual,
        }));
    }
    let actions = mdp.action_names();
    let cells: Vec<Value> = grid
        .cells
        .iter()
        .zip(&gm.state_of_cell)
        .map(|(c, s)| match c {
            Cell::Free => json!({ "kind": "free", "state": s }),
            Cell::Wall => json!({ "kind": "wall" }),
            Cell::Terminal(r) => json!({ "kind": "terminal", "state": s, "reward": r }),
        })
        .collect();
    Ok(json!({
        "width": grid.width,
        "height": grid.height,
        "start": grid.start.map(|(c, r)| [c, r]),
        "cells": cells,
        "states": mdp.state_names(),
        "actions": actions,
        "discount": mdp.discount(),
        "values": solution.values,
        "policy": solution.policy.iter().map(|a| a.map(|a| actions[a].as_str())).collect::<Vec<_>>(),
        "iterations": solution.iterations,
        "converged": solution.converged,
        "residual": solution.residual,
        "value_error_bound": solution.value_error_bound,
        "policy_loss_bound": solution.policy_loss_bound,
        "time_s": time_s,
        "sweeps": sweeps,
        "sweeps_truncated": kept < solution.iterations,
    }))
}

/// The grid worlds of `fixtures/mdp` the page offers (name, file text).
const WORLDS: [(&str, &str); 2] = [
    (
        "russell_norvig_4x3",
        include_str!("../../../../fixtures/mdp/russell_norvig_4x3.mdp.json"),
    ),
    (
        "maze_slip",
        include_str!("../../../../fixtures/mdp/maze_slip.mdp.json"),
    ),
];

/// `GET /api/mdp/worlds`: the bundled grid worlds, each `{name, file, model}`.
pub(crate) async fn worlds() -> Response {
    let list: Vec<Value> = WORLDS
        .iter()
        .map(|(name, text)| {
            json!({
                "name": name,
                "file": format!("fixtures/mdp/{name}.mdp.json"),
                "model": serde_json::from_str::<Value>(text).ok(),
            })
        })
        .collect();
    axum::Json(Value::Array(list)).into_response()
}

/// The Cassandra models of `fixtures/pomdp` the page offers (name, text).
const POMDPS: [(&str, &str); 7] = [
    (
        "tiger",
        include_str!("../../../../fixtures/pomdp/tiger.95.POMDP"),
    ),
    (
        "paint",
        include_str!("../../../../fixtures/pomdp/paint.95.POMDP"),
    ),
    (
        "shuttle",
        include_str!("../../../../fixtures/pomdp/shuttle.95.POMDP"),
    ),
    (
        "cheese",
        include_str!("../../../../fixtures/pomdp/cheese.95.POMDP"),
    ),
    (
        "4x3",
        include_str!("../../../../fixtures/pomdp/4x3.95.POMDP"),
    ),
    (
        "network",
        include_str!("../../../../fixtures/pomdp/network.POMDP"),
    ),
    (
        "stand-tiger",
        include_str!("../../../../fixtures/pomdp/stand-tiger.95.POMDP"),
    ),
];

/// The fixture file of a bundled model.
fn pomdp_file(name: &str) -> String {
    match name {
        "network" => "fixtures/pomdp/network.POMDP".into(),
        _ => format!("fixtures/pomdp/{name}.95.POMDP"),
    }
}

/// The most simulated episodes and steps per episode.
const MAX_RUNS: usize = 10_000;
const MAX_STEPS: usize = 1_000;
/// The most α-vector entries sent back (the count is always exact).
const MAX_ALPHA_VALUES: usize = 200_000;

/// A POMDP request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PomdpRequest {
    /// A bundled model's name (see `GET /api/pomdp/models`).
    model: Option<String>,
    /// Or the model's text in Cassandra's format.
    text: Option<String>,
    /// An offline solver: qmdp, fib, blind, pbvi, perseus, sarsop.
    #[serde(default = "sarsop")]
    solver: String,
    /// The iteration cap, in the solver's unit.
    iterations: Option<usize>,
    /// The time limit in seconds (the server's budget when none is given).
    time: Option<f64>,
    /// sarsop: stop at this gap at the initial belief.
    #[serde(default = "target_gap")]
    target_gap: f64,
    /// Seed of the solver's sampling and of the simulation.
    #[serde(default = "one")]
    seed: u64,
    /// Simulated episodes (0: none; the first is also recorded step by step).
    #[serde(default = "hundred")]
    runs: usize,
    /// Steps per episode.
    #[serde(default = "twenty")]
    steps: usize,
}

fn sarsop() -> String {
    "sarsop".into()
}
fn target_gap() -> f64 {
    SolverSettings::default().target_gap
}
fn one() -> u64 {
    1
}
fn hundred() -> usize {
    100
}
fn twenty() -> usize {
    20
}

/// `GET /api/pomdp/models`: the bundled models with their sizes.
pub(crate) async fn pomdp_models() -> Response {
    let list: Vec<Value> = POMDPS
        .iter()
        .map(|(name, text)| {
            let p = parse_pomdp(text, name, &ModelOptions::default()).ok();
            json!({
                "name": name,
                "file": pomdp_file(name),
                "states": p.as_ref().map(Pomdp::num_states),
                "actions": p.as_ref().map(Pomdp::num_actions),
                "observations": p.as_ref().map(Pomdp::num_observations),
            })
        })
        .collect();
    axum::Json(Value::Array(list)).into_response()
}

/// `POST /api/pomdp`.
pub(crate) async fn pomdp(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: PomdpRequest = parse_body(body)?;
    let max_time = app.limits.time_s;
    if let Some(t) = req.time
        && !(t > 0.0 && t <= max_time)
    {
        return Err(ApiError::bad(format!(
            "field time: {t} s is outside (0, {max_time}] (the server's time budget)"
        )));
    }
    let max_iterations = usize::try_from(app.limits.iterations).unwrap_or(usize::MAX);
    if let Some(n) = req.iterations
        && !(1..=max_iterations).contains(&n)
    {
        return Err(ApiError::bad(format!(
            "field iterations: {n} is outside 1..={max_iterations} (the server's budget)"
        )));
    }
    if req.runs > MAX_RUNS {
        return Err(ApiError::bad(format!(
            "field runs: {} is outside 0..={MAX_RUNS}",
            req.runs
        )));
    }
    if !(1..=MAX_STEPS).contains(&req.steps) {
        return Err(ApiError::bad(format!(
            "field steps: {} is outside 1..={MAX_STEPS}",
            req.steps
        )));
    }
    match find_solver(&req.solver) {
        Some(s) if s.kind == SolverKind::Offline => {}
        Some(s) => {
            return Err(ApiError::bad(format!(
                "field solver: {} plans online; the playground shows the offline solvers' bounds",
                s.name
            )));
        }
        None => {
            return Err(ApiError::bad(format!(
                "field solver: unknown POMDP solver {:?} (qmdp, fib, blind, pbvi, perseus, sarsop)",
                req.solver
            )));
        }
    }
    let out = app.job(move |_| run_pomdp(&req, max_time)).await?;
    Ok(axum::Json(out).into_response())
}

/// Follows a policy like [`AlphaController`] and records the first episode: the belief
/// after every step, with the action and the observation.
struct Recorder<'p> {
    inner: AlphaController<'p>,
    episodes: usize,
    steps: Vec<Value>,
    states: usize,
}

impl Recorder<'_> {
    fn belief(&self, b: &Belief) -> Vec<f64> {
        b.to_dense(self.states)
    }
}

impl Controller for Recorder<'_> {
    fn reset(&mut self, pomdp: &Pomdp) {
        self.inner.reset(pomdp);
        self.episodes += 1;
    }
    fn act<R: Rng + ?Sized>(&mut self, pomdp: &Pomdp, rng: &mut R) -> usize {
        self.inner.act(pomdp, rng)
    }
    fn observe(&mut self, pomdp: &Pomdp, action: usize, observation: usize) {
        self.inner.observe(pomdp, action, observation);
        if self.episodes == 1 {
            let belief = self.belief(self.inner.belief());
            self.steps.push(json!({
                "action": pomdp.action_names()[action],
                "observation": pomdp.observation_names()[observation],
                "belief": belief,
            }));
        }
    }
}

fn run_pomdp(req: &PomdpRequest, max_time: f64) -> Result<Value, ApiError> {
    let (name, text) = match (&req.model, &req.text) {
        (Some(m), None) => match POMDPS.iter().find(|(n, _)| n == m) {
            Some((n, t)) => (n.to_string(), t.to_string()),
            None => {
                return Err(ApiError::bad(format!(
                    "field model: no bundled model {m:?} (there are {})",
                    POMDPS.map(|p| p.0).join(", ")
                )));
            }
        },
        (None, Some(t)) => ("text".to_string(), t.clone()),
        _ => {
            return Err(ApiError::bad(
                "field model: give either model (a bundled name) or text (Cassandra's format)",
            ));
        }
    };
    let pomdp = parse_pomdp(&text, &name, &ModelOptions::default()).map_err(|e| {
        ApiError::bad(format!(
            "field {}: {e}",
            if req.text.is_some() { "text" } else { "model" }
        ))
    })?;
    let settings = SolverSettings {
        budget: Budget {
            time_limit_s: Some(req.time.unwrap_or(max_time)),
            max_iterations: req.iterations,
            clock: None,
        },
        target_gap: req.target_gap,
        seed: req.seed,
    };
    let solution =
        solve_by_name(&req.solver, &pomdp, &settings).map_err(|e| ApiError::bad(e.to_string()))?;
    // As `piano pomdp`: dominated vectors go before the policy acts.
    let mut policy = solution.policy;
    let pruned = policy.prune_dominated();
    let (estimate, episode) = if req.runs > 0 && !policy.vectors.is_empty() {
        let mut recorder = Recorder {
            inner: AlphaController::new(&pomdp, &policy),
            episodes: 0,
            steps: Vec::new(),
            states: pomdp.num_states(),
        };
        let e = simulate(
            &pomdp,
            &mut recorder,
            &SimulationParams {
                runs: req.runs,
                steps: req.steps,
                seed: req.seed,
            },
        );
        let first = e.returns.first().copied();
        (
            json!({ "mean": e.mean, "ci95": e.ci95, "runs": e.runs, "steps": e.steps, "first_return": first }),
            recorder.steps,
        )
    } else {
        (Value::Null, Vec::new())
    };
    let states = pomdp.num_states();
    let keep = (MAX_ALPHA_VALUES / states.max(1)).min(policy.vectors.len());
    let actions = pomdp.action_names();
    Ok(json!({
        "model": name,
        "states": pomdp.state_names(),
        "actions": actions,
        "observations": pomdp.observation_names(),
        "discount": pomdp.discount(),
        "initial_belief": pomdp.initial_belief().to_dense(states),
        "solver": solution.solver,
        "lower_bound": solution.lower_bound,
        "upper_bound": solution.upper_bound,
        "iterations": solution.iterations,
        "converged": solution.converged,
        "time_s": solution.time_s,
        "vectors": policy.vectors.len(),
        "pruned": pruned,
        "alpha": policy.vectors.iter().take(keep).map(|a| json!({
            "action": actions[a.action], "values": a.values,
        })).collect::<Vec<_>>(),
        "alpha_truncated": keep < policy.vectors.len(),
        "bound_history": solution.trace.iter().map(|t| json!({
            "time_s": t.time_s, "iterations": t.iterations, "lower": t.lower_bound, "upper": t.upper_bound,
        })).collect::<Vec<_>>(),
        "simulated": estimate,
        "episode": episode,
    }))
}

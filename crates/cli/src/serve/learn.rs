//! `POST /api/learn`: a learned sampling density (piano-learn) on a test problem of the
//! planar narrow-passage family (`fixtures/learn/passages_test.json`), beside uniform
//! samples, and RRT-Connect planning with each.
//!
//! The experience database is `piano learn collect fixtures/learn/passages_train.json`'s
//! with its defaults (RRT-Connect, 100 000 iterations, base seed 1), built once per
//! server (it depends on nothing a request sends) and read back from its JSON as the CLI
//! reads its file. The planning numbers equal the runs of `piano learn eval
//! fixtures/learn/passages_test.json --db DB --problems K --samplers uniform,SAMPLER
//! --bias λ --seeds S --iterations N --json` whose seed is S (the CLI runs seeds 1..=S).

use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use piano_cspace::{StateSpace, seeded_rng};
use piano_learn::eval::{EvalParams, PlannerKind, SamplerKind, evaluate, sampler_for};
use piano_learn::sampler::LocalIndex;
use piano_learn::{CollectParams, ExperienceDb, MixtureSampler, collect, plane};
use piano_sampling::nn::default_nearest;
use piano_sampling::{Planner, RrtConnect, Termination};
use serde::Deserialize;
use serde_json::{Value, json};
use std::sync::OnceLock;

const TRAIN: &str = include_str!("../../../../fixtures/learn/passages_train.json");
const TEST: &str = include_str!("../../../../fixtures/learn/passages_test.json");
/// The most draws one request may ask for (of each sampler).
pub(crate) const MAX_DRAWS: usize = 20_000;
/// Cells per side of the density's histogram.
const CELLS: usize = 50;

/// A learning request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LearnRequest {
    /// The test problem's index (1 to 10).
    #[serde(default = "one_u32")]
    problem: u32,
    /// The learned sampler: `local` (local primitives) or `experience` (whole
    /// experiences).
    #[serde(default = "local")]
    sampler: String,
    /// λ: the probability of drawing from the learned mixture.
    #[serde(default = "half")]
    bias: f64,
    /// Draws of each sampler shown.
    #[serde(default = "four_thousand")]
    draws: usize,
    /// The seed of the draws and of the planning runs.
    #[serde(default = "one")]
    seed: u64,
    /// RRT-Connect's iteration budget per run.
    #[serde(default = "hundred_thousand")]
    iterations: u64,
}

fn one_u32() -> u32 {
    1
}
fn one() -> u64 {
    1
}
fn local() -> String {
    "local".into()
}
fn half() -> f64 {
    piano_learn::DEFAULT_BIAS
}
fn four_thousand() -> usize {
    4000
}
fn hundred_thousand() -> u64 {
    100_000
}

fn family(text: &str, file: &str) -> Result<plane::PlaneFamily, ApiError> {
    plane::PlaneFamily::parse(text, file).map_err(|e| {
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("the bundled family is broken: {e}"),
        )
    })
}

/// The training database, as `piano learn collect` writes it and `piano learn eval`
/// reads it back.
fn database() -> Result<&'static ExperienceDb, ApiError> {
    static DB: OnceLock<Result<ExperienceDb, String>> = OnceLock::new();
    DB.get_or_init(|| {
        let train = family(TRAIN, "fixtures/learn/passages_train.json").map_err(|e| e.message)?;
        let tasks: Vec<_> = train
            .problems
            .iter()
            .map(|p| plane::task(p, "passages_train"))
            .collect();
        let mut db = ExperienceDb::new("point2d", 2, plane::PARAMS);
        collect(&mut db, &tasks, &CollectParams::default());
        ExperienceDb::parse(&(db.to_json() + "\n"), "the training database")
            .map_err(|e| e.to_string())
    })
    .as_ref()
    .map_err(|e| ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, e.clone()))
}

/// `GET /api/learn/problems`: the test problems (index, start, goal, the gap).
pub(crate) async fn problems() -> Result<Response, ApiError> {
    let test = family(TEST, "fixtures/learn/passages_test.json")?;
    Ok(axum::Json(json!({
        "family": "passages_test",
        "problems": test.problems.iter().map(|p| json!({
            "index": p.index, "start": p.start, "goal": p.goal, "rects": p.rects.len(),
        })).collect::<Vec<_>>(),
    }))
    .into_response())
}

fn r4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// `POST /api/learn`.
pub(crate) async fn learn(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: LearnRequest = parse_body(body)?;
    let kind = match req.sampler.as_str() {
        "local" => SamplerKind::Local,
        "experience" => SamplerKind::Experience,
        other => {
            return Err(ApiError::bad(format!(
                "field sampler: {other:?} is not a learned sampler (local, experience)"
            )));
        }
    };
    if !(0.0..=1.0).contains(&req.bias) {
        return Err(ApiError::bad(format!(
            "field bias: {} is outside [0, 1]",
            req.bias
        )));
    }
    if !(1..=MAX_DRAWS).contains(&req.draws) {
        return Err(ApiError::bad(format!(
            "field draws: {} is outside 1..={MAX_DRAWS}",
            req.draws
        )));
    }
    if !(1..=app.limits.iterations).contains(&req.iterations) {
        return Err(ApiError::bad(format!(
            "field iterations: {} is outside 1..={} (the server's budget)",
            req.iterations, app.limits.iterations
        )));
    }
    let test = family(TEST, "fixtures/learn/passages_test.json")?;
    let Some(problem) = test
        .problems
        .iter()
        .find(|p| p.index == req.problem)
        .cloned()
    else {
        return Err(ApiError::bad(format!(
            "field problem: passages_test has no problem {}; its indices are 1..={}",
            req.problem,
            test.problems.len()
        )));
    };
    let out = app
        .job(move |_cancel| {
            let db = database()?;
            let task = plane::task(&problem, "passages_test");
            let space = task.si.space();
            let index = LocalIndex::<2>::build(db, task.frame);
            // The learned sampler's centres, as sampler_for retrieves them.
            let centres = match kind {
                SamplerKind::Local => index.retrieve(&task.workspace, Some(space)),
                _ => {
                    piano_learn::sampler::experience_centres::<2>(
                        db,
                        &task.start,
                        &task.goals,
                        &task.workspace,
                    )
                    .0
                }
            };
            let mixture = MixtureSampler {
                centres: centres.clone(),
                sigma: db.params.sigma,
                bias: req.bias,
                valid_only: false,
                label: kind.name(),
            };
            let mut rng = seeded_rng(req.seed);
            let learned: Vec<[f64; 2]> = (0..req.draws).map(|_| mixture.draw(space, &mut rng)).collect();
            let mut rng = seeded_rng(req.seed);
            let uniform: Vec<[f64; 2]> = (0..req.draws).map(|_| space.sample_uniform(&mut rng)).collect();
            let bins = |dots: &[[f64; 2]]| {
                let mut b = vec![0u32; CELLS * CELLS];
                for q in dots {
                    let i = ((q[0] * CELLS as f64) as usize).min(CELLS - 1);
                    let j = ((q[1] * CELLS as f64) as usize).min(CELLS - 1);
                    b[j * CELLS + i] += 1;
                }
                b
            };
            // The gap: between the wall below (rect 0) and above (rect 1), within the wall.
            let (below, above) = (problem.rects[0], problem.rects[1]);
            let gap = [below.min[0], below.max[1], below.max[0], above.min[1]];
            let in_gap = |dots: &[[f64; 2]]| {
                dots.iter()
                    .filter(|q| gap[0] <= q[0] && q[0] <= gap[2] && gap[1] <= q[1] && q[1] <= gap[3])
                    .count()
            };
            let kinds = [SamplerKind::Uniform, kind];
            let params = EvalParams {
                planner: PlannerKind::RrtConnect,
                bias: req.bias,
                seeds: vec![req.seed],
                iterations: req.iterations,
            };
            let runs = evaluate(std::slice::from_ref(&task), db, &kinds, &params);
            // The paths of the same runs (same sampler, planner, budget and seed).
            let problem_p = task.planning_problem();
            let paths: Vec<Option<Vec<[f64; 2]>>> = kinds
                .iter()
                .map(|&k| {
                    let (sampler, _) = sampler_for(k, db, &index, &task, req.bias, false);
                    let mut planner = RrtConnect::with_parts(Default::default(), sampler, default_nearest);
                    let outcome = planner.solve(
                        &problem_p,
                        &mut Termination::iterations(req.iterations),
                        &mut seeded_rng(req.seed),
                    );
                    outcome.path.filter(|_| outcome.status.is_exact())
                })
                .collect();
            let dots = |d: &[[f64; 2]]| d.iter().map(|q| [r4(q[0]), r4(q[1])]).collect::<Vec<_>>();
            Ok::<Value, ApiError>(json!({
                "problem": task.name,
                "sampler": kind.name(),
                "bias": req.bias,
                "sigma": db.params.sigma,
                "seed": req.seed,
                "iterations": req.iterations,
                "database": { "entries": db.entries.len(), "critical": db.critical_count() },
                "start": problem.start,
                "goal": problem.goal,
                "rects": problem.rects,
                "gap": gap,
                "centres": centres,
                "learned": { "dots": dots(&learned), "bins": bins(&learned), "in_gap": in_gap(&learned) },
                "uniform": { "dots": dots(&uniform), "bins": bins(&uniform), "in_gap": in_gap(&uniform) },
                "cells": CELLS,
                "runs": runs,
                "paths": paths,
            }))
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

//! `piano pomdp`: solve a POMDP in Cassandra's `.pomdp` format and simulate the policy.
//!
//! ```text
//! piano pomdp MODEL [--solver qmdp|fib|blind|pbvi|perseus|sarsop|pomcp] [--time SECONDS]
//!             [--cpu-time] [--iterations N] [--simulate RUNS] [--steps N] [--seed N] [--json]
//!             [--save-policy FILE] [--policy FILE] [--svg FILE] [--repair-rows]
//!             [--target-gap G] [--simulations N] [--exploration C] [--rollout mdp|blind|uniform]
//! ```
//!
//! With `--json` one object: `solver`, `lower_bound` and `upper_bound` at the initial
//! belief (`null` where the solver has none), `time_s` (solver time; for the online
//! `pomcp`, the time of planning and simulating all episodes), `simulated`
//! (`mean`, `ci95`, `runs`, `steps`; `null` without `--simulate`), plus `model`,
//! `iterations`, `converged`, `vectors`, `pruned` (vectors dropped because another one
//! dominates them everywhere, before saving and simulating), `policy_bytes` (the size of
//! the file `--save-policy` wrote, after gzip for a `.gz` name, else `null`) and `bound_history`: `[time_s, lower, upper]`
//! triples of the solver's progress (`null` for a bound it lacks), at least the first and
//! the last, so the time to reach a bound is read from one run. `--policy FILE` skips solving and simulates a
//! saved policy (SARSOP's `.policy` XML); its bound is the value its vectors claim at b₀.

use crate::error::{write_text, write_with};
use crate::{CliError, Outcome};
use piano_uncertainty::Budget;
use piano_uncertainty::pomdp::registry::{
    SolverKind, SolverSettings, find_solver, rollout_by_name, solve_by_name,
};
use piano_uncertainty::pomdp::{
    AlphaController, AlphaPolicy, ModelOptions, MonteCarloEstimate, PolicyEncoding, Pomcp,
    PomcpParams, Pomdp, SimulationParams, TracePoint, draw, read_pomdp_file, simulate,
};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `piano pomdp`.
#[derive(clap::Args, Debug)]
#[command(after_long_help = piano_cli::choices::pomdp_help())]
pub struct Args {
    /// The model, in Cassandra's .pomdp format (gzip-compressed files are unpacked).
    pub model: PathBuf,
    /// Solver: qmdp, fib, blind, pbvi, perseus, sarsop or pomcp.
    #[arg(long, default_value = "sarsop")]
    pub solver: String,
    /// Solver time limit in seconds, > 0 (POMCP: per decision, on top of --simulations).
    /// sarsop checks it inside each trial too and overshoots by at most one backup, one
    /// 64-point step of its upper-bound pruning and the final pruning of its vectors.
    #[arg(long, visible_alias = "time-limit", value_name = "S", value_parser = positive_seconds)]
    pub time: Option<f64>,
    /// Measure --time (and `time_s`, `bound_history`) in CPU seconds of the solving
    /// thread instead of wall-clock seconds, as SARSOP's --timeout does; on a loaded
    /// machine this keeps a side-by-side run fair. Offline solvers only.
    #[arg(long)]
    pub cpu_time: bool,
    /// Iteration cap, at least 1: trials (sarsop), expansions (pbvi), stages (perseus), sweeps (qmdp, fib, blind).
    #[arg(long, value_parser = at_least_one)]
    pub iterations: Option<usize>,
    /// Simulate the policy for this many episodes (0: no simulation).
    #[arg(long, default_value_t = 0)]
    pub simulate: usize,
    /// Steps per simulated episode, at least 1.
    #[arg(long, default_value_t = 100, value_parser = at_least_one)]
    pub steps: usize,
    /// Seed of the randomised solvers and of the simulation.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the policy in SARSOP's .policy XML format, gzip-compressed when FILE ends in
    /// .gz (vectors that another one dominates everywhere are pruned first).
    #[arg(long)]
    pub save_policy: Option<PathBuf>,
    /// Do not solve: load this .policy file (plain or gzip-compressed XML, at most
    /// 1 GiB of XML once unpacked) and simulate it.
    #[arg(long)]
    pub policy: Option<PathBuf>,
    /// Write an SVG: bounds over time, and for two-state models the α-vectors.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Rescale rows that do not sum to 1 and make states with empty transition rows terminal.
    #[arg(long)]
    pub repair_rows: bool,
    /// sarsop: stop when the gap at the initial belief is at most this (finite, >= 0).
    #[arg(long, default_value_t = 1e-3, value_parser = non_negative)]
    pub target_gap: f64,
    /// pomcp: simulations per decision, at least 1.
    #[arg(long, default_value_t = 1000, value_parser = at_least_one)]
    pub simulations: usize,
    /// pomcp: UCB exploration constant, finite and >= 0 (default: the reward range).
    #[arg(long, value_parser = non_negative)]
    pub exploration: Option<f64>,
    /// pomcp: leaf values from `mdp` (fully observable policy), `blind` or `uniform` rollouts.
    #[arg(long, default_value = "mdp")]
    pub rollout: String,
}

/// `--time`: a finite number of seconds above 0.
pub(crate) fn positive_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!(
            "`{s}` is not a time limit: give a finite number of seconds above 0"
        )),
    }
}

/// A finite number above 0 (`mdp --epsilon`).
pub(crate) fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!(
            "`{s}` is out of range: give a finite number above 0"
        )),
    }
}

/// A finite number at least 0.
pub(crate) fn non_negative(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!(
            "`{s}` is out of range: give a finite number at least 0"
        )),
    }
}

/// A whole number at least 1.
pub(crate) fn at_least_one(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "`{s}` is out of range: give a whole number at least 1"
        )),
    }
}

fn input(e: piano_uncertainty::UncertaintyError) -> CliError {
    CliError::Input(e.to_string())
}

/// The offline solvers' default time limit, in seconds.
const DEFAULT_TIME: f64 = 10.0;

fn budget(args: &Args) -> Budget {
    Budget {
        time_limit_s: Some(args.time.unwrap_or(DEFAULT_TIME)),
        max_iterations: args.iterations,
        clock: args
            .cpu_time
            .then_some(piano_uncertainty::thread_cpu_time as fn() -> std::time::Duration),
    }
}

/// The settings of the offline solvers (the registry checks them again).
fn settings(args: &Args) -> SolverSettings {
    SolverSettings {
        budget: budget(args),
        target_gap: args.target_gap,
        seed: args.seed,
    }
}

fn estimate_json(e: &Option<MonteCarloEstimate>) -> serde_json::Value {
    match e {
        Some(e) => {
            serde_json::json!({"mean": e.mean, "ci95": e.ci95, "runs": e.runs, "steps": e.steps})
        }
        None => serde_json::Value::Null,
    }
}

/// Runs `piano pomdp`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let options = ModelOptions {
        repair_rows: args.repair_rows,
        ..ModelOptions::default()
    };
    let pomdp = read_pomdp_file(&args.model, &options).map_err(input)?;
    let model_name = args.model.display().to_string();
    let sim = SimulationParams {
        runs: args.simulate,
        steps: args.steps,
        seed: args.seed,
    };

    if find_solver(&args.solver).is_some_and(|s| s.kind == SolverKind::Online) {
        if args.policy.is_some() || args.save_policy.is_some() {
            return Err(input(piano_uncertainty::UncertaintyError::OnlineSolver(
                "pomcp".into(),
            )));
        }
        let rollout = rollout_by_name(&args.rollout).map_err(input)?;
        let params = PomcpParams {
            simulations: args.simulations,
            time_per_move_s: args.time,
            exploration: args.exploration,
            rollout,
            ..PomcpParams::default()
        };
        let t0 = Instant::now();
        let runs = if args.simulate == 0 { 1 } else { args.simulate };
        let mut pomcp = Pomcp::new(&pomdp, params);
        let progress = piano_cli::progress::Progress::start(
            &format!("pomcp: {runs} episodes of {} steps", args.steps),
            None,
            args.json,
        );
        let estimate = simulate(&pomdp, &mut pomcp, &SimulationParams { runs, ..sim });
        progress.finish();
        let time_s = t0.elapsed().as_secs_f64();
        if args.json {
            println!(
                "{}",
                serde_json::json!({
                    "solver": "pomcp", "model": model_name, "lower_bound": null, "upper_bound": null,
                    "time_s": time_s, "iterations": args.simulations, "converged": null, "vectors": null,
                    "simulated": estimate_json(&Some(estimate)), "policy_bytes": null, "bound_history": [],
                })
            );
        } else {
            println!(
                "{model_name}: {} states, {} actions, {} observations, discount {}",
                pomdp.num_states(),
                pomdp.num_actions(),
                pomdp.num_observations(),
                pomdp.discount()
            );
            println!(
                "pomcp ({} simulations per step): {runs} episodes of {} steps in {time_s:.2} s",
                args.simulations, args.steps
            );
            println!(
                "mean discounted reward {:.4} ± {:.4} (95%)",
                estimate.mean, estimate.ci95
            );
        }
        return Ok(Outcome::Success);
    }

    let (solver, policy, lower, upper, iterations, converged, trace, time_s) = match &args.policy {
        Some(file) => {
            let policy = AlphaPolicy::read_file(file).map_err(input)?;
            policy
                .check(&pomdp)
                .map_err(|e| CliError::Input(format!("{}: {e}", file.display())))?;
            let lb = policy.value(pomdp.initial_belief());
            (
                "policy",
                policy,
                Some(lb),
                None,
                0,
                None,
                Vec::<TracePoint>::new(),
                0.0,
            )
        }
        None => {
            let progress = piano_cli::progress::Progress::start(
                &format!("{}: solving", args.solver),
                Some(args.time.unwrap_or(DEFAULT_TIME)),
                args.json,
            );
            let s = solve_by_name(&args.solver, &pomdp, &settings(&args));
            progress.finish();
            let s = s.map_err(input)?;
            (
                s.solver,
                s.policy,
                s.lower_bound,
                s.upper_bound,
                s.iterations,
                Some(s.converged),
                s.trace,
                s.time_s,
            )
        }
    };
    // Pruned before it is saved *and* before it is simulated, so that the policy the
    // file holds is the one that acts here, ties included. (The bounded solver prunes
    // its own policy already; PBVI's and Perseus's may hold dominated vectors.)
    let mut policy = policy;
    let pruned = policy.prune_dominated();
    let policy_bytes = match &args.save_policy {
        Some(path) => {
            let mut bytes = 0;
            write_with(path, |file| {
                bytes = policy.write_encoded(&model_name, PolicyEncoding::for_path(path), file)?;
                Ok(())
            })?;
            Some(bytes)
        }
        None => None,
    };
    let estimate = if args.simulate > 0 {
        let mut c = AlphaController::new(&pomdp, &policy);
        let progress = piano_cli::progress::Progress::start(
            &format!(
                "simulating {} episodes of {} steps",
                args.simulate, args.steps
            ),
            None,
            args.json,
        );
        let estimate = simulate(&pomdp, &mut c, &sim);
        progress.finish();
        Some(estimate)
    } else {
        None
    };
    if let Some(path) = &args.svg {
        let title = format!(
            "{} — {solver}",
            args.model
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default()
        );
        let svg = match draw::alpha_vectors_svg(&pomdp, &policy, &title) {
            Some(svg) if trace.len() <= 2 || args.policy.is_some() => svg,
            Some(svg) => {
                // Both pictures, side by side.
                let bounds = draw::bounds_svg(&[(solver, &trace)], &title);
                side_by_side(&svg, &bounds)
            }
            None => draw::bounds_svg(&[(solver, &trace)], &title),
        };
        write_text(path, &svg)?;
        crate::error::say_written("picture", path, args.json);
    }
    if args.json {
        println!(
            "{}",
            serde_json::json!({
                "solver": solver, "model": model_name, "lower_bound": lower, "upper_bound": upper,
                "time_s": time_s, "iterations": iterations, "converged": converged,
                "vectors": policy.vectors.len(), "pruned": pruned, "simulated": estimate_json(&estimate),
                "policy_bytes": policy_bytes,
                "bound_history": trace.iter().map(|t| serde_json::json!([t.time_s, t.lower_bound, t.upper_bound])).collect::<Vec<_>>(),
            })
        );
    } else {
        println!(
            "{model_name}: {} states, {} actions, {} observations, discount {}",
            pomdp.num_states(),
            pomdp.num_actions(),
            pomdp.num_observations(),
            pomdp.discount()
        );
        let show = |v: Option<f64>| v.map_or("none".to_string(), |x| format!("{x:.6}"));
        println!(
            "{solver}: lower bound {}, upper bound {} at the initial belief; {} vectors ({pruned} dominated ones pruned), {iterations} iterations, {time_s:.3} s{}",
            show(lower),
            show(upper),
            policy.vectors.len(),
            if converged == Some(true) {
                ", converged"
            } else {
                ""
            }
        );
        if let (Some(path), Some(bytes)) = (&args.save_policy, policy_bytes) {
            println!(
                "policy written to {}: {} vectors, {bytes} bytes",
                path.display(),
                policy.vectors.len()
            );
        }
        if let Some(e) = &estimate {
            println!(
                "simulated: mean discounted reward {:.4} ± {:.4} (95%, {} episodes of {} steps)",
                e.mean, e.ci95, e.runs, e.steps
            );
        }
    }
    Ok(Outcome::Success)
}

/// Two SVG documents next to each other in one.
fn side_by_side(a: &str, b: &str) -> String {
    fn size(svg: &str) -> (f64, f64) {
        let get = |k: &str| {
            svg.split(&format!("{k}=\""))
                .nth(1)
                .and_then(|r| r.split('"').next())
                .and_then(|v| v.parse().ok())
                .unwrap_or(0.0)
        };
        (get("width"), get("height"))
    }
    let (wa, ha) = size(a);
    let (wb, hb) = size(b);
    let (w, h) = (wa + wb, ha.max(hb));
    let place = |s: &str, x: f64| s.replacen("<svg ", &format!("<svg x=\"{x}\" "), 1);
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n{}{}</svg>\n",
        place(a, 0.0),
        place(b, wa)
    )
}

/// `piano check` on a `.pomdp` file: reads it strictly; a model that is valid only with
/// repaired rows (like `mini-hall2`) passes with a note.
pub fn check_pomdp_file(path: &std::path::Path) -> Result<String, CliError> {
    let describe = |p: &Pomdp| {
        format!(
            "POMDP, {} states, {} actions, {} observations, discount {}",
            p.num_states(),
            p.num_actions(),
            p.num_observations(),
            p.discount()
        )
    };
    match read_pomdp_file(path, &ModelOptions::default()) {
        Ok(p) => Ok(describe(&p)),
        Err(strict @ piano_uncertainty::UncertaintyError::RowSum { .. }) => {
            let p = read_pomdp_file(
                path,
                &ModelOptions {
                    repair_rows: true,
                    ..ModelOptions::default()
                },
            )
            .map_err(input)?;
            Ok(format!(
                "{} (valid with --repair-rows: {} terminal rows; strictly: {strict})",
                describe(&p),
                p.terminal_rows()
            ))
        }
        Err(e) => Err(input(e)),
    }
}

/// `piano check` on a `.policy` file: an α-vector policy in SARSOP's XML format.
pub fn check_policy_file(path: &std::path::Path) -> Result<String, CliError> {
    let p = AlphaPolicy::read_file(path).map_err(input)?;
    let n = p.vectors.first().map_or(0, |v| v.values.len());
    Ok(format!(
        "α-vector policy, {} vectors over {n} states",
        p.vectors.len()
    ))
}

//! `piano mdp`: solve an MDP (piano's JSON format, or Cassandra's format without
//! observations) and print its values and policy.
//!
//! ```text
//! piano mdp MODEL [--solver vi|pi|mpi|lrtdp] [--epsilon E] [--iterations N] [--sweeps M]
//!           [--seed N] [--json] [--svg FILE] [--animate FILE]
//! ```
//!
//! With `--json` one object: `solver`, `model`, `discount`, `states`, `values`, `policy`
//! (action names, `null` at terminal states or where LRTDP never looked), `iterations`,
//! `converged`, `residual`, `value_error_bound`, `policy_loss_bound` (`null` when the
//! discount is 1) and `time_s`. `--svg` draws a grid world's values and policy;
//! `--animate` shows value iteration's values spreading over a grid world, sweep by
//! sweep, and ends on the `--svg` picture.
//! `lrtdp` needs a grid world with a start cell, negative step reward and discount 1
//! (a shortest-path problem to the terminal cells).

use crate::error::write_text;
use crate::{CliError, Outcome};
use piano_uncertainty::mdp::{
    LrtdpParams, MdpModel, MdpSolution, ModifiedPolicyIterationParams, PolicyIterationParams,
    ShortestPathProblem, ValueIterationParams, lrtdp, modified_policy_iteration, policy_iteration,
    read_mdp_file, value_iteration_observed,
};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `piano mdp`.
#[derive(clap::Args, Debug)]
#[command(after_long_help = piano_cli::choices::mdp_help())]
pub struct Args {
    /// The model: a .json file in piano's MDP format, or Cassandra's .pomdp/.mdp text.
    pub model: PathBuf,
    /// Solver: vi (value iteration), pi (policy iteration), mpi (modified policy iteration), lrtdp.
    #[arg(long, default_value = "vi")]
    pub solver: String,
    /// Target accuracy ε, finite and > 0 (vi, mpi: the greedy policy is ε-optimal when γ < 1; lrtdp: residual).
    #[arg(long, default_value_t = 1e-6, value_parser = super::pomdp::positive)]
    pub epsilon: f64,
    /// Iteration cap, at least 1 (sweeps, improvement steps or trials).
    #[arg(long, value_parser = super::pomdp::at_least_one)]
    pub iterations: Option<usize>,
    /// mpi: evaluation sweeps per improvement, at least 1.
    #[arg(long, default_value_t = 20, value_parser = super::pomdp::at_least_one)]
    pub sweeps: usize,
    /// lrtdp: seed of the sampled trials.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the grid world's values and policy as an SVG.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write an animated SVG of value iteration on a grid world (--solver vi): the
    /// values spreading from the terminal cells sweep by sweep (at most 399 sweeps kept,
    /// evenly spread), then the final values and the policy's arrows.
    #[arg(long, value_name = "FILE")]
    pub animate: Option<PathBuf>,
}

/// Runs `piano mdp`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let model = read_mdp_file(&args.model).map_err(|e| CliError::Input(e.to_string()))?;
    let mdp = model.mdp();
    if let Some(path) = &args.animate {
        if args.solver != "vi" {
            return Err(CliError::Input(format!(
                "--animate {}: the animation shows value iteration's sweeps; use --solver vi (not {})",
                path.display(),
                args.solver
            )));
        }
        if !matches!(model, MdpModel::Grid(..)) {
            return Err(CliError::Input(format!(
                "--animate {}: {}: only grid worlds can be drawn",
                path.display(),
                args.model.display()
            )));
        }
    }
    let mut history = args
        .animate
        .as_ref()
        .map(|_| piano_cli::animate::ValueHistory::new());
    let t0 = Instant::now();
    let cap = args.iterations;
    let solution: MdpSolution = match args.solver.as_str() {
        "vi" => value_iteration_observed(
            mdp,
            &ValueIterationParams {
                epsilon: args.epsilon,
                max_iterations: cap.unwrap_or(ValueIterationParams::default().max_iterations),
            },
            &mut |sweep, values| {
                if let Some(h) = history.as_mut() {
                    h.record(sweep, values);
                }
            },
        ),
        "pi" => policy_iteration(
            mdp,
            &PolicyIterationParams {
                max_iterations: cap.unwrap_or(10_000),
                ..PolicyIterationParams::default()
            },
        )
        .map_err(|e| CliError::Input(format!("{}: {e}", args.model.display())))?,
        "mpi" => modified_policy_iteration(
            mdp,
            &ModifiedPolicyIterationParams {
                epsilon: args.epsilon,
                sweeps: args.sweeps,
                max_iterations: cap.unwrap_or(100_000),
            },
        )
        .map_err(|e| CliError::Input(format!("{}: {e}", args.model.display())))?,
        "lrtdp" => {
            let MdpModel::Grid(grid, gm) = &model else {
                return Err(CliError::Input(format!(
                    "{}: lrtdp needs a grid world (a start and terminal cells)",
                    args.model.display()
                )));
            };
            if grid.start.is_none() || grid.step_reward >= 0.0 || grid.discount != 1.0 {
                return Err(CliError::Input(format!(
                    "{}: lrtdp needs a start cell `S`, a negative step_reward and discount 1",
                    args.model.display()
                )));
            }
            let params = LrtdpParams {
                epsilon: args.epsilon,
                max_trials: cap.unwrap_or(1_000_000),
                ..LrtdpParams::default()
            };
            let sol = lrtdp(grid, &params, &mut piano_cspace::seeded_rng(args.seed));
            let n = mdp.num_states();
            let mut values = vec![f64::NAN; n];
            let mut policy = vec![None; n];
            for (i, cell) in gm.cell_of_state.iter().enumerate() {
                match cell {
                    Some(c) => {
                        if grid.is_goal(c) {
                            values[i] = 0.0;
                        } else if let Some(cost) = sol.cost_of(c) {
                            values[i] = -cost;
                            policy[i] = sol.action_of(c);
                        }
                    }
                    None => values[i] = 0.0,
                }
            }
            MdpSolution {
                values,
                policy,
                iterations: sol.trials,
                residual: args.epsilon,
                value_error_bound: None,
                policy_loss_bound: None,
                converged: sol.converged(),
            }
        }
        other => {
            return Err(CliError::Input(format!(
                "unknown solver `{other}`; known: vi, pi, mpi, lrtdp"
            )));
        }
    };
    let time_s = t0.elapsed().as_secs_f64();
    // Rewards near f64::MAX overflow the values: refuse rather than print `inf`.
    let overflow = solution.values.iter().any(|v| v.is_infinite())
        || !solution.residual.is_finite()
        || solution.value_error_bound.is_some_and(|b| !b.is_finite())
        || solution.policy_loss_bound.is_some_and(|b| !b.is_finite());
    if overflow {
        return Err(CliError::Input(format!(
            "{}: the values overflow to infinity (rewards too large for floating point); scale the rewards down",
            args.model.display()
        )));
    }
    if args.svg.is_some() || args.animate.is_some() {
        let MdpModel::Grid(grid, gm) = &model else {
            return Err(CliError::Input(format!(
                "{}: only grid worlds can be drawn",
                args.model.display()
            )));
        };
        let title = format!(
            "{} — {} values and policy",
            args.model
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
            args.solver
        );
        let picture = grid.policy_svg(gm, &solution.values, &solution.policy, &title);
        if let Some(path) = &args.svg {
            write_text(path, &picture)?;
            crate::error::say_written("picture", path, args.json);
        }
        if let (Some(path), Some(history)) = (&args.animate, history) {
            let sweeps = history.finish(solution.iterations, &solution.values);
            let title = format!(
                "{} — value iteration, {} sweeps",
                args.model
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                solution.iterations
            );
            let (svg, stats) =
                piano_cli::animate::animate_values(grid, gm, &sweeps, &picture, &title);
            write_text(path, &svg)?;
            if !args.json {
                println!("animation written to {} ({stats})", path.display());
            }
        }
    }
    let names = mdp.state_names();
    let actions = mdp.action_names();
    if args.json {
        let values: Vec<serde_json::Value> = solution
            .values
            .iter()
            .map(|v| {
                if v.is_nan() {
                    serde_json::Value::Null
                } else {
                    serde_json::json!(v)
                }
            })
            .collect();
        let policy: Vec<Option<&str>> = solution
            .policy
            .iter()
            .map(|a| a.map(|a| actions[a].as_str()))
            .collect();
        println!(
            "{}",
            serde_json::json!({
                "solver": args.solver, "model": args.model.display().to_string(), "discount": mdp.discount(),
                "states": names, "values": values, "policy": policy,
                "iterations": solution.iterations, "converged": solution.converged, "residual": solution.residual,
                "value_error_bound": solution.value_error_bound, "policy_loss_bound": solution.policy_loss_bound,
                "time_s": time_s,
            })
        );
    } else {
        println!(
            "{}: {} states, {} actions, discount {}; {} {} iterations, residual {:.3e}{}",
            args.model.display(),
            mdp.num_states(),
            mdp.num_actions(),
            mdp.discount(),
            args.solver,
            solution.iterations,
            solution.residual,
            if solution.converged {
                ", converged"
            } else {
                ", NOT converged"
            }
        );
        if let (Some(v), Some(p)) = (solution.value_error_bound, solution.policy_loss_bound) {
            println!("|V − V*| ≤ {v:.3e}; the greedy policy loses at most {p:.3e}");
        }
        for (s, name) in names.iter().enumerate() {
            let v = solution.values[s];
            let a = solution.policy[s].map_or("-", |a| actions[a].as_str());
            if !v.is_nan() {
                println!("  {name:>12}  {v:>12.6}  {a}");
            }
        }
    }
    Ok(Outcome::from_found(solution.converged))
}

/// `piano check` on a `.mdp.json` file.
pub fn check_mdp_file(path: &std::path::Path) -> Result<String, CliError> {
    let model = read_mdp_file(path).map_err(|e| CliError::Input(e.to_string()))?;
    let m = model.mdp();
    let kind = match &model {
        MdpModel::Grid(g, _) => format!("grid world {}×{}", g.width, g.height),
        MdpModel::Explicit(_) => "MDP".to_string(),
    };
    Ok(format!(
        "{kind}, {} states, {} actions, discount {}",
        m.num_states(),
        m.num_actions(),
        m.discount()
    ))
}

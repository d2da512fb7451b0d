//! `piano pddl`: classical planning on a PDDL domain and problem.
//!
//! ```text
//! piano pddl DOMAIN PROBLEM [--search astar|gbfs|bfs|wastar|sat] [--heuristic hff|hadd|hmax|lmcut|blind]
//!            [--time S] [--memory-limit MB] [--json] [--dot FILE] [--svg FILE]
//!            [--dimacs FILE [--horizon K] [--dimacs-max-mb MB]] [--plan-out FILE] [--validate PLAN]
//! ```
//!
//! Budgets: `--time` (alias `--time-limit`; seconds, 0 < S ≤ 1 000 000, default none) and `--memory-limit`
//! (MB, 1 to 1 048 576, default 4096) hold for grounding and for the search or SATPlan
//! together: the time from the start of the command, the memory as piano-task's estimate
//! of the bytes the ground task and the search (state table, nodes, open list) or the SAT
//! solver hold. When one runs out, the command says which and where and exits with 1.
//!
//! With `--json` one object; its `status` is `solved`, `unsolvable` (the reachable state
//! space was exhausted), or the limit that stopped the run in `piano plan`'s words:
//! `time_limit`, `memory_limit`, `expansion_limit`, and for SATPlan `horizon_limit` (no
//! plan up to `--max-steps`). `stopped_by` names that limit (`null` otherwise), and
//! `message` says the same in words (`memory limit of 64 MB reached`); `phase` is
//! `grounding` when a budget ran out before the search began.

use crate::error::{read_text, write_text};
use crate::{CliError, Outcome};
use piano_cspace::text::Num;
use piano_task::{
    HeuristicKind, Limit, Limits, SatEncoding, SatParams, SatStatus, SearchAlgorithm, SearchParams,
    SearchStatus, TaskError, dimacs_limited, draw, ground_with, pddl, plan_indices, satplan,
    search, validate, validate_pddl,
};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `piano pddl`.
#[derive(clap::Args, Debug)]
#[command(after_long_help = piano_cli::choices::pddl_help())]
pub struct Args {
    /// The PDDL domain file.
    pub domain: PathBuf,
    /// The PDDL problem file.
    pub problem: PathBuf,
    /// Search algorithm: astar, gbfs, bfs, wastar, or sat (SATPlan).
    #[arg(long, default_value = "gbfs")]
    pub search: String,
    /// Heuristic: hff, hadd, hmax, lmcut or blind (default: hff for gbfs/wastar, lmcut for astar).
    #[arg(long)]
    pub heuristic: Option<String>,
    /// Weight of weighted A*: a number from 1 to 1 000 000 written as for `grid --weight`
    /// (`5`, `5.0`); it must be whole, because a task's costs and heuristic values are
    /// whole numbers.
    #[arg(long, default_value = "5", value_parser = whole_weight)]
    pub weight: u64,
    /// SATPlan exclusion axioms: sequential (complete exclusion) or forall (parallel ∀-step).
    #[arg(long, default_value = "sequential")]
    pub sat_encoding: String,
    /// SATPlan: the largest horizon tried (0 to 100 000).
    #[arg(long, default_value_t = 200, value_parser = usize_in(0, MAX_HORIZON))]
    pub max_steps: usize,
    /// Time limit in seconds for grounding and planning together (0 < S ≤ 1 000 000).
    #[arg(long = "time", visible_alias = "time-limit", value_name = "S", value_parser = seconds)]
    pub time_limit: Option<Duration>,
    /// Memory limit in MB (1 MB = 2^20 bytes) for grounding and planning (1 to 1 048 576).
    #[arg(long, default_value_t = 4096, value_parser = usize_in(1, 1 << 20))]
    pub memory_limit: usize,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the search space (up to --max-drawn states) as Graphviz DOT.
    #[arg(long)]
    pub dot: Option<PathBuf>,
    /// Write an SVG: the plan as stacks for blocks world, else the search space.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Always draw the search space in --svg, also for blocks world.
    #[arg(long)]
    pub svg_search_space: bool,
    /// How many states the search-space drawings show at most (1 to 100 000).
    #[arg(long, default_value_t = 400, value_parser = usize_in(1, 100_000))]
    pub max_drawn: usize,
    /// Write the SATPlan CNF as DIMACS (horizon: --horizon, else the plan's length).
    #[arg(long)]
    pub dimacs: Option<PathBuf>,
    /// Horizon of the CNF written by --dimacs (0 to 100 000).
    #[arg(long, value_parser = usize_in(0, MAX_HORIZON))]
    pub horizon: Option<usize>,
    /// The largest DIMACS file --dimacs writes, in MB (1 to 65 536); a larger one is refused.
    #[arg(long, default_value_t = 256, value_parser = usize_in(1, 1 << 16))]
    pub dimacs_max_mb: usize,
    /// Write the plan, one action per line, to this file.
    #[arg(long)]
    pub plan_out: Option<PathBuf>,
    /// Do not plan: validate this plan file against the domain and problem.
    #[arg(long)]
    pub validate: Option<PathBuf>,
}

fn input(e: TaskError) -> CliError {
    CliError::Input(e.to_string())
}

/// The largest horizon `--horizon` and `--max-steps` accept.
const MAX_HORIZON: usize = 100_000;

/// The largest `--time`, in seconds (about 11.6 days).
const MAX_SECONDS: f64 = 1e6;

/// `--weight`: a decimal number that is whole and in 1..=1 000 000.
fn whole_weight(text: &str) -> Result<u64, String> {
    let range = "a whole number from 1 to 1000000 (such as 5 or 5.0)";
    let w: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("expected {range}"))?;
    if !(1.0..=1e6).contains(&w) {
        return Err(format!("{} is out of range: expected {range}", Num(w)));
    }
    if w.fract() != 0.0 {
        return Err(format!(
            "{} is not whole: PDDL tasks have whole costs, so weighted A* takes {range}",
            Num(w)
        ));
    }
    Ok(w as u64)
}

/// Parses `--time`: a number of seconds in (0, 1 000 000].
fn seconds(text: &str) -> Result<Duration, String> {
    let range = format!("a number of seconds greater than 0 and at most {MAX_SECONDS:.0}");
    let s: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("expected {range}"))?;
    if !(s > 0.0 && s <= MAX_SECONDS) {
        return Err(format!("{s} is out of range: expected {range}"));
    }
    Duration::try_from_secs_f64(s).map_err(|e| format!("{e}: expected {range}"))
}

/// A parser for an integer flag in `lo..=hi`, naming the range when the value is outside.
fn usize_in(lo: usize, hi: usize) -> impl Fn(&str) -> Result<usize, String> + Clone {
    move |text| {
        let range = format!("an integer from {lo} to {hi}");
        let v: usize = text
            .trim()
            .parse()
            .map_err(|_| format!("expected {range}"))?;
        if v < lo || v > hi {
            return Err(format!("{v} is out of range: expected {range}"));
        }
        Ok(v)
    }
}

/// Prints why no plan was looked for (a budget ran out during grounding) and exits with 1.
fn grounding_stopped(args: &Args, e: &TaskError, time_s: f64) -> Outcome {
    if args.json {
        let limit = match e {
            TaskError::GroundingTimeLimit { .. } => Limit::Time,
            _ => Limit::Memory,
        };
        println!(
            "{}",
            serde_json::json!({
                "solved": false, "plan": [], "length": 0, "cost": 0, "expansions": 0,
                "time_s": time_s, "status": limit_name(limit), "stopped_by": limit_name(limit),
                "message": e.to_string(), "search": args.search, "phase": "grounding",
            })
        );
    } else {
        println!("{e}");
    }
    Outcome::NotFound
}

/// The JSON name of a limit, in `piano plan`'s words: `time_limit`, `memory_limit`,
/// `expansion_limit` (the search's counterpart of `iteration_limit`).
fn limit_name(limit: Limit) -> &'static str {
    match limit {
        Limit::Time => "time_limit",
        Limit::Memory => "memory_limit",
        Limit::Expansions => "expansion_limit",
    }
}

/// The JSON `status` of a search or SATPlan that stopped without a plan because of
/// `limit` (`limit_reached` when the library did not say which).
fn stopped_status(limit: Option<Limit>) -> &'static str {
    limit.map_or("limit_reached", limit_name)
}

/// `time limit reached`, `memory limit of N MB reached` or `expansion limit reached`.
fn limit_text(limit: Option<Limit>, memory_mb: usize) -> String {
    match limit {
        Some(Limit::Memory) => format!("memory limit of {memory_mb} MB reached"),
        Some(l) => format!("{} reached", l.describe()),
        None => "limit reached".to_string(),
    }
}

/// Runs `piano pddl`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let t0 = Instant::now();
    let dfile = args.domain.display().to_string();
    let pfile = args.problem.display().to_string();
    let domain = pddl::parse_domain(&read_text(&args.domain)?, &dfile).map_err(input)?;
    let problem =
        pddl::parse_problem(&read_text(&args.problem)?, &pfile, &domain).map_err(input)?;
    let memory_bytes = args.memory_limit << 20;
    let ground_limits = Limits {
        time: args.time_limit,
        max_memory_bytes: Some(memory_bytes),
        ..Default::default()
    };
    let task = match ground_with(&domain, &problem, &ground_limits) {
        Ok(t) => t,
        Err(
            e @ (TaskError::GroundingTimeLimit { .. } | TaskError::GroundingMemoryLimit { .. }),
        ) => return Ok(grounding_stopped(&args, &e, t0.elapsed().as_secs_f64())),
        Err(e) => return Err(input(e)),
    };

    if let Some(plan_file) = &args.validate {
        let steps = pddl::parse_plan(&read_text(plan_file)?, &plan_file.display().to_string())
            .map_err(input)?;
        let report = validate_pddl(&domain, &problem, &steps);
        let ground_check = plan_indices(&task, &steps).and_then(|p| validate(&task, &p));
        return match (report, ground_check) {
            (Ok(r), Ok(_)) => {
                if args.json {
                    println!(
                        "{}",
                        serde_json::json!({"valid": true, "length": r.length, "cost": r.cost})
                    );
                } else {
                    println!("valid plan: {} steps, cost {}", r.length, r.cost);
                }
                Ok(Outcome::Success)
            }
            (Err(e), _) | (Ok(_), Err(e)) => {
                if args.json {
                    println!(
                        "{}",
                        serde_json::json!({"valid": false, "error": e.to_string()})
                    );
                } else {
                    println!("INVALID plan {}: {e}", plan_file.display());
                }
                Ok(Outcome::NotFound)
            }
        };
    }

    // What grounding left of the budgets goes to the search or SATPlan.
    let limits = Limits {
        time: args.time_limit.map(|t| t.saturating_sub(t0.elapsed())),
        max_memory_bytes: Some(memory_bytes.saturating_sub(task.estimated_bytes())),
        ..Default::default()
    };
    let (plan, (status, stopped_by, status_text), solved, expansions, extra) = if args.search
        == "sat"
    {
        let encoding = match args.sat_encoding.as_str() {
            "sequential" => SatEncoding::Sequential,
            "forall" => SatEncoding::ForallStep,
            other => {
                return Err(CliError::Input(format!(
                    "unknown --sat-encoding {other:?}; choose sequential or forall"
                )));
            }
        };
        let progress = piano_cli::progress::Progress::start(
            &format!("SATPlan: horizons up to {}", args.max_steps),
            args.time_limit.map(|t| t.as_secs_f64()),
            args.json,
        );
        let r = satplan(
            &task,
            &SatParams {
                encoding,
                max_steps: args.max_steps,
                limits,
            },
        );
        progress.finish();
        // `--max-steps` is the limit that stops SATPlan when every horizon is unsatisfiable.
        let status = match r.status {
            SatStatus::Solved => ("solved", None, format!("solved at horizon {}", r.steps)),
            SatStatus::NoPlanWithin(k) => (
                "horizon_limit",
                Some("horizon_limit"),
                format!("no plan within {k} steps"),
            ),
            SatStatus::LimitReached => (
                stopped_status(r.limit),
                Some(stopped_status(r.limit)),
                limit_text(r.limit, args.memory_limit),
            ),
        };
        let extra = serde_json::json!({"horizon": r.steps, "variables": r.variables, "clauses": r.clauses, "solve_calls": r.solve_calls});
        (r.plan, status, r.status == SatStatus::Solved, 0u64, extra)
    } else {
        let algorithm = SearchAlgorithm::parse(&args.search).ok_or_else(|| {
            CliError::Input(format!(
                "unknown --search {:?}; choose astar, gbfs, bfs, wastar or sat",
                args.search
            ))
        })?;
        let default_h = if algorithm == SearchAlgorithm::Astar {
            "lmcut"
        } else {
            "hff"
        };
        let hname = args.heuristic.as_deref().unwrap_or(default_h);
        let heuristic = HeuristicKind::parse(hname).ok_or_else(|| {
            CliError::Input(format!(
                "unknown --heuristic {hname:?}; choose hff, hadd, hmax, lmcut or blind"
            ))
        })?;
        let drawing = args.dot.is_some() || args.svg.is_some();
        let params = SearchParams {
            algorithm,
            heuristic,
            weight: args.weight,
            limits,
            record_edges: if drawing { args.max_drawn * 4 } else { 0 },
            ..Default::default()
        };
        let progress = piano_cli::progress::Progress::start(
            &format!("{} with {}", algorithm.name(), heuristic.name()),
            args.time_limit.map(|t| t.as_secs_f64()),
            args.json,
        );
        let r = search(&task, &params);
        progress.finish();
        if let Some(trace) = &r.trace {
            if let Some(path) = &args.dot {
                write_text(path, &draw::search_dot(&task, trace))?;
                crate::error::say_written("search space (DOT)", path, args.json);
            }
            if let Some(path) = &args.svg {
                let picture = match (args.svg_search_space, draw::blocks_svg(&task, &r.plan)) {
                    (false, Some(svg)) if r.status == SearchStatus::Solved => svg,
                    _ => draw::search_svg(&task, trace, args.max_drawn),
                };
                write_text(path, &picture)?;
                crate::error::say_written("picture", path, args.json);
            }
        }
        let status = match r.status {
            SearchStatus::Solved => ("solved", None, "solved".to_string()),
            SearchStatus::Unsolvable => (
                "unsolvable",
                None,
                "no plan: the reachable state space was exhausted".to_string(),
            ),
            SearchStatus::LimitReached => (
                stopped_status(r.limit),
                Some(stopped_status(r.limit)),
                limit_text(r.limit, args.memory_limit),
            ),
        };
        let extra = serde_json::json!({"heuristic": if algorithm == SearchAlgorithm::Bfs { "blind" } else { heuristic.name() },
            "generated": r.stats.generated, "evaluated": r.stats.evaluated, "states": r.stats.states});
        (
            r.plan,
            status,
            r.status == SearchStatus::Solved,
            r.stats.expanded,
            extra,
        )
    };
    let time_s = t0.elapsed().as_secs_f64();
    if let Some(svg_path) = args.svg.as_ref().filter(|_| args.search == "sat")
        && let Some(svg) = draw::blocks_svg(&task, &plan).filter(|_| solved)
    {
        write_text(svg_path, &svg)?;
        crate::error::say_written("picture", svg_path, args.json);
    }
    if solved {
        // Every plan is checked before it is reported.
        validate(&task, &plan).map_err(|e| {
            CliError::Input(format!("internal error: the plan found is invalid: {e}"))
        })?;
    }
    if let Some(path) = &args.dimacs {
        let k = args.horizon.or(solved.then_some(plan.len())).ok_or_else(|| {
            CliError::Input("--dimacs needs a horizon: give --horizon K (no plan was found to take its length)".into())
        })?;
        let encoding = if args.sat_encoding == "forall" {
            SatEncoding::ForallStep
        } else {
            SatEncoding::Sequential
        };
        let cnf = dimacs_limited(&task, k, encoding, args.dimacs_max_mb << 20).map_err(|e| {
            CliError::Input(format!(
                "--dimacs {}: {e} (--dimacs-max-mb)",
                path.display()
            ))
        })?;
        write_text(path, &cnf)?;
        // On stderr, so that --json keeps stdout one JSON object.
        let header = cnf.lines().find(|l| l.starts_with("p cnf ")).unwrap_or("");
        eprintln!(
            "wrote {}: DIMACS CNF of the {encoding:?} SATPlan encoding at horizon {k} ({}), {:.1} MB",
            path.display(),
            header
                .trim_start_matches("p cnf ")
                .replacen(' ', " variables, ", 1)
                + " clauses",
            cnf.len() as f64 / (1u64 << 20) as f64
        );
    }
    let names: Vec<&str> = plan
        .iter()
        .map(|&o| task.operators[o].name.as_str())
        .collect();
    let cost = task.plan_cost(&plan);
    if let Some(path) = &args.plan_out
        && solved
    {
        let mut text = names.join("\n");
        text.push('\n');
        write_text(path, &text)?;
    }
    if args.json {
        let mut obj = serde_json::json!({
            "solved": solved,
            "plan": names,
            "length": plan.len(),
            "cost": cost,
            "expansions": expansions,
            "time_s": time_s,
            "status": status,
            "stopped_by": stopped_by,
            "message": status_text,
            "search": args.search,
            "domain": task.domain,
            "problem": task.problem,
            "facts": task.facts.len(),
            "operators": task.operators.len(),
        });
        if let (Some(o), Some(e)) = (obj.as_object_mut(), extra.as_object()) {
            for (k, v) in e {
                o.insert(k.clone(), v.clone());
            }
        }
        println!("{obj}");
    } else {
        println!(
            "{} / {}: {} facts, {} operators",
            task.domain,
            task.problem,
            task.facts.len(),
            task.operators.len()
        );
        if solved {
            println!("plan ({} steps, cost {cost}):", plan.len());
            for n in &names {
                println!("  {n}");
            }
        }
        let details: Vec<String> = extra
            .as_object()
            .map(|o| {
                o.iter()
                    .map(|(k, v)| format!("{k} {}", v.to_string().trim_matches('"')))
                    .collect()
            })
            .unwrap_or_default();
        println!(
            "{status_text} in {time_s:.3} s; {expansions} expansions; {}",
            details.join(", ")
        );
    }
    Ok(Outcome::from_found(solved))
}

/// `piano check` for `.pddl` files: a domain file is parsed; a problem file is parsed with
/// the domain found beside it (`domain.pddl`, or `<problem>-domain.pddl` / `domain-<problem>.pddl`)
/// and grounded.
pub fn check_pddl_file(path: &std::path::Path) -> Result<String, CliError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let text = read_text(path)?;
    let file = path.display().to_string();
    if name.contains("domain") {
        let d = pddl::parse_domain(&text, &file).map_err(input)?;
        return Ok(format!(
            "PDDL domain {}: {} actions, {} predicates",
            d.name,
            d.actions.len(),
            d.predicates.len()
        ));
    }
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    let stem = name.trim_end_matches(".pddl");
    let candidates = [
        dir.join(format!("{stem}-domain.pddl")),
        dir.join(format!("domain-{stem}.pddl")),
        dir.join("domain.pddl"),
    ];
    let dpath = candidates.iter().find(|p| p.exists()).ok_or_else(|| {
        CliError::Input(format!(
            "{file}: no domain file found beside it (looked for domain.pddl)"
        ))
    })?;
    let d = pddl::parse_domain(&read_text(dpath)?, &dpath.display().to_string()).map_err(input)?;
    let p = pddl::parse_problem(&text, &file, &d).map_err(input)?;
    // `piano check` has no flags for budgets: the default memory limit of `piano pddl`.
    let limits = Limits {
        max_memory_bytes: Some(4096 << 20),
        ..Default::default()
    };
    let task = ground_with(&d, &p, &limits).map_err(input)?;
    if !task.goal_reachable {
        return Err(CliError::Input(format!(
            "{file}: the goal is unreachable even in the delete relaxation"
        )));
    }
    Ok(format!(
        "PDDL problem {}: {} facts, {} operators after grounding",
        p.name,
        task.facts.len(),
        task.operators.len()
    ))
}

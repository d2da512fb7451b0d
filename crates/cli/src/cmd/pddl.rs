//! `piano pddl`: classical planning on a PDDL domain and problem.
//!
//! ```text
//! piano pddl DOMAIN PROBLEM [--search astar|gbfs|bfs|wastar|sat] [--heuristic hff|hadd|hmax|lmcut|blind]
//!            [--json] [--dot FILE] [--svg FILE] [--dimacs FILE] [--plan-out FILE] [--validate PLAN]
//! ```

use crate::error::{read_text, write_text};
use crate::{CliError, Outcome};
use piano_tamp::{
    HeuristicKind, Limits, SatEncoding, SatParams, SatStatus, SearchAlgorithm, SearchParams,
    SearchStatus, dimacs, draw, ground, pddl, plan_indices, satplan, search, validate,
    validate_pddl,
};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `piano pddl`.
#[derive(clap::Args, Debug)]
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
    /// Weight of weighted A*.
    #[arg(long, default_value_t = 5)]
    pub weight: u64,
    /// SATPlan exclusion axioms: sequential (complete exclusion) or forall (parallel ∀-step).
    #[arg(long, default_value = "sequential")]
    pub sat_encoding: String,
    /// SATPlan: the largest horizon tried.
    #[arg(long, default_value_t = 200)]
    pub max_steps: usize,
    /// Time limit in seconds.
    #[arg(long)]
    pub time_limit: Option<f64>,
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
    /// How many states the search-space drawings show at most.
    #[arg(long, default_value_t = 400)]
    pub max_drawn: usize,
    /// Write the SATPlan CNF as DIMACS (horizon: --horizon, else the plan's length).
    #[arg(long)]
    pub dimacs: Option<PathBuf>,
    /// Horizon of the CNF written by --dimacs.
    #[arg(long)]
    pub horizon: Option<usize>,
    /// Write the plan, one action per line, to this file.
    #[arg(long)]
    pub plan_out: Option<PathBuf>,
    /// Do not plan: validate this plan file against the domain and problem.
    #[arg(long)]
    pub validate: Option<PathBuf>,
}

fn input(e: piano_tamp::TampError) -> CliError {
    CliError::Input(e.to_string())
}

/// Runs `piano pddl`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let t0 = Instant::now();
    let dfile = args.domain.display().to_string();
    let pfile = args.problem.display().to_string();
    let domain = pddl::parse_domain(&read_text(&args.domain)?, &dfile).map_err(input)?;
    let problem =
        pddl::parse_problem(&read_text(&args.problem)?, &pfile, &domain).map_err(input)?;
    let task = ground(&domain, &problem).map_err(input)?;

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

    let limits = Limits {
        time: args.time_limit.map(Duration::from_secs_f64),
        ..Default::default()
    };
    let (plan, status_text, solved, expansions, extra) = if args.search == "sat" {
        let encoding = match args.sat_encoding.as_str() {
            "sequential" => SatEncoding::Sequential,
            "forall" => SatEncoding::ForallStep,
            other => {
                return Err(CliError::Input(format!(
                    "unknown --sat-encoding {other:?}; choose sequential or forall"
                )));
            }
        };
        let r = satplan(
            &task,
            &SatParams {
                encoding,
                max_steps: args.max_steps,
                limits,
            },
        );
        let status = match r.status {
            SatStatus::Solved => format!("solved at horizon {}", r.steps),
            SatStatus::NoPlanWithin(k) => format!("no plan within {k} steps"),
            SatStatus::LimitReached => "time limit reached".to_string(),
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
        let r = search(&task, &params);
        if let Some(trace) = &r.trace {
            if let Some(path) = &args.dot {
                write_text(path, &draw::search_dot(&task, trace))?;
            }
            if let Some(path) = &args.svg {
                let picture = match (args.svg_search_space, draw::blocks_svg(&task, &r.plan)) {
                    (false, Some(svg)) if r.status == SearchStatus::Solved => svg,
                    _ => draw::search_svg(&task, trace, args.max_drawn),
                };
                write_text(path, &picture)?;
            }
        }
        let status = match r.status {
            SearchStatus::Solved => "solved".to_string(),
            SearchStatus::Unsolvable => {
                "no plan: the reachable state space was exhausted".to_string()
            }
            SearchStatus::LimitReached => "time limit reached".to_string(),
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
        write_text(path, &dimacs(&task, k, encoding))?;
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
            "status": status_text,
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
    let task = ground(&d, &p).map_err(input)?;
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

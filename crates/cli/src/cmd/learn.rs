//! `piano learn`: collect an experience database from training problems, and evaluate
//! learned sampling against uniform sampling on test problems (piano-learn). Also the
//! learned samplers of `piano plan SET.json --problem N --sampler local:DB --bias λ`.
//!
//! ```text
//! piano learn collect SET.json --out DB.json [--problems 1-80] [--seed 1] [--iterations N]
//! piano learn eval SET.json --db DB.json [--problems 81-100] [--samplers uniform,local,experience,lightning]
//!                  [--bias 0.5] [--seeds 10] [--iterations N] [--planner rrt-connect|prm] [--json]
//! ```
//!
//! `SET.json` is a MotionBenchMaker problem file (planned with the bundled Panda) or a
//! planar family file (fixtures/learn/passages_*.json). See docs/learn-format.md.

use crate::error::{read_text, write_text};
use crate::{CliError, Outcome};
use piano_arm::{ArmChecker, ArmModel, MbmProblem, PANDA_RESOLUTION, ProblemSet};
use piano_cspace::RealVectorSpace;
use piano_cspace::text::{Fixed, quoted};
use piano_learn::eval::{EvalParams, PlannerKind, SamplerKind, evaluate, sampler_for, summarize};
use piano_learn::{CollectParams, Collected, DbParams, ExperienceDb, Task, collect, plane};
use piano_sampling::{Planner, RrtConnect, RrtConnectParams};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Arguments of `piano learn`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    command: LearnCommand,
}

#[derive(clap::Subcommand, Debug)]
enum LearnCommand {
    /// Solve training problems and store their critical configurations in a database.
    Collect(CollectArgs),
    /// Plan test problems with uniform and learned sampling, side by side.
    Eval(EvalArgs),
}

/// Arguments of `piano learn collect`.
#[derive(clap::Args, Debug)]
struct CollectArgs {
    /// The training problems: an MBM problem file or a planar family file.
    set: PathBuf,
    /// The database to write (JSON, docs/learn-format.md).
    #[arg(long)]
    out: PathBuf,
    /// The problems' indices: `1-80`, `1,3,5-9` (default: all).
    #[arg(long)]
    problems: Option<String>,
    /// Base seed: the k-th problem (from 0) is solved with seed + k.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// RRT-Connect's iteration budget per problem.
    #[arg(long, default_value_t = 100_000)]
    iterations: u64,
    /// σ of the mixture's Gaussians (default: 0.2 rad for arms, 0.02 for the plane).
    #[arg(long)]
    sigma: Option<f64>,
    /// Pair primitives match within this feature distance (default: 0.15 m for arms,
    /// 0.06 for the plane).
    #[arg(long = "match-radius")]
    match_radius: Option<f64>,
    /// States closer than this to an obstacle are critical (default: 0.05 m for arms,
    /// 0.03 for the plane).
    #[arg(long)]
    clearance: Option<f64>,
}

impl CollectArgs {
    /// `defaults` overridden by the flags given; each must be a positive number.
    fn db_params(&self, defaults: DbParams) -> Result<DbParams, CliError> {
        let pick = |flag: &str, v: Option<f64>, d: f64| match v {
            None => Ok(d),
            Some(x) if x.is_finite() && x > 0.0 => Ok(x),
            Some(x) => Err(CliError::Input(format!(
                "{flag} must be a positive number, got {x}"
            ))),
        };
        Ok(DbParams {
            sigma: pick("--sigma", self.sigma, defaults.sigma)?,
            match_radius: pick("--match-radius", self.match_radius, defaults.match_radius)?,
            clearance: pick("--clearance", self.clearance, defaults.clearance)?,
        })
    }
}

/// Arguments of `piano learn eval`.
#[derive(clap::Args, Debug)]
struct EvalArgs {
    /// The test problems: an MBM problem file or a planar family file.
    set: PathBuf,
    /// The experience database (from `piano learn collect`).
    #[arg(long)]
    db: PathBuf,
    /// The problems' indices: `81-100`, `1,3,5-9` (default: all).
    #[arg(long)]
    problems: Option<String>,
    /// The samplers to compare, comma-separated: uniform, local, experience, lightning
    /// (the retrieved path repaired, racing planning from scratch; always RRT-Connect).
    #[arg(long, default_value = "uniform,local,experience")]
    samplers: String,
    /// λ: the probability of drawing from the learned distribution.
    #[arg(long, default_value_t = piano_learn::DEFAULT_BIAS)]
    bias: f64,
    /// Runs per problem and sampler, with seeds 1..=N.
    #[arg(long, default_value_t = 10)]
    seeds: u64,
    /// Iteration budget per run.
    #[arg(long, default_value_t = 100_000)]
    iterations: u64,
    /// The planner: rrt-connect or prm.
    #[arg(long, default_value = "rrt-connect")]
    planner: String,
    /// Print one JSON object (summaries and every run) instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs `piano learn`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    match args.command {
        LearnCommand::Collect(a) => run_collect(a),
        LearnCommand::Eval(a) => run_eval(a),
    }
}

/// `1-80,85,90-92` as a list of indices; errors name the flag.
fn parse_indices(flag: &str, text: &str) -> Result<Vec<u32>, CliError> {
    let bad = |part: &str| {
        CliError::Input(format!(
            "{flag} {}: expected indices and ranges like 1-80,85 (bad part {})",
            quoted(text),
            quoted(part)
        ))
    };
    let mut out = Vec::new();
    for part in text.split(',') {
        let part = part.trim();
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (a.trim(), b.trim()),
            None => (part, part),
        };
        let (Ok(a), Ok(b)) = (a.parse::<u32>(), b.parse::<u32>()) else {
            return Err(bad(part));
        };
        if a > b {
            return Err(bad(part));
        }
        out.extend(a..=b);
    }
    Ok(out)
}

/// The problems of a file, loaded as tasks.
enum Problems {
    /// A planar family.
    Plane(Vec<Task<2>>),
    /// MBM problems for the Panda.
    Arm(Vec<Task<7>>),
}

/// The Panda the CLI plans with (the same files as `piano plan`).
fn bundled_panda() -> Result<ArmModel, CliError> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/arm/panda"
    ));
    let urdf = dir.join("panda_spherized.urdf");
    ArmModel::from_files(&urdf, &urdf, Some(&dir.join("panda.srdf")))
        .map_err(|e| CliError::Input(e.to_string()))
}

/// The arm task of one MBM problem: the problem's scene, its start, its valid goals.
/// `None` when the start or every goal is invalid (reported by the caller).
pub fn arm_task<const N: usize>(
    set: &ProblemSet,
    problem: &MbmProblem,
    model: ArmModel,
) -> Result<Option<Task<N>>, CliError> {
    let input = |e: piano_arm::ArmError| CliError::Input(e.to_string());
    let checker = Arc::new(
        ArmChecker::<N>::new(model, set.environment(problem), PANDA_RESOLUTION).map_err(input)?,
    );
    let start = problem.start::<N>().map_err(input)?;
    let ok = |q: &[f64; N]| checker.model().within_limits(q) && checker.is_valid_f64(q);
    let goals: Vec<[f64; N]> = problem
        .goals::<N>()
        .map_err(input)?
        .into_iter()
        .filter(ok)
        .collect();
    if !ok(&start) || goals.is_empty() {
        return Ok(None);
    }
    let name = format!("{}#{}", set.set, problem.index);
    Ok(Some(piano_learn::arm::arm_task(
        name, checker, start, goals,
    )))
}

fn load_problems(path: &Path, indices: Option<&str>) -> Result<(Problems, String), CliError> {
    let text = read_text(path)?;
    let file = path.display().to_string();
    let wanted = indices
        .map(|t| parse_indices("--problems", t))
        .transpose()?;
    let keep = |index: u32| wanted.as_ref().is_none_or(|w| w.contains(&index));
    let check_found = |found: &[u32]| -> Result<(), CliError> {
        if let Some(w) = &wanted
            && let Some(missing) = w.iter().find(|i| !found.contains(i))
        {
            return Err(CliError::Input(format!(
                "--problems: {file} has no problem with index {missing}"
            )));
        }
        Ok(())
    };
    let is_family = matches!(
        serde_json::from_str::<serde_json::Value>(&text),
        Ok(serde_json::Value::Object(ref m)) if m.contains_key("family")
    );
    if is_family {
        let family =
            plane::PlaneFamily::parse(&text, &file).map_err(|e| CliError::Input(e.to_string()))?;
        let name = path.file_stem().map_or("plane".into(), |s| {
            s.to_string_lossy().trim_end_matches(".json").to_string()
        });
        check_found(&family.problems.iter().map(|p| p.index).collect::<Vec<_>>())?;
        let tasks = family
            .problems
            .iter()
            .filter(|p| keep(p.index))
            .map(|p| plane::task(p, &name))
            .collect();
        return Ok((Problems::Plane(tasks), "point2d".into()));
    }
    let set = ProblemSet::parse(&text, &file).map_err(|e| CliError::Input(e.to_string()))?;
    let model = bundled_panda()?;
    set.check_robot(&model)
        .map_err(|e| CliError::Input(e.to_string()))?;
    check_found(&set.problems.iter().map(|p| p.index).collect::<Vec<_>>())?;
    let mut tasks = Vec::new();
    for p in set.problems.iter().filter(|p| keep(p.index)) {
        match arm_task::<7>(&set, p, model.clone())? {
            Some(t) => tasks.push(t),
            None => eprintln!(
                "piano: {file}: problem {}: start or every goal invalid; skipped",
                p.index
            ),
        }
    }
    Ok((Problems::Arm(tasks), model.name().to_string()))
}

fn run_collect(a: CollectArgs) -> Result<Outcome, CliError> {
    if a.iterations == 0 {
        return Err(CliError::Input("--iterations must be at least 1".into()));
    }
    let params = CollectParams {
        iterations: a.iterations,
        seed: a.seed,
        ..Default::default()
    };
    let (problems, robot) = load_problems(&a.set, a.problems.as_deref())?;
    let (db, results, names) = match problems {
        Problems::Plane(tasks) => {
            let mut db = ExperienceDb::new(&robot, 2, a.db_params(plane::PARAMS)?);
            let r = collect(&mut db, &tasks, &params);
            (
                db,
                r,
                tasks.iter().map(|t| t.name.clone()).collect::<Vec<_>>(),
            )
        }
        Problems::Arm(tasks) => {
            let mut db = ExperienceDb::new(&robot, 7, a.db_params(DbParams::ARM)?);
            let r = collect(&mut db, &tasks, &params);
            (db, r, tasks.iter().map(|t| t.name.clone()).collect())
        }
    };
    let unsolved: Vec<&str> = results
        .iter()
        .zip(&names)
        .filter(|(r, _)| **r == Collected::Unsolved)
        .map(|(_, n)| n.as_str())
        .collect();
    write_text(&a.out, &(db.to_json() + "\n"))?;
    println!(
        "{}: {} experiences ({} critical configurations) from {} problems of {}{}",
        a.out.display(),
        db.entries.len(),
        db.critical_count(),
        names.len(),
        a.set.display(),
        if unsolved.is_empty() {
            String::new()
        } else {
            format!(
                "; unsolved within {} iterations: {}",
                a.iterations,
                unsolved.join(", ")
            )
        }
    );
    Ok(Outcome::from_found(!db.entries.is_empty()))
}

fn load_db(path: &Path, dof: usize) -> Result<ExperienceDb, CliError> {
    let db = ExperienceDb::load(path).map_err(|e| CliError::Input(e.to_string()))?;
    if db.dof != dof {
        return Err(CliError::Input(
            piano_learn::LearnError::DofMismatch {
                file: path.display().to_string(),
                expected: dof,
                found: db.dof,
            }
            .to_string(),
        ));
    }
    Ok(db)
}

fn check_bias(bias: f64) -> Result<(), CliError> {
    if (0.0..=1.0).contains(&bias) {
        Ok(())
    } else {
        Err(CliError::Input(format!(
            "--bias must be in [0, 1], got {bias}"
        )))
    }
}

fn run_eval(a: EvalArgs) -> Result<Outcome, CliError> {
    check_bias(a.bias)?;
    let kinds = a
        .samplers
        .split(',')
        .map(|s| {
            SamplerKind::from_name(s.trim()).ok_or_else(|| {
                CliError::Input(format!(
                    "--samplers: {} is not a sampler; choose from uniform, local, experience, lightning",
                    quoted(s.trim())
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let planner = match piano_cli::planners::canonical_name(&a.planner).as_str() {
        "rrt-connect" => PlannerKind::RrtConnect,
        "prm" => PlannerKind::Prm,
        _ => {
            return Err(CliError::Input(format!(
                "--planner {}: piano learn eval runs rrt-connect or prm",
                quoted(&a.planner)
            )));
        }
    };
    if a.seeds == 0 || a.iterations == 0 {
        return Err(CliError::Input(
            "--seeds and --iterations must be at least 1".into(),
        ));
    }
    let params = EvalParams {
        planner,
        bias: a.bias,
        seeds: (1..=a.seeds).collect(),
        iterations: a.iterations,
    };
    let (problems, _) = load_problems(&a.set, a.problems.as_deref())?;
    let runs = match &problems {
        Problems::Plane(tasks) => evaluate(tasks, &load_db(&a.db, 2)?, &kinds, &params),
        Problems::Arm(tasks) => evaluate(tasks, &load_db(&a.db, 7)?, &kinds, &params),
    };
    let summaries = summarize(&runs, &kinds);
    if a.json {
        let report = serde_json::json!({
            "set": a.set.display().to_string(),
            "db": a.db.display().to_string(),
            "planner": a.planner,
            "bias": a.bias,
            "seeds": a.seeds,
            "iterations": a.iterations,
            "summaries": summaries,
            "runs": runs,
        });
        println!("{report}");
    } else {
        println!(
            "{} with {} problems x {} seeds, bias {}, budget {} iterations (checks: configurations checked until the first solution)",
            a.set.display(),
            runs.len() / (kinds.len() * a.seeds as usize).max(1),
            a.seeds,
            a.bias,
            a.iterations
        );
        println!(
            "| sampler | solved | checks median | checks p95 | time median (s) | time p95 (s) | retrieval median (s) | length median |"
        );
        println!("|---|---|---|---|---|---|---|---|");
        for s in &summaries {
            println!(
                "| {} | {}/{} | {} | {} | {} | {} | {} | {} |",
                s.sampler.name(),
                s.solved,
                s.runs,
                s.median_checks,
                s.p95_checks,
                Fixed(s.median_time_s, 4),
                Fixed(s.p95_time_s, 4),
                Fixed(s.median_inference_s, 5),
                s.median_length
                    .map_or("-".into(), |l| Fixed(l, 3).to_string())
            );
        }
    }
    Ok(Outcome::from_found(runs.iter().all(|r| r.solved)))
}

/// Whether `--sampler` names a learned sampler (`local:DB`, `experience:DB`).
pub fn is_learned(sampler: &str) -> bool {
    sampler.starts_with("local:") || sampler.starts_with("experience:")
}

/// For `piano plan SET.json --problem N`: the planner with a learned sampler when
/// `--sampler local:DB|experience:DB` is given (`None` otherwise); `--bias` only with
/// one. RRT-Connect takes the sampler as it is; PRM, Lazy PRM, EST and BiEST take it as
/// a valid-state sampler.
pub fn learned_arm_planner<const N: usize>(
    args: &super::plan::Args,
    task: impl FnOnce() -> Result<Option<Task<N>>, CliError>,
) -> Result<Option<Box<dyn Planner<RealVectorSpace<N>>>>, CliError> {
    let Some(spec) = args.sampler.as_deref().filter(|s| is_learned(s)) else {
        if args.bias.is_some() {
            return Err(CliError::Input(
                "--bias: applies only with --sampler local:DB or experience:DB".into(),
            ));
        }
        return Ok(None);
    };
    let bias = args.bias.unwrap_or(piano_learn::DEFAULT_BIAS);
    check_bias(bias)?;
    let (kind, db_path) = spec.split_once(':').expect("checked by is_learned");
    let kind = SamplerKind::from_name(kind).expect("local or experience");
    let db = load_db(Path::new(db_path), N)?;
    let canonical = piano_cli::planners::canonical_name(&args.planner);
    let rrt_connect = canonical == "rrt-connect";
    if !rrt_connect && !piano_sampling::registry::uses_valid_sampler(&canonical) {
        return Err(CliError::Input(format!(
            "--sampler {}: applies to rrt-connect, prm, lazy-prm, est and biest, not to {}",
            quoted(spec),
            quoted(&args.planner)
        )));
    }
    let Some(task) = task()? else {
        return Ok(None);
    };
    let local = piano_learn::sampler::LocalIndex::build(&db, task.frame);
    let (sampler, _) = sampler_for(kind, &db, &local, &task, bias, !rrt_connect);
    if rrt_connect {
        let mut params = RrtConnectParams::default();
        for (k, v) in &args.params {
            match (k.as_str(), v.parse::<f64>()) {
                ("range", Ok(r)) if r.is_finite() && r > 0.0 => params.range = Some(r),
                _ => {
                    return Err(CliError::Input(format!(
                        "--param {k}={v}: rrt-connect takes range, a positive distance"
                    )));
                }
            }
        }
        return Ok(Some(Box::new(RrtConnect::with_parts(
            params,
            sampler,
            piano_sampling::nn::default_nearest,
        ))));
    }
    piano_sampling::registry::make_planner::<RealVectorSpace<N>>(
        &canonical,
        &args.params,
        Some(sampler),
    )
    .map(Some)
    .map_err(|e| CliError::Input(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::parse_indices;

    #[test]
    fn index_lists() {
        assert_eq!(
            parse_indices("--problems", "1-3,7").unwrap(),
            vec![1, 2, 3, 7]
        );
        let e = parse_indices("--problems", "1-x").unwrap_err().to_string();
        assert!(e.contains("--problems") && e.contains("1-x"), "{e}");
        assert!(parse_indices("--problems", "5-2").is_err());
    }
}

//! `piano tamp`: task and motion planning (piano-tamp, TMKit's loop).
//!
//! ```text
//! piano tamp DOMAIN PROBLEM SCENE [--planner sat|search] [--constraint state|plan|objects]
//!            [--max-steps K] [--max-plans N] [--json] [--verbose] [--svg FILE]
//! ```
//!
//! The scene binds the PDDL to geometry: the planar blocks (format:
//! `crates/tamp/src/scene.rs`) or, when it names a `robot`, the arm on a table grid
//! (format: `crates/tamp/src/arm.rs`; trajectories are joint vectors). Exit status
//! 0 when a plan was refined, 1 when none exists within the horizon or the budget of task
//! plans, 2 for bad input.

use crate::error::{read_text, write_text};
use crate::{CliError, Outcome};
use piano_tamp::arm::{ArmProblem, ArmScene};
use piano_tamp::{
    ConstraintKind, Params, Problem, Status, TampResult, TaskPlanner, draw, solve, solve_with,
};
use std::path::PathBuf;

/// Arguments of `piano tamp`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The PDDL domain file.
    pub domain: PathBuf,
    /// The PDDL problem file.
    pub problem: PathBuf,
    /// The scene and binding file (JSON).
    pub scene: PathBuf,
    /// Task planner: sat (incremental SATPlan, failures as clauses) or search (GBFS with
    /// h_FF, failed actions pruned).
    #[arg(long, default_value = "sat")]
    pub planner: String,
    /// What a motion failure forbids: state (the action in that state, TMKit's default),
    /// plan (that plan; sat only) or objects (the action while the colliding blocks stay).
    #[arg(long, default_value = "state")]
    pub constraint: String,
    /// SATPlan's largest horizon (1 to 10 000).
    #[arg(long, default_value_t = 40, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    pub max_steps: u64,
    /// The most task plans proposed (1 to 1 000 000).
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub max_plans: u64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Tell the story on stderr: each task plan, each motion failure, each constraint.
    #[arg(long)]
    pub verbose: bool,
    /// Write the storyboard (the scene after each action) as SVG.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// Runs `piano tamp`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let planner = match args.planner.as_str() {
        "sat" => TaskPlanner::Sat,
        "search" => TaskPlanner::Search,
        other => {
            return Err(CliError::Input(format!(
                "--planner: unknown task planner {other:?}; known: sat, search"
            )));
        }
    };
    let Some(constraint) = ConstraintKind::parse(&args.constraint) else {
        return Err(CliError::Input(format!(
            "--constraint: unknown kind {:?}; known: state, plan, objects",
            args.constraint
        )));
    };
    let params = Params {
        planner,
        constraint,
        max_steps: args.max_steps as usize,
        max_plans: args.max_plans as usize,
    };
    let scene_text = read_text(&args.scene)?;
    let is_arm = serde_json::from_str::<serde_json::Value>(&scene_text)
        .is_ok_and(|v| v.get("robot").is_some());
    if is_arm {
        if args.svg.is_some() {
            return Err(CliError::Input(
                "--svg draws the planar storyboard; an arm scene's trajectories are joint vectors (use --json)".into(),
            ));
        }
        let problem = ArmProblem::load(&args.domain, &args.problem, &args.scene)
            .map_err(|e| CliError::Input(e.to_string()))?;
        let r = solve_with(&problem, &params).map_err(|e| CliError::Input(e.to_string()))?;
        return finish(&args, &r);
    }
    let text = |p: &PathBuf| read_text(p);
    let name = |p: &PathBuf| p.display().to_string();
    let problem = Problem::parse(
        &text(&args.domain)?,
        &name(&args.domain),
        &text(&args.problem)?,
        &name(&args.problem),
        &scene_text,
        &name(&args.scene),
    )
    .map_err(|e| CliError::Input(e.to_string()))?;
    let r = solve(&problem, &params).map_err(|e| CliError::Input(e.to_string()))?;
    if let Some(path) = &args.svg {
        write_text(path, &draw::storyboard(&problem, &r.steps))?;
        crate::error::say_written("storyboard", path, args.json);
    }
    finish(&args, &r)
}

/// Prints the story (with `--verbose`) and the report; the exit outcome.
fn finish<W: serde::Serialize>(args: &Args, r: &TampResult<W>) -> Result<Outcome, CliError> {
    if args.verbose {
        eprint!("{}", r.story());
    }
    let solved = r.status == Status::Solved;
    let mut report = String::new();
    if args.json {
        let steps: Vec<serde_json::Value> = r
            .steps
            .iter()
            .map(|s| {
                serde_json::json!({
                    "action": s.action,
                    "held": s.held,
                    "trajectory": s.trajectory,
                })
            })
            .collect();
        let (status, message) = match &r.status {
            Status::Solved => ("solved", None),
            Status::NoPlan(m) => ("no_plan", Some(m.clone())),
            Status::GaveUp(m) => ("gave_up", Some(m.clone())),
        };
        let out = serde_json::json!({
            "status": status,
            "message": message,
            "planner": args.planner,
            "constraint": args.constraint,
            "plan": r.steps.iter().map(|s| s.action.clone()).collect::<Vec<_>>(),
            "steps": steps,
            "task_plans": r.task_plans,
            "motion_failures": r.motion_failures,
            "constraints_added": r.constraints.len(),
            "constraints": r.constraints,
            "cached_actions": r.cache_hits,
            "times": {
                "total_s": r.times.total,
                "task_s": r.times.task,
                "motion_s": r.times.motion,
                "integration_s": r.times.integration,
            },
        });
        report.push_str(&format!("{out}\n"));
    } else if solved {
        report.push_str(&format!(
            "solved: {} actions, {} task plans, {} motion failures, {} constraints; {:.3} s (task {:.3}, motion {:.3}, integration {:.3})\n",
            r.steps.len(),
            r.task_plans,
            r.motion_failures,
            r.constraints.len(),
            r.times.total,
            r.times.task,
            r.times.motion,
            r.times.integration
        ));
        for s in &r.steps {
            report.push_str(&format!("{}\n", s.action));
        }
    } else {
        let m = match &r.status {
            Status::NoPlan(m) | Status::GaveUp(m) => m.as_str(),
            Status::Solved => "",
        };
        report.push_str(&format!("no solution: {m}\n"));
    }
    // A reader that closed the pipe (`| head`) has what it wanted: not an error.
    use std::io::Write as _;
    if let Err(e) = std::io::stdout().lock().write_all(report.as_bytes())
        && e.kind() != std::io::ErrorKind::BrokenPipe
    {
        return Err(CliError::io("stdout", e));
    }
    Ok(Outcome::from_found(solved))
}

/// `piano check` on a TAMP scene file (`*.tamp.json`): reads it as `piano tamp` does and
/// summarises it. The binding to a PDDL problem is checked only by `piano tamp`, which has
/// both files.
pub fn check_scene_file(path: &std::path::Path) -> Result<String, CliError> {
    let scene = piano_tamp::Scene::parse(&read_text(path)?, &path.display().to_string())
        .map_err(|e| CliError::Input(e.to_string()))?;
    Ok(format!(
        "TAMP scene: {} blocks, {} regions, {} obstacles",
        scene.blocks.len(),
        scene.regions.len(),
        scene.obstacles.len()
    ))
}

/// `piano check` on an arm TAMP scene file (`*.arm-tamp.json`): reads it and the robot it
/// names as `piano tamp` does (grasping link, home configuration, touch links, cells on
/// the table) and summarises it. As for planar scenes, the binding to a PDDL problem is
/// checked only by `piano tamp`.
pub fn check_arm_scene_file(path: &std::path::Path) -> Result<String, CliError> {
    let input = |e: piano_tamp::TampError| CliError::Input(e.to_string());
    let scene = ArmScene::parse(&read_text(path)?, &path.display().to_string()).map_err(input)?;
    let model = scene
        .load_model(path.parent().unwrap_or(std::path::Path::new(".")))
        .map_err(input)?;
    let name = model.name().to_string();
    let arm = scene.arm(model).map_err(input)?;
    Ok(format!(
        "arm TAMP scene: robot {name} grasping with {}, {} cells, {} blocks of {} m, {} spheres checked against the held block",
        arm.ik.link_name(),
        scene.cells.len(),
        scene.blocks.len(),
        scene.block_size,
        arm.held_spheres.len()
    ))
}

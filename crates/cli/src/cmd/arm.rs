//! `piano plan` on MotionBenchMaker problem files: a robot arm (the Panda by default)
//! among boxes, spheres and cylinders, planned by any registered geometric planner
//! through piano-arm's checker, or by piano-arm's specialised RRT-Connect
//! (`--planner arm-rrt-connect`). See docs/arm-format.md.

use super::plan::{Args, status_name, status_text, termination_of};
use crate::error::write_text;
use crate::{CliError, Outcome};
use piano_arm::{
    ArmChecker, ArmModel, ArmRrtConnect, ArmRrtConnectParams, LANES, MbmProblem, PANDA_RESOLUTION,
    ProblemSet,
};
use piano_cli::planners::{PlannerSetup, make_planner_with};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::text::{Fixed, nums, quoted};
use piano_cspace::{RealVectorSpace, StateSpace, seeded_rng};
use piano_sampling::PlannerOutcome;
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// The name of piano-arm's specialised planner on the command line.
pub const ARM_RRT_CONNECT: &str = "arm-rrt-connect";

/// The robot piano uses when a problem file's robot is the Panda and no
/// `--robot-urdf` is given: the spherised URDF and SRDF in the repository's fixtures.
fn bundled_panda_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/arm/panda"
    ))
}

/// Whether `text` is an MBM problem file: a JSON object with a `problems` array and a
/// `robot` or `joint_names` (a scene file has neither `problems` nor `joint_names`).
fn is_problem_set(text: &str) -> bool {
    let Ok(serde_json::Value::Object(map)) = serde_json::from_str::<serde_json::Value>(text) else {
        return false;
    };
    map.get("problems").is_some_and(|p| p.is_array())
        && (map.contains_key("robot") || map.contains_key("joint_names"))
}

/// Plans when `args.scene` is an MBM problem file; `None` for every other file. The
/// arm-only flags on another file are an error.
pub fn dispatch(args: &Args) -> Result<Option<Outcome>, CliError> {
    let json = args.scene.extension().is_some_and(|e| e == "json");
    let text = if json {
        Some(crate::error::read_text(&args.scene)?)
    } else {
        None
    };
    if !text.as_deref().is_some_and(is_problem_set) {
        for (flag, given) in [
            ("--problem", args.problem.is_some()),
            ("--html", args.html.is_some()),
            ("--robot-urdf", args.robot_urdf.is_some()),
            ("--robot-srdf", args.robot_srdf.is_some()),
            ("--bias", args.bias.is_some()),
            (
                "--sampler local:/experience:",
                args.sampler
                    .as_deref()
                    .is_some_and(super::learn::is_learned),
            ),
        ] {
            if given {
                return Err(CliError::Input(format!(
                    "{flag}: applies only to MBM problem files (JSON with \"problems\" and \"robot\"), and {} is not one",
                    args.scene.display()
                )));
            }
        }
        if args.planner == ARM_RRT_CONNECT {
            return Err(CliError::Input(format!(
                "--planner {ARM_RRT_CONNECT}: plans only MBM problem files (robot arms), and {} is not one",
                args.scene.display()
            )));
        }
        return Ok(None);
    }
    let text = text.expect("checked above");
    let file = args.scene.display().to_string();
    let input = |e: piano_arm::ArmError| CliError::Input(e.to_string());
    let set = ProblemSet::parse(&text, &file).map_err(input)?;
    for (flag, given) in [
        ("--goal-tolerance", args.goal_tolerance.is_some()),
        (
            "--sampler",
            args.sampler
                .as_deref()
                .is_some_and(|s| !super::learn::is_learned(s)),
        ),
        ("--simplify", args.simplify),
    ] {
        if given {
            return Err(CliError::Input(format!(
                "{flag}: not available for MBM arm problems ({file}); goals are exact configurations"
            )));
        }
    }
    let indices = || {
        set.problems
            .iter()
            .map(|p| p.index.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(index) = args.problem else {
        return Err(CliError::Input(format!(
            "{file}: a problem set of {} problems; choose one with --problem N (the problem's index: {})",
            set.problems.len(),
            indices()
        )));
    };
    let Some(problem) = set.problems.iter().find(|p| u64::from(p.index) == index) else {
        return Err(CliError::Input(format!(
            "--problem {index}: {file} has no problem with that index; its indices are {}",
            indices()
        )));
    };
    let model = load_model(&set, args)?;
    set.check_robot(&model).map_err(input)?;
    match model.dof() {
        7 => plan_arm::<7>(&set, problem, model, args).map(Some),
        6 => plan_arm::<6>(&set, problem, model, args).map(Some),
        n => Err(CliError::Input(format!(
            "robot \"{}\": piano plans arms of 6 or 7 joints, this one has {n}",
            model.name()
        ))),
    }
}

/// The robot: `--robot-urdf` (a spherised URDF: kinematics and spheres) with
/// `--robot-srdf`, or the bundled Panda when the file's robot is the Panda (or unnamed).
fn load_model(set: &ProblemSet, args: &Args) -> Result<ArmModel, CliError> {
    let input = |e: piano_arm::ArmError| CliError::Input(e.to_string());
    let (urdf, srdf) = match (&args.robot_urdf, &args.robot_srdf) {
        (Some(urdf), srdf) => (urdf.clone(), srdf.clone()),
        (None, Some(_)) => {
            return Err(CliError::Input(
                "--robot-srdf: needs --robot-urdf (the bundled Panda has its own SRDF)".into(),
            ));
        }
        (None, None) => {
            if let Some(robot) = &set.robot
                && !robot.eq_ignore_ascii_case("panda")
            {
                return Err(CliError::Input(format!(
                    "{}: robot {}: piano bundles only the Panda; name this robot's spherised URDF with --robot-urdf (and its SRDF with --robot-srdf)",
                    set.file,
                    quoted(robot)
                )));
            }
            let dir = bundled_panda_dir();
            (
                dir.join("panda_spherized.urdf"),
                Some(dir.join("panda.srdf")),
            )
        }
    };
    ArmModel::from_files(&urdf, &urdf, srdf.as_deref()).map_err(input)
}

/// The JSON `piano plan --json` prints for an arm problem: the fields of every
/// `piano plan`, and the re-check of the path in f64.
#[derive(Serialize)]
struct ArmReport {
    solved: bool,
    status: &'static str,
    stopped_by: Option<&'static str>,
    planner: String,
    problem: String,
    space: String,
    time_s: f64,
    path: Option<Vec<Vec<f64>>>,
    length: Option<f64>,
    collision_checks: u64,
    motion_checks: u64,
    iterations: u64,
    graph_states: usize,
    seed: u64,
    set: String,
    index: u32,
    robot: String,
    /// The position in the problem's `goals` of the goal the path ends at.
    goal_index: Option<usize>,
    /// Motion-check resolution of planning and of the f64 re-check (configurations per
    /// radian of joint-space distance).
    resolution: f64,
    /// Path segments the scalar f64 checker finds invalid at `resolution` (the start
    /// state counts as a segment of its own): 0 for every solved path.
    invalid_motions: Option<usize>,
    /// The same at 4 × `resolution`.
    invalid_motions_4x: Option<usize>,
}

/// Invalid pieces of `path` under the f64 checker at `resolution`: an invalid start
/// counts one, each invalid segment one.
fn invalid_pieces<const N: usize>(
    checker: &ArmChecker<N>,
    path: &[[f64; N]],
    resolution: f64,
) -> usize {
    let start = usize::from(path.first().is_some_and(|q| !checker.is_valid_f64(q)));
    start
        + path
            .windows(2)
            .filter(|w| !checker.check_motion_f64(&w[0], &w[1], resolution))
            .count()
}

fn plan_arm<const N: usize>(
    set: &ProblemSet,
    problem: &MbmProblem,
    model: ArmModel,
    args: &Args,
) -> Result<Outcome, CliError> {
    let input = |e: piano_arm::ArmError| CliError::Input(e.to_string());
    let label = format!("{} #{}", set.set, problem.index);
    let place = format!("{}: problem {}", set.file, problem.index);
    let robot = model.name().to_string();
    let resolution = PANDA_RESOLUTION;
    let checker =
        Arc::new(ArmChecker::<N>::new(model, set.environment(problem), resolution).map_err(input)?);
    let space = checker.space();
    let start = problem.start::<N>().map_err(input)?;
    let goals = problem.goals::<N>().map_err(input)?;
    let marked = if problem.valid {
        ""
    } else {
        " (the file marks this problem invalid)"
    };
    if let Some(why) = state_fault(&checker, &start) {
        return Err(CliError::Input(format!(
            "{place}: start: {} {why}{marked}",
            nums(&start)
        )));
    }
    let valid_goals: Vec<usize> = (0..goals.len())
        .filter(|&i| state_fault(&checker, &goals[i]).is_none())
        .collect();
    if valid_goals.is_empty() {
        let why = state_fault(&checker, &goals[0]).unwrap_or("is invalid");
        return Err(CliError::Input(format!(
            "{place}: goals: none of the {} goals is valid (goal 0: {} {why}){marked}",
            goals.len(),
            nums(&goals[0])
        )));
    }
    let mut termination = termination_of(args.time, args.iterations)?;
    let mut rng = seeded_rng(args.seed);
    let (outcome, planner_name, time_s, counts) = if args.planner == ARM_RRT_CONNECT {
        if args.sampler.is_some() || args.bias.is_some() {
            return Err(CliError::Input(format!(
                "--sampler/--bias: {ARM_RRT_CONNECT} draws its own samples; use --planner rrt-connect (or prm) with a learned sampler"
            )));
        }
        let mut params = ArmRrtConnectParams::default();
        for (k, v) in &args.params {
            match k.as_str() {
                "range" => {
                    params.range = v
                        .parse::<f64>()
                        .ok()
                        .filter(|r| r.is_finite() && *r > 0.0)
                        .ok_or_else(|| {
                            CliError::Input(format!(
                                "--param range={v}: takes a positive joint-space distance (radians)"
                            ))
                        })?
                }
                _ => {
                    return Err(CliError::Input(format!(
                        "--param {k}: {ARM_RRT_CONNECT} has one parameter, range"
                    )));
                }
            }
        }
        let goal_states: Vec<[f64; N]> = valid_goals.iter().map(|&i| goals[i]).collect();
        let mut planner = ArmRrtConnect::<N>::new(params);
        let clock = Instant::now();
        let outcome = planner.solve(&checker, &start, &goal_states, &mut termination, &mut rng);
        let time_s = clock.elapsed().as_secs_f64();
        let rake = checker.rake_counts();
        // The specialised planner checks states only in blocks of lanes.
        let counts = (rake.blocks * LANES as u64, rake.motions);
        (outcome, ARM_RRT_CONNECT.to_string(), time_s, counts)
    } else {
        let setup = PlannerSetup {
            params: args.params.clone(),
            sampler: None,
        };
        // --sampler local:DB / experience:DB: piano-learn's samplers.
        let learned = super::learn::learned_arm_planner::<N>(args, || {
            let goal_states = valid_goals.iter().map(|&i| goals[i]).collect();
            let task =
                piano_learn::arm::arm_task(label.clone(), checker.clone(), start, goal_states);
            Ok(Some(task))
        })?;
        let mut planner = match learned {
            Some(planner) => planner,
            None => {
                make_planner_with::<RealVectorSpace<N>>(&args.planner, &setup).map_err(|e| {
                    CliError::Input(format!(
                        "{e}; for arms also {ARM_RRT_CONNECT} (piano-arm's specialised RRT-Connect)"
                    ))
                })?
            }
        };
        let si = Arc::new(checker.clone().space_information());
        let mut only_valid = problem.clone();
        only_valid.goals = valid_goals
            .iter()
            .map(|&i| problem.goals[i].clone())
            .collect();
        let planning: PlanningProblem<RealVectorSpace<N>> =
            only_valid.planning_problem(si).map_err(input)?;
        let clock = Instant::now();
        let outcome: PlannerOutcome<[f64; N]> =
            planner.solve(&planning, &mut termination, &mut rng);
        let time_s = clock.elapsed().as_secs_f64();
        let c = planning.si.counts();
        (
            outcome,
            planner.name().to_string(),
            time_s,
            (c.state_checks, c.motion_checks),
        )
    };
    let exact = outcome.status.is_exact();
    let stop = termination.stop_reason();
    let path = outcome.path.as_deref();
    let invalid = path.map(|p| invalid_pieces(&checker, p, resolution));
    let invalid_4x = path.map(|p| invalid_pieces(&checker, p, 4.0 * resolution));
    // A path the f64 checker rejects at the planning resolution is no solution.
    let rechecked = invalid == Some(0);
    if exact && !rechecked {
        eprintln!(
            "piano: {label}: the planner's path has {} segments the f64 re-check rejects; reported unsolved",
            invalid.unwrap_or(0)
        );
    }
    let solved = exact && rechecked;
    let goal_index = path
        .and_then(|p| p.last())
        .and_then(|end| goals.iter().position(|g| g == end));
    let length = path.map(|p| {
        p.windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .sum::<f64>()
            + 0.0
    });
    if args.json {
        let report = ArmReport {
            solved,
            status: status_name(outcome.status, stop),
            stopped_by: stop.map(piano_sampling::StopReason::as_str),
            planner: planner_name.clone(),
            problem: label.clone(),
            space: space.name(),
            time_s,
            path: path.map(|p| p.iter().map(|q| q.to_vec()).collect()),
            length,
            collision_checks: counts.0,
            motion_checks: counts.1,
            iterations: outcome.stats.iterations,
            graph_states: outcome.stats.graph_states,
            seed: args.seed,
            set: set.set.clone(),
            index: problem.index,
            robot,
            goal_index,
            resolution,
            invalid_motions: invalid,
            invalid_motions_4x: invalid_4x,
        };
        println!(
            "{}",
            serde_json::to_string(&report).expect("plain data serialises")
        );
    } else if solved {
        println!(
            "{label}: solved by {planner_name} in {time_s:.3} s: {} states, length {} ({} collision checks, {} iterations, seed {}); f64 re-check: 0 invalid at resolution {resolution}, {} at {}",
            path.map_or(0, |p| p.len()),
            Fixed(length.unwrap_or(0.0), 4),
            counts.0,
            outcome.stats.iterations,
            args.seed,
            invalid_4x.unwrap_or(0),
            4.0 * resolution
        );
    } else {
        println!(
            "{label}: no solution ({}) by {planner_name} after {time_s:.3} s and {} iterations ({} collision checks, seed {})",
            if exact {
                "the path failed the f64 re-check".to_string()
            } else {
                status_text(outcome.status, stop)
            },
            outcome.stats.iterations,
            counts.0,
            args.seed
        );
    }
    if let Some(html_path) = &args.html {
        let shown: Vec<[f64; N]> = match path {
            Some(p) => p.to_vec(),
            None => vec![start, goals[valid_goals[0]]],
        };
        let options = piano_arm::draw::DrawOptions {
            title: format!(
                "{label}: {}",
                if solved {
                    format!("{planner_name}, length {}", Fixed(length.unwrap_or(0.0), 3))
                } else {
                    "no solution (start and goal)".to_string()
                }
            ),
            ..Default::default()
        };
        let html =
            piano_arm::draw::player_html(checker.model(), checker.environment(), &shown, &options)
                .map_err(input)?;
        write_text(html_path, &html)?;
        if !args.json {
            println!("player written to {}", html_path.display());
        }
    }
    if let Some(svg_path) = &args.svg {
        // The path when there is one; else the start and the first valid goal.
        let shown: Vec<[f64; N]> = match path {
            Some(p) => p.to_vec(),
            None => vec![start, goals[valid_goals[0]]],
        };
        let title = format!(
            "{label}: {}",
            if solved {
                format!("{planner_name}, length {}", Fixed(length.unwrap_or(0.0), 3))
            } else {
                "no solution (start and goal)".to_string()
            }
        );
        let options = piano_arm::draw::DrawOptions {
            title,
            ..Default::default()
        };
        let svg = piano_arm::draw::orthographic_svg(
            checker.model(),
            checker.environment(),
            &shown,
            &options,
        )
        .map_err(input)?;
        write_text(svg_path, &svg)?;
        if !args.json {
            println!("picture written to {}", svg_path.display());
        }
    }
    Ok(Outcome::from_found(solved))
}

/// Why a configuration cannot be a start or goal, if it cannot.
fn state_fault<const N: usize>(checker: &ArmChecker<N>, q: &[f64; N]) -> Option<&'static str> {
    if !checker.model().within_limits(q) {
        Some("is outside the joint limits")
    } else if !checker.is_valid_f64(q) {
        Some("is in collision")
    } else {
        None
    }
}

/// `piano check` on an MBM problem file: the file against the bundled Panda (its
/// spherised URDF and SRDF) through [`piano_arm::check_problem_files`]. `None` when the
/// JSON file is not an MBM problem set.
pub fn check_problem_set_file(path: &std::path::Path) -> Result<Option<String>, CliError> {
    let text = crate::error::read_text(path)?;
    // A file that does not parse but names `problems` is taken for a broken problem set,
    // so that the reader's error (file, line) is what is reported.
    let broken =
        serde_json::from_str::<serde_json::Value>(&text).is_err() && text.contains("\"problems\"");
    if !is_problem_set(&text) && !broken {
        return Ok(None);
    }
    let dir = bundled_panda_dir();
    let urdf = dir.join("panda_spherized.urdf");
    let report = piano_arm::check_problem_files(path, &urdf, &urdf, Some(&dir.join("panda.srdf")))
        .map_err(|e| CliError::Input(e.to_string()))?;
    let mut summary = format!(
        "MBM problem set {}, robot {} ({} joints, {} spheres, {} self-collision pairs): {} problems ({} marked valid), {} obstacles",
        quoted(&report.set),
        quoted(&report.robot),
        report.dof,
        report.spheres,
        report.self_pairs,
        report.problems,
        report.marked_valid,
        report.obstacles
    );
    for (what, list) in [
        ("colliding start", &report.colliding_starts),
        ("every goal colliding", &report.colliding_goals),
    ] {
        if !list.is_empty() {
            summary.push_str(&format!(
                "; marked valid but {what}: problems {}",
                list.iter()
                    .map(|i| i.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
    }
    Ok(Some(summary))
}

/// `piano check` on a URDF: its kinematic tree, and its sphere model when its collision
/// geometry is spheres (a URDF with meshes has none; that is said, not failed).
pub fn check_urdf_file(path: &std::path::Path) -> Result<String, CliError> {
    let robot =
        piano_arm::Robot::from_urdf_file(path).map_err(|e| CliError::Input(e.to_string()))?;
    let movable = robot
        .joints
        .iter()
        .filter(|j| j.kind != piano_arm::JointKind::Fixed)
        .count();
    let spheres = match piano_arm::SphereModel::from_urdf_file(path) {
        Ok(s) => format!(
            "{} collision spheres",
            s.links.iter().map(|(_, v)| v.len()).sum::<usize>()
        ),
        Err(piano_arm::ArmError::NotASphere { .. }) => {
            "collision geometry not spheres (no sphere model)".to_string()
        }
        Err(e) => return Err(CliError::Input(e.to_string())),
    };
    Ok(format!(
        "URDF robot {}: {} links, {} joints ({movable} movable), {spheres}",
        quoted(&robot.name),
        robot.links.len(),
        robot.joints.len()
    ))
}

/// `piano check` on an SRDF: its disabled self-collision pairs.
pub fn check_srdf_file(path: &std::path::Path) -> Result<String, CliError> {
    let pairs = piano_arm::DisabledPairs::from_srdf_file(path)
        .map_err(|e| CliError::Input(e.to_string()))?;
    Ok(format!(
        "SRDF: {} disabled collision pairs",
        pairs.pairs.len()
    ))
}

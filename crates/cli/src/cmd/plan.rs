//! `piano plan`: plan a path for the robot of a scene file.

use crate::error::write_text;
use crate::{CliError, Outcome};
use piano_cli::draw::{self, ChainView, DiscView, PlanPicture, PolygonView, SceneView, TopView};
use piano_cli::planners::{PlannerSetup, make_planner_with, ompl_name};
use piano_collision::omplapp::{OmplAppProblem, OmplSpace};
use piano_collision::scene::{ChainVisitor, Robot, Scene, SceneProblem, SpaceKind, Workspace};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::text::{Fixed, Num, nums, quoted};
use piano_cspace::{Real, RealVectorSpace, StateSpace, TorusSpace, seeded_rng};
use piano_geom::{Aabb2, Vec3};
use piano_sampling::{PlannerStatus, StopReason, Termination};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `piano plan`.
#[derive(clap::Args, Debug, Clone)]
#[command(after_long_help = piano_cli::choices::plan_help())]
pub struct Args {
    /// The scene file (`*.scene.json`, see docs/scene-format.md), an OMPL.app `.cfg` or
    /// a MotionBenchMaker problem set (with --problem).
    #[arg(
        required_unless_present = "list_params",
        default_value = "-",
        hide_default_value = true
    )]
    pub scene: PathBuf,
    /// The planner: one of those listed below (--help), in piano's or OMPL's spelling.
    #[arg(long, default_value = "rrt-connect")]
    pub planner: String,
    /// Print the --planner's parameters (name, type, range, default) and exit; no
    /// scene is needed.
    #[arg(long)]
    pub list_params: bool,
    /// Wall-time limit in seconds, > 0 (default 10 when no iteration limit is given).
    #[arg(long, visible_alias = "time-limit", value_name = "S")]
    pub time: Option<Real>,
    /// Iteration limit (planner iterations; deterministic across machines).
    #[arg(long, value_name = "N")]
    pub iterations: Option<u64>,
    /// Seed of the random generator.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write a picture of the scene, the planner's graph and the path.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write an animated SVG of the planner's growth (tree edges appearing, RRT*'s
    /// rewiring and pruning, each better path; SE(2)/SE(3): positions), playable in a
    /// browser; rrt, rrt-connect, est, biest, rrt-star and informed-rrt-star record it.
    /// The first 6000 events are animated one by one (over 8 s, at most 400 frames), the
    /// rest of the graph appears whole in the last frame.
    #[arg(long, value_name = "FILE")]
    pub animate: Option<PathBuf>,
    /// Arm problem sets: write a self-contained HTML page that plays the path in 3D.
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// Override the scene's goal tolerance.
    #[arg(long = "goal-tolerance")]
    pub goal_tolerance: Option<Real>,
    /// A planner parameter, OMPL's name: `--param range=10` (repeatable). For a .cfg,
    /// the cfg's own `[planner]` settings apply first.
    #[arg(long = "param", value_parser = parse_param)]
    pub params: Vec<(String, String)>,
    /// Shorten and smooth the path afterwards (vertex reduction, shortcuts, B-spline
    /// smoothing; at most one second), keeping it valid.
    #[arg(long)]
    pub simplify: bool,
    /// The valid-state sampler for PRM, Lazy PRM, EST and BiEST: uniform, gaussian,
    /// bridge_test, obstacle_based, max_clearance (a .cfg's `sampler` applies by default).
    #[arg(long)]
    pub sampler: Option<String>,
    /// With `--sampler local:DB` or `experience:DB` (arm problems): the probability λ of
    /// drawing from the learned distribution (default 0.5).
    #[arg(long)]
    pub bias: Option<Real>,
    /// For an MBM problem file (a set of arm problems): the `index` of the problem to
    /// plan (see docs/arm-format.md).
    #[arg(long)]
    pub problem: Option<u64>,
    /// For an MBM problem file: the robot's spherised URDF (kinematics and collision
    /// spheres); default: the Panda in fixtures/arm/panda.
    #[arg(long = "robot-urdf")]
    pub robot_urdf: Option<PathBuf>,
    /// For an MBM problem file: the robot's SRDF (link pairs not checked); only with
    /// --robot-urdf.
    #[arg(long = "robot-srdf")]
    pub robot_srdf: Option<PathBuf>,
    /// For an OMPL.app `.cfg`: the robot mesh's reference point `X,Y[,Z]` (the point
    /// OMPL.app moves to the robot frame's origin), for a mesh whose point piano cannot
    /// compute the way OMPL.app does (a format read only through its `.obj` conversion,
    /// such as PLY; the error then names this flag). Overrides the cfg's
    /// `problem.robot_centre` and the computed mean. Z is required for SE(3) problems
    /// and ignored for SE(2), as OMPL.app ignores it.
    #[arg(long = "robot-centre", value_name = "X,Y[,Z]", value_parser = parse_robot_centre, allow_hyphen_values = true)]
    pub robot_centre: Option<RobotCentre>,
}

/// The value of `--robot-centre`: a point, and whether its z was given (an SE(3)
/// problem needs it; a planar one ignores it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotCentre {
    /// The point (z = 0 when only `X,Y` was given).
    pub point: Vec3,
    /// Whether the flag gave a z.
    pub has_z: bool,
}

/// Parses `X,Y` or `X,Y,Z` (finite numbers) for `--robot-centre`.
fn parse_robot_centre(s: &str) -> Result<RobotCentre, String> {
    let numbers: Option<Vec<Real>> = s
        .split(',')
        .map(|t| t.trim().parse::<Real>().ok().filter(|x| x.is_finite()))
        .collect();
    match numbers.as_deref() {
        Some(&[x, y]) => Ok(RobotCentre {
            point: Vec3::new(x, y, 0.0),
            has_z: false,
        }),
        Some(&[x, y, z]) => Ok(RobotCentre {
            point: Vec3::new(x, y, z),
            has_z: true,
        }),
        _ => Err(format!(
            "expected two or three finite numbers separated by commas (X,Y or X,Y,Z), got {s:?}"
        )),
    }
}

fn parse_param(s: &str) -> Result<(String, String), String> {
    s.split_once('=')
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .ok_or_else(|| format!("expected key=value, got {s:?}"))
}

/// The JSON `piano plan --json` prints.
#[derive(Serialize)]
struct PlanReport {
    solved: bool,
    /// [`status_name`]: the planner's status, naming the limit that stopped it.
    status: &'static str,
    /// The limit that stopped the run (`null` when the planner finished on its own).
    stopped_by: Option<&'static str>,
    planner: String,
    problem: String,
    space: String,
    time_s: Real,
    path: Option<Vec<Vec<Real>>>,
    length: Option<Real>,
    collision_checks: u64,
    motion_checks: u64,
    iterations: u64,
    graph_states: usize,
    seed: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    simplified_path: Option<Vec<Vec<Real>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    simplified_length: Option<Real>,
    /// The best cost found (the last improvement of an optimising planner; the path
    /// length otherwise).
    best_cost: Option<Real>,
    /// Every improvement of the best cost: `[seconds, cost]` (optimising planners).
    cost_history: Vec<[Real; 2]>,
    /// The certified optimum (point or disc robot among polygons, path length): no path
    /// is shorter than `optimum`, and one of length `optimum_upper` exists.
    #[serde(skip_serializing_if = "Option::is_none")]
    optimum: Option<Real>,
    #[serde(skip_serializing_if = "Option::is_none")]
    optimum_upper: Option<Real>,
    /// `(best_cost − optimum) / optimum`: the relative gap is at most this.
    #[serde(skip_serializing_if = "Option::is_none")]
    gap: Option<Real>,
}

/// Runs `piano plan`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    if args.list_params {
        return list_params(&args.planner);
    }
    check_flags(&args)?;
    if args.animate.is_some()
        && (super::kino::is_kino_planner(&args.planner)
            || args.planner == super::arm::ARM_RRT_CONNECT)
    {
        return Err(CliError::Input(format!(
            "--animate: planner {} does not record its growth; the geometric tree planners do (see --help)",
            quoted(&args.planner)
        )));
    }
    // MotionBenchMaker problem files: robot arms.
    if let Some(outcome) = super::arm::dispatch(&args)? {
        return Ok(outcome);
    }
    // Kinodynamic planners and problems (a scene's `system`, a cfg's `control`).
    if let Some(outcome) = super::kino::dispatch(&args)? {
        return Ok(outcome);
    }
    if args.scene.extension().is_some_and(|e| e == "cfg") {
        return plan_cfg(&args);
    }
    let mut scene = Scene::load(&args.scene).map_err(|e| CliError::Input(e.to_string()))?;
    if let Some(t) = args.goal_tolerance {
        scene = scene
            .with_goal_tolerance(t)
            .map_err(|e| CliError::Input(e.to_string()))?;
    }
    plan_scene(&scene, &args)
}

/// The checks of flags that need no file: numbers in range, a sampler only for the
/// planners that use one.
fn check_flags(args: &Args) -> Result<(), CliError> {
    if let Some(t) = args.goal_tolerance
        && !(t >= 0.0 && t.is_finite())
    {
        return Err(CliError::Input(format!(
            "--goal-tolerance must be a non-negative number, got {}",
            Num(t)
        )));
    }
    if args.robot_centre.is_some() && args.scene.extension().is_none_or(|e| e != "cfg") {
        return Err(CliError::Input(format!(
            "--robot-centre: applies only to OMPL.app .cfg problems, and {} is not one",
            args.scene.display()
        )));
    }
    if args.iterations == Some(0) {
        return Err(CliError::Input(
            "--iterations must be at least 1 (0 stops every planner before it starts)".into(),
        ));
    }
    if let Some(s) = &args.sampler
        && !super::learn::is_learned(s)
        && !piano_cli::planners::uses_valid_sampler(&args.planner)
    {
        return Err(CliError::Input(format!(
            "--sampler {}: planner {} draws its own samples and would ignore it; --sampler applies to prm, lazy-prm, est, biest, prm-star and fmt-star",
            quoted(s),
            quoted(&args.planner)
        )));
    }
    termination_of(args.time, args.iterations)?;
    Ok(())
}

/// Plans on a loaded scene (also used by `piano demo`): the scene's typed problem, and a
/// picture view that fits its robot.
pub fn plan_scene(scene: &Scene, args: &Args) -> Result<Outcome, CliError> {
    let problem = scene
        .problem()
        .map_err(|e| CliError::Input(e.to_string()))?;
    let label = SceneLabel {
        name: scene.name().to_string(),
        source: scene.source().to_string(),
        optimum: certified_optimum(scene),
    };
    let (lo, hi) = (scene.bounds_min(), scene.bounds_max());
    match (problem, scene.robot(), scene.workspace()) {
        (SceneProblem::R2(p), Robot::Point(r), _) => {
            let view = DiscView {
                world: r.world.clone(),
                bounds: bounds2(scene),
                radius: 0.0,
            };
            run_planner(p, &view, &label, args)
        }
        (SceneProblem::R2(p), Robot::Disc(r), _) => {
            run_planner(p, &DiscView::disc(r, lo, hi), &label, args)
        }
        (SceneProblem::SE2(p), Robot::Polygon(r), _) => {
            let view = PolygonView {
                robot: r.clone(),
                bounds: bounds2(scene),
            };
            run_planner(p, &view, &label, args)
        }
        (SceneProblem::SE2(p), Robot::Mesh(r), _) => {
            run_planner(p, &TopView::mesh(r, lo, hi), &label, args)
        }
        (SceneProblem::R3(p), Robot::Sphere(r), Workspace::Spatial(w)) => {
            let view = TopView {
                world: w.clone(),
                bounds: bounds2(scene),
                robot_vertices: vec![],
                radius: r.radius,
            };
            run_planner(p, &view, &label, args)
        }
        (SceneProblem::SE3(p), Robot::Mesh(r), _) => {
            run_planner(p, &TopView::mesh(r, lo, hi), &label, args)
        }
        (SceneProblem::Chain(p), Robot::Chain(c), _) => {
            let limits = (scene.kind() == SpaceKind::Rn).then(|| (lo.to_vec(), hi.to_vec()));
            p.visit_chain(PlanChain {
                view: ChainView::new(c, limits),
                label: &label,
                args,
            })
        }
        // The scene loader pairs every space with its robots.
        (_, _, _) => Err(CliError::Input(format!(
            "{}: the scene's robot does not fit its space {:?}",
            scene.source(),
            scene.kind()
        ))),
    }
}

/// Plans a chain's problem, for whichever joint count it has.
struct PlanChain<'a> {
    view: ChainView,
    label: &'a SceneLabel,
    args: &'a Args,
}

impl ChainVisitor for PlanChain<'_> {
    type Output = Result<Outcome, CliError>;
    fn rn<const N: usize>(self, problem: PlanningProblem<RealVectorSpace<N>>) -> Self::Output {
        run_planner(problem, &self.view, self.label, self.args)
    }
    fn tn<const N: usize>(self, problem: PlanningProblem<TorusSpace<N>>) -> Self::Output {
        run_planner(problem, &self.view, self.label, self.args)
    }
}

/// Plans on an OMPL.app `.cfg` problem.
fn plan_cfg(args: &Args) -> Result<Outcome, CliError> {
    let problem = load_cfg(args)?;
    if let Some(control) = &problem.control {
        return Err(CliError::Input(format!(
            "{}: a control problem ({control}); geometric planners cannot drive a car",
            problem.source
        )));
    }
    let mut params = problem.planner_params(&ompl_name(&args.planner));
    params.extend(args.params.iter().cloned());
    known_sampler(&problem)?;
    let sampler = args
        .sampler
        .clone()
        .or_else(|| (problem.sampler != "uniform").then(|| problem.sampler.clone()));
    let args = Args {
        params,
        sampler,
        ..args.clone()
    };
    let tolerance = args.goal_tolerance.unwrap_or(problem.goal_threshold);
    let view = TopView::mesh(&problem.robot, &problem.bounds_min, &problem.bounds_max);
    let label = SceneLabel {
        name: problem.name.clone(),
        source: problem.source.clone(),
        optimum: None,
    };
    // The loader has checked the bounds, so both spaces can be built; say so if not.
    let unbuildable = || no_space(&problem);
    match problem.space {
        OmplSpace::SE2 => {
            let p = problem
                .se2_problem()
                .ok_or_else(unbuildable)?
                .with_goal_tolerance(tolerance);
            run_planner(p, &view, &label, &args)
        }
        OmplSpace::SE3 => {
            let p = problem
                .se3_problem()
                .ok_or_else(unbuildable)?
                .with_goal_tolerance(tolerance);
            run_planner(p, &view, &label, &args)
        }
    }
}

/// Loads `piano plan`'s cfg with `--robot-centre` if given; an SE(3) problem needs the
/// flag's z.
pub(crate) fn load_cfg(args: &Args) -> Result<OmplAppProblem, CliError> {
    let given = args.robot_centre;
    let problem = OmplAppProblem::load_with_centre(&args.scene, given.map(|c| c.point))
        .map_err(|e| CliError::Input(e.to_string()))?;
    if given.is_some_and(|c| !c.has_z) && problem.space == OmplSpace::SE3 {
        return Err(CliError::Input(format!(
            "--robot-centre: {} is an SE(3) problem; give the point as X,Y,Z",
            problem.source
        )));
    }
    Ok(problem)
}

/// `--list-params`: the planner's parameters from its registry.
fn list_params(name: &str) -> Result<Outcome, CliError> {
    if name == super::arm::ARM_RRT_CONNECT {
        println!(
            "{name}: piano-arm's RRT-Connect for MotionBenchMaker arm problems\n{}",
            piano_cli::choices::params_table(&[piano_sampling::param::ParamDef::new(
                "range",
                piano_sampling::param::ParamRange::Positive,
                // A one-shot print before exit: leaking the formatted line is harmless.
                Box::leak(
                    format!(
                        "the longest extension, joint-space L2 in radians (default {})",
                        Num(piano_arm::ArmRrtConnectParams::default().range)
                    )
                    .into_boxed_str(),
                ),
            )])
        );
        return Ok(Outcome::Success);
    }
    let info = piano_cli::choices::find_planner(name).ok_or_else(|| {
        CliError::Input(format!(
            "--planner {}: not a planner piano knows; `piano plan --help` lists them",
            quoted(name)
        ))
    })?;
    println!("{}: {}", info.name, info.doc);
    if info.params.is_empty() {
        println!("(no parameters)");
    } else {
        print!("{}", piano_cli::choices::params_table(info.params));
    }
    Ok(Outcome::Success)
}

/// How a problem is named in output.
pub struct SceneLabel {
    /// Display name.
    pub name: String,
    /// The file, for messages.
    pub source: String,
    /// The certified shortest length `(lower, upper)`, where it is known.
    pub optimum: Option<(Real, Real)>,
}

/// The certified optimum of a point or disc robot among the obstacles of an R2 scene
/// (`None` for other scenes, or when there is no path): `(lower, upper)`.
fn certified_optimum(scene: &Scene) -> Option<(Real, Real)> {
    let world = scene.planar_world()?;
    let c = piano_optimal::certify::certify(&world, 64).ok()?;
    let c = c.with_goal_tolerance(scene.goal_tolerance());
    Some((c.lower, c.upper))
}

fn bounds2(scene: &Scene) -> Aabb2 {
    Aabb2::new(
        piano_geom::Vec2::new(scene.bounds_min()[0], scene.bounds_min()[1]),
        piano_geom::Vec2::new(scene.bounds_max()[0], scene.bounds_max()[1]),
    )
}

/// The termination condition the arguments ask for.
pub fn termination_of(
    time: Option<Real>,
    iterations: Option<u64>,
) -> Result<Termination, CliError> {
    // Longer limits would be capped silently by the termination condition.
    if let Some(t) = time
        && !(t > 0.0 && t <= 1e9)
    {
        return Err(CliError::Input(format!(
            "--time must be a number of seconds > 0 and <= 1e9, got {}",
            Num(t)
        )));
    }
    Ok(match (time, iterations) {
        (None, None) => Termination::time(10.0),
        (Some(t), None) => Termination::time(t),
        (None, Some(n)) => Termination::iterations(n),
        (Some(t), Some(n)) => Termination::time(t).with_iterations(n),
    })
}

fn run_planner<S: StateSpace + Clone + 'static>(
    problem: PlanningProblem<S>,
    view: &dyn SceneView<S>,
    scene: &SceneLabel,
    args: &Args,
) -> Result<Outcome, CliError> {
    let setup = PlannerSetup {
        params: args.params.clone(),
        sampler: args.sampler.clone(),
    };
    let mut planner = make_planner_with::<S>(&args.planner, &setup).map_err(CliError::Input)?;
    let mut termination = termination_of(args.time, args.iterations)?;
    endpoints_valid(&problem, &scene.source)?;
    let mut rng = seeded_rng(args.seed);
    let recorder = piano_cli::animate::recorder_for(&mut *planner, args.animate.as_deref())
        .map_err(CliError::Input)?;
    let clock = Instant::now();
    let what = format!("{} on {}", planner.name(), scene.name);
    let progress = piano_cli::progress::Progress::start(
        &what,
        termination.time_limit().map(|t| t.as_secs_f64()),
        args.json,
    );
    if progress.is_shown() {
        // The live line reads the planner's recorder: the animation's, or one that only
        // counts (recording never changes the answer; without a terminal none is set).
        let live = match &recorder {
            Some(r) => Some(r.clone()),
            None => {
                let r = piano_sampling::record::Recorder::counting();
                planner.set_recorder(Some(r.clone())).then_some(r)
            }
        };
        if let Some(r) = live {
            let count = problem.si.clone();
            progress.watch(&what, move || {
                let s = r.summary();
                let best = s
                    .best_cost
                    .map_or("no path yet".to_string(), |c| format!("best cost {c:.4}"));
                format!(
                    "{} graph states, {} collision checks, {best}",
                    s.states,
                    count.counts().state_checks
                )
            });
        }
    }
    let outcome = planner.solve(&problem, &mut termination, &mut rng);
    progress.finish();
    let time_s = clock.elapsed().as_secs_f64();
    let stop = termination.stop_reason();
    let counts = problem.si.counts();
    let space = problem.space();
    let solved = outcome.status.is_exact();
    // `+ 0.0` turns a length of -0 into 0.
    let length = outcome
        .path
        .as_ref()
        .map(|p| problem.si.path_length(p) + 0.0);
    let simplified = match (&outcome.path, args.simplify) {
        (Some(p), true) => {
            let mut q = p.clone();
            piano_sampling::simplify::simplify(
                &problem.si,
                &mut q,
                &mut Termination::time(1.0).with_iterations(1000),
                &mut rng,
            );
            Some(q)
        }
        _ => None,
    };
    let simplified_length = simplified.as_ref().map(|p| problem.si.path_length(p) + 0.0);
    let progress = planner.progress();
    let best_cost = match progress.last() {
        Some(p) => Some(p.best_cost),
        None if solved => length,
        None => None,
    };
    let length_objective = args
        .params
        .iter()
        .all(|(k, v)| k != "objective" || v == "length" || v == "path_length");
    let optimum = scene.optimum.filter(|_| length_objective);
    let gap = match (optimum, best_cost) {
        (Some((lower, _)), Some(c)) if lower > 0.0 => Some((c - lower) / lower),
        _ => None,
    };
    if args.json {
        let report = PlanReport {
            solved,
            status: status_name(outcome.status, stop),
            stopped_by: stop.map(StopReason::as_str),
            planner: planner.name().to_string(),
            problem: scene.name.clone(),
            space: space.name(),
            time_s,
            path: outcome
                .path
                .as_ref()
                .map(|p| p.iter().map(|s| space.coordinates(s)).collect()),
            length,
            collision_checks: counts.state_checks,
            motion_checks: counts.motion_checks,
            iterations: outcome.stats.iterations,
            graph_states: outcome.stats.graph_states,
            seed: args.seed,
            simplified_path: simplified
                .as_ref()
                .map(|p| p.iter().map(|s| space.coordinates(s)).collect()),
            simplified_length,
            best_cost,
            cost_history: progress.iter().map(|p| [p.time, p.best_cost]).collect(),
            optimum: optimum.map(|o| o.0),
            optimum_upper: optimum.map(|o| o.1),
            gap,
        };
        println!(
            "{}",
            serde_json::to_string(&report).expect("plain data serialises")
        );
    } else {
        match (&outcome.path, outcome.status) {
            (Some(p), PlannerStatus::ExactSolution) => println!(
                "{}: solved by {} in {:.3} s: {} states, length {} ({} collision checks, {} graph states, seed {})",
                scene.name,
                planner.name(),
                time_s,
                p.len(),
                Fixed(length.unwrap_or(0.0), 4),
                counts.state_checks,
                outcome.stats.graph_states,
                args.seed
            ),
            (_, status) => println!(
                "{}: no solution ({}) by {} after {:.3} s and {} iterations ({} collision checks, seed {})",
                scene.name,
                status_text(status, stop),
                planner.name(),
                time_s,
                outcome.stats.iterations,
                counts.state_checks,
                args.seed
            ),
        }
    }
    if let (Some(l), false) = (simplified_length, args.json) {
        println!("simplified: length {}", Fixed(l, 4));
    }
    if !args.json && !progress.is_empty() {
        print!(
            "best cost {} after {} improvements",
            Fixed(best_cost.unwrap_or(Real::INFINITY), 4),
            progress.len()
        );
        match (optimum, gap) {
            (Some((lower, _)), Some(g)) => println!(
                " (certified optimum {}, gap at most {}%)",
                Fixed(lower, 4),
                Fixed(100.0 * g, 2)
            ),
            _ => println!(),
        }
    }
    if let Some(svg_path) = &args.svg {
        let graph = planner.graph();
        let title = format!(
            "{} — {} {} ({} graph states)",
            scene.name,
            planner.name(),
            if solved {
                format!("path length {}", Fixed(length.unwrap_or(0.0), 3))
            } else {
                format!("no solution: {}", status_text(outcome.status, stop))
            },
            graph.states.len()
        );
        let picture = PlanPicture {
            space,
            graph: &graph,
            path: outcome.path.as_deref(),
            simplified: simplified.as_deref(),
            start: &problem.start,
            goal: problem.goal.state(),
            title,
        };
        let workspace = draw::draw_plan(view, &picture);
        let svg = match view.extra_panel(&picture) {
            Some(panel) => piano_geom::svg::side_by_side(vec![workspace, panel], 16.0),
            None => workspace.finish(),
        };
        write_text(svg_path, &svg)?;
        if !args.json {
            println!("picture written to {}", svg_path.display());
        }
    }
    if let (Some(path), Some(recorder)) = (&args.animate, recorder) {
        let graph = planner.graph();
        let picture = PlanPicture {
            space,
            graph: &graph,
            path: outcome.path.as_deref(),
            simplified: None,
            start: &problem.start,
            goal: problem.goal.state(),
            title: format!(
                "{} — {} growing (seed {})",
                scene.name,
                planner.name(),
                args.seed
            ),
        };
        let (svg, stats) = piano_cli::animate::animate_plan(view, &picture, &recorder.take());
        write_text(path, &svg)?;
        if !args.json {
            println!("animation written to {} ({stats})", path.display());
        }
    }
    Ok(Outcome::from_found(solved))
}

/// A start or goal outside the space's bounds or in collision is a mistake in the input
/// (exit status 2), not a problem without a solution: the error names the file, the state
/// and what is wrong with it.
fn endpoints_valid<S: StateSpace>(
    problem: &PlanningProblem<S>,
    source: &str,
) -> Result<(), CliError> {
    let space = problem.space();
    let states = [
        ("start", Some(&problem.start)),
        ("goal", problem.goal.state()),
    ];
    for (what, state) in states {
        let Some(state) = state else { continue };
        let at = nums(&space.coordinates(state));
        if !space.satisfies_bounds(state) {
            return Err(CliError::Input(format!(
                "{source}: {what}: {at} is outside the bounds of the space {}",
                space.name()
            )));
        }
        // The checker itself, so the reported collision-check counts stay the planner's.
        if !problem.si.checker().is_valid(state) {
            return Err(CliError::Input(format!(
                "{source}: {what}: {at} is in collision"
            )));
        }
    }
    Ok(())
}

/// The JSON `status` of a planning run: the planner's status, with the limit that
/// stopped a run without a solution named (`time_limit`, `iteration_limit`,
/// `cost_threshold`, `memory_limit`, `cancelled`) instead of a bare "timeout".
pub fn status_name(status: PlannerStatus, stop: Option<StopReason>) -> &'static str {
    match status {
        PlannerStatus::ExactSolution => "exact_solution",
        PlannerStatus::ApproximateSolution => "approximate_solution",
        PlannerStatus::Timeout => stop.map_or("no_solution", StopReason::as_str),
        PlannerStatus::InvalidStart => "invalid_start",
        PlannerStatus::InvalidGoal => "invalid_goal",
    }
}

/// A human description of a status; `stop` is the limit that stopped the run, if one
/// did, so that "no solution" says which budget ran out.
pub fn status_text(status: PlannerStatus, stop: Option<StopReason>) -> String {
    match status {
        PlannerStatus::ExactSolution => "exact solution".into(),
        PlannerStatus::ApproximateSolution => "approximate solution only".into(),
        PlannerStatus::Timeout => match stop {
            Some(StopReason::Cancelled) => "cancelled before a solution was found".into(),
            Some(r) => format!("the {r} was reached before a solution was found"),
            None => "the planner stopped without a solution".into(),
        },
        PlannerStatus::InvalidStart => {
            "the start state is invalid (out of bounds or in collision)".into()
        }
        PlannerStatus::InvalidGoal => {
            "the goal state is invalid (out of bounds or in collision)".into()
        }
    }
}

/// `piano check` for scene files: parse, build the problem, check start and goal.
pub fn check_scene_file(path: &Path) -> Result<String, CliError> {
    let input = |e: piano_collision::scene::SceneError| CliError::Input(e.to_string());
    let scene = Scene::load(path).map_err(input)?;
    scene.check_endpoints().map_err(input)?;
    let obstacles = match scene.workspace() {
        Workspace::Planar(w) => w.obstacles().len(),
        Workspace::Spatial(w) => w.obstacles().len(),
    };
    let system = super::kino::check_system(&scene)?
        .map(|s| format!("; {s}"))
        .unwrap_or_default();
    Ok(format!(
        "scene {:?} in {:?}, {} obstacles; start and goal valid{system}",
        scene.name(),
        scene.kind(),
        obstacles
    ))
}

/// `piano check` for OMPL.app `.cfg` files: the same loading and checks as `piano plan`
/// (meshes, bounds, start and goal inside the bounds and collision-free; for control
/// problems the propagation settings too).
pub fn check_cfg_file(path: &Path) -> Result<String, CliError> {
    let problem = OmplAppProblem::load(path).map_err(|e| CliError::Input(e.to_string()))?;
    known_sampler(&problem)?;
    let extra = match &problem.control {
        Some(_) => super::kino::check_cfg_system(&problem, path)?,
        None => {
            match problem.space {
                OmplSpace::SE2 => endpoints_valid(
                    &problem.se2_problem().ok_or_else(|| no_space(&problem))?,
                    &problem.source,
                )?,
                OmplSpace::SE3 => endpoints_valid(
                    &problem.se3_problem().ok_or_else(|| no_space(&problem))?,
                    &problem.source,
                )?,
            }
            String::new()
        }
    };
    Ok(format!(
        "OMPL.app problem {} in {:?}, robot of {} triangles; start and goal valid{extra}",
        quoted(&problem.name),
        problem.space,
        problem.robot.mesh.triangles.len()
    ))
}

/// A cfg's `problem.sampler` must be one piano has.
fn known_sampler(problem: &OmplAppProblem) -> Result<(), CliError> {
    if piano_sampling::sampler::SAMPLER_NAMES.contains(&problem.sampler.as_str()) {
        return Ok(());
    }
    Err(CliError::Input(format!(
        "{}: problem.sampler = {}: not a sampler piano knows ({})",
        problem.source,
        quoted(&problem.sampler),
        piano_sampling::sampler::SAMPLER_NAMES.join(", ")
    )))
}

fn no_space(problem: &OmplAppProblem) -> CliError {
    CliError::Input(format!(
        "{}: problem.volume: the bounds {} .. {} do not make a space",
        problem.source,
        nums(&problem.bounds_min),
        nums(&problem.bounds_max)
    ))
}

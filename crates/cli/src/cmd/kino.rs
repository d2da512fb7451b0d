//! Kinodynamic planning behind `piano plan`: scenes with a `system` field and OMPL.app
//! control cfgs (`problem.control`), planned by `kino-rrt`, `kino-rrt-best`, `kpiece` or
//! `sst` (piano-kinodynamic).
//!
//! The JSON adds to `piano plan`'s fields the trajectory's `controls` (one entry per
//! segment: `control`, `steps`, `duration`), so anyone can replay it, and the result of
//! piano's own replay (`replay`: the controls integrated again from the start, every step
//! end re-checked). `--svg` draws the tree of propagated controls, the trajectory and the
//! robot's footprint along it.

use crate::cmd::plan::{Args, status_name, status_text, termination_of};
use crate::error::write_text;
use crate::{CliError, Outcome};
use piano_cli::draw::{DiscView, GOAL, PATH, PolygonView, START, SceneView, TREES, TopView};
use piano_collision::omplapp::OmplAppProblem;
use piano_collision::scene::{Robot, Scene};
use piano_cspace::text::{Fixed, Num, nums};
use piano_cspace::{Real, RealVectorSpace, SE2Space, Se2, StateSpace, seeded_rng};
use piano_geom::svg::{Style, Svg};
use piano_geom::{Aabb2, Vec2};
use piano_kinodynamic::registry::{PLANNERS, canonical_name, make_planner};
use piano_kinodynamic::spec::{AnyProblem, problem_from_cfg, problem_from_scene};
use piano_kinodynamic::{ControlSystem, KinoProblem, StateOf, replay};
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

/// Whether `name` is a kinodynamic planner.
pub fn is_kino_planner(name: &str) -> bool {
    canonical_name(name).is_some()
}

fn kino_list() -> String {
    PLANNERS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// `Some(outcome)` when the problem or the planner is kinodynamic (and it was planned);
/// `None` when `piano plan` should go on with its geometric planners.
pub fn dispatch(args: &Args) -> Result<Option<Outcome>, CliError> {
    let kino = is_kino_planner(&args.planner);
    let input = |e: String| CliError::Input(e);
    if let Some(t) = args.goal_tolerance
        && !(t > 0.0 && t.is_finite())
        && kino
    {
        return Err(input(format!(
            "--goal-tolerance must be a positive number for kinodynamic planning, got {}",
            Num(t)
        )));
    }
    if args.scene.extension().is_some_and(|e| e == "cfg") {
        let cfg = super::plan::load_cfg(args)?;
        if cfg.control.is_none() {
            if kino {
                return Err(input(format!(
                    "{}: planner {} needs a control problem (problem.control); this cfg is geometric",
                    cfg.source, args.planner
                )));
            }
            return Ok(None);
        }
        if !kino {
            return Err(input(format!(
                "{}: a control problem ({}); plan it with --planner {}",
                cfg.source,
                cfg.control.as_deref().unwrap_or(""),
                kino_list()
            )));
        }
        let any = problem_from_cfg(&cfg, &args.scene, args.goal_tolerance)
            .map_err(|e| input(e.to_string()))?;
        let view = View::Top(TopView::mesh(&cfg.robot, &cfg.bounds_min, &cfg.bounds_max));
        return run_any(any, &view, &cfg.name, &cfg.source, args).map(Some);
    }
    let mut scene = Scene::load(&args.scene).map_err(|e| input(e.to_string()))?;
    if scene.system().is_none() {
        if kino {
            return Err(input(format!(
                "{}: planner {} needs a kinodynamic scene (a \"system\" field, see docs/scene-format.md)",
                scene.source(),
                args.planner
            )));
        }
        return Ok(None);
    }
    if !kino {
        return Err(input(format!(
            "{}: a kinodynamic scene (it has a \"system\"); plan it with --planner {}",
            scene.source(),
            kino_list()
        )));
    }
    if let Some(t) = args.goal_tolerance {
        scene = scene
            .with_goal_tolerance(t)
            .map_err(|e| input(e.to_string()))?;
    }
    let Some(any) = problem_from_scene(&scene).map_err(|e| input(e.to_string()))? else {
        return Ok(None);
    };
    let b = |v: &[Real]| Aabb2::new(Vec2::new(v[0], v[1]), Vec2::new(v[0], v[1]));
    let view = match scene.robot() {
        Robot::Polygon(r) => View::Polygon(PolygonView {
            robot: r.clone(),
            bounds: b(scene.bounds_min()).merged(&b(scene.bounds_max())),
        }),
        Robot::Mesh(r) => View::Top(TopView::mesh(r, scene.bounds_min(), scene.bounds_max())),
        Robot::Disc(r) => View::Disc(DiscView::disc(r, scene.bounds_min(), scene.bounds_max())),
        Robot::Point(r) => View::Disc(DiscView {
            world: r.world.clone(),
            bounds: b(scene.bounds_min()).merged(&b(scene.bounds_max())),
            radius: 0.0,
        }),
        _ => unreachable!("problem_from_scene accepts only these robots"),
    };
    run_any(any, &view, scene.name(), scene.source(), args).map(Some)
}

/// `piano check` for a scene's `system` field: parse it and check the full start and goal
/// states (velocities within their bounds too); `None` for geometric scenes.
pub fn check_system(scene: &Scene) -> Result<Option<String>, CliError> {
    let Some(any) = problem_from_scene(scene).map_err(|e| CliError::Input(e.to_string()))? else {
        return Ok(None);
    };
    fn ends<Sys: ControlSystem>(p: &KinoProblem<Sys>, file: &str) -> Result<(), CliError> {
        for (what, s) in [("start", &p.start), ("goal", &p.goal)] {
            if !p.si.is_valid(s) {
                return Err(CliError::Input(format!(
                    "{file}: {what}: the {what} state (with its velocity) is invalid: out of bounds or in collision"
                )));
            }
        }
        Ok(())
    }
    match &any {
        AnyProblem::KinematicCar(p) => ends(p, scene.source())?,
        AnyProblem::Unicycle(p) => ends(p, scene.source())?,
        AnyProblem::DynamicCar(p) => ends(p, scene.source())?,
        AnyProblem::DoubleIntegrator(p) => ends(p, scene.source())?,
    }
    Ok(Some(format!(
        "system {}, propagation step {}",
        any.system_name(),
        any.propagation().step
    )))
}

/// `piano check` for an OMPL.app control cfg: build the problem as `piano plan` does
/// (propagation settings, goal threshold) and check the start and goal states.
pub fn check_cfg_system(cfg: &OmplAppProblem, path: &std::path::Path) -> Result<String, CliError> {
    let any = problem_from_cfg(cfg, path, None).map_err(|e| CliError::Input(e.to_string()))?;
    match &any {
        AnyProblem::KinematicCar(p) => endpoints_valid(p, &cfg.source)?,
        AnyProblem::Unicycle(p) => endpoints_valid(p, &cfg.source)?,
        AnyProblem::DynamicCar(p) => endpoints_valid(p, &cfg.source)?,
        AnyProblem::DoubleIntegrator(p) => endpoints_valid(p, &cfg.source)?,
    }
    Ok(format!(
        "; system {}, propagation step {}",
        any.system_name(),
        Num(any.propagation().step)
    ))
}

/// How the scene is drawn.
enum View {
    Polygon(PolygonView),
    Top(TopView),
    Disc(DiscView),
}

impl View {
    fn view_box(&self) -> Aabb2 {
        match self {
            View::Polygon(v) => SceneView::<SE2Space>::view_box(v),
            View::Top(v) => SceneView::<SE2Space>::view_box(v),
            View::Disc(v) => SceneView::<RealVectorSpace<2>>::view_box(v),
        }
    }
    fn background(&self, svg: &mut Svg) {
        match self {
            View::Polygon(v) => SceneView::<SE2Space>::draw_background(v, svg),
            View::Top(v) => SceneView::<SE2Space>::draw_background(v, svg),
            View::Disc(v) => SceneView::<RealVectorSpace<2>>::draw_background(v, svg),
        }
    }
    fn robot(&self, pose: &Se2, svg: &mut Svg, style: &Style) {
        match self {
            View::Polygon(v) => SceneView::<SE2Space>::draw_robot(v, pose, svg, style),
            View::Top(v) => SceneView::<SE2Space>::draw_robot(v, pose, svg, style),
            View::Disc(v) => {
                SceneView::<RealVectorSpace<2>>::draw_robot(v, &[pose.x, pose.y], svg, style)
            }
        }
    }
}

fn run_any(
    any: AnyProblem,
    view: &View,
    name: &str,
    source: &str,
    args: &Args,
) -> Result<Outcome, CliError> {
    match any {
        AnyProblem::KinematicCar(p) => run(&p, view, name, source, args),
        AnyProblem::Unicycle(p) => run(&p, view, name, source, args),
        AnyProblem::DynamicCar(p) => run(&p, view, name, source, args),
        AnyProblem::DoubleIntegrator(p) => run(&p, view, name, source, args),
    }
}

/// A start or goal state (velocities included) outside the bounds or in collision is a
/// mistake in the input (exit status 2), named with the file.
fn endpoints_valid<Sys: ControlSystem>(p: &KinoProblem<Sys>, source: &str) -> Result<(), CliError> {
    let space = p.si.space();
    for (what, s) in [("start", &p.start), ("goal", &p.goal)] {
        let at = nums(&space.coordinates(s));
        if !space.satisfies_bounds(s) {
            return Err(CliError::Input(format!(
                "{source}: {what}: {at} is outside the bounds of the space {} (velocities included)",
                space.name()
            )));
        }
        if !p.si.checker().is_valid(s) {
            return Err(CliError::Input(format!(
                "{source}: {what}: {at} is in collision"
            )));
        }
    }
    Ok(())
}

#[derive(Serialize)]
struct ControlJson {
    control: Vec<Real>,
    steps: u32,
    duration: Real,
}

#[derive(Serialize)]
struct ReplayJson {
    valid: bool,
    reached: bool,
    goal_distance: Real,
    invalid_states: usize,
}

/// The JSON of a kinodynamic `piano plan`: the foundation's fields, then the trajectory's.
#[derive(Serialize)]
struct KinoReport {
    solved: bool,
    status: &'static str,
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
    system: String,
    controls: Option<Vec<ControlJson>>,
    duration: Option<Real>,
    goal_distance: Option<Real>,
    goal_tolerance: Real,
    propagation_step: Real,
    first_solution_time_s: Option<Real>,
    cost: Option<Real>,
    cost_history: Vec<[Real; 2]>,
    replay: Option<ReplayJson>,
}

fn run<Sys: ControlSystem>(
    problem: &KinoProblem<Sys>,
    view: &View,
    name: &str,
    source: &str,
    args: &Args,
) -> Result<Outcome, CliError> {
    let mut planner = make_planner::<Sys>(&args.planner, &args.params)
        .map_err(|e| CliError::Input(e.to_string()))?;
    let mut termination = termination_of(args.time, args.iterations)?;
    endpoints_valid(problem, source)?;
    let mut rng = seeded_rng(args.seed);
    let clock = Instant::now();
    let outcome = planner.solve(problem, &mut termination, &mut rng);
    let time_s = clock.elapsed().as_secs_f64();
    let stop = termination.stop_reason();
    let counts = problem.si.counts();
    let space = problem.si.space();
    let step = problem.propagation.step;
    let solved = outcome.status.is_exact();
    let traj = outcome.trajectory.as_ref();
    // An independent re-check: replay with a fresh checker (fresh counters).
    let replayed = traj.map(|t| replay(problem, &problem.si, t));
    let waypoints = traj.map(|t| t.waypoints());
    let length = waypoints.as_ref().map(|w| problem.si.path_length(w));
    if args.json {
        let report = KinoReport {
            solved,
            status: status_name(outcome.status, stop),
            stopped_by: stop.map(piano_sampling::StopReason::as_str),
            planner: planner.name().to_string(),
            problem: name.to_string(),
            space: space.name(),
            time_s,
            path: waypoints
                .as_ref()
                .map(|w| w.iter().map(|s| space.coordinates(s)).collect()),
            length,
            collision_checks: counts.state_checks,
            motion_checks: counts.motion_checks,
            iterations: outcome.stats.iterations,
            graph_states: outcome.stats.graph_states,
            seed: args.seed,
            system: problem.system.name().to_string(),
            controls: traj.map(|t| {
                t.segments
                    .iter()
                    .map(|s| ControlJson {
                        control: s.control.as_ref().to_vec(),
                        steps: s.steps,
                        duration: s.steps as Real * step,
                    })
                    .collect()
            }),
            duration: traj.map(|t| t.duration(step)),
            goal_distance: traj.map(|_| outcome.goal_distance),
            goal_tolerance: problem.goal_tolerance,
            propagation_step: step,
            first_solution_time_s: outcome.first_solution_time,
            cost: outcome.cost,
            cost_history: planner
                .progress()
                .iter()
                .map(|p| [p.time, p.best_cost])
                .collect(),
            replay: replayed.as_ref().map(|r| ReplayJson {
                valid: r.is_valid(),
                reached: r.reached,
                goal_distance: r.goal_distance,
                invalid_states: r.invalid_states,
            }),
        };
        println!(
            "{}",
            serde_json::to_string(&report).expect("plain data serialises")
        );
    } else {
        match traj {
            Some(t) => println!(
                "{name}: {} by {} in {:.3} s: {} controls, duration {}, ends {} from the goal (tolerance {}); replay {} ({} collision checks, {} tree states, seed {})",
                if solved {
                    "solved"
                } else {
                    "approximate solution"
                },
                planner.name(),
                time_s,
                t.segments.len(),
                Fixed(t.duration(step), 3),
                Fixed(outcome.goal_distance, 4),
                Num(problem.goal_tolerance),
                if replayed.as_ref().is_some_and(|r| r.is_valid()) {
                    "valid"
                } else {
                    "INVALID"
                },
                counts.state_checks,
                outcome.stats.graph_states,
                args.seed
            ),
            None => println!(
                "{name}: no solution ({}) by {} after {:.3} s and {} iterations (seed {})",
                status_text(outcome.status, stop),
                planner.name(),
                time_s,
                outcome.stats.iterations,
                args.seed
            ),
        }
    }
    if let Some(svg_path) = &args.svg {
        let title = format!(
            "{name} — {} ({}): {} ({} tree states)",
            planner.name(),
            problem.system.name(),
            match traj {
                Some(t) if solved => format!("duration {:.2}", t.duration(step)),
                Some(_) => format!("approximate, {:.2} from the goal", outcome.goal_distance),
                None => status_text(outcome.status, stop),
            },
            outcome.stats.graph_states
        );
        let svg = picture(problem, view, &*planner, traj, &title);
        write_text(svg_path, &svg)?;
        if !args.json {
            println!("picture written to {}", svg_path.display());
        }
    }
    Ok(Outcome::from_found(solved))
}

fn xy<Sys: ControlSystem>(sys: &Sys, s: &StateOf<Sys>) -> Vec2 {
    let p = sys.pose(s);
    Vec2::new(p.x, p.y)
}

/// The tree of propagated controls (each edge traced along the dynamics), the trajectory
/// with the robot's footprint at intervals, the start and the goal.
fn picture<Sys: ControlSystem>(
    problem: &KinoProblem<Sys>,
    view: &View,
    planner: &dyn piano_kinodynamic::KinoPlanner<Sys>,
    traj: Option<&piano_kinodynamic::Trajectory<StateOf<Sys>, Sys::Control>>,
    title: &str,
) -> String {
    let sys = &*problem.system;
    let prop = problem.propagator();
    let bounds = view.view_box();
    let mut svg = Svg::with_header(
        bounds.loosened(0.02 * bounds.extents().max_element()),
        800.0,
        28.0,
    );
    svg.caption(title, 15.0);
    view.background(&mut svg);
    let tree = planner.tree();
    // Big trees get coarser curves to keep the file small.
    let per_step = if tree.states.len() > 20_000 { 1 } else { 3 };
    let mut tree_svg = TreePath::default();
    for (i, parent) in tree.parents.iter().enumerate() {
        let Some(p) = *parent else { continue };
        let from = svg.to_px(xy(sys, &tree.states[p]));
        let trace = prop.trace(&tree.states[p], &tree.controls[i], tree.steps[i], per_step);
        tree_svg.edge(from, trace.iter().map(|s| svg.to_px(xy(sys, s))));
    }
    for d in tree_svg.finish() {
        svg.raw(&format!(
            "<path d=\"{d}\" fill=\"none\" stroke=\"{}\" stroke-width=\"0.8\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>",
            TREES[0]
        ));
    }
    if let Some(t) = traj {
        let mut dense = vec![t.start.clone()];
        let mut s = t.start.clone();
        for seg in &t.segments {
            let pts = prop.trace(&s, &seg.control, seg.steps, 8);
            s = pts.last().cloned().unwrap_or(s);
            dense.extend(pts);
        }
        let shown = 16usize.min(dense.len().saturating_sub(1)).max(1);
        for k in 1..shown {
            let st = &dense[k * (dense.len() - 1) / shown];
            view.robot(
                &sys.pose(st),
                &mut svg,
                &Style::fill_stroke(PATH, PATH, 0.5).with_opacity(0.18),
            );
        }
        let line: Vec<Vec2> = dense.iter().map(|s| xy(sys, s)).collect();
        svg.polyline(&line, &Style::stroke(PATH, 2.5));
    }
    view.robot(
        &sys.pose(&problem.start),
        &mut svg,
        &Style::fill_stroke(START, "#0b4f2a", 1.0).with_opacity(0.85),
    );
    view.robot(
        &sys.pose(&problem.goal),
        &mut svg,
        &Style::fill_stroke(GOAL, "#7f1010", 1.0).with_opacity(0.85),
    );
    svg.circle(
        xy(sys, &problem.goal),
        problem.goal_tolerance,
        &Style::stroke(GOAL, 1.0).with_opacity(0.6),
    );
    svg.finish()
}

/// The tree's edges as compact SVG path data: positions in tenths of a pixel, relative
/// moves, and points less than 0.8 px from the last one drawn left out (an edge's last
/// point is always drawn). A tree of ten thousand traced motions stays well under a
/// megabyte this way, where one absolute segment per integration step took several.
#[derive(Default)]
struct TreePath {
    done: Vec<String>,
    d: String,
    edges: usize,
}

impl TreePath {
    /// Edges per path element.
    const CHUNK: usize = 4000;

    fn edge(&mut self, from: Vec2, points: impl Iterator<Item = Vec2>) {
        let tenths = |p: Vec2| ((p.x * 10.0).round() as i64, (p.y * 10.0).round() as i64);
        let mut last = tenths(from);
        let _ = write!(self.d, "M{} {}l", Tenths(last.0), Tenths(last.1));
        let mut pending = None;
        let mut moves = 0;
        for p in points {
            let q = tenths(p);
            if (q.0 - last.0).abs() < 8 && (q.1 - last.1).abs() < 8 {
                pending = Some(q);
                continue;
            }
            pending = None;
            let _ = write!(self.d, "{} {} ", Tenths(q.0 - last.0), Tenths(q.1 - last.1));
            last = q;
            moves += 1;
        }
        match pending {
            Some(q) if q != last || moves == 0 => {
                let _ = write!(self.d, "{} {} ", Tenths(q.0 - last.0), Tenths(q.1 - last.1));
            }
            None if moves == 0 => self.d.push_str("0 0 "),
            _ => {}
        }
        self.edges += 1;
        if self.edges.is_multiple_of(Self::CHUNK) {
            self.done.push(std::mem::take(&mut self.d));
        }
    }

    fn finish(mut self) -> Vec<String> {
        if !self.d.is_empty() {
            self.done.push(self.d);
        }
        self.done
    }
}

/// An integer count of tenths, printed as a decimal number (`12` → `1.2`, `-30` → `-3`).
struct Tenths(i64);

impl std::fmt::Display for Tenths {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (sign, a) = if self.0 < 0 {
            ("-", -self.0)
        } else {
            ("", self.0)
        };
        if a % 10 == 0 {
            write!(f, "{sign}{}", a / 10)
        } else {
            write!(f, "{sign}{}.{}", a / 10, a % 10)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planner_names() {
        assert!(is_kino_planner("sst") && is_kino_planner("kino-rrt") && is_kino_planner("KPIECE"));
        assert!(!is_kino_planner("rrt-connect") && !is_kino_planner("est"));
        assert_eq!(PLANNERS.len(), 4);
    }

    #[test]
    fn tree_path_data_is_compact_and_exact_to_a_tenth() {
        assert_eq!(Tenths(12).to_string(), "1.2");
        assert_eq!(Tenths(-30).to_string(), "-3");
        assert_eq!(Tenths(-5).to_string(), "-0.5");
        let mut t = TreePath::default();
        // Two close points merge; the far one and the last one are drawn.
        t.edge(
            Vec2::new(1.0, 2.0),
            [
                Vec2::new(1.05, 2.0),
                Vec2::new(3.0, 2.0),
                Vec2::new(3.2, 2.1),
            ]
            .into_iter(),
        );
        assert_eq!(t.finish(), vec!["M1 2l2 0 0.2 0.1 ".to_string()]);
    }
}

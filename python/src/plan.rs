//! Geometric planning from Python: scene files and OMPL.app `.cfg`s ([`Scene`]), and the
//! user's own problem with a Python validity function ([`Problem`]); both give a
//! [`PlanResult`].

use crate::{dims, value_error};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use piano_cli::draw::{self, ChainView, DiscView, PlanPicture, PolygonView, SceneView, TopView};
use piano_cli::planners::{PlannerSetup, make_planner_with, ompl_name};
use piano_collision::omplapp::{OmplAppProblem, OmplSpace};
use piano_collision::scene::{ChainVisitor, Robot, SceneProblem, SpaceKind, Workspace};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::{SpaceInformation, StateValidityChecker};
use piano_cspace::{Real, RealVectorSpace, SE2Space, SE3Space, StateSpace, TorusSpace, seeded_rng};
use piano_geom::svg::{Style, Svg};
use piano_geom::{Aabb2, Vec2};
use piano_sampling::{PlannerStatus, StopReason, Termination};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The picture of a run, drawn when asked for (`to_svg`).
type Drawing = Box<dyn Fn() -> String + Send + Sync>;

/// A picture view that can travel with a result to whichever thread draws it.
type View<S> = Box<dyn SceneView<S> + Send + Sync>;

/// The outcome of a planning run: the path, whether it reaches the goal, and the
/// statistics `piano plan --json` prints under the same names.
#[pyclass(module = "piano._native", frozen)]
pub struct PlanResult {
    /// Whether the path reaches the goal (an exact solution).
    #[pyo3(get)]
    solved: bool,
    /// How the run ended, as in the CLI's JSON: `"exact_solution"`,
    /// `"approximate_solution"`, or the limit that stopped a run without one
    /// (`"time_limit"`, `"iteration_limit"`, `"cancelled"`, …).
    #[pyo3(get)]
    status: String,
    /// The limit that stopped the run (`None` when the planner finished on its own).
    #[pyo3(get)]
    stopped_by: Option<&'static str>,
    /// The planner's name.
    #[pyo3(get)]
    planner: String,
    /// The problem's name.
    #[pyo3(get)]
    problem: String,
    /// The space's name (`"SE(2)"`).
    #[pyo3(get)]
    space: String,
    /// Seconds spent in the planner.
    #[pyo3(get)]
    time_s: Real,
    /// The path, one state per row (`(n, d)`, `n = 0` without a path).
    #[pyo3(get)]
    path: Py<PyArray2<Real>>,
    /// The path length in the space's metric (`None` without a path).
    #[pyo3(get)]
    length: Option<Real>,
    /// The path after simplification (`simplify=True`), else `None`.
    #[pyo3(get)]
    simplified_path: Option<Py<PyArray2<Real>>>,
    /// Its length.
    #[pyo3(get)]
    simplified_length: Option<Real>,
    /// State validity checks made.
    #[pyo3(get)]
    collision_checks: u64,
    /// Motion checks made.
    #[pyo3(get)]
    motion_checks: u64,
    /// Planner iterations.
    #[pyo3(get)]
    iterations: u64,
    /// States in the planner's graph.
    #[pyo3(get)]
    graph_states: usize,
    /// The seed of the run.
    #[pyo3(get)]
    seed: u64,
    /// The best cost found (the last improvement of an optimising planner, the path
    /// length otherwise).
    #[pyo3(get)]
    best_cost: Option<Real>,
    /// Every improvement of the best cost, rows `(seconds, cost)` (optimising planners).
    #[pyo3(get)]
    cost_history: Py<PyArray2<Real>>,
    drawing: Option<Drawing>,
}

#[pymethods]
impl PlanResult {
    /// The picture of the problem, the planner's graph and the path, as SVG text.
    ///
    /// Raises ValueError for problems piano cannot draw (one-dimensional ones).
    fn to_svg(&self, py: Python<'_>) -> PyResult<String> {
        match &self.drawing {
            Some(d) => Ok(py.detach(d)),
            None => Err(value_error(format!(
                "no picture for a problem in {} (pictures show the plane)",
                self.space
            ))),
        }
    }

    /// The picture, for Jupyter (`None` when there is none).
    fn _repr_svg_(&self, py: Python<'_>) -> Option<String> {
        self.drawing.as_ref().map(|d| py.detach(d))
    }

    /// The result as the dictionary `piano plan --json` prints (paths as lists).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let path = self.path.bind(py);
        d.set_item("solved", self.solved)?;
        d.set_item("status", &self.status)?;
        d.set_item("stopped_by", self.stopped_by)?;
        d.set_item("planner", &self.planner)?;
        d.set_item("problem", &self.problem)?;
        d.set_item("space", &self.space)?;
        d.set_item("time_s", self.time_s)?;
        let has_path = path.shape()[0] > 0;
        d.set_item(
            "path",
            if has_path {
                Some(path.call_method0("tolist")?)
            } else {
                None
            },
        )?;
        d.set_item("length", self.length)?;
        d.set_item("collision_checks", self.collision_checks)?;
        d.set_item("motion_checks", self.motion_checks)?;
        d.set_item("iterations", self.iterations)?;
        d.set_item("graph_states", self.graph_states)?;
        d.set_item("seed", self.seed)?;
        if let Some(p) = &self.simplified_path {
            d.set_item("simplified_path", p.bind(py).call_method0("tolist")?)?;
            d.set_item("simplified_length", self.simplified_length)?;
        }
        d.set_item("best_cost", self.best_cost)?;
        d.set_item(
            "cost_history",
            self.cost_history.bind(py).call_method0("tolist")?,
        )?;
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let n = self.path.bind(py).shape()[0];
        match self.length {
            Some(l) if self.solved => format!(
                "PlanResult(solved=True, planner={:?}, states={n}, length={l:.4}, time_s={:.4})",
                self.planner, self.time_s
            ),
            _ => format!(
                "PlanResult(solved=False, planner={:?}, status={:?}, iterations={})",
                self.planner, self.status, self.iterations
            ),
        }
    }

    fn __bool__(&self) -> bool {
        self.solved
    }
}

/// How to run a planner: the keyword arguments of `plan`.
pub struct Options {
    planner: String,
    seed: u64,
    time: Option<Real>,
    iterations: Option<u64>,
    params: Vec<(String, String)>,
    goal_tolerance: Option<Real>,
    simplify: bool,
    sampler: Option<String>,
}

impl Options {
    /// The options, checked as `piano plan` checks its flags.
    #[allow(clippy::too_many_arguments)]
    fn new(
        planner: String,
        seed: u64,
        time: Option<Real>,
        iterations: Option<u64>,
        params: Option<&Bound<'_, PyDict>>,
        goal_tolerance: Option<Real>,
        simplify: bool,
        sampler: Option<String>,
    ) -> PyResult<Self> {
        if let Some(t) = goal_tolerance
            && !(t >= 0.0 && t.is_finite())
        {
            return Err(value_error(format!(
                "goal_tolerance must be a non-negative number, got {t}"
            )));
        }
        if iterations == Some(0) {
            return Err(value_error(
                "iterations must be at least 1 (0 stops every planner before it starts)",
            ));
        }
        if let Some(t) = time
            && !(t > 0.0 && t <= 1e9)
        {
            return Err(value_error(format!(
                "time must be a number of seconds > 0 and <= 1e9, got {t}"
            )));
        }
        if let Some(s) = &sampler
            && !piano_cli::planners::uses_valid_sampler(&planner)
        {
            return Err(value_error(format!(
                "sampler={s:?}: planner {planner:?} draws its own samples and would ignore it; samplers apply to prm, lazy-prm, est, biest, prm-star and fmt-star"
            )));
        }
        let mut list = Vec::new();
        if let Some(d) = params {
            for (k, v) in d.iter() {
                let key: String = k
                    .extract()
                    .map_err(|_| value_error(format!("params: the key {k} is not a string")))?;
                // Python's True/False as the registry spells them.
                let value = if v.is_instance_of::<PyBool>() {
                    if v.is_truthy()? { "true" } else { "false" }.to_string()
                } else {
                    v.str()?.to_string()
                };
                list.push((key, value));
            }
        }
        Ok(Self {
            planner,
            seed,
            time,
            iterations,
            params: list,
            goal_tolerance,
            simplify,
            sampler,
        })
    }

    /// The termination condition, as the CLI builds it (10 s without any limit).
    fn termination(&self) -> Termination {
        match (self.time, self.iterations) {
            (None, None) => Termination::time(10.0),
            (Some(t), None) => Termination::time(t),
            (None, Some(n)) => Termination::iterations(n),
            (Some(t), Some(n)) => Termination::time(t).with_iterations(n),
        }
    }
}

/// An `(n, d)` array of the states' coordinates.
fn states_array<S: StateSpace>(
    py: Python<'_>,
    space: &S,
    states: &[S::State],
) -> Py<PyArray2<Real>> {
    let d = space.coordinate_count();
    let mut flat = Vec::with_capacity(states.len() * d);
    for s in states {
        space.write_coordinates(s, &mut flat);
    }
    Array2::from_shape_vec((states.len(), d), flat)
        .expect("d coordinates per state")
        .into_pyarray(py)
        .unbind()
}

/// What a run needs beyond the problem: its name for messages and pictures.
struct Label {
    name: String,
    source: String,
}

/// Checks the start and goal as `piano plan` does (an invalid one is bad input).
fn endpoints_valid<S: StateSpace>(problem: &PlanningProblem<S>, source: &str) -> PyResult<()> {
    let space = problem.space();
    for (what, state) in [
        ("start", Some(&problem.start)),
        ("goal", problem.goal.state()),
    ] {
        let Some(state) = state else { continue };
        let at = piano_cspace::text::nums(&space.coordinates(state));
        if !space.satisfies_bounds(state) {
            return Err(value_error(format!(
                "{source}: {what}: {at} is outside the bounds of the space {}",
                space.name()
            )));
        }
        if !problem.si.checker().is_valid(state) {
            return Err(value_error(format!(
                "{source}: {what}: {at} is in collision"
            )));
        }
    }
    Ok(())
}

/// Plans `problem` with the options, the GIL released while the planner runs; the same
/// steps and seed use as `piano plan`, so the same seed gives the same path.
fn run<S: StateSpace + Clone + 'static>(
    py: Python<'_>,
    problem: PlanningProblem<S>,
    view: Option<View<S>>,
    label: &Label,
    opts: &Options,
    failure: Option<&CallbackFailure>,
) -> PyResult<PlanResult> {
    let setup = PlannerSetup {
        params: opts.params.clone(),
        sampler: opts.sampler.clone(),
    };
    let mut planner = make_planner_with::<S>(&opts.planner, &setup).map_err(value_error)?;
    let mut termination = opts.termination();
    if let Some(f) = failure {
        termination = termination.with_cancel(f.cancel.clone());
    }
    let ends = endpoints_valid(&problem, &label.source);
    // An exception raised while checking the start or goal is the answer.
    if let Some(f) = failure {
        f.raise()?;
    }
    ends?;
    let simplify = opts.simplify;
    let seed = opts.seed;
    let work = move || {
        let mut rng = seeded_rng(seed);
        let clock = Instant::now();
        let outcome = planner.solve(&problem, &mut termination, &mut rng);
        let time_s = clock.elapsed().as_secs_f64();
        let simplified = match (&outcome.path, simplify) {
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
        let progress = planner.progress();
        let stop = termination.stop_reason();
        (
            (outcome, problem, stop),
            time_s,
            simplified,
            progress,
            planner,
        )
    };
    // A Python validity function needs the GIL: on several threads the parallel parts
    // (PRM's neighbour checks, ...) would only queue for it, so such runs get one thread
    // (the same answer on any number, piano's invariant). That thread is the pool's, not
    // Python's: it attaches once for the whole run and detaches again, so it keeps one
    // Python thread state and each call of the function only takes the GIL back (without
    // this, every call made and destroyed a thread state: about 25 us, five times the
    // cost of the test benchmark's pure-Python point-in-polygons check).
    let one_thread = failure.is_some();
    let ran = py.detach(move || {
        if one_thread {
            piano_sampling::parallel::with_threads(1, || Python::attach(|py| py.detach(work)))
                .map_err(|e| e.to_string())
        } else {
            Ok(work())
        }
    });
    let (outcome, time_s, simplified, progress, planner) = ran.map_err(value_error)?;
    let (outcome, problem, stop) = outcome;
    if let Some(f) = failure {
        f.raise()?;
    }
    let counts = problem.si.counts();
    let space = problem.space().clone();
    let solved = outcome.status.is_exact();
    let length = outcome
        .path
        .as_ref()
        .map(|p| problem.si.path_length(p) + 0.0);
    let simplified_length = simplified.as_ref().map(|p| problem.si.path_length(p) + 0.0);
    let best_cost = match progress.last() {
        Some(p) => Some(p.best_cost),
        None if solved => length,
        None => None,
    };
    let history: Vec<Real> = progress
        .iter()
        .flat_map(|p| [p.time, p.best_cost])
        .collect();
    let cost_history = Array2::from_shape_vec((progress.len(), 2), history)
        .expect("two numbers per improvement")
        .into_pyarray(py)
        .unbind();
    let status = status_name(outcome.status, stop).to_string();
    let path_states = outcome.path.clone().unwrap_or_default();
    let drawing: Option<Drawing> = view.map(|view| {
        let graph = planner.graph();
        let title = format!(
            "{} — {} {} ({} graph states)",
            label.name,
            planner.name(),
            if solved {
                format!("path length {:.3}", length.unwrap_or(0.0))
            } else {
                format!("no solution: {}", status_text(outcome.status, stop))
            },
            graph.states.len()
        );
        let path = outcome.path.clone();
        let simplified = simplified.clone();
        let start = problem.start.clone();
        let goal = problem.goal.state().cloned();
        let space = space.clone();
        Box::new(move || {
            let picture = PlanPicture {
                space: &space,
                graph: &graph,
                path: path.as_deref(),
                simplified: simplified.as_deref(),
                start: &start,
                goal: goal.as_ref(),
                title: title.clone(),
            };
            let workspace = draw::draw_plan(view.as_ref(), &picture);
            match view.extra_panel(&picture) {
                Some(panel) => piano_geom::svg::side_by_side(vec![workspace, panel], 16.0),
                None => workspace.finish(),
            }
        }) as Drawing
    });
    Ok(PlanResult {
        solved,
        status,
        stopped_by: stop.map(StopReason::as_str),
        planner: planner.name().to_string(),
        problem: label.name.clone(),
        space: space.name(),
        time_s,
        path: states_array(py, &space, &path_states),
        length,
        simplified_path: simplified.as_ref().map(|p| states_array(py, &space, p)),
        simplified_length,
        collision_checks: counts.state_checks,
        motion_checks: counts.motion_checks,
        iterations: outcome.stats.iterations,
        graph_states: outcome.stats.graph_states,
        seed,
        best_cost,
        cost_history,
        drawing,
    })
}

/// The `status` of `piano plan --json`: the planner's status, a run stopped without a
/// solution named by the limit that stopped it (`"time_limit"`, `"iteration_limit"`, …).
fn status_name(status: PlannerStatus, stop: Option<StopReason>) -> &'static str {
    match status {
        PlannerStatus::ExactSolution => "exact_solution",
        PlannerStatus::ApproximateSolution => "approximate_solution",
        PlannerStatus::Timeout => stop.map_or("no_solution", StopReason::as_str),
        PlannerStatus::InvalidStart => "invalid_start",
        PlannerStatus::InvalidGoal => "invalid_goal",
    }
}

/// The status in words, for a picture's title.
fn status_text(status: PlannerStatus, stop: Option<StopReason>) -> String {
    match (status, stop) {
        (PlannerStatus::Timeout, Some(r)) => format!("the {r} was reached"),
        (PlannerStatus::Timeout, None) => "the planner stopped".into(),
        (PlannerStatus::ExactSolution, _) => "exact solution".into(),
        (PlannerStatus::ApproximateSolution, _) => "approximate solution only".into(),
        (PlannerStatus::InvalidStart, _) => "the start state is invalid".into(),
        (PlannerStatus::InvalidGoal, _) => "the goal state is invalid".into(),
    }
}

/// A loaded problem file.
enum Loaded {
    Scene(Box<piano_collision::scene::Scene>),
    Cfg(Box<OmplAppProblem>),
}

impl PlanTarget for Loaded {
    fn plan(&self, py: Python<'_>, opts: Options) -> PyResult<PlanResult> {
        match self {
            Loaded::Scene(s) => plan_scene(py, s, opts),
            Loaded::Cfg(c) => plan_cfg(py, c, opts),
        }
    }
}

/// What can be planned: a problem file's problem or the user's own.
trait PlanTarget: Send + Sync {
    /// Plans it with the options.
    fn plan(&self, py: Python<'_>, opts: Options) -> PyResult<PlanResult>;
}

/// The base class of [`Scene`] and [`Problem`]: their one `plan` method.
#[pyclass(module = "piano._native", subclass, frozen)]
pub struct Plannable {
    target: Arc<dyn PlanTarget>,
}

#[pymethods]
impl Plannable {
    /// Plans from the start to the goal.
    ///
    /// `planner` is any name of `piano.planners()`; `params` a dict of its parameters by
    /// OMPL name (`{"range": 10}`); `time` (seconds) and `iterations` bound the run
    /// (10 s when neither is given); `seed` fixes every random draw, so a seed gives the
    /// path `piano plan --seed` gives; `goal_tolerance` replaces the problem's own. The
    /// GIL is released while piano runs; a Python validity function takes it back for
    /// each call, and an exception it raises stops the run and is raised here.
    #[pyo3(signature = (planner="rrt-connect", *, seed=1, time=None, iterations=None, params=None, goal_tolerance=None, simplify=false, sampler=None))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        planner: &str,
        seed: u64,
        time: Option<Real>,
        iterations: Option<u64>,
        params: Option<&Bound<'_, PyDict>>,
        goal_tolerance: Option<Real>,
        simplify: bool,
        sampler: Option<String>,
    ) -> PyResult<PlanResult> {
        let opts = Options::new(
            planner.to_string(),
            seed,
            time,
            iterations,
            params,
            goal_tolerance,
            simplify,
            sampler,
        )?;
        self.target.plan(py, opts)
    }
}

/// A planning problem read from a file: a piano scene (`*.scene.json`) or an OMPL.app
/// `.cfg`. `plan()` runs any registered geometric planner on it.
#[pyclass(module = "piano._native", extends = Plannable, frozen)]
pub struct Scene {
    loaded: Arc<Loaded>,
    path: PathBuf,
}

fn existing(path: &Path) -> PyResult<()> {
    if path.exists() {
        Ok(())
    } else {
        Err(PyFileNotFoundError::new_err(format!(
            "{}: no such file",
            path.display()
        )))
    }
}

#[pymethods]
impl Scene {
    /// Reads a scene file (`*.scene.json`) or an OMPL.app `.cfg`.
    ///
    /// Raises FileNotFoundError when there is no such file, ValueError (naming the file,
    /// line and field) when it is not a valid problem.
    #[new]
    fn new(py: Python<'_>, path: PathBuf) -> PyResult<PyClassInitializer<Self>> {
        existing(&path)?;
        let p = path.clone();
        let loaded = py.detach(move || -> Result<Loaded, String> {
            if p.extension().is_some_and(|e| e == "cfg") {
                let problem = OmplAppProblem::load(&p).map_err(|e| e.to_string())?;
                if let Some(control) = &problem.control {
                    return Err(format!(
                        "{}: a control problem ({control}); plan it with piano.plan_car",
                        problem.source
                    ));
                }
                Ok(Loaded::Cfg(Box::new(problem)))
            } else {
                let scene = piano_collision::scene::Scene::load(&p).map_err(|e| e.to_string())?;
                Ok(Loaded::Scene(Box::new(scene)))
            }
        });
        let loaded = Arc::new(loaded.map_err(value_error)?);
        let target = Plannable {
            target: loaded.clone(),
        };
        Ok(PyClassInitializer::from(target).add_subclass(Self { loaded, path }))
    }

    /// The problem's name.
    #[getter]
    fn name(&self) -> String {
        match &*self.loaded {
            Loaded::Scene(s) => s.name().to_string(),
            Loaded::Cfg(c) => c.name.clone(),
        }
    }

    /// The file it was read from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The configuration space (`"R2"`, `"SE2"`, `"SE3"`, …).
    #[getter]
    fn space(&self) -> String {
        match &*self.loaded {
            Loaded::Scene(s) => format!("{:?}", s.kind()),
            Loaded::Cfg(c) => format!("{:?}", c.space),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}, space={:?}, path={:?})",
            self.name(),
            self.space(),
            self.path.display().to_string()
        )
    }
}

fn bounds2(lo: &[Real], hi: &[Real]) -> Aabb2 {
    Aabb2::new(Vec2::new(lo[0], lo[1]), Vec2::new(hi[0], hi[1]))
}

fn plan_scene(
    py: Python<'_>,
    scene: &piano_collision::scene::Scene,
    opts: Options,
) -> PyResult<PlanResult> {
    if scene.system().is_some() {
        return Err(value_error(format!(
            "{}: a kinodynamic scene (it has a \"system\"): the Python package plans geometric problems only; use `piano plan` with a kinodynamic planner",
            scene.source()
        )));
    }
    let owned;
    let scene = match opts.goal_tolerance {
        Some(t) => {
            owned = scene
                .clone()
                .with_goal_tolerance(t)
                .map_err(|e| value_error(e.to_string()))?;
            &owned
        }
        None => scene,
    };
    let problem = scene.problem().map_err(|e| value_error(e.to_string()))?;
    let label = Label {
        name: scene.name().to_string(),
        source: scene.source().to_string(),
    };
    let (lo, hi) = (scene.bounds_min(), scene.bounds_max());
    match (problem, scene.robot(), scene.workspace()) {
        (SceneProblem::R2(p), Robot::Point(r), _) => {
            let view = DiscView {
                world: r.world.clone(),
                bounds: bounds2(lo, hi),
                radius: 0.0,
            };
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
        (SceneProblem::R2(p), Robot::Disc(r), _) => {
            let view = DiscView::disc(r, lo, hi);
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
        (SceneProblem::SE2(p), Robot::Polygon(r), _) => {
            let view = PolygonView {
                robot: r.clone(),
                bounds: bounds2(lo, hi),
            };
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
        (SceneProblem::SE2(p), Robot::Mesh(r), _) => {
            let view = TopView::mesh(r, lo, hi);
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
        (SceneProblem::R3(p), Robot::Sphere(r), Workspace::Spatial(w)) => {
            let view = TopView {
                world: w.clone(),
                bounds: bounds2(lo, hi),
                robot_vertices: vec![],
                radius: r.radius,
            };
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
        (SceneProblem::SE3(p), Robot::Mesh(r), _) => {
            let view = TopView::mesh(r, lo, hi);
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
        (SceneProblem::Chain(p), Robot::Chain(c), _) => {
            let limits = (scene.kind() == SpaceKind::Rn).then(|| (lo.to_vec(), hi.to_vec()));
            p.visit_chain(PlanChain {
                py,
                view: ChainView::new(c, limits),
                label: &label,
                opts: &opts,
            })
        }
        _ => Err(value_error(format!(
            "{}: the scene's robot does not fit its space {:?}",
            scene.source(),
            scene.kind()
        ))),
    }
}

struct PlanChain<'a, 'py> {
    py: Python<'py>,
    view: ChainView,
    label: &'a Label,
    opts: &'a Options,
}

impl ChainVisitor for PlanChain<'_, '_> {
    type Output = PyResult<PlanResult>;
    fn rn<const N: usize>(self, problem: PlanningProblem<RealVectorSpace<N>>) -> Self::Output {
        run(
            self.py,
            problem,
            Some(Box::new(self.view)),
            self.label,
            self.opts,
            None,
        )
    }
    fn tn<const N: usize>(self, problem: PlanningProblem<TorusSpace<N>>) -> Self::Output {
        run(
            self.py,
            problem,
            Some(Box::new(self.view)),
            self.label,
            self.opts,
            None,
        )
    }
}

fn plan_cfg(py: Python<'_>, problem: &OmplAppProblem, opts: Options) -> PyResult<PlanResult> {
    // The cfg's own [planner] settings first, then the caller's, as `piano plan` does.
    let mut params = problem.planner_params(&ompl_name(&opts.planner));
    params.extend(opts.params.iter().cloned());
    if !piano_sampling::sampler::SAMPLER_NAMES.contains(&problem.sampler.as_str()) {
        return Err(value_error(format!(
            "{}: problem.sampler = {:?}: not a sampler piano knows ({})",
            problem.source,
            problem.sampler,
            piano_sampling::sampler::SAMPLER_NAMES.join(", ")
        )));
    }
    let sampler = opts
        .sampler
        .clone()
        .or_else(|| (problem.sampler != "uniform").then(|| problem.sampler.clone()));
    let tolerance = opts.goal_tolerance.unwrap_or(problem.goal_threshold);
    let opts = Options {
        params,
        sampler,
        ..opts
    };
    let view = TopView::mesh(&problem.robot, &problem.bounds_min, &problem.bounds_max);
    let label = Label {
        name: problem.name.clone(),
        source: problem.source.clone(),
    };
    let unbuildable = || {
        value_error(format!(
            "{}: problem.volume: the bounds do not make a space",
            problem.source
        ))
    };
    match problem.space {
        OmplSpace::SE2 => {
            let p = problem
                .se2_problem()
                .ok_or_else(unbuildable)?
                .with_goal_tolerance(tolerance);
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
        OmplSpace::SE3 => {
            let p = problem
                .se3_problem()
                .ok_or_else(unbuildable)?
                .with_goal_tolerance(tolerance);
            run(py, p, Some(Box::new(view)), &label, &opts, None)
        }
    }
}

/// The first exception a Python validity function raised: the run is cancelled and the
/// exception re-raised when `plan` returns.
#[derive(Clone, Default)]
struct CallbackFailure {
    error: Arc<Mutex<Option<PyErr>>>,
    cancel: Arc<AtomicBool>,
}

impl CallbackFailure {
    fn record(&self, e: PyErr) {
        let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
        if slot.is_none() {
            *slot = Some(e);
        }
        self.cancel.store(true, Ordering::Relaxed);
    }

    fn failed(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    fn raise(&self) -> PyResult<()> {
        match self.error.lock().unwrap_or_else(|p| p.into_inner()).take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// A validity checker that asks Python: `is_valid(q)` with a tuple of floats per state, or
/// `is_valid_batch(Q)` with an `(m, d)` array for all interior states of a motion at once.
struct PyChecker<S: StateSpace> {
    space: S,
    resolution: Real,
    is_valid: Option<Py<PyAny>>,
    is_valid_batch: Option<Py<PyAny>>,
    failure: CallbackFailure,
}

impl<S: StateSpace> PyChecker<S> {
    /// Calls the batched function on the states; `None` after an exception.
    fn batch(&self, py: Python<'_>, f: &Py<PyAny>, states: &[S::State]) -> Option<bool> {
        let d = self.space.coordinate_count();
        let mut flat = Vec::with_capacity(states.len() * d);
        for s in states {
            self.space.write_coordinates(s, &mut flat);
        }
        let array = Array2::from_shape_vec((states.len(), d), flat)
            .expect("d coordinates per state")
            .into_pyarray(py);
        let answer = f.call1(py, (array,)).and_then(|v| {
            let v = v.bind(py);
            // One boolean for all states, or a boolean array (or any sequence) of m
            // answers: all must be true.
            if let Ok(b) = v.cast::<PyBool>() {
                return Ok(b.is_true());
            }
            let all = py
                .import("numpy")?
                .call_method1("asarray", (v,))?
                .call_method0("all")?
                .is_truthy()?;
            Ok(all)
        });
        match answer {
            Ok(b) => Some(b),
            Err(e) => {
                self.failure.record(e);
                None
            }
        }
    }
}

impl<S: StateSpace> StateValidityChecker<S::State> for PyChecker<S> {
    fn is_valid(&self, state: &S::State) -> bool {
        if self.failure.failed() {
            return false;
        }
        if self.is_valid.is_none() && self.is_valid_batch.is_none() {
            // No function: every state in the bounds is free (no GIL needed).
            return true;
        }
        Python::attach(|py| match (&self.is_valid, &self.is_valid_batch) {
            (Some(f), _) => {
                // A tuple of Python floats, as OMPL's bindings index a state: pure-Python
                // geometry on NumPy scalars runs several times slower.
                let q = PyTuple::new(py, self.space.coordinates(state));
                match q
                    .and_then(|q| f.call1(py, (q,)))
                    .and_then(|v| v.bind(py).is_truthy())
                {
                    Ok(b) => b,
                    Err(e) => {
                        self.failure.record(e);
                        false
                    }
                }
            }
            (None, Some(f)) => self
                .batch(py, f, std::slice::from_ref(state))
                .unwrap_or(false),
            (None, None) => true,
        })
    }

    /// With a batched function: every interior state of the motion (at the motion
    /// resolution, along the space's own interpolation) in one call.
    fn segment_is_valid(&self, a: &S::State, b: &S::State) -> Option<bool> {
        let f = self.is_valid_batch.as_ref()?;
        if self.failure.failed() {
            return Some(false);
        }
        let n = self.space.valid_segment_count(a, b, self.resolution).max(1);
        if n < 2 {
            return Some(true);
        }
        let inv = 1.0 / n as Real;
        let states: Vec<S::State> = (1..n)
            .map(|j| self.space.interpolate(a, b, j as Real * inv))
            .collect();
        Python::attach(|py| Some(self.batch(py, f, &states).unwrap_or(false)))
    }
}

/// A view of the first two coordinates of any state, inside the given bounds.
struct Projection<S> {
    space: S,
    bounds: Aabb2,
}

impl<S: StateSpace> SceneView<S> for Projection<S> {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        svg.rect(self.bounds, &Style::fill_stroke("#fbfbf8", "#999999", 1.0));
    }
    fn point(&self, state: &S::State) -> Vec2 {
        let c = self.space.coordinates(state);
        Vec2::new(c[0], c[1])
    }
    fn draw_robot(&self, state: &S::State, svg: &mut Svg, style: &Style) {
        svg.dot(self.point(state), 4.0, style);
    }
}

/// The state space of a user's problem.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Rn,
    SE2,
    SE3,
}

/// The user's own planning problem: a state space (`"rn"`: R^n with bounds, n = 1..8;
/// `"se2"`: positions in bounds and a heading; `"se3"`: positions in bounds and a unit
/// quaternion `qx, qy, qz, qw`) and a Python validity function.
#[pyclass(module = "piano._native", extends = Plannable, frozen)]
pub struct Problem {
    inner: Arc<UserProblem>,
}

/// The data of a [`Problem`].
struct UserProblem {
    kind: Kind,
    low: Vec<Real>,
    high: Vec<Real>,
    start: Vec<Real>,
    goal: Vec<Real>,
    is_valid: Option<Py<PyAny>>,
    is_valid_batch: Option<Py<PyAny>>,
    goal_tolerance: Real,
    resolution: Real,
}

fn coordinate_count(kind: Kind, n: usize) -> usize {
    match kind {
        Kind::Rn => n,
        Kind::SE2 => 3,
        Kind::SE3 => 7,
    }
}

#[pymethods]
impl Problem {
    /// A problem in `space` (`"rn"`, `"se2"` or `"se3"`) with position bounds
    /// `low`..`high`, from `start` to `goal` (coordinates: R^n as is, SE(2) `x, y,
    /// theta`, SE(3) `x, y, z, qx, qy, qz, qw`).
    ///
    /// `is_valid(q)` takes the state's coordinates as a tuple of floats (index it like
    /// OMPL's states; `numpy.asarray(q)` makes an array) and returns whether it is free;
    /// `is_valid_batch(Q)` takes an `(m, d)` array and returns `m` booleans (or one
    /// boolean for all): given, piano checks every motion with one call. Give either or
    /// both (then single states go to `is_valid`). `resolution` is the motion-check step
    /// as a fraction of the space's extent (OMPL's default 0.01).
    #[new]
    #[pyo3(signature = (space, low, high, start, goal, *, is_valid=None, is_valid_batch=None, goal_tolerance=0.0, resolution=0.01))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        space: &str,
        low: Vec<Real>,
        high: Vec<Real>,
        start: Vec<Real>,
        goal: Vec<Real>,
        is_valid: Option<Py<PyAny>>,
        is_valid_batch: Option<Py<PyAny>>,
        goal_tolerance: Real,
        resolution: Real,
    ) -> PyResult<PyClassInitializer<Self>> {
        let kind = match space.to_ascii_lowercase().as_str() {
            "rn" | "r^n" | "realvector" | "real_vector" => Kind::Rn,
            "se2" | "se(2)" => Kind::SE2,
            "se3" | "se(3)" => Kind::SE3,
            _ => {
                return Err(value_error(format!(
                    "space={space:?}: not a space of piano.Problem (rn, se2, se3)"
                )));
            }
        };
        let positions = match kind {
            Kind::Rn => low.len(),
            Kind::SE2 => 2,
            Kind::SE3 => 3,
        };
        if kind == Kind::Rn && !(1..=dims::MAX).contains(&low.len()) {
            return Err(value_error(format!(
                "low: R^n problems have 1 to {} dimensions, got {}",
                dims::MAX,
                low.len()
            )));
        }
        for (field, v) in [("low", &low), ("high", &high)] {
            if v.len() != positions {
                return Err(value_error(format!(
                    "{field}: {} numbers, expected {positions} (the position bounds of {space})",
                    v.len()
                )));
            }
        }
        for (i, (l, h)) in low.iter().zip(&high).enumerate() {
            if !(l.is_finite() && h.is_finite() && l < h) {
                return Err(value_error(format!(
                    "low[{i}] = {l}, high[{i}] = {h}: bounds must be finite with low < high"
                )));
            }
        }
        let d = coordinate_count(kind, positions);
        for (field, v) in [("start", &start), ("goal", &goal)] {
            if v.len() != d {
                return Err(value_error(format!(
                    "{field}: {} coordinates, expected {d} for {space}",
                    v.len()
                )));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(value_error(format!("{field}[{i}] is not a finite number")));
            }
        }
        if !(goal_tolerance >= 0.0 && goal_tolerance.is_finite()) {
            return Err(value_error(format!(
                "goal_tolerance must be a non-negative number, got {goal_tolerance}"
            )));
        }
        if !(resolution > 0.0 && resolution <= 1.0) {
            return Err(value_error(format!(
                "resolution must be in (0, 1] (a fraction of the space's extent), got {resolution}"
            )));
        }
        Python::attach(|py| {
            for (field, f) in [("is_valid", &is_valid), ("is_valid_batch", &is_valid_batch)] {
                if let Some(f) = f
                    && !f.bind(py).is_callable()
                {
                    return Err(value_error(format!("{field} must be callable")));
                }
            }
            Ok(())
        })?;
        let inner = Arc::new(UserProblem {
            kind,
            low,
            high,
            start,
            goal,
            is_valid,
            is_valid_batch,
            goal_tolerance,
            resolution,
        });
        let target = Plannable {
            target: inner.clone(),
        };
        Ok(PyClassInitializer::from(target).add_subclass(Self { inner }))
    }

    /// The number of coordinates of a state.
    #[getter]
    fn dimension(&self) -> usize {
        self.inner.dimension()
    }

    /// Checks states with the problem's validity function and bounds: `(m, d)` array in,
    /// `m` booleans out.
    fn check<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, Real>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let d = self.dimension();
        let view = states.as_array();
        if view.ncols() != d {
            return Err(value_error(format!(
                "states: {} columns, expected {d}",
                view.ncols()
            )));
        }
        let rows: Vec<Vec<Real>> = view.rows().into_iter().map(|r| r.to_vec()).collect();
        let out = self.inner.visit(py, CheckStates { rows })?;
        Ok(PyArray1::from_vec(py, out))
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "Problem({:?}, low={:?}, high={:?}, start={:?}, goal={:?})",
            match p.kind {
                Kind::Rn => "rn",
                Kind::SE2 => "se2",
                Kind::SE3 => "se3",
            },
            p.low,
            p.high,
            p.start,
            p.goal
        )
    }
}

/// Work on a user's problem in its typed space.
trait UserVisitor {
    type Output;
    fn visit<S: StateSpace + Clone + 'static>(
        self,
        py: Python<'_>,
        problem: PlanningProblem<S>,
        failure: &CallbackFailure,
        view: Option<View<S>>,
    ) -> PyResult<Self::Output>;
}

impl PlanTarget for UserProblem {
    fn plan(&self, py: Python<'_>, opts: Options) -> PyResult<PlanResult> {
        self.visit(py, PlanWith { opts })
    }
}

impl UserProblem {
    fn dimension(&self) -> usize {
        coordinate_count(self.kind, self.low.len())
    }

    fn typed<S: StateSpace + Clone + 'static, V: UserVisitor>(
        &self,
        py: Python<'_>,
        space: S,
        visitor: V,
    ) -> PyResult<V::Output> {
        let failure = CallbackFailure::default();
        let start = space
            .state_from_coordinates(&self.start)
            .map_err(|e| value_error(format!("start: {e}")))?;
        let goal = space
            .state_from_coordinates(&self.goal)
            .map_err(|e| value_error(format!("goal: {e}")))?;
        let checker = PyChecker {
            space: space.clone(),
            resolution: self.resolution,
            is_valid: self.is_valid.as_ref().map(|f| f.clone_ref(py)),
            is_valid_batch: self.is_valid_batch.as_ref().map(|f| f.clone_ref(py)),
            failure: failure.clone(),
        };
        let batched = checker.is_valid_batch.is_some();
        let mut si =
            SpaceInformation::with_resolution(space.clone(), Arc::new(checker), self.resolution);
        if batched {
            // The checker decides a motion's interior states in one call (along the
            // space's own interpolation, so this holds for SE(2) and SE(3) too).
            si = si.with_exact_segments();
        }
        let problem = PlanningProblem::new(Arc::new(si), start, goal)
            .with_goal_tolerance(self.goal_tolerance);
        let view: Option<View<S>> = (self.low.len() >= 2).then(|| {
            Box::new(Projection {
                space,
                bounds: bounds2(&self.low, &self.high),
            }) as View<S>
        });
        visitor.visit(py, problem, &failure, view)
    }

    fn visit<V: UserVisitor>(&self, py: Python<'_>, visitor: V) -> PyResult<V::Output> {
        let (lo, hi) = (&self.low, &self.high);
        match self.kind {
            Kind::SE2 => {
                let space = SE2Space::try_new([lo[0], lo[1]], [hi[0], hi[1]], 0.5)
                    .map_err(|e| value_error(e.to_string()))?;
                self.typed(py, space, visitor)
            }
            Kind::SE3 => {
                let space = SE3Space::new([lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]]);
                self.typed(py, space, visitor)
            }
            Kind::Rn => {
                macro_rules! rn {
                    ($($n:literal)*) => {
                        match lo.len() {
                            $($n => {
                                let l: [Real; $n] = lo.as_slice().try_into().expect("length checked");
                                let h: [Real; $n] = hi.as_slice().try_into().expect("length checked");
                                let space = RealVectorSpace::<$n>::new(l, h)
                                    .map_err(|e| value_error(e.to_string()))?;
                                self.typed(py, space, visitor)
                            })*
                            n => Err(value_error(format!("R^{n}: not a dimension piano.Problem has"))),
                        }
                    };
                }
                rn!(1 2 3 4 5 6 7 8)
            }
        }
    }
}

struct PlanWith {
    opts: Options,
}

impl UserVisitor for PlanWith {
    type Output = PlanResult;
    fn visit<S: StateSpace + Clone + 'static>(
        self,
        py: Python<'_>,
        problem: PlanningProblem<S>,
        failure: &CallbackFailure,
        view: Option<View<S>>,
    ) -> PyResult<PlanResult> {
        let label = Label {
            name: "problem".into(),
            source: "piano.Problem".into(),
        };
        let problem = match self.opts.goal_tolerance {
            Some(t) => problem.with_goal_tolerance(t),
            None => problem,
        };
        run(py, problem, view, &label, &self.opts, Some(failure))
    }
}

struct CheckStates {
    rows: Vec<Vec<Real>>,
}

impl UserVisitor for CheckStates {
    type Output = Vec<bool>;
    fn visit<S: StateSpace + Clone + 'static>(
        self,
        _py: Python<'_>,
        problem: PlanningProblem<S>,
        failure: &CallbackFailure,
        _view: Option<View<S>>,
    ) -> PyResult<Vec<bool>> {
        let space = problem.space();
        let mut out = Vec::with_capacity(self.rows.len());
        for (i, r) in self.rows.iter().enumerate() {
            let s = space
                .state_from_coordinates(r)
                .map_err(|e| value_error(format!("states[{i}]: {e}")))?;
            out.push(space.satisfies_bounds(&s) && problem.si.checker().is_valid(&s));
            failure.raise()?;
        }
        Ok(out)
    }
}

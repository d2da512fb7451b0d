//! Kinodynamic problems from files: the `"system"` field of scene files, and OMPL.app's
//! control problems (`problem.control = kinematic_car | dynamic_car`).
//!
//! A scene's `system` (documented in `docs/scene-format.md`) names the dynamics and their
//! constants, the control bounds and the propagation:
//!
//! ```json
//! "system": {
//!   "type": "kinematic_car",
//!   "wheelbase": 1.0,
//!   "controls": { "min": [-1.0, -0.6], "max": [1.0, 0.6] },
//!   "propagation": { "step": 0.2, "duration": [1, 10], "integrator": "rk4", "integration_step": 0.01 }
//! }
//! ```
//!
//! Types: `kinematic_car` and `unicycle` (space SE2, polygon or mesh robot; controls
//! `[v, φ]` and `[v, ω]`), `dynamic_car` (space SE2; extra state `[v, φ]` bounded by
//! `max_speed` and `max_steer`; controls `[a, ω]`), `double_integrator` (space R2, point
//! or disc robot; extra state `[vx, vy]` bounded by `max_speed`; controls `[ax, ay]`).
//! The scene's `start` and `goal` give the pose (or position); `start_velocity` and
//! `goal_velocity` the extra state (default zero). The scene's `goal_tolerance` must be
//! positive: a system with differential constraints cannot be steered onto a state
//! exactly.
//!
//! # Limits
//! Checked here, at load time, so that `piano check` refuses what `piano plan` would:
//! `1 ≤ duration[0] ≤ duration[1] ≤` [`Propagation::MAX_STEPS`] (10⁶ steps), at most 10⁷
//! integrator substeps per step and 10⁹ per control; every error names the field
//! (`system.propagation.duration`, …).

use crate::problem::KinoProblem;
use crate::propagate::{Integrator, Propagation};
use crate::systems::{DoubleIntegrator, DynamicCar, KinematicCar, Unicycle};
use crate::{ControlBounds, ControlSystem, KinoError};
use piano_collision::omplapp::{CfgFile, OmplAppProblem, OmplSpace};
use piano_collision::scene::{Robot, Scene, SpaceKind};
use piano_cspace::text::{Num, cap_tokens, quoted};
use piano_cspace::validity::{SpaceInformation, StateValidityChecker};
use piano_cspace::{Real, SE2Space, Se2, StateSpace};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxDoc {
    min: [Real; 2],
    max: [Real; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PropagationDoc {
    step: Real,
    #[serde(default)]
    duration: Option<[u32; 2]>,
    #[serde(default)]
    integrator: Option<Integrator>,
    #[serde(default)]
    integration_step: Option<Real>,
}

#[derive(Debug, Deserialize)]
// Externally tagged (the reader moves `type` into the tag): an internally tagged enum
// buffers its content, and the path of an error inside a variant would be lost.
#[serde(rename_all = "snake_case", deny_unknown_fields)]
enum SystemDoc {
    KinematicCar {
        #[serde(default)]
        wheelbase: Option<Real>,
        controls: BoxDoc,
        propagation: PropagationDoc,
    },
    Unicycle {
        controls: BoxDoc,
        propagation: PropagationDoc,
    },
    DynamicCar {
        #[serde(default)]
        wheelbase: Option<Real>,
        #[serde(default)]
        mass: Option<Real>,
        max_speed: Real,
        max_steer: Real,
        #[serde(default)]
        velocity_weight: Option<Real>,
        controls: BoxDoc,
        propagation: PropagationDoc,
        #[serde(default)]
        start_velocity: Option<[Real; 2]>,
        #[serde(default)]
        goal_velocity: Option<[Real; 2]>,
    },
    DoubleIntegrator {
        max_speed: Real,
        #[serde(default)]
        velocity_weight: Option<Real>,
        controls: BoxDoc,
        propagation: PropagationDoc,
        #[serde(default)]
        start_velocity: Option<[Real; 2]>,
        #[serde(default)]
        goal_velocity: Option<[Real; 2]>,
    },
}

/// A kinodynamic problem of any built-in system, as read from a file.
pub enum AnyProblem {
    /// The kinematic car.
    KinematicCar(KinoProblem<KinematicCar>),
    /// The unicycle.
    Unicycle(KinoProblem<Unicycle>),
    /// The second-order car.
    DynamicCar(KinoProblem<DynamicCar>),
    /// The double integrator.
    DoubleIntegrator(KinoProblem<DoubleIntegrator>),
}

impl AnyProblem {
    /// The system's name.
    pub fn system_name(&self) -> &'static str {
        match self {
            AnyProblem::KinematicCar(_) => "kinematic_car",
            AnyProblem::Unicycle(_) => "unicycle",
            AnyProblem::DynamicCar(_) => "dynamic_car",
            AnyProblem::DoubleIntegrator(_) => "double_integrator",
        }
    }

    /// The propagation setting.
    pub fn propagation(&self) -> &Propagation {
        match self {
            AnyProblem::KinematicCar(p) => &p.propagation,
            AnyProblem::Unicycle(p) => &p.propagation,
            AnyProblem::DynamicCar(p) => &p.propagation,
            AnyProblem::DoubleIntegrator(p) => &p.propagation,
        }
    }
}

fn spec_err(file: &str, field: &str, message: impl Into<String>) -> KinoError {
    KinoError::Spec {
        file: file.to_string(),
        field: field.to_string(),
        message: message.into(),
    }
}

fn propagation_of(file: &str, d: &PropagationDoc) -> Result<Propagation, KinoError> {
    let [min_steps, max_steps] = d.duration.unwrap_or([1, 10]);
    let p = Propagation {
        step: d.step,
        min_steps,
        max_steps,
        integrator: d.integrator.unwrap_or(Integrator::Rk4),
        integration_step: d.integration_step.unwrap_or(0.01_f64.min(d.step)),
    };
    p.validate().map_err(|e| match e {
        KinoError::Propagation { field, message } => {
            spec_err(file, &format!("system.propagation.{field}"), message)
        }
        other => other,
    })?;
    Ok(p)
}

fn bounds_of(file: &str, field: &str, b: &BoxDoc) -> Result<ControlBounds<[Real; 2]>, KinoError> {
    for i in 0..2 {
        if !(b.min[i].is_finite() && b.max[i].is_finite() && b.min[i] <= b.max[i]) {
            return Err(spec_err(
                file,
                field,
                format!(
                    "min[{i}] = {} must be finite and at most max[{i}] = {}",
                    Num(b.min[i]),
                    Num(b.max[i])
                ),
            ));
        }
    }
    Ok(ControlBounds {
        low: b.min,
        high: b.max,
    })
}

fn positive(file: &str, field: &str, v: Real) -> Result<Real, KinoError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(spec_err(
            file,
            field,
            format!("must be a positive number, got {}", Num(v)),
        ))
    }
}

/// Reads a scene's `system` field; `Ok(None)` when the scene has none.
pub fn problem_from_scene(scene: &Scene) -> Result<Option<AnyProblem>, KinoError> {
    let Some(value) = scene.system() else {
        return Ok(None);
    };
    let file = scene.source();
    let mut body = value.clone();
    let kind = match body.as_object_mut().map(|o| o.remove("type")) {
        None => {
            return Err(spec_err(
                file,
                "system",
                "expected an object with a \"type\"",
            ));
        }
        Some(None) => return Err(spec_err(file, "system.type", "missing")),
        Some(Some(serde_json::Value::String(kind))) => kind,
        Some(Some(other)) => {
            return Err(spec_err(
                file,
                "system.type",
                format!("expected a string, got {}", cap_tokens(&other.to_string())),
            ));
        }
    };
    let tagged = serde_json::Value::Object([(kind.clone(), body)].into_iter().collect());
    let doc: SystemDoc = serde_path_to_error::deserialize(tagged).map_err(|e| {
        let path = e.path().to_string();
        // The first segment is the variant, i.e. the `type`.
        let field = match path.split_once('.') {
            Some((_, rest)) if !rest.is_empty() => format!("system.{rest}"),
            None if path == kind => "system".to_string(),
            _ => "system.type".to_string(),
        };
        spec_err(file, &field, cap_tokens(&e.inner().to_string()))
    })?;
    let tolerance = scene.goal_tolerance();
    if tolerance.is_nan() || tolerance <= 0.0 {
        return Err(spec_err(
            file,
            "goal_tolerance",
            "a kinodynamic scene needs a positive goal_tolerance (a car cannot be steered onto a state exactly)",
        ));
    }
    let resolution = scene.resolution();
    let wrong = |what: &str| spec_err(file, "system.type", what.to_string());
    let se2_space = || -> Result<SE2Space, KinoError> {
        SE2Space::try_new(
            [scene.bounds_min()[0], scene.bounds_min()[1]],
            [scene.bounds_max()[0], scene.bounds_max()[1]],
            scene.rotation_weight(),
        )
        .map_err(|e| spec_err(file, "bounds", e.to_string()))
    };
    let se2_checker = || -> Result<Arc<dyn StateValidityChecker<Se2>>, KinoError> {
        match (&scene.kind(), scene.robot()) {
            (SpaceKind::SE2, Robot::Polygon(r)) => Ok(Arc::new(r.clone())),
            (SpaceKind::SE2, Robot::Mesh(r)) => Ok(Arc::new(r.clone())),
            _ => Err(wrong(
                "a car or unicycle needs space SE2 with a polygon or mesh robot",
            )),
        }
    };
    let pose = |v: &[Real]| Se2::new(v[0], v[1], v[2]);
    Ok(Some(match doc {
        SystemDoc::KinematicCar {
            wheelbase,
            controls,
            propagation,
        } => {
            let space = se2_space()?;
            let wheelbase = positive(file, "system.wheelbase", wheelbase.unwrap_or(1.0))?;
            let b = bounds_of(file, "system.controls", &controls)?;
            let car = KinematicCar::with_bounds(space.clone(), wheelbase, b).map_err(|e| {
                spec_err(
                    file,
                    "system.controls",
                    format!("{e} (steering must stay within ±π/2)"),
                )
            })?;
            AnyProblem::KinematicCar(KinoProblem {
                system: Arc::new(car),
                si: Arc::new(SpaceInformation::with_resolution(
                    space,
                    se2_checker()?,
                    resolution,
                )),
                propagation: propagation_of(file, &propagation)?,
                start: pose(scene.start()),
                goal: pose(scene.goal()),
                goal_tolerance: tolerance,
            })
        }
        SystemDoc::Unicycle {
            controls,
            propagation,
        } => {
            let space = se2_space()?;
            let b = bounds_of(file, "system.controls", &controls)?;
            let uni = Unicycle::with_bounds(space.clone(), b)
                .map_err(|e| spec_err(file, "system.controls", e.to_string()))?;
            AnyProblem::Unicycle(KinoProblem {
                system: Arc::new(uni),
                si: Arc::new(SpaceInformation::with_resolution(
                    space,
                    se2_checker()?,
                    resolution,
                )),
                propagation: propagation_of(file, &propagation)?,
                start: pose(scene.start()),
                goal: pose(scene.goal()),
                goal_tolerance: tolerance,
            })
        }
        SystemDoc::DynamicCar {
            wheelbase,
            mass,
            max_speed,
            max_steer,
            velocity_weight,
            controls,
            propagation,
            start_velocity,
            goal_velocity,
        } => {
            let wheelbase = positive(file, "system.wheelbase", wheelbase.unwrap_or(1.0))?;
            let mass = positive(file, "system.mass", mass.unwrap_or(1.0))?;
            let max_speed = positive(file, "system.max_speed", max_speed)?;
            let max_steer = positive(file, "system.max_steer", max_steer)?;
            if max_steer >= std::f64::consts::FRAC_PI_2 {
                return Err(spec_err(file, "system.max_steer", "must be below π/2"));
            }
            let weight = positive(
                file,
                "system.velocity_weight",
                velocity_weight.unwrap_or(0.3),
            )?;
            let space = DynamicCar::space_with(
                [scene.bounds_min()[0], scene.bounds_min()[1]],
                [scene.bounds_max()[0], scene.bounds_max()[1]],
                scene.rotation_weight(),
                max_speed,
                max_steer,
                weight,
            )
            .map_err(|e| spec_err(file, "bounds", e.to_string()))?;
            let b = bounds_of(file, "system.controls", &controls)?;
            let car = DynamicCar::new(space.clone(), wheelbase, mass, b)
                .map_err(|e| spec_err(file, "system", e.to_string()))?;
            let body = se2_checker()?;
            let checker = Arc::new(move |s: &(Se2, [Real; 2])| body.is_valid(&s.0));
            AnyProblem::DynamicCar(KinoProblem {
                system: Arc::new(car),
                si: Arc::new(SpaceInformation::with_resolution(
                    space, checker, resolution,
                )),
                propagation: propagation_of(file, &propagation)?,
                start: (pose(scene.start()), start_velocity.unwrap_or([0.0; 2])),
                goal: (pose(scene.goal()), goal_velocity.unwrap_or([0.0; 2])),
                goal_tolerance: tolerance,
            })
        }
        SystemDoc::DoubleIntegrator {
            max_speed,
            velocity_weight,
            controls,
            propagation,
            start_velocity,
            goal_velocity,
        } => {
            let body: Arc<dyn StateValidityChecker<[Real; 2]>> =
                match (&scene.kind(), scene.robot()) {
                    (SpaceKind::R2, Robot::Point(r)) => Arc::new(r.clone()),
                    (SpaceKind::R2, Robot::Disc(r)) => Arc::new(r.clone()),
                    _ => {
                        return Err(wrong(
                            "a double integrator needs space R2 with a point or disc robot",
                        ));
                    }
                };
            let max_speed = positive(file, "system.max_speed", max_speed)?;
            let weight = positive(
                file,
                "system.velocity_weight",
                velocity_weight.unwrap_or(0.5),
            )?;
            let b = bounds_of(file, "system.controls", &controls)?;
            let accel = b.high[0].abs().max(b.low[0].abs());
            let mut di = DoubleIntegrator::new(
                [scene.bounds_min()[0], scene.bounds_min()[1]],
                [scene.bounds_max()[0], scene.bounds_max()[1]],
                max_speed,
                accel,
                weight,
            )
            .map_err(|e| spec_err(file, "bounds", e.to_string()))?;
            di.set_control_bounds(b);
            let space = di.space().clone();
            let checker = Arc::new(move |s: &([Real; 2], [Real; 2])| body.is_valid(&s.0));
            AnyProblem::DoubleIntegrator(KinoProblem {
                system: Arc::new(di),
                si: Arc::new(SpaceInformation::with_resolution(
                    space, checker, resolution,
                )),
                propagation: propagation_of(file, &propagation)?,
                start: (
                    [scene.start()[0], scene.start()[1]],
                    start_velocity.unwrap_or([0.0; 2]),
                ),
                goal: (
                    [scene.goal()[0], scene.goal()[1]],
                    goal_velocity.unwrap_or([0.0; 2]),
                ),
                goal_tolerance: tolerance,
            })
        }
    }))
}

/// The goal tolerance of an OMPL.app control problem: `tolerance` if given, else the
/// cfg's `problem.threshold` if it has one, else 1.0 (what `ompl_bench` uses; OMPL.app's
/// own 1e-6 is never reached by a car).
pub fn cfg_goal_tolerance(cfg_path: &Path, tolerance: Option<Real>) -> Result<Real, KinoError> {
    if let Some(t) = tolerance {
        return Ok(t);
    }
    goal_tolerance_of(&read_cfg(cfg_path)?, &cfg_path.display().to_string(), None)
}

fn goal_tolerance_of(
    cfg: &CfgFile,
    file: &str,
    tolerance: Option<Real>,
) -> Result<Real, KinoError> {
    if let Some(t) = tolerance {
        return Ok(t);
    }
    match cfg.get("problem.threshold").filter(|s| !s.is_empty()) {
        None => Ok(1.0),
        Some(v) => v
            .parse::<Real>()
            .ok()
            .filter(|x| *x > 0.0 && x.is_finite())
            .ok_or_else(|| {
                KinoError::Unsupported(format!(
                    "{file}: problem.threshold: expected a positive number, got {}",
                    quoted(v)
                ))
            }),
    }
}

fn read_cfg(cfg_path: &Path) -> Result<CfgFile, KinoError> {
    let file = cfg_path.display().to_string();
    let text = piano_collision::read_input_text(cfg_path)
        .map_err(|e| KinoError::Unsupported(format!("{file}: cannot read: {e}")))?;
    CfgFile::parse(&text, &file).map_err(|e| KinoError::Unsupported(e.to_string()))
}

/// OMPL.app's control problem of a loaded cfg, with OMPL.app's models and OMPL's
/// propagation defaults (`Δ = 0.01 × extent`, 1–10 steps, RK4 with `h = 0.01`; the cfg
/// keys `problem.propagation_step_size`, `problem.min_control_duration` and
/// `problem.max_control_duration` override them, as in `ompl_bench`).
pub fn problem_from_cfg(
    problem: &OmplAppProblem,
    cfg_path: &Path,
    tolerance: Option<Real>,
) -> Result<AnyProblem, KinoError> {
    problem_from_parsed_cfg(problem, &read_cfg(cfg_path)?, tolerance)
}

/// [`problem_from_cfg`] on the parsed cfg (no IO): `problem` loaded from it (for example
/// by [`OmplAppProblem::from_cfg`]), `cfg` for the propagation keys.
pub fn problem_from_parsed_cfg(
    problem: &OmplAppProblem,
    cfg: &CfgFile,
    tolerance: Option<Real>,
) -> Result<AnyProblem, KinoError> {
    let file = problem.source.clone();
    let Some(control) = problem.control.as_deref() else {
        return Err(KinoError::Unsupported(format!(
            "{file}: not a control problem (no problem.control)"
        )));
    };
    if problem.space != OmplSpace::SE2 {
        return Err(KinoError::Unsupported(format!(
            "{file}: control problems are planar (SE(2))"
        )));
    }
    let tolerance = goal_tolerance_of(cfg, &file, tolerance)?;
    let number = |key: &str| -> Result<Option<Real>, KinoError> {
        match cfg.get(key).filter(|s| !s.is_empty()) {
            None => Ok(None),
            Some(v) => v
                .parse::<Real>()
                .ok()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| {
                    KinoError::Unsupported(format!(
                        "{file}: {key}: expected a finite number, got {}",
                        quoted(v)
                    ))
                }),
        }
    };
    let low = [problem.bounds_min[0], problem.bounds_min[1]];
    let high = [problem.bounds_max[0], problem.bounds_max[1]];
    let se2 = SE2Space::try_new(low, high, 0.5)
        .map_err(|e| KinoError::Unsupported(format!("{file}: {e}")))?;
    let propagation = |extent: Real| -> Result<Propagation, KinoError> {
        let mut p = Propagation::ompl_default(extent);
        if let Some(s) = number("problem.propagation_step_size")? {
            p.step = s;
        }
        // Durations are whole numbers of steps; anything else is refused, not rounded.
        let steps = |key: &str| -> Result<Option<u32>, KinoError> {
            match number(key)? {
                None => Ok(None),
                Some(m) if m >= 1.0 && m <= Propagation::MAX_STEPS as Real && m.fract() == 0.0 => {
                    Ok(Some(m as u32))
                }
                Some(m) => Err(KinoError::Unsupported(format!(
                    "{file}: {key}: expected a whole number of steps from 1 to {}, got {}",
                    Propagation::MAX_STEPS,
                    Num(m)
                ))),
            }
        };
        if let Some(m) = steps("problem.min_control_duration")? {
            p.min_steps = m;
        }
        if let Some(m) = steps("problem.max_control_duration")? {
            p.max_steps = m;
        }
        p.validate().map_err(|e| match e {
            KinoError::Propagation { field, message } => KinoError::Unsupported(format!(
                "{file}: {}: {message}",
                match field {
                    "step" => "problem.propagation_step_size",
                    "duration" => "problem.min_control_duration/max_control_duration",
                    _ => "propagation",
                }
            )),
            other => other,
        })?;
        Ok(p)
    };
    let robot = problem.robot.clone();
    let start = Se2::new(problem.start[0], problem.start[1], problem.start[2]);
    let goal = Se2::new(problem.goal[0], problem.goal[1], problem.goal[2]);
    match control {
        "kinematic_car" => {
            let car = KinematicCar::ompl(se2.clone());
            let extent = se2.maximum_extent();
            Ok(AnyProblem::KinematicCar(KinoProblem {
                system: Arc::new(car),
                si: Arc::new(SpaceInformation::new(se2, Arc::new(robot))),
                propagation: propagation(extent)?,
                start,
                goal,
                goal_tolerance: tolerance,
            }))
        }
        "dynamic_car" => {
            let car = DynamicCar::ompl(low, high);
            let space = car.space().clone();
            let extent = space.maximum_extent();
            let checker = Arc::new(move |s: &(Se2, [Real; 2])| robot.is_valid(&s.0));
            Ok(AnyProblem::DynamicCar(KinoProblem {
                system: Arc::new(car),
                si: Arc::new(SpaceInformation::new(space, checker)),
                propagation: propagation(extent)?,
                start: (start, [0.0; 2]),
                goal: (goal, [0.0; 2]),
                goal_tolerance: tolerance,
            }))
        }
        other => Err(KinoError::Unsupported(format!(
            "{file}: problem.control = {}; piano knows kinematic_car and dynamic_car",
            quoted(other)
        ))),
    }
}

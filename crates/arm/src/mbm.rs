//! The MotionBenchMaker problem format (as converted to JSON for VAMP's Panda sets), which
//! is also the format for a user's own arm problems.
//!
//! ```jsonc
//! {
//!   "set": "cage",                      // the set's name; "box" selects VAMP's box rule
//!   "joint_names": ["panda_joint1", …], // must be the robot's active joints, in order
//!   "cylinders": "capsule",             // optional: "capsule" | "box" | "cylinder"
//!   "problems": [{
//!     "index": 1, "start": [...], "goals": [[...], …], "valid": true,
//!     "obstacles": [
//!       {"type": "box", "position": [x,y,z], "rotation": [[…],[…],[…]], "half_extents": [hx,hy,hz]},
//!       {"type": "cylinder", "position": …, "orientation_xyzw": [x,y,z,w], "radius": r, "length": l},
//!       {"type": "capsule", "position": …, "rotation": …, "radius": r, "length": l},
//!       {"type": "sphere", "position": …, "radius": r}
//!     ]
//!   }, …]
//! }
//! ```
//!
//! An obstacle's pose is its centre and either `rotation` (row-major 3×3, columns are the
//! local axes) or `orientation_xyzw`; with neither, the identity. Cylinders and capsules
//! run along their local z axis, `length` is the full length of the axis segment.
//! Unknown fields (`euler_xyz`, `start_valid`, …) are ignored.
//!
//! # Cylinders
//! VAMP does not test true cylinders: it tests the capsule around the cylinder's axis
//! segment, and in MBM's `box` set the box `(r, r, L/2)` instead (so that the can can be
//! grasped from above). [`CylinderRule`] reproduces both, and offers the exact solid
//! cylinder too. The default is VAMP's: `box` for the set named `"box"`, `capsule`
//! otherwise.

use crate::ArmError;
use crate::collision::{Environment, Obstacle};
use crate::model::ArmModel;
use glam::{DMat3, DQuat, DVec3};
use piano_cspace::problem::{Goal, GoalRegion, PlanningProblem};
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{RealVectorSpace, StateSpace};
use serde::Deserialize;
use std::sync::Arc;

/// The seven Panda sets of MotionBenchMaker, in VAMP's order.
pub const MBM_PANDA_SETS: [&str; 7] = [
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
];

/// How cylinders are tested.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CylinderRule {
    /// The capsule around the axis segment (VAMP's default).
    Capsule,
    /// The box with half extents `(r, r, L/2)` and the same pose (VAMP, set `box`).
    Box,
    /// The exact solid cylinder.
    Cylinder,
}

/// One obstacle as written in the file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ObstacleSpec {
    /// An oriented box.
    Box {
        /// The object's name (informational).
        #[serde(default)]
        name: Option<String>,
        /// Centre.
        position: [f64; 3],
        /// Row-major rotation.
        #[serde(default)]
        rotation: Option<[[f64; 3]; 3]>,
        /// Unit quaternion x, y, z, w (used when `rotation` is absent).
        #[serde(default)]
        orientation_xyzw: Option<[f64; 4]>,
        /// Half sizes along the local axes.
        half_extents: [f64; 3],
    },
    /// A cylinder along local z (tested by the set's [`CylinderRule`]).
    Cylinder {
        /// The object's name (informational).
        #[serde(default)]
        name: Option<String>,
        /// Centre.
        position: [f64; 3],
        /// Row-major rotation.
        #[serde(default)]
        rotation: Option<[[f64; 3]; 3]>,
        /// Unit quaternion x, y, z, w (used when `rotation` is absent).
        #[serde(default)]
        orientation_xyzw: Option<[f64; 4]>,
        /// Radius.
        radius: f64,
        /// Full length along local z.
        length: f64,
    },
    /// A capsule around a segment along local z.
    Capsule {
        /// The object's name (informational).
        #[serde(default)]
        name: Option<String>,
        /// Centre of the segment.
        position: [f64; 3],
        /// Row-major rotation.
        #[serde(default)]
        rotation: Option<[[f64; 3]; 3]>,
        /// Unit quaternion x, y, z, w (used when `rotation` is absent).
        #[serde(default)]
        orientation_xyzw: Option<[f64; 4]>,
        /// Radius.
        radius: f64,
        /// Length of the axis segment.
        length: f64,
    },
    /// A ball.
    Sphere {
        /// The object's name (informational).
        #[serde(default)]
        name: Option<String>,
        /// Centre.
        position: [f64; 3],
        /// Radius.
        radius: f64,
    },
}

fn yes() -> bool {
    true
}

/// One problem.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct MbmProblem {
    /// Its number in the set.
    pub index: u32,
    /// The start configuration.
    pub start: Vec<f64>,
    /// Goal configurations; a path may end at any one.
    pub goals: Vec<Vec<f64>>,
    /// The scene.
    pub obstacles: Vec<ObstacleSpec>,
    /// Whether the problem is valid per the file (VAMP: start valid and a goal valid);
    /// default true.
    #[serde(default = "yes")]
    pub valid: bool,
}

/// A problem file: a named set of problems for one robot.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct ProblemSet {
    /// The set's name.
    pub set: String,
    /// The robot's name (informational).
    #[serde(default)]
    pub robot: Option<String>,
    /// The robot's active joints, in configuration order.
    pub joint_names: Vec<String>,
    /// How cylinders are tested; default: VAMP's rule for the set's name.
    #[serde(default)]
    pub cylinders: Option<CylinderRule>,
    /// The problems.
    pub problems: Vec<MbmProblem>,
    /// The file it was read from.
    #[serde(skip)]
    pub file: String,
}

impl ProblemSet {
    /// Reads a problem set from JSON text; `file` names it in errors.
    ///
    /// # Errors
    /// [`ArmError::Json`] with the path of the offending field when the text does not
    /// follow the schema; [`ArmError::BadField`] when a value is out of range: a joint
    /// vector of the wrong length or with a non-finite value, a problem without goals,
    /// a negative or non-finite size, a rotation that is not a rotation matrix (to 1e-6)
    /// or a quaternion that is not a unit quaternion (to 1e-6).
    pub fn parse(text: &str, file: &str) -> Result<ProblemSet, ArmError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let mut set: ProblemSet =
            serde_path_to_error::deserialize(de).map_err(|e| ArmError::Json {
                file: file.to_string(),
                line: e.inner().line(),
                path: e.path().to_string(),
                message: e.inner().to_string(),
            })?;
        set.file = file.to_string();
        set.validate().map_err(|e| e.located_in(text))?;
        Ok(set)
    }

    /// Reads a problem file.
    pub fn load(path: &std::path::Path) -> Result<ProblemSet, ArmError> {
        Self::parse(&crate::urdf::read_file(path)?, &path.display().to_string())
    }

    fn bad(&self, field: String, expected: impl Into<String>) -> ArmError {
        ArmError::BadField {
            file: self.file.clone(),
            line: None,
            field,
            expected: expected.into(),
        }
    }

    fn validate(&self) -> Result<(), ArmError> {
        let n = self.joint_names.len();
        if n == 0 {
            return Err(self.bad("joint_names".into(), "at least one joint name"));
        }
        for (pi, p) in self.problems.iter().enumerate() {
            let vec_ok = |v: &[f64]| v.len() == n && v.iter().all(|x| x.is_finite());
            if !vec_ok(&p.start) {
                return Err(self.bad(
                    format!("problems[{pi}].start"),
                    format!("{n} finite joint values (one per joint_names entry)"),
                ));
            }
            if p.goals.is_empty() {
                return Err(self.bad(format!("problems[{pi}].goals"), "at least one goal"));
            }
            for (gi, g) in p.goals.iter().enumerate() {
                if !vec_ok(g) {
                    return Err(self.bad(
                        format!("problems[{pi}].goals[{gi}]"),
                        format!("{n} finite joint values (one per joint_names entry)"),
                    ));
                }
            }
            for (oi, o) in p.obstacles.iter().enumerate() {
                let at = |f: &str| format!("problems[{pi}].obstacles[{oi}].{f}");
                let nonneg = |v: f64| v.is_finite() && v >= 0.0;
                let position = match o {
                    ObstacleSpec::Box { position, .. }
                    | ObstacleSpec::Cylinder { position, .. }
                    | ObstacleSpec::Capsule { position, .. }
                    | ObstacleSpec::Sphere { position, .. } => position,
                };
                if !position.iter().all(|x| x.is_finite()) {
                    return Err(self.bad(at("position"), "three finite numbers"));
                }
                match o {
                    ObstacleSpec::Box { half_extents, .. } => {
                        if !half_extents.iter().all(|&h| nonneg(h)) {
                            return Err(self.bad(at("half_extents"), "three finite numbers ≥ 0"));
                        }
                    }
                    ObstacleSpec::Cylinder { radius, length, .. }
                    | ObstacleSpec::Capsule { radius, length, .. } => {
                        if !nonneg(*radius) {
                            return Err(self.bad(at("radius"), "a finite number ≥ 0"));
                        }
                        if !nonneg(*length) {
                            return Err(self.bad(at("length"), "a finite number ≥ 0"));
                        }
                    }
                    ObstacleSpec::Sphere { radius, .. } => {
                        if !nonneg(*radius) {
                            return Err(self.bad(at("radius"), "a finite number ≥ 0"));
                        }
                    }
                }
                match o {
                    ObstacleSpec::Box {
                        rotation,
                        orientation_xyzw,
                        ..
                    }
                    | ObstacleSpec::Cylinder {
                        rotation,
                        orientation_xyzw,
                        ..
                    }
                    | ObstacleSpec::Capsule {
                        rotation,
                        orientation_xyzw,
                        ..
                    } => {
                        if let Some(r) = rotation {
                            let m = row_major(r);
                            let err = (m.transpose() * m - DMat3::IDENTITY)
                                .to_cols_array()
                                .iter()
                                .fold(0.0f64, |a, v| a.max(v.abs()));
                            if !(err < 1e-6 && (m.determinant() - 1.0).abs() < 1e-6) {
                                return Err(self.bad(
                                    at("rotation"),
                                    "a rotation matrix (orthonormal rows, determinant 1, to 1e-6)",
                                ));
                            }
                        } else if let Some(q) = orientation_xyzw {
                            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                            if (norm - 1.0).abs() >= 1e-6 || norm.is_nan() {
                                return Err(self.bad(
                                    at("orientation_xyzw"),
                                    "a unit quaternion x, y, z, w (norm 1 to 1e-6)",
                                ));
                            }
                        }
                    }
                    ObstacleSpec::Sphere { .. } => {}
                }
            }
        }
        Ok(())
    }

    /// Checks that the file's joints are the model's active joints in order.
    ///
    /// # Errors
    /// [`ArmError::BadField`] on `joint_names` otherwise.
    pub fn check_robot(&self, model: &ArmModel) -> Result<(), ArmError> {
        if self.joint_names.as_slice() != model.joint_names() {
            return Err(self.bad(
                "joint_names".into(),
                format!(
                    "the active joints of robot \"{}\" in order: {:?}",
                    model.name(),
                    model.joint_names()
                ),
            ));
        }
        Ok(())
    }

    /// The cylinder rule in force: the file's, or VAMP's for the set's name.
    pub fn cylinder_rule(&self) -> CylinderRule {
        self.cylinders.unwrap_or(if self.set == "box" {
            CylinderRule::Box
        } else {
            CylinderRule::Capsule
        })
    }

    /// The scene of problem `p` under this set's cylinder rule.
    pub fn environment(&self, p: &MbmProblem) -> Environment {
        p.environment(self.cylinder_rule())
    }
}

fn row_major(r: &[[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array_2d(r).transpose()
}

fn rotation_of(rotation: &Option<[[f64; 3]; 3]>, q: &Option<[f64; 4]>) -> DMat3 {
    match (rotation, q) {
        (Some(r), _) => row_major(r),
        (None, Some(q)) => DMat3::from_quat(DQuat::from_xyzw(q[0], q[1], q[2], q[3]).normalize()),
        (None, None) => DMat3::IDENTITY,
    }
}

impl MbmProblem {
    /// The scene under a cylinder rule.
    pub fn environment(&self, rule: CylinderRule) -> Environment {
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| match o {
                ObstacleSpec::Box {
                    position,
                    rotation,
                    orientation_xyzw,
                    half_extents,
                    ..
                } => Obstacle::Cuboid {
                    center: DVec3::from_array(*position),
                    rotation: rotation_of(rotation, orientation_xyzw),
                    half_extents: DVec3::from_array(*half_extents),
                },
                ObstacleSpec::Sphere {
                    position, radius, ..
                } => Obstacle::Sphere {
                    center: DVec3::from_array(*position),
                    radius: *radius,
                },
                ObstacleSpec::Capsule {
                    position,
                    rotation,
                    orientation_xyzw,
                    radius,
                    length,
                    ..
                } => capsule(
                    DVec3::from_array(*position),
                    rotation_of(rotation, orientation_xyzw),
                    *radius,
                    *length,
                ),
                ObstacleSpec::Cylinder {
                    position,
                    rotation,
                    orientation_xyzw,
                    radius,
                    length,
                    ..
                } => {
                    let center = DVec3::from_array(*position);
                    let rotation = rotation_of(rotation, orientation_xyzw);
                    match rule {
                        CylinderRule::Capsule => capsule(center, rotation, *radius, *length),
                        CylinderRule::Box => Obstacle::Cuboid {
                            center,
                            rotation,
                            half_extents: DVec3::new(*radius, *radius, length / 2.0),
                        },
                        CylinderRule::Cylinder => Obstacle::Cylinder {
                            center,
                            rotation,
                            radius: *radius,
                            half_length: length / 2.0,
                        },
                    }
                }
            })
            .collect();
        Environment::new(obstacles)
    }

    /// The start as a fixed-size state.
    ///
    /// # Errors
    /// [`ArmError::DofMismatch`] when the problem does not have `N` joints.
    pub fn start<const N: usize>(&self) -> Result<[f64; N], ArmError> {
        to_state(&self.start)
    }

    /// The goals as fixed-size states.
    ///
    /// # Errors
    /// [`ArmError::DofMismatch`] when the problem does not have `N` joints.
    pub fn goals<const N: usize>(&self) -> Result<Vec<[f64; N]>, ArmError> {
        self.goals.iter().map(|g| to_state(g)).collect()
    }

    /// The planning problem in `si`: from the start to the single goal, or to any of
    /// several goals (a [`GoalSet`]).
    ///
    /// # Errors
    /// [`ArmError::DofMismatch`] when the problem does not have `N` joints.
    pub fn planning_problem<const N: usize>(
        &self,
        si: Arc<SpaceInformation<RealVectorSpace<N>>>,
    ) -> Result<PlanningProblem<RealVectorSpace<N>>, ArmError> {
        let start = self.start::<N>()?;
        let mut goals = self.goals::<N>()?;
        if goals.len() == 1 {
            return Ok(PlanningProblem::new(si, start, goals.remove(0)));
        }
        Ok(PlanningProblem {
            si,
            start,
            goal: Goal::Region {
                region: Arc::new(GoalSet { goals }),
                tolerance: 0.0,
            },
        })
    }
}

fn to_state<const N: usize>(v: &[f64]) -> Result<[f64; N], ArmError> {
    v.try_into().map_err(|_| ArmError::DofMismatch {
        robot: "<problem>".to_string(),
        expected: N,
        found: v.len(),
    })
}

fn capsule(center: DVec3, rotation: DMat3, radius: f64, length: f64) -> Obstacle {
    let half = rotation.z_axis * (length / 2.0);
    Obstacle::Capsule {
        a: center + half,
        b: center - half,
        radius,
    }
}

/// A finite set of goal states: reaching any one solves the problem.
#[derive(Clone, Debug, PartialEq)]
pub struct GoalSet<const N: usize> {
    /// The goal states.
    pub goals: Vec<[f64; N]>,
}

impl<const N: usize> GoalRegion<RealVectorSpace<N>> for GoalSet<N> {
    fn distance(&self, space: &RealVectorSpace<N>, state: &[f64; N]) -> f64 {
        self.goals
            .iter()
            .map(|g| space.distance(g, state))
            .fold(f64::INFINITY, f64::min)
    }

    fn sample(&self, _space: &RealVectorSpace<N>, rng: &mut dyn rand::Rng) -> [f64; N] {
        let k = (rng.next_u64() % self.goals.len() as u64) as usize;
        self.goals[k]
    }
}

//! OMPL.app's rigid-body problem files (`.cfg`), read with OMPL.app's exact semantics.
//!
//! A `.cfg` is an INI file (`boost::program_options` style: `[section]`, `key = value`,
//! `#` comments). piano reads the `[problem]` section (meshes, start, goal, volume bounds,
//! goal threshold, sampler, objective, control), the `[benchmark]` section and the
//! `[planner]` section (planner names and their `name.param=value` settings).
//!
//! The semantics follow OMPL.app (see the benchmark folder's README):
//! * the robot mesh is moved so that its reference point — the mean of its vertices as
//!   OMPL.app's importer (assimp) delivers them — sits at its frame's origin: a robot
//!   vertex `v` at state `(t, R)` is at `R·(v − c) + t`. piano computes that mean from
//!   the mesh file as OMPL.app does ([`crate::omplapp_mesh`]: OBJ, COLLADA, STL, OFF);
//!   the cfg key `problem.robot_centre = x y z` (piano's own; OMPL.app ignores unknown
//!   keys) gives it instead, and for a mesh whose mean piano cannot reproduce, a
//!   `problems.json` with `robot_centre` next to the cfg's folder is used if there is one;
//! * 2D problems move a 3D mesh in the plane z = 0, rotating about +z (SE(2)); 3D problems
//!   are SE(3) with the rotation given as axis–angle;
//! * states outside the `volume` bounds are invalid; validity is mesh against mesh.
//!
//! Meshes are read as OMPL.app reads them ([`crate::omplapp_mesh`]): `.obj`, `.dae`,
//! `.stl` and `.off` directly; a mesh in another format is read from the Wavefront `.obj`
//! of the same name next to it, if there is one (its reference point then needs
//! `problem.robot_centre` or `problems.json`).

use crate::omplapp_mesh::{MeshFormat, OmplAppMesh, ReferencePoint};
use crate::robot::MeshRobot;
use crate::{CollisionError, Shape3, TriangleMesh, World3};
use piano_cspace::problem::{Goal, PlanningProblem};
use piano_cspace::text::{Num, nums, quoted};
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, SE2Space, SE3Space, Se2, Se3};
use piano_geom::{Quat, Vec3};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A mistake in a `.cfg` file (or a missing file it needs).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct CfgError {
    /// The file.
    pub file: String,
    /// The 1-based line, when the mistake is on one.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

/// The parsed INI: `section.key` → (value, line).
#[derive(Clone, Debug, Default)]
pub struct CfgFile {
    /// Every setting as `section.key`.
    pub values: BTreeMap<String, (String, usize)>,
    /// The `[planner]` section's planner instances, in order: (name, parameters).
    pub planners: Vec<(String, Vec<(String, String)>)>,
}

impl CfgFile {
    /// Parses INI text.
    pub fn parse(text: &str, file: &str) -> Result<Self, CfgError> {
        let mut out = CfgFile::default();
        let mut section = String::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let l = raw.split('#').next().unwrap_or("").trim();
            if l.is_empty() {
                continue;
            }
            if let Some(rest) = l.strip_prefix('[') {
                let Some(name) = rest.strip_suffix(']') else {
                    return Err(CfgError {
                        file: file.into(),
                        line: Some(line),
                        message: format!("expected `[section]`, got {}", quoted(l)),
                    });
                };
                section = name.trim().to_string();
                continue;
            }
            let Some((key, value)) = l.split_once('=') else {
                return Err(CfgError {
                    file: file.into(),
                    line: Some(line),
                    message: format!("expected `key = value`, got {}", quoted(l)),
                });
            };
            let (key, value) = (key.trim().to_string(), value.trim().to_string());
            if section == "planner" {
                match key.split_once('.') {
                    None => out.planners.push((key, Vec::new())),
                    Some((planner, param)) => {
                        match out.planners.iter_mut().rev().find(|(n, _)| *n == planner) {
                            Some((_, params)) => params.push((param.to_string(), value)),
                            None => {
                                return Err(CfgError {
                                    file: file.into(),
                                    line: Some(line),
                                    message: format!(
                                        "parameter {} for planner {}, which is not declared above it",
                                        quoted(&key),
                                        quoted(planner)
                                    ),
                                });
                            }
                        }
                    }
                }
            } else {
                out.values.insert(format!("{section}.{key}"), (value, line));
            }
        }
        Ok(out)
    }

    /// A raw value.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(|(v, _)| v.as_str())
    }

    fn number(&self, key: &str, file: &str) -> Result<Option<Real>, CfgError> {
        match self.values.get(key) {
            None => Ok(None),
            Some((v, _)) if v.is_empty() => Ok(None),
            Some((v, line)) => v
                .parse::<Real>()
                .ok()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| CfgError {
                    file: file.into(),
                    line: Some(*line),
                    message: format!("{key}: expected a finite number, got {}", quoted(v)),
                }),
        }
    }

    /// The line a key was set on.
    pub fn line_of(&self, key: &str) -> Option<usize> {
        self.values.get(key).map(|(_, l)| *l)
    }

    /// A required key's value.
    fn key(&self, key: &str, file: &str) -> Result<&str, CfgError> {
        self.get(key).ok_or_else(|| CfgError {
            file: file.into(),
            line: None,
            message: format!("missing key {key}"),
        })
    }

    fn required(&self, key: &str, file: &str) -> Result<Real, CfgError> {
        self.number(key, file)?.ok_or_else(|| CfgError {
            file: file.into(),
            line: None,
            message: format!("missing key {key}"),
        })
    }
}

/// The space of an OMPL.app problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OmplSpace {
    /// A planar problem (3D meshes, SE(2) motion).
    SE2,
    /// A spatial problem.
    SE3,
}

/// An OMPL.app problem, loaded.
#[derive(Clone)]
pub struct OmplAppProblem {
    /// `problem.name`.
    pub name: String,
    /// The cfg file.
    pub source: String,
    /// SE(2) or SE(3).
    pub space: OmplSpace,
    /// Position bounds (2 or 3 values each).
    pub bounds_min: Vec<Real>,
    /// Position bounds.
    pub bounds_max: Vec<Real>,
    /// The robot (its mesh already shifted by the reference point) among the world mesh.
    pub robot: MeshRobot,
    /// Start: `[x, y, yaw]` or `[x, y, z, qx, qy, qz, qw]`.
    pub start: Vec<Real>,
    /// Goal, as `start`.
    pub goal: Vec<Real>,
    /// `problem.threshold` (default 1e-6).
    pub goal_threshold: Real,
    /// `problem.sampler` (`uniform` when absent).
    pub sampler: String,
    /// `problem.objective`, if any.
    pub objective: Option<String>,
    /// `problem.control` (`kinematic_car`, `dynamic_car`) for control problems.
    pub control: Option<String>,
    /// `benchmark.time_limit`, if given.
    pub time_limit: Option<Real>,
    /// `benchmark.run_count`, if given.
    pub run_count: Option<usize>,
    /// The `[planner]` instances and their parameters.
    pub planners: Vec<(String, Vec<(String, String)>)>,
    /// The reference point subtracted from the robot's vertices.
    pub robot_centre: Vec3,
}

fn find_mesh(cfg_dir: &Path, name: &str) -> Option<PathBuf> {
    let obj = Path::new(name).with_extension("obj");
    [cfg_dir.join(&obj), cfg_dir.join("..").join(&obj)]
        .into_iter()
        .find(|p| p.exists())
}

/// The mesh file a cfg names, as OMPL.app finds it (the cfg's folder, then its parent),
/// when piano reads its format.
fn find_named_mesh(cfg_dir: &Path, name: &str) -> Option<PathBuf> {
    MeshFormat::from_path(Path::new(name))?;
    [cfg_dir.join(name), cfg_dir.join("..").join(name)]
        .into_iter()
        .find(|p| p.is_file())
}

/// `problem.robot_centre = x y z` (commas allowed), if the cfg sets it.
fn centre_key(cfg: &CfgFile, file: &str) -> Result<Option<Vec3>, CfgError> {
    let Some((v, line)) = cfg.values.get("problem.robot_centre") else {
        return Ok(None);
    };
    let nums: Option<Vec<Real>> = v
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| t.parse::<Real>().ok().filter(|x| x.is_finite()))
        .collect();
    match nums.as_deref() {
        Some([x, y, z]) => Ok(Some(Vec3::new(*x, *y, *z))),
        _ => Err(CfgError {
            file: file.into(),
            line: Some(*line),
            message: format!(
                "problem.robot_centre: expected three finite numbers `x y z`, got {}",
                quoted(v)
            ),
        }),
    }
}

/// Looks up `robot_centre` for a cfg in `problems.json` (in the cfg's folder or its parent).
fn robot_centre(cfg_path: &Path, name: &str, robot: &str) -> Result<Vec3, CfgError> {
    let file = cfg_path.display().to_string();
    let dir = cfg_path.parent().unwrap_or(Path::new("."));
    let candidates = [
        dir.join("problems.json"),
        dir.join("..").join("problems.json"),
    ];
    let Some(json_path) = candidates.iter().find(|p| p.exists()) else {
        return Err(CfgError {
            file,
            line: None,
            message: "problems.json (with OMPL.app's robot reference points) not found next to the cfg's folder; \
                      OMPL.app's reference point (the mean of assimp's vertex list) cannot be recomputed from the .obj"
                .into(),
        });
    };
    let text = crate::read_input_text(json_path).map_err(|e| CfgError {
        file: json_path.display().to_string(),
        line: None,
        message: e.to_string(),
    })?;
    let entries: Vec<serde_json::Value> = serde_json::from_str(&text).map_err(|e| CfgError {
        file: json_path.display().to_string(),
        line: Some(e.line()),
        message: e.to_string(),
    })?;
    let stem = cfg_path
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    let robot_stem = Path::new(robot)
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let entry = entries
        .iter()
        .find(|e| {
            e["cfg"].as_str().is_some_and(|c| c.ends_with(&stem))
                && e["name"].as_str() == Some(name)
        })
        .or_else(|| {
            entries
                .iter()
                .find(|e| e["robot"].as_str().is_some_and(|r| r.contains(&robot_stem)))
        });
    let Some(c) = entry.and_then(|e| e["robot_centre"].as_array()) else {
        return Err(CfgError {
            file,
            line: None,
            message: format!("no robot_centre for {stem} in {}", json_path.display()),
        });
    };
    let v: Vec<Real> = c.iter().filter_map(|x| x.as_f64()).collect();
    if v.len() != 3 {
        return Err(CfgError {
            file,
            line: None,
            message: "robot_centre must have three numbers".into(),
        });
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// The parameters of `planners` (a cfg's `[planner]` instances) for the planner named
/// `ompl_name`, in order, without the `name` key ([`OmplAppProblem::planner_params`]).
pub fn planner_params(
    planners: &[(String, Vec<(String, String)>)],
    ompl_name: &str,
) -> Vec<(String, String)> {
    planners
        .iter()
        .filter(|(n, _)| n == ompl_name)
        .flat_map(|(_, ps)| ps.iter().filter(|(k, _)| k != "name").cloned())
        .collect()
}

impl OmplAppProblem {
    /// Loads a cfg and its meshes (each read as OMPL.app reads it, or else the `.obj` of
    /// the same name next to it) and the robot's reference point: `problem.robot_centre`
    /// if the cfg sets it, else the mean OMPL.app takes of the robot mesh's vertices,
    /// else (a mesh whose mean piano does not reproduce) `robot_centre` from a
    /// `problems.json` next to the cfg's folder; see [`OmplAppProblem::from_cfg`] for
    /// what is checked.
    ///
    /// # Errors
    /// Besides [`OmplAppProblem::from_cfg`]'s: a mesh that is missing or broken (the
    /// mesh reader's message), and a reference point that none of the three gives (the
    /// message says why the mean was not reproduced and names `problem.robot_centre`).
    pub fn load(path: &Path) -> Result<Self, CfgError> {
        Self::load_with_centre(path, None)
    }

    /// [`OmplAppProblem::load`] with the robot's reference point given by the caller
    /// (`piano plan --robot-centre`), which then overrides the cfg's key, the computed
    /// mean and `problems.json`: for a robot mesh piano reads only through its `.obj`
    /// conversion (PLY and the other formats assimp reads) or one using a feature whose
    /// effect on assimp's vertex list piano does not reproduce. In 2D problems the
    /// point's z is ignored, as OMPL.app ignores it.
    ///
    /// # Errors
    /// As [`OmplAppProblem::load`]'s (a given point never fails for want of a mean).
    pub fn load_with_centre(path: &Path, given: Option<Vec3>) -> Result<Self, CfgError> {
        let file = path.display().to_string();
        let text = crate::read_input_text(path).map_err(|e| CfgError {
            file: file.clone(),
            line: None,
            message: format!("cannot read: {e}"),
        })?;
        let cfg = CfgFile::parse(&text, &file)?;
        let err = |message: String| CfgError {
            file: file.clone(),
            line: None,
            message,
        };
        let name = cfg.get("problem.name").unwrap_or("unnamed").to_string();
        let robot_name = cfg.key("problem.robot", &file)?.to_string();
        let world_name = cfg.key("problem.world", &file)?.to_string();
        let dir = path.parent().unwrap_or(Path::new("."));
        let mesh = |n: &str| -> Result<(TriangleMesh, Option<ReferencePoint>), CfgError> {
            let named = find_named_mesh(dir, n)
                .map(|p| OmplAppMesh::load(&p).map_err(|e| err(e.to_string())))
                .transpose()?;
            // The triangles of an `.obj` conversion next to the mesh (the shared benchmark
            // set's, written from assimp's own output) are preferred: piano's reading of
            // a COLLADA scene whose nodes assimp joins can differ from it in the last bits.
            let conversion = find_mesh(dir, n).filter(|p| !p.ends_with(n));
            if let Some(m) = named {
                let triangles = match conversion {
                    Some(p) => TriangleMesh::load_obj(&p).map_err(|e| err(e.to_string()))?,
                    None => m.triangles,
                };
                return Ok((triangles, Some(m.reference_point)));
            }
            let p = find_mesh(dir, n).ok_or_else(|| {
                err(format!(
                    "mesh {}: not found next to the cfg (nor its .obj conversion); piano reads .obj, .dae, .stl and .off",
                    quoted(n)
                ))
            })?;
            let m = TriangleMesh::load_obj(&p).map_err(|e| err(e.to_string()))?;
            Ok((m, None))
        };
        let (robot, point) = mesh(&robot_name)?;
        let (world, _) = mesh(&world_name)?;
        let key = centre_key(&cfg, &file)?;
        let centre = match (given.or(key), point) {
            (Some(c), _) => c,
            (None, Some(ReferencePoint::Computed { point, .. })) => point,
            (None, why) => {
                let why = match why {
                    Some(ReferencePoint::NotReproduced(w)) => w,
                    _ => format!(
                        "{}: piano reads this format only through its .obj conversion, whose vertex list is not assimp's",
                        quoted(&robot_name)
                    ),
                };
                robot_centre(path, &name, &robot_name).map_err(|e| CfgError {
                    message: format!(
                        "the robot's reference point (OMPL.app's mean of the mesh's vertices) cannot be computed: {why}; \
                         give it as `problem.robot_centre = x y z` in [problem] or, with `piano plan`, as `--robot-centre x,y,z` ({})",
                        e.message
                    ),
                    ..e
                })?
            }
        };
        Self::from_cfg(&cfg, &file, robot, world, centre)
    }

    /// Reads a cfg's text with the meshes and the reference point given (what
    /// [`OmplAppProblem::load`] does after reading the files; no IO).
    pub fn from_text(
        text: &str,
        file: &str,
        robot: TriangleMesh,
        world: TriangleMesh,
        robot_centre: Vec3,
    ) -> Result<Self, CfgError> {
        Self::from_cfg(
            &CfgFile::parse(text, file)?,
            file,
            robot,
            world,
            robot_centre,
        )
    }

    /// The problem of a parsed cfg, with its robot and world meshes and the robot's
    /// reference point (its z is ignored in 2D problems).
    ///
    /// # Errors
    /// Naming the key and, where it has one, its line: a missing `problem.robot`,
    /// `problem.world` or start/goal coordinate, a value that is not a number, bounds
    /// with `problem.volume.min.a ≥ problem.volume.max.a` (every axis needs a positive
    /// width), a non-positive `problem.threshold`, a `benchmark.run_count` that is not a
    /// whole number ≥ 1, a `benchmark.time_limit` that is not positive.
    pub fn from_cfg(
        cfg: &CfgFile,
        file: &str,
        robot: TriangleMesh,
        world: TriangleMesh,
        robot_centre: Vec3,
    ) -> Result<Self, CfgError> {
        let err = |message: String| CfgError {
            file: file.to_string(),
            line: None,
            message,
        };
        let name = cfg.get("problem.name").unwrap_or("unnamed").to_string();
        cfg.key("problem.robot", file)?;
        cfg.key("problem.world", file)?;
        let is_3d = cfg.values.contains_key("problem.start.z");
        let space = if is_3d {
            OmplSpace::SE3
        } else {
            OmplSpace::SE2
        };
        let mut centre = robot_centre;
        if space == OmplSpace::SE2 {
            centre.z = 0.0;
        }
        if !centre.is_finite() {
            return Err(err(format!(
                "the robot's reference point {centre:?} is not finite"
            )));
        }
        let robot_mesh = Arc::new(robot.translated(-centre));
        let world_mesh = Arc::new(world);
        let axes: &[&str] = if is_3d { &["x", "y", "z"] } else { &["x", "y"] };
        let mut bounds_min = Vec::new();
        let mut bounds_max = Vec::new();
        for (k, a) in axes.iter().enumerate() {
            let (min_key, max_key) = (
                format!("problem.volume.min.{a}"),
                format!("problem.volume.max.{a}"),
            );
            let (lo, hi) = match (cfg.number(&min_key, file)?, cfg.number(&max_key, file)?) {
                (Some(lo), Some(hi)) => (lo, hi),
                _ => {
                    // OMPL.app infers missing bounds from the environment's bounding box.
                    let b = world_mesh.aabb();
                    (b.min.to_array()[k], b.max.to_array()[k])
                }
            };
            if lo.abs().max(hi.abs()) > piano_cspace::MAX_BOUND {
                return Err(CfgError {
                    file: file.to_string(),
                    line: cfg.line_of(&min_key).or(cfg.line_of(&max_key)),
                    message: format!(
                        "{min_key} = {}, {max_key} = {}: bounds must lie within ±10^12",
                        Num(lo),
                        Num(hi)
                    ),
                });
            }
            // Both are finite (`number` refuses anything else).
            if lo >= hi {
                return Err(CfgError {
                    file: file.to_string(),
                    line: cfg.line_of(&min_key),
                    message: format!(
                        "{min_key} = {} must be below {max_key} = {} (every axis of the volume needs a positive width)",
                        Num(lo),
                        Num(hi)
                    ),
                });
            }
            bounds_min.push(lo);
            bounds_max.push(hi);
        }
        let state = |prefix: &str| -> Result<Vec<Real>, CfgError> {
            let x = cfg.required(&format!("problem.{prefix}.x"), file)?;
            let y = cfg.required(&format!("problem.{prefix}.y"), file)?;
            let theta = cfg
                .number(&format!("problem.{prefix}.theta"), file)?
                .unwrap_or(0.0);
            if !is_3d {
                return Ok(vec![x, y, theta]);
            }
            let z = cfg.required(&format!("problem.{prefix}.z"), file)?;
            let axis = Vec3::new(
                cfg.number(&format!("problem.{prefix}.axis.x"), file)?
                    .unwrap_or(1.0),
                cfg.number(&format!("problem.{prefix}.axis.y"), file)?
                    .unwrap_or(0.0),
                cfg.number(&format!("problem.{prefix}.axis.z"), file)?
                    .unwrap_or(0.0),
            );
            // An axis too long or too short to normalise leaves the rotation undefined.
            let unit = axis.normalize_or_zero();
            let q = if unit != Vec3::ZERO {
                Quat::from_axis_angle(unit, theta)
            } else if axis == Vec3::ZERO {
                Quat::IDENTITY
            } else {
                return Err(err(format!(
                    "problem.{prefix}.axis {} cannot be normalised",
                    nums(&axis.to_array())
                )));
            };
            Ok(vec![x, y, z, q.x, q.y, q.z, q.w])
        };
        let threshold = cfg.number("problem.threshold", file)?.unwrap_or(1e-6);
        if threshold <= 0.0 {
            return Err(CfgError {
                file: file.to_string(),
                line: cfg.line_of("problem.threshold"),
                message: format!(
                    "problem.threshold must be a positive number, got {}",
                    Num(threshold)
                ),
            });
        }
        let time_limit = cfg.number("benchmark.time_limit", file)?;
        if let Some(t) = time_limit.filter(|t| *t <= 0.0) {
            return Err(CfgError {
                file: file.to_string(),
                line: cfg.line_of("benchmark.time_limit"),
                message: format!(
                    "benchmark.time_limit must be a positive number of seconds, got {}",
                    Num(t)
                ),
            });
        }
        let run_count = match cfg.number("benchmark.run_count", file)? {
            None => None,
            Some(n) if n >= 1.0 && n.fract() == 0.0 && n <= u32::MAX as Real => Some(n as usize),
            Some(n) => {
                return Err(CfgError {
                    file: file.to_string(),
                    line: cfg.line_of("benchmark.run_count"),
                    message: format!(
                        "benchmark.run_count must be a whole number from 1 to {}, got {}",
                        u32::MAX,
                        Num(n)
                    ),
                });
            }
        };
        let world =
            Arc::new(World3::new(vec![Shape3::Mesh(world_mesh)]).map_err(|e| err(e.to_string()))?);
        let robot =
            MeshRobot::new(world, robot_mesh).map_err(|e: CollisionError| err(e.to_string()))?;
        Ok(Self {
            name,
            source: file.to_string(),
            space,
            bounds_min,
            bounds_max,
            robot,
            start: state("start")?,
            goal: state("goal")?,
            goal_threshold: threshold,
            sampler: cfg
                .get("problem.sampler")
                .filter(|s| !s.is_empty())
                .unwrap_or("uniform")
                .to_string(),
            objective: cfg
                .get("problem.objective")
                .filter(|s| !s.is_empty())
                .map(str::to_string),
            control: cfg
                .get("problem.control")
                .filter(|s| !s.is_empty())
                .map(str::to_string),
            time_limit,
            run_count,
            planners: cfg.planners.clone(),
            robot_centre: centre,
        })
    }

    /// Whether a state, in OMPL.app's coordinates (`x y yaw` in SE(2), `x y z qx qy qz
    /// qw` in SE(3)), is valid as OMPL.app judges it: its position inside the `volume`
    /// bounds (closed) and the placed robot mesh clear of the environment. `None` when
    /// `coords` has the wrong length for the space.
    pub fn is_valid_state(&self, coords: &[Real]) -> Option<bool> {
        use piano_cspace::validity::StateValidityChecker;
        let dims = self.bounds_min.len();
        let inside = |p: &[Real]| {
            p.iter()
                .zip(self.bounds_min.iter().zip(&self.bounds_max))
                .all(|(x, (lo, hi))| x >= lo && x <= hi)
        };
        match (self.space, coords) {
            (OmplSpace::SE2, [x, y, yaw]) => {
                Some(inside(&coords[..dims]) && self.robot.is_valid(&Se2::new(*x, *y, *yaw)))
            }
            (OmplSpace::SE3, [x, y, z, qx, qy, qz, qw]) => Some(
                inside(&coords[..dims])
                    && self.robot.is_valid(&Se3::new(
                        Vec3::new(*x, *y, *z),
                        Quat::from_xyzw(*qx, *qy, *qz, *qw),
                    )),
            ),
            _ => None,
        }
    }

    /// A planner parameter set in the cfg (`rrt.range=10` gives `param("rrt", "range")`).
    pub fn param(&self, planner: &str, key: &str) -> Option<&str> {
        self.planners
            .iter()
            .find(|(n, _)| n == planner)
            .and_then(|(_, ps)| ps.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str()))
    }

    /// The parameters the cfg's `[planner]` section sets for the planner OMPL.app calls
    /// `ompl_name` (`rrtconnect`), in file order, without the `name` key; the values
    /// stay text for the planner registry to check. Settings given later (on the command
    /// line) append to this list and so override it.
    pub fn planner_params(&self, ompl_name: &str) -> Vec<(String, String)> {
        planner_params(&self.planners, ompl_name)
    }

    /// The SE(2) planning problem (OMPL's weights: rotation 0.5; resolution 1%).
    pub fn se2_problem(&self) -> Option<PlanningProblem<SE2Space>> {
        if self.space != OmplSpace::SE2 {
            return None;
        }
        let space = SE2Space::try_new(
            [self.bounds_min[0], self.bounds_min[1]],
            [self.bounds_max[0], self.bounds_max[1]],
            0.5,
        )
        .ok()?;
        let si = Arc::new(SpaceInformation::new(space, Arc::new(self.robot.clone())));
        Some(PlanningProblem {
            si,
            start: Se2::new(self.start[0], self.start[1], self.start[2]),
            goal: Goal::State {
                state: Se2::new(self.goal[0], self.goal[1], self.goal[2]),
                tolerance: self.goal_threshold,
            },
        })
    }

    /// The SE(3) planning problem (OMPL's weights: rotation 1; resolution 1%).
    pub fn se3_problem(&self) -> Option<PlanningProblem<SE3Space>> {
        if self.space != OmplSpace::SE3 {
            return None;
        }
        let b = |v: &Vec<Real>| [v[0], v[1], v[2]];
        let space = SE3Space::try_new(b(&self.bounds_min), b(&self.bounds_max), 1.0).ok()?;
        let si = Arc::new(SpaceInformation::new(space, Arc::new(self.robot.clone())));
        let state = |v: &Vec<Real>| {
            Se3::new(
                Vec3::new(v[0], v[1], v[2]),
                Quat::from_xyzw(v[3], v[4], v[5], v[6]),
            )
        };
        Some(PlanningProblem {
            si,
            start: state(&self.start),
            goal: Goal::State {
                state: state(&self.goal),
                tolerance: self.goal_threshold,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planner_params_are_one_planners_settings_in_file_order_without_its_name() {
        let text = "[planner]\nrrtconnect=\nrrtconnect.name=fast\nrrtconnect.range=10\nrrt=\nrrt.range=3\nrrtconnect.intermediate_states=1\n";
        let cfg = CfgFile::parse(text, "p.cfg").unwrap();
        let pair = |k: &str, v: &str| (k.to_string(), v.to_string());
        assert_eq!(
            planner_params(&cfg.planners, "rrtconnect"),
            vec![pair("range", "10"), pair("intermediate_states", "1")]
        );
        assert_eq!(
            planner_params(&cfg.planners, "rrt"),
            vec![pair("range", "3")]
        );
        assert!(planner_params(&cfg.planners, "prm").is_empty());
    }

    #[test]
    fn ini_sections_planners_and_errors() {
        let text =
            "[problem]\nname = X # comment\nstart.x = 1.5\n\n[planner]\nrrt=\nrrt.range=10\nest=\n";
        let cfg = CfgFile::parse(text, "x.cfg").unwrap();
        assert_eq!(cfg.get("problem.name"), Some("X"));
        assert_eq!(
            cfg.planners,
            vec![
                (
                    "rrt".to_string(),
                    vec![("range".to_string(), "10".to_string())]
                ),
                ("est".to_string(), vec![])
            ]
        );
        let e = CfgFile::parse("[problem]\nname\n", "y.cfg").unwrap_err();
        assert_eq!(
            e.to_string(),
            "y.cfg:2: expected `key = value`, got \"name\""
        );
        let e = CfgFile::parse("[planner]\nrrt.range=3\n", "z.cfg").unwrap_err();
        assert!(e.to_string().contains("not declared above"));
        let cfg = CfgFile::parse("[problem]\nstart.x = abc\n", "w.cfg").unwrap();
        assert_eq!(
            cfg.number("problem.start.x", "w.cfg")
                .unwrap_err()
                .to_string(),
            "w.cfg:2: problem.start.x: expected a finite number, got \"abc\""
        );
    }
}

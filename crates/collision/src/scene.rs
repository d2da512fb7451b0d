//! Scene files: the JSON format that says the space, bounds, robot, obstacles, start and
//! goal of a problem (documented field by field in `docs/scene-format.md`).
//!
//! [`Scene::parse`] reads the JSON text (errors name the file, the field path and, for
//! syntax and type errors, the line and column); [`Scene::load`] reads a file and the
//! meshes it refers to (paths relative to the scene file). A loaded scene is validated
//! (its fields are read through accessors) and builds the typed planning problem of its
//! space: [`Scene::problem`] for any space, [`Scene::r2_problem`], [`Scene::se2_problem`],
//! … for a known one.
//!
//! # Example
//! ```
//! use piano_collision::scene::{Scene, SpaceKind};
//! let text = r#"{
//!   "name": "one box",
//!   "space": "R2",
//!   "bounds": { "min": [0, 0], "max": [10, 10] },
//!   "robot": { "type": "disc", "radius": 0.5 },
//!   "obstacles": [ { "type": "box", "center": [5, 5], "size": [2, 6] } ],
//!   "start": [1, 5],
//!   "goal": [9, 5]
//! }"#;
//! let scene = Scene::parse(text, "example.scene.json", None).unwrap();
//! assert_eq!(scene.kind(), SpaceKind::R2);
//! let problem = scene.r2_problem().unwrap();
//! assert!(problem.si.is_valid(&problem.start));
//! assert!(!problem.si.is_valid(&[5.0, 5.0]));
//! ```

use crate::robot::{ChainRobot, DiscRobot, MeshRobot, PointRobot, RigidPolygonRobot, SphereRobot};
use crate::{Shape2, Shape3, TriangleMesh, World2, World3};
use piano_cspace::arm::PlanarArm;
use piano_cspace::problem::{Goal, PlanningProblem};
use piano_cspace::text::{Num, cap_tokens};
use piano_cspace::validity::{SpaceInformation, StateValidityChecker};
use piano_cspace::{MAX_BOUND, Real, RealVectorSpace, SE2Space, SE3Space, StateSpace, TorusSpace};
use piano_geom::{Polygon, Quat, Vec2, Vec3};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;

mod problem;
pub use problem::{ChainProblem, ChainVisitor, SceneProblem};

/// A mistake in a scene file: which file, where, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {location}{message}")]
pub struct SceneError {
    /// The file (or the name given to [`Scene::parse`]).
    pub file: String,
    /// The field path (`obstacles[2].radius`) and, when known, `line L column C`.
    pub location: String,
    /// What is wrong.
    pub message: String,
}

impl SceneError {
    fn at(file: &str, field: &str, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            location: if field.is_empty() {
                String::new()
            } else {
                format!("{field}: ")
            },
            message: message.into(),
        }
    }
}

/// The configuration space of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum SpaceKind {
    /// The plane (point and disc robots).
    R2,
    /// Rigid motions of the plane (polygon robots, planar mesh robots).
    SE2,
    /// Space (point and sphere robots).
    R3,
    /// Rigid motions of space (mesh robots).
    SE3,
    /// Joint space with limits (chains).
    Rn,
    /// Joint space without limits, the torus (chains).
    Tn,
}

/// The JSON document as written (before validation).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneDoc {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: Option<String>,
    space: SpaceKind,
    #[serde(default)]
    bounds: Option<BoundsDoc>,
    robot: RobotDoc,
    #[serde(default)]
    obstacles: Vec<ObstacleDoc>,
    start: Vec<Real>,
    goal: Vec<Real>,
    #[serde(default)]
    resolution: Option<Real>,
    #[serde(default)]
    goal_tolerance: Option<Real>,
    #[serde(default)]
    rotation_weight: Option<Real>,
    #[serde(default)]
    system: Option<serde_json::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoundsDoc {
    min: Vec<Real>,
    max: Vec<Real>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum RobotDoc {
    Point,
    Disc {
        radius: Real,
    },
    Polygon {
        vertices: Vec<[Real; 2]>,
    },
    Chain {
        #[serde(default)]
        base: Option<[Real; 2]>,
        links: Vec<Real>,
        #[serde(default)]
        width: Option<Real>,
        #[serde(default)]
        self_collision: Option<bool>,
    },
    Sphere {
        radius: Real,
    },
    Mesh {
        file: String,
        #[serde(default)]
        offset: Option<[Real; 3]>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum ObstacleDoc {
    Box {
        center: [Real; 2],
        size: [Real; 2],
        #[serde(default)]
        angle: Option<Real>,
    },
    Circle {
        center: [Real; 2],
        radius: Real,
    },
    Polygon {
        vertices: Vec<[Real; 2]>,
    },
    Cuboid {
        center: [Real; 3],
        size: [Real; 3],
        #[serde(default)]
        rotation: Option<[Real; 4]>,
    },
    Sphere {
        center: [Real; 3],
        radius: Real,
    },
    Capsule {
        a: [Real; 3],
        b: [Real; 3],
        radius: Real,
    },
    Cylinder {
        center: [Real; 3],
        height: Real,
        radius: Real,
        #[serde(default)]
        rotation: Option<[Real; 4]>,
    },
    Mesh {
        file: String,
        #[serde(default)]
        offset: Option<[Real; 3]>,
    },
}

/// The robot of a scene, built.
#[derive(Clone)]
pub enum Robot {
    /// A point in the plane.
    Point(PointRobot),
    /// A disc.
    Disc(DiscRobot),
    /// A rigid polygon in SE(2).
    Polygon(RigidPolygonRobot),
    /// A planar chain.
    Chain(ChainRobot),
    /// A point or ball in space.
    Sphere(SphereRobot),
    /// A triangle mesh (planar in SE(2) scenes, free in SE(3) scenes).
    Mesh(MeshRobot),
}

/// The obstacles of a scene.
#[derive(Clone)]
pub enum Workspace {
    /// A planar world.
    Planar(Arc<World2>),
    /// A spatial world.
    Spatial(Arc<World3>),
}

/// A loaded, validated scene: the robot fits the space, the bounds make a space, the
/// start and goal have the space's coordinates and lie inside the bounds, the resolution,
/// tolerance and weight are in range. The fields are private so that these hold; read
/// them through the accessors of the same names.
#[derive(Clone)]
pub struct Scene {
    /// Its name (the file name when the file gives none).
    name: String,
    /// Its description.
    description: String,
    /// Where it was read from (for messages).
    source: String,
    /// The configuration space.
    kind: SpaceKind,
    /// Lower bounds: positions for R2/SE2/R3/SE3, joints for Rn (empty for Tn).
    bounds_min: Vec<Real>,
    /// Upper bounds, as `bounds_min`.
    bounds_max: Vec<Real>,
    /// The robot.
    robot: Robot,
    /// The obstacles.
    workspace: Workspace,
    /// The start configuration's coordinates.
    start: Vec<Real>,
    /// The goal configuration's coordinates.
    goal: Vec<Real>,
    /// Motion resolution, as a fraction of the space's maximum extent.
    resolution: Real,
    /// Goal tolerance in the space's metric (0: the exact goal).
    goal_tolerance: Real,
    /// Weight of the rotation in the SE(2)/SE(3) metric (OMPL's 0.5 and 1.0 by default).
    rotation_weight: Real,
    /// The dynamics of a kinodynamic problem (`"system"`), read by piano-kinodynamic;
    /// `None` for geometric problems.
    system: Option<serde_json::Value>,
}

fn json_error(file: &str, e: serde_path_to_error::Error<serde_json::Error>) -> SceneError {
    let path = e.path().to_string();
    // serde_path_to_error writes `?` for a segment it could not follow (inside a tagged
    // robot or obstacle): keep the part of the path that is known.
    let path = match path.find('?') {
        Some(i) => path[..i].trim_end_matches(['.', '[']).to_string(),
        None => path,
    };
    let inner = e.inner();
    let message = cap_tokens(&strip_position(&inner.to_string()));
    let location = if path.is_empty() || path == "." {
        format!("line {} column {}: ", inner.line(), inner.column())
    } else {
        format!("{path} (line {} column {}): ", inner.line(), inner.column())
    };
    SceneError {
        file: file.to_string(),
        location,
        message,
    }
}

fn strip_position(s: &str) -> String {
    match s.rfind(" at line ") {
        Some(i) => s[..i].to_string(),
        None => s.to_string(),
    }
}

fn finite(file: &str, field: &str, values: &[Real]) -> Result<(), SceneError> {
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SceneError::at(
            file,
            &format!("{field}[{i}]"),
            format!("{} is not a finite number", Num(*v)),
        ));
    }
    Ok(())
}

fn positive(file: &str, field: &str, v: Real) -> Result<(), SceneError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(SceneError::at(
            file,
            field,
            format!("must be a positive number, got {}", Num(v)),
        ))
    }
}

/// The most vertices one polygon (obstacle or robot) may have. Triangulating and
/// decomposing a simple polygon takes superlinear time (about 3 s for 10 000 vertices),
/// so a scene's load time stays bounded; detailed outlines belong in meshes.
pub const MAX_POLYGON_VERTICES: usize = 10_000;

/// The most polygon vertices a whole scene may have (obstacles and robot together).
pub const MAX_SCENE_POLYGON_VERTICES: usize = 100_000;

fn polygon_from(file: &str, field: &str, vertices: &[[Real; 2]]) -> Result<Polygon, SceneError> {
    if vertices.len() > MAX_POLYGON_VERTICES {
        return Err(SceneError::at(
            file,
            field,
            format!(
                "{} vertices; a polygon has at most {MAX_POLYGON_VERTICES}",
                vertices.len()
            ),
        ));
    }
    for (i, v) in vertices.iter().enumerate() {
        finite(file, &format!("{field}[{i}]"), v)?;
    }
    Polygon::validated(vertices.iter().map(|v| Vec2::new(v[0], v[1])).collect())
        .map_err(|e| SceneError::at(file, field, format!("not a simple polygon: {e}")))
}

fn quat_from(file: &str, field: &str, q: Option<[Real; 4]>) -> Result<Quat, SceneError> {
    match q {
        None => Ok(Quat::IDENTITY),
        Some(q) => {
            finite(file, field, &q)?;
            let quat = Quat::from_xyzw(q[0], q[1], q[2], q[3]);
            if quat.length() < 1e-9 {
                return Err(SceneError::at(
                    file,
                    field,
                    "the quaternion [qx, qy, qz, qw] has zero length",
                ));
            }
            Ok(quat.normalize())
        }
    }
}

/// Reads a mesh a scene names (`field` is its field, for messages), moved by `offset`;
/// meshes need a scene file to resolve their path against.
fn load_mesh(
    file: &str,
    base_dir: Option<&Path>,
    field: &str,
    name: &str,
    offset: Option<[Real; 3]>,
) -> Result<Arc<TriangleMesh>, SceneError> {
    let Some(dir) = base_dir else {
        return Err(SceneError::at(
            file,
            field,
            "meshes need a scene file to resolve their path against",
        ));
    };
    let path = dir.join(name);
    let mesh =
        TriangleMesh::load_obj(&path).map_err(|e| SceneError::at(file, field, e.to_string()))?;
    // Meshes share the bounds' limit, so that placed vertices stay finite.
    let within = |v: &Vec3| v.abs().max_element() <= MAX_BOUND;
    let offset_field = field.replace(".file", ".offset");
    if let Some(o) = offset {
        finite(file, &offset_field, &o)?;
        if !within(&Vec3::from(o)) {
            return Err(SceneError::at(
                file,
                &offset_field,
                "beyond ±10^12, the largest coordinate piano plans in",
            ));
        }
    }
    let mesh = match offset {
        Some(o) => mesh.translated(Vec3::from(o)),
        None => mesh,
    };
    if let Some(i) = mesh.vertices.iter().position(|v| !within(v)) {
        return Err(SceneError::at(
            file,
            field,
            format!(
                "vertex {i} (offset included) is beyond ±10^12, the largest coordinate piano plans in"
            ),
        ));
    }
    Ok(Arc::new(mesh))
}

/// Whether the robot lives in a spatial workspace (else planar), or why robot and space
/// do not fit.
fn is_spatial(robot: &RobotDoc, kind: SpaceKind, file: &str) -> Result<bool, SceneError> {
    Ok(match (robot, kind) {
        (RobotDoc::Mesh { .. }, SpaceKind::SE2 | SpaceKind::SE3) => true,
        (RobotDoc::Mesh { .. }, _) => {
            return Err(SceneError::at(
                file,
                "robot",
                "a mesh robot needs space SE2 (planar) or SE3",
            ));
        }
        (RobotDoc::Point, SpaceKind::R2) | (RobotDoc::Disc { .. }, SpaceKind::R2) => false,
        (RobotDoc::Polygon { .. }, SpaceKind::SE2) => false,
        (RobotDoc::Chain { .. }, SpaceKind::Rn | SpaceKind::Tn) => false,
        (RobotDoc::Point, SpaceKind::R3) | (RobotDoc::Sphere { .. }, SpaceKind::R3) => true,
        (robot, space) => {
            let what = match robot {
                RobotDoc::Point => "point (R2 or R3)",
                RobotDoc::Disc { .. } => "disc (R2)",
                RobotDoc::Polygon { .. } => "polygon (SE2)",
                RobotDoc::Chain { .. } => "chain (Rn or Tn)",
                RobotDoc::Sphere { .. } => "sphere (R3)",
                RobotDoc::Mesh { .. } => "mesh (SE2 or SE3)",
            };
            return Err(SceneError::at(
                file,
                "robot.type",
                format!("a {what} robot does not move in space {space:?}"),
            ));
        }
    })
}

/// The obstacles, checked and built into the workspace the robot lives in.
fn workspace_of(
    obstacles: &[ObstacleDoc],
    robot: &RobotDoc,
    spatial: bool,
    file: &str,
    base_dir: Option<&Path>,
) -> Result<Workspace, SceneError> {
    let polygon_vertices: usize = obstacles
        .iter()
        .map(|o| match o {
            ObstacleDoc::Polygon { vertices } => vertices.len(),
            _ => 0,
        })
        .chain(match robot {
            RobotDoc::Polygon { vertices } => Some(vertices.len()),
            _ => None,
        })
        .sum();
    if polygon_vertices > MAX_SCENE_POLYGON_VERTICES {
        return Err(SceneError::at(
            file,
            "obstacles",
            format!(
                "{polygon_vertices} polygon vertices in all; a scene has at most {MAX_SCENE_POLYGON_VERTICES}"
            ),
        ));
    }
    let mut shapes2 = Vec::new();
    let mut shapes3 = Vec::new();
    for (i, o) in obstacles.iter().enumerate() {
        let field = format!("obstacles[{i}]");
        let planar_only = |name: &str| {
            SceneError::at(
                file,
                &format!("{field}.type"),
                format!("a {name} is a planar obstacle, but this scene's workspace is 3D"),
            )
        };
        let spatial_only = |name: &str| {
            SceneError::at(
                file,
                &format!("{field}.type"),
                format!("a {name} is a 3D obstacle, but this scene's workspace is planar"),
            )
        };
        match o {
            ObstacleDoc::Box {
                center,
                size,
                angle,
            } => {
                if spatial {
                    return Err(planar_only("box (use cuboid in 3D)"));
                }
                finite(file, &format!("{field}.center"), center)?;
                positive(file, &format!("{field}.size[0]"), size[0])?;
                positive(file, &format!("{field}.size[1]"), size[1])?;
                let angle = angle.unwrap_or(0.0);
                finite(file, &format!("{field}.angle"), &[angle])?;
                shapes2.push(Shape2::Box {
                    center: Vec2::from(*center),
                    half_extents: Vec2::new(0.5 * size[0], 0.5 * size[1]),
                    angle,
                });
            }
            ObstacleDoc::Circle { center, radius } => {
                if spatial {
                    return Err(planar_only("circle (use sphere in 3D)"));
                }
                finite(file, &format!("{field}.center"), center)?;
                positive(file, &format!("{field}.radius"), *radius)?;
                shapes2.push(Shape2::Circle {
                    center: Vec2::from(*center),
                    radius: *radius,
                });
            }
            ObstacleDoc::Polygon { vertices } => {
                if spatial {
                    return Err(planar_only("polygon"));
                }
                shapes2.push(Shape2::Polygon(polygon_from(
                    file,
                    &format!("{field}.vertices"),
                    vertices,
                )?));
            }
            ObstacleDoc::Cuboid {
                center,
                size,
                rotation,
            } => {
                if !spatial {
                    return Err(spatial_only("cuboid (use box in 2D)"));
                }
                finite(file, &format!("{field}.center"), center)?;
                for (k, s) in size.iter().enumerate() {
                    positive(file, &format!("{field}.size[{k}]"), *s)?;
                }
                shapes3.push(Shape3::Cuboid {
                    center: Vec3::from(*center),
                    half_extents: Vec3::from(*size) * 0.5,
                    rotation: quat_from(file, &format!("{field}.rotation"), *rotation)?,
                });
            }
            ObstacleDoc::Sphere { center, radius } => {
                if !spatial {
                    return Err(spatial_only("sphere (use circle in 2D)"));
                }
                finite(file, &format!("{field}.center"), center)?;
                positive(file, &format!("{field}.radius"), *radius)?;
                shapes3.push(Shape3::Sphere {
                    center: Vec3::from(*center),
                    radius: *radius,
                });
            }
            ObstacleDoc::Capsule { a, b, radius } => {
                if !spatial {
                    return Err(spatial_only("capsule"));
                }
                finite(file, &format!("{field}.a"), a)?;
                finite(file, &format!("{field}.b"), b)?;
                positive(file, &format!("{field}.radius"), *radius)?;
                shapes3.push(Shape3::Capsule {
                    a: Vec3::from(*a),
                    b: Vec3::from(*b),
                    radius: *radius,
                });
            }
            ObstacleDoc::Cylinder {
                center,
                height,
                radius,
                rotation,
            } => {
                if !spatial {
                    return Err(spatial_only("cylinder"));
                }
                finite(file, &format!("{field}.center"), center)?;
                positive(file, &format!("{field}.height"), *height)?;
                positive(file, &format!("{field}.radius"), *radius)?;
                shapes3.push(Shape3::Cylinder {
                    center: Vec3::from(*center),
                    half_height: 0.5 * height,
                    radius: *radius,
                    rotation: quat_from(file, &format!("{field}.rotation"), *rotation)?,
                });
            }
            ObstacleDoc::Mesh { file: name, offset } => {
                if !spatial {
                    return Err(spatial_only("mesh"));
                }
                shapes3.push(Shape3::Mesh(load_mesh(
                    file,
                    base_dir,
                    &format!("{field}.file"),
                    name,
                    *offset,
                )?));
            }
        }
    }
    Ok(if spatial {
        Workspace::Spatial(Arc::new(
            World3::new(shapes3).map_err(|e| SceneError::at(file, "obstacles", e.to_string()))?,
        ))
    } else {
        Workspace::Planar(Arc::new(
            World2::new(shapes2).map_err(|e| SceneError::at(file, "obstacles", e.to_string()))?,
        ))
    })
}

/// The robot, checked and placed in its workspace.
fn robot_of(
    robot: &RobotDoc,
    workspace: &Workspace,
    file: &str,
    base_dir: Option<&Path>,
) -> Result<Robot, SceneError> {
    Ok(match (robot, workspace) {
        (RobotDoc::Point, Workspace::Planar(w)) => Robot::Point(PointRobot::new(w.clone())),
        (RobotDoc::Point, Workspace::Spatial(w)) => Robot::Sphere(SphereRobot::new(w.clone(), 0.0)),
        (RobotDoc::Disc { radius }, Workspace::Planar(w)) => {
            positive(file, "robot.radius", *radius)?;
            Robot::Disc(DiscRobot::new(w.clone(), *radius))
        }
        (RobotDoc::Polygon { vertices }, Workspace::Planar(w)) => {
            let p = polygon_from(file, "robot.vertices", vertices)?;
            Robot::Polygon(
                RigidPolygonRobot::new(w.clone(), p)
                    .map_err(|e| SceneError::at(file, "robot.vertices", e.to_string()))?,
            )
        }
        (
            RobotDoc::Chain {
                base,
                links,
                width,
                self_collision,
            },
            Workspace::Planar(w),
        ) => {
            if links.is_empty() || links.len() > MAX_JOINTS {
                return Err(SceneError::at(
                    file,
                    "robot.links",
                    format!("a chain needs 1 to {MAX_JOINTS} links, got {}", links.len()),
                ));
            }
            for (i, l) in links.iter().enumerate() {
                positive(file, &format!("robot.links[{i}]"), *l)?;
            }
            let base = base.unwrap_or([0.0, 0.0]);
            finite(file, "robot.base", &base)?;
            let width = width.unwrap_or(0.0);
            if !(width >= 0.0 && width.is_finite()) {
                return Err(SceneError::at(
                    file,
                    "robot.width",
                    format!("must be a non-negative number, got {}", Num(width)),
                ));
            }
            let arm = PlanarArm::new(Vec2::from(base), links.clone());
            Robot::Chain(
                ChainRobot::new(w.clone(), arm, 0.5 * width, self_collision.unwrap_or(false))
                    .map_err(|e| SceneError::at(file, "robot", e.to_string()))?,
            )
        }
        (RobotDoc::Sphere { radius }, Workspace::Spatial(w)) => {
            if !(*radius >= 0.0 && radius.is_finite()) {
                return Err(SceneError::at(
                    file,
                    "robot.radius",
                    format!("must be a non-negative number, got {}", Num(*radius)),
                ));
            }
            Robot::Sphere(SphereRobot::new(w.clone(), *radius))
        }
        (RobotDoc::Mesh { file: name, offset }, Workspace::Spatial(w)) => {
            let mesh = load_mesh(file, base_dir, "robot.file", name, *offset)?;
            Robot::Mesh(
                MeshRobot::new(w.clone(), mesh)
                    .map_err(|e| SceneError::at(file, "robot.file", e.to_string()))?,
            )
        }
        _ => unreachable!("robot and workspace were matched above"),
    })
}

/// The bounds of the space: positions (R2, SE2, R3, SE3), joint limits (Rn), none (Tn).
fn bounds_of(
    kind: SpaceKind,
    robot: &Robot,
    bounds: Option<&BoundsDoc>,
    file: &str,
) -> Result<(Vec<Real>, Vec<Real>), SceneError> {
    let position_dims = match kind {
        SpaceKind::R2 | SpaceKind::SE2 => Some(2),
        SpaceKind::R3 | SpaceKind::SE3 => Some(3),
        SpaceKind::Rn => match robot {
            Robot::Chain(c) => Some(c.joint_count()),
            _ => None,
        },
        SpaceKind::Tn => None,
    };
    Ok(match (position_dims, bounds) {
        (Some(n), Some(b)) => {
            if b.min.len() != n || b.max.len() != n {
                return Err(SceneError::at(
                    file,
                    "bounds",
                    format!(
                        "space {kind:?} needs {n} values in min and max, got {} and {}",
                        b.min.len(),
                        b.max.len()
                    ),
                ));
            }
            finite(file, "bounds.min", &b.min)?;
            finite(file, "bounds.max", &b.max)?;
            for (field, values) in [("bounds.min", &b.min), ("bounds.max", &b.max)] {
                if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| v.abs() > MAX_BOUND) {
                    return Err(SceneError::at(
                        file,
                        &format!("{field}[{i}]"),
                        format!(
                            "{} is beyond ±10^12, the largest bound piano plans in",
                            Num(*v)
                        ),
                    ));
                }
            }
            for i in 0..n {
                // An empty interval leaves nothing to plan in and no extent to scale
                // ranges and resolutions by.
                if b.min[i] >= b.max[i] {
                    return Err(SceneError::at(
                        file,
                        "bounds",
                        format!(
                            "min[{i}] = {} must be below max[{i}] = {} (every axis needs a positive width)",
                            Num(b.min[i]),
                            Num(b.max[i])
                        ),
                    ));
                }
            }
            (b.min.clone(), b.max.clone())
        }
        (Some(n), None) => {
            return Err(SceneError::at(
                file,
                "bounds",
                format!("space {kind:?} needs bounds with {n} values in min and max"),
            ));
        }
        (None, Some(_)) => {
            return Err(SceneError::at(
                file,
                "bounds",
                "a Tn space (revolute joints without limits) takes no bounds",
            ));
        }
        (None, None) => (vec![], vec![]),
    })
}

impl Scene {
    /// Reads a scene file and the meshes it names.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let file = path.display().to_string();
        let text = crate::read_input_text(path)
            .map_err(|e| SceneError::at(&file, "", format!("cannot read: {e}")))?;
        Self::parse(&text, &file, Some(path.parent().unwrap_or(Path::new("."))))
    }

    /// Parses scene JSON. `source` names it in messages; `base_dir` resolves mesh paths
    /// (meshes cannot be used when it is `None`).
    pub fn parse(text: &str, source: &str, base_dir: Option<&Path>) -> Result<Self, SceneError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let doc: SceneDoc =
            serde_path_to_error::deserialize(de).map_err(|e| json_error(source, e))?;
        Self::build(doc, source, base_dir)
    }

    fn build(doc: SceneDoc, file: &str, base_dir: Option<&Path>) -> Result<Self, SceneError> {
        let kind = doc.space;
        let spatial = is_spatial(&doc.robot, kind, file)?;
        let workspace = workspace_of(&doc.obstacles, &doc.robot, spatial, file, base_dir)?;
        let robot = robot_of(&doc.robot, &workspace, file, base_dir)?;
        let (bounds_min, bounds_max) = bounds_of(kind, &robot, doc.bounds.as_ref(), file)?;

        let coordinate_count = match kind {
            SpaceKind::R2 => 2,
            SpaceKind::SE2 => 3,
            SpaceKind::R3 => 3,
            SpaceKind::SE3 => 7,
            SpaceKind::Rn | SpaceKind::Tn => match &robot {
                Robot::Chain(c) => c.joint_count(),
                _ => unreachable!(),
            },
        };
        let layout = match kind {
            SpaceKind::R2 => "[x, y]",
            SpaceKind::SE2 => "[x, y, theta]",
            SpaceKind::R3 => "[x, y, z]",
            SpaceKind::SE3 => "[x, y, z, qx, qy, qz, qw]",
            SpaceKind::Rn | SpaceKind::Tn => "one value per joint",
        };
        for (field, v) in [("start", &doc.start), ("goal", &doc.goal)] {
            if v.len() != coordinate_count {
                return Err(SceneError::at(
                    file,
                    field,
                    format!(
                        "space {kind:?} takes {coordinate_count} coordinates {layout}, got {}",
                        v.len()
                    ),
                ));
            }
            finite(file, field, v)?;
            // Positions (and limited joints) must lie inside the bounds: a start outside
            // them is a mistake in the file, not a problem without a solution.
            for (i, &x) in v.iter().enumerate().take(bounds_min.len()) {
                if !(bounds_min[i] <= x && x <= bounds_max[i]) {
                    return Err(SceneError::at(
                        file,
                        &format!("{field}[{i}]"),
                        format!(
                            "{} is outside the bounds [{}, {}]",
                            Num(x),
                            Num(bounds_min[i]),
                            Num(bounds_max[i])
                        ),
                    ));
                }
            }
        }
        let resolution = doc
            .resolution
            .unwrap_or(SpaceInformation::<SE2Space>::DEFAULT_RESOLUTION);
        let min_resolution = SpaceInformation::<SE2Space>::MIN_RESOLUTION;
        if !(min_resolution..=1.0).contains(&resolution) {
            return Err(SceneError::at(
                file,
                "resolution",
                format!(
                    "must be a fraction of the space's extent in [{}, 1], got {}",
                    Num(min_resolution),
                    Num(resolution)
                ),
            ));
        }
        let goal_tolerance = doc.goal_tolerance.unwrap_or(0.0);
        if !(goal_tolerance >= 0.0 && goal_tolerance.is_finite()) {
            return Err(SceneError::at(
                file,
                "goal_tolerance",
                format!("must be a non-negative number, got {}", Num(goal_tolerance)),
            ));
        }
        let default_weight = if matches!(kind, SpaceKind::SE3) {
            1.0
        } else {
            0.5
        };
        let rotation_weight = doc.rotation_weight.unwrap_or(default_weight);
        if !(rotation_weight > 0.0 && rotation_weight <= 1e6) {
            return Err(SceneError::at(
                file,
                "rotation_weight",
                format!(
                    "must be a number > 0 and <= 1e6, got {}",
                    Num(rotation_weight)
                ),
            ));
        }
        let name = doc.name.unwrap_or_else(|| {
            Path::new(file)
                .file_name()
                .map(|n| n.to_string_lossy().replace(".scene.json", ""))
                .unwrap_or_default()
        });
        let scene = Scene {
            name,
            description: doc.description.unwrap_or_default(),
            source: file.to_string(),
            kind,
            bounds_min,
            bounds_max,
            robot,
            workspace,
            start: doc.start,
            goal: doc.goal,
            resolution,
            goal_tolerance,
            rotation_weight,
            system: doc.system,
        };
        // Building the space catches the remaining inconsistencies (quaternions, …).
        scene.check_states()?;
        Ok(scene)
    }

    /// The configuration space.
    pub fn kind(&self) -> SpaceKind {
        self.kind
    }

    /// Its name (the file name without `.scene.json` when the file gives none).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its description (empty when the file gives none).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Where it was read from: the file, or the name given to [`Scene::parse`].
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Lower bounds: positions for R2/SE2/R3/SE3 (2 or 3 values), joints for Rn (one per
    /// joint), empty for Tn.
    pub fn bounds_min(&self) -> &[Real] {
        &self.bounds_min
    }

    /// Upper bounds, as [`Scene::bounds_min`]; every axis is wider than zero.
    pub fn bounds_max(&self) -> &[Real] {
        &self.bounds_max
    }

    /// The robot (its kind fits [`Scene::kind`]).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The obstacles (planar for R2, SE2, Rn and Tn scenes, except planar mesh robots in
    /// SE2, which live in a spatial world; spatial for R3 and SE3).
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }

    /// The start configuration's coordinates (the space's layout: `[x, y, theta]` for
    /// SE2, `[x, y, z, qx, qy, qz, qw]` for SE3, one value per joint for chains).
    pub fn start(&self) -> &[Real] {
        &self.start
    }

    /// The goal configuration's coordinates, as [`Scene::start`].
    pub fn goal(&self) -> &[Real] {
        &self.goal
    }

    /// Motion resolution, as a fraction of the space's maximum extent.
    pub fn resolution(&self) -> Real {
        self.resolution
    }

    /// Goal tolerance in the space's metric (0: the exact goal).
    pub fn goal_tolerance(&self) -> Real {
        self.goal_tolerance
    }

    /// Weight of the rotation in the SE(2)/SE(3) metric.
    pub fn rotation_weight(&self) -> Real {
        self.rotation_weight
    }

    /// The dynamics of a kinodynamic problem (the file's `"system"`, read by
    /// piano-kinodynamic); `None` for geometric problems.
    pub fn system(&self) -> Option<&serde_json::Value> {
        self.system.as_ref()
    }

    /// The scene with another goal tolerance (`piano plan --goal-tolerance`).
    ///
    /// # Errors
    /// A tolerance that is negative or not finite, named as the file's `goal_tolerance`
    /// field would be.
    pub fn with_goal_tolerance(mut self, tolerance: Real) -> Result<Self, SceneError> {
        if !(tolerance >= 0.0 && tolerance.is_finite()) {
            return Err(self.err(
                "goal_tolerance",
                format!("must be a non-negative number, got {}", Num(tolerance)),
            ));
        }
        self.goal_tolerance = tolerance;
        Ok(self)
    }

    /// The number of joints for chain scenes (Rn, Tn), else `None`.
    pub fn joint_count(&self) -> Option<usize> {
        match &self.robot {
            Robot::Chain(c) => Some(c.joint_count()),
            _ => None,
        }
    }

    fn err(&self, field: &str, message: impl Into<String>) -> SceneError {
        SceneError::at(&self.source, field, message)
    }

    fn check_states(&self) -> Result<(), SceneError> {
        macro_rules! check {
            ($problem:expr) => {{ $problem.map(|_| ()) }};
        }
        match self.kind {
            SpaceKind::R2 => check!(self.r2_problem()),
            SpaceKind::SE2 => check!(self.se2_problem()),
            SpaceKind::R3 => check!(self.r3_problem()),
            SpaceKind::SE3 => check!(self.se3_problem()),
            SpaceKind::Rn | SpaceKind::Tn => Ok(()),
        }
    }

    fn build_problem<S: StateSpace>(
        &self,
        space: S,
        checker: Arc<dyn StateValidityChecker<S::State>>,
    ) -> Result<PlanningProblem<S>, SceneError> {
        let start = space
            .state_from_coordinates(&self.start)
            .map_err(|e| self.err("start", e.to_string()))?;
        let goal = space
            .state_from_coordinates(&self.goal)
            .map_err(|e| self.err("goal", e.to_string()))?;
        let mut si = SpaceInformation::with_resolution(space, checker, self.resolution);
        if self.kind == SpaceKind::R2 {
            // Points and discs translating in the plane: their motions are checked exactly.
            si = si.with_exact_segments();
        }
        let si = Arc::new(si);
        Ok(PlanningProblem {
            si,
            start,
            goal: Goal::State {
                state: goal,
                tolerance: self.goal_tolerance,
            },
        })
    }

    fn wrong_kind(&self, wanted: &str) -> SceneError {
        self.err(
            "space",
            format!("the scene's space is {:?}, not {wanted}", self.kind),
        )
    }

    /// The planning problem of an R2 scene (point or disc robot).
    pub fn r2_problem(&self) -> Result<PlanningProblem<RealVectorSpace<2>>, SceneError> {
        let space = RealVectorSpace::new(
            [self.bounds_min[0], self.bounds_min[1]],
            [self.bounds_max[0], self.bounds_max[1]],
        )
        .map_err(|e| self.err("bounds", e.to_string()))?;
        let checker: Arc<dyn StateValidityChecker<[Real; 2]>> = match &self.robot {
            Robot::Point(r) => Arc::new(r.clone()),
            Robot::Disc(r) => Arc::new(r.clone()),
            _ => return Err(self.wrong_kind("R2")),
        };
        self.build_problem(space, checker)
    }

    /// The planning problem of an SE2 scene (polygon robot, or planar mesh robot).
    pub fn se2_problem(&self) -> Result<PlanningProblem<SE2Space>, SceneError> {
        if self.kind != SpaceKind::SE2 {
            return Err(self.wrong_kind("SE2"));
        }
        let space = SE2Space::try_new(
            [self.bounds_min[0], self.bounds_min[1]],
            [self.bounds_max[0], self.bounds_max[1]],
            self.rotation_weight,
        )
        .map_err(|e| self.err("bounds", e.to_string()))?;
        let checker: Arc<dyn StateValidityChecker<piano_cspace::Se2>> = match &self.robot {
            Robot::Polygon(r) => Arc::new(r.clone()),
            Robot::Mesh(r) => Arc::new(r.clone()),
            _ => return Err(self.wrong_kind("SE2")),
        };
        self.build_problem(space, checker)
    }

    /// The planning problem of an R3 scene (point or sphere robot).
    pub fn r3_problem(&self) -> Result<PlanningProblem<RealVectorSpace<3>>, SceneError> {
        let b = |v: &Vec<Real>| [v[0], v[1], v[2]];
        let space = RealVectorSpace::new(b(&self.bounds_min), b(&self.bounds_max))
            .map_err(|e| self.err("bounds", e.to_string()))?;
        let checker: Arc<dyn StateValidityChecker<[Real; 3]>> = match &self.robot {
            Robot::Sphere(r) => Arc::new(r.clone()),
            _ => return Err(self.wrong_kind("R3")),
        };
        self.build_problem(space, checker)
    }

    /// The planning problem of an SE3 scene (mesh robot).
    pub fn se3_problem(&self) -> Result<PlanningProblem<SE3Space>, SceneError> {
        if self.kind != SpaceKind::SE3 {
            return Err(self.wrong_kind("SE3"));
        }
        let b = |v: &Vec<Real>| [v[0], v[1], v[2]];
        let space = SE3Space::try_new(
            b(&self.bounds_min),
            b(&self.bounds_max),
            self.rotation_weight,
        )
        .map_err(|e| self.err("bounds", e.to_string()))?;
        let checker: Arc<dyn StateValidityChecker<piano_cspace::Se3>> = match &self.robot {
            Robot::Mesh(r) => Arc::new(r.clone()),
            _ => return Err(self.wrong_kind("SE3")),
        };
        self.build_problem(space, checker)
    }

    /// The planning problem of an Rn chain scene with `N` joints.
    pub fn rn_problem<const N: usize>(
        &self,
    ) -> Result<PlanningProblem<RealVectorSpace<N>>, SceneError> {
        let Robot::Chain(chain) = &self.robot else {
            return Err(self.wrong_kind("Rn"));
        };
        if self.kind != SpaceKind::Rn || chain.joint_count() != N {
            return Err(self.wrong_kind(&format!("R^{N}")));
        }
        let space = RealVectorSpace::new(
            std::array::from_fn(|i| self.bounds_min[i]),
            std::array::from_fn(|i| self.bounds_max[i]),
        )
        .map_err(|e| self.err("bounds", e.to_string()))?;
        self.build_problem(space, Arc::new(chain.clone()))
    }

    /// The planning problem of a Tn chain scene with `N` joints.
    pub fn tn_problem<const N: usize>(&self) -> Result<PlanningProblem<TorusSpace<N>>, SceneError> {
        let Robot::Chain(chain) = &self.robot else {
            return Err(self.wrong_kind("Tn"));
        };
        if self.kind != SpaceKind::Tn || chain.joint_count() != N {
            return Err(self.wrong_kind(&format!("T^{N}")));
        }
        self.build_problem(TorusSpace::<N>, Arc::new(chain.clone()))
    }
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("name", &self.name)
            .field("source", &self.source)
            .field("kind", &self.kind)
            .field("start", &self.start)
            .field("goal", &self.goal)
            .finish_non_exhaustive()
    }
}

/// The most joints a chain scene may have (the CLI instantiates the planners for each
/// joint count up to this).
pub const MAX_JOINTS: usize = 8;

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scene, SceneError> {
        Scene::parse(text, "t.scene.json", None)
    }

    const GOOD: &str = r#"{"space": "R2", "bounds": {"min": [0, 0], "max": [10, 10]},
        "robot": {"type": "point"}, "obstacles": [], "start": [1, 1], "goal": [9, 9]}"#;

    #[test]
    fn good_scene_parses() {
        let s = parse(GOOD).unwrap();
        assert_eq!(s.name, "t");
        assert_eq!(s.kind, SpaceKind::R2);
    }

    #[test]
    fn type_errors_name_the_field_and_line() {
        let text = "{\"space\": \"R2\", \"bounds\": {\"min\": [0, 0], \"max\": [10, 10]},\n \"robot\": {\"type\": \"disc\", \"radius\": \"big\"},\n \"start\": [1, 1], \"goal\": [9, 9]}";
        let e = parse(text).unwrap_err();
        let msg = e.to_string();
        // Tagged objects (robots, obstacles) are reported at the object, with its line.
        assert!(msg.starts_with("t.scene.json: robot (line 2"), "{msg}");
        assert!(msg.contains("invalid type"), "{msg}");
    }

    #[test]
    fn semantic_errors_name_the_field() {
        let bad_polygon = GOOD.replace(
            r#""obstacles": []"#,
            r#""obstacles": [{"type": "circle", "center": [1, 1], "radius": 1}, {"type": "polygon", "vertices": [[0,0],[2,2],[2,0],[0,1]]}]"#,
        );
        let e = parse(&bad_polygon).unwrap_err();
        assert!(
            e.to_string()
                .contains("obstacles[1].vertices: not a simple polygon"),
            "{e}"
        );
        let wrong_start = GOOD.replace("\"start\": [1, 1]", "\"start\": [1, 1, 0]");
        let e = parse(&wrong_start).unwrap_err();
        assert!(
            e.to_string()
                .contains("start: space R2 takes 2 coordinates [x, y], got 3"),
            "{e}"
        );
        let neg = GOOD.replace(r#"{"type": "point"}"#, r#"{"type": "disc", "radius": -1}"#);
        assert!(
            parse(&neg)
                .unwrap_err()
                .to_string()
                .contains("robot.radius: must be a positive number")
        );
        let planar_in_3d = GOOD.replace("\"R2\"", "\"R3\"");
        assert!(
            parse(&planar_in_3d)
                .unwrap_err()
                .to_string()
                .contains("bounds: space R3 needs 3 values")
        );
        let unknown = GOOD.replace("\"goal\"", "\"gaol\"");
        assert!(
            parse(&unknown)
                .unwrap_err()
                .to_string()
                .contains("unknown field `gaol`")
        );
        let syntax = "{\"space\": \"R2\",\n\"bounds\": }";
        assert!(
            parse(syntax)
                .unwrap_err()
                .to_string()
                .contains("line 2 column")
        );
    }
}

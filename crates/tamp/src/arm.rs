//! The Panda blocks world (TMKit's blocks demos): cubes on a table grid and on each
//! other, a 7-joint arm picking them with top grasps, inverse kinematics for the grasp
//! and placement poses, and transit and transfer motions with the held block attached
//! to the hand.
//!
//! The scene file (`*.arm-tamp.json`; lengths in metres, the robot's base at the origin,
//! z up):
//!
//! ```json
//! {
//!   "robot": {"urdf": "../../arm/panda/panda_spherized.urdf",
//!             "srdf": "../../arm/panda/panda.srdf", "link": "panda_grasptarget",
//!             "home": [0, -0.785, 0, -2.356, 0, 1.571, 0.785]},
//!   "table": {"center": [0.5, 0, -0.02], "size": [0.8, 1.2, 0.04]},
//!   "block_size": 0.05,
//!   "cells": {"c0": [0.45, -0.25], "c1": [0.45, 0.0], "c2": [0.45, 0.25]},
//!   "blocks": ["a", "b", "c"],
//!   "binding": {"on_table": "ontable", "on": "on", "holding": "holding",
//!               "pick": [{"action": "pick-up", "block": 1}, {"action": "unstack", "block": 1}],
//!               "place": [{"action": "put-down", "block": 1}, {"action": "stack", "block": 1}]},
//!   "motion": {"iterations": 4000, "seed": 1, "lift": 0.08}
//! }
//! ```
//!
//! * `robot` — the URDF (kinematics and spheres), optional SRDF, paths relative to the
//!   scene file; the link that grasps (its origin goes to a block's centre), the
//!   configuration before the first action and, optionally, `touch_links`: the links
//!   allowed to touch the held block (default: the end effector);
//! * `table` — a fixed box (centre and full size); blocks rest on its top face;
//! * `block_size` — the cubes' edge;
//! * `cells` — every PDDL location symbol of the table, as the (x, y) of a block's
//!   centre resting there (TMKit's discretised table);
//! * `blocks` — the PDDL objects that are blocks (a problem may use some of them);
//! * `binding` — the predicates `(ON_TABLE BLOCK CELL)`, `(ON BLOCK BLOCK)` and
//!   `(HOLDING BLOCK)`, and the action schemas that pick and place (which parameter,
//!   from 1, is the block). A block's pose follows from the facts: on a cell it rests on
//!   the table, on a block it rests on that block's top;
//! * `motion` — RRT-Connect's iteration budget per motion, the seed, and how far above
//!   a grasp or placement the hand approaches and retreats vertically.
//!
//! ## Grasps
//!
//! Top grasps only: the grasping link's z axis points down, its origin at the block's
//! centre, turned about the vertical by 0 or a quarter turn (a cube looks the same after
//! a quarter turn, so a placed block stays axis-aligned). The held block is a box fixed
//! in the grasping link's frame; it is checked against the table and the resting blocks
//! (exactly, boxes against boxes) and against the arm's own spheres, except those of
//! the touch links (the hand and fingers holding it; `robot.touch_links`, by default
//! the links rigid with the grasping link, from the last moving joint down), so a
//! transfer cannot swing the block into the forearm.
//!
//! ## One action's motion
//!
//! Every pick starts where the last action ended: it retreats straight up to the
//! approach configuration, travels (RRT-Connect, empty hand) to the approach
//! configuration above the block, and descends to the grasp. Every place lifts the
//! block straight up, travels holding it, and descends to the placement. The
//! approach configurations come from inverse kinematics seeded with the grasp's, so the
//! vertical moves are short joint-space lines; each is checked like any motion.

use crate::TampError;
use crate::solve::{Refiner, Symbols};
use crate::world::MotionFailure;
use glam::{DMat3, DVec3};
use piano_arm::{ArmChecker, ArmModel, Environment, Ik, IkParams, IkTarget, Obstacle};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::{SpaceInformation, StateValidityChecker};
use piano_cspace::{StateSpace, seeded_rng};
use piano_sampling::{Planner, RrtConnect, Termination};
use piano_task::pddl::{self, Domain};
use piano_task::{Task, ground, task::true_facts};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// The arm's number of joints (the Panda's).
pub const DOF: usize = 7;

/// A joint configuration.
pub type Q = [f64; DOF];

/// Motion checks per radian of joint-space distance (VAMP's Panda resolution).
pub const RESOLUTION: f64 = piano_arm::PANDA_RESOLUTION;

/// How deep two boxes may interpenetrate and still count as touching (a block resting
/// on another, up to rounding and the solver's tolerance).
pub const CONTACT_TOLERANCE: f64 = 2e-4;

/// The robot part of the scene.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// URDF with the collision spheres, relative to the scene file.
    pub urdf: String,
    /// SRDF (disabled self-collision pairs), relative to the scene file.
    #[serde(default)]
    pub srdf: Option<String>,
    /// The grasping link.
    pub link: String,
    /// The configuration before the first action.
    pub home: Vec<f64>,
    /// The links allowed to touch the held block (the hand and fingers that hold it);
    /// every other link's spheres are checked against it. Default: the end effector
    /// ([`end_effector`]), the links rigid with the grasping link.
    #[serde(default)]
    pub touch_links: Option<Vec<String>>,
}

/// A fixed box.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Centre.
    pub center: [f64; 3],
    /// Full sizes along x, y, z.
    pub size: [f64; 3],
}

/// An action schema that picks or places, and which parameter is the block.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmAction {
    /// The PDDL action's name.
    pub action: String,
    /// Which parameter (from 1) is the block.
    pub block: usize,
}

/// The PDDL names the scene binds.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmBinding {
    /// `(ON_TABLE BLOCK CELL)`.
    pub on_table: String,
    /// `(ON BLOCK BLOCK)`.
    pub on: String,
    /// `(HOLDING BLOCK)`.
    pub holding: String,
    /// The schemas that pick a block up.
    pub pick: Vec<ArmAction>,
    /// The schemas that put a block down.
    pub place: Vec<ArmAction>,
}

/// The motion settings.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmMotion {
    /// RRT-Connect's iterations per motion.
    #[serde(default = "default_iterations")]
    pub iterations: u64,
    /// The seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Height of the approach and retreat above a grasp or placement.
    #[serde(default = "default_lift")]
    pub lift: f64,
}

fn default_iterations() -> u64 {
    4000
}
fn default_seed() -> u64 {
    1
}
fn default_lift() -> f64 {
    0.08
}

/// The scene and binding file of the Panda blocks world (see the [module](self) page).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmScene {
    /// The robot.
    pub robot: RobotSpec,
    /// The table.
    pub table: BoxSpec,
    /// The cubes' edge.
    pub block_size: f64,
    /// Cell symbol → (x, y) of a block resting there.
    pub cells: BTreeMap<String, [f64; 2]>,
    /// The blocks' PDDL names.
    pub blocks: Vec<String>,
    /// The PDDL names bound.
    pub binding: ArmBinding,
    /// Motion settings.
    pub motion: ArmMotion,
    #[serde(skip)]
    file: String,
    #[serde(skip)]
    text: String,
}

impl ArmScene {
    /// Reads the scene from JSON text; `file` names it in errors.
    ///
    /// # Errors
    /// [`TampError::Scene`] with the file, line and field.
    pub fn parse(text: &str, file: &str) -> Result<ArmScene, TampError> {
        let mut s: ArmScene = crate::scene::parse_json(text, file)?;
        s.file = file.to_string();
        s.text = text.to_string();
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(s.block_size) {
            return Err(s.error("block_size", "block_size", "must be positive".into()));
        }
        if !s.table.size.iter().all(|v| positive(*v))
            || !s.table.center.iter().all(|v| v.is_finite())
        {
            return Err(s.error(
                "table",
                "table",
                "the centre must be finite and the sizes positive".into(),
            ));
        }
        if !(positive(s.motion.lift) && s.motion.iterations > 0) {
            return Err(s.error(
                "motion",
                "motion",
                "lift must be positive and iterations at least 1".into(),
            ));
        }
        let (t, half) = (s.table.center, s.table.size.map(|v| v / 2.0));
        for (name, c) in &s.cells {
            if !c.iter().all(|v| v.is_finite()) {
                return Err(s.error(name, &format!("cells.{name}"), "must be finite".into()));
            }
            if (0..2).any(|i| (c[i] - t[i]).abs() > half[i]) {
                return Err(s.error(
                    name,
                    &format!("cells.{name}"),
                    format!(
                        "({}, {}) lies off the table (x {} to {}, y {} to {})",
                        c[0],
                        c[1],
                        t[0] - half[0],
                        t[0] + half[0],
                        t[1] - half[1],
                        t[1] + half[1]
                    ),
                ));
            }
        }
        let mut seen = std::collections::BTreeSet::new();
        for b in &s.blocks {
            if !seen.insert(b.to_lowercase()) {
                return Err(s.error("blocks", "blocks", format!("the block {b} is named twice")));
            }
        }
        for (key, list) in [("pick", &s.binding.pick), ("place", &s.binding.place)] {
            if list.iter().any(|a| a.block == 0) {
                return Err(s.error(
                    key,
                    &format!("binding.{key}"),
                    "parameters count from 1".into(),
                ));
            }
        }
        Ok(s)
    }

    /// The scene file's name.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// An error at the first line where `key` appears as a JSON key (else line 1).
    fn error(&self, key: &str, field: &str, message: String) -> TampError {
        crate::scene::error_at(&self.text, &self.file, key, field, message)
    }

    /// The height of the table's top face.
    pub fn table_top(&self) -> f64 {
        self.table.center[2] + self.table.size[2] / 2.0
    }

    /// Reads the robot the scene names (URDF and SRDF, relative to `base`, the scene
    /// file's folder).
    ///
    /// # Errors
    /// [`TampError::Scene`] naming `robot.urdf` or `robot.srdf` when a file cannot be
    /// read or parsed.
    pub fn load_model(&self, base: &Path) -> Result<ArmModel, TampError> {
        let urdf = base.join(&self.robot.urdf);
        let srdf = self.robot.srdf.as_ref().map(|f| base.join(f));
        let srdf_text = match &srdf {
            Some(f) => Some(std::fs::read_to_string(f).map_err(|e| {
                self.error(
                    "srdf",
                    "robot.srdf",
                    format!("{}: cannot read: {e}", f.display()),
                )
            })?),
            None => None,
        };
        let urdf_text = std::fs::read_to_string(&urdf).map_err(|e| {
            self.error(
                "urdf",
                "robot.urdf",
                format!("{}: cannot read: {e}", urdf.display()),
            )
        })?;
        let (urdf_name, srdf_name) = (
            urdf.display().to_string(),
            srdf.as_ref().map(|f| f.display().to_string()),
        );
        ArmModel::from_texts(
            (&urdf_text, &urdf_name),
            (&urdf_text, &urdf_name),
            srdf_text.as_deref().zip(srdf_name.as_deref()),
        )
        .map_err(|e| {
            let in_srdf = srdf_name
                .as_deref()
                .is_some_and(|n| e.to_string().contains(n));
            let (key, field) = match in_srdf {
                true => ("srdf", "robot.srdf"),
                false => ("urdf", "robot.urdf"),
            };
            self.error(key, field, e.to_string())
        })
    }

    /// Binds the scene's robot fields to `model`: the grasping link, the home
    /// configuration and the touch links.
    ///
    /// # Errors
    /// [`TampError::Scene`] naming the field: a robot without [`DOF`] joints, a grasping
    /// link or touch link the robot does not have, a home configuration of the wrong
    /// length or outside the joint limits.
    pub fn arm(&self, model: ArmModel) -> Result<SceneArm, TampError> {
        if model.dof() != DOF {
            return Err(self.error(
                "robot",
                "robot.urdf",
                format!(
                    "the robot has {} joints; the arm world plans for {DOF}",
                    model.dof()
                ),
            ));
        }
        let links = model.links();
        let touch: Vec<usize> = match &self.robot.touch_links {
            Some(names) => names
                .iter()
                .map(|n| {
                    links.iter().position(|l| l.name == *n).ok_or_else(|| {
                        self.error(
                            "touch_links",
                            "robot.touch_links",
                            format!("the robot {} has no link {n:?}", model.name()),
                        )
                    })
                })
                .collect::<Result<_, _>>()?,
            None => match links.iter().position(|l| l.name == self.robot.link) {
                Some(grasp) => end_effector(links, grasp),
                None => Vec::new(), // Ik::new below names the missing link
            },
        };
        let held_spheres: Arc<[usize]> = model
            .sphere_links()
            .iter()
            .filter(|sl| !touch.contains(&sl.link))
            .flat_map(|sl| sl.spheres.clone())
            .collect();
        let ik = Ik::new(model, &self.robot.link)
            .map_err(|e| self.error("link", "robot.link", e.to_string()))?;
        if self.robot.home.len() != DOF || !ik.model().within_limits(&self.robot.home) {
            return Err(self.error(
                "home",
                "robot.home",
                format!("expected {DOF} joint values within the limits"),
            ));
        }
        let home: Q = std::array::from_fn(|i| self.robot.home[i]);
        Ok(SceneArm {
            ik,
            home,
            held_spheres,
        })
    }
}

/// The robot of a scene bound to its model (see [`ArmScene::arm`]).
pub struct SceneArm {
    /// Inverse kinematics of the grasping link (and through it the model).
    pub ik: Ik,
    /// The configuration before the first action.
    pub home: Q,
    /// The spheres (indices into the model's) checked against the held block.
    pub held_spheres: Arc<[usize]>,
}

/// The end effector of the link `grasp`: the highest link reached from it through
/// joints that do not move, and every link below that one (for the Panda: link 7, the
/// flange link 8, the hand, both fingers and the grasp target). They are rigid with the
/// held block, so their distance to it never changes: checking them could only refuse
/// every configuration of a grasp at once.
pub fn end_effector(links: &[piano_arm::model::Link], grasp: usize) -> Vec<usize> {
    let mut top = grasp;
    while let (Some(parent), piano_arm::model::Motion::Fixed) =
        (links[top].parent, links[top].motion)
    {
        top = parent;
    }
    // Links come in tree order: a parent before its children.
    let mut inside = vec![false; links.len()];
    inside[top] = true;
    for (i, l) in links.iter().enumerate().skip(top + 1) {
        if l.parent.is_some_and(|p| inside[p]) {
            inside[i] = true;
        }
    }
    (0..links.len()).filter(|&i| inside[i]).collect()
}

/// An oriented box: centre, axes (columns), half sizes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obb {
    /// Centre.
    pub center: DVec3,
    /// Its axes in the world, as columns.
    pub rotation: DMat3,
    /// Half sizes along the axes.
    pub half: DVec3,
}

impl Obb {
    /// Whether the interiors overlap deeper than `tolerance` along every separating axis
    /// candidate (the 15 axes of the separating-axis theorem for two boxes).
    pub fn overlaps(&self, o: &Obb, tolerance: f64) -> bool {
        let a = [
            self.rotation.x_axis,
            self.rotation.y_axis,
            self.rotation.z_axis,
        ];
        let b = [o.rotation.x_axis, o.rotation.y_axis, o.rotation.z_axis];
        let d = o.center - self.center;
        let separated = |axis: DVec3| {
            let n = axis.length();
            if n < 1e-9 {
                return false;
            }
            let axis = axis / n;
            let ra: f64 = (0..3).map(|i| self.half[i] * a[i].dot(axis).abs()).sum();
            let rb: f64 = (0..3).map(|i| o.half[i] * b[i].dot(axis).abs()).sum();
            d.dot(axis).abs() >= ra + rb - tolerance
        };
        for i in 0..3 {
            if separated(a[i]) || separated(b[i]) {
                return false;
            }
        }
        for ai in a {
            for bi in b {
                if separated(ai.cross(bi)) {
                    return false;
                }
            }
        }
        true
    }

    /// The box as an arm-checker obstacle.
    pub fn obstacle(&self) -> Obstacle {
        Obstacle::Cuboid {
            center: self.center,
            rotation: self.rotation,
            half_extents: self.half,
        }
    }
}

/// Where the blocks are: each block's centre (`None` while held) and the held block.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmWorld {
    /// Resting blocks' centres, by block index.
    pub resting: Vec<Option<DVec3>>,
    /// The block in the hand.
    pub held: Option<usize>,
}

/// The configuration between actions: the arm's joints and the configuration above it
/// from which it arrived (where the next action retreats to first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmConf {
    /// The joints.
    pub q: Q,
    /// The approach configuration above (equal to `q` at home).
    pub above: Q,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum ArmOp {
    Symbolic,
    Pick(usize),
    Place(usize),
}

/// A Panda blocks problem: the PDDL, the ground task, the scene, the arm and the binding
/// resolved.
pub struct ArmProblem {
    /// The PDDL domain.
    pub domain: Domain,
    /// The PDDL problem.
    pub problem: pddl::Problem,
    /// The ground task.
    pub task: Task,
    /// The scene.
    pub scene: ArmScene,
    /// The arm's inverse kinematics (and through it the model).
    pub ik: Ik,
    /// The home configuration.
    pub home: Q,
    /// The spheres (indices into the model's) checked against the held block: those of
    /// every link but the touch links.
    pub held_spheres: Arc<[usize]>,
    /// Block names, in the scene's order.
    pub blocks: Vec<String>,
    /// Per fact: `(block, cell xy)` of an on-table fact.
    on_table: Vec<Option<(usize, [f64; 2])>>,
    /// Per fact: `(block, block below)` of an on fact.
    on: Vec<Option<(usize, usize)>>,
    /// Per fact: the block of a holding fact.
    holding: Vec<Option<usize>>,
    kind: Vec<ArmOp>,
}

/// A gripper pointing down, turned by `yaw` about the vertical.
pub fn top_grasp(yaw: f64) -> DMat3 {
    DMat3::from_rotation_z(yaw) * DMat3::from_cols(DVec3::X, -DVec3::Y, -DVec3::Z)
}

/// The grasp turns tried, in order.
pub const GRASP_YAWS: [f64; 2] = [0.0, std::f64::consts::FRAC_PI_2];

impl ArmProblem {
    /// Reads the domain, problem and scene files and the robot files the scene names
    /// (relative to the scene file).
    ///
    /// # Errors
    /// As [`ArmProblem::parse`]; [`TampError::Options`] when a file cannot be read.
    pub fn load(domain: &Path, problem: &Path, scene: &Path) -> Result<ArmProblem, TampError> {
        let read = |p: &Path| {
            std::fs::read_to_string(p)
                .map_err(|e| TampError::Options(format!("{}: cannot read: {e}", p.display())))
        };
        let scene_text = read(scene)?;
        let s = ArmScene::parse(&scene_text, &scene.display().to_string())?;
        let model = s.load_model(scene.parent().unwrap_or(Path::new(".")))?;
        Self::parse(
            (&read(domain)?, &domain.display().to_string()),
            (&read(problem)?, &problem.display().to_string()),
            s,
            model,
        )
    }

    /// Grounds the task and binds it to the scene and the arm.
    ///
    /// # Errors
    /// PDDL errors with file, line and column; scene errors naming the file, line and
    /// field when the scene and the PDDL or the robot disagree.
    pub fn parse(
        (domain_text, domain_file): (&str, &str),
        (problem_text, problem_file): (&str, &str),
        scene: ArmScene,
        model: ArmModel,
    ) -> Result<ArmProblem, TampError> {
        let domain = pddl::parse_domain(domain_text, domain_file)?;
        let problem = pddl::parse_problem(problem_text, problem_file, &domain)?;
        let task = ground(&domain, &problem)?;
        let SceneArm {
            ik,
            home,
            held_spheres,
        } = scene.arm(model)?;
        // The scene may describe more blocks than a problem uses (one table for several
        // problems): the blocks are those that are objects of the problem.
        let blocks: Vec<String> = scene
            .blocks
            .iter()
            .map(|b| b.to_lowercase())
            .filter(|b| problem.objects.iter().any(|o| o.name == *b))
            .collect();
        let cells: BTreeMap<String, [f64; 2]> = scene
            .cells
            .iter()
            .map(|(k, v)| (k.to_lowercase(), *v))
            .collect();
        let b = &scene.binding;
        let block_of = |name: &str, what: &str| {
            blocks.iter().position(|n| n == name).ok_or_else(|| {
                scene.error(
                    "blocks",
                    "blocks",
                    format!("{what} names {name}, which is not among the scene's blocks"),
                )
            })
        };
        let (mut on_table, mut on, mut holding) = (
            vec![None; task.facts.len()],
            vec![None; task.facts.len()],
            vec![None; task.facts.len()],
        );
        for (f, (pred, args)) in task.fact_atoms.iter().enumerate() {
            let what = &task.facts[f];
            if *pred == b.on_table.to_lowercase() && args.len() == 2 {
                let cell = cells.get(&args[1]).copied().ok_or_else(|| {
                    scene.error(
                        "cells",
                        "cells",
                        format!(
                            "{what} names the cell {}, which the scene does not place",
                            args[1]
                        ),
                    )
                })?;
                on_table[f] = Some((block_of(&args[0], what)?, cell));
            } else if *pred == b.on.to_lowercase() && args.len() == 2 {
                on[f] = Some((block_of(&args[0], what)?, block_of(&args[1], what)?));
            } else if *pred == b.holding.to_lowercase() && args.len() == 1 {
                holding[f] = Some(block_of(&args[0], what)?);
            }
        }
        for (key, list) in [("pick", &b.pick), ("place", &b.place)] {
            for a in list {
                match domain
                    .actions
                    .iter()
                    .find(|s| s.name == a.action.to_lowercase())
                {
                    Some(s) if a.block <= s.params.len() => {}
                    Some(s) => {
                        return Err(scene.error(
                            key,
                            &format!("binding.{key}"),
                            format!("{} has {} parameters", s.name, s.params.len()),
                        ));
                    }
                    None => {
                        return Err(scene.error(
                            key,
                            &format!("binding.{key}"),
                            format!("the domain {} has no action {:?}", domain.file, a.action),
                        ));
                    }
                }
            }
        }
        let mut kind = Vec::with_capacity(task.operators.len());
        for op in &task.operators {
            let inner = op.name.trim().trim_start_matches('(').trim_end_matches(')');
            let mut words = inner.split_whitespace();
            let name = words.next().unwrap_or_default();
            let args: Vec<&str> = words.collect();
            let find = |list: &[ArmAction]| {
                list.iter()
                    .find(|a| a.action.to_lowercase() == name)
                    .map(|a| block_of(args[a.block - 1], &op.name))
            };
            let k = if let Some(block) = find(&b.pick) {
                ArmOp::Pick(block?)
            } else if let Some(block) = find(&b.place) {
                ArmOp::Place(block?)
            } else {
                ArmOp::Symbolic
            };
            kind.push(k);
        }
        let p = ArmProblem {
            domain,
            problem,
            task,
            scene,
            ik,
            home,
            held_spheres,
            blocks,
            on_table,
            on,
            holding,
            kind,
        };
        let init = p.world(&p.task.initial_state());
        for (i, name) in p.blocks.iter().enumerate() {
            if init.resting[i].is_none() && init.held != Some(i) {
                return Err(p.scene.error(
                    "blocks",
                    "blocks",
                    format!(
                        "the initial state of {} places {name} nowhere (on the table, on a block or held)",
                        p.problem.file
                    ),
                ));
            }
        }
        Ok(p)
    }

    /// The geometric state a symbolic state describes (blocks on blocks are resolved
    /// down to the table; a block whose support is not placed is not placed either).
    pub fn world(&self, s: &[u64]) -> ArmWorld {
        let n = self.blocks.len();
        let mut cell: Vec<Option<[f64; 2]>> = vec![None; n];
        let mut below: Vec<Option<usize>> = vec![None; n];
        let mut held = None;
        for f in true_facts(s) {
            let f = f as usize;
            if let Some((b, c)) = self.on_table[f] {
                cell[b] = Some(c);
            }
            if let Some((b, u)) = self.on[f] {
                below[b] = Some(u);
            }
            if let Some(b) = self.holding[f] {
                held = Some(b);
            }
        }
        let size = self.scene.block_size;
        let top = self.scene.table_top();
        let resting = (0..n)
            .map(|b| {
                let mut at = b;
                let mut level = 0;
                while let Some(u) = below[at] {
                    at = u;
                    level += 1;
                    if level > n {
                        return None;
                    }
                }
                cell[at].map(|c| DVec3::new(c[0], c[1], top + size * (level as f64 + 0.5)))
            })
            .collect();
        ArmWorld { resting, held }
    }

    /// The box of a block centred at `c`, axis-aligned.
    pub fn block_box(&self, c: DVec3) -> Obb {
        Obb {
            center: c,
            rotation: DMat3::IDENTITY,
            half: DVec3::splat(self.scene.block_size / 2.0),
        }
    }

    /// The table's box.
    pub fn table_box(&self) -> Obb {
        Obb {
            center: DVec3::from_array(self.scene.table.center),
            rotation: DMat3::IDENTITY,
            half: DVec3::from_array(self.scene.table.size) / 2.0,
        }
    }

    /// The fixed boxes of `world` with their names: the table and the resting blocks.
    pub fn obstacles(&self, world: &ArmWorld) -> Vec<(String, Obb)> {
        let mut out = vec![("table".to_string(), self.table_box())];
        for (i, c) in world.resting.iter().enumerate() {
            if let Some(c) = c {
                out.push((self.blocks[i].clone(), self.block_box(*c)));
            }
        }
        out
    }

    /// The held block's box at configuration `q` (its centre at the grasping link's
    /// origin, its axes the link's).
    pub fn held_box(&self, q: &[f64]) -> Obb {
        held_box_at(&self.ik, q, self.scene.block_size / 2.0)
    }

    /// The checker of `world`: the arm against the table and the resting blocks, and
    /// the held block (when there is one) against the same boxes.
    pub fn checker(&self, world: &ArmWorld) -> WorldChecker {
        let boxes: Vec<Obb> = self.obstacles(world).into_iter().map(|(_, b)| b).collect();
        let env = Environment::new(boxes.iter().map(Obb::obstacle).collect());
        // The model has DOF joints (checked when the problem was built), and the
        // resolution is a positive constant: the checker can be built.
        let arm = ArmChecker::<DOF>::new(self.ik.model().clone(), env, RESOLUTION)
            .expect("a DOF-joint model and a positive resolution");
        WorldChecker {
            ik: self.ik.clone(),
            held_spheres: self.held_spheres.clone(),
            half: self.scene.block_size / 2.0,
            arm,
            boxes,
            holding: world.held.is_some(),
        }
    }

    /// Solves inverse kinematics for a top grasp of a block centred at `c` (or the
    /// approach pose above it), the answer valid in `checker`.
    fn grasp_ik(
        &self,
        checker: &WorldChecker,
        c: DVec3,
        yaw: f64,
        seed: Option<&[f64]>,
        rng_seed: u64,
    ) -> Option<Q> {
        let target = IkTarget::pose(c, top_grasp(yaw));
        let params = IkParams {
            restarts: if seed.is_some() { 4 } else { 20 },
            ..IkParams::default()
        };
        self.ik
            .solve_valid(&target, &params, seed, &mut seeded_rng(rng_seed), |q| {
                checker.is_valid(&std::array::from_fn(|i| q[i]))
            })
            .ok()
            .map(|s| std::array::from_fn(|i| s.q[i]))
    }

    /// The blocks (and the table) that the arm or the held block hits at `q` in `world`.
    fn hits(&self, world: &ArmWorld, q: &Q) -> (Vec<usize>, Vec<String>) {
        let model = self.ik.model();
        let mut blocks = Vec::new();
        let mut fixed = Vec::new();
        let held = world.held.map(|_| self.held_box(q));
        if held.is_some_and(|h| held_hits_arm(&self.ik, &self.held_spheres, &h, q)) {
            fixed.push("the arm".to_string());
        }
        for (name, b) in self.obstacles(world) {
            let env = Environment::new(vec![b.obstacle()]);
            let hit = !model.is_valid_scalar(q, &env)
                || held.is_some_and(|h| h.overlaps(&b, CONTACT_TOLERANCE));
            if hit {
                match self.blocks.iter().position(|n| *n == name) {
                    Some(i) => blocks.push(i),
                    None => fixed.push(name),
                }
            }
        }
        (blocks, fixed)
    }
}

/// The validity of a configuration in one world: the arm (limits, self-collision, the
/// boxes, in f64) and the held block against the boxes. Motions: VAMP's rake for the
/// arm, the held block at the same configurations.
pub struct WorldChecker {
    ik: Ik,
    held_spheres: Arc<[usize]>,
    half: f64,
    arm: ArmChecker<DOF>,
    boxes: Vec<Obb>,
    holding: bool,
}

impl WorldChecker {
    /// Whether the held block (if any) at `q` is clear of every box and of the arm's
    /// links other than the touch links.
    pub fn held_clear(&self, q: &Q) -> bool {
        if !self.holding {
            return true;
        }
        let h = held_box_at(&self.ik, q, self.half);
        self.boxes.iter().all(|b| !h.overlaps(b, CONTACT_TOLERANCE))
            && !held_hits_arm(&self.ik, &self.held_spheres, &h, q)
    }

    /// The motion from `a` to `b` checked configuration by configuration in f64 at
    /// `resolution` checks per radian (the reference the tests re-check with).
    pub fn check_motion_f64(&self, a: &Q, b: &Q, resolution: f64) -> bool {
        let n = ((dist(a, b) * resolution).ceil() as usize).max(1);
        (0..=n).all(|m| {
            let t = m as f64 / n as f64;
            let q: Q = std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t);
            self.is_valid(&q)
        })
    }
}

/// The box of half size `half` held by `ik`'s link at `q`: its centre at the link's
/// origin, its axes the link's.
fn held_box_at(ik: &Ik, q: &[f64], half: f64) -> Obb {
    let pose = ik.pose(q);
    Obb {
        center: pose.translation,
        rotation: pose.rotation,
        half: DVec3::splat(half),
    }
}

/// Whether the held box `h` overlaps one of the arm's spheres `spheres` (indices into
/// the model's) at `q`.
fn held_hits_arm(ik: &Ik, spheres: &[usize], h: &Obb, q: &[f64]) -> bool {
    if spheres.is_empty() {
        return false;
    }
    let centres = ik.model().sphere_centers(q);
    let obstacle = h.obstacle();
    spheres.iter().any(|&i| {
        let [x, y, z, r] = centres[i];
        obstacle.collides(DVec3::new(x, y, z), r)
    })
}

fn dist(a: &Q, b: &Q) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

impl StateValidityChecker<Q> for WorldChecker {
    fn is_valid(&self, q: &Q) -> bool {
        self.arm.is_valid_f64(q) && self.held_clear(q)
    }

    fn segment_is_valid(&self, a: &Q, b: &Q) -> Option<bool> {
        if !self.arm.check_motion_rake_before_end(a, b) {
            return Some(false);
        }
        if !self.holding {
            return Some(true);
        }
        let n = ((dist(a, b) * RESOLUTION).ceil() as usize).max(1);
        Some((1..n).all(|m| {
            let t = m as f64 / n as f64;
            self.held_clear(&std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t))
        }))
    }
}

/// A motion from `a` to `b` in `checker`'s world: the straight line when it is free,
/// else RRT-Connect's path (shortened), or `None`.
fn plan_arm(checker: Arc<WorldChecker>, a: Q, b: Q, iterations: u64, seed: u64) -> Option<Vec<Q>> {
    let space = checker.arm.space();
    let extent = space.maximum_extent();
    let si = Arc::new(
        SpaceInformation::with_resolution(space, checker, 1.0 / (RESOLUTION * extent))
            .with_exact_segments(),
    );
    if si.check_motion(&a, &b) {
        return Some(vec![a, b]);
    }
    let problem = PlanningProblem::new(si.clone(), a, b);
    let mut rng = seeded_rng(seed);
    let outcome = RrtConnect::new(Default::default()).solve(
        &problem,
        &mut Termination::iterations(iterations),
        &mut rng,
    );
    match outcome.path {
        Some(mut path) if outcome.status.is_exact() => {
            let n = path.len();
            piano_sampling::simplify::reduce_vertices(&si, &mut path, 4 * n, n, &mut rng);
            Some(path)
        }
        _ => None,
    }
}

/// Whether the straight motion `a` → `b` is valid in `c` (`b` checked in f64, the
/// segment as the planner checks it).
fn line_ok(c: &WorldChecker, a: &Q, b: &Q) -> bool {
    c.is_valid(b) && c.segment_is_valid(a, b) == Some(true)
}

impl ArmProblem {
    /// The blocks and fixed boxes hit along the straight line `a` → `b` (sampled at
    /// the checker's resolution), for a failure's message and constraint.
    fn hits_along(&self, world: &ArmWorld, a: &Q, b: &Q) -> (Vec<usize>, Vec<String>) {
        let n = ((dist(a, b) * RESOLUTION).ceil() as usize).max(1);
        let (mut blocks, mut fixed) = (Vec::new(), Vec::new());
        for m in 0..=n {
            let t = m as f64 / n as f64;
            let q: Q = std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t);
            let (bs, fs) = self.hits(world, &q);
            for x in bs {
                if !blocks.contains(&x) {
                    blocks.push(x);
                }
            }
            for x in fs {
                if !fixed.contains(&x) {
                    fixed.push(x);
                }
            }
        }
        blocks.sort_unstable();
        (blocks, fixed)
    }

    /// One pick or place: retreat (or lift) to the configuration above, travel, and
    /// descend to the grasp (or placement) of `block`, trying each grasp turn.
    #[allow(clippy::type_complexity)]
    fn refine_move(
        &self,
        pick: bool,
        block: usize,
        before: &ArmWorld,
        after: &ArmWorld,
        from: &ArmConf,
        seed: u64,
    ) -> Result<(Vec<Q>, ArmConf, Option<String>), MotionFailure> {
        let name = &self.blocks[block];
        let fail = |reason: String, colliding: Vec<usize>, colliding_fixed: Vec<String>| {
            Err(MotionFailure {
                reason,
                colliding,
                colliding_fixed,
            })
        };
        let target = if pick {
            match (before.held, before.resting[block]) {
                (None, Some(c)) => c,
                (Some(h), _) => {
                    return fail(
                        format!("the hand holds {}", self.blocks[h]),
                        Vec::new(),
                        Vec::new(),
                    );
                }
                (None, None) => {
                    return fail(format!("{name} rests nowhere"), Vec::new(), Vec::new());
                }
            }
        } else {
            match (before.held, after.resting[block]) {
                (Some(h), Some(c)) if h == block => c,
                _ => {
                    return fail(
                        format!("{name} is not in the hand or the action leaves it nowhere"),
                        Vec::new(),
                        Vec::new(),
                    );
                }
            }
        };
        let checker = Arc::new(self.checker(before));
        let what = if pick { "grasp" } else { "placement" };
        // The first segment: straight up from where the last action ended.
        if from.q != from.above && !line_ok(&checker, &from.q, &from.above) {
            let (b, f) = self.hits_along(before, &from.q, &from.above);
            return fail(
                format!("the move up before the {what} of {name} collides"),
                b,
                f,
            );
        }
        let lift = DVec3::Z * self.scene.motion.lift;
        let mut reason = String::new();
        let mut colliding = (Vec::new(), Vec::new());
        for (k, &yaw) in GRASP_YAWS.iter().enumerate() {
            let s = seed.wrapping_mul(31).wrapping_add(k as u64);
            let Some(q_at) = self.grasp_ik(&checker, target, yaw, Some(&from.above), s) else {
                reason = format!(
                    "no collision-free inverse kinematics for the {what} of {name} at ({:.3}, {:.3}, {:.3})",
                    target.x, target.y, target.z
                );
                // Which objects the plain answer hits (for the `objects` constraint).
                let plain = self.ik.solve(
                    &IkTarget::pose(target, top_grasp(yaw)),
                    &IkParams::default(),
                    Some(&from.above),
                    &mut seeded_rng(s),
                );
                if let Ok(sol) = plain {
                    colliding = self.hits(before, &std::array::from_fn(|i| sol.q[i]));
                }
                continue;
            };
            let Some(q_up) = self.grasp_ik(&checker, target + lift, yaw, Some(&q_at), s ^ 1) else {
                reason = format!("no collision-free approach above the {what} of {name}");
                continue;
            };
            if !line_ok(&checker, &q_up, &q_at) {
                reason = format!("the vertical approach to the {what} of {name} collides");
                colliding = self.hits_along(before, &q_up, &q_at);
                continue;
            }
            let Some(path) = plan_arm(
                checker.clone(),
                from.above,
                q_up,
                self.scene.motion.iterations,
                s,
            ) else {
                reason = format!(
                    "RRT-Connect found no path to the {what} of {name} in {} iterations",
                    self.scene.motion.iterations
                );
                colliding = self.hits_along(before, &from.above, &q_up);
                continue;
            };
            let mut traj = vec![from.q];
            if from.above != from.q {
                traj.push(from.above);
            }
            traj.extend_from_slice(&path[1..]);
            traj.push(q_at);
            let held = before.held.map(|h| self.blocks[h].clone());
            return Ok((
                traj,
                ArmConf {
                    q: q_at,
                    above: q_up,
                },
                held,
            ));
        }
        fail(reason, colliding.0, colliding.1)
    }
}

impl Refiner for ArmProblem {
    type Conf = ArmConf;
    type Waypoint = Q;

    fn symbols(&self) -> Symbols<'_> {
        Symbols {
            task: &self.task,
            objects: &self.blocks,
            seed: self.scene.motion.seed,
        }
    }

    fn home(&self) -> ArmConf {
        ArmConf {
            q: self.home,
            above: self.home,
        }
    }

    fn refine(
        &self,
        op: usize,
        before: &[u64],
        after: &[u64],
        from: &ArmConf,
        seed: u64,
    ) -> Option<Result<(Vec<Q>, ArmConf, Option<String>), MotionFailure>> {
        let (pick, block) = match self.kind[op] {
            ArmOp::Symbolic => return None,
            ArmOp::Pick(b) => (true, b),
            ArmOp::Place(b) => (false, b),
        };
        let (w0, w1) = (self.world(before), self.world(after));
        Some(self.refine_move(pick, block, &w0, &w1, from, seed))
    }

    fn fact_object(&self, fact: usize) -> Option<usize> {
        self.on_table[fact]
            .map(|(b, _)| b)
            .or(self.on[fact].map(|(b, _)| b))
    }
}

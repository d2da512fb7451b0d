//! The scene and binding file of the planar blocks family (PDDLStream's
//! `continuous_tamp`, on a table grid as TMKit discretises placements).
//!
//! A JSON object; lengths in metres, x to the right, y up, the table's top at y = 0:
//!
//! ```json
//! {
//!   "bounds":  {"min": [-1, 0], "max": [13, 6]},
//!   "gripper": {"size": [0.8, 0.4], "home": [2, 4]},
//!   "blocks":  {"a": {"size": [1, 1]}, "b": {"size": [1, 1]}},
//!   "slots":   {"g0": 1.0, "r0": 8.0},
//!   "regions": {"grey": [-1, 7], "red": [7.5, 9.5]},
//!   "obstacles": [{"name": "shelf", "min": [4, 3], "max": [6, 3.2]}],
//!   "binding": {"at": "at", "holding": "holding", "inside": "inside",
//!               "pick":  {"action": "pick",  "block": 1, "slot": 2},
//!               "place": {"action": "place", "block": 1, "slot": 2}},
//!   "motion":  {"iterations": 20000, "seed": 1}
//! }
//! ```
//!
//! * `bounds` — the box the gripper's reference point (the middle of its bottom edge)
//!   moves in;
//! * `gripper` — its width and height and its configuration before the first action;
//! * `blocks` — every PDDL object that is a block, with its width and height; a block
//!   hangs below the gripper when held (a top grasp, [`GRASP_GAP`] below the fingers);
//! * `slots` — every PDDL location symbol, mapped to the x of a block's centre resting on
//!   the table there (slots closer than a block's width overlap: the task model does not
//!   know, the motion planner finds out);
//! * `regions` — PDDL region objects as x intervals of the table (the goal check: a block
//!   is inside a region when its whole width is);
//! * `obstacles` — fixed boxes (`min`, `max` corners) the gripper and the held block avoid;
//! * `binding` — the PDDL names: `at` is the predicate `(at BLOCK SLOT)`, `holding` the
//!   predicate `(holding BLOCK)`, `inside` the goal predicate `(inside BLOCK REGION)`
//!   checked geometrically at the end; `pick` and `place` name the action schemas the
//!   motion planner refines and which of their parameters (counted from 1) are the block
//!   and the slot. Other actions are symbolic only (no motion);
//! * `motion` — RRT-Connect's budget per motion (iterations, default 20 000; iterations,
//!   not seconds, so that a seed fixes the result) and the seed (default 1).
//!
//! Errors name the file, the line and the field.

use crate::TampError;
use serde::Deserialize;
use std::collections::BTreeMap;

/// The gap between the gripper's bottom edge and the top of the block it holds.
pub const GRASP_GAP: f64 = 1e-3;

/// How deep two boxes may interpenetrate and still count as touching: rounding of a
/// block resting on the table or of a grasp, never a real collision.
pub const CONTACT_TOLERANCE: f64 = 1e-9;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

impl Rect {
    /// The box of width and height `size` whose bottom edge's middle is at `(x, y)`.
    pub fn standing(x: f64, y: f64, size: [f64; 2]) -> Rect {
        Rect {
            min: [x - size[0] / 2.0, y],
            max: [x + size[0] / 2.0, y + size[1]],
        }
    }

    /// Whether the interiors intersect by more than [`CONTACT_TOLERANCE`] on both axes
    /// (touching edges, up to rounding, do not count).
    pub fn overlaps(&self, o: &Rect) -> bool {
        let e = CONTACT_TOLERANCE;
        self.min[0] < o.max[0] - e
            && o.min[0] + e < self.max[0]
            && self.min[1] < o.max[1] - e
            && o.min[1] + e < self.max[1]
    }

    /// Shrunk by `e` on every side.
    pub fn shrunk(&self, e: f64) -> Rect {
        Rect {
            min: [self.min[0] + e, self.min[1] + e],
            max: [self.max[0] - e, self.max[1] - e],
        }
    }

    /// Moved by `(dx, dy)`.
    pub fn shifted(&self, dx: f64, dy: f64) -> Rect {
        Rect {
            min: [self.min[0] + dx, self.min[1] + dy],
            max: [self.max[0] + dx, self.max[1] + dy],
        }
    }
}

/// The gripper.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gripper {
    /// Width and height.
    pub size: [f64; 2],
    /// The configuration (bottom-middle point) before the first action.
    pub home: [f64; 2],
}

/// A movable block.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Block {
    /// Width and height.
    pub size: [f64; 2],
}

/// A fixed obstacle.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Its name in messages and pictures.
    pub name: String,
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

/// An action schema the motion planner refines, and where its block and slot are.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActionBinding {
    /// The PDDL action's name.
    pub action: String,
    /// Which parameter (from 1) is the block.
    pub block: usize,
    /// Which parameter (from 1) is the slot.
    pub slot: usize,
}

/// The PDDL names the geometry reads.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Binding {
    /// The predicate `(at BLOCK SLOT)`.
    pub at: String,
    /// The predicate `(holding BLOCK)`.
    pub holding: String,
    /// The goal predicate `(inside BLOCK REGION)`, checked on the final scene.
    #[serde(default)]
    pub inside: Option<String>,
    /// The pick action.
    pub pick: ActionBinding,
    /// The place action.
    pub place: ActionBinding,
}

/// The motion planner's budget.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// RRT-Connect iterations per motion.
    #[serde(default = "default_iterations")]
    pub iterations: u64,
    /// The seed of the first motion (each motion's seed is derived from it and the plan
    /// prefix it extends).
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_iterations() -> u64 {
    20_000
}

fn default_seed() -> u64 {
    1
}

impl Default for Motion {
    fn default() -> Self {
        Motion {
            iterations: default_iterations(),
            seed: default_seed(),
        }
    }
}

/// The bounds of the gripper's configurations.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower corner.
    pub min: [f64; 2],
    /// Upper corner.
    pub max: [f64; 2],
}

/// A scene of the planar blocks family with its binding to the PDDL.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Where the gripper's reference point may go.
    pub bounds: Bounds,
    /// The gripper.
    pub gripper: Gripper,
    /// The blocks by PDDL name.
    pub blocks: BTreeMap<String, Block>,
    /// Slot (location symbol) → x of a resting block's centre.
    pub slots: BTreeMap<String, f64>,
    /// Region → x interval.
    #[serde(default)]
    pub regions: BTreeMap<String, [f64; 2]>,
    /// Fixed obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// The PDDL names.
    pub binding: Binding,
    /// The motion planner's budget.
    #[serde(default)]
    pub motion: Motion,
    /// The file name, for messages.
    #[serde(skip)]
    pub file: String,
    /// The text, for the lines of messages.
    #[serde(skip)]
    text: String,
}

impl Scene {
    /// Reads a scene from JSON text; `file` names it in errors.
    ///
    /// # Errors
    /// [`TampError::Scene`] with file, line and field: JSON that does not follow the
    /// format, a size that is not positive and finite, an interval or box with its ends
    /// swapped, a home configuration outside the bounds, a parameter index of 0.
    pub fn parse(text: &str, file: &str) -> Result<Scene, TampError> {
        let mut scene: Scene = parse_json(text, file)?;
        scene.file = file.to_string();
        scene.text = text.to_string();
        scene.check()?;
        Ok(scene)
    }

    /// An error at the first line where `key` appears as a JSON key (else line 1).
    pub(crate) fn error(&self, key: &str, field: &str, message: String) -> TampError {
        error_at(&self.text, &self.file, key, field, message)
    }

    fn check(&self) -> Result<(), TampError> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let finite2 = |v: [f64; 2]| v.iter().all(|x| x.is_finite());
        for (name, b) in &self.blocks {
            if !(positive(b.size[0]) && positive(b.size[1])) {
                return Err(self.error(
                    name,
                    &format!("blocks.{name}.size"),
                    format!("sizes must be positive, got {:?}", b.size),
                ));
            }
        }
        let g = &self.gripper;
        if !(positive(g.size[0]) && positive(g.size[1])) {
            return Err(self.error(
                "size",
                "gripper.size",
                format!("sizes must be positive, got {:?}", g.size),
            ));
        }
        let b = &self.bounds;
        if !(finite2(b.min) && finite2(b.max) && b.min[0] < b.max[0] && b.min[1] < b.max[1]) {
            return Err(self.error(
                "bounds",
                "bounds",
                "min must be below max in both coordinates, all finite".into(),
            ));
        }
        let inside = |p: [f64; 2]| (0..2).all(|i| b.min[i] <= p[i] && p[i] <= b.max[i]);
        if !finite2(g.home) || !inside(g.home) {
            return Err(self.error(
                "home",
                "gripper.home",
                format!("{:?} is outside the bounds", g.home),
            ));
        }
        for (name, x) in &self.slots {
            if !x.is_finite() {
                return Err(self.error(name, &format!("slots.{name}"), "not finite".into()));
            }
        }
        for (name, r) in &self.regions {
            if !(finite2(*r) && r[0] < r[1]) {
                return Err(self.error(
                    name,
                    &format!("regions.{name}"),
                    format!("an interval [low, high] with low < high, got {r:?}"),
                ));
            }
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            if !(finite2(o.min) && finite2(o.max) && o.min[0] < o.max[0] && o.min[1] < o.max[1]) {
                return Err(self.error(
                    &o.name,
                    &format!("obstacles[{i}]"),
                    "min must be below max in both coordinates, all finite".into(),
                ));
            }
        }
        for (key, a) in [("pick", &self.binding.pick), ("place", &self.binding.place)] {
            if a.block == 0 || a.slot == 0 {
                return Err(self.error(
                    key,
                    &format!("binding.{key}"),
                    "parameters are counted from 1".into(),
                ));
            }
        }
        if self.motion.iterations == 0 {
            return Err(self.error("iterations", "motion.iterations", "at least 1".into()));
        }
        Ok(())
    }

    /// The fixed obstacles as boxes, with the table (everything below y = 0 across the
    /// bounds).
    pub fn fixed_boxes(&self) -> Vec<(String, Rect)> {
        let b = &self.bounds;
        let mut out = vec![(
            "table".to_string(),
            Rect {
                min: [b.min[0] - 1.0, b.min[1].min(0.0) - 1.0],
                max: [b.max[0] + 1.0, 0.0],
            },
        )];
        out.extend(self.obstacles.iter().map(|o| {
            (
                o.name.clone(),
                Rect {
                    min: o.min,
                    max: o.max,
                },
            )
        }));
        out
    }
}

/// Reads a scene file's JSON into `T`; errors name the file, the line and the field.
pub(crate) fn parse_json<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &str,
) -> Result<T, TampError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let message = e.inner().to_string();
        let message = match message.rfind(" at line ") {
            Some(i) => message[..i].to_string(),
            None => message,
        };
        TampError::Scene {
            file: file.to_string(),
            line: e.inner().line(),
            field: e.path().to_string(),
            message,
        }
    })
}

/// An error of scene file `file` (text `text`) at the first line where `key` appears as
/// a JSON key (else line 1).
pub(crate) fn error_at(
    text: &str,
    file: &str,
    key: &str,
    field: &str,
    message: String,
) -> TampError {
    let quoted = format!("\"{key}\"");
    let line = text
        .lines()
        .position(|l| l.contains(&quoted))
        .map_or(1, |i| i + 1);
    TampError::Scene {
        file: file.to_string(),
        line,
        field: field.to_string(),
        message,
    }
}

//! The on-disk experience database (docs/learn-format.md): one JSON file, versioned.
//!
//! ```jsonc
//! {
//!   "format": "piano-experience", "version": 1,
//!   "robot": "panda", "dof": 7,
//!   "params": {"sigma": 0.2, "match_radius": 0.15, "clearance": 0.05},
//!   "entries": [{
//!     "source": "bookshelf_small#1", "seed": 1,
//!     "start": [...], "goal": [...],               // the goal the path reached
//!     "workspace": [{"center": [x,y,z], "half": [hx,hy,hz],
//!                    "oriented": {"axes": [[...], [...], [...]], "half": [...]}}, ...],
//!     "path": [[...], ...],                         // the shortcut solution
//!     "critical": [{"q": [...], "obstacles": [i, j]}, ...]  // indices into workspace
//!   }, ...]
//! }
//! ```

use crate::LearnError;
use crate::workspace::WorkspaceBox;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The `format` string of every database file.
pub const FORMAT: &str = "piano-experience";
/// The version this crate writes and reads.
pub const VERSION: u32 = 1;

/// Tuning stored with the database (set when it is collected; the samplers read them).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DbParams {
    /// Standard deviation of each Gaussian of the mixture, in configuration units
    /// (radians for arms; SPARK's code uses 0.2).
    pub sigma: f64,
    /// Two pair primitives match when their features are at most this far apart
    /// (metres, over the 12 numbers of the two boxes).
    pub match_radius: f64,
    /// A path state is critical when the robot is closer than this to an obstacle
    /// (or closer than twice this to two obstacles: a passage).
    pub clearance: f64,
}

impl DbParams {
    /// The defaults for robot arms in metre-sized scenes (σ = 0.2 rad as in SPARK).
    pub const ARM: DbParams = DbParams {
        sigma: 0.2,
        match_radius: 0.15,
        clearance: 0.05,
    };
}

/// A critical configuration and the pair primitive it was seen near.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Critical {
    /// The configuration.
    pub q: Vec<f64>,
    /// The two obstacles nearest to the robot there (indices into the entry's
    /// `workspace`; equal when the scene has a single obstacle).
    pub obstacles: [usize; 2],
}

/// One solved problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Experience {
    /// Where the problem came from (`bookshelf_small#3`).
    pub source: String,
    /// The seed the planner was run with.
    pub seed: u64,
    /// The start.
    pub start: Vec<f64>,
    /// The goal the path ends at.
    pub goal: Vec<f64>,
    /// The problem's workspace, one box per obstacle.
    pub workspace: Vec<WorkspaceBox>,
    /// The solution after shortcutting.
    pub path: Vec<Vec<f64>>,
    /// The critical configurations extracted from the path.
    pub critical: Vec<Critical>,
}

/// The database.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExperienceDb {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`].
    pub version: u32,
    /// The robot's name (`panda`, `point2d`).
    pub robot: String,
    /// Joints per configuration.
    pub dof: usize,
    /// Sampler tuning.
    pub params: DbParams,
    /// The experiences.
    pub entries: Vec<Experience>,
}

impl ExperienceDb {
    /// An empty database.
    pub fn new(robot: &str, dof: usize, params: DbParams) -> Self {
        Self {
            format: FORMAT.to_string(),
            version: VERSION,
            robot: robot.to_string(),
            dof,
            params,
            entries: Vec::new(),
        }
    }

    /// All critical configurations of all entries.
    pub fn critical_count(&self) -> usize {
        self.entries.iter().map(|e| e.critical.len()).sum()
    }

    /// Reads a database from JSON text; `file` names it in errors.
    ///
    /// # Errors
    /// [`LearnError::Json`] naming the field when the text does not follow the schema,
    /// [`LearnError::BadField`] for a wrong format or version, a configuration of the
    /// wrong length, a non-finite number, or an obstacle index outside the entry's
    /// workspace.
    pub fn parse(text: &str, file: &str) -> Result<Self, LearnError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let db: ExperienceDb = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = e.path().to_string();
            let inner = e.into_inner();
            LearnError::Json {
                file: file.to_string(),
                field: if field == "." {
                    "(top level)".into()
                } else {
                    field
                },
                message: format!("{inner}"),
            }
        })?;
        db.validate(file)?;
        Ok(db)
    }

    /// Reads a database file.
    ///
    /// # Errors
    /// [`LearnError::Io`] when the file cannot be read, else as [`ExperienceDb::parse`].
    pub fn load(path: &Path) -> Result<Self, LearnError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| LearnError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Self::parse(&text, &file)
    }

    /// The database as JSON text (one entry per line, for readable diffs).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("plain data serialises")
    }

    fn validate(&self, file: &str) -> Result<(), LearnError> {
        let bad = |field: String, message: String| LearnError::BadField {
            file: file.to_string(),
            field,
            message,
        };
        if self.format != FORMAT {
            return Err(bad(
                "format".into(),
                format!("expected \"{FORMAT}\", found {:?}", self.format),
            ));
        }
        if self.version != VERSION {
            return Err(bad(
                "version".into(),
                format!(
                    "this piano reads version {VERSION}, the file is version {}",
                    self.version
                ),
            ));
        }
        if self.dof == 0 {
            return Err(bad("dof".into(), "must be at least 1".into()));
        }
        let p = &self.params;
        for (name, v) in [
            ("sigma", p.sigma),
            ("match_radius", p.match_radius),
            ("clearance", p.clearance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    format!("params.{name}"),
                    format!("must be a positive number, found {v}"),
                ));
            }
        }
        let dof = self.dof;
        let config = |field: String, q: &[f64]| {
            if q.len() != dof {
                return Err(bad(
                    field,
                    format!("has {} numbers, the database's dof is {dof}", q.len()),
                ));
            }
            if q.iter().any(|x| !x.is_finite()) {
                return Err(bad(field, "holds a number that is not finite".into()));
            }
            Ok(())
        };
        for (i, e) in self.entries.iter().enumerate() {
            config(format!("entries[{i}].start"), &e.start)?;
            config(format!("entries[{i}].goal"), &e.goal)?;
            for (k, q) in e.path.iter().enumerate() {
                config(format!("entries[{i}].path[{k}]"), q)?;
            }
            for (k, b) in e.workspace.iter().enumerate() {
                if b.center.iter().chain(&b.half).any(|x| !x.is_finite())
                    || b.half.iter().any(|h| *h < 0.0)
                {
                    return Err(bad(
                        format!("entries[{i}].workspace[{k}]"),
                        "needs finite numbers and non-negative half sizes".into(),
                    ));
                }
                if let Some(o) = &b.oriented
                    && (o
                        .axes
                        .iter()
                        .flatten()
                        .chain(&o.half)
                        .any(|x| !x.is_finite())
                        || o.half.iter().any(|h| *h < 0.0))
                {
                    return Err(bad(
                        format!("entries[{i}].workspace[{k}].oriented"),
                        "needs finite axes and non-negative half sizes".into(),
                    ));
                }
            }
            for (k, c) in e.critical.iter().enumerate() {
                config(format!("entries[{i}].critical[{k}].q"), &c.q)?;
                if let Some(&o) = c.obstacles.iter().find(|&&o| o >= e.workspace.len()) {
                    return Err(bad(
                        format!("entries[{i}].critical[{k}].obstacles"),
                        format!(
                            "obstacle {o} does not exist: the entry's workspace has {} boxes",
                            e.workspace.len()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> ExperienceDb {
        let mut db = ExperienceDb::new("point2d", 2, DbParams::ARM);
        db.entries.push(Experience {
            source: "t#1".into(),
            seed: 1,
            start: vec![0.0, 0.0],
            goal: vec![1.0, 1.0],
            workspace: vec![WorkspaceBox::from_corners([0.4, 0.0, 0.0], [0.6, 0.5, 0.0])],
            path: vec![vec![0.0, 0.0], vec![1.0, 1.0]],
            critical: vec![Critical {
                q: vec![0.5, 0.6],
                obstacles: [0, 0],
            }],
        });
        db
    }

    #[test]
    fn round_trips_through_json() {
        let db = small();
        assert_eq!(ExperienceDb::parse(&db.to_json(), "x.json").unwrap(), db);
    }

    #[test]
    fn an_oriented_box_with_a_negative_half_size_is_refused() {
        let mut db = small();
        db.entries[0].workspace[0].oriented = Some(crate::workspace::OrientedBox {
            axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            half: [0.1, -0.2, 0.0],
        });
        let e = ExperienceDb::parse(&db.to_json(), "db.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("db.json: entries[0].workspace[0].oriented: needs finite axes"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_file_and_the_field() {
        let text = small()
            .to_json()
            .replace("[\n            0.5,\n            0.6\n          ]", "[0.5]");
        let e = ExperienceDb::parse(&text, "db.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("db.json: entries[0].critical[0].q: has 1 numbers"),
            "{e}"
        );
        let text = small()
            .to_json()
            .replace("\"sigma\": 0.2", "\"sigma\": \"wide\"");
        let e = ExperienceDb::parse(&text, "db.json")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("db.json: params.sigma: invalid type"), "{e}");
        let text = small()
            .to_json()
            .replace("\"version\": 1", "\"version\": 7");
        let e = ExperienceDb::parse(&text, "db.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("version: this piano reads version 1"), "{e}");
        let text = small().to_json().replace(
            "\"obstacles\": [\n            0,\n            0\n          ]",
            "\"obstacles\": [0, 4]",
        );
        let e = ExperienceDb::parse(&text, "db.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("entries[0].critical[0].obstacles: obstacle 4 does not exist"),
            "{e}"
        );
    }
}

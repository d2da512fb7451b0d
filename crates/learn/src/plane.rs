//! A small family of planar narrow-passage problems, for tests and for the course page:
//! a point robot in the unit square, a thick wall across the middle with one narrow
//! gap at a height that varies from problem to problem, and a few small square blocks.
//!
//! The family file (fixtures/learn/passages_*.json):
//!
//! ```jsonc
//! {"family": "piano-passages-2d", "version": 1, "problems": [
//!   {"index": 1, "start": [x, y], "goal": [x, y],
//!    "rects": [{"min": [x, y], "max": [x, y]}, ...]}   // the wall is rects 0 and 1
//! ]}
//! ```
//!
//! [`generate`] makes such a family from a seed; the fixtures are its output (a test
//! checks that they still are).

use crate::LearnError;
use crate::db::DbParams;
use crate::task::Task;
use crate::workspace::{PrimitiveFrame, WorkspaceBox};
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{RealVectorSpace, seeded_rng};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The `family` string of a family file.
pub const FAMILY: &str = "piano-passages-2d";

/// The sampler tuning for this family: σ 0.02 in a unit square, primitives matched
/// within 0.06, states within 0.03 of an obstacle critical.
pub const PARAMS: DbParams = DbParams {
    sigma: 0.02,
    match_radius: 0.06,
    clearance: 0.03,
};

/// Width of the gap in the wall.
pub const GAP: f64 = 0.03;
/// Thickness of the wall (along x), centred on x = 0.5.
pub const WALL: f64 = 0.1;

/// An axis-aligned rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Lower corner.
    pub min: [f64; 2],
    /// Upper corner.
    pub max: [f64; 2],
}

impl Rect {
    /// Whether `p` is strictly inside.
    pub fn contains(&self, p: &[f64; 2]) -> bool {
        (0..2).all(|k| self.min[k] < p[k] && p[k] < self.max[k])
    }

    /// Signed distance from `p` to the rectangle (negative inside).
    pub fn separation(&self, p: &[f64; 2]) -> f64 {
        let d: Vec<f64> = (0..2)
            .map(|k| (self.min[k] - p[k]).max(p[k] - self.max[k]))
            .collect();
        let outside = d.iter().map(|x| x.max(0.0).powi(2)).sum::<f64>().sqrt();
        if outside > 0.0 {
            outside
        } else {
            d[0].max(d[1])
        }
    }
}

/// One problem of the family.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlaneProblem {
    /// Its number in the family (1-based).
    pub index: u32,
    /// Start point.
    pub start: [f64; 2],
    /// Goal point.
    pub goal: [f64; 2],
    /// The obstacles; rects 0 and 1 are the wall below and above the gap.
    pub rects: Vec<Rect>,
}

/// A family file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlaneFamily {
    /// Always [`FAMILY`].
    pub family: String,
    /// 1.
    pub version: u32,
    /// The problems.
    pub problems: Vec<PlaneProblem>,
}

fn round4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// `count` problems drawn with `seed`: gap centre uniform in [0.2, 0.8], start on the
/// left (x = 0.08) and goal on the right (x = 0.92) at heights uniform in [0.1, 0.9],
/// and three 0.08-wide blocks away from the wall, the start and the goal. Coordinates
/// are rounded to 4 decimals.
pub fn generate(seed: u64, count: u32) -> PlaneFamily {
    let mut rng = seeded_rng(seed);
    let problems = (1..=count)
        .map(|index| {
            let gap = round4(rng.random_range(0.2..0.8));
            let start = [0.08, round4(rng.random_range(0.1..0.9))];
            let goal = [0.92, round4(rng.random_range(0.1..0.9))];
            let (x0, x1) = (0.5 - WALL / 2.0, 0.5 + WALL / 2.0);
            let mut rects = vec![
                Rect {
                    min: [x0, 0.0],
                    max: [x1, round4(gap - GAP / 2.0)],
                },
                Rect {
                    min: [x0, round4(gap + GAP / 2.0)],
                    max: [x1, 1.0],
                },
            ];
            while rects.len() < 5 {
                let c = [
                    round4(rng.random_range(0.12..0.88)),
                    round4(rng.random_range(0.08..0.92)),
                ];
                let far = |p: &[f64; 2]| (p[0] - c[0]).hypot(p[1] - c[1]) > 0.12;
                if (c[0] - 0.5).abs() > WALL / 2.0 + 0.08 && far(&start) && far(&goal) {
                    rects.push(Rect {
                        min: [round4(c[0] - 0.04), round4(c[1] - 0.04)],
                        max: [round4(c[0] + 0.04), round4(c[1] + 0.04)],
                    });
                }
            }
            PlaneProblem {
                index,
                start,
                goal,
                rects,
            }
        })
        .collect();
    PlaneFamily {
        family: FAMILY.to_string(),
        version: 1,
        problems,
    }
}

impl PlaneFamily {
    /// Reads a family from JSON text; `file` names it in errors.
    ///
    /// # Errors
    /// [`LearnError::Json`] naming the field when the text does not follow the schema;
    /// [`LearnError::BadField`] for another family or version, a point outside the unit
    /// square or inside a rectangle, or an inverted rectangle.
    pub fn parse(text: &str, file: &str) -> Result<Self, LearnError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let f: PlaneFamily = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = e.path().to_string();
            LearnError::Json {
                file: file.to_string(),
                field,
                message: e.into_inner().to_string(),
            }
        })?;
        let bad = |field: String, message: String| LearnError::BadField {
            file: file.to_string(),
            field,
            message,
        };
        if f.family != FAMILY || f.version != 1 {
            return Err(bad(
                "family".into(),
                format!(
                    "expected \"{FAMILY}\" version 1, found {:?} version {}",
                    f.family, f.version
                ),
            ));
        }
        for (i, p) in f.problems.iter().enumerate() {
            for (name, q) in [("start", &p.start), ("goal", &p.goal)] {
                if !q.iter().all(|x| (0.0..=1.0).contains(x)) {
                    return Err(bad(
                        format!("problems[{i}].{name}"),
                        "must lie in the unit square".into(),
                    ));
                }
                if let Some(k) = p.rects.iter().position(|r| r.contains(q)) {
                    return Err(bad(
                        format!("problems[{i}].{name}"),
                        format!("lies inside rects[{k}]"),
                    ));
                }
            }
            for (k, r) in p.rects.iter().enumerate() {
                if !(0..2)
                    .all(|a| r.min[a].is_finite() && r.max[a].is_finite() && r.min[a] <= r.max[a])
                {
                    return Err(bad(
                        format!("problems[{i}].rects[{k}]"),
                        "needs finite corners with min <= max".into(),
                    ));
                }
            }
        }
        Ok(f)
    }

    /// The family as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("plain data serialises")
    }
}

/// Motion-check resolution of the family's space information, as a fraction of the
/// unit square's diagonal: states every 0.0071, well below the thinnest obstacle.
pub const RESOLUTION: f64 = 0.005;

/// The problem as a [`Task`]: the unit square, a point robot, the rectangles.
pub fn task(problem: &PlaneProblem, family_name: &str) -> Task<2> {
    let rects = Arc::new(problem.rects.clone());
    let space = RealVectorSpace::new([0.0, 0.0], [1.0, 1.0]).expect("the unit square");
    let r = rects.clone();
    let checker = move |q: &[f64; 2]| !r.iter().any(|rect| rect.contains(q));
    let si = SpaceInformation::with_resolution(space, Arc::new(checker), RESOLUTION);
    let workspace = problem
        .rects
        .iter()
        .map(|r| WorkspaceBox::from_corners([r.min[0], r.min[1], 0.0], [r.max[0], r.max[1], 0.0]))
        .collect();
    let r = rects;
    let si = Arc::new(si);
    let counted = si.clone();
    Task {
        name: format!("{family_name}#{}", problem.index),
        checks: Arc::new(move || counted.counts().state_checks),
        si,
        start: problem.start,
        goals: vec![problem.goal],
        workspace,
        // The square does not move between problems.
        frame: PrimitiveFrame::World,
        separations: Arc::new(move |q: &[f64; 2]| {
            r.iter().map(|rect| rect.separation(q)).collect()
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separation_is_signed_distance() {
        let r = Rect {
            min: [0.0, 0.0],
            max: [1.0, 2.0],
        };
        assert!((r.separation(&[2.0, 3.0]) - 2f64.sqrt()).abs() < 1e-12);
        assert!((r.separation(&[0.5, 2.5]) - 0.5).abs() < 1e-12);
        assert!((r.separation(&[0.25, 1.0]) + 0.25).abs() < 1e-12);
    }

    #[test]
    fn generated_problems_are_valid_and_have_their_gap() {
        let f = generate(7, 20);
        let text = f.to_json();
        let g = PlaneFamily::parse(&text, "g.json").unwrap();
        assert_eq!(f, g);
        for p in &f.problems {
            let gap_lo = p.rects[0].max[1];
            let gap_hi = p.rects[1].min[1];
            assert!((gap_hi - gap_lo - GAP).abs() < 2e-4);
            // The gap's middle is free; the wall beside it is not.
            let t = task(p, "g");
            let mid = [0.5, 0.5 * (gap_lo + gap_hi)];
            assert!(t.si.is_valid(&mid));
            assert!(!t.si.is_valid(&[0.5, gap_lo - 0.01]));
            assert!(t.si.is_valid(&p.start) && t.si.is_valid(&p.goal));
        }
    }
}

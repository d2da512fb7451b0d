//! The visibility-graph problem file: polygonal obstacles, a start and a goal in JSON.
//!
//! ```json
//! { "obstacles": [[[2, 1], [4, 1], [3, 3.5]]], "start": [0, 0], "goal": [6, 4],
//!   "length": 7.21 }
//! ```
//!
//! `obstacles` is a list of polygons, each a list of `[x, y]` vertices; `start` and `goal`
//! are `[x, y]`; `length` (optional, `null` allowed) is a reference shortest-path length
//! that `piano visgraph` compares with its own. Other keys (`name`, `description`,
//! provenance) are ignored. The reader checks the shape of the file only; the coordinate
//! range and polygon simplicity are checked by [`super::VisibilityGraph::build`], which
//! names the obstacle and vertex.

use crate::SearchError;
use piano_geom::{Polygon, Vec2};
use serde::Deserialize;
use std::path::Path;

/// A visibility-graph problem read from its JSON file.
#[derive(Clone, Debug, PartialEq)]
pub struct VisgraphFile {
    /// The obstacles, in file order.
    pub obstacles: Vec<Polygon>,
    /// The start point.
    pub start: Vec2,
    /// The goal point.
    pub goal: Vec2,
    /// The reference shortest-path length, when the file gives one.
    pub length: Option<f64>,
}

/// The file's fields as serde reads them.
#[derive(Deserialize)]
struct Raw {
    obstacles: Vec<Vec<Xy>>,
    start: Xy,
    goal: Xy,
    #[serde(default)]
    length: Option<f64>,
}

/// A point `[x, y]`, read as a list so that a wrong count gets its own message.
#[derive(Deserialize)]
#[serde(try_from = "Vec<f64>")]
struct Xy([f64; 2]);

impl TryFrom<Vec<f64>> for Xy {
    type Error = String;

    fn try_from(v: Vec<f64>) -> Result<Self, String> {
        match v[..] {
            [x, y] => Ok(Xy([x, y])),
            _ => Err(format!("expected a point [x, y], got {} numbers", v.len())),
        }
    }
}

/// The largest file [`VisgraphFile::load`] reads: 64 MiB, far above any world the
/// O(n² log n) builder finishes in reasonable time.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

impl VisgraphFile {
    /// Parses the JSON text of a problem file; `file` names it in errors.
    ///
    /// # Errors
    /// [`SearchError::Parse`] with the line and the field (`obstacles[2][1]`, `start`,
    /// `length`) of malformed JSON, a missing field, a point that is not `[x, y]`, or a
    /// negative or non-finite reference length.
    ///
    /// # Example
    /// ```
    /// use piano_search::visgraph::{Method, VisibilityGraph, VisgraphFile};
    /// let text = r#"{"obstacles": [[[1,1],[2,1],[2,2],[1,2]]], "start": [0,0], "goal": [3,3]}"#;
    /// let problem = VisgraphFile::parse(text, "box.json").unwrap();
    /// let graph =
    ///     VisibilityGraph::build(&problem.obstacles, problem.start, problem.goal, Method::Auto)
    ///         .unwrap();
    /// let (_, length) = graph.shortest_path().unwrap();
    /// assert!((length - (5f64.sqrt() * 2.0)).abs() < 1e-12);
    /// ```
    pub fn parse(text: &str, file: impl AsRef<Path>) -> Result<Self, SearchError> {
        let file = file.as_ref();
        let mut de = serde_json::Deserializer::from_str(text);
        let raw: Raw = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            // serde_json ends its message with "at line L column C"; the line is the
            // error's own field, the column is kept.
            let text = inner.to_string();
            let text = match text.rfind(" at line ") {
                Some(i) => format!("{} (column {})", &text[..i], inner.column()),
                None => text,
            };
            let message = if path == "." || path.is_empty() {
                text
            } else {
                format!("{path}: {text}")
            };
            SearchError::Parse {
                file: file.to_path_buf(),
                line: inner.line(),
                message,
            }
        })?;
        let length = match raw.length {
            Some(l) if !(l.is_finite() && l >= 0.0) => {
                return Err(SearchError::Parse {
                    file: file.to_path_buf(),
                    line: line_of(text, "\"length\""),
                    message: format!(
                        "length: expected a non-negative number (the reference length), got {l}"
                    ),
                });
            }
            other => other,
        };
        let point = |Xy(p): Xy| Vec2::new(p[0], p[1]);
        Ok(Self {
            obstacles: raw
                .obstacles
                .into_iter()
                .map(|vs| Polygon::new(vs.into_iter().map(point).collect()))
                .collect(),
            start: point(raw.start),
            goal: point(raw.goal),
            length,
        })
    }

    /// Reads and parses a problem file.
    ///
    /// # Errors
    /// [`SearchError::Io`] when the file cannot be read or is larger than
    /// [`MAX_FILE_BYTES`]; the errors of [`VisgraphFile::parse`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SearchError> {
        use std::io::Read;
        let path = path.as_ref();
        let io = |message: String| SearchError::Io {
            file: path.to_path_buf(),
            message,
        };
        let f = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
        let mut text = String::new();
        f.take(MAX_FILE_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(|e| io(e.to_string()))?;
        if text.len() as u64 > MAX_FILE_BYTES {
            return Err(io(format!(
                "larger than {} MiB, the limit for a visibility-graph problem",
                MAX_FILE_BYTES >> 20
            )));
        }
        Self::parse(&text, path)
    }
}

/// The 1-based line of the first occurrence of `needle` in `text` (1 when absent).
fn line_of(text: &str, needle: &str) -> usize {
    text.find(needle).map_or(1, |at| {
        text[..at].bytes().filter(|&b| b == b'\n').count() + 1
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_problem_and_ignores_other_keys() {
        let text = r#"{"name": "n", "obstacles": [[[0,0],[1,0],[0,1]]],
            "start": [-1, -1], "goal": [2, 2], "length": null, "peer": {"x": 1}}"#;
        let p = VisgraphFile::parse(text, "a.json").unwrap();
        assert_eq!(p.obstacles.len(), 1);
        assert_eq!(p.obstacles[0].vertices().len(), 3);
        assert_eq!(p.start, Vec2::new(-1.0, -1.0));
        assert_eq!(p.length, None);
    }

    #[test]
    fn errors_name_the_file_line_and_field() {
        let text = "{\"obstacles\": [[[0,0],[1,0],[0,1,5]]],\n \"start\": [0,0], \"goal\": [1,1]}";
        let e = VisgraphFile::parse(text, "bad.json")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("bad.json:1:"), "{e}");
        assert!(
            e.contains("obstacles[0][2]: expected a point [x, y], got 3"),
            "{e}"
        );
        let e = VisgraphFile::parse("{\"obstacles\": [],\n\"start\": [0,0]}", "m.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("goal"), "{e}");
        let e = VisgraphFile::parse(
            "{\"obstacles\": [], \"start\": [0,0],\n \"goal\": [1,1],\n \"length\": -2}",
            "l.json",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("l.json:3:") && e.contains("length"), "{e}");
    }

    #[test]
    fn every_fixture_reads() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/visgraph");
        let mut n = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if name.ends_with(".json") && !name.ends_with(".scene.json") {
                let p = VisgraphFile::load(&path).unwrap();
                assert!(p.length.is_some(), "{name} has its reference length");
                n += 1;
            }
        }
        assert!(n >= 5);
    }
}

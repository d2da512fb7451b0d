//! piano's MDP file format (JSON), and reading MDPs from Cassandra-format files.
//!
//! A file holds either an explicit model or a grid world, plus the discount:
//!
//! ```json
//! { "discount": 0.95,
//!   "states": ["low", "high"],
//!   "actions": ["wait", "work"],
//!   "transitions": [
//!     { "from": "low",  "action": "wait", "to": "low",  "probability": 1.0, "reward": 0.0 },
//!     { "from": "low",  "action": "work", "to": "high", "probability": 0.7, "reward": -1.0 },
//!     { "from": "low",  "action": "work", "to": "low",  "probability": 0.3, "reward": -1.0 },
//!     { "from": "high", "action": "wait", "to": "high", "probability": 1.0, "reward": 2.0 } ] }
//! ```
//!
//! ```json
//! { "discount": 1.0,
//!   "grid": { "rows": ["...+", ".#.-", "S..."], "terminals": { "+": 1.0, "-": -1.0 },
//!             "success_probability": 0.8, "step_reward": -0.04 } }
//! ```
//!
//! In an explicit model an action is available in a state when at least one transition
//! lists that pair, and a state with no transition at all is terminal (value 0).
//! Probabilities of a `(from, action)` pair must sum to one. In a grid, rows are given
//! top row first; `.` is free, `#` a wall, `S` the start, and every other character a
//! terminal cell whose reward `terminals` gives (see [`GridWorld`]). Unknown fields are
//! errors.
//!
//! Files that are not JSON are read in Cassandra's `.pomdp` format with the
//! observations optional: the `T:` and `R:` entries define the MDP (for a POMDP file,
//! its fully observable underlying MDP).

use crate::error::{Position, Result, UncertaintyError};
use crate::mdp::{GridMdp, GridWorld, Mdp, Transition};
use crate::pomdp::{ModelOptions, parse_pomdp};
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MdpFile {
    discount: f64,
    #[serde(default)]
    states: Vec<String>,
    #[serde(default)]
    actions: Vec<String>,
    #[serde(default)]
    transitions: Vec<TransitionEntry>,
    grid: Option<GridSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TransitionEntry {
    from: String,
    action: String,
    to: String,
    probability: f64,
    #[serde(default)]
    reward: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GridSpec {
    rows: Vec<String>,
    #[serde(default)]
    terminals: BTreeMap<String, f64>,
    #[serde(default = "default_success")]
    success_probability: f64,
    #[serde(default)]
    step_reward: f64,
}

fn default_success() -> f64 {
    1.0
}

/// An MDP as read from a file: an explicit model, or a grid world with its MDP.
#[derive(Clone, Debug)]
pub enum MdpModel {
    /// An explicit model (JSON `states`/`actions`/`transitions`, or a Cassandra file).
    Explicit(Mdp),
    /// A grid world; [`GridMdp::mdp`] is its MDP.
    Grid(GridWorld, GridMdp),
}

impl MdpModel {
    /// The MDP.
    pub fn mdp(&self) -> &Mdp {
        match self {
            MdpModel::Explicit(m) => m,
            MdpModel::Grid(_, g) => &g.mdp,
        }
    }
}

/// Reads piano's JSON MDP format; `file` names the source in errors.
///
/// # Errors
/// Malformed JSON or an unknown field (with line and column), an unknown state or
/// action name (naming the field, e.g. `transitions[3].to`), or an invalid model.
pub fn parse_mdp_json(text: &str, file: &str) -> Result<MdpModel> {
    let f: MdpFile = serde_json::from_str(text).map_err(|e| UncertaintyError::Parse {
        file: file.to_string(),
        position: Position {
            line: e.line(),
            column: e.column(),
        },
        message: e
            .to_string()
            .split(" at line ")
            .next()
            .unwrap_or("")
            .to_string(),
    })?;
    let invalid = |m: String| UncertaintyError::InvalidModel(format!("{file}: {m}"));
    if let Some(g) = f.grid {
        if !f.states.is_empty() || !f.actions.is_empty() || !f.transitions.is_empty() {
            return Err(invalid(
                "a grid file has no states, actions or transitions fields".into(),
            ));
        }
        let mut terminals = Vec::new();
        for (k, v) in &g.terminals {
            let mut chars = k.chars();
            match (chars.next(), chars.next()) {
                (Some(c), None) if !matches!(c, '.' | '#' | 'S') => terminals.push((c, *v)),
                _ => {
                    return Err(invalid(format!(
                        "grid.terminals: `{k}` must be one character other than `.`, `#` and `S`"
                    )));
                }
            }
        }
        let rows: Vec<&str> = g.rows.iter().map(|s| s.as_str()).collect();
        let grid = GridWorld::from_rows(
            &rows,
            &terminals,
            g.success_probability,
            g.step_reward,
            f.discount,
        )
        .map_err(|e| {
            invalid(
                e.to_string()
                    .trim_start_matches("invalid model: ")
                    .to_string(),
            )
        })?;
        let mdp = grid.to_mdp();
        return Ok(MdpModel::Grid(grid, mdp));
    }
    let index = |names: &[String], what: &str| -> Result<HashMap<String, usize>> {
        let mut m = HashMap::new();
        for (i, n) in names.iter().enumerate() {
            if m.insert(n.clone(), i).is_some() {
                return Err(invalid(format!("{what}[{i}]: `{n}` is listed twice")));
            }
        }
        Ok(m)
    };
    let si = index(&f.states, "states")?;
    let ai = index(&f.actions, "actions")?;
    // The model stores a row per (state, action): refuse before allocating them.
    let rows = f.states.len().checked_mul(f.actions.len());
    if rows.is_none_or(|r| r > crate::pomdp::MAX_ROWS) {
        return Err(invalid(format!(
            "{} states × {} actions are more rows than the reader's limit of {}",
            f.states.len(),
            f.actions.len(),
            crate::pomdp::MAX_ROWS
        )));
    }
    let mut transitions = Vec::with_capacity(f.transitions.len());
    for (i, t) in f.transitions.iter().enumerate() {
        let look = |m: &HashMap<String, usize>, name: &str, field: &str, what: &str| {
            m.get(name).copied().ok_or_else(|| {
                invalid(format!("transitions[{i}].{field}: unknown {what} `{name}`"))
            })
        };
        transitions.push(Transition {
            from: look(&si, &t.from, "from", "state")?,
            action: look(&ai, &t.action, "action", "action")?,
            to: look(&si, &t.to, "to", "state")?,
            probability: t.probability,
            reward: t.reward,
        });
    }
    let mdp = Mdp::new(f.states, f.actions, &transitions, f.discount).map_err(|e| {
        invalid(
            e.to_string()
                .trim_start_matches("invalid model: ")
                .to_string(),
        )
    })?;
    Ok(MdpModel::Explicit(mdp))
}

/// Reads an MDP file: JSON (piano's format) when the text starts with `{`, otherwise
/// Cassandra's format with optional observations (gzip-compressed files are unpacked).
///
/// # Errors
/// As [`parse_mdp_json`] and [`parse_pomdp`], or when the file cannot be read.
pub fn read_mdp_file(path: impl AsRef<std::path::Path>) -> Result<MdpModel> {
    let path = path.as_ref();
    let text = crate::pomdp::cassandra::read_text(path)?;
    let name = path.display().to_string();
    parse_mdp(&text, &name)
}

/// [`read_mdp_file`] on raw bytes (gzip unpacked as for files): the entry point for
/// fuzzing.
///
/// # Errors
/// Not UTF-8, a corrupt or oversized gzip stream, or as [`parse_mdp`].
pub fn parse_mdp_bytes(bytes: &[u8], file: &str) -> Result<MdpModel> {
    let text = crate::pomdp::cassandra::decode_text(bytes, file)?;
    parse_mdp(&text, file)
}

/// [`read_mdp_file`] on text already in memory.
///
/// # Limits
/// JSON: at most [`MAX_ROWS`](crate::pomdp::MAX_ROWS) `(state, action)` pairs; every
/// other allocation is proportional to the text (states, actions and transitions are
/// listed). Cassandra's format: the limits of [`parse_pomdp`].
///
/// # Errors
/// As [`read_mdp_file`].
pub fn parse_mdp(text: &str, file: &str) -> Result<MdpModel> {
    if text.trim_start().starts_with('{') {
        parse_mdp_json(text, file)
    } else {
        let options = ModelOptions {
            allow_no_observations: true,
            ..ModelOptions::default()
        };
        Ok(MdpModel::Explicit(
            parse_pomdp(text, file, &options)?.to_mdp(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mdp::{ValueIterationParams, value_iteration};

    #[test]
    fn explicit_and_grid_files() {
        let text = r#"{ "discount": 0.9, "states": ["low", "high"], "actions": ["wait", "work"],
          "transitions": [
            { "from": "low", "action": "wait", "to": "low", "probability": 1.0 },
            { "from": "low", "action": "work", "to": "high", "probability": 0.7, "reward": -1 },
            { "from": "low", "action": "work", "to": "low", "probability": 0.3, "reward": -1 },
            { "from": "high", "action": "wait", "to": "high", "probability": 1.0, "reward": 2 } ] }"#;
        let m = parse_mdp_json(text, "m.json").unwrap();
        let sol = value_iteration(
            m.mdp(),
            &ValueIterationParams {
                epsilon: 1e-9,
                ..Default::default()
            },
        );
        // high: 2 / (1 − 0.9) = 20; low: working pays off.
        assert!((sol.values[1] - 20.0).abs() < 1e-6);
        assert_eq!(sol.policy[0], Some(1));
        assert!(!m.mdp().is_available(1, 1));

        let grid = r#"{ "discount": 1.0, "grid": { "rows": ["...+", ".#.-", "S..."],
            "terminals": { "+": 1.0, "-": -1.0 }, "success_probability": 0.8, "step_reward": -0.04 } }"#;
        let MdpModel::Grid(g, gm) = parse_mdp_json(grid, "g.json").unwrap() else {
            panic!("a grid")
        };
        assert_eq!(g, GridWorld::russell_norvig());
        assert_eq!(gm.mdp.num_states(), 12);
    }

    #[test]
    fn errors_name_the_field_or_the_position() {
        let e = parse_mdp_json("{ \"discount\": 0.9,\n  \"sates\": [] }", "m.json")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("m.json:2:"), "{e}");
        assert!(e.contains("unknown field `sates`"), "{e}");
        let e = parse_mdp_json(
            r#"{ "discount": 0.9, "states": ["a"], "actions": ["go"], "transitions": [ { "from": "a", "action": "go", "to": "b", "probability": 1 } ] }"#,
            "m.json",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("transitions[0].to: unknown state `b`"), "{e}");
        let e = parse_mdp_json(
            r#"{ "discount": 0.9, "states": ["a"], "actions": ["go"], "transitions": [ { "from": "a", "action": "go", "to": "a", "probability": 0.5 } ] }"#,
            "m.json",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("sum to 0.5"), "{e}");
    }

    #[test]
    fn cassandra_text_without_observations() {
        let m = parse_mdp(
            "discount: 0.5 states: 2 actions: 1 T: 0 identity R: 0 : 1 : * : * 1",
            "x.mdp",
        )
        .unwrap();
        let sol = value_iteration(
            m.mdp(),
            &ValueIterationParams {
                epsilon: 1e-10,
                ..Default::default()
            },
        );
        assert!((sol.values[1] - 2.0).abs() < 1e-8);
    }
}

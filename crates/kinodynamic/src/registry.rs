//! The kinodynamic planners by name, for the CLI and the benchmark runner.

use crate::kpiece::{Kpiece, KpieceParams};
use crate::planner::KinoPlanner;
use crate::rrt::{Extension, KinoRrt, KinoRrtParams};
use crate::sst::{Sst, SstCost, SstParams};
use crate::system::ControlSystem;
use piano_cspace::Real;
use piano_cspace::text::quoted;

/// The planners `piano plan --planner NAME` knows for kinodynamic problems, with a line
/// each.
pub const PLANNERS: &[(&str, &str)] = &[
    (
        "kino-rrt",
        "kinodynamic RRT, approach 1: one random control per extension (LaValle & Kuffner 2001; OMPL's control RRT)",
    ),
    (
        "kino-rrt-best",
        "kinodynamic RRT, approach 2: the best of m random controls towards the sample (param controls_tried, default 5)",
    ),
    (
        "kpiece",
        "KPIECE1 (Şucan & Kavraki 2008): interior/exterior cell exploration on a projection grid",
    ),
    (
        "sst",
        "SST (Li, Littlefield & Bekris 2016): Stable Sparse RRT, asymptotically near-optimal",
    ),
];

/// The canonical name of a kinodynamic planner (`kinorrt`, `rrt` for control problems are
/// not accepted: names must be explicit), or `None`.
pub fn canonical_name(name: &str) -> Option<&'static str> {
    match name.to_ascii_lowercase().replace('_', "-").as_str() {
        "kino-rrt" | "kinorrt" => Some("kino-rrt"),
        "kino-rrt-best" | "kinorrtbest" => Some("kino-rrt-best"),
        "kpiece" | "kpiece1" => Some("kpiece"),
        "sst" => Some("sst"),
        _ => None,
    }
}

fn number(planner: &str, key: &str, value: &str) -> Result<Real, String> {
    value
        .trim()
        .parse::<Real>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| {
            format!(
                "planner {planner}: parameter {key} must be a number, got {}",
                quoted(value.trim())
            )
        })
}

/// A number within `[low, high]` (`open_low`: strictly above `low`), the range named in
/// the error.
fn ranged(
    planner: &str,
    key: &str,
    value: &str,
    low: Real,
    open_low: bool,
    high: Real,
) -> Result<Real, String> {
    let x = number(planner, key, value)?;
    let above = if open_low { x > low } else { x >= low };
    if above && x <= high {
        return Ok(x);
    }
    let range = match (open_low, high.is_finite()) {
        (true, true) => format!("in ({low}, {high}]"),
        (false, true) => format!("in [{low}, {high}]"),
        (true, false) => format!("above {low}"),
        (false, false) => format!("at least {low}"),
    };
    Err(format!(
        "planner {planner}: parameter {key} must be a number {range}, got {}",
        quoted(value.trim())
    ))
}

/// A whole number from 1 to `u32::MAX`.
fn count(planner: &str, key: &str, value: &str) -> Result<u32, String> {
    value
        .trim()
        .parse::<u32>()
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| {
            format!(
                "planner {planner}: parameter {key} must be a whole number from 1 to {}, got {}",
                u32::MAX,
                quoted(value.trim())
            )
        })
}

fn unknown(planner: &str, key: &str, known: &[&str]) -> String {
    format!(
        "planner {planner} has no parameter {}; its parameters are: {}",
        quoted(key),
        known.join(", ")
    )
}

/// A planner by name with OMPL's defaults, overridden by `params` (OMPL's names:
/// `goal_bias`, `controls_tried`, `border_fraction`, `selection_radius`,
/// `pruning_radius`, `cost` = `duration` | `distance`, …).
///
/// Ranges: `goal_bias` in `[0, 1]`; `border_fraction`, `good_score_factor`,
/// `bad_score_factor` in `(0, 1]`; `controls_tried` a whole number from 1 to 10 000;
/// `max_close_samples` a whole number ≥ 1; `cells_per_axis` a whole number from 1 to 65 536; `selection_radius`,
/// `pruning_radius` ≥ 0. A value outside its range is an error naming it.
pub fn make_planner<Sys: ControlSystem>(
    name: &str,
    params: &[(String, String)],
) -> Result<Box<dyn KinoPlanner<Sys>>, String> {
    let Some(canonical) = canonical_name(name) else {
        return Err(format!(
            "unknown kinodynamic planner {}; known: {}",
            quoted(name),
            PLANNERS.iter().map(|p| p.0).collect::<Vec<_>>().join(", ")
        ));
    };
    match canonical {
        "kino-rrt" | "kino-rrt-best" => {
            let mut p = KinoRrtParams::default();
            let mut m = if canonical == "kino-rrt-best" { 5 } else { 1 };
            for (k, v) in params {
                match k.as_str() {
                    "goal_bias" => p.goal_bias = ranged(canonical, k, v, 0.0, false, 1.0)?,
                    // Every control is propagated within one iteration, which no
                    // termination condition interrupts: at most 10 000.
                    "controls_tried" | "m" => {
                        m = count(canonical, k, v)?;
                        if m > 10_000 {
                            return Err(format!(
                                "planner {canonical}: parameter {k} must be a whole number from 1 to 10000, got {}",
                                quoted(v.trim())
                            ));
                        }
                    }
                    _ => return Err(unknown(canonical, k, &["goal_bias", "controls_tried"])),
                }
            }
            p.extension = if m == 1 && canonical == "kino-rrt" {
                Extension::RandomControl
            } else {
                Extension::BestOfM(m)
            };
            Ok(Box::new(KinoRrt::<Sys>::new(p)))
        }
        "kpiece" => {
            let mut p = KpieceParams::default();
            for (k, v) in params {
                match k.as_str() {
                    "goal_bias" => p.goal_bias = ranged(canonical, k, v, 0.0, false, 1.0)?,
                    "border_fraction" => {
                        p.border_fraction = ranged(canonical, k, v, 0.0, true, 1.0)?;
                    }
                    "good_score_factor" => {
                        p.good_score_factor = ranged(canonical, k, v, 0.0, true, 1.0)?;
                    }
                    "bad_score_factor" => {
                        p.bad_score_factor = ranged(canonical, k, v, 0.0, true, 1.0)?;
                    }
                    "max_close_samples" => p.max_close_samples = count(canonical, k, v)? as usize,
                    // The grid has cells_per_axis² cells: 2^16 per axis at most.
                    "cells_per_axis" => {
                        p.cells_per_axis = count(canonical, k, v)?;
                        if p.cells_per_axis > 65_536 {
                            return Err(format!(
                                "planner kpiece: parameter cells_per_axis must be a whole number from 1 to 65536, got {}",
                                quoted(v.trim())
                            ));
                        }
                    }
                    _ => {
                        return Err(unknown(
                            canonical,
                            k,
                            &[
                                "goal_bias",
                                "border_fraction",
                                "good_score_factor",
                                "bad_score_factor",
                                "max_close_samples",
                                "cells_per_axis",
                            ],
                        ));
                    }
                }
            }
            Ok(Box::new(Kpiece::<Sys>::new(p)))
        }
        _ => {
            let mut p = SstParams::default();
            for (k, v) in params {
                match k.as_str() {
                    "goal_bias" => p.goal_bias = ranged(canonical, k, v, 0.0, false, 1.0)?,
                    "selection_radius" => {
                        p.selection_radius = ranged(canonical, k, v, 0.0, false, Real::INFINITY)?;
                    }
                    "pruning_radius" => {
                        p.pruning_radius = ranged(canonical, k, v, 0.0, false, Real::INFINITY)?;
                    }
                    "cost" => {
                        p.cost = match v.as_str() {
                            "duration" => SstCost::Duration,
                            "distance" => SstCost::Distance,
                            _ => {
                                return Err(format!(
                                    "planner sst: cost must be duration or distance, got {}",
                                    quoted(v)
                                ));
                            }
                        }
                    }
                    _ => {
                        return Err(unknown(
                            canonical,
                            k,
                            &["goal_bias", "selection_radius", "pruning_radius", "cost"],
                        ));
                    }
                }
            }
            Ok(Box::new(Sst::<Sys>::new(p)))
        }
    }
}

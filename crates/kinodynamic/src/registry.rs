//! The kinodynamic planners by name, for the CLI and the benchmark runner.

use crate::kpiece::{Kpiece, KpieceParams};
use crate::planner::KinoPlanner;
use crate::rrt::{Extension, KinoRrt, KinoRrtParams};
use crate::sst::{Sst, SstCost, SstParams};
use crate::system::ControlSystem;
use piano_cspace::Real;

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
            format!("planner {planner}: parameter {key} must be a number, got {value:?}")
        })
}

fn unknown(planner: &str, key: &str, known: &[&str]) -> String {
    format!(
        "planner {planner} has no parameter {key:?}; its parameters are: {}",
        known.join(", ")
    )
}

/// A planner by name with OMPL's defaults, overridden by `params` (OMPL's names:
/// `goal_bias`, `controls_tried`, `border_fraction`, `selection_radius`,
/// `pruning_radius`, `cost` = `duration` | `distance`, …).
pub fn make_planner<Sys: ControlSystem>(
    name: &str,
    params: &[(String, String)],
) -> Result<Box<dyn KinoPlanner<Sys>>, String> {
    let Some(canonical) = canonical_name(name) else {
        return Err(format!(
            "unknown kinodynamic planner {name:?}; known: {}",
            PLANNERS.iter().map(|p| p.0).collect::<Vec<_>>().join(", ")
        ));
    };
    match canonical {
        "kino-rrt" | "kino-rrt-best" => {
            let mut p = KinoRrtParams::default();
            let mut m = if canonical == "kino-rrt-best" { 5 } else { 1 };
            for (k, v) in params {
                match k.as_str() {
                    "goal_bias" => p.goal_bias = number(canonical, k, v)?,
                    "controls_tried" | "m" => {
                        let x = number(canonical, k, v)?;
                        if !(x >= 1.0 && x.fract() == 0.0) {
                            return Err(format!(
                                "planner {canonical}: {k} must be a whole number ≥ 1, got {v}"
                            ));
                        }
                        m = x as u32;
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
                    "goal_bias" => p.goal_bias = number(canonical, k, v)?,
                    "border_fraction" => p.border_fraction = number(canonical, k, v)?,
                    "good_score_factor" => p.good_score_factor = number(canonical, k, v)?,
                    "bad_score_factor" => p.bad_score_factor = number(canonical, k, v)?,
                    "max_close_samples" => p.max_close_samples = number(canonical, k, v)? as usize,
                    "cells_per_axis" => p.cells_per_axis = number(canonical, k, v)?.max(1.0) as u32,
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
                    "goal_bias" => p.goal_bias = number(canonical, k, v)?,
                    "selection_radius" => p.selection_radius = number(canonical, k, v)?,
                    "pruning_radius" => p.pruning_radius = number(canonical, k, v)?,
                    "cost" => {
                        p.cost = match v.as_str() {
                            "duration" => SstCost::Duration,
                            "distance" => SstCost::Distance,
                            _ => {
                                return Err(format!(
                                    "planner sst: cost must be duration or distance, got {v:?}"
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

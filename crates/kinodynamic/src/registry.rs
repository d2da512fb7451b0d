//! The kinodynamic planners by name, configured from `(key, value)` pairs with OMPL's
//! parameter names, for the CLI and the benchmark runner.
//!
//! The registry has the design of every planner registry of piano
//! ([`piano_sampling::param`]): a table of [`PlannerInfo`] with typed parameter ranges,
//! and errors ([`ParamError`], inside [`KinoError::Param`]) that name the planner, the
//! parameter, the value and the allowed range.
//!
//! ```
//! use piano_kinodynamic::KinematicCar;
//! use piano_kinodynamic::registry::make_planner;
//! let sst = make_planner::<KinematicCar>("SST", &[("pruning_radius".into(), "0.5".into())]);
//! assert_eq!(sst.unwrap().name(), "sst");
//! let e = make_planner::<KinematicCar>("kpiece", &[("border_fraction".into(), "0".into())]);
//! assert_eq!(
//!     e.err().unwrap().to_string(),
//!     "planner kpiece: parameter border_fraction must be a number in (0, 1], got \"0\""
//! );
//! ```

use crate::KinoError;
use crate::kpiece::{Kpiece, KpieceParams};
use crate::planner::KinoPlanner;
use crate::rrt::{Extension, KinoRrt, KinoRrtParams};
use crate::sst::{Sst, SstCost, SstParams};
use crate::system::ControlSystem;
use piano_cspace::Real;
use piano_sampling::param::{COUNT, PROBABILITY, find_planner, unknown_planner};
pub use piano_sampling::param::{ParamDef, ParamError, ParamRange, ParamValue, PlannerInfo};

const GOAL_BIAS: ParamDef = ParamDef::new(
    "goal_bias",
    PROBABILITY,
    "the probability of steering towards the goal (default 0.05)",
);

/// Every control is propagated within one iteration, which no termination condition
/// interrupts: at most 10 000.
const CONTROLS_TRIED: ParamRange = ParamRange::Whole {
    min: 1,
    max: 10_000,
};

/// A factor in `(0, 1]`.
const FRACTION: ParamRange = ParamRange::Interval {
    low: 0.0,
    low_open: true,
    high: 1.0,
};

/// A radius `≥ 0`.
const RADIUS: ParamRange = ParamRange::Interval {
    low: 0.0,
    low_open: false,
    high: Real::INFINITY,
};

/// The planners `piano plan --planner NAME` knows for kinodynamic problems. Names must
/// be explicit: `rrt` names the geometric RRT, not the control one.
pub const PLANNERS: &[PlannerInfo] = &[
    PlannerInfo {
        name: "kino-rrt",
        ompl: "rrt",
        aliases: &[],
        doc: "kinodynamic RRT, approach 1: one random control per extension (LaValle & Kuffner 2001; OMPL's control RRT)",
        params: &[
            GOAL_BIAS,
            ParamDef::new(
                "controls_tried",
                CONTROLS_TRIED,
                "random controls tried per extension, the best kept (default 1)",
            )
            .with_aliases(&["m"]),
        ],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "kino-rrt-best",
        ompl: "rrt",
        aliases: &[],
        doc: "kinodynamic RRT, approach 2: the best of m random controls towards the sample (param controls_tried, default 5)",
        params: &[
            GOAL_BIAS,
            ParamDef::new(
                "controls_tried",
                CONTROLS_TRIED,
                "random controls tried per extension, the best kept (default 5)",
            )
            .with_aliases(&["m"]),
        ],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "kpiece",
        ompl: "kpiece",
        aliases: &["kpiece1"],
        doc: "KPIECE1 (Şucan & Kavraki 2008): interior/exterior cell exploration on a projection grid",
        params: &[
            ParamDef::new(
                "goal_bias",
                PROBABILITY,
                "the probability of expanding one of the motions closest to the goal (default 0.05)",
            ),
            ParamDef::new(
                "border_fraction",
                FRACTION,
                "the least probability of expanding an exterior cell (default 0.8)",
            ),
            ParamDef::new(
                "good_score_factor",
                FRACTION,
                "score factor after a successful expansion (default 0.9)",
            ),
            ParamDef::new(
                "bad_score_factor",
                FRACTION,
                "score factor after a failed expansion (default 0.45)",
            ),
            ParamDef::new(
                "max_close_samples",
                COUNT,
                "goal-nearest motions remembered for goal biasing (default 30)",
            ),
            // The grid has cells_per_axis² cells: 2^16 per axis at most.
            ParamDef::new(
                "cells_per_axis",
                ParamRange::Whole {
                    min: 1,
                    max: 65_536,
                },
                "grid cells per axis of the projection's bounds (default 20)",
            ),
        ],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "sst",
        ompl: "sst",
        aliases: &[],
        doc: "SST (Li, Littlefield & Bekris 2016): Stable Sparse RRT, asymptotically near-optimal",
        params: &[
            GOAL_BIAS,
            ParamDef::new(
                "selection_radius",
                RADIUS,
                "δ_BN: nodes within this distance of the target compete on cost (default 0.2)",
            ),
            ParamDef::new(
                "pruning_radius",
                RADIUS,
                "δ_s: the radius of a witness's neighbourhood (default 0.1)",
            ),
            ParamDef::new(
                "cost",
                ParamRange::Choice(&["duration", "distance"]),
                "the objective (default duration)",
            ),
        ],
        uses_valid_sampler: false,
    },
];

/// The kinodynamic planner named `name` (`KPIECE1`, `kino_rrt`), or `None`.
pub fn find(name: &str) -> Option<&'static PlannerInfo> {
    find_planner(PLANNERS, name)
}

/// The canonical name of a kinodynamic planner (`kinorrt` → `kino-rrt`; `rrt` for
/// control problems is not accepted: names must be explicit), or `None`.
pub fn canonical_name(name: &str) -> Option<&'static str> {
    find(name).map(|p| p.name)
}

/// The OMPL control planner a planner corresponds to, as the OMPL harness names it
/// (`kino-rrt` → `rrt`); `None` for `kino-rrt-best`, which OMPL does not have, and for
/// unknown names.
pub fn ompl_name(name: &str) -> Option<&'static str> {
    find(name)
        .filter(|p| p.name != "kino-rrt-best")
        .map(|p| p.ompl)
}

/// Sets `field` to the value given, if one was.
fn set<T>(field: &mut T, given: Option<T>) {
    if let Some(v) = given {
        *field = v;
    }
}

/// A planner by name (see [`PLANNERS`]) with OMPL's defaults, overridden by `params`
/// (OMPL's names: `goal_bias`, `controls_tried`, `border_fraction`,
/// `selection_radius`, `pruning_radius`, `cost` = `duration` | `distance`, …; the ranges
/// are in each [`PlannerInfo::params`]).
///
/// # Errors
/// [`KinoError::Param`] with [`ParamError::UnknownPlanner`],
/// [`ParamError::UnknownParameter`] or [`ParamError::BadValue`] (naming the planner, the
/// parameter, the value and its range).
pub fn make_planner<Sys: ControlSystem>(
    name: &str,
    params: &[(String, String)],
) -> Result<Box<dyn KinoPlanner<Sys>>, KinoError> {
    let info = find(name).ok_or_else(|| unknown_planner("kinodynamic", PLANNERS, name))?;
    let v = info.read(params)?;
    let goal_bias = v.real("goal_bias");
    Ok(match info.name {
        "kino-rrt" | "kino-rrt-best" => {
            let best = info.name == "kino-rrt-best";
            let m = v
                .whole("controls_tried")
                .map_or(if best { 5 } else { 1 }, |m| {
                    u32::try_from(m).unwrap_or(u32::MAX)
                });
            let mut p = KinoRrtParams {
                extension: if m == 1 && !best {
                    Extension::RandomControl
                } else {
                    Extension::BestOfM(m)
                },
                ..KinoRrtParams::default()
            };
            set(&mut p.goal_bias, goal_bias);
            Box::new(KinoRrt::<Sys>::new(p))
        }
        "kpiece" => {
            let mut p = KpieceParams::default();
            set(&mut p.goal_bias, goal_bias);
            set(&mut p.border_fraction, v.real("border_fraction"));
            set(&mut p.good_score_factor, v.real("good_score_factor"));
            set(&mut p.bad_score_factor, v.real("bad_score_factor"));
            set(&mut p.max_close_samples, v.count("max_close_samples"));
            if let Some(n) = v.whole("cells_per_axis") {
                p.cells_per_axis = u32::try_from(n).unwrap_or(u32::MAX);
            }
            Box::new(Kpiece::<Sys>::new(p))
        }
        _ => {
            let mut p = SstParams::default();
            set(&mut p.goal_bias, goal_bias);
            set(&mut p.selection_radius, v.real("selection_radius"));
            set(&mut p.pruning_radius, v.real("pruning_radius"));
            if let Some(w) = v.word("cost") {
                p.cost = if w == "distance" {
                    SstCost::Distance
                } else {
                    SstCost::Duration
                };
            }
            Box::new(Sst::<Sys>::new(p))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::KinematicCar;

    fn one(k: &str, v: &str) -> Vec<(String, String)> {
        vec![(k.to_string(), v.to_string())]
    }

    #[test]
    fn names_are_explicit() {
        assert_eq!(canonical_name("KPIECE1"), Some("kpiece"));
        assert_eq!(canonical_name("kino_rrt_best"), Some("kino-rrt-best"));
        assert_eq!(canonical_name("rrt"), None);
        assert_eq!(ompl_name("kino-rrt"), Some("rrt"));
        assert_eq!(ompl_name("kino-rrt-best"), None);
        let e = make_planner::<KinematicCar>("rrt", &[]).err().unwrap();
        assert!(matches!(
            e,
            KinoError::Param(ParamError::UnknownPlanner {
                family: "kinodynamic",
                ..
            })
        ));
    }

    #[test]
    fn values_outside_their_range_are_typed_errors() {
        for (planner, k, v, range) in [
            ("sst", "goal_bias", "2", PROBABILITY),
            ("sst", "pruning_radius", "-1", RADIUS),
            ("kpiece", "good_score_factor", "0", FRACTION),
            (
                "kpiece",
                "cells_per_axis",
                "65537",
                ParamRange::Whole {
                    min: 1,
                    max: 65_536,
                },
            ),
            (
                "kino-rrt-best",
                "controls_tried",
                "4294967295",
                CONTROLS_TRIED,
            ),
        ] {
            let e = make_planner::<KinematicCar>(planner, &one(k, v)).err();
            assert_eq!(
                e,
                Some(KinoError::Param(ParamError::BadValue {
                    planner,
                    key: k,
                    value: format!("{v:?}"),
                    range
                })),
                "{planner} {k}={v}"
            );
        }
        let e = make_planner::<KinematicCar>("kino-rrt", &one("m", "0"))
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("controls_tried") && e.contains("from 1 to 10000"),
            "{e}"
        );
        assert!(make_planner::<KinematicCar>("sst", &one("cost", "distance")).is_ok());
        assert!(matches!(
            make_planner::<KinematicCar>("sst", &one("range", "1")).err(),
            Some(KinoError::Param(ParamError::UnknownParameter { .. }))
        ));
    }
}

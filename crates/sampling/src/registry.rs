//! The planners of this crate by name, configured from `(key, value)` pairs with OMPL's
//! parameter names and checked against each parameter's allowed range.
//!
//! Every user of the registry (the CLI, the benchmark runner) gets the same checks: a
//! value outside its range is an error naming the planner, the parameter and the range,
//! never silently replaced by a default or clamped.
//!
//! ```
//! use piano_cspace::RealVectorSpace;
//! use piano_sampling::registry::make_planner;
//! let ok = make_planner::<RealVectorSpace<2>>("rrt", &[("goal_bias".into(), "0.1".into())], None);
//! assert!(ok.is_ok());
//! let e = make_planner::<RealVectorSpace<2>>("rrt", &[("goal_bias".into(), "2".into())], None);
//! assert!(e.err().unwrap().to_string().contains("a number in [0, 1]"));
//! ```

use crate::nn::default_nearest;
use crate::param::{COUNT, PROBABILITY, find_planner, sampler_planners, unknown_planner};
pub use crate::param::{ParamDef, ParamError, ParamRange, ParamValue, PlannerInfo};
use crate::sampler::{SAMPLER_NAMES, Sampler, UniformSampler, UniformValidSampler};
use crate::{
    BiEst, Est, EstParams, EstWeight, LazyPrm, Planner, Prm, PrmParams, Rrt, RrtConnect,
    RrtConnectParams, RrtParams, SamplingError,
};
use piano_cspace::StateSpace;
use piano_cspace::text::quoted;

const RANGE: ParamDef = ParamDef::new(
    "range",
    ParamRange::Positive,
    "the longest motion added in one step (default 0.2 × the space's maximum extent)",
);
const GOAL_BIAS: ParamDef = ParamDef::new(
    "goal_bias",
    PROBABILITY,
    "the probability of steering towards the goal (default 0.05)",
);
const INTERMEDIATE: ParamDef = ParamDef::new(
    "intermediate_states",
    ParamRange::Ignored,
    "OMPL.app's flag; piano keeps no intermediate states",
);
const EST_PARAMS: &[ParamDef] = &[
    RANGE,
    GOAL_BIAS,
    ParamDef::new(
        "weight",
        ParamRange::Choice(&["neighbours", "neighbors", "degree"]),
        "the vertex weighting (default neighbours)",
    ),
];
const PRM_PARAMS: &[ParamDef] = &[
    ParamDef::new(
        "max_nearest_neighbors",
        COUNT,
        "connect each milestone to this many nearest ones (default 10)",
    ),
    ParamDef::new(
        "connection_radius",
        ParamRange::Positive,
        "connect to every milestone within this distance instead",
    ),
    ParamDef::new(
        "range",
        ParamRange::Positive,
        "step of the expansion's bounce walks (default 0.2 × maximum extent)",
    ),
];

/// The planners of this crate, with their names, OMPL spellings and parameters.
pub const PLANNERS: &[PlannerInfo] = &[
    PlannerInfo {
        name: "rrt-connect",
        ompl: "rrtconnect",
        aliases: &[],
        doc: "RRT-Connect (Kuffner & LaValle 2000): two trees, EXTEND/CONNECT",
        params: &[RANGE, INTERMEDIATE],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "rrt",
        ompl: "rrt",
        aliases: &[],
        doc: "RRT (LaValle 1998) with goal bias",
        params: &[RANGE, GOAL_BIAS, INTERMEDIATE],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "est",
        ompl: "est",
        aliases: &[],
        doc: "EST (Hsu, Latombe & Motwani 1997): weighted expansion of a tree",
        params: EST_PARAMS,
        uses_valid_sampler: true,
    },
    PlannerInfo {
        name: "biest",
        ompl: "biest",
        aliases: &[],
        doc: "bidirectional EST",
        params: EST_PARAMS,
        uses_valid_sampler: true,
    },
    PlannerInfo {
        name: "prm",
        ompl: "prm",
        aliases: &[],
        doc: "PRM (Kavraki et al. 1996): multi-query roadmap, k-nearest connection",
        params: PRM_PARAMS,
        uses_valid_sampler: true,
    },
    PlannerInfo {
        name: "lazy-prm",
        ompl: "lazyprm",
        aliases: &[],
        doc: "Lazy PRM (Bohlin & Kavraki 2000): collision checks only on candidate paths",
        params: PRM_PARAMS,
        uses_valid_sampler: true,
    },
];

/// The planner of this crate named `name` in piano's or OMPL.app's spelling
/// (`RRTConnect`, `rrt_connect`).
pub fn find(name: &str) -> Option<&'static PlannerInfo> {
    find_planner(PLANNERS, name)
}

/// The parameters of a planner of [`PLANNERS`] (`None` for another name).
pub fn params(planner: &str) -> Option<&'static [ParamDef]> {
    find(planner).map(|p| p.params)
}

/// The canonical name of a planner of this crate in piano's or OMPL.app's spelling
/// (`RRTConnect` → `rrt-connect`), `None` for other planners.
pub fn canonical_name(name: &str) -> Option<&'static str> {
    find(name).map(|p| p.name)
}

/// Whether a planner of this crate draws states through a valid-state sampler (PRM, Lazy
/// PRM, EST, BiEST), so that a sampler passed to [`make_planner`] has an effect.
pub fn uses_valid_sampler(name: &str) -> bool {
    find(name).is_some_and(|p| p.uses_valid_sampler)
}

/// The planner `name` (see [`PLANNERS`]; OMPL.app spellings accepted) with OMPL's
/// defaults, overridden by `params`. `sampler` replaces the valid-state sampler of the
/// planners that use one ([`uses_valid_sampler`]; default: uniform valid states for PRM,
/// uniform states for the others).
///
/// # Errors
/// [`SamplingError::Param`] with [`ParamError::UnknownPlanner`],
/// [`ParamError::UnknownParameter`], [`ParamError::BadValue`] (naming the parameter and
/// its range), or [`ParamError::SamplerIgnored`] when a sampler is given to a planner
/// that draws its own samples (RRT-Connect, RRT).
pub fn make_planner<S: StateSpace + 'static>(
    name: &str,
    params: &[(String, String)],
    sampler: Option<Box<dyn Sampler<S>>>,
) -> Result<Box<dyn Planner<S>>, SamplingError> {
    let info = find(name).ok_or_else(|| unknown_planner("sampling-based", PLANNERS, name))?;
    if sampler.is_some()
        && let Some(e) = info.refuse_sampler(&sampler_planners(PLANNERS))
    {
        return Err(e.into());
    }
    // Every pair checked against its definition first, then applied.
    let values = info.read(params)?;
    let range = values.real("range");
    Ok(match info.name {
        "rrt-connect" => Box::new(RrtConnect::<S>::new(RrtConnectParams { range })),
        "rrt" => {
            let mut q = RrtParams {
                range,
                ..RrtParams::default()
            };
            if let Some(b) = values.real("goal_bias") {
                q.goal_bias = b;
            }
            Box::new(Rrt::<S>::new(q))
        }
        "est" | "biest" => {
            let mut q = EstParams {
                range,
                ..EstParams::default()
            };
            if let Some(b) = values.real("goal_bias") {
                q.goal_bias = b;
            }
            if let Some(w) = values.word("weight") {
                q.weight = if w == "degree" {
                    EstWeight::Degree
                } else {
                    EstWeight::Neighbours
                };
            }
            let s = sampler.unwrap_or_else(|| Box::new(UniformSampler));
            if info.name == "est" {
                Box::new(Est::<S>::with_parts(q, s, default_nearest::<S>()))
            } else {
                Box::new(BiEst::<S>::with_parts(q, s, default_nearest::<S>))
            }
        }
        _ => {
            let mut q = PrmParams {
                range,
                connection_radius: values.real("connection_radius"),
                ..PrmParams::default()
            };
            if let Some(n) = values.count("max_nearest_neighbors") {
                q.max_nearest_neighbors = n;
            }
            if info.name == "prm" {
                let s = sampler.unwrap_or_else(|| Box::new(UniformValidSampler::default()));
                Box::new(Prm::<S>::with_parts(q, s, default_nearest::<S>()))
            } else {
                let s = sampler.unwrap_or_else(|| Box::new(UniformSampler));
                Box::new(LazyPrm::<S>::with_parts(q, s, default_nearest::<S>()))
            }
        }
    })
}

/// The valid-state sampler of this name (see [`SAMPLER_NAMES`]).
///
/// # Errors
/// [`SamplingError::UnknownSampler`] naming the known samplers.
pub fn sampler_by_name<S: StateSpace + 'static>(
    name: &str,
) -> Result<Box<dyn Sampler<S>>, SamplingError> {
    crate::sampler::valid_sampler_by_name::<S>(name).ok_or_else(|| SamplingError::UnknownSampler {
        name: quoted(name),
        known: SAMPLER_NAMES.join(", "),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::RealVectorSpace;

    type R2 = RealVectorSpace<2>;

    fn p(k: &str, v: &str) -> Vec<(String, String)> {
        vec![(k.to_string(), v.to_string())]
    }

    /// Issue 11: `range=-1`, `range=0` and `goal_bias=2` were accepted and silently
    /// replaced by the defaults.
    #[test]
    fn out_of_range_parameters_are_refused_with_their_range() {
        for (planner, k, v, range) in [
            ("rrt-connect", "range", "-1", "a positive number"),
            ("rrt-connect", "range", "0", "a positive number"),
            ("rrt", "goal_bias", "2", "a number in [0, 1]"),
            ("est", "goal_bias", "-0.1", "a number in [0, 1]"),
            ("prm", "max_nearest_neighbors", "-3", "a whole number"),
            ("prm", "max_nearest_neighbors", "2.5", "a whole number"),
            ("prm", "connection_radius", "inf", "a positive number"),
            ("biest", "weight", "heavy", "one of neighbours"),
        ] {
            let e = make_planner::<R2>(planner, &p(k, v), None)
                .err()
                .unwrap_or_else(|| panic!("{planner} {k}={v} accepted"))
                .to_string();
            assert!(
                e.contains(planner) && e.contains(k) && e.contains(range),
                "{e}"
            );
        }
        assert!(make_planner::<R2>("rrt", &p("goal_bias", "1"), None).is_ok());
        assert!(make_planner::<R2>("rrt", &p("intermediate_states", "1"), None).is_ok());
    }

    #[test]
    fn a_sampler_for_a_planner_that_ignores_it_is_refused() {
        let s = || Some(sampler_by_name::<R2>("gaussian").unwrap());
        let e = make_planner::<R2>("rrt-connect", &[], s()).err().unwrap();
        assert_eq!(
            e,
            SamplingError::Param(ParamError::SamplerIgnored {
                planner: "rrt-connect",
                applies_to: vec!["est", "biest", "prm", "lazy-prm"],
            })
        );
        assert!(make_planner::<R2>("prm", &[], s()).is_ok());
        assert!(sampler_by_name::<R2>("nope").is_err());
    }

    #[test]
    fn names_and_tokens_are_capped() {
        let long = "x".repeat(100_000);
        let e = make_planner::<R2>("rrt", &p("range", &long), None)
            .err()
            .unwrap()
            .to_string();
        assert!(e.len() < 300, "{}", e.len());
        let e = make_planner::<R2>(&long, &[], None)
            .err()
            .unwrap()
            .to_string();
        assert!(e.len() < 400, "{}", e.len());
    }
}

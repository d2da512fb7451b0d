//! Planners by name, for the CLI and the benchmark runner.

use piano_cspace::{Real, StateSpace};
use piano_sampling::nn::default_nearest;
use piano_sampling::sampler::{
    SAMPLER_NAMES, Sampler, UniformSampler, UniformValidSampler, valid_sampler_by_name,
};
use piano_sampling::{
    BiEst, Est, EstParams, EstWeight, LazyPrm, Planner, Prm, PrmParams, Rrt, RrtConnect,
    RrtConnectParams, RrtParams,
};

/// The geometric planners `piano plan --planner NAME` knows, with a line each.
pub const GEOMETRIC_PLANNERS: &[(&str, &str)] = &[
    (
        "rrt-connect",
        "RRT-Connect (Kuffner & LaValle 2000): two trees, EXTEND/CONNECT",
    ),
    ("rrt", "RRT (LaValle 1998) with goal bias"),
    (
        "est",
        "EST (Hsu, Latombe & Motwani 1997): weighted expansion of a tree",
    ),
    ("biest", "bidirectional EST"),
    (
        "prm",
        "PRM (Kavraki et al. 1996): multi-query roadmap, k-nearest connection",
    ),
    (
        "lazy-prm",
        "Lazy PRM (Bohlin & Kavraki 2000): collision checks only on candidate paths",
    ),
    // The asymptotically optimal planners of piano-optimal.
    ("rrt-star", piano_optimal::registry::PLANNERS[0].1),
    ("informed-rrt-star", piano_optimal::registry::PLANNERS[1].1),
    ("prm-star", piano_optimal::registry::PLANNERS[2].1),
    ("bit-star", piano_optimal::registry::PLANNERS[3].1),
    ("fmt-star", piano_optimal::registry::PLANNERS[4].1),
];

/// The canonical name of a planner given in piano's or OMPL.app's spelling
/// (`rrtconnect` → `rrt-connect`).
pub fn canonical_name(name: &str) -> String {
    if let Some(optimal) = piano_optimal::registry::canonical_name(name) {
        return optimal.into();
    }
    match name.to_ascii_lowercase().as_str() {
        "rrtconnect" | "rrt-connect" | "rrt_connect" => "rrt-connect".into(),
        "lazyprm" | "lazy-prm" | "lazy_prm" => "lazy-prm".into(),
        other => other.to_string(),
    }
}

/// The OMPL.app spelling of a planner name (`rrt-connect` → `rrtconnect`), used to look
/// up a cfg's `[planner]` settings.
pub fn ompl_name(name: &str) -> String {
    if let Some(optimal) = piano_optimal::registry::ompl_name(name) {
        return optimal.into();
    }
    canonical_name(name).replace('-', "")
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

/// How a planner is configured beyond its parameters.
#[derive(Clone, Debug, Default)]
pub struct PlannerSetup {
    /// Parameters by OMPL name (`("range", "10")`).
    pub params: Vec<(String, String)>,
    /// The valid-state sampler (OMPL.app's `problem.sampler`) for the planners that draw
    /// valid states (PRM, Lazy PRM, EST, BiEST); `None`: uniform.
    pub sampler: Option<String>,
}

/// A planner by name with its default (OMPL) parameters, overridden by `setup`.
pub fn make_planner<S: StateSpace + 'static>(
    name: &str,
    params: &[(String, String)],
) -> Result<Box<dyn Planner<S>>, String> {
    make_planner_with(
        name,
        &PlannerSetup {
            params: params.to_vec(),
            sampler: None,
        },
    )
}

/// A planner by name, configured by `setup`.
pub fn make_planner_with<S: StateSpace + 'static>(
    name: &str,
    setup: &PlannerSetup,
) -> Result<Box<dyn Planner<S>>, String> {
    let canonical = canonical_name(name);
    let sampler = |default_valid: bool| -> Result<Box<dyn Sampler<S>>, String> {
        match &setup.sampler {
            None if default_valid => Ok(Box::new(UniformValidSampler::default())),
            None => Ok(Box::new(UniformSampler)),
            Some(n) => valid_sampler_by_name::<S>(n).ok_or_else(|| {
                format!(
                    "unknown sampler {n:?}; known samplers: {}",
                    SAMPLER_NAMES.join(", ")
                )
            }),
        }
    };
    let p = &setup.params;
    match canonical.as_str() {
        "rrt-connect" => {
            let mut q = RrtConnectParams::default();
            for (k, v) in p {
                match k.as_str() {
                    "range" => q.range = Some(number(&canonical, k, v)?),
                    "intermediate_states" => {}
                    _ => return Err(unknown(&canonical, k, &["range"])),
                }
            }
            Ok(Box::new(RrtConnect::<S>::new(q)))
        }
        "rrt" => {
            let mut q = RrtParams::default();
            for (k, v) in p {
                match k.as_str() {
                    "range" => q.range = Some(number(&canonical, k, v)?),
                    "goal_bias" => q.goal_bias = number(&canonical, k, v)?,
                    "intermediate_states" => {}
                    _ => return Err(unknown(&canonical, k, &["range", "goal_bias"])),
                }
            }
            Ok(Box::new(Rrt::<S>::new(q)))
        }
        "est" | "biest" => {
            let mut q = EstParams::default();
            for (k, v) in p {
                match k.as_str() {
                    "range" => q.range = Some(number(&canonical, k, v)?),
                    "goal_bias" => q.goal_bias = number(&canonical, k, v)?,
                    "weight" => {
                        q.weight = match v.as_str() {
                            "neighbours" | "neighbors" => EstWeight::Neighbours,
                            "degree" => EstWeight::Degree,
                            _ => {
                                return Err(format!(
                                    "planner {canonical}: weight must be neighbours or degree, got {v:?}"
                                ));
                            }
                        }
                    }
                    _ => return Err(unknown(&canonical, k, &["range", "goal_bias", "weight"])),
                }
            }
            let s = sampler(false)?;
            if canonical == "est" {
                Ok(Box::new(Est::<S>::with_parts(q, s, default_nearest::<S>())))
            } else {
                Ok(Box::new(BiEst::<S>::with_parts(q, s, default_nearest::<S>)))
            }
        }
        "prm" | "lazy-prm" => {
            let mut q = PrmParams::default();
            for (k, v) in p {
                match k.as_str() {
                    "max_nearest_neighbors" => {
                        q.max_nearest_neighbors = number(&canonical, k, v)? as usize;
                    }
                    "connection_radius" => q.connection_radius = Some(number(&canonical, k, v)?),
                    "range" => q.range = Some(number(&canonical, k, v)?),
                    _ => {
                        return Err(unknown(
                            &canonical,
                            k,
                            &["max_nearest_neighbors", "connection_radius", "range"],
                        ));
                    }
                }
            }
            if canonical == "prm" {
                Ok(Box::new(Prm::<S>::with_parts(
                    q,
                    sampler(true)?,
                    default_nearest::<S>(),
                )))
            } else {
                Ok(Box::new(LazyPrm::<S>::with_parts(
                    q,
                    sampler(false)?,
                    default_nearest::<S>(),
                )))
            }
        }
        optimal if piano_optimal::registry::canonical_name(optimal).is_some() => {
            let valid = match &setup.sampler {
                Some(_) => Some(sampler(true)?),
                None => None,
            };
            piano_optimal::registry::make_planner::<S>(optimal, p, valid).map_err(|e| e.to_string())
        }
        other => Err(format!(
            "unknown planner {other:?}; known planners: {}",
            GEOMETRIC_PLANNERS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

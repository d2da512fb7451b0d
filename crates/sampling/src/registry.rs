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
use crate::sampler::{SAMPLER_NAMES, Sampler, UniformSampler, UniformValidSampler};
use crate::{
    BiEst, Est, EstParams, EstWeight, LazyPrm, Planner, Prm, PrmParams, Rrt, RrtConnect,
    RrtConnectParams, RrtParams, SamplingError,
};
use piano_cspace::text::quoted;
use piano_cspace::{Real, StateSpace};

/// The planners of this crate: name and a line each.
pub const PLANNERS: &[(&str, &str)] = &[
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
];

/// What values a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamRange {
    /// A finite number `> 0` (lengths, radii).
    Positive,
    /// A probability: a number in `[0, 1]`.
    Probability,
    /// A whole number `≥ 1`, at most `u32::MAX`.
    Count,
    /// One of these words.
    Choice(&'static [&'static str]),
    /// Accepted for OMPL.app compatibility and ignored (its effect is built in).
    Ignored,
}

impl ParamRange {
    /// The range in words, as error messages state it.
    pub fn describe(&self) -> String {
        match self {
            ParamRange::Positive => "a positive number".into(),
            ParamRange::Probability => "a number in [0, 1]".into(),
            ParamRange::Count => format!("a whole number from 1 to {}", u32::MAX),
            ParamRange::Choice(words) => format!("one of {}", words.join(", ")),
            ParamRange::Ignored => "anything (ignored)".into(),
        }
    }
}

/// One parameter of a planner: OMPL's name, its range, what it does.
#[derive(Clone, Copy, Debug)]
pub struct ParamDef {
    /// The name (OMPL's).
    pub name: &'static str,
    /// The allowed values.
    pub range: ParamRange,
    /// What it does and its default.
    pub doc: &'static str,
}

const RANGE: ParamDef = ParamDef {
    name: "range",
    range: ParamRange::Positive,
    doc: "the longest motion added in one step (default 0.2 × the space's maximum extent)",
};
const GOAL_BIAS: ParamDef = ParamDef {
    name: "goal_bias",
    range: ParamRange::Probability,
    doc: "the probability of steering towards the goal (default 0.05)",
};
const INTERMEDIATE: ParamDef = ParamDef {
    name: "intermediate_states",
    range: ParamRange::Ignored,
    doc: "OMPL.app's flag; piano keeps no intermediate states",
};

/// The parameters of a planner of [`PLANNERS`] (`None` for another name).
pub fn params(planner: &str) -> Option<&'static [ParamDef]> {
    Some(match canonical_name(planner)? {
        "rrt-connect" => &[RANGE, INTERMEDIATE],
        "rrt" => &[RANGE, GOAL_BIAS, INTERMEDIATE],
        "est" | "biest" => &[
            RANGE,
            GOAL_BIAS,
            ParamDef {
                name: "weight",
                range: ParamRange::Choice(&["neighbours", "neighbors", "degree"]),
                doc: "the vertex weighting (default neighbours)",
            },
        ],
        _ => &[
            ParamDef {
                name: "max_nearest_neighbors",
                range: ParamRange::Count,
                doc: "connect each milestone to this many nearest ones (default 10)",
            },
            ParamDef {
                name: "connection_radius",
                range: ParamRange::Positive,
                doc: "connect to every milestone within this distance instead",
            },
            ParamDef {
                name: "range",
                range: ParamRange::Positive,
                doc: "step of the expansion's bounce walks (default 0.2 × maximum extent)",
            },
        ],
    })
}

/// The canonical name of a planner of this crate in piano's or OMPL.app's spelling
/// (`RRTConnect` → `rrt-connect`), `None` for other planners.
pub fn canonical_name(name: &str) -> Option<&'static str> {
    Some(match name.to_ascii_lowercase().replace('_', "-").as_str() {
        "rrtconnect" | "rrt-connect" => "rrt-connect",
        "rrt" => "rrt",
        "est" => "est",
        "biest" => "biest",
        "prm" => "prm",
        "lazyprm" | "lazy-prm" => "lazy-prm",
        _ => return None,
    })
}

/// Whether a planner of this crate draws states through a valid-state sampler (PRM, Lazy
/// PRM, EST, BiEST), so that a sampler passed to [`make_planner`] has an effect.
pub fn uses_valid_sampler(name: &str) -> bool {
    matches!(
        canonical_name(name),
        Some("est" | "biest" | "prm" | "lazy-prm")
    )
}

/// A parameter's value checked against its range.
enum Value {
    Real(Real),
    Count(u32),
    Word(String),
    None,
}

fn read(planner: &'static str, def: &ParamDef, value: &str) -> Result<Value, SamplingError> {
    let bad = || SamplingError::BadParameter {
        planner: planner.to_string(),
        key: def.name.to_string(),
        value: quoted(value.trim()),
        expected: def.range.describe(),
    };
    let v = value.trim();
    match def.range {
        ParamRange::Positive => v
            .parse::<Real>()
            .ok()
            .filter(|x| x.is_finite() && *x > 0.0)
            .map(Value::Real)
            .ok_or_else(bad),
        ParamRange::Probability => v
            .parse::<Real>()
            .ok()
            .filter(|x| (0.0..=1.0).contains(x))
            .map(Value::Real)
            .ok_or_else(bad),
        ParamRange::Count => v
            .parse::<u32>()
            .ok()
            .filter(|&n| n >= 1)
            .map(Value::Count)
            .ok_or_else(bad),
        ParamRange::Choice(words) => words
            .contains(&v)
            .then(|| Value::Word(v.to_string()))
            .ok_or_else(bad),
        ParamRange::Ignored => Ok(Value::None),
    }
}

/// The planner `name` (see [`PLANNERS`]; OMPL.app spellings accepted) with OMPL's
/// defaults, overridden by `params`. `sampler` replaces the valid-state sampler of the
/// planners that use one ([`uses_valid_sampler`]; default: uniform valid states for PRM,
/// uniform states for the others).
///
/// # Errors
/// [`SamplingError::UnknownPlanner`], [`SamplingError::UnknownParameter`],
/// [`SamplingError::BadParameter`] (naming the parameter and its range), or
/// [`SamplingError::SamplerIgnored`] when a sampler is given to a planner that draws its
/// own samples (RRT-Connect, RRT).
pub fn make_planner<S: StateSpace + 'static>(
    name: &str,
    params: &[(String, String)],
    sampler: Option<Box<dyn Sampler<S>>>,
) -> Result<Box<dyn Planner<S>>, SamplingError> {
    let Some(canonical) = canonical_name(name) else {
        return Err(SamplingError::UnknownPlanner {
            name: quoted(name),
            known: PLANNERS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        });
    };
    let defs = self::params(canonical).expect("a planner of this crate");
    if sampler.is_some() && !uses_valid_sampler(canonical) {
        return Err(SamplingError::SamplerIgnored {
            planner: canonical.to_string(),
        });
    }
    // Every pair checked against its definition first, then applied.
    let mut values = Vec::with_capacity(params.len());
    for (k, v) in params {
        let Some(def) = defs.iter().find(|d| d.name == k.trim()) else {
            return Err(SamplingError::UnknownParameter {
                planner: canonical.to_string(),
                key: quoted(k),
                known: defs.iter().map(|d| d.name).collect::<Vec<_>>().join(", "),
            });
        };
        values.push((def.name, read(canonical, def, v)?));
    }
    let real = |v: &Value| match v {
        Value::Real(x) => *x,
        _ => unreachable!("checked by read"),
    };
    match canonical {
        "rrt-connect" => {
            let mut q = RrtConnectParams::default();
            for (k, v) in &values {
                if *k == "range" {
                    q.range = Some(real(v));
                }
            }
            Ok(Box::new(RrtConnect::<S>::new(q)))
        }
        "rrt" => {
            let mut q = RrtParams::default();
            for (k, v) in &values {
                match *k {
                    "range" => q.range = Some(real(v)),
                    "goal_bias" => q.goal_bias = real(v),
                    _ => {}
                }
            }
            Ok(Box::new(Rrt::<S>::new(q)))
        }
        "est" | "biest" => {
            let mut q = EstParams::default();
            for (k, v) in &values {
                match (*k, v) {
                    ("range", v) => q.range = Some(real(v)),
                    ("goal_bias", v) => q.goal_bias = real(v),
                    ("weight", Value::Word(w)) => {
                        q.weight = if w == "degree" {
                            EstWeight::Degree
                        } else {
                            EstWeight::Neighbours
                        };
                    }
                    _ => {}
                }
            }
            let s = sampler.unwrap_or_else(|| Box::new(UniformSampler));
            if canonical == "est" {
                Ok(Box::new(Est::<S>::with_parts(q, s, default_nearest::<S>())))
            } else {
                Ok(Box::new(BiEst::<S>::with_parts(q, s, default_nearest::<S>)))
            }
        }
        _ => {
            let mut q = PrmParams::default();
            for (k, v) in &values {
                match (*k, v) {
                    ("max_nearest_neighbors", Value::Count(n)) => {
                        q.max_nearest_neighbors = *n as usize;
                    }
                    ("connection_radius", v) => q.connection_radius = Some(real(v)),
                    ("range", v) => q.range = Some(real(v)),
                    _ => {}
                }
            }
            if canonical == "prm" {
                let s = sampler.unwrap_or_else(|| Box::new(UniformValidSampler::default()));
                Ok(Box::new(Prm::<S>::with_parts(q, s, default_nearest::<S>())))
            } else {
                let s = sampler.unwrap_or_else(|| Box::new(UniformSampler));
                Ok(Box::new(LazyPrm::<S>::with_parts(
                    q,
                    s,
                    default_nearest::<S>(),
                )))
            }
        }
    }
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
            SamplingError::SamplerIgnored {
                planner: "rrt-connect".into()
            }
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

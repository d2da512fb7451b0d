//! The optimal planners by name, configured from `(key, value)` pairs with OMPL's
//! parameter names (what `piano plan --param key=value` and the benchmarks pass).
//!
//! Besides each planner's own parameters, every planner here takes
//! * `objective`: `length` (default), `max_min_clearance` (needs a checker that reports
//!   clearance);
//! * `cost_threshold`: stop as soon as the best cost is at least this good.
//!
//! ```
//! use piano_cspace::RealVectorSpace;
//! use piano_optimal::registry::make_planner;
//! let params = vec![("rewire_factor".to_string(), "1.5".to_string())];
//! let planner = make_planner::<RealVectorSpace<2>>("rrt-star", &params, None).unwrap();
//! assert_eq!(planner.name(), "rrt-star");
//! assert!(make_planner::<RealVectorSpace<2>>("rrt-star", &[("rewire".into(), "1".into())], None).is_err());
//! ```

use crate::objective::{MaxMinClearance, Objective, PathLength};
use crate::{
    BitStar, BitStarParams, FmtStar, FmtStarParams, InformedRrtStar, OptimalError, PrmStar,
    PrmStarParams, RrtStar, RrtStarParams,
};
use piano_cspace::{Real, StateSpace};
use piano_sampling::Planner;
use piano_sampling::nn::default_nearest;
use piano_sampling::sampler::{Sampler, UniformValidSampler};
use std::sync::Arc;

/// The planners of this crate: name and a line each.
pub const PLANNERS: &[(&str, &str)] = &[
    (
        "rrt-star",
        "RRT* (Karaman & Frazzoli 2011): choose-parent and rewiring, asymptotically optimal",
    ),
    (
        "informed-rrt-star",
        "Informed RRT* (Gammell et al. 2014): RRT* sampling the informed set, with pruning",
    ),
    (
        "prm-star",
        "PRM* (Karaman & Frazzoli 2011): roadmap with k = e(1 + 1/d) log n neighbours",
    ),
    (
        "bit-star",
        "BIT* (Gammell et al. 2015): batches of informed samples searched in cost order, lazy edges",
    ),
    (
        "fmt-star",
        "FMT* (Janson et al. 2015): fast marching tree over a batch of samples, lazy checks",
    ),
];

/// The canonical name of an optimal planner in piano's or OMPL's spelling
/// (`RRTstar` → `rrt-star`, `FMT` → `fmt-star`), `None` for other planners.
pub fn canonical_name(name: &str) -> Option<&'static str> {
    Some(
        match name
            .to_ascii_lowercase()
            .replace(['-', '_', '*'], "")
            .as_str()
        {
            "rrtstar" => "rrt-star",
            "informedrrtstar" => "informed-rrt-star",
            "prmstar" => "prm-star",
            "bitstar" => "bit-star",
            "fmt" | "fmtstar" => "fmt-star",
            _ => return None,
        },
    )
}

/// Whether an optimal planner draws its samples through a valid-state sampler (PRM*,
/// FMT*), so that a sampler passed to [`make_planner`] has an effect; the tree planners
/// (RRT*, Informed RRT*, BIT*) draw their own.
pub fn uses_valid_sampler(name: &str) -> bool {
    matches!(canonical_name(name), Some("prm-star" | "fmt-star"))
}

/// The OMPL class name of a planner (`rrt-star` → `RRTstar`), as the OMPL harness and
/// OMPL.app's cfg files spell it in lower case (`rrtstar`, `fmt`).
pub fn ompl_name(name: &str) -> Option<&'static str> {
    Some(match canonical_name(name)? {
        "rrt-star" => "rrtstar",
        "informed-rrt-star" => "informedrrtstar",
        "prm-star" => "prmstar",
        "bit-star" => "bitstar",
        _ => "fmt",
    })
}

struct Reader<'a> {
    planner: &'static str,
    known: &'a [&'a str],
}

impl Reader<'_> {
    fn number(&self, key: &str, value: &str) -> Result<Real, OptimalError> {
        value
            .trim()
            .parse::<Real>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.bad(key, value, "a number"))
    }

    fn positive(&self, key: &str, value: &str) -> Result<Real, OptimalError> {
        self.number(key, value)
            .ok()
            .filter(|&x| x > 0.0)
            .ok_or_else(|| self.bad(key, value, "a positive number"))
    }

    fn probability(&self, key: &str, value: &str) -> Result<Real, OptimalError> {
        self.number(key, value)
            .ok()
            .filter(|x| (0.0..=1.0).contains(x))
            .ok_or_else(|| self.bad(key, value, "a number in [0, 1]"))
    }

    fn count(&self, key: &str, value: &str) -> Result<usize, OptimalError> {
        value
            .trim()
            .parse::<usize>()
            .ok()
            .filter(|&x| x > 0 && x <= u32::MAX as usize)
            .ok_or_else(|| self.bad(key, value, "a whole number from 1 to 4294967295"))
    }

    fn flag(&self, key: &str, value: &str) -> Result<bool, OptimalError> {
        match value.trim().to_ascii_lowercase().as_str() {
            "1" | "true" | "yes" | "on" => Ok(true),
            "0" | "false" | "no" | "off" => Ok(false),
            _ => Err(self.bad(key, value, "0 or 1 (or true/false)")),
        }
    }

    fn bad(&self, key: &str, value: &str, expected: &'static str) -> OptimalError {
        OptimalError::BadParameter {
            planner: self.planner.to_string(),
            key: key.to_string(),
            value: piano_cspace::text::quoted(value.trim()),
            expected,
        }
    }

    fn unknown(&self, key: &str) -> OptimalError {
        OptimalError::UnknownParameter {
            planner: self.planner.to_string(),
            key: piano_cspace::text::quoted(key),
            known: self.known.join(", "),
        }
    }
}

/// The objective settings common to every planner.
#[derive(Default)]
struct ObjectiveSetting {
    clearance: bool,
    threshold: Option<Real>,
}

impl ObjectiveSetting {
    /// Reads `objective` / `cost_threshold`; whether the key was one of them.
    fn read(&mut self, r: &Reader<'_>, key: &str, value: &str) -> Result<bool, OptimalError> {
        match key {
            "objective" => {
                self.clearance = match value.trim() {
                    "length" | "path_length" => false,
                    "max_min_clearance" | "clearance" => true,
                    _ => return Err(r.bad(key, value, "length or max_min_clearance")),
                };
                Ok(true)
            }
            "cost_threshold" | "objective.threshold" => {
                self.threshold = Some(r.number(key, value)?);
                Ok(true)
            }
            _ => Ok(false),
        }
    }

    fn build<S: StateSpace>(&self) -> Arc<dyn Objective<S>> {
        if self.clearance {
            Arc::new(MaxMinClearance {
                threshold: self.threshold,
            })
        } else {
            Arc::new(PathLength {
                threshold: self.threshold,
            })
        }
    }
}

const RRT_STAR_KEYS: &[&str] = &[
    "range",
    "goal_bias",
    "rewire_factor",
    "use_k_nearest",
    "delay_collision_checking",
    "tree_pruning",
    "prune_threshold",
    "pruned_measure",
    "informed_sampling",
    "sample_rejection",
    "new_state_rejection",
    "use_admissible_heuristic",
    "number_sampling_attempts",
    "free_space_samples",
    "objective",
    "cost_threshold",
];
const INFORMED_KEYS: &[&str] = &[
    "range",
    "goal_bias",
    "rewire_factor",
    "use_k_nearest",
    "delay_collision_checking",
    "prune_threshold",
    "number_sampling_attempts",
    "free_space_samples",
    "objective",
    "cost_threshold",
];
const PRM_STAR_KEYS: &[&str] = &[
    "use_k_nearest",
    "rewire_factor",
    "free_space_samples",
    "objective",
    "cost_threshold",
];
const BIT_STAR_KEYS: &[&str] = &[
    "samples_per_batch",
    "rewire_factor",
    "use_k_nearest",
    "use_graph_pruning",
    "prune_threshold_as_fractional_cost_change",
    "number_sampling_attempts",
    "free_space_samples",
    "objective",
    "cost_threshold",
];
const FMT_STAR_KEYS: &[&str] = &[
    "num_samples",
    "nearest_k",
    "radius_multiplier",
    "heuristics",
    "extended_fmt",
    "cache_cc",
    "anytime",
    "free_space_samples",
    "objective",
    "cost_threshold",
];

/// The planner `name` (see [`PLANNERS`], OMPL spellings accepted) configured by
/// `params`. `sampler` is the valid-state sampler for PRM* and FMT* (default: uniform
/// valid states); the tree planners draw their own samples.
///
/// Ranges: `range`, `rewire_factor`, `radius_multiplier` positive; `goal_bias`,
/// `prune_threshold`, `prune_threshold_as_fractional_cost_change` in `[0, 1]`; counts
/// (`samples_per_batch`, `num_samples`, …) whole numbers ≥ 1; flags 0/1.
///
/// # Errors
/// [`OptimalError::UnknownPlanner`], [`OptimalError::UnknownParameter`] or
/// [`OptimalError::BadParameter`] (naming the planner, the parameter and its range),
/// [`OptimalError::SamplerIgnored`] for a sampler given to a tree planner.
pub fn make_planner<S: StateSpace + 'static>(
    name: &str,
    params: &[(String, String)],
    sampler: Option<Box<dyn Sampler<S>>>,
) -> Result<Box<dyn Planner<S>>, OptimalError> {
    let Some(canonical) = canonical_name(name) else {
        return Err(OptimalError::UnknownPlanner {
            name: piano_cspace::text::quoted(name),
            known: PLANNERS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        });
    };
    if sampler.is_some() && !uses_valid_sampler(canonical) {
        return Err(OptimalError::SamplerIgnored {
            planner: canonical.to_string(),
        });
    }
    let mut objective = ObjectiveSetting::default();
    let valid_sampler = || sampler.unwrap_or_else(|| Box::new(UniformValidSampler::default()));
    match canonical {
        "rrt-star" | "informed-rrt-star" => {
            let informed = canonical == "informed-rrt-star";
            let r = Reader {
                planner: canonical,
                known: if informed {
                    INFORMED_KEYS
                } else {
                    RRT_STAR_KEYS
                },
            };
            let mut q = if informed {
                RrtStarParams::informed()
            } else {
                RrtStarParams::default()
            };
            for (k, v) in params {
                if objective.read(&r, k, v)? {
                    continue;
                }
                if informed && !INFORMED_KEYS.contains(&k.as_str()) {
                    return Err(r.unknown(k));
                }
                match k.as_str() {
                    "range" => q.range = Some(r.positive(k, v)?),
                    "goal_bias" => q.goal_bias = r.probability(k, v)?,
                    "rewire_factor" => q.rewire_factor = r.positive(k, v)?,
                    "use_k_nearest" => q.use_k_nearest = r.flag(k, v)?,
                    "delay_collision_checking" => q.delay_collision_checking = r.flag(k, v)?,
                    "tree_pruning" => q.tree_pruning = r.flag(k, v)?,
                    "prune_threshold" => q.prune_threshold = r.probability(k, v)?,
                    "pruned_measure" => q.pruned_measure = r.flag(k, v)?,
                    "informed_sampling" => q.informed_sampling = r.flag(k, v)?,
                    "sample_rejection" => q.sample_rejection = r.flag(k, v)?,
                    "new_state_rejection" => q.new_state_rejection = r.flag(k, v)?,
                    "use_admissible_heuristic" => q.use_admissible_heuristic = r.flag(k, v)?,
                    "number_sampling_attempts" => q.number_sampling_attempts = r.count(k, v)?,
                    "free_space_samples" => q.free_space_samples = r.count(k, v)?,
                    _ => return Err(r.unknown(k)),
                }
            }
            let o = objective.build::<S>();
            if informed {
                Ok(Box::new(InformedRrtStar::with_parts(
                    q,
                    o,
                    default_nearest::<S>(),
                )))
            } else {
                Ok(Box::new(RrtStar::with_parts(q, o, default_nearest::<S>())))
            }
        }
        "prm-star" => {
            let r = Reader {
                planner: canonical,
                known: PRM_STAR_KEYS,
            };
            let mut q = PrmStarParams::default();
            for (k, v) in params {
                if objective.read(&r, k, v)? {
                    continue;
                }
                match k.as_str() {
                    "use_k_nearest" => q.use_k_nearest = r.flag(k, v)?,
                    "rewire_factor" => q.rewire_factor = r.positive(k, v)?,
                    "free_space_samples" => q.free_space_samples = r.count(k, v)?,
                    _ => return Err(r.unknown(k)),
                }
            }
            Ok(Box::new(PrmStar::with_parts(
                q,
                objective.build::<S>(),
                valid_sampler(),
                default_nearest::<S>(),
            )))
        }
        "bit-star" => {
            let r = Reader {
                planner: canonical,
                known: BIT_STAR_KEYS,
            };
            let mut q = BitStarParams::default();
            for (k, v) in params {
                if objective.read(&r, k, v)? {
                    continue;
                }
                match k.as_str() {
                    "samples_per_batch" => q.samples_per_batch = r.count(k, v)?,
                    "rewire_factor" => q.rewire_factor = r.positive(k, v)?,
                    "use_k_nearest" => q.use_k_nearest = r.flag(k, v)?,
                    "use_graph_pruning" => q.use_graph_pruning = r.flag(k, v)?,
                    "prune_threshold_as_fractional_cost_change" => {
                        q.prune_threshold_as_fractional_cost_change = r.probability(k, v)?;
                    }
                    "number_sampling_attempts" => q.number_sampling_attempts = r.count(k, v)?,
                    "free_space_samples" => q.free_space_samples = r.count(k, v)?,
                    _ => return Err(r.unknown(k)),
                }
            }
            Ok(Box::new(BitStar::with_parts(
                q,
                objective.build::<S>(),
                default_nearest::<S>,
            )))
        }
        _ => {
            let r = Reader {
                planner: canonical,
                known: FMT_STAR_KEYS,
            };
            let mut q = FmtStarParams::default();
            for (k, v) in params {
                if objective.read(&r, k, v)? {
                    continue;
                }
                match k.as_str() {
                    "num_samples" => q.num_samples = r.count(k, v)?,
                    "nearest_k" => q.nearest_k = r.flag(k, v)?,
                    "radius_multiplier" => q.radius_multiplier = r.positive(k, v)?,
                    "heuristics" => q.heuristics = r.flag(k, v)?,
                    "extended_fmt" => q.extended = r.flag(k, v)?,
                    "cache_cc" => {
                        if !r.flag(k, v)? {
                            return Err(r.bad(
                                k,
                                v,
                                "1 (piano's FMT* always caches motion checks)",
                            ));
                        }
                    }
                    "anytime" => q.anytime = r.flag(k, v)?,
                    "free_space_samples" => q.free_space_samples = r.count(k, v)?,
                    _ => return Err(r.unknown(k)),
                }
            }
            Ok(Box::new(FmtStar::with_parts(
                q,
                objective.build::<S>(),
                valid_sampler(),
                default_nearest::<S>(),
            )))
        }
    }
}

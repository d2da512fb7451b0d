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
use piano_cspace::StateSpace;
use piano_sampling::Planner;
use piano_sampling::nn::default_nearest;
use piano_sampling::param::{
    COUNT, PROBABILITY, Params, find_planner, sampler_planners, unknown_planner,
};
pub use piano_sampling::param::{ParamDef, ParamError, ParamRange, ParamValue, PlannerInfo};
use piano_sampling::portfolio::{Portfolio, PortfolioParams, Winner};
use piano_sampling::sampler::{Sampler, UniformValidSampler};
use std::sync::Arc;

const fn p(name: &'static str, range: ParamRange, doc: &'static str) -> ParamDef {
    ParamDef::new(name, range, doc)
}

const RANGE: ParamDef = p(
    "range",
    ParamRange::Positive,
    "the longest motion added in one step (default 0.2 × maximum extent)",
);
const GOAL_BIAS: ParamDef = p(
    "goal_bias",
    PROBABILITY,
    "the probability of steering towards the goal (default 0.05)",
);
const REWIRE: ParamDef = p(
    "rewire_factor",
    ParamRange::Positive,
    "the factor over the theorems' smallest connection constants (default 1.1)",
);
const K_NEAREST: ParamDef = p(
    "use_k_nearest",
    ParamRange::Flag,
    "connect to the k nearest instead of a radius (default 1)",
);
const DELAY: ParamDef = p(
    "delay_collision_checking",
    ParamRange::Flag,
    "sort parent candidates by cost and check motions lazily in that order (default 1)",
);
const PRUNE_THRESHOLD: ParamDef = p(
    "prune_threshold",
    PROBABILITY,
    "prune only after the best cost improved by more than this fraction (default 0.05)",
);
const ATTEMPTS: ParamDef = p(
    "number_sampling_attempts",
    COUNT,
    "proposals per informed sample (default 100)",
);
const FREE_SAMPLES: ParamDef = p(
    "free_space_samples",
    COUNT,
    "uniform states checked to estimate the free-space measure (default 1000)",
);
const OBJECTIVE: ParamDef = p(
    "objective",
    ParamRange::Choice(&["length", "path_length", "max_min_clearance", "clearance"]),
    "the optimisation objective (default length; max_min_clearance needs a checker that reports clearance)",
);
const COST_THRESHOLD: ParamDef = p(
    "cost_threshold",
    ParamRange::Number,
    "stop as soon as the best cost is at least this good (default none)",
)
.with_aliases(&["objective.threshold"]);

const fn flag(name: &'static str, doc: &'static str) -> ParamDef {
    p(name, ParamRange::Flag, doc)
}

/// The planners of this crate, with their names, OMPL spellings and parameters.
pub const PLANNERS: &[PlannerInfo] = &[
    PlannerInfo {
        name: "rrt-star",
        ompl: "rrtstar",
        aliases: &[],
        doc: "RRT* (Karaman & Frazzoli 2011): choose-parent and rewiring, asymptotically optimal",
        params: &[
            RANGE,
            GOAL_BIAS,
            REWIRE,
            K_NEAREST,
            DELAY,
            flag(
                "tree_pruning",
                "remove states that cannot improve the solution (default 0)",
            ),
            PRUNE_THRESHOLD,
            flag(
                "pruned_measure",
                "compute the connection radius from the informed set's measure (default 0)",
            ),
            flag(
                "informed_sampling",
                "sample the informed set once a solution exists (default 0)",
            ),
            flag(
                "sample_rejection",
                "reject samples outside the informed set (default 0)",
            ),
            flag(
                "new_state_rejection",
                "do not add new states that cannot improve the solution (default 0)",
            ),
            flag(
                "use_admissible_heuristic",
                "prune and reject with the admissible cost-to-come (default 1)",
            ),
            ATTEMPTS,
            FREE_SAMPLES,
            OBJECTIVE,
            COST_THRESHOLD,
        ],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "informed-rrt-star",
        ompl: "informedrrtstar",
        aliases: &[],
        doc: "Informed RRT* (Gammell et al. 2014): RRT* sampling the informed set, with pruning",
        params: &[
            RANGE,
            GOAL_BIAS,
            REWIRE,
            K_NEAREST,
            DELAY,
            PRUNE_THRESHOLD,
            ATTEMPTS,
            FREE_SAMPLES,
            OBJECTIVE,
            COST_THRESHOLD,
        ],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "prm-star",
        ompl: "prmstar",
        aliases: &[],
        doc: "PRM* (Karaman & Frazzoli 2011): roadmap with k = e(1 + 1/d) log n neighbours",
        params: &[K_NEAREST, REWIRE, FREE_SAMPLES, OBJECTIVE, COST_THRESHOLD],
        uses_valid_sampler: true,
    },
    PlannerInfo {
        name: "bit-star",
        ompl: "bitstar",
        aliases: &[],
        doc: "BIT* (Gammell et al. 2015): batches of informed samples searched in cost order, lazy edges",
        params: &[
            p(
                "samples_per_batch",
                COUNT,
                "valid samples added per batch (default 100)",
            ),
            REWIRE,
            K_NEAREST,
            flag(
                "use_graph_pruning",
                "prune the graph between batches (default 1)",
            ),
            p(
                "prune_threshold_as_fractional_cost_change",
                PROBABILITY,
                "prune only after the solution improved by more than this fraction (default 0.05)",
            ),
            ATTEMPTS,
            FREE_SAMPLES,
            OBJECTIVE,
            COST_THRESHOLD,
        ],
        uses_valid_sampler: false,
    },
    PlannerInfo {
        name: "fmt-star",
        ompl: "fmt",
        aliases: &["fmt"],
        doc: "FMT* (Janson et al. 2015): fast marching tree over a batch of samples, lazy checks",
        params: &[
            p(
                "num_samples",
                COUNT,
                "samples of the first search (default 1000)",
            ),
            flag(
                "nearest_k",
                "connect to the k nearest instead of a radius (default 1)",
            ),
            p(
                "radius_multiplier",
                ParamRange::Positive,
                "the factor 1 + η over the theorem's smallest radius (default 1.1)",
            ),
            flag(
                "heuristics",
                "order the open set by cost-to-come plus cost-to-go heuristic (default 0)",
            ),
            flag(
                "extended_fmt",
                "search again with twice the samples when the open set runs empty (default 1)",
            ),
            p(
                "cache_cc",
                ParamRange::Choice(&["1", "true", "yes", "on"]),
                "cache motion checks (piano's FMT* always does: only 1 is accepted)",
            ),
            flag(
                "anytime",
                "search again with twice the samples after every solution (default 1)",
            ),
            FREE_SAMPLES,
            OBJECTIVE,
            COST_THRESHOLD,
        ],
        uses_valid_sampler: true,
    },
];

/// The planner of this crate named `name` in piano's or OMPL's spelling (`RRTstar`,
/// `rrt*`, `FMT`).
pub fn find(name: &str) -> Option<&'static PlannerInfo> {
    find_planner(PLANNERS, name)
}

/// The canonical name of an optimal planner in piano's or OMPL's spelling
/// (`RRTstar` → `rrt-star`, `FMT` → `fmt-star`), `None` for other planners.
pub fn canonical_name(name: &str) -> Option<&'static str> {
    find(name).map(|p| p.name)
}

/// Whether an optimal planner draws its samples through a valid-state sampler (PRM*,
/// FMT*), so that a sampler passed to [`make_planner`] has an effect; the tree planners
/// (RRT*, Informed RRT*, BIT*) draw their own.
pub fn uses_valid_sampler(name: &str) -> bool {
    find(name).is_some_and(|p| p.uses_valid_sampler)
}

/// The OMPL class name of a planner (`rrt-star` → `RRTstar`), as the OMPL harness and
/// OMPL.app's cfg files spell it in lower case (`rrtstar`, `fmt`).
pub fn ompl_name(name: &str) -> Option<&'static str> {
    find(name).map(|p| p.ompl)
}

/// Sets `field` to the value given, if one was.
fn set<T>(field: &mut T, given: Option<T>) {
    if let Some(v) = given {
        *field = v;
    }
}

/// The objective of `objective` / `cost_threshold`.
fn objective_of<S: StateSpace>(v: &Params) -> Arc<dyn Objective<S>> {
    let threshold = v.real("cost_threshold");
    if matches!(v.word("objective"), Some("max_min_clearance" | "clearance")) {
        Arc::new(MaxMinClearance { threshold })
    } else {
        Arc::new(PathLength { threshold })
    }
}

/// The planner `name` (see [`PLANNERS`], OMPL spellings accepted) configured by
/// `params`. `sampler` is the valid-state sampler for PRM* and FMT* (default: uniform
/// valid states); the tree planners draw their own samples.
///
/// Every planner here takes, besides its own parameters, `objective` (`length`, the
/// default, or `max_min_clearance`, which needs a checker that reports clearance) and
/// `cost_threshold` (stop as soon as the best cost is at least this good). The ranges
/// are in each [`PlannerInfo::params`].
///
/// # Errors
/// [`OptimalError::Param`] with [`ParamError::UnknownPlanner`],
/// [`ParamError::UnknownParameter`] or [`ParamError::BadValue`] (naming the planner, the
/// parameter and its range), or [`ParamError::SamplerIgnored`] for a sampler given to a
/// tree planner.
pub fn make_planner<S: StateSpace + 'static>(
    name: &str,
    params: &[(String, String)],
    sampler: Option<Box<dyn Sampler<S>>>,
) -> Result<Box<dyn Planner<S>>, OptimalError> {
    let info = find(name).ok_or_else(|| unknown_planner("optimal", PLANNERS, name))?;
    if sampler.is_some()
        && let Some(e) = info.refuse_sampler(&sampler_planners(PLANNERS))
    {
        return Err(e.into());
    }
    let v = info.read(params)?;
    let objective = objective_of::<S>(&v);
    let valid_sampler = || sampler.unwrap_or_else(|| Box::new(UniformValidSampler::default()));
    Ok(match info.name {
        "rrt-star" | "informed-rrt-star" => {
            let informed = info.name == "informed-rrt-star";
            let mut q = if informed {
                RrtStarParams::informed()
            } else {
                RrtStarParams::default()
            };
            if let Some(r) = v.real("range") {
                q.range = Some(r);
            }
            set(&mut q.goal_bias, v.real("goal_bias"));
            set(&mut q.rewire_factor, v.real("rewire_factor"));
            set(&mut q.use_k_nearest, v.flag("use_k_nearest"));
            set(
                &mut q.delay_collision_checking,
                v.flag("delay_collision_checking"),
            );
            set(&mut q.tree_pruning, v.flag("tree_pruning"));
            set(&mut q.prune_threshold, v.real("prune_threshold"));
            set(&mut q.pruned_measure, v.flag("pruned_measure"));
            set(&mut q.informed_sampling, v.flag("informed_sampling"));
            set(&mut q.sample_rejection, v.flag("sample_rejection"));
            set(&mut q.new_state_rejection, v.flag("new_state_rejection"));
            set(
                &mut q.use_admissible_heuristic,
                v.flag("use_admissible_heuristic"),
            );
            set(
                &mut q.number_sampling_attempts,
                v.count("number_sampling_attempts"),
            );
            set(&mut q.free_space_samples, v.count("free_space_samples"));
            if informed {
                Box::new(InformedRrtStar::with_parts(
                    q,
                    objective,
                    default_nearest::<S>(),
                ))
            } else {
                Box::new(RrtStar::with_parts(q, objective, default_nearest::<S>()))
            }
        }
        "prm-star" => {
            let mut q = PrmStarParams::default();
            set(&mut q.use_k_nearest, v.flag("use_k_nearest"));
            set(&mut q.rewire_factor, v.real("rewire_factor"));
            set(&mut q.free_space_samples, v.count("free_space_samples"));
            Box::new(PrmStar::with_parts(
                q,
                objective,
                valid_sampler(),
                default_nearest::<S>(),
            ))
        }
        "bit-star" => {
            let mut q = BitStarParams::default();
            set(&mut q.samples_per_batch, v.count("samples_per_batch"));
            set(&mut q.rewire_factor, v.real("rewire_factor"));
            set(&mut q.use_k_nearest, v.flag("use_k_nearest"));
            set(&mut q.use_graph_pruning, v.flag("use_graph_pruning"));
            set(
                &mut q.prune_threshold_as_fractional_cost_change,
                v.real("prune_threshold_as_fractional_cost_change"),
            );
            set(
                &mut q.number_sampling_attempts,
                v.count("number_sampling_attempts"),
            );
            set(&mut q.free_space_samples, v.count("free_space_samples"));
            Box::new(BitStar::with_parts(q, objective, default_nearest::<S>))
        }
        _ => {
            let mut q = FmtStarParams::default();
            set(&mut q.num_samples, v.count("num_samples"));
            set(&mut q.nearest_k, v.flag("nearest_k"));
            set(&mut q.radius_multiplier, v.real("radius_multiplier"));
            set(&mut q.heuristics, v.flag("heuristics"));
            set(&mut q.extended, v.flag("extended_fmt"));
            set(&mut q.anytime, v.flag("anytime"));
            set(&mut q.free_space_samples, v.count("free_space_samples"));
            Box::new(FmtStar::with_parts(
                q,
                objective,
                valid_sampler(),
                default_nearest::<S>(),
            ))
        }
    })
}

/// The planners a [`PORTFOLIO`] can run: every geometric planner but the portfolio
/// (the names of [`geometric_planners`]; a test keeps the two lists equal).
pub const PORTFOLIO_MEMBERS: &[&str] = &[
    "rrt-connect",
    "rrt",
    "est",
    "biest",
    "prm",
    "lazy-prm",
    "rrt-star",
    "informed-rrt-star",
    "prm-star",
    "bit-star",
    "fmt-star",
];

/// The parameters of [`PORTFOLIO`] itself; any other parameter is the member planner's.
const PORTFOLIO_PARAMS: &[ParamDef] = &[
    p(
        "planner",
        ParamRange::Choice(PORTFOLIO_MEMBERS),
        "the member planner, every member the same (default rrt-connect)",
    ),
    p(
        "members",
        ParamRange::Whole { min: 1, max: 1024 },
        "the number of seeded runs (default 4)",
    ),
    p(
        "member_iterations",
        COUNT,
        "each member's iteration budget (default 10000)",
    ),
    p(
        "winner",
        ParamRange::Choice(&["first_solved", "shortest"]),
        "first_solved: the lowest member that solves within its budget; shortest: the shortest path of all, ties to the lower member (default first_solved)",
    ),
];

/// The seeded portfolio (`piano_sampling::portfolio`) in the registry: independent runs
/// of one planner from sub-seeds, in parallel, with a winner that does not depend on
/// timing. Parameters other than its own (`planner`, `members`,
/// `member_iterations`, `winner`) configure the member planner and are checked by the
/// member's registry; a valid-state sampler goes to the members that use one.
pub const PORTFOLIO: PlannerInfo = PlannerInfo {
    name: "portfolio",
    ompl: "portfolio",
    aliases: &[],
    doc: "seeded portfolio: k runs of one planner from sub-seeds in parallel, the winner by a rule, not by timing",
    params: PORTFOLIO_PARAMS,
    uses_valid_sampler: true,
};

/// Every geometric planner of piano: piano-sampling's, then this crate's, then the
/// portfolio.
pub fn geometric_planners() -> impl Iterator<Item = &'static PlannerInfo> {
    piano_sampling::registry::PLANNERS
        .iter()
        .chain(PLANNERS)
        .chain(std::iter::once(&PORTFOLIO))
}

/// The geometric planner (piano-sampling's, this crate's or the portfolio) named `name`
/// in piano's or OMPL's spelling.
pub fn find_geometric(name: &str) -> Option<&'static PlannerInfo> {
    find(name)
        .or_else(|| piano_sampling::registry::find(name))
        .or_else(|| find_planner(std::slice::from_ref(&PORTFOLIO), name))
}

/// The portfolio configured by `setup` (see [`PORTFOLIO`]).
fn make_portfolio<S: StateSpace + Clone + 'static>(
    setup: &PlannerSetup,
) -> Result<Box<dyn Planner<S>>, OptimalError> {
    let (own, member): (Vec<_>, Vec<_>) = setup
        .params
        .iter()
        .cloned()
        .partition(|(k, _)| PORTFOLIO.param(k).is_some());
    let v = PORTFOLIO.read(&own)?;
    let defaults = PortfolioParams::default();
    let params = PortfolioParams {
        members: v.count("members").unwrap_or(defaults.members),
        member_iterations: v
            .whole("member_iterations")
            .unwrap_or(defaults.member_iterations),
        winner: match v.word("winner") {
            Some("shortest") => Winner::Shortest,
            _ => Winner::FirstSolved,
        },
    };
    let name = v.word("planner").unwrap_or("rrt-connect");
    let member_setup = PlannerSetup {
        params: member,
        sampler: setup.sampler.clone(),
    };
    // Built once here so that a bad member parameter is an error now; the members the
    // portfolio builds later are configured the same way and cannot fail.
    make_geometric_planner::<S>(name, &member_setup)?;
    Ok(Box::new(Portfolio::new(params, move || {
        make_geometric_planner::<S>(name, &member_setup)
            .expect("the member's configuration was checked when the portfolio was made")
    })))
}

/// How a geometric planner is configured by name: its parameters and its valid-state
/// sampler (OMPL.app's `problem.sampler`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PlannerSetup {
    /// Parameters by OMPL name (`("range", "10")`).
    pub params: Vec<(String, String)>,
    /// The valid-state sampler by name (see `piano_sampling::sampler::SAMPLER_NAMES`).
    /// As in OMPL.app it applies to the planners that draw valid states
    /// ([`PlannerInfo::uses_valid_sampler`]: PRM, Lazy PRM, EST, BiEST, PRM*, FMT*) and
    /// the others ignore it; `None`: each planner's default.
    pub sampler: Option<String>,
}

/// Any geometric planner of piano (piano-sampling's, this crate's or the [`PORTFOLIO`] of
/// one of them) by name, configured by `setup`. (The space is `Clone` because each member
/// of a portfolio counts its checks on its own copy of the space information.)
///
/// ```
/// use piano_cspace::RealVectorSpace;
/// use piano_optimal::registry::{PlannerSetup, make_geometric_planner};
/// let setup = PlannerSetup { params: vec![("range".into(), "0.5".into())], sampler: None };
/// let p = make_geometric_planner::<RealVectorSpace<2>>("RRTConnect", &setup).unwrap();
/// assert_eq!(p.name(), "rrt-connect");
/// ```
///
/// # Errors
/// [`ParamError::UnknownPlanner`] listing every geometric planner, the registries'
/// parameter errors, or an unknown sampler name.
pub fn make_geometric_planner<S: StateSpace + Clone + 'static>(
    name: &str,
    setup: &PlannerSetup,
) -> Result<Box<dyn Planner<S>>, OptimalError> {
    let Some(info) = find_geometric(name) else {
        let all: Vec<PlannerInfo> = geometric_planners().copied().collect();
        return Err(unknown_planner("geometric", &all, name).into());
    };
    if info.name == PORTFOLIO.name {
        return make_portfolio::<S>(setup);
    }
    let sampler = match &setup.sampler {
        Some(n) if info.uses_valid_sampler => {
            Some(piano_sampling::registry::sampler_by_name::<S>(n)?)
        }
        _ => None,
    };
    if find(name).is_some() {
        make_planner::<S>(name, &setup.params, sampler)
    } else {
        Ok(piano_sampling::registry::make_planner::<S>(
            name,
            &setup.params,
            sampler,
        )?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::RealVectorSpace;

    type R2 = RealVectorSpace<2>;

    fn one(k: &str, v: &str) -> Vec<(String, String)> {
        vec![(k.to_string(), v.to_string())]
    }

    #[test]
    fn names_in_every_spelling() {
        for (given, canonical) in [
            ("RRTstar", "rrt-star"),
            ("rrt*", "rrt-star"),
            ("InformedRRTstar", "informed-rrt-star"),
            ("PRMstar", "prm-star"),
            ("BITstar", "bit-star"),
            ("FMT", "fmt-star"),
            ("fmt*", "fmt-star"),
        ] {
            assert_eq!(canonical_name(given), Some(canonical), "{given}");
        }
        assert_eq!(canonical_name("rrt"), None);
        assert_eq!(ompl_name("fmt-star"), Some("fmt"));
        assert_eq!(
            find_geometric("RRTConnect").map(|p| p.name),
            Some("rrt-connect")
        );
        assert_eq!(geometric_planners().count(), 12);
        let members: Vec<&str> = geometric_planners()
            .map(|p| p.name)
            .filter(|&n| n != "portfolio")
            .collect();
        assert_eq!(members, PORTFOLIO_MEMBERS);
        assert_eq!(
            find_geometric("Portfolio").map(|p| p.name),
            Some("portfolio")
        );
    }

    #[test]
    fn values_outside_their_range_name_planner_parameter_value_and_range() {
        for (planner, k, v, range) in [
            ("rrt-star", "goal_bias", "2", "a number in [0, 1]"),
            ("rrt-star", "use_k_nearest", "maybe", "0 or 1"),
            (
                "bit-star",
                "samples_per_batch",
                "0",
                "a whole number from 1",
            ),
            ("fmt-star", "cache_cc", "0", "one of 1"),
            ("prm-star", "objective", "speed", "one of length"),
            ("informed-rrt-star", "cost_threshold", "inf", "a number"),
        ] {
            let e = make_planner::<R2>(planner, &one(k, v), None)
                .err()
                .unwrap_or_else(|| panic!("{planner} {k}={v} accepted"))
                .to_string();
            assert!(
                e.contains(planner) && e.contains(k) && e.contains(v) && e.contains(range),
                "{e}"
            );
        }
        // Informed RRT* has no tree_pruning switch (it always prunes).
        let e = make_planner::<R2>("informed-rrt-star", &one("tree_pruning", "1"), None);
        assert!(matches!(
            e.err(),
            Some(OptimalError::Param(ParamError::UnknownParameter { .. }))
        ));
        assert!(make_planner::<R2>("rrt-star", &one("objective.threshold", "3"), None).is_ok());
    }

    #[test]
    fn samplers_apply_to_the_planners_that_draw_valid_states() {
        let gaussian = || piano_sampling::registry::sampler_by_name::<R2>("gaussian").ok();
        assert!(make_planner::<R2>("fmt-star", &[], gaussian()).is_ok());
        let e = make_planner::<R2>("bit-star", &[], gaussian())
            .err()
            .unwrap();
        assert_eq!(
            e,
            OptimalError::Param(ParamError::SamplerIgnored {
                planner: "bit-star",
                applies_to: vec!["prm-star", "fmt-star"],
            })
        );
        let gaussian = PlannerSetup {
            params: Vec::new(),
            sampler: Some("gaussian".into()),
        };
        assert!(make_geometric_planner::<R2>("rrt", &gaussian).is_ok());
        let nope = PlannerSetup {
            params: Vec::new(),
            sampler: Some("nope".into()),
        };
        assert!(make_geometric_planner::<R2>("prm", &nope).is_err());
        let e = make_geometric_planner::<R2>("rrt-sharp", &PlannerSetup::default())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("rrt-connect") && e.contains("fmt-star"), "{e}");
    }

    #[test]
    fn the_portfolio_is_configured_by_name_with_typed_errors() {
        let setup = |pairs: &[(&str, &str)]| PlannerSetup {
            params: pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
            sampler: None,
        };
        let p = make_geometric_planner::<R2>(
            "portfolio",
            &setup(&[
                ("planner", "rrt-star"),
                ("members", "3"),
                ("winner", "shortest"),
                ("range", "0.5"),
            ]),
        )
        .unwrap();
        assert_eq!(p.name(), "portfolio");
        for (k, v, range) in [
            ("members", "0", "a whole number from 1 to 1024"),
            ("member_iterations", "-1", "a whole number from 1"),
            ("winner", "fastest", "one of first_solved, shortest"),
            ("planner", "portfolio", "one of rrt-connect"),
        ] {
            let e = make_geometric_planner::<R2>("portfolio", &setup(&[(k, v)]))
                .err()
                .unwrap_or_else(|| panic!("portfolio {k}={v} accepted"));
            assert!(
                matches!(
                    e,
                    OptimalError::Param(ParamError::BadValue {
                        planner: "portfolio",
                        ..
                    })
                ),
                "{e}"
            );
            let e = e.to_string();
            assert!(e.contains(k) && e.contains(v) && e.contains(range), "{e}");
        }
        // The member's own parameters are checked by the member's registry.
        let e = make_geometric_planner::<R2>(
            "portfolio",
            &setup(&[("planner", "rrt"), ("goal_bias", "2")]),
        )
        .err()
        .unwrap()
        .to_string();
        // RRT's registry is piano-sampling's, so its typed error arrives wrapped; what a
        // user reads names the member planner, the parameter and the value.
        assert!(
            e.contains("planner rrt") && e.contains("goal_bias") && e.contains("\"2\""),
            "{e}"
        );
        // A parameter neither the portfolio nor its member (RRT-Connect by default) has.
        let e = make_geometric_planner::<R2>("portfolio", &setup(&[("rewire_factor", "2")]))
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("planner rrt-connect") && e.contains("rewire_factor"),
            "{e}"
        );
    }
}

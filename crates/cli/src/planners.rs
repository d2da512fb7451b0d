//! Planners by name, for the CLI and the benchmark runner.

use piano_cspace::StateSpace;
use piano_cspace::text::quoted;
use piano_sampling::Planner;
use piano_sampling::registry::sampler_by_name;

/// The geometric planners `piano plan --planner NAME` knows, with a line each: those of
/// piano-sampling's registry, then those of piano-optimal's.
pub fn geometric_planners() -> impl Iterator<Item = (&'static str, &'static str)> {
    piano_sampling::registry::PLANNERS
        .iter()
        .chain(piano_optimal::registry::PLANNERS)
        .copied()
}

/// The canonical name of a planner given in piano's or OMPL.app's spelling
/// (`rrtconnect` → `rrt-connect`); unknown names come back as given.
pub fn canonical_name(name: &str) -> String {
    piano_optimal::registry::canonical_name(name)
        .or_else(|| piano_sampling::registry::canonical_name(name))
        .map_or_else(|| name.to_string(), str::to_string)
}

/// The OMPL.app spelling of a planner name (`rrt-connect` → `rrtconnect`), used to look
/// up a cfg's `[planner]` settings.
pub fn ompl_name(name: &str) -> String {
    if let Some(optimal) = piano_optimal::registry::ompl_name(name) {
        return optimal.into();
    }
    canonical_name(name).replace('-', "")
}

/// How a planner is configured beyond its parameters.
#[derive(Clone, Debug, Default)]
pub struct PlannerSetup {
    /// Parameters by OMPL name (`("range", "10")`).
    pub params: Vec<(String, String)>,
    /// The valid-state sampler (OMPL.app's `problem.sampler`). As in OMPL.app, it applies
    /// to the planners that draw valid states ([`uses_valid_sampler`]: PRM, Lazy PRM, EST,
    /// BiEST, PRM*, FMT*) and the others ignore it; `None`: each planner's default.
    pub sampler: Option<String>,
}

/// Whether the planner draws states through a valid-state sampler (so that `--sampler`
/// has an effect on it).
pub fn uses_valid_sampler(name: &str) -> bool {
    piano_sampling::registry::uses_valid_sampler(name)
        || piano_optimal::registry::uses_valid_sampler(name)
}

/// A planner by name with its default (OMPL) parameters, overridden by `params`.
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

/// A planner by name, configured by `setup`; parameters are checked against their
/// ranges by the planner crates' registries (`piano_sampling::registry`,
/// `piano_optimal::registry`).
pub fn make_planner_with<S: StateSpace + 'static>(
    name: &str,
    setup: &PlannerSetup,
) -> Result<Box<dyn Planner<S>>, String> {
    let sampler = match &setup.sampler {
        Some(n) if uses_valid_sampler(name) => {
            Some(sampler_by_name::<S>(n).map_err(|e| e.to_string())?)
        }
        _ => None,
    };
    if piano_optimal::registry::canonical_name(name).is_some() {
        return piano_optimal::registry::make_planner::<S>(name, &setup.params, sampler)
            .map_err(|e| e.to_string());
    }
    if piano_sampling::registry::canonical_name(name).is_none() {
        return Err(format!(
            "unknown planner {}; known planners: {}",
            quoted(name),
            geometric_planners()
                .map(|(n, _)| n)
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    piano_sampling::registry::make_planner::<S>(name, &setup.params, sampler)
        .map_err(|e| e.to_string())
}

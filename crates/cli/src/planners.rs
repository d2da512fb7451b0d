//! Planners by name, for the CLI and the benchmark runner: thin names over
//! piano-optimal's geometric registry (`piano_optimal::registry::make_geometric_planner`,
//! which covers piano-sampling's planners and piano-optimal's).

use piano_cspace::StateSpace;
use piano_optimal::registry::{find_geometric, geometric_planners as all, make_geometric_planner};
use piano_sampling::Planner;

/// The geometric planners `piano plan --planner NAME` knows, with a line each: those of
/// piano-sampling's registry, then those of piano-optimal's.
pub fn geometric_planners() -> impl Iterator<Item = (&'static str, &'static str)> {
    all().map(|p| (p.name, p.doc))
}

/// The canonical name of a planner given in piano's or OMPL.app's spelling
/// (`rrtconnect` → `rrt-connect`); unknown names come back as given.
pub fn canonical_name(name: &str) -> String {
    find_geometric(name).map_or_else(|| name.to_string(), |p| p.name.to_string())
}

/// The OMPL.app spelling of a planner name (`rrt-connect` → `rrtconnect`), used to look
/// up a cfg's `[planner]` settings; unknown names come back without dashes.
pub fn ompl_name(name: &str) -> String {
    find_geometric(name).map_or_else(|| name.replace('-', ""), |p| p.ompl.to_string())
}

/// How a planner is configured beyond its parameters (piano-optimal's).
pub use piano_optimal::registry::PlannerSetup;

/// Whether the planner draws states through a valid-state sampler (so that `--sampler`
/// has an effect on it).
pub fn uses_valid_sampler(name: &str) -> bool {
    find_geometric(name).is_some_and(|p| p.uses_valid_sampler)
}

/// A planner by name with its default (OMPL) parameters, overridden by `params`.
pub fn make_planner<S: StateSpace + Clone + 'static>(
    name: &str,
    params: &[(String, String)],
) -> Result<Box<dyn Planner<S>>, String> {
    make_geometric_planner::<S>(
        name,
        &PlannerSetup {
            params: params.to_vec(),
            sampler: None,
        },
    )
    .map_err(|e| e.to_string())
}

/// A planner by name, configured by `setup`; parameters are checked against their
/// ranges by the planner crates' registries.
pub fn make_planner_with<S: StateSpace + Clone + 'static>(
    name: &str,
    setup: &PlannerSetup,
) -> Result<Box<dyn Planner<S>>, String> {
    make_geometric_planner::<S>(name, setup).map_err(|e| e.to_string())
}

//! Planners by name, for the CLI and the benchmark runner.

use piano_cspace::StateSpace;
use piano_sampling::{Planner, RrtConnect};

/// The geometric planners `piano plan --planner NAME` knows, with a line each.
pub const GEOMETRIC_PLANNERS: &[(&str, &str)] = &[(
    "rrt-connect",
    "RRT-Connect (Kuffner & LaValle 2000): two trees, EXTEND/CONNECT",
)];

/// A planner by name, with its default (OMPL) parameters.
pub fn make_planner<S: StateSpace + 'static>(name: &str) -> Result<Box<dyn Planner<S>>, String> {
    match name {
        "rrt-connect" | "rrtconnect" => Ok(Box::new(RrtConnect::<S>::new(Default::default()))),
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

//! The suites. Each module has `pub fn run(args: &BenchArgs) -> Result<(), String>`.

use crate::BenchArgs;

pub mod movingai;
pub mod pddl;
pub mod pomdp;

/// The suites this runner knows, with a one-line description each.
pub const SUITES: &[(&str, &str)] = &[
    ("movingai", "grid search on Moving AI maps: piano A* and JPS vs the pathfinding crate's A*"),("pddl", "classical planning on PDDL domains, piano vs Fast Downward and pyperplan")];

/// Runs the suite named in `args`.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    match args.suite.as_str() {
        "movingai" => movingai::run(args),
        "pddl" => pddl::run(args),
        "pomdp" => pomdp::run(args),
        other => Err(format!(
            "unknown suite {other:?}; known suites: {}",
            SUITES.iter().map(|(n, d)| format!("\n  {n:<12} {d}")).collect::<String>()
        )),
    }
}

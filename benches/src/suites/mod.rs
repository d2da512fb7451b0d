//! The suites. Each module has `pub fn run(args: &BenchArgs) -> Result<(), String>`.

use crate::BenchArgs;

pub mod convergence;
pub mod geometric;
pub mod kinodynamic;
pub mod mbm;
pub mod movingai;
pub mod omplapp;
pub mod parallel;
pub mod pddl;
pub mod pomdp;
pub mod scenes;
pub mod visgraph;

/// The suites this runner knows, with a one-line description each.
pub const SUITES: &[(&str, &str)] = &[
    (
        "omplapp",
        "OMPL.app rigid-body problems (--data DIR; without it piano's generated ones), optionally side by side with OMPL (--peer ompl_bench)",
    ),
    (
        "convergence",
        "asymptotically optimal planners: best cost over time (plots, OMPL progress properties), on fixtures/visgraph or OMPL.app (--data DIR), vs OMPL (--peer ompl_bench)",
    ),
    (
        "scenes",
        "the project's scene fixtures with the geometric planners",
    ),
    (
        "kinodynamic",
        "kinodynamic planners on the car/double-integrator fixtures and OMPL.app's control cfgs (--data DIR), vs OMPL's control planners (--peer ompl_bench)",
    ),
    (
        "movingai",
        "grid search on Moving AI maps: piano A* and JPS vs the pathfinding crate's A*",
    ),
    (
        "visgraph",
        "visibility graphs: Lee's sweep vs the naive builder, reference lengths",
    ),
    (
        "pddl",
        "classical planning on PDDL domains, piano vs Fast Downward and pyperplan",
    ),
    (
        "parallel",
        "deterministic parallelism: 1 vs 2 threads (value iteration, PRM), answers compared, Amdahl prediction",
    ),
    (
        "mbm",
        "MotionBenchMaker Panda problems (--data DIR): piano-arm's ArmRrtConnect, side by side with VAMP (--peer run.py)",
    ),
    (
        "pomdp",
        "POMDP solvers on the standard models: bounds over time, simulated reward, optionally vs SARSOP (--peer DIR)",
    ),
];

/// Runs the suite named in `args`.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    match args.suite.as_str() {
        "omplapp" => omplapp::run(args),
        "convergence" => convergence::run(args),
        "scenes" => scenes::run(args),
        "kinodynamic" => kinodynamic::run(args),
        "movingai" => movingai::run(args),
        "visgraph" => visgraph::run(args),
        "pddl" => pddl::run(args),
        "pomdp" => pomdp::run(args),
        "mbm" => mbm::run(args),
        "parallel" => parallel::run(args),
        other => Err(format!(
            "unknown suite {other:?}; known suites: {}",
            SUITES
                .iter()
                .map(|(n, d)| format!("\n  {n:<12} {d}"))
                .collect::<String>()
        )),
    }
}

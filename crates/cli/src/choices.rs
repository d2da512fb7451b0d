//! The choices each subcommand offers — planners, samplers, objectives, solvers,
//! searches, heuristics, grid algorithms — as `--help` text, generated from the library
//! crates' registries so that the help cannot fall behind the code.
//!
//! ```
//! let help = piano_cli::choices::plan_help();
//! assert!(help.contains("rrt-star") && help.contains("kino-rrt"));
//! ```

use piano_sampling::param::{ParamDef, ParamRange, PlannerInfo};
use std::fmt::Write as _;

/// The spaces the geometric planners work in, in words.
pub const GEOMETRIC_SPACES: &str =
    "any geometric space: R^n, SE(2), SE(3), T^n scenes, OMPL.app cfgs, arm joint spaces";

/// The grid searches of `piano grid --algo`, with a line each.
pub const GRID_ALGORITHMS: &[(&str, &str)] = &[
    (
        "astar",
        "A* with the octile (8-connected) or Manhattan (4-connected) heuristic",
    ),
    ("dijkstra", "uniform-cost search (A* with h = 0)"),
    ("bfs", "breadth-first search (fewest moves)"),
    ("jps", "jump point search (8-connected, no corner cutting)"),
    ("jps-plus", "JPS with a jump table built once per map"),
    ("wastar", "weighted A*: f = g + w·h (--weight)"),
    (
        "dstar-lite",
        "D* Lite: a robot that senses cells within --sensor and replans",
    ),
];

/// The MDP solvers of `piano mdp --solver`, with a line each.
pub const MDP_SOLVERS: &[(&str, &str)] = &[
    (
        "vi",
        "value iteration (sweeps until the Bellman residual guarantees ε)",
    ),
    (
        "pi",
        "policy iteration (exact evaluation, greedy improvement)",
    ),
    (
        "mpi",
        "modified policy iteration (--sweeps evaluation sweeps per step)",
    ),
    (
        "lrtdp",
        "labelled RTDP: sampled trials from the start (grid worlds)",
    ),
];

/// The PDDL searches of `piano pddl --search`: piano-task's algorithms, then SATPlan.
pub fn pddl_searches() -> Vec<(&'static str, &'static str)> {
    use piano_task::SearchAlgorithm as A;
    let doc = |a: A| match a {
        A::Bfs => "breadth-first search (blind; optimal for unit costs)",
        A::Astar => "A* (optimal with an admissible heuristic: hmax, lmcut, blind)",
        A::Gbfs => "greedy best-first search with preferred operators",
        A::WeightedAstar => "weighted A*: f = g + w·h (--weight)",
    };
    let mut v: Vec<_> = [A::Astar, A::Gbfs, A::Bfs, A::WeightedAstar]
        .into_iter()
        .map(|a| (a.name(), doc(a)))
        .collect();
    v.push((
        "sat",
        "SATPlan: one SAT problem per horizon up to --max-steps",
    ));
    v
}

/// The heuristics of `piano pddl --heuristic` (piano-task's names).
pub fn pddl_heuristics() -> Vec<(&'static str, &'static str)> {
    use piano_task::HeuristicKind as H;
    let doc = |h: H| match h {
        H::Hff => "FF's relaxed-plan heuristic (inadmissible)",
        H::Hadd => "additive heuristic (inadmissible)",
        H::Hmax => "max heuristic (admissible)",
        H::LmCut => "landmark-cut (admissible)",
        H::Blind => "0 at goals, the cheapest action cost elsewhere (admissible)",
    };
    [H::Hff, H::Hadd, H::Hmax, H::LmCut, H::Blind]
        .into_iter()
        .map(|h| (h.name(), doc(h)))
        .collect()
}

/// Rows `  name  text`, the names padded to one column.
fn table(rows: &[(String, String)]) -> String {
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let mut s = String::new();
    for (name, text) in rows {
        let _ = writeln!(s, "  {name:<w$}  {text}");
    }
    s
}

fn planner_rows(planners: &mut dyn Iterator<Item = &'static PlannerInfo>) -> String {
    let rows: Vec<(String, String)> = planners
        .map(|p| {
            let ompl = if p.ompl.is_empty() || p.ompl == p.name.replace('-', "") {
                String::new()
            } else {
                format!(" (OMPL: {})", p.ompl)
            };
            (p.name.to_string(), format!("{}{ompl}", p.doc))
        })
        .collect();
    table(&rows)
}

/// The words of the optimising planners' `objective` parameter (piano-optimal's registry).
pub fn objectives() -> Vec<&'static str> {
    piano_optimal::registry::geometric_planners()
        .flat_map(|p| p.params.iter())
        .find(|d| d.name == "objective")
        .map(|d| match d.range {
            ParamRange::Choice(words) => words.to_vec(),
            _ => Vec::new(),
        })
        .unwrap_or_default()
}

/// The text after `piano plan --help`: every planner with the spaces it plans in, the
/// samplers and the objectives.
pub fn plan_help() -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Geometric planners ({GEOMETRIC_SPACES}):");
    s += &planner_rows(&mut piano_optimal::registry::geometric_planners());
    let _ = writeln!(
        s,
        "\nKinodynamic planners (scenes with a `system`, OMPL.app cfgs with controls):"
    );
    s += &planner_rows(&mut piano_kinodynamic::registry::PLANNERS.iter());
    let _ = writeln!(
        s,
        "\nArm planner (MotionBenchMaker problem sets only):\n  arm-rrt-connect  piano-arm's RRT-Connect on 8-lane SIMD collision checks"
    );
    let _ = writeln!(
        s,
        "\nSamplers (--sampler; for {}):\n  {}\n  local:DB, experience:DB (arm problems: piano learn's databases)",
        piano_sampling::param::sampler_planners(piano_sampling::registry::PLANNERS).join(", "),
        piano_sampling::sampler::SAMPLER_NAMES.join(", ")
    );
    let _ = writeln!(
        s,
        "\nObjectives (--param objective=NAME, optimising planners): {}",
        objectives().join(", ")
    );
    let _ = write!(
        s,
        "\nEach planner's parameters: piano plan SCENE --planner NAME --list-params"
    );
    s
}

/// The type of a parameter's values, in one word.
pub fn param_type(range: &ParamRange) -> &'static str {
    match range {
        ParamRange::Number | ParamRange::Positive | ParamRange::Interval { .. } => "real",
        ParamRange::Whole { .. } => "integer",
        ParamRange::Flag => "flag",
        ParamRange::Choice(_) => "choice",
        ParamRange::Ignored => "ignored",
    }
}

/// The parameters of a planner as a table: name (and aliases), type, range, and the
/// registry's description with the default.
pub fn params_table(params: &[ParamDef]) -> String {
    let rows: Vec<[String; 4]> = params
        .iter()
        .map(|d| {
            let name = if d.aliases.is_empty() {
                d.name.to_string()
            } else {
                format!("{} ({})", d.name, d.aliases.join(", "))
            };
            [
                name,
                param_type(&d.range).to_string(),
                d.range.describe(),
                d.doc.to_string(),
            ]
        })
        .collect();
    let mut w = [4, 4, 5];
    for r in &rows {
        for k in 0..3 {
            w[k] = w[k].max(r[k].chars().count());
        }
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<a$}  {:<b$}  {:<c$}  meaning and default",
        "name",
        "type",
        "range",
        a = w[0],
        b = w[1],
        c = w[2]
    );
    for r in &rows {
        let _ = writeln!(
            s,
            "{:<a$}  {:<b$}  {:<c$}  {}",
            r[0],
            r[1],
            r[2],
            r[3],
            a = w[0],
            b = w[1],
            c = w[2]
        );
    }
    s
}

/// The planner of any family (geometric, kinodynamic) named `name`.
pub fn find_planner(name: &str) -> Option<&'static PlannerInfo> {
    piano_optimal::registry::find_geometric(name).or_else(|| {
        piano_sampling::param::find_planner(piano_kinodynamic::registry::PLANNERS, name)
    })
}

/// The text after `piano pomdp --help`: piano-uncertainty's solvers.
pub fn pomdp_help() -> String {
    use piano_uncertainty::pomdp::registry::{ROLLOUTS, SOLVERS, SolverKind};
    let rows: Vec<(String, String)> = SOLVERS
        .iter()
        .map(|s| {
            let kind = match s.kind {
                SolverKind::Offline => "offline",
                SolverKind::Online => "online",
            };
            let aliases = if s.aliases.is_empty() {
                String::new()
            } else {
                format!(" (also {})", s.aliases.join(", "))
            };
            (s.name.to_string(), format!("{kind}: {}{aliases}", s.doc))
        })
        .collect();
    format!(
        "Solvers (--solver):\n{}\nRollouts of pomcp (--rollout): {}",
        table(&rows),
        ROLLOUTS.join(", ")
    )
}

/// The text after `piano pddl --help`: the searches and heuristics.
pub fn pddl_help() -> String {
    let rows = |v: Vec<(&str, &str)>| -> Vec<(String, String)> {
        v.into_iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    };
    format!(
        "Searches (--search):\n{}\nHeuristics (--heuristic):\n{}",
        table(&rows(pddl_searches())),
        table(&rows(pddl_heuristics()))
    )
    .trim_end()
    .to_string()
}

/// The text after `piano grid --help`: the algorithms.
pub fn grid_help() -> String {
    let rows: Vec<(String, String)> = GRID_ALGORITHMS
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    format!("Algorithms (--algo):\n{}", table(&rows))
        .trim_end()
        .to_string()
}

/// The text after `piano mdp --help`: the solvers.
pub fn mdp_help() -> String {
    let rows: Vec<(String, String)> = MDP_SOLVERS
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    format!("Solvers (--solver):\n{}", table(&rows))
        .trim_end()
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_planner_is_in_the_plan_help() {
        let help = plan_help();
        for p in piano_optimal::registry::geometric_planners()
            .chain(piano_kinodynamic::registry::PLANNERS.iter())
        {
            assert!(help.contains(&format!("  {}", p.name)), "{}", p.name);
        }
        for s in piano_sampling::sampler::SAMPLER_NAMES {
            assert!(help.contains(s), "{s}");
        }
        assert!(objectives().contains(&"length"), "{:?}", objectives());
    }

    #[test]
    fn pddl_names_parse_back() {
        for (name, _) in pddl_searches() {
            assert!(name == "sat" || piano_task::SearchAlgorithm::parse(name).is_some());
        }
        for (name, _) in pddl_heuristics() {
            assert!(piano_task::HeuristicKind::parse(name).is_some(), "{name}");
        }
    }
}

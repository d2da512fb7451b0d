//! Planners against outside truths: the optimal lengths Fast Downward (A* + LM-cut) found
//! for the fixture problems, and every plan replayed by two validators.

mod common;

use common::{check_plan, load, load_from, optimal_rows};
use piano_task::{
    HeuristicKind, Limits, SatEncoding, SatParams, SatStatus, SearchAlgorithm, SearchParams,
    SearchStatus, dimacs, satplan, search,
};
use std::path::PathBuf;

fn run(
    t: &piano_task::Task,
    algorithm: SearchAlgorithm,
    heuristic: HeuristicKind,
) -> piano_task::SearchResult {
    search(
        t,
        &SearchParams {
            algorithm,
            heuristic,
            ..Default::default()
        },
    )
}

/// Problems whose optimal A* runs stay fast in the (lightly optimised) test profile.
fn small(problem: &str) -> bool {
    ![
        "sokoban",
        "probLOGISTICS-4-0",
        "p03-pfile3",
        "driverlog,p03",
        "task02",
    ]
    .iter()
    .any(|s| problem.contains(s))
}

#[test]
fn astar_with_admissible_heuristics_finds_the_optimal_lengths() {
    let rows = optimal_rows(&common::fixtures().join("optimal-lengths.csv"));
    assert!(rows.len() >= 20);
    for (dom, prob, optimal) in rows {
        let (d, p, t) = load(&dom, &prob);
        let key = format!("{dom},{prob}");
        let heuristics: &[HeuristicKind] = if small(&key) {
            &[HeuristicKind::LmCut, HeuristicKind::Hmax]
        } else {
            &[HeuristicKind::LmCut]
        };
        for &h in heuristics {
            let r = run(&t, SearchAlgorithm::Astar, h);
            assert_eq!(r.status, SearchStatus::Solved, "{key} {h:?}");
            assert_eq!(r.plan.len(), optimal, "{key}: A* with {h:?} is not optimal");
            check_plan(&d, &p, &t, &r.plan);
        }
    }
}

#[test]
fn breadth_first_search_finds_the_optimal_lengths() {
    let rows = optimal_rows(&common::fixtures().join("optimal-lengths.csv"));
    for (dom, prob, optimal) in rows
        .into_iter()
        .filter(|r| r.2 <= 12 && !r.0.contains("driverlog") && !r.0.contains("depot"))
    {
        let (d, p, t) = load(&dom, &prob);
        let r = run(&t, SearchAlgorithm::Bfs, HeuristicKind::Blind);
        assert_eq!(r.status, SearchStatus::Solved, "{dom} {prob}");
        assert_eq!(r.plan.len(), optimal, "{dom} {prob}");
        check_plan(&d, &p, &t, &r.plan);
    }
}

#[test]
fn sequential_satplan_length_equals_the_optimal_length() {
    let rows = optimal_rows(&common::fixtures().join("optimal-lengths.csv"));
    let mut checked = 0;
    for (dom, prob, optimal) in rows.into_iter().filter(|r| r.2 <= 12) {
        let (d, p, t) = load(&dom, &prob);
        let r = satplan(&t, &SatParams::default());
        assert_eq!(r.status, SatStatus::Solved, "{dom} {prob}");
        assert_eq!(r.plan.len(), optimal, "{dom} {prob}: SATPlan length");
        assert_eq!(r.steps, optimal);
        check_plan(&d, &p, &t, &r.plan);
        checked += 1;
    }
    assert!(checked >= 10);
}

#[test]
fn forall_step_satplan_plans_are_valid_and_need_no_more_steps() {
    for (dom, prob, optimal) in [
        ("blocksworld", "probBLOCKS-4-0.pddl", 6),
        ("gripper", "prob01.pddl", 11),
        ("logistics", "probLOGISTICS-4-0.pddl", 20),
    ] {
        let (d, p, t) = load(dom, prob);
        let r = satplan(
            &t,
            &SatParams {
                encoding: SatEncoding::ForallStep,
                ..Default::default()
            },
        );
        assert_eq!(r.status, SatStatus::Solved, "{prob}");
        assert!(
            r.steps <= optimal,
            "{prob}: {} parallel steps > {optimal}",
            r.steps
        );
        assert!(r.plan.len() >= optimal, "{prob}: shorter than optimal?");
        check_plan(&d, &p, &t, &r.plan);
    }
}

#[test]
fn satplan_reports_no_plan_within_the_horizon() {
    let (_, _, t) = load("blocksworld", "probBLOCKS-5-0.pddl");
    let r = satplan(
        &t,
        &SatParams {
            max_steps: 11,
            ..Default::default()
        },
    );
    assert_eq!(r.status, SatStatus::NoPlanWithin(11));
    assert!(r.plan.is_empty());
}

#[test]
fn dimacs_output_is_satisfiable_exactly_from_the_optimal_horizon() {
    use batsat::{BasicSolver, Lit, SolverInterface, lbool};
    let (_, _, t) = load("blocksworld", "p00-sussman.pddl");
    for (k, want) in [(5, lbool::FALSE), (6, lbool::TRUE)] {
        let cnf = dimacs(&t, k, SatEncoding::Sequential);
        let header = cnf.lines().find(|l| l.starts_with("p cnf ")).unwrap();
        let nums: Vec<usize> = header[6..]
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        let clauses: Vec<Vec<i32>> = cnf
            .lines()
            .filter(|l| !l.starts_with('c') && !l.starts_with('p'))
            .map(|l| {
                l.split_whitespace()
                    .map(|x| x.parse::<i32>().unwrap())
                    .take_while(|&x| x != 0)
                    .collect()
            })
            .collect();
        assert_eq!(clauses.len(), nums[1], "clause count in the header");
        let mut s = BasicSolver::default();
        let vars: Vec<batsat::Var> = (0..nums[0]).map(|_| s.new_var_default()).collect();
        for c in clauses {
            let mut lits: Vec<Lit> = c
                .iter()
                .map(|&l| Lit::new(vars[l.unsigned_abs() as usize - 1], l > 0))
                .collect();
            s.add_clause_reuse(&mut lits);
        }
        assert_eq!(s.solve_limited(&[]), want, "horizon {k}");
    }
}

#[test]
fn greedy_and_weighted_searches_solve_every_fixture_with_valid_plans() {
    let root = common::fixtures();
    let mut dirs: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    let mut solved = 0;
    for dir in dirs {
        if dir.ends_with("extra") {
            continue;
        }
        let mut probs: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.ends_with(".pddl") && n != "domain.pddl")
            .collect();
        probs.sort();
        for prob in probs {
            let (d, p, t) = load_from(&dir, &prob);
            for (alg, h) in [
                (SearchAlgorithm::Gbfs, HeuristicKind::Hff),
                (SearchAlgorithm::Gbfs, HeuristicKind::Hadd),
                (SearchAlgorithm::WeightedAstar, HeuristicKind::Hff),
            ] {
                let r = run(&t, alg, h);
                assert_eq!(r.status, SearchStatus::Solved, "{prob} {alg:?} {h:?}");
                check_plan(&d, &p, &t, &r.plan);
                solved += 1;
            }
        }
    }
    assert!(solved >= 3 * 23);
}

#[test]
fn the_same_command_gives_the_same_plan() {
    let (_, _, t) = load("logistics", "probLOGISTICS-4-0.pddl");
    let a = run(&t, SearchAlgorithm::Gbfs, HeuristicKind::Hff);
    let b = run(&t, SearchAlgorithm::Gbfs, HeuristicKind::Hff);
    assert_eq!(a.plan, b.plan);
    assert_eq!(a.stats, b.stats);
    let s1 = satplan(&t, &SatParams::default());
    let s2 = satplan(&t, &SatParams::default());
    assert_eq!(s1.plan, s2.plan);
}

#[test]
fn action_costs_are_read_and_optimal_searches_agree_on_the_cheapest_cost() {
    // Uniform-cost search (A* with the blind heuristic) is the reference for the optimal cost.
    let (d, p, t) = load("extra/elevators-opt08-costs", "p01.pddl");
    assert!(!t.unit_cost);
    assert!(
        t.operators.iter().any(|o| o.cost > 1),
        "travel costs come from the function values"
    );
    let blind = run(&t, SearchAlgorithm::Astar, HeuristicKind::Blind);
    let lmcut = run(&t, SearchAlgorithm::Astar, HeuristicKind::LmCut);
    let hmax = run(&t, SearchAlgorithm::Astar, HeuristicKind::Hmax);
    assert_eq!(blind.status, SearchStatus::Solved);
    let c = check_plan(&d, &p, &t, &blind.plan);
    assert_eq!(check_plan(&d, &p, &t, &lmcut.plan), c);
    assert_eq!(check_plan(&d, &p, &t, &hmax.plan), c);
    assert!(lmcut.stats.expanded < blind.stats.expanded);
    let gbfs = run(&t, SearchAlgorithm::Gbfs, HeuristicKind::Hff);
    assert!(check_plan(&d, &p, &t, &gbfs.plan) >= c);

    let (d, p, t) = load("extra/sokoban-opt08-costs", "p01.pddl");
    let r = run(&t, SearchAlgorithm::Gbfs, HeuristicKind::Hff);
    assert_eq!(r.status, SearchStatus::Solved);
    check_plan(&d, &p, &t, &r.plan);
}

#[test]
fn limits_stop_a_search_and_say_so() {
    let (_, _, t) = load("blocksworld", "probBLOCKS-6-0.pddl");
    let r = search(
        &t,
        &SearchParams {
            algorithm: SearchAlgorithm::Bfs,
            limits: Limits {
                max_expansions: Some(64),
                ..Default::default()
            },
            ..Default::default()
        },
    );
    assert_eq!(r.status, SearchStatus::LimitReached);
    assert!(r.plan.is_empty());
}

/// The shared benchmark set: `PIANO_PDDL_BENCHMARKS` or `../shared/benchmarks/pddl`
/// beside the workspace.
fn shared_benchmarks() -> PathBuf {
    std::env::var_os("PIANO_PDDL_BENCHMARKS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/benchmarks/pddl"
            ))
        })
}

/// The expansion budget of A* with LM-cut per problem of the shared set: the most any
/// problem of the default run needs is 372 610 (gripper prob05); rovers p05 needs
/// 262 505 and blocksworld probBLOCKS-10-0 234 726.
const ASTAR_EXPANSIONS: u64 = 400_000;

/// Problems the default run checks with GBFS only: A* with LM-cut takes more than five
/// minutes on each in the dev profile. `PIANO_PDDL_FULL=1` checks them too, without an
/// expansion budget.
const ASTAR_TOO_SLOW: &[&str] = &["visitall/problem06-full.pddl"];

/// The shared set: GBFS with h_FF solves every problem with a plan both validators
/// accept, and A* with LM-cut finds the optimal length Fast Downward found, within
/// [`ASTAR_EXPANSIONS`] (failing, not skipping, when it runs out).
#[test]
#[ignore = "needs ../shared/benchmarks/pddl"]
fn shared_benchmarks_gbfs_solves_and_astar_is_optimal() {
    let root = shared_benchmarks();
    let csv = root.join("optimal-lengths.csv");
    assert!(
        csv.is_file(),
        "{} not found: put the shared set at ../shared/benchmarks/pddl or set PIANO_PDDL_BENCHMARKS",
        csv.display()
    );
    let full = std::env::var_os("PIANO_PDDL_FULL").is_some_and(|v| v == "1");
    let rows = optimal_rows(&csv);
    assert!(rows.len() >= 60, "{} rows in {}", rows.len(), csv.display());
    // The problems are independent: spread them over the cores (CI runs this test alone).
    let optimal_checked = piano_testkit::threads::map_in_parallel(rows, |(dom, prob, optimal)| {
        let (d, p, t) = load_from(&root.join(&dom), &prob);
        let g = run(&t, SearchAlgorithm::Gbfs, HeuristicKind::Hff);
        assert_eq!(g.status, SearchStatus::Solved, "{dom} {prob}: GBFS");
        check_plan(&d, &p, &t, &g.plan);
        if !full && ASTAR_TOO_SLOW.contains(&format!("{dom}/{prob}").as_str()) {
            return false;
        }
        let r = search(
            &t,
            &SearchParams {
                algorithm: SearchAlgorithm::Astar,
                heuristic: HeuristicKind::LmCut,
                limits: Limits {
                    max_expansions: (!full).then_some(ASTAR_EXPANSIONS),
                    ..Default::default()
                },
                ..Default::default()
            },
        );
        assert_eq!(
            r.status,
            SearchStatus::Solved,
            "{dom} {prob}: A* with LM-cut, {} expansions",
            r.stats.expanded
        );
        assert_eq!(r.plan.len(), optimal, "{dom} {prob}: A* is not optimal");
        check_plan(&d, &p, &t, &r.plan);
        true
    })
    .into_iter()
    .filter(|&checked| checked)
    .count();
    assert!(
        optimal_checked >= 59,
        "{optimal_checked} optimal lengths checked"
    );
}

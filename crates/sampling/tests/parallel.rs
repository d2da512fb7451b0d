//! Planners with parallel parts give the same answer on any number of threads: the same
//! path, the same graph size, iterations and number of collision checks on 1, 2, 3 and 8
//! threads (more threads than this machine has cores included).

use piano_collision::scene::Scene;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{StateSpace, seeded_rng};
use piano_sampling::contract::record_run;
use piano_sampling::portfolio::{Portfolio, PortfolioParams, Winner};
use piano_sampling::{LazyPrm, Planner, Prm, PrmParams, RrtConnect, RrtConnectParams, Termination};
use std::path::Path;

fn scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes")
            .join(name),
    )
    .unwrap()
}

/// Runs the planners `make` builds on `problem` from each seed on 1, 2, 3 and 8 threads
/// and asserts that every run solves it and that all of them report the same.
fn same_on_any_threads<S: StateSpace + 'static>(
    what: &str,
    problem: &PlanningProblem<S>,
    make: &(dyn Fn() -> Box<dyn Planner<S>> + Sync),
    iterations: u64,
    seeds: &[u64],
) {
    piano_testkit::threads::same_on_any_threads(what, seeds, |seed| {
        let record = record_run(problem, make().as_mut(), iterations, seed);
        assert!(
            record.path.is_some(),
            "{what}: the planner solves the fixture"
        );
        record
    });
}

#[test]
fn prm_gives_the_same_roadmap_and_path_on_any_number_of_threads() {
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    let prm2 = || Box::new(Prm::new(PrmParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("PRM, R2", &r2, &prm2, 20_000, &[1, 2]);
    let prm3 = || Box::new(Prm::new(PrmParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("PRM, SE2", &se2, &prm3, 20_000, &[1, 2]);
}

#[test]
fn prm_gives_the_same_roadmap_on_any_number_of_threads_in_long_rounds() {
    // No path exists: PRM grows for the whole budget, into rounds of some 180 iterations.
    let enclosed = scene("unsolvable/enclosed_goal.scene.json")
        .r2_problem()
        .unwrap();
    piano_testkit::threads::same_on_any_threads("PRM, enclosed goal", &[1, 2], |seed| {
        let mut prm = Prm::new(PrmParams::default());
        let record = record_run(&enclosed, &mut prm, 3_000, seed);
        assert!(record.path.is_none() && record.stats.iterations == 3_000);
        (record, prm.roadmap(enclosed.si.space()))
    });
}

/// PRM's validity and motion checks to a first solution, summed over `seeds`, with its
/// rounds and with one iteration at a time (the sequential PRM).
fn checks_to_a_first_solution<S: StateSpace + 'static>(
    what: &str,
    problem: &PlanningProblem<S>,
    seeds: std::ops::Range<u64>,
) -> [[u64; 2]; 2] {
    let mut sums = [[0; 2]; 2];
    for seed in seeds {
        let sequential = record_run(
            problem,
            &mut Prm::new(PrmParams::default()).with_max_round(1),
            200_000,
            seed,
        );
        let rounds = record_run(problem, &mut Prm::new(PrmParams::default()), 200_000, seed);
        assert!(sequential.path.is_some() && rounds.path.is_some(), "{what}");
        // Up to 32 iterations the rounds are single iterations: the sequential PRM.
        if sequential.stats.iterations <= 32 {
            assert_eq!(sequential, rounds, "{what}, seed {seed}");
        }
        for (sum, r) in sums.iter_mut().zip([&sequential, &rounds]) {
            sum[0] += r.checks.state_checks;
            sum[1] += r.checks.motion_checks;
        }
    }
    sums
}

#[test]
fn prm_rounds_spend_about_the_checks_of_the_sequential_prm() {
    // Rounds of at least 16 iterations spent 31 % more state checks and 37 % more motion
    // checks than the sequential PRM on point_maze over these seeds (7 % and 11 % on
    // piano_movers): these queries are solved in some 40 and 120 iterations.
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    for (what, [sequential, rounds]) in [
        ("point_maze", checks_to_a_first_solution("R2", &r2, 0..30)),
        (
            "piano_movers",
            checks_to_a_first_solution("SE2", &se2, 0..30),
        ),
    ] {
        for (kind, (s, r)) in ["state", "motion"]
            .iter()
            .zip(sequential.iter().zip(&rounds))
        {
            assert!(
                (*r as f64) <= 1.1 * *s as f64,
                "{what}: {r} {kind} checks with rounds, {s} one iteration at a time"
            );
        }
    }
}

#[test]
fn lazy_prm_gives_the_same_roadmap_and_path_on_any_number_of_threads() {
    let r2 = scene("point_maze.scene.json").r2_problem().unwrap();
    let lazy = || Box::new(LazyPrm::new(PrmParams::default())) as Box<dyn Planner<_>>;
    same_on_any_threads("Lazy PRM, R2", &r2, &lazy, 20_000, &[1, 2, 3, 4]);
}

/// Members with a budget too small for many seeds (RRT-Connect needs 700-5 600
/// iterations on piano_movers): the winner is a later member, so the
/// rule (lowest index that succeeds) and the cancellation of members above it matter.
fn small_budget_portfolio(winner: Winner) -> PortfolioParams {
    PortfolioParams {
        members: 8,
        member_iterations: 1_500,
        winner,
    }
}

#[test]
fn the_portfolio_gives_the_same_winner_path_and_counts_on_any_number_of_threads() {
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    for winner in [Winner::FirstSolved, Winner::Shortest] {
        let make = move || {
            Box::new(Portfolio::new(small_budget_portfolio(winner), || {
                Box::new(RrtConnect::new(RrtConnectParams::default())) as Box<dyn Planner<_>>
            })) as Box<dyn Planner<_>>
        };
        same_on_any_threads("portfolio, SE2", &se2, &make, 1_000_000, &[1, 2, 3]);
    }
}

#[test]
fn the_first_solved_portfolio_answers_as_its_members_tried_one_after_another() {
    let se2 = scene("piano_movers.scene.json").se2_problem().unwrap();
    let params = small_budget_portfolio(Winner::FirstSolved);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let mut found_a_late_winner = false;
    for seed in [1, 2, 3, 4] {
        let mut portfolio = Portfolio::new(params.clone(), || {
            Box::new(RrtConnect::new(RrtConnectParams::default())) as Box<dyn Planner<_>>
        });
        se2.si.reset_counts();
        let out = pool.install(|| {
            portfolio.solve(&se2, &mut Termination::unlimited(), &mut seeded_rng(seed))
        });
        let counts = se2.si.counts();
        // The sequential reading of the rule, with plain RRT-Connect runs (after the
        // portfolio's own check of the start and the goal).
        se2.si.reset_counts();
        assert_eq!(piano_sampling::planner::check_start_and_goal(&se2), None);
        let mut iterations = 0;
        let mut expect = None;
        for (i, &sub) in portfolio.seeds().iter().enumerate() {
            let mut p = RrtConnect::new(RrtConnectParams::default());
            let o = p.solve(
                &se2,
                &mut Termination::iterations(params.member_iterations),
                &mut seeded_rng(sub),
            );
            iterations += o.stats.iterations;
            if o.status.is_exact() {
                expect = Some((i, o.path));
                break;
            }
        }
        let (i, path) = expect.expect("one of 8 members solves piano_movers");
        found_a_late_winner |= i > 0;
        assert_eq!(portfolio.winner(), Some(i), "seed {seed}");
        assert_eq!(out.path, path, "seed {seed}");
        assert_eq!(out.stats.iterations, iterations, "seed {seed}");
        assert_eq!(counts, se2.si.counts(), "seed {seed}");
    }
    assert!(
        found_a_late_winner,
        "the budget is small enough that member 0 sometimes fails"
    );
}

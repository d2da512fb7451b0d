//! `--suite parallel`: the speed-up of piano's deterministic parallelism, 1 thread against
//! 2 (and the machine's cores, if more), side by side in one run, with a check that every
//! run gives the same answer on every thread count.
//!
//! Workloads: value iteration on a large random MDP (synchronous sweeps, states in
//! parallel), PRM to a first solution on scene fixtures (a milestone's motions checked in
//! parallel), FMT*, PRM* and BIT* with an iteration budget (expansions / motion checks /
//! a batch's samples in parallel), a first-solved portfolio of RRT-Connect members, PBVI on hallway (a round's
//! backups in parallel) and the runner's own loop (seeded runs as parallel tasks, as
//! `--jobs` runs them). From each measured speed-up S on p threads the serial fraction
//! f = (1/S − 1/p) / (1 − 1/p) follows (Amdahl), and with it the predicted speed-up
//! 1 / (f + (1 − f)/q) at q = 16 and 64 cores; the table prints both.

use crate::BenchArgs;
use crate::report::{markdown_table, median, write_file};
use piano_collision::scene::Scene;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{StateSpace, seeded_rng};
use piano_optimal::{BitStar, BitStarParams, FmtStar, FmtStarParams, PrmStar, PrmStarParams};
use piano_sampling::portfolio::{Portfolio, PortfolioParams};
use piano_sampling::{
    Planner, Prm, PrmParams, RrtConnect, RrtConnectParams, Stopwatch, Termination,
};
use piano_uncertainty::mdp::{ValueIterationParams, random_mdp, value_iteration};
use rayon::prelude::*;
use std::path::PathBuf;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
}

/// Times `work` `runs` times on each thread count; returns the median seconds per count
/// and checks that every run's answer equals the first one's.
fn measure(
    threads: &[usize],
    runs: usize,
    work: &(dyn Fn(usize) -> String + Sync),
) -> Result<Vec<f64>, String> {
    let mut reference: Option<String> = None;
    let mut medians = Vec::new();
    for &t in threads {
        let p = pool(t);
        let mut times = Vec::new();
        for run in 0..runs {
            let watch = Stopwatch::start();
            let answer = p.install(|| work(run));
            times.push(watch.elapsed_s());
            if run == 0 {
                match &reference {
                    None => reference = Some(answer),
                    Some(r) if *r != answer => {
                        return Err(format!("the answer on {t} threads differs from 1 thread's"));
                    }
                    Some(_) => {}
                }
            }
        }
        medians.push(median(&times).unwrap_or(f64::NAN));
    }
    Ok(medians)
}

fn prm_answer<S: StateSpace + 'static>(problem: &PlanningProblem<S>, seed: u64) -> String {
    let mut prm = Prm::new(PrmParams::default());
    let out = prm.solve(
        problem,
        &mut Termination::iterations(200_000),
        &mut seeded_rng(seed),
    );
    format!(
        "{:?} {} {} {:?}",
        out.status,
        prm.milestone_count(),
        prm.edge_count(),
        out.path.map(|p| problem.si.path_length(&p).to_bits())
    )
}

/// A planner's answer (status, graph size, path length as bits) after `iterations`.
fn planner_answer<S: StateSpace + 'static>(
    problem: &PlanningProblem<S>,
    planner: &mut dyn Planner<S>,
    iterations: u64,
    seed: u64,
) -> String {
    let out = planner.solve(
        problem,
        &mut Termination::iterations(iterations),
        &mut seeded_rng(seed),
    );
    format!(
        "{:?} {:?} {:?}",
        out.status,
        out.stats,
        out.path.map(|p| problem.si.path_length(&p).to_bits())
    )
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut threads = vec![1, 2];
    if cores > 2 {
        threads.push(cores);
    }
    let runs = args.runs.max(1);
    let mut rows = Vec::new();
    let mut row = |name: &str, medians: &[f64]| {
        let s2 = medians[0] / medians[1];
        let serial = ((1.0 / s2 - 0.5) / 0.5).clamp(0.0, 1.0);
        let predict = |q: f64| 1.0 / (serial + (1.0 - serial) / q);
        let mut cells = vec![name.to_string()];
        cells.extend(medians.iter().map(|m| format!("{m:.4}")));
        cells.push(format!("{s2:.2}"));
        cells.push(format!("{serial:.3}"));
        cells.push(format!("{:.1}", predict(16.0)));
        cells.push(format!("{:.1}", predict(64.0)));
        eprintln!("{}", cells.join("  "));
        rows.push(cells);
    };

    let mdp = random_mdp(200_000, 4, None, &mut seeded_rng(args.seed));
    let params = ValueIterationParams {
        epsilon: 1e-3,
        ..ValueIterationParams::default()
    };
    let medians = measure(&threads, runs, &|_| {
        let s = value_iteration(&mdp, &params);
        format!(
            "{} {:?}",
            s.iterations,
            s.values.iter().map(|v| v.to_bits()).sum::<u64>()
        )
    })?;
    row("value iteration, 200 000 states x 4 actions", &medians);

    let dir = args
        .data
        .clone()
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenes"));
    let load = |name: &str| Scene::load(&dir.join(name)).map_err(|e| e.to_string());
    let piano = load("piano_movers.scene.json")?
        .se2_problem()
        .map_err(|e| e.to_string())?;
    let medians = measure(&threads, runs, &|run| {
        prm_answer(&piano, args.seed + run as u64)
    })?;
    row("PRM to a first solution, piano_movers (SE(2))", &medians);
    let window = load("window_se3.scene.json")?
        .se3_problem()
        .map_err(|e| e.to_string())?;
    let medians = measure(&threads, runs, &|run| {
        prm_answer(&window, args.seed + run as u64)
    })?;
    row(
        "PRM to a first solution, window_se3 (SE(3) meshes)",
        &medians,
    );

    let fmt = FmtStarParams {
        anytime: false,
        ..FmtStarParams::default()
    };
    let medians = measure(&threads, runs, &|run| {
        planner_answer(
            &window,
            &mut FmtStar::new(fmt.clone()),
            100_000,
            args.seed + run as u64,
        )
    })?;
    row(
        "FMT* to its first solution (1000 samples), window_se3",
        &medians,
    );
    let medians = measure(&threads, runs, &|run| {
        planner_answer(
            &window,
            &mut PrmStar::new(PrmStarParams::default()),
            1_000,
            args.seed + run as u64,
        )
    })?;
    row("PRM*, 1000 iterations, window_se3", &medians);
    let medians = measure(&threads, runs, &|run| {
        planner_answer(
            &window,
            &mut BitStar::new(BitStarParams::default()),
            3_000,
            args.seed + run as u64,
        )
    })?;
    row(
        "BIT*, 3000 iterations (batches of 100 samples), window_se3",
        &medians,
    );
    let portfolio = PortfolioParams {
        members: 4,
        member_iterations: 1_500,
        ..PortfolioParams::default()
    };
    let medians = measure(&threads, runs, &|run| {
        let mut p = Portfolio::new(portfolio.clone(), || {
            Box::new(RrtConnect::new(RrtConnectParams::default())) as Box<dyn Planner<_>>
        });
        planner_answer(&piano, &mut p, 1_000_000, args.seed + run as u64)
    })?;
    row(
        "portfolio: first of 4 RRT-Connect members (1 500 iterations each) to solve, piano_movers",
        &medians,
    );
    let hallway = piano_uncertainty::pomdp::read_pomdp_file(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/pomdp/hallway.POMDP"),
        &piano_uncertainty::pomdp::ModelOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    let pbvi_params = piano_uncertainty::pomdp::PbviParams {
        budget: piano_uncertainty::Budget::iterations(5),
        backups_per_expansion: 3,
        max_beliefs: 300,
        ..Default::default()
    };
    let medians = measure(&threads, runs, &|_| {
        let s = piano_uncertainty::pomdp::pbvi(&hallway, &pbvi_params, &mut seeded_rng(args.seed))
            .map(|s| (s.policy.vectors.len(), s.lower_bound.map(f64::to_bits)));
        format!("{s:?}")
    })?;
    row(
        "PBVI on hallway (5 expansions, up to 300 beliefs)",
        &medians,
    );
    let medians = measure(&threads, runs, &|run| {
        let seeds: Vec<u64> = (0..8).collect();
        let answers: Vec<String> = seeds
            .par_iter()
            .with_max_len(1)
            .copied()
            .map(|i| {
                planner_answer(
                    &window,
                    &mut RrtConnect::new(RrtConnectParams::default()),
                    100_000,
                    args.seed + 8 * run as u64 + i,
                )
            })
            .collect();
        answers.join(";")
    })?;
    row(
        "runner loop: 8 seeded RRT-Connect runs as parallel tasks, window_se3",
        &medians,
    );

    let mut header: Vec<String> = vec!["workload".into()];
    header.extend(threads.iter().map(|t| format!("median s, {t} thr")));
    header.extend(
        [
            "speed-up at 2",
            "serial fraction",
            "predicted at 16",
            "predicted at 64",
        ]
        .map(String::from),
    );
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let table = markdown_table(&header, &rows);
    println!("{table}");
    write_file(&args.out_dir(), "summary.md", &table)
}

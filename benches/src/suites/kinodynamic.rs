//! `--suite kinodynamic`: piano's kinodynamic planners on the project's fixtures (a car in
//! a parking lot, a car in a maze, a double integrator through a corridor) and, with
//! `--data DIR`, on OMPL.app's two control problems (`2D/Maze_kcar.cfg`,
//! `2D/BugTrap_dcar.cfg`) at goal tolerance 1.0. With `--peer PATH/ompl_bench` OMPL's
//! control RRT, KPIECE1 and SST run on the same cfgs in the same session, and every
//! trajectory piano returns on them is replayed by OMPL (`ompl_bench replay`).
//!
//! ```text
//! cargo xtask bench --suite kinodynamic --data ../shared/benchmarks/omplapp \
//!     --peer /tmp/ompl-bench/ompl_bench --runs 10 --time-limit 20
//! ```
//!
//! Outputs under `--out` (default `bench-results/kinodynamic/`): `runs.csv` (one row per
//! run) and `summary.md` (per problem and planner: success rate, median time to the first
//! exact solution with failures counted at the limit — OMPL's convention in the harness —,
//! median goal distance of all returned trajectories, exact or approximate, median
//! duration; the peer's figures and the ratios beside them).

use crate::BenchArgs;
use crate::report::{
    csv_field, machine_description, median, progress, thread_cpu_seconds, write_file,
};
use piano_collision::omplapp::OmplAppProblem;
use piano_collision::scene::Scene;
use piano_cspace::{Real, SE2Space, StateSpace, seeded_rng};
use piano_kinodynamic::registry::{canonical_name, make_planner, ompl_name};
use piano_kinodynamic::spec::{AnyProblem, problem_from_cfg, problem_from_scene};
use piano_kinodynamic::{ControlSystem, KinoProblem, StateOf, Trajectory, replay};
use piano_sampling::Termination;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The project's kinodynamic fixtures.
pub const FIXTURES: &[&str] = &[
    "parking_lot.scene.json",
    "car_maze.scene.json",
    "double_integrator_corridor.scene.json",
];

/// OMPL.app's control problems (relative to `--data`).
pub const CFGS: &[&str] = &["2D/Maze_kcar.cfg", "2D/BugTrap_dcar.cfg"];

/// The default planners (OMPL's counterpart: `rrt`, `kpiece`, `sst`, none for best-of-m).
pub const DEFAULT_PLANNERS: &[&str] = &["kino-rrt", "kino-rrt-best", "kpiece", "sst"];

/// One run.
#[derive(Clone, Debug)]
struct Run {
    problem: String,
    planner: String,
    seed: u64,
    status: String,
    exact: bool,
    time: Real,
    cpu_time: Real,
    first_solution: Option<Real>,
    goal_distance: Option<Real>,
    duration: Option<Real>,
    steps: Option<u64>,
    chord: Option<Real>,
    cost: Option<Real>,
    graph_states: usize,
    collision_checks: u64,
    replay_valid: Option<bool>,
    peer_replay_valid: Option<bool>,
    controls: Option<Vec<([Real; 2], Real)>>,
}

struct Problem {
    name: String,
    cfg: Option<PathBuf>,
    any: AnyProblem,
}

/// SE(2) distance (weight 0.5) between consecutive step ends, as the harness computes
/// `se2_chord_length`.
fn chord<Sys: ControlSystem>(
    p: &KinoProblem<Sys>,
    t: &Trajectory<StateOf<Sys>, Sys::Control>,
) -> Real {
    let se2 = SE2Space::try_new([-1e9; 2], [1e9; 2], 0.5).expect("valid");
    let prop = p.propagator();
    let mut s = t.start.clone();
    let mut total = 0.0;
    for seg in &t.segments {
        for _ in 0..seg.steps {
            let n = prop.step(&s, &seg.control);
            total += se2.distance(&p.system.pose(&s), &p.system.pose(&n));
            s = n;
        }
    }
    total
}

fn run_once<Sys: ControlSystem>(
    problem: &KinoProblem<Sys>,
    name: &str,
    planner: &str,
    seed: u64,
    limit: Real,
) -> Result<Run, String>
where
    Sys::Space: Clone,
{
    let problem = problem.with_fresh_counters();
    let mut p = make_planner::<Sys>(planner, &[]).map_err(|e| e.to_string())?;
    let mut termination = Termination::time(limit);
    let mut rng = seeded_rng(seed);
    let cpu0 = thread_cpu_seconds();
    let clock = Instant::now();
    let outcome = p.solve(&problem, &mut termination, &mut rng);
    let time = clock.elapsed().as_secs_f64();
    let cpu_time = thread_cpu_seconds() - cpu0;
    let checks = problem.si.counts().state_checks;
    let step = problem.propagation.step;
    let t = outcome.trajectory.as_ref();
    let replay_valid = t.map(|t| {
        let si = problem.si.at_resolution(problem.si.resolution());
        let r = replay(&problem, &si, t);
        r.is_valid() && (r.reached || !outcome.status.is_exact())
    });
    Ok(Run {
        problem: name.to_string(),
        planner: p.name().to_string(),
        seed,
        status: format!("{:?}", outcome.status),
        exact: outcome.status.is_exact(),
        time,
        cpu_time,
        first_solution: outcome.first_solution_time,
        goal_distance: t.map(|_| outcome.goal_distance),
        duration: t.map(|t| t.duration(step)),
        steps: t.map(|t| t.steps()),
        chord: t.map(|t| chord(&problem, t)),
        cost: outcome.cost,
        graph_states: outcome.stats.graph_states,
        collision_checks: checks,
        replay_valid,
        peer_replay_valid: None,
        controls: t.map(|t| {
            t.segments
                .iter()
                .map(|s| {
                    let u = s.control.as_ref();
                    ([u[0], u[1]], s.steps as Real * step)
                })
                .collect()
        }),
    })
}

fn run_problem(p: &Problem, planner: &str, seed: u64, limit: Real) -> Result<Run, String> {
    match &p.any {
        AnyProblem::KinematicCar(k) => run_once(k, &p.name, planner, seed, limit),
        AnyProblem::Unicycle(k) => run_once(k, &p.name, planner, seed, limit),
        AnyProblem::DynamicCar(k) => run_once(k, &p.name, planner, seed, limit),
        AnyProblem::DoubleIntegrator(k) => run_once(k, &p.name, planner, seed, limit),
    }
}

fn load(args: &BenchArgs) -> Result<Vec<Problem>, String> {
    let keep = |name: &str| {
        args.problems.is_empty() || args.problems.iter().any(|f| name.contains(f.as_str()))
    };
    let mut out = Vec::new();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/kinodynamic");
    for f in FIXTURES {
        if !keep(f) {
            continue;
        }
        let scene = Scene::load(&dir.join(f)).map_err(|e| e.to_string())?;
        let any = problem_from_scene(&scene)
            .map_err(|e| e.to_string())?
            .ok_or_else(|| format!("{f}: no system"))?;
        out.push(Problem {
            name: scene.name().to_string(),
            cfg: None,
            any,
        });
    }
    if let Some(data) = &args.data {
        for rel in CFGS {
            if !keep(rel) {
                continue;
            }
            let path = data.join(rel);
            let cfg = OmplAppProblem::load(&path).map_err(|e| e.to_string())?;
            let any = problem_from_cfg(&cfg, &path, Some(1.0)).map_err(|e| e.to_string())?;
            out.push(Problem {
                name: cfg.name.clone(),
                cfg: Some(path),
                any,
            });
        }
    }
    Ok(out)
}

/// The peer's JSON line for one cfg and planner.
fn run_peer(
    bin: &Path,
    out: &Path,
    cfg: &Path,
    planner: &str,
    args: &BenchArgs,
) -> Option<serde_json::Value> {
    let logs = out.join("ompl-logs");
    std::fs::create_dir_all(&logs).ok()?;
    let stem = cfg.file_stem()?.to_string_lossy().to_string();
    let log = logs.join(format!("{stem}_{planner}.log"));
    let output = Command::new(bin)
        .env("OMPL_BENCH_GOAL_TOLERANCE", "1.0")
        .arg("bench")
        .arg(cfg)
        .arg(planner)
        .arg(args.time_limit.to_string())
        .arg(args.runs.to_string())
        .arg(&log)
        .arg("0.01")
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&output.stdout);
    let line = text
        .lines()
        .rev()
        .find(|l| l.trim_start().starts_with('{'))?;
    serde_json::from_str(line).ok()
}

/// Replays a piano trajectory with OMPL (`ompl_bench replay`).
fn peer_replay(bin: &Path, out: &Path, cfg: &Path, run: &Run) -> Option<bool> {
    let controls = run.controls.as_ref()?;
    let dir = out.join("controls");
    std::fs::create_dir_all(&dir).ok()?;
    let file = dir.join(format!(
        "{}_{}_{}.controls",
        run.problem, run.planner, run.seed
    ));
    let mut text = format!(
        "# piano {} seed {}\n# u0 u1 duration\n",
        run.planner, run.seed
    );
    for (u, d) in controls {
        writeln!(text, "{} {} {}", u[0], u[1], d).unwrap();
    }
    std::fs::write(&file, text).ok()?;
    let output = Command::new(bin)
        .env("OMPL_BENCH_GOAL_TOLERANCE", "1.0")
        .arg("replay")
        .arg(cfg)
        .arg(&file)
        .output()
        .ok()?;
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).ok()?;
    // An approximate solution cannot reach the goal; check it for validity only.
    let ok = if run.exact {
        json["valid"].as_bool() == Some(true)
    } else {
        json["invalid_states"].as_u64() == Some(0)
            && json["controls_out_of_bounds"].as_u64() == Some(0)
    };
    if !ok {
        eprintln!(
            "piano-bench: OMPL's replay rejects {}: {}",
            file.display(),
            String::from_utf8_lossy(&output.stdout).trim()
        );
    }
    Some(ok)
}

fn fmt(x: Option<Real>) -> String {
    x.map_or("-".into(), |v| format!("{v:.3}"))
}

fn ratio(peer: Option<Real>, ours: Option<Real>) -> String {
    match (peer, ours) {
        (Some(p), Some(o)) if o > 0.0 => format!("{:.2}×", p / o),
        _ => "-".into(),
    }
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let problems = load(args)?;
    let planners: Vec<String> = if args.planners.is_empty() {
        DEFAULT_PLANNERS.iter().map(|s| s.to_string()).collect()
    } else {
        args.planners
            .iter()
            .map(|p| {
                canonical_name(p)
                    .map(str::to_string)
                    .ok_or_else(|| format!("unknown kinodynamic planner {p:?}"))
            })
            .collect::<Result<_, _>>()?
    };
    let out = args.out_dir();
    let machine = machine_description();
    let total = (problems.len() * planners.len() * args.runs) as u64;
    let bar = progress(total, "kinodynamic");
    let mut runs: Vec<Run> = Vec::new();
    let mut peers: Vec<(String, String, serde_json::Value)> = Vec::new();
    for p in &problems {
        for planner in &planners {
            bar.set_message(format!("{} {planner}", p.name));
            for i in 0..args.runs {
                let mut r = run_problem(p, planner, args.seed + i as u64, args.time_limit)?;
                if let (Some(bin), Some(cfg)) = (&args.peer, &p.cfg) {
                    r.peer_replay_valid = peer_replay(bin, &out, cfg, &r);
                }
                runs.push(r);
                bar.inc(1);
            }
            if let (Some(bin), Some(cfg), Some(ompl)) = (&args.peer, &p.cfg, ompl_name(planner)) {
                bar.set_message(format!("{} OMPL {ompl}", p.name));
                if let Some(v) = run_peer(bin, &out, cfg, ompl, args) {
                    peers.push((p.name.clone(), planner.clone(), v));
                } else {
                    eprintln!(
                        "piano-bench: the OMPL harness failed on {} with {ompl}",
                        p.name
                    );
                }
            }
        }
    }
    bar.finish_and_clear();

    let mut csv = String::from(
        "problem,planner,seed,status,exact,time_s,cpu_time_s,first_solution_s,goal_distance,duration,steps,se2_chord_length,cost,graph_states,collision_checks,replay_valid,ompl_replay_valid\n",
    );
    for r in &runs {
        writeln!(
            csv,
            "{},{},{},{},{},{:.6},{:.6},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.problem),
            r.planner,
            r.seed,
            r.status,
            r.exact,
            r.time,
            r.cpu_time,
            r.first_solution
                .map_or(String::new(), |v| format!("{v:.6}")),
            r.goal_distance.map_or(String::new(), |v| format!("{v:.6}")),
            r.duration.map_or(String::new(), |v| format!("{v:.6}")),
            r.steps.map_or(String::new(), |v| v.to_string()),
            r.chord.map_or(String::new(), |v| format!("{v:.6}")),
            r.cost.map_or(String::new(), |v| format!("{v:.6}")),
            r.graph_states,
            r.collision_checks,
            r.replay_valid.map_or(String::new(), |v| v.to_string()),
            r.peer_replay_valid.map_or(String::new(), |v| v.to_string()),
        )
        .unwrap();
    }
    write_file(&out, "runs.csv", &csv)?;

    let mut md = String::new();
    writeln!(md, "# Kinodynamic planning: piano vs OMPL\n").unwrap();
    writeln!(md, "machine: {machine}\n").unwrap();
    writeln!(
        md,
        "{} runs per planner and problem, time limit {} s, seeds {}..{}; goal tolerance 1.0 on the OMPL.app cfgs. \
         Time to first solution: median over all runs, failures counted at the limit. \
         Goal distance: median over all runs that returned a trajectory (exact or approximate). \
         Duration: median Σ steps × Δ of the exact solutions (OMPL's \"solution length\"); for SST the final solution after the whole time limit.\n",
        args.runs,
        args.time_limit,
        args.seed,
        args.seed + args.runs as u64 - 1
    )
    .unwrap();
    writeln!(
        md,
        "| problem | planner | success | first solution s (median) | goal distance | duration | SE(2) chord | tree states | replay valid (piano / OMPL) | OMPL success | OMPL first solution s | OMPL goal distance | OMPL duration | OMPL ÷ piano time | OMPL ÷ piano duration |"
    )
    .unwrap();
    writeln!(md, "|{}|", vec!["---"; 15].join("|")).unwrap();
    for p in &problems {
        for planner in &planners {
            let rs: Vec<&Run> = runs
                .iter()
                .filter(|r| {
                    r.problem == p.name && canonical_name(&r.planner) == Some(planner.as_str())
                })
                .collect();
            if rs.is_empty() {
                continue;
            }
            let n = rs.len();
            let ok = rs.iter().filter(|r| r.exact).count();
            let first: Vec<Real> = rs
                .iter()
                .map(|r| {
                    if r.exact {
                        r.first_solution.unwrap_or(r.time)
                    } else {
                        args.time_limit
                    }
                })
                .collect();
            let gd: Vec<Real> = rs.iter().filter_map(|r| r.goal_distance).collect();
            let dur: Vec<Real> = rs
                .iter()
                .filter(|r| r.exact)
                .filter_map(|r| r.duration)
                .collect();
            let ch: Vec<Real> = rs
                .iter()
                .filter(|r| r.exact)
                .filter_map(|r| r.chord)
                .collect();
            let states: Vec<Real> = rs.iter().map(|r| r.graph_states as Real).collect();
            let valid = rs.iter().filter(|r| r.replay_valid == Some(true)).count();
            let with_traj = rs.iter().filter(|r| r.replay_valid.is_some()).count();
            let peer_valid = rs
                .iter()
                .filter(|r| r.peer_replay_valid == Some(true))
                .count();
            let peer_checked = rs.iter().filter(|r| r.peer_replay_valid.is_some()).count();
            let peer = peers
                .iter()
                .find(|(pn, pl, _)| *pn == p.name && pl == planner)
                .map(|(_, _, v)| v);
            let pf = |k: &str| peer.and_then(|v| v[k].as_f64());
            let ours_first = median(&first);
            let ours_dur = median(&dur);
            writeln!(
                md,
                "| {} | {planner} | {ok}/{n} | {} | {} | {} | {} | {} | {valid}/{with_traj} / {} | {} | {} | {} | {} | {} | {} |",
                p.name,
                fmt(ours_first),
                fmt(median(&gd)),
                fmt(ours_dur),
                fmt(median(&ch)),
                fmt(median(&states)),
                if peer_checked > 0 { format!("{peer_valid}/{peer_checked}") } else { "-".into() },
                pf("success_rate").map_or("-".into(), |s| format!("{:.0}%", 100.0 * s)),
                fmt(pf("median_first_solution_time_s")),
                fmt(pf("median_goal_distance")),
                fmt(pf("median_path_length")),
                ratio(pf("median_first_solution_time_s"), ours_first),
                ratio(pf("median_path_length"), ours_dur),
            )
            .unwrap();
        }
    }
    write_file(&out, "summary.md", &md)?;
    print!("{md}");
    Ok(())
}

//! The engine shared by the geometric planning suites (`omplapp`, `scenes`): runs every
//! planner on every problem `--runs` times, each run seeded `seed + run`, and writes
//!
//! * `<problem>.log` per problem in OMPL's benchmark log format (so
//!   `ompl_benchmark_statistics.py` loads it into the database Planner Arena plots),
//! * `runs.csv`, one row per run,
//! * `summary.md`, median, quartiles and success rate per planner and problem (with the
//!   peer's figures and the ratios when a peer ran side by side),
//! * `<problem>_times.svg`, a box plot of the solve times.

use super::convergence;
use crate::BenchArgs;
use crate::report::{
    Quartiles, csv_field, machine_description, markdown_table, progress, quartiles,
    thread_cpu_seconds, write_file,
};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{Real, StateSpace, seeded_rng};
pub use piano_optimal::registry::PlannerSetup;
use piano_optimal::registry::{find_geometric, make_geometric_planner};
use piano_sampling::{PlannerStatus, ProgressPoint, Termination, simplify};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The canonical name of a geometric planner (`rrtconnect` → `rrt-connect`); unknown
/// names come back as given.
fn canonical_name(name: &str) -> String {
    find_geometric(name).map_or_else(|| name.to_string(), |p| p.name.to_string())
}

/// One run's measurements.
#[derive(Clone, Debug)]
pub struct RunRecord {
    /// Problem name.
    pub problem: String,
    /// Planner name.
    pub planner: String,
    /// Parameters as `k=v;k=v`.
    pub params: String,
    /// Seed.
    pub seed: u64,
    /// Final status.
    pub status: PlannerStatus,
    /// Wall seconds of `solve`.
    pub time: Real,
    /// CPU seconds of `solve` (this thread).
    pub cpu_time: Real,
    /// Path length (exact or approximate solutions).
    pub length: Option<Real>,
    /// Length after simplification.
    pub simplified_length: Option<Real>,
    /// Seconds spent simplifying.
    pub simplify_time: Real,
    /// Number of path states.
    pub segments: usize,
    /// Collision (state validity) checks during `solve`.
    pub collision_checks: u64,
    /// Graph states.
    pub graph_states: usize,
    /// Graph motions.
    pub graph_motions: usize,
    /// Distance from the path's end to the goal.
    pub goal_distance: Real,
    /// The path re-checked at 10× finer resolution.
    pub valid_strict: Option<bool>,
    /// The path as coordinates (for validation by the peer).
    pub path: Option<Vec<Vec<Real>>>,
    /// Planner iterations.
    pub iterations: u64,
    /// Every improvement of the best cost (anytime planners; empty for the others).
    pub progress: Vec<ProgressPoint>,
}

impl RunRecord {
    /// Whether the run found an exact solution.
    pub fn solved(&self) -> bool {
        self.status == PlannerStatus::ExactSolution
    }
}

/// Runs one planner once.
pub fn run_once<S: StateSpace + Clone + 'static>(
    problem: &PlanningProblem<S>,
    name: &str,
    planner: &str,
    setup: &PlannerSetup,
    seed: u64,
    time_limit: Real,
) -> Result<RunRecord, String> {
    // Fresh counters for every run.
    let si = std::sync::Arc::new(problem.si.at_resolution(problem.si.resolution()));
    let problem = PlanningProblem {
        si: si.clone(),
        start: problem.start.clone(),
        goal: problem.goal.clone(),
    };
    let mut p = make_geometric_planner::<S>(planner, setup).map_err(|e| e.to_string())?;
    let mut rng = seeded_rng(seed);
    let mut termination = Termination::time(time_limit);
    let cpu0 = thread_cpu_seconds();
    let clock = Instant::now();
    let outcome = p.solve(&problem, &mut termination, &mut rng);
    let time = clock.elapsed().as_secs_f64();
    let cpu_time = thread_cpu_seconds() - cpu0;
    let progress = p.progress();
    let collision_checks = si.counts().state_checks;
    let space = problem.space();
    let length = outcome.path.as_ref().map(|p| si.path_length(p));
    let mut simplified_length = None;
    let mut simplify_time = 0.0;
    let mut valid_strict = None;
    if let Some(path) = &outcome.path {
        let mut simple = path.clone();
        let clock = Instant::now();
        simplify::simplify(&si, &mut simple, &mut Termination::time(1.0), &mut rng);
        simplify_time = clock.elapsed().as_secs_f64();
        simplified_length = Some(si.path_length(&simple));
        valid_strict = Some(si.at_resolution(si.resolution() / 10.0).check_path(path));
    }
    Ok(RunRecord {
        problem: name.to_string(),
        planner: canonical_name(planner),
        params: setup
            .params
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(";"),
        seed,
        status: outcome.status,
        time,
        cpu_time,
        length,
        simplified_length,
        simplify_time,
        segments: outcome
            .path
            .as_ref()
            .map_or(0, |p| p.len().saturating_sub(1)),
        collision_checks,
        graph_states: outcome.stats.graph_states,
        graph_motions: outcome.stats.graph_motions,
        goal_distance: outcome.goal_distance,
        valid_strict,
        path: outcome
            .path
            .as_ref()
            .map(|p| p.iter().map(|s| space.coordinates(s)).collect()),
        iterations: outcome.stats.iterations,
        progress,
    })
}

/// Runs one planner once: `run(planner, setup, seed, limit)`.
pub type RunFn =
    Box<dyn Fn(&str, &PlannerSetup, u64, Real) -> Result<RunRecord, String> + Send + Sync>;

/// A problem of any space, type-erased for the suite: `run(planner, setup, seed, limit)`.
pub struct BenchProblem {
    /// Display name.
    pub name: String,
    /// The OMPL.app cfg it came from (for the peer), if any.
    pub cfg: Option<PathBuf>,
    /// The space's name.
    pub space: String,
    /// Runs one planner once.
    pub run: RunFn,
    /// The problem file's `[planner]` instances and their settings (`rrt.range=10`).
    pub planner_params: Vec<(String, Vec<(String, String)>)>,
    /// The problem's valid-state sampler, if not uniform.
    pub sampler: Option<String>,
}

impl BenchProblem {
    /// Wraps a typed problem.
    pub fn new<S: StateSpace + Clone + 'static>(name: &str, problem: PlanningProblem<S>) -> Self {
        let space = problem.space().name();
        let owned = name.to_string();
        Self {
            name: name.to_string(),
            cfg: None,
            space,
            run: Box::new(move |planner, setup, seed, limit| {
                run_once(&problem, &owned, planner, setup, seed, limit)
            }),
            planner_params: Vec::new(),
            sampler: None,
        }
    }

    /// The setup of `planner` on this problem: the file's parameters for it, its sampler.
    pub fn setup_for(&self, planner: &str) -> PlannerSetup {
        let ompl = find_geometric(planner)
            .map_or_else(|| planner.replace('-', ""), |p| p.ompl.to_string());
        PlannerSetup {
            params: piano_collision::omplapp::planner_params(&self.planner_params, &ompl),
            sampler: self.sampler.clone(),
        }
    }
}

/// A peer's result for one problem and planner.
#[derive(Clone, Debug, Default)]
pub struct PeerResult {
    /// Solve times of every run (failures at the limit).
    pub times: Vec<Real>,
    /// CPU solve times of solved runs.
    pub cpu_times_solved: Vec<Real>,
    /// Whether each run solved.
    pub solved: Vec<bool>,
    /// Validity checks per run.
    pub checks: Vec<Real>,
    /// Path lengths of solved runs.
    pub lengths: Vec<Real>,
    /// Per run, the best cost over time `(seconds, cost)` from the log's progress
    /// properties (or the final solution alone, for planners that have none).
    pub progress: Vec<Vec<(Real, Real)>>,
}

/// Runs every planner on every problem and writes the outputs.
pub fn run_suite(
    suite: &str,
    problems: &[BenchProblem],
    args: &BenchArgs,
    peer: &dyn Fn(&BenchProblem, &str) -> Option<PeerResult>,
    validate: &dyn Fn(&BenchProblem, &RunRecord) -> Option<bool>,
) -> Result<(), String> {
    let planners: Vec<String> = if args.planners.is_empty() {
        vec!["rrt-connect".into()]
    } else {
        args.planners.iter().map(|p| canonical_name(p)).collect()
    };
    let out = args.out_dir();
    let total = (problems.len() * planners.len() * args.runs) as u64;
    let bar = progress(total, suite);
    let started = chrono_like_now();
    let mut all: Vec<RunRecord> = Vec::new();
    let mut peers: Vec<(String, String, PeerResult)> = Vec::new();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs())
        .build()
        .map_err(|e| e.to_string())?;
    for problem in problems {
        let mut records: Vec<RunRecord> = Vec::new();
        for planner in &planners {
            let setup = problem.setup_for(planner);
            let results: Vec<Result<RunRecord, String>> = pool.install(|| {
                (0..args.runs)
                    .into_par_iter()
                    .map(|i| {
                        let r =
                            (problem.run)(planner, &setup, args.seed + i as u64, args.time_limit);
                        bar.inc(1);
                        r
                    })
                    .collect()
            });
            for r in results {
                let mut r = r?;
                if r.path.is_some() {
                    r.valid_strict = match validate(problem, &r) {
                        Some(v) => Some(v && r.valid_strict.unwrap_or(true)),
                        None => r.valid_strict,
                    };
                }
                records.push(r);
            }
            bar.set_message(format!("{} {}", problem.name, planner));
            if let Some(p) = peer(problem, planner) {
                peers.push((problem.name.clone(), planner.clone(), p));
            }
        }
        write_file(
            &out,
            &format!("{}.log", sanitize(&problem.name)),
            &ompl_log(problem, &records, args, &started),
        )?;
        write_file(
            &out,
            &format!("{}_times.svg", sanitize(&problem.name)),
            &box_plot(problem, &planners, &records, &peers, args.time_limit),
        )?;
        if records.iter().any(|r| !r.progress.is_empty()) {
            write_file(
                &out,
                &format!("{}_convergence.svg", sanitize(&problem.name)),
                &convergence::plot(problem, &planners, &records, &peers, args.time_limit),
            )?;
        }
        all.extend(records);
    }
    bar.finish_and_clear();
    write_file(&out, "runs.csv", &csv(&all))?;
    let mut summary = summary(suite, problems, &planners, &all, &peers, args);
    summary.push_str(&convergence::table(
        problems,
        &planners,
        &all,
        &peers,
        args.time_limit,
    ));
    write_file(&out, "summary.md", &summary)?;
    println!("{summary}");
    Ok(())
}

fn sanitize(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn chrono_like_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    // Civil date from days since the epoch (Howard Hinnant's algorithm).
    let days = (secs / 86_400) as i64;
    let (h, m, s) = ((secs % 86_400) / 3600, (secs % 3600) / 60, secs % 60);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let mo = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(mo <= 2);
    format!("{y:04}-{mo:02}-{d:02} {h:02}:{m:02}:{s:02}")
}

fn fmt_opt(x: Option<Real>) -> String {
    x.map(|v| format!("{v}")).unwrap_or_default()
}

/// One problem's runs in OMPL's benchmark log format.
fn ompl_log(
    problem: &BenchProblem,
    records: &[RunRecord],
    args: &BenchArgs,
    started: &str,
) -> String {
    let mut s = String::new();
    writeln!(s, "OMPL version piano-{}", env!("CARGO_PKG_VERSION")).unwrap();
    writeln!(s, "Experiment {}", problem.name).unwrap();
    writeln!(s, "0 experiment properties").unwrap();
    writeln!(
        s,
        "Running on {}",
        std::env::var("HOSTNAME").unwrap_or_else(|_| "localhost".into())
    )
    .unwrap();
    writeln!(s, "Starting at {started}").unwrap();
    writeln!(
        s,
        "<<<|\npiano benchmark of {} in {}\n|>>>",
        problem.name, problem.space
    )
    .unwrap();
    writeln!(s, "<<<|\n{}\n|>>>", machine_description()).unwrap();
    writeln!(s, "{} is the random seed", args.seed).unwrap();
    writeln!(s, "{} seconds per run", args.time_limit).unwrap();
    writeln!(s, "1000 MB per run").unwrap();
    writeln!(s, "{} runs per planner", args.runs).unwrap();
    let total: Real = records.iter().map(|r| r.time + r.simplify_time).sum();
    writeln!(s, "{total} seconds spent to collect the data").unwrap();
    writeln!(s, "1 enum type").unwrap();
    writeln!(s, "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|Approximate solution|Exact solution|Crash|Unknown status").unwrap();
    let mut planners: Vec<&str> = records.iter().map(|r| r.planner.as_str()).collect();
    planners.dedup();
    writeln!(s, "{} planners", planners.len()).unwrap();
    for planner in planners {
        let runs: Vec<&RunRecord> = records.iter().filter(|r| r.planner == planner).collect();
        writeln!(s, "geometric_piano_{planner}").unwrap();
        let params: Vec<&str> = runs
            .first()
            .map(|r| r.params.split(';').filter(|p| !p.is_empty()).collect())
            .unwrap_or_default();
        writeln!(s, "{} common properties", params.len()).unwrap();
        for p in params {
            writeln!(s, "{}", p.replacen('=', " = ", 1)).unwrap();
        }
        let props = [
            "approx goal distance REAL",
            "approximate solution BOOLEAN",
            "correct solution BOOLEAN",
            "correct solution strict BOOLEAN",
            "graph motions INTEGER",
            "graph states INTEGER",
            "simplification time REAL",
            "simplified solution length REAL",
            "solution length REAL",
            "solution segments INTEGER",
            "solved BOOLEAN",
            "status ENUM",
            "time REAL",
            "cpu time REAL",
            "validity checks INTEGER",
        ];
        writeln!(s, "{} properties for each run", props.len()).unwrap();
        for p in props {
            writeln!(s, "{p}").unwrap();
        }
        writeln!(s, "{} runs", runs.len()).unwrap();
        for r in &runs {
            let status = match r.status {
                PlannerStatus::InvalidStart => 1,
                PlannerStatus::InvalidGoal => 2,
                PlannerStatus::Timeout => 4,
                PlannerStatus::ApproximateSolution => 5,
                PlannerStatus::ExactSolution => 6,
            };
            let has_path = r.length.is_some();
            let goal_distance = if r.goal_distance.is_finite() {
                format!("{}", r.goal_distance)
            } else {
                String::new()
            };
            writeln!(
                s,
                "{goal_distance}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {status}; {}; {}; {}; ",
                u8::from(r.status == PlannerStatus::ApproximateSolution),
                u8::from(has_path),
                r.valid_strict
                    .map(|v| u8::from(v).to_string())
                    .unwrap_or_default(),
                r.graph_motions,
                r.graph_states,
                r.simplify_time,
                fmt_opt(r.simplified_length),
                fmt_opt(r.length),
                r.segments,
                u8::from(r.solved()),
                r.time,
                r.cpu_time,
                r.collision_checks,
            )
            .unwrap();
        }
        write_progress(&mut s, &runs);
        writeln!(s, ".").unwrap();
    }
    s
}

/// OMPL's progress properties of anytime planners (`best cost REAL`, `iterations INTEGER`,
/// `time REAL`, in OMPL's sorted order): every improvement of a run and its end, one run
/// per line, points separated by `;`. Nothing for planners without progress.
fn write_progress(s: &mut String, runs: &[&RunRecord]) {
    if runs.iter().all(|r| r.progress.is_empty()) {
        return;
    }
    writeln!(s, "3 progress properties for each run").unwrap();
    for p in ["best cost REAL", "iterations INTEGER", "time REAL"] {
        writeln!(s, "{p}").unwrap();
    }
    writeln!(s, "{} runs", runs.len()).unwrap();
    for r in runs {
        let mut line = String::new();
        for p in &r.progress {
            write!(line, "{},{},{},;", p.best_cost, p.iterations, p.time).unwrap();
        }
        let last = r.progress.last().map_or(Real::INFINITY, |p| p.best_cost);
        write!(line, "{last},{},{},;", r.iterations, r.time).unwrap();
        writeln!(s, "{line}").unwrap();
    }
}

fn csv(records: &[RunRecord]) -> String {
    let mut s = String::from(
        "planner,parameters,problem,seed,solved,status,time_s,cpu_time_s,path_length,simplified_length,collision_checks,graph_states,valid_strict\n",
    );
    for r in records {
        writeln!(
            s,
            "{},{},{},{},{},{:?},{:.6},{:.6},{},{},{},{},{}",
            csv_field(&r.planner),
            csv_field(&r.params),
            csv_field(&r.problem),
            r.seed,
            r.solved(),
            r.status,
            r.time,
            r.cpu_time,
            fmt_opt(r.length),
            fmt_opt(r.simplified_length),
            r.collision_checks,
            r.graph_states,
            r.valid_strict.map(|v| v.to_string()).unwrap_or_default()
        )
        .unwrap();
    }
    s
}

fn q(v: &[Real]) -> Option<Quartiles> {
    quartiles(v)
}

fn fmt_q(x: Option<Quartiles>) -> String {
    x.map(|q| format!("{:.3} [{:.3}, {:.3}]", q.median, q.q1, q.q3))
        .unwrap_or_else(|| "–".into())
}

fn summary(
    suite: &str,
    problems: &[BenchProblem],
    planners: &[String],
    all: &[RunRecord],
    peers: &[(String, String, PeerResult)],
    args: &BenchArgs,
) -> String {
    let mut s = String::new();
    writeln!(s, "# Benchmark `{suite}`\n").unwrap();
    writeln!(s, "Machine: {}. {} runs per planner and problem, {} s limit, seeds {}..{}, {} parallel job(s).\n", machine_description(), args.runs, args.time_limit, args.seed, args.seed + args.runs as u64 - 1, args.jobs()).unwrap();
    writeln!(s, "Times are medians [quartiles] in seconds over all runs, failures counted at the limit; CPU time is over solved runs. Lengths over solved runs.\n").unwrap();
    let mut rows = Vec::new();
    for p in problems {
        for planner in planners {
            let runs: Vec<&RunRecord> = all
                .iter()
                .filter(|r| r.problem == p.name && r.planner == *planner)
                .collect();
            if runs.is_empty() {
                continue;
            }
            let solved: Vec<&&RunRecord> = runs.iter().filter(|r| r.solved()).collect();
            let times: Vec<Real> = runs
                .iter()
                .map(|r| if r.solved() { r.time } else { args.time_limit })
                .collect();
            let cpu: Vec<Real> = solved.iter().map(|r| r.cpu_time).collect();
            let lengths: Vec<Real> = solved.iter().filter_map(|r| r.length).collect();
            let simple: Vec<Real> = solved.iter().filter_map(|r| r.simplified_length).collect();
            let checks: Vec<Real> = runs.iter().map(|r| r.collision_checks as Real).collect();
            let strict_ok = solved
                .iter()
                .filter(|r| r.valid_strict == Some(true))
                .count();
            let mut row = vec![
                p.name.clone(),
                planner.clone(),
                format!("{}/{}", solved.len(), runs.len()),
                fmt_q(q(&times)),
                q(&cpu)
                    .map(|x| format!("{:.3}", x.median))
                    .unwrap_or_else(|| "–".into()),
                q(&lengths)
                    .map(|x| format!("{:.1}", x.median))
                    .unwrap_or_else(|| "–".into()),
                q(&simple)
                    .map(|x| format!("{:.1}", x.median))
                    .unwrap_or_else(|| "–".into()),
                q(&checks)
                    .map(|x| format!("{:.0}", x.median))
                    .unwrap_or_else(|| "–".into()),
                format!("{strict_ok}/{}", solved.len()),
            ];
            if let Some((_, _, peer)) = peers
                .iter()
                .find(|(n, pl, _)| *n == p.name && pl == planner)
            {
                let ps = peer.solved.iter().filter(|&&b| b).count();
                let pt = q(&peer.times);
                let pc = q(&peer.cpu_times_solved);
                row.push(format!("{ps}/{}", peer.solved.len()));
                row.push(fmt_q(pt));
                row.push(
                    pc.map(|x| format!("{:.3}", x.median))
                        .unwrap_or_else(|| "–".into()),
                );
                let ratio = |a: Option<Quartiles>, b: Option<Quartiles>| match (a, b) {
                    (Some(a), Some(b)) if b.median > 0.0 => format!("{:.2}", a.median / b.median),
                    _ => "–".into(),
                };
                row.push(ratio(pt, q(&times)));
                row.push(ratio(pc, q(&cpu)));
            }
            rows.push(row);
        }
    }
    let mut header = vec![
        "problem",
        "planner",
        "solved",
        "time s",
        "CPU s (solved)",
        "length",
        "simplified",
        "checks",
        "valid at 10× res.",
    ];
    if !peers.is_empty() {
        header.extend([
            "OMPL solved",
            "OMPL time s",
            "OMPL CPU s",
            "time ratio OMPL/piano",
            "CPU ratio OMPL/piano",
        ]);
        for r in rows.iter_mut() {
            while r.len() < header.len() {
                r.push("–".into());
            }
        }
    }
    s.push_str(&markdown_table(&header, &rows));
    s
}

/// A box plot of solve times per planner (piano, and the peer beside it when it ran).
fn box_plot(
    problem: &BenchProblem,
    planners: &[String],
    records: &[RunRecord],
    peers: &[(String, String, PeerResult)],
    limit: Real,
) -> String {
    let mut series: Vec<(String, Vec<Real>)> = Vec::new();
    for planner in planners {
        let t: Vec<Real> = records
            .iter()
            .filter(|r| r.planner == *planner)
            .map(|r| if r.solved() { r.time } else { limit })
            .collect();
        series.push((format!("piano {planner}"), t));
        if let Some((_, _, p)) = peers
            .iter()
            .find(|(n, pl, _)| *n == problem.name && pl == planner)
        {
            series.push((format!("OMPL {planner}"), p.times.clone()));
        }
    }
    let title = format!(
        "{}: solve time per run (s, log scale; failures at the {limit} s limit)",
        problem.name
    );
    // Wide enough for the title (about 7.5 px per character at 14 px sans-serif).
    let w = (120.0 * series.len() as Real + 80.0).max(7.5 * title.chars().count() as Real + 20.0);
    let h = 360.0;
    let top = limit
        .max(
            series
                .iter()
                .flat_map(|(_, v)| v.iter().copied())
                .fold(0.0, Real::max),
        )
        .max(1e-3);
    // Log scale from 1 ms to the limit.
    let lo = (1e-3f64).ln();
    let hi = top.ln();
    let y = |t: Real| 40.0 + (h - 80.0) * (1.0 - ((t.max(1e-3).ln() - lo) / (hi - lo).max(1e-9)));
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n"
    );
    writeln!(
        s,
        "<text x=\"10\" y=\"20\" font-family=\"sans-serif\" font-size=\"14\">{}</text>",
        title.replace('&', "&amp;").replace('<', "&lt;")
    )
    .unwrap();
    for tick in [1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0] {
        if tick <= top * 1.0001 {
            let yt = y(tick);
            writeln!(s, "<line x1=\"60\" x2=\"{}\" y1=\"{yt:.1}\" y2=\"{yt:.1}\" stroke=\"#dddddd\"/><text x=\"8\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"11\">{tick}</text>", w - 10.0, yt + 4.0).unwrap();
        }
    }
    for (i, (label, v)) in series.iter().enumerate() {
        let x = 80.0 + 120.0 * i as Real;
        let colour = if label.starts_with("OMPL") {
            "#92c5de"
        } else {
            "#f4a582"
        };
        if let Some(qq) = quartiles(v) {
            writeln!(
                s,
                "<line x1=\"{c}\" x2=\"{c}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"#333\"/>",
                y(qq.min),
                y(qq.max),
                c = x + 40.0
            )
            .unwrap();
            writeln!(s, "<rect x=\"{x}\" y=\"{:.1}\" width=\"80\" height=\"{:.1}\" fill=\"{colour}\" stroke=\"#333\"/>", y(qq.q3), (y(qq.q1) - y(qq.q3)).max(1.0)).unwrap();
            writeln!(s, "<line x1=\"{x}\" x2=\"{}\" y1=\"{m:.1}\" y2=\"{m:.1}\" stroke=\"#000\" stroke-width=\"2\"/>", x + 80.0, m = y(qq.median)).unwrap();
        }
        writeln!(
            s,
            "<text x=\"{x}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"11\">{label}</text>",
            h - 20.0
        )
        .unwrap();
    }
    s.push_str("</svg>\n");
    s
}

/// The progress section after a planner's runs (`N progress properties for each run`,
/// names, `R runs`, one line per run of `v,v,v,;` points): per run the `(time, best cost)`
/// points with a finite cost. `None` when the planner has no such section.
fn parse_progress(lines: &[&str]) -> Option<Vec<Vec<(Real, Real)>>> {
    let start = lines
        .iter()
        .take_while(|l| l.trim() != ".")
        .position(|l| l.ends_with("progress properties for each run"))?;
    let n: usize = lines[start].split_whitespace().next()?.parse().ok()?;
    let names: Vec<&str> = lines[start + 1..start + 1 + n].to_vec();
    // OMPL's RRTstar and PRMstar declare `best cost REAL`, its BITstar `best cost DOUBLE`.
    let cost = names
        .iter()
        .position(|x| *x == "best cost REAL" || *x == "best cost DOUBLE")?;
    let time = names.iter().position(|x| *x == "time REAL")?;
    let runs: usize = lines[start + 1 + n]
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    let mut out = Vec::with_capacity(runs);
    for l in lines.get(start + 2 + n..start + 2 + n + runs)? {
        let mut h = Vec::new();
        for point in l.split(';') {
            let f: Vec<&str> = point.split(',').map(str::trim).collect();
            if let (Some(c), Some(t)) = (
                f.get(cost).and_then(|x| x.parse::<Real>().ok()),
                f.get(time).and_then(|x| x.parse::<Real>().ok()),
            ) && c.is_finite()
            {
                h.push((t, c));
            }
        }
        out.push(h);
    }
    Some(out)
}

/// Reads a peer's OMPL benchmark log: per-run `time`, `solved`, `validity checks`,
/// `solution length`, `cpu time` (when present).
pub fn parse_ompl_log(path: &Path, time_limit: Real) -> Option<PeerResult> {
    let text = std::fs::read_to_string(path).ok()?;
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.ends_with("properties for each run"))?;
    let n: usize = lines[start].split_whitespace().next()?.parse().ok()?;
    let names: Vec<&str> = lines[start + 1..start + 1 + n]
        .iter()
        .map(|l| l.rsplit_once(' ').map_or(*l, |(a, _)| a))
        .collect();
    let runs: usize = lines[start + 1 + n]
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    let col = |name: &str| names.iter().position(|x| *x == name);
    let (ti, si, vi, li) = (
        col("time")?,
        col("solved")?,
        col("validity checks"),
        col("solution length"),
    );
    let ci = col("cpu time incl simplify");
    let wi = col("wall time incl simplify");
    let mut out = PeerResult::default();
    let logged_progress = parse_progress(&lines[start + 2 + n + runs..]);
    let has_progress = logged_progress.is_some();
    out.progress = logged_progress.unwrap_or_default();
    for l in &lines[start + 2 + n..start + 2 + n + runs] {
        let f: Vec<&str> = l.split(';').map(str::trim).collect();
        let solved = f.get(si).is_some_and(|x| *x == "1");
        let t: Real = f.get(ti).and_then(|x| x.parse().ok()).unwrap_or(time_limit);
        out.solved.push(solved);
        out.times.push(if solved { t } else { time_limit });
        if let Some(v) = vi.and_then(|i| f.get(i)).and_then(|x| x.parse().ok()) {
            out.checks.push(v);
        }
        if solved {
            if let Some(v) = li
                .and_then(|i| f.get(i))
                .and_then(|x| x.parse::<Real>().ok())
            {
                out.lengths.push(v);
                // Planners without progress properties: the final solution is the history.
                if !has_progress {
                    out.progress.resize(out.solved.len() - 1, Vec::new());
                    out.progress.push(vec![(t, v)]);
                }
            }
            // As the harness does: the solve time scaled by the run's CPU share.
            let cpu = ci
                .and_then(|i| f.get(i))
                .and_then(|x| x.parse::<Real>().ok());
            let wall = wi
                .and_then(|i| f.get(i))
                .and_then(|x| x.parse::<Real>().ok());
            if let (Some(c), Some(w)) = (cpu, wall)
                && w > 0.0
            {
                out.cpu_times_solved.push(t * c / w);
            }
        }
    }
    if !has_progress && out.lengths.is_empty() {
        out.progress.clear();
    } else if !has_progress {
        out.progress.resize(out.solved.len(), Vec::new());
    }
    Some(out)
}

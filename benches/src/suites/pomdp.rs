//! `pomdp`: POMDP solvers on the standard models — bounds at the initial belief over
//! time and the simulated reward of each policy — optionally side by side with SARSOP.
//!
//! ```text
//! cargo xtask bench --suite pomdp [--data ../shared/benchmarks/pomdp] [--solvers sarsop,qmdp,fib,blind,pbvi,perseus,pomcp]
//!     [--time-limit 60] [--runs 200] [--problems hallway,tag] [--peer DIR-WITH-pomdpsol-AND-pomdpsim] [--seed 1]
//! ```
//!
//! Models: every `.pomdp`/`.POMDP` file (and `.pomdp.gz`) under `--data`, or the
//! project's `fixtures/pomdp/` without it; `mini-hall2` is read with repaired rows. Each
//! solver gets `--time-limit` seconds of **CPU time of its thread** (read from
//! `/proc/thread-self/schedstat`, the measure SARSOP's `--timeout` uses); the model is
//! read before the clock starts. Each policy is then simulated for `--runs` episodes of
//! 100 steps (POMCP: `--runs` episodes with 1000 simulations per step). With `--peer`,
//! SARSOP's `pomdpsol` solves the same model with the same limit and its log gives its
//! bounds over time; its policy is simulated twice, by SARSOP's `pomdpsim` (as the shared
//! `run.sh` does) and by piano's simulator, and piano's policy is also simulated by
//! `pomdpsim`, so both simulators judge both policies.
//!
//! Outputs under `--out` (default `bench-results/pomdp/`): `raw.csv` (one row per model
//! and solver), `traces.csv` (bounds over time), `summary.md`, one `<model>.svg` of the
//! bounds over time per model, and the peer's logs.

use crate::BenchArgs;
use crate::report::{csv_field, machine_description, markdown_table, progress, write_file};
use piano_uncertainty::Budget;
use piano_uncertainty::pomdp::registry::{SolverKind, SolverSettings, find_solver, solve_by_name};
use piano_uncertainty::pomdp::{
    AlphaController, AlphaPolicy, ModelOptions, MonteCarloEstimate, PolicyEncoding, Pomcp,
    PomcpParams, Pomdp, PomdpSolution, SimulationParams, TracePoint, draw, read_pomdp_file,
    simulate,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const DEFAULT_SOLVERS: &[&str] = &["qmdp", "fib", "blind", "pbvi", "perseus", "sarsop"];
const STEPS: usize = 100;
/// How the peer's rows are labelled.
const PEER: &str = "pomdpsol (SARSOP)";

/// The CPU time of the calling thread, in seconds.
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .map_or(0.0, |ns| ns * 1e-9)
}

struct Row {
    model: String,
    solver: String,
    lb: Option<f64>,
    ub: Option<f64>,
    cpu_s: f64,
    wall_s: f64,
    vectors: Option<usize>,
    /// Bytes of the policy file: plain XML (written with `--peer` for pomdpsim, and by
    /// SARSOP), and gzip-compressed (piano's bounded solver).
    policy_bytes: Option<u64>,
    policy_gz_bytes: Option<u64>,
    sim: Option<MonteCarloEstimate>,
    /// pomdpsim's verdict on this policy: (mean, low, high).
    peer_sim: Option<(f64, f64, f64)>,
    trace: Vec<TracePoint>,
    note: String,
}

fn models(args: &BenchArgs) -> Result<Vec<PathBuf>, String> {
    let root = match &args.data {
        Some(d) => d.clone(),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/pomdp"),
    };
    let mut out = Vec::new();
    collect(&root, &mut out)?;
    out.sort();
    // A compressed copy next to the plain file is the same model.
    let plain: Vec<PathBuf> = out.clone();
    out.retain(|p| {
        let s = p.to_string_lossy();
        !(s.ends_with(".gz")
            && plain
                .iter()
                .any(|q| q.to_string_lossy() == s.trim_end_matches(".gz")))
    });
    if !args.problems.is_empty() {
        out.retain(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_lowercase();
            args.problems
                .iter()
                .any(|f| name.contains(&f.to_lowercase()))
        });
    }
    if out.is_empty() {
        return Err(format!("no .pomdp models under {}", root.display()));
    }
    Ok(out)
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
    for entry in std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let p = entry.map_err(|e| e.to_string())?.path();
        if p.is_dir() {
            collect(&p, out)?;
        } else {
            let n = p.file_name().unwrap().to_string_lossy().to_lowercase();
            if n.ends_with(".pomdp") || n.ends_with(".pomdp.gz") {
                out.push(p);
            }
        }
    }
    Ok(())
}

fn model_name(p: &Path) -> String {
    let n = p.file_name().unwrap().to_string_lossy().to_string();
    n.trim_end_matches(".gz")
        .trim_end_matches(".POMDP")
        .trim_end_matches(".pomdp")
        .to_string()
}

fn run_solver(
    name: &str,
    pomdp: &Pomdp,
    args: &BenchArgs,
    seed: u64,
) -> Result<PomdpSolution, String> {
    let settings = SolverSettings {
        budget: Budget {
            time_limit_s: Some(args.time_limit),
            max_iterations: None,
            clock: Some(|| std::time::Duration::from_secs_f64(thread_cpu())),
        },
        seed,
        ..SolverSettings::default()
    };
    solve_by_name(name, pomdp, &settings).map_err(|e| e.to_string())
}

/// Writes `policy` to `dir/name` in `encoding`; its size in bytes.
fn save_policy(
    dir: &Path,
    name: &str,
    policy: &AlphaPolicy,
    model: &str,
    encoding: PolicyEncoding,
) -> Result<u64, String> {
    let path = dir.join(name);
    let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let bytes = policy
        .write_encoded(model, encoding, file)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("piano-bench: wrote {}", path.display());
    Ok(bytes)
}

/// SARSOP's progress table: `(time, lb, ub, alphas)` rows.
fn parse_sarsop_log(log: &str) -> Vec<(f64, f64, f64, usize)> {
    let mut rows = Vec::new();
    let mut in_table = false;
    for line in log.lines() {
        if line.trim_start().starts_with("Time") {
            in_table = true;
            continue;
        }
        if line.starts_with("----") {
            continue;
        }
        if in_table {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() >= 7
                && let (Ok(t), Ok(lb), Ok(ub), Ok(al)) =
                    (f[0].parse(), f[3].parse(), f[4].parse(), f[6].parse())
            {
                rows.push((t, lb, ub, al));
                continue;
            }
            in_table = false;
        }
    }
    rows
}

/// `pomdpsim`'s mean and 95% interval.
fn parse_pomdpsim(log: &str) -> Option<(f64, f64, f64)> {
    let mut lines = log.lines().skip_while(|l| !l.contains("Exp Total Reward"));
    lines.next()?;
    for l in lines {
        let nums: Vec<f64> = l
            .split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ',')
            .filter_map(|w| w.parse().ok())
            .collect();
        if nums.len() >= 4 {
            return Some((nums[1], nums[2], nums[3]));
        }
    }
    None
}

fn pomdpsim(
    peer: &Path,
    model: &Path,
    policy: &Path,
    runs: usize,
    seed: u64,
    log: &Path,
) -> Option<(f64, f64, f64)> {
    let out = Command::new(peer.join("pomdpsim"))
        .arg(model)
        .arg("--policy-file")
        .arg(policy)
        .args([
            "--simLen",
            &STEPS.to_string(),
            "--simNum",
            &runs.to_string(),
            "--srand",
            &seed.to_string(),
        ])
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let _ = std::fs::write(log, &text);
    parse_pomdpsim(&text)
}

fn fmt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

/// The first time a trace's lower bound reaches `target`.
fn time_to_reach(trace: &[TracePoint], target: f64) -> Option<f64> {
    // SARSOP prints its bounds with six significant digits: a bound within half a unit
    // of that last digit has reached the printed value.
    let slack = if target == 0.0 {
        0.0
    } else {
        0.5 * 10f64.powf(target.abs().log10().floor() - 5.0)
    };
    trace
        .iter()
        .find(|p| p.lower_bound.is_some_and(|lb| lb >= target - slack))
        .map(|p| p.time_s)
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let out = args.out_dir();
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let solvers: Vec<String> = if args.solvers.is_empty() {
        DEFAULT_SOLVERS.iter().map(|s| s.to_string()).collect()
    } else {
        args.solvers.clone()
    };
    let files = models(args)?;
    let runs = args.runs.max(1);
    let machine = machine_description();
    let bar = progress(
        (files.len() * (solvers.len() + usize::from(args.peer.is_some()))) as u64,
        "pomdp",
    );
    let mut rows: Vec<Row> = Vec::new();
    for file in &files {
        let name = model_name(file);
        let repair = name.contains("mini-hall2");
        let options = ModelOptions {
            repair_rows: repair,
            ..ModelOptions::default()
        };
        let t = Instant::now();
        let pomdp = match read_pomdp_file(file, &options) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("piano-bench: skipping {}: {e}", file.display());
                continue;
            }
        };
        let read_s = t.elapsed().as_secs_f64();
        bar.set_message(format!("{name} (read in {read_s:.2} s)"));
        for solver in &solvers {
            let seed = args.seed;
            if find_solver(solver).is_some_and(|s| s.kind == SolverKind::Online) {
                let c0 = thread_cpu();
                let w0 = Instant::now();
                let mut pomcp = Pomcp::new(&pomdp, PomcpParams::default());
                let sim = simulate(
                    &pomdp,
                    &mut pomcp,
                    &SimulationParams {
                        runs,
                        steps: STEPS,
                        seed,
                    },
                );
                rows.push(Row {
                    model: name.clone(),
                    solver: solver.clone(),
                    lb: None,
                    ub: None,
                    cpu_s: thread_cpu() - c0,
                    wall_s: w0.elapsed().as_secs_f64(),
                    vectors: None,
                    policy_bytes: None,
                    policy_gz_bytes: None,
                    sim: Some(sim),
                    peer_sim: None,
                    trace: Vec::new(),
                    note: "online; time = planning and simulating all episodes".into(),
                });
                bar.inc(1);
                continue;
            }
            let c0 = thread_cpu();
            let w0 = Instant::now();
            let solution = match run_solver(solver, &pomdp, args, seed) {
                Ok(s) => s,
                Err(e) => {
                    rows.push(Row {
                        model: name.clone(),
                        solver: solver.clone(),
                        lb: None,
                        ub: None,
                        cpu_s: 0.0,
                        wall_s: 0.0,
                        vectors: None,
                        policy_bytes: None,
                        policy_gz_bytes: None,
                        sim: None,
                        peer_sim: None,
                        trace: Vec::new(),
                        note: e,
                    });
                    bar.inc(1);
                    continue;
                }
            };
            let cpu_s = thread_cpu() - c0;
            let wall_s = w0.elapsed().as_secs_f64();
            let sim = simulate(
                &pomdp,
                &mut AlphaController::new(&pomdp, &solution.policy),
                &SimulationParams {
                    runs,
                    steps: STEPS,
                    seed,
                },
            );
            let mut peer_sim = None;
            let mut policy_bytes = None;
            let policy_gz_bytes = (solver == "sarsop")
                .then(|| {
                    save_policy(
                        &out,
                        &format!("{name}.piano.policy.gz"),
                        &solution.policy,
                        &file.display().to_string(),
                        PolicyEncoding::XmlGzip,
                    )
                    .ok()
                })
                .flatten();
            if let Some(peer) = &args.peer
                && solver == "sarsop"
            {
                let pol = out.join(format!("{name}.piano.policy"));
                policy_bytes = save_policy(
                    &out,
                    &format!("{name}.piano.policy"),
                    &solution.policy,
                    &file.display().to_string(),
                    PolicyEncoding::Xml,
                )
                .ok();
                if policy_bytes.is_some() {
                    let unpacked = unpack(file, &out)?;
                    peer_sim = pomdpsim(
                        peer,
                        &unpacked,
                        &pol,
                        runs,
                        seed,
                        &out.join(format!("{name}.piano.pomdpsim.log")),
                    );
                }
            }
            rows.push(Row {
                model: name.clone(),
                solver: solver.clone(),
                lb: solution.lower_bound,
                ub: solution.upper_bound,
                cpu_s,
                wall_s,
                vectors: Some(solution.policy.vectors.len()),
                policy_bytes,
                policy_gz_bytes,
                sim: Some(sim),
                peer_sim,
                trace: solution.trace,
                note: if solution.converged {
                    "converged".into()
                } else {
                    String::new()
                },
            });
            bar.inc(1);
        }
        if let Some(peer) = &args.peer {
            bar.set_message(format!("{name}: SARSOP"));
            rows.push(run_peer(peer, file, &name, &pomdp, args, &out, runs)?);
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    report(args, &rows, &machine, runs)
}

/// Unpacks a `.gz` model next to the outputs (SARSOP reads plain text only).
fn unpack(file: &Path, out: &Path) -> Result<PathBuf, String> {
    if !file.to_string_lossy().ends_with(".gz") {
        return Ok(file.to_path_buf());
    }
    let name = file
        .file_name()
        .unwrap()
        .to_string_lossy()
        .trim_end_matches(".gz")
        .to_string();
    let target = out.join(&name);
    if !target.exists() {
        let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let mut text = Vec::new();
        use std::io::Read;
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_end(&mut text)
            .map_err(|e| format!("{}: {e}", file.display()))?;
        std::fs::write(&target, text).map_err(|e| format!("{}: {e}", target.display()))?;
    }
    Ok(target)
}

fn run_peer(
    peer: &Path,
    file: &Path,
    name: &str,
    pomdp: &Pomdp,
    args: &BenchArgs,
    out: &Path,
    runs: usize,
) -> Result<Row, String> {
    let model = unpack(file, out)?;
    let policy = out.join(format!("{name}.sarsop.policy"));
    let w0 = Instant::now();
    let run = Command::new(peer.join("pomdpsol"))
        .arg(&model)
        .args(["--timeout", &args.time_limit.to_string()])
        .arg("-o")
        .arg(&policy)
        .output()
        .map_err(|e| format!("{}: {e}", peer.join("pomdpsol").display()))?;
    let wall_s = w0.elapsed().as_secs_f64();
    let log = String::from_utf8_lossy(&run.stdout).into_owned();
    write_file(out, &format!("{name}.sarsop.log"), &log)?;
    let table = parse_sarsop_log(&log);
    let trace: Vec<TracePoint> = table
        .iter()
        .enumerate()
        .map(|(i, &(t, lb, ub, al))| TracePoint {
            time_s: t,
            lower_bound: Some(lb),
            upper_bound: Some(ub),
            iterations: i,
            vectors: al,
        })
        .collect();
    let last = table.last().copied();
    let (mut sim, mut note) = (None, String::new());
    if !run.status.success() || last.is_none() {
        note = format!(
            "pomdpsol failed: {}",
            log.lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("")
        );
    } else {
        match AlphaPolicy::read_file(&policy) {
            Ok(p) if p.check(pomdp).is_ok() => {
                sim = Some(simulate(
                    pomdp,
                    &mut AlphaController::new(pomdp, &p),
                    &SimulationParams {
                        runs,
                        steps: STEPS,
                        seed: args.seed,
                    },
                ));
            }
            Ok(_) => note = "its policy does not fit piano's reading of the model".into(),
            Err(e) => note = format!("piano cannot read its policy: {e}"),
        }
    }
    let peer_sim = if last.is_some() {
        pomdpsim(
            peer,
            &model,
            &policy,
            runs,
            args.seed,
            &out.join(format!("{name}.sarsop.pomdpsim.log")),
        )
    } else {
        None
    };
    Ok(Row {
        model: name.to_string(),
        solver: PEER.into(),
        lb: last.map(|l| l.1),
        ub: last.map(|l| l.2),
        cpu_s: last.map_or(0.0, |l| l.0),
        wall_s,
        vectors: last.map(|l| l.3),
        policy_bytes: std::fs::metadata(&policy).ok().map(|m| m.len()),
        policy_gz_bytes: None,
        sim,
        peer_sim,
        trace,
        note,
    })
}

fn report(args: &BenchArgs, rows: &[Row], machine: &str, runs: usize) -> Result<(), String> {
    let out = args.out_dir();
    let mut raw = String::from(
        "model,solver,lower_bound,upper_bound,cpu_s,wall_s,vectors,policy_bytes,policy_gz_bytes,sim_mean,sim_ci95,pomdpsim_mean,pomdpsim_low,pomdpsim_high,note\n",
    );
    let mut traces = String::from("model,solver,time_s,lower_bound,upper_bound,vectors\n");
    for r in rows {
        let _ = writeln!(
            raw,
            "{},{},{},{},{:.3},{:.3},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.model),
            csv_field(&r.solver),
            fmt(r.lb, 6),
            fmt(r.ub, 6),
            r.cpu_s,
            r.wall_s,
            r.vectors.map_or(String::new(), |v| v.to_string()),
            r.policy_bytes.map_or(String::new(), |v| v.to_string()),
            r.policy_gz_bytes.map_or(String::new(), |v| v.to_string()),
            fmt(r.sim.as_ref().map(|s| s.mean), 4),
            fmt(r.sim.as_ref().map(|s| s.ci95), 4),
            fmt(r.peer_sim.map(|s| s.0), 4),
            fmt(r.peer_sim.map(|s| s.1), 4),
            fmt(r.peer_sim.map(|s| s.2), 4),
            csv_field(&r.note)
        );
        for p in &r.trace {
            let _ = writeln!(
                traces,
                "{},{},{:.4},{},{},{}",
                csv_field(&r.model),
                r.solver,
                p.time_s,
                fmt(p.lower_bound, 6),
                fmt(p.upper_bound, 6),
                p.vectors
            );
        }
    }
    write_file(&out, "raw.csv", &raw.replace('—', ""))?;
    write_file(&out, "traces.csv", &traces.replace('—', ""))?;

    let mut md = String::new();
    let _ = writeln!(md, "# pomdp suite\n\nMachine: {machine}\n");
    let _ = writeln!(
        md,
        "Limit {} CPU-seconds per solver; bounds at the initial belief; simulated reward: mean ± 95% over {runs} episodes of {STEPS} steps by piano's simulator (pomdpsim's interval in brackets where run).\n",
        args.time_limit
    );
    let header = [
        "model",
        "solver",
        "lower",
        "upper",
        "cpu s",
        "vectors",
        "policy MB (XML / gz)",
        "simulated (piano)",
        "simulated (pomdpsim)",
        "note",
    ];
    let mut table = Vec::new();
    for r in rows {
        table.push(vec![
            r.model.clone(),
            r.solver.clone(),
            fmt(r.lb, 5),
            fmt(r.ub, 5),
            format!("{:.2}", r.cpu_s),
            r.vectors.map_or("—".into(), |v| v.to_string()),
            {
                let mb = |b: Option<u64>| {
                    b.map_or("—".to_string(), |b| format!("{:.2}", b as f64 / 1e6))
                };
                format!("{} / {}", mb(r.policy_bytes), mb(r.policy_gz_bytes))
            },
            r.sim
                .as_ref()
                .map_or("—".into(), |s| format!("{:.3} ± {:.3}", s.mean, s.ci95)),
            r.peer_sim.map_or("—".into(), |(m, lo, hi)| {
                format!("{m:.3} [{lo:.3}, {hi:.3}]")
            }),
            r.note.clone(),
        ]);
    }
    md.push_str(&markdown_table(&header, &table));
    // Time for piano's bounded solver to reach SARSOP's final lower bound.
    let mut cmp = Vec::new();
    let mut models: Vec<&str> = rows.iter().map(|r| r.model.as_str()).collect();
    models.dedup();
    for m in &models {
        let peer = rows.iter().find(|r| r.model == *m && r.solver == PEER);
        let ours = rows.iter().find(|r| r.model == *m && r.solver == "sarsop");
        // A failed peer run has no final bound to race against.
        if let (Some(p), Some(o)) = (peer, ours)
            && !p.note.starts_with("pomdpsol failed")
            && let Some(target) = p.lb
        {
            let t_ours = time_to_reach(&o.trace, target);
            let t_peer = time_to_reach(&p.trace, target);
            let ratio = |t: Option<f64>, of: f64| {
                t.map_or("not reached".to_string(), |t| {
                    format!("{:.1}×", of / t.max(0.01))
                })
            };
            cmp.push(vec![
                m.to_string(),
                format!("{target:.5}"),
                format!("{:.2}", p.cpu_s),
                fmt(t_peer, 2),
                fmt(t_ours, 2),
                ratio(t_ours, p.cpu_s),
                t_peer.map_or("—".into(), |tp| ratio(t_ours, tp)),
                fmt(o.lb, 5),
            ]);
        }
    }
    if !cmp.is_empty() {
        let _ = writeln!(
            md,
            "\nTime (CPU s) for piano's bounded solver to reach SARSOP's final lower bound (times below 0.01 s count as 0.01):\n"
        );
        md.push_str(&markdown_table(
            &[
                "model",
                "SARSOP final LB",
                "SARSOP ran",
                "SARSOP reached it at",
                "piano reached it at",
                "SARSOP ran ÷ piano",
                "SARSOP reached ÷ piano",
                "piano final LB",
            ],
            &cmp,
        ));
    }
    write_file(&out, "summary.md", &md)?;
    for m in &models {
        let labels: Vec<(String, &[TracePoint])> = rows
            .iter()
            .filter(|r| r.model == *m && r.trace.len() > 1)
            .map(|r| {
                let label = if r.solver == PEER {
                    PEER.to_string()
                } else {
                    format!("piano {}", r.solver)
                };
                (label, r.trace.as_slice())
            })
            .collect();
        let traces: Vec<(&str, &[TracePoint])> =
            labels.iter().map(|(l, t)| (l.as_str(), *t)).collect();
        if !traces.is_empty() {
            write_file(
                &out,
                &format!("{m}.svg"),
                &draw::bounds_svg(&traces, &format!("{m}: bounds at b0 over CPU time")),
            )?;
        }
    }
    println!("{md}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sarsop_logs_and_simulator_output_parse() {
        let log = "SARSOP initializing ...\n-----\n Time   |#Trial |#Backup |LBound    |UBound    |Precision  |#Alphas |#Beliefs  \n-----\n 0       0       0        -20        92.8206    112.821     3        1        \n 0.5     33      936      19.3711    19.3721    0.000976551 5        21       \n-----\n\nSARSOP finishing ...\n";
        let rows = parse_sarsop_log(log);
        assert_eq!(
            rows,
            vec![(0.0, -20.0, 92.8206, 3), (0.5, 19.3711, 19.3721, 5)]
        );
        let sim = "#Simulations  | Exp Total Reward | 95% Confidence Interval\n--------\n 100           13.528             (6.41046, 20.6456)\n";
        assert_eq!(parse_pomdpsim(sim), Some((13.528, 6.41046, 20.6456)));
    }
}

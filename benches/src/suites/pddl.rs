//! `pddl`: classical planning on a folder of PDDL domains (one subfolder per domain with a
//! `domain.pddl` and problem files), piano's configurations side by side with Fast
//! Downward and pyperplan.
//!
//! ```text
//! cargo xtask bench --suite pddl --data ../shared/benchmarks/pddl \
//!     [--configs gbfs-hff,astar-hmax,astar-lmcut,sat] [--time-limit 60] \
//!     [--peer ../shared/tools/pddl/run.py | --peer DIR-OF-PEER-CSVS] [--problems blocks,gripper]
//! ```
//!
//! piano configurations: `bfs`, `astar-H`, `gbfs-H`, `wastar-H` (H one of blind, hmax,
//! hadd, hff, lmcut), `sat` (sequential SATPlan) and `sat-forall` (∀-step). Peer
//! configurations (`fd-lama-first`, `fd-astar-lmcut`, `pp-gbfs-hff`, `pp-astar-hmax`,
//! `pp-bfs`, `pp-sat`) are run by the shared `run.py` when `--peer` names it, or read from
//! `<config>.csv` files when `--peer` names a folder of earlier results.
//!
//! Times: the peers report CPU seconds of the planner process; piano's `cpu_s` is the CPU
//! time of the thread that parsed, grounded and searched (from `/proc/thread-self/schedstat`),
//! `time_s` its wall-clock time. The files are read before the clock starts. Every plan is
//! validated by piano's validator and, when `simulate.py` is found beside `run.py` (or in
//! `<data>/../../tools/pddl/`), by that independent simulator.

use crate::BenchArgs;
use crate::report::{csv_field, machine_description, markdown_table, median, progress, write_file};
use piano_task::{
    HeuristicKind, Limit, Limits, SatEncoding, SatParams, SatStatus, SearchAlgorithm, SearchParams,
    SearchStatus, TaskError, ground_with, pddl, satplan, search, validate,
};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const PEERS: &[&str] = &[
    "fd-lama-first",
    "fd-astar-lmcut",
    "pp-gbfs-hff",
    "pp-astar-hmax",
    "pp-bfs",
    "pp-sat",
];

#[derive(Clone, Debug, Default)]
struct Row {
    config: String,
    domain: String,
    problem: String,
    status: String,
    solved: bool,
    length: Option<usize>,
    cost: Option<u64>,
    expansions: Option<u64>,
    time_s: f64,
    cpu_s: f64,
    valid: String,
}

fn natural_key(s: &str) -> Vec<(u64, String)> {
    let mut out = Vec::new();
    let mut num = String::new();
    let mut text = String::new();
    for c in s.chars() {
        if c.is_ascii_digit() {
            if !text.is_empty() {
                out.push((0, std::mem::take(&mut text).to_lowercase()));
            }
            num.push(c);
        } else {
            if !num.is_empty() {
                out.push((num.parse::<u64>().unwrap_or(0) + 1, String::new()));
                num.clear();
            }
            text.push(c);
        }
    }
    if !num.is_empty() {
        out.push((num.parse::<u64>().unwrap_or(0) + 1, String::new()));
    }
    if !text.is_empty() {
        out.push((0, text.to_lowercase()));
    }
    out
}

/// (domain, problem file name, domain path, problem path), in run.py's order.
fn problems(
    data: &Path,
    filters: &[String],
) -> Result<Vec<(String, String, PathBuf, PathBuf)>, String> {
    let mut domains: Vec<String> = std::fs::read_dir(data)
        .map_err(|e| format!("{}: {e}", data.display()))?
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("domain.pddl").exists())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|d| d != "extra")
        .collect();
    domains.sort();
    let mut out = Vec::new();
    for d in domains {
        let dir = data.join(&d);
        let mut probs: Vec<String> = std::fs::read_dir(&dir)
            .map_err(|e| format!("{}: {e}", dir.display()))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.ends_with(".pddl") && n != "domain.pddl")
            .collect();
        probs.sort_by_key(|p| natural_key(p));
        for p in probs {
            let name = format!("{d}/{p}");
            if filters.is_empty() || filters.iter().any(|f| name.contains(f.as_str())) {
                out.push((d.clone(), p.clone(), dir.join("domain.pddl"), dir.join(&p)));
            }
        }
    }
    Ok(out)
}

/// CPU time of the calling thread, in seconds (Linux), or `None`.
fn thread_cpu() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// The thread's CPU time as a [`Limits::clock`], so that time limits mean CPU seconds as
/// they do for the peers (falls back to zero, i.e. no time limit, where unavailable).
fn cpu_clock() -> Duration {
    Duration::from_secs_f64(thread_cpu().unwrap_or(0.0))
}

enum Planner {
    Search(SearchParams),
    Sat(SatEncoding),
}

/// The memory budget of one run (grounding, then search or SATPlan), as `piano pddl`'s default.
const MEMORY_BYTES: usize = 4 << 30;

/// `timeout`, or `memory` when the memory budget ran out.
fn limit_status(limit: Option<Limit>) -> &'static str {
    if limit == Some(Limit::Memory) {
        "memory"
    } else {
        "timeout"
    }
}

fn planner(config: &str, limit: Duration) -> Result<Planner, String> {
    let limits = Limits {
        time: Some(limit),
        max_memory_bytes: Some(MEMORY_BYTES),
        clock: Some(cpu_clock),
        ..Default::default()
    };
    match config {
        "sat" => return Ok(Planner::Sat(SatEncoding::Sequential)),
        "sat-forall" => return Ok(Planner::Sat(SatEncoding::ForallStep)),
        "bfs" => {
            return Ok(Planner::Search(SearchParams {
                algorithm: SearchAlgorithm::Bfs,
                heuristic: HeuristicKind::Blind,
                limits,
                ..Default::default()
            }));
        }
        _ => {}
    }
    let (a, h) = config
        .split_once('-')
        .ok_or_else(|| format!("unknown configuration {config:?}"))?;
    let algorithm =
        SearchAlgorithm::parse(a).ok_or_else(|| format!("unknown search {a:?} in {config:?}"))?;
    let heuristic =
        HeuristicKind::parse(h).ok_or_else(|| format!("unknown heuristic {h:?} in {config:?}"))?;
    Ok(Planner::Search(SearchParams {
        algorithm,
        heuristic,
        limits,
        ..Default::default()
    }))
}

fn run_piano(
    config: &str,
    dom: &str,
    prob: &str,
    dtext: &str,
    ptext: &str,
    limit: Duration,
) -> Result<(Row, Vec<String>), String> {
    let planner = planner(config, limit)?;
    let c0 = thread_cpu().unwrap_or(0.0);
    let t0 = Instant::now();
    let mut row = Row {
        config: config.into(),
        domain: dom.into(),
        problem: prob.into(),
        ..Default::default()
    };
    // Grounding runs within the run's budgets too: a problem too large for them is a row
    // with status timeout or memory, not a runaway benchmark.
    let ground_limits = Limits {
        time: Some(limit),
        max_memory_bytes: Some(MEMORY_BYTES),
        clock: Some(cpu_clock),
        ..Default::default()
    };
    let grounded = pddl::parse_domain(dtext, "domain.pddl").and_then(|d| {
        pddl::parse_problem(ptext, prob, &d).and_then(|p| ground_with(&d, &p, &ground_limits))
    });
    let task = match grounded {
        Ok(t) => t,
        Err(e) => {
            row.status = match e {
                TaskError::GroundingTimeLimit { .. } => "timeout".into(),
                TaskError::GroundingMemoryLimit { .. } => "memory".into(),
                e => return Err(format!("{dom}/{prob}: {e}")),
            };
            row.time_s = t0.elapsed().as_secs_f64();
            row.cpu_s = thread_cpu().map_or(row.time_s, |c| c - c0);
            return Ok((row, Vec::new()));
        }
    };
    let remaining = limit.saturating_sub(Duration::from_secs_f64(
        thread_cpu().map_or(t0.elapsed().as_secs_f64(), |c| c - c0),
    ));
    let (plan, status, expansions) = match planner {
        Planner::Search(mut params) => {
            params.limits.time = Some(remaining);
            params.limits.max_memory_bytes =
                Some(MEMORY_BYTES.saturating_sub(task.estimated_bytes()));
            let r = search(&task, &params);
            let status = match r.status {
                SearchStatus::Solved => "solved",
                SearchStatus::Unsolvable => "unsolvable",
                SearchStatus::LimitReached => limit_status(r.limit),
            };
            (r.plan, status, Some(r.stats.expanded))
        }
        Planner::Sat(encoding) => {
            let r = satplan(
                &task,
                &SatParams {
                    encoding,
                    max_steps: 1000,
                    limits: Limits {
                        time: Some(remaining),
                        clock: Some(cpu_clock),
                        max_memory_bytes: Some(MEMORY_BYTES.saturating_sub(task.estimated_bytes())),
                        ..Default::default()
                    },
                },
            );
            let status = match r.status {
                SatStatus::Solved => "solved",
                SatStatus::NoPlanWithin(_) => "unsolvable",
                SatStatus::LimitReached => limit_status(r.limit),
            };
            (r.plan, status, None)
        }
    };
    row.time_s = t0.elapsed().as_secs_f64();
    row.cpu_s = thread_cpu().map_or(row.time_s, |c| c - c0);
    row.status = status.into();
    row.expansions = expansions;
    row.solved = status == "solved";
    let mut names = Vec::new();
    if row.solved {
        row.valid = match validate(&task, &plan) {
            Ok(_) => "piano-ok".into(),
            Err(e) => format!("piano-FAIL({e})"),
        };
        row.length = Some(plan.len());
        row.cost = Some(task.plan_cost(&plan));
        names = plan
            .iter()
            .map(|&o| task.operators[o].name.clone())
            .collect();
    }
    Ok((row, names))
}

fn read_peer_csv(path: &Path, config: &str) -> Result<Vec<Row>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("{}: no column {name}", path.display()))
    };
    let (cd, cp, cs, cl, ct, cv) = (
        col("domain")?,
        col("problem")?,
        col("status")?,
        col("plan_length")?,
        col("time_s")?,
        col("valid")?,
    );
    Ok(lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let get = |i: usize| f.get(i).copied().unwrap_or("");
            let t = get(ct).parse().unwrap_or(f64::NAN);
            Row {
                config: config.into(),
                domain: get(cd).into(),
                problem: get(cp).into(),
                status: get(cs).into(),
                solved: get(cs) == "solved",
                length: get(cl).parse().ok(),
                cost: None,
                expansions: None,
                time_s: t,
                cpu_s: t,
                valid: get(cv).into(),
            }
        })
        .collect())
}

fn optimal_lengths(data: &Path) -> BTreeMap<(String, String), usize> {
    let mut out = BTreeMap::new();
    if let Ok(text) = std::fs::read_to_string(data.join("optimal-lengths.csv")) {
        for l in text.lines().skip(1) {
            let f: Vec<&str> = l.split(',').collect();
            if let (Some(d), Some(p), Some(n)) = (
                f.first(),
                f.get(1),
                f.get(2).and_then(|n| n.trim().parse().ok()),
            ) {
                out.insert((d.to_string(), p.to_string()), n);
            }
        }
    }
    out
}

fn simulator(args: &BenchArgs, data: &Path) -> Option<PathBuf> {
    let mut cands = Vec::new();
    if let Some(p) = &args.peer
        && p.is_file()
    {
        cands.push(p.with_file_name("simulate.py"));
    }
    cands.push(data.join("../../tools/pddl/simulate.py"));
    cands.into_iter().find(|p| p.exists())
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let data = args
        .data
        .clone()
        .unwrap_or_else(|| PathBuf::from("fixtures/pddl"));
    let configs: Vec<String> = if args.configs.is_empty() {
        ["gbfs-hff", "astar-hmax", "astar-lmcut", "sat"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        args.configs.clone()
    };
    let limit = Duration::try_from_secs_f64(args.time_limit)
        .ok()
        .filter(|d| !d.is_zero())
        .ok_or_else(|| {
            format!(
                "--time-limit {}: expected a positive number of seconds",
                args.time_limit
            )
        })?;
    let probs = problems(&data, &args.problems)?;
    if probs.is_empty() {
        return Err(format!("no problems found under {}", data.display()));
    }
    let out = args.out_dir();
    let optimal = optimal_lengths(&data);
    let sim = simulator(args, &data);
    let mine: Vec<&String> = configs
        .iter()
        .filter(|c| !PEERS.contains(&c.as_str()))
        .collect();
    let peers: Vec<&String> = configs
        .iter()
        .filter(|c| PEERS.contains(&c.as_str()))
        .collect();
    for c in &mine {
        planner(c, limit)?;
    }
    let mut rows: Vec<Row> = Vec::new();
    let bar = progress((mine.len() * probs.len()) as u64, "pddl");
    for c in &mine {
        for (dom, prob, dpath, ppath) in &probs {
            bar.set_message(format!("{c} {dom}/{prob}"));
            let dtext =
                std::fs::read_to_string(dpath).map_err(|e| format!("{}: {e}", dpath.display()))?;
            let ptext =
                std::fs::read_to_string(ppath).map_err(|e| format!("{}: {e}", ppath.display()))?;
            let (mut row, plan) = run_piano(c, dom, prob, &dtext, &ptext, limit)?;
            if row.solved {
                let dir = out.join("plans").join(c.as_str()).join(dom);
                let name = format!("{}.plan", prob.trim_end_matches(".pddl"));
                let text = plan.iter().map(|s| format!("{s}\n")).collect::<String>();
                std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
                std::fs::write(dir.join(&name), text)
                    .map_err(|e| format!("{}: {e}", dir.display()))?;
                if let Some(sim) = &sim {
                    let ok = Command::new("python3")
                        .arg(sim)
                        .arg(dpath)
                        .arg(ppath)
                        .arg(dir.join(&name))
                        .output()
                        .map(|o| o.status.success())
                        .unwrap_or(false);
                    row.valid.push_str(if ok { "+sim-ok" } else { "+sim-FAIL" });
                }
            }
            rows.push(row);
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    // Peers: run run.py, or read earlier CSVs.
    if !peers.is_empty() {
        let peer = args
            .peer
            .clone()
            .ok_or("peer configurations need --peer (run.py, or a folder of its CSVs)")?;
        let dir = if peer.is_dir() {
            peer
        } else {
            let dir = out.join("peers");
            let list = peers
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(",");
            eprintln!("piano-bench: running peers {list} with {}", peer.display());
            let status = Command::new("python3")
                .arg(&peer)
                .arg("--bench")
                .arg(&data)
                .arg("--out")
                .arg(&dir)
                .arg("--configs")
                .arg(&list)
                .arg("--limit")
                .arg(format!("{}", args.time_limit))
                .arg("-j")
                .arg(args.jobs().to_string())
                .status()
                .map_err(|e| format!("{}: {e}", peer.display()))?;
            if !status.success() {
                return Err(format!("{} failed ({status})", peer.display()));
            }
            dir
        };
        let wanted: std::collections::HashSet<(String, String)> = probs
            .iter()
            .map(|(d, p, _, _)| (d.clone(), p.clone()))
            .collect();
        for c in &peers {
            let mut r = read_peer_csv(&dir.join(format!("{c}.csv")), c)?;
            r.retain(|x| wanted.contains(&(x.domain.clone(), x.problem.clone())));
            rows.extend(r);
        }
    }
    // raw.csv
    let mut csv = String::from(
        "config,domain,problem,status,solved,length,cost,expansions,time_s,cpu_s,valid,optimal_length\n",
    );
    for r in &rows {
        let opt = optimal
            .get(&(r.domain.clone(), r.problem.clone()))
            .map_or(String::new(), |n| n.to_string());
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{:.4},{:.4},{},{opt}",
            csv_field(&r.config),
            csv_field(&r.domain),
            csv_field(&r.problem),
            csv_field(&r.status),
            u8::from(r.solved),
            r.length.map_or(String::new(), |x| x.to_string()),
            r.cost.map_or(String::new(), |x| x.to_string()),
            r.expansions.map_or(String::new(), |x| x.to_string()),
            r.time_s,
            r.cpu_s,
            csv_field(&r.valid)
        );
    }
    write_file(&out, "raw.csv", &csv)?;
    let md = summary(&rows, &configs, &probs, &optimal, args);
    write_file(&out, "summary.md", &md)?;
    println!("{md}");
    let invalid: Vec<&Row> = rows
        .iter()
        .filter(|r| r.solved && r.valid.contains("FAIL"))
        .collect();
    if !invalid.is_empty() {
        return Err(format!(
            "{} plans failed validation (see raw.csv)",
            invalid.len()
        ));
    }
    Ok(())
}

fn summary(
    rows: &[Row],
    configs: &[String],
    probs: &[(String, String, PathBuf, PathBuf)],
    optimal: &BTreeMap<(String, String), usize>,
    args: &BenchArgs,
) -> String {
    let by = |c: &str| -> BTreeMap<(String, String), &Row> {
        rows.iter()
            .filter(|r| r.config == c)
            .map(|r| ((r.domain.clone(), r.problem.clone()), r))
            .collect()
    };
    let mut md = String::new();
    let _ = writeln!(md, "machine: {}", machine_description());
    let _ = writeln!(
        md,
        "time limit {} s per problem, {} problems\n",
        args.time_limit,
        probs.len()
    );
    let mut table = Vec::new();
    for c in configs {
        let m = by(c);
        let solved: Vec<&&Row> = m.values().filter(|r| r.solved).collect();
        let times: Vec<f64> = solved.iter().map(|r| r.cpu_s).collect();
        let with_opt: Vec<&&&Row> = solved
            .iter()
            .filter(|r| optimal.contains_key(&(r.domain.clone(), r.problem.clone())))
            .collect();
        let opt_ok = with_opt
            .iter()
            .filter(|r| r.length == optimal.get(&(r.domain.clone(), r.problem.clone())).copied())
            .count();
        let exp: Vec<f64> = solved
            .iter()
            .filter_map(|r| r.expansions.map(|e| e as f64))
            .collect();
        let lens: Vec<f64> = solved
            .iter()
            .filter_map(|r| r.length.map(|l| l as f64))
            .collect();
        table.push(vec![
            c.clone(),
            format!("{}/{}", solved.len(), probs.len()),
            format!("{:.3}", times.iter().sum::<f64>()),
            median(&times).map_or("-".into(), |t| format!("{t:.4}")),
            median(&exp).map_or("-".into(), |e| format!("{e:.0}")),
            median(&lens).map_or("-".into(), |l| format!("{l:.0}")),
            format!("{opt_ok}/{}", with_opt.len()),
        ]);
    }
    md.push_str(&markdown_table(
        &[
            "config",
            "solved",
            "total CPU s (solved)",
            "median CPU s",
            "median expansions",
            "median length",
            "optimal length / with reference",
        ],
        &table,
    ));
    // Side by side with peers.
    let pairs = [
        ("gbfs-hff", "pp-gbfs-hff"),
        ("gbfs-hff", "fd-lama-first"),
        ("astar-hmax", "pp-astar-hmax"),
        ("astar-lmcut", "fd-astar-lmcut"),
        ("sat", "pp-sat"),
        ("bfs", "pp-bfs"),
    ];
    let mut cmp = Vec::new();
    for (mine, peer) in pairs {
        if !configs.iter().any(|c| c == mine) || !configs.iter().any(|c| c == peer) {
            continue;
        }
        let (a, b) = (by(mine), by(peer));
        let peer_solved: Vec<&(String, String)> =
            b.iter().filter(|(_, r)| r.solved).map(|(k, _)| k).collect();
        let mut t_mine = 0.0;
        let mut t_peer = 0.0;
        let mut faster = 0;
        let mut both = 0;
        let mut ratios = Vec::new();
        for k in &peer_solved {
            let rb = b[*k];
            t_peer += rb.cpu_s;
            match a.get(*k) {
                Some(ra) if ra.solved => {
                    t_mine += ra.cpu_s;
                    both += 1;
                    if ra.cpu_s < rb.cpu_s {
                        faster += 1;
                    }
                    // Times below 1 ms are counted as 1 ms: the ratio is a lower bound there.
                    ratios.push(rb.cpu_s / ra.cpu_s.max(1e-3));
                }
                _ => t_mine += args.time_limit,
            }
        }
        let cov_a = a.values().filter(|r| r.solved).count();
        cmp.push(vec![
            format!("{mine} vs {peer}"),
            format!("{cov_a} vs {}", peer_solved.len()),
            format!("{both}/{}", peer_solved.len()),
            format!("{t_mine:.3}"),
            format!("{t_peer:.3}"),
            format!("{:.1}×", t_peer / t_mine.max(1e-9)),
            median(&ratios).map_or("-".into(), |r| format!("{r:.1}×")),
            format!("{faster}/{}", peer_solved.len()),
        ]);
    }
    if !cmp.is_empty() {
        md.push('\n');
        md.push_str(&markdown_table(
            &[
                "piano vs peer",
                "coverage",
                "piano solves of peer's",
                "piano CPU s on peer's solved",
                "peer CPU s",
                "total ratio",
                "median ratio",
                "piano faster on",
            ],
            &cmp,
        ));
    }
    // Per problem.
    let mut per = Vec::new();
    let maps: Vec<_> = configs.iter().map(|c| by(c)).collect();
    for (d, p, _, _) in probs {
        let k = (d.clone(), p.clone());
        let mut row = vec![
            format!("{d}/{p}"),
            optimal.get(&k).map_or("-".into(), |n| n.to_string()),
        ];
        for m in &maps {
            row.push(match m.get(&k) {
                Some(r) if r.solved => format!("{} / {:.4}", r.length.unwrap_or(0), r.cpu_s),
                Some(r) => r.status.clone(),
                None => "-".into(),
            });
        }
        per.push(row);
    }
    let mut header = vec!["problem".to_string(), "optimal".to_string()];
    header.extend(configs.iter().map(|c| format!("{c} (length / CPU s)")));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    md.push('\n');
    md.push_str(&markdown_table(&header, &per));
    md
}

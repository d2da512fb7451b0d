//! `movingai`: every scenario of every Moving AI map under `--data` (default: the
//! project's `fixtures/movingai`), piano's grid A*, jump point search (JPS) and JPS+
//! (jumps looked up in a precomputed [`JumpTable`]) side by side with the `pathfinding`
//! crate's A* (the peer), same map representation and rules.
//!
//! ```text
//! cargo xtask bench --suite movingai --data ../shared/benchmarks/movingai [--runs 3]
//!     [--planners astar,jps,jps-plus,pathfinding,dijkstra] [--problems arena,maze]
//! ```
//!
//! Rules (the Moving AI README's): 8-connected, diagonal √2, no corner cutting. All three
//! searches read the same padded `Vec<bool>` grid (a blocked border, so no bounds checks);
//! the peer is called exactly as `../shared/tools/pathfinding-bench` calls it
//! (`pathfinding::prelude::astar` with an `OrderedFloat<f64>` cost, a successor closure
//! returning a `Vec` of up to 8 neighbours, the octile heuristic). Maps and scenarios are
//! loaded before the clock starts; each timed region is one pass over all scenarios of a
//! map and holds nothing but the searches (the thread's CPU clock is read just before and
//! after it; on a shared machine CPU time is the fairer measure, and wall-clock totals
//! are printed too). With `--runs N` each pass is repeated N times
//! (algorithms interleaved) and the median pass time is reported. Every length is
//! compared with the scenario's optimum (1e-4, or the printed precision of the file).
//!
//! JPS+'s jump table is built once per map outside the timed passes; its build time (CPU
//! seconds, median of one build per run) is reported in a column of its own, and the
//! summary gives the ratio to the peer both without and with that build time.

use crate::BenchArgs;
use crate::report::{csv_field, machine_description, markdown_table, median, progress, write_file};
use ordered_float::OrderedFloat;
use piano_search::grid::{
    Connectivity, Grid, GridSearcher, Heuristic, Scenario, check_scenarios, load_scenarios, octile,
    scenario_map_path,
};
use piano_search::jps::JumpTable;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

const ALGOS: &[&str] = &["astar", "jps", "jps-plus", "pathfinding"];
const KNOWN: &[&str] = &["astar", "jps", "jps-plus", "pathfinding", "dijkstra"];

fn find_scens(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
    let rd = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            find_scens(&p, out)?;
        } else if p.to_string_lossy().ends_with(".map.scen") {
            out.push(p);
        }
    }
    Ok(())
}

/// The peer's grid: the same padded layout as piano's (`(w + 2) × (h + 2)`, border
/// blocked), built from piano's parsed grid so both see identical cells.
struct PeerGrid {
    pw: usize,
    free: Vec<bool>,
}

impl PeerGrid {
    fn new(g: &Grid) -> Self {
        let pw = g.width() + 2;
        let mut free = vec![false; pw * (g.height() + 2)];
        for y in 0..g.height() {
            for x in 0..g.width() {
                free[(y + 1) * pw + x + 1] = g.is_free(x, y);
            }
        }
        Self { pw, free }
    }
}

/// One scenario solved by the `pathfinding` crate's A*: the path length.
fn peer_astar(g: &PeerGrid, s: &Scenario) -> Option<f64> {
    let pw = g.pw as isize;
    let card = [1isize, -1, pw, -pw];
    let diag = [(1isize, pw), (1, -pw), (-1, pw), (-1, -pw)];
    let free = &g.free;
    let start = (s.start.1 + 1) * g.pw + s.start.0 + 1;
    let goal = (s.goal.1 + 1) * g.pw + s.goal.0 + 1;
    let (gx, gy) = ((goal % g.pw) as f64, (goal / g.pw) as f64);
    let upw = g.pw;
    pathfinding::prelude::astar(
        &start,
        |&u| {
            let mut out: Vec<(usize, OrderedFloat<f64>)> = Vec::with_capacity(8);
            let ui = u as isize;
            for &o in &card {
                let v = (ui + o) as usize;
                if free[v] {
                    out.push((v, OrderedFloat(1.0)));
                }
            }
            for &(a, b) in &diag {
                let v = (ui + a + b) as usize;
                if free[v] && free[(ui + a) as usize] && free[(ui + b) as usize] {
                    out.push((v, OrderedFloat(std::f64::consts::SQRT_2)));
                }
            }
            out
        },
        |&u| OrderedFloat(octile((u % upw) as f64 - gx, (u / upw) as f64 - gy)),
        |&u| u == goal,
    )
    .map(|(_, c)| c.0)
}

#[derive(Clone, Debug)]
struct Outcome {
    length: Option<f64>,
    expansions: Option<usize>,
}

/// CPU time of the calling thread in seconds (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`),
/// read just before and just after a timed pass.
fn thread_cpu() -> Option<f64> {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9)
}

/// One pass over all scenarios: (wall seconds, CPU seconds of this thread).
fn run_pass(
    algo: &str,
    grid: &Grid,
    peer: &PeerGrid,
    searcher: &mut GridSearcher,
    table: Option<&JumpTable<'_>>,
    scens: &[Scenario],
    out: &mut Vec<Outcome>,
) -> (f64, f64) {
    out.clear();
    out.reserve(scens.len());
    let c0 = thread_cpu();
    let t0 = Instant::now();
    match algo {
        "astar" | "dijkstra" => {
            let h = if algo == "astar" {
                Heuristic::Octile
            } else {
                Heuristic::Zero
            };
            for s in scens {
                let r = searcher
                    .astar(grid, s.start, s.goal, Connectivity::Eight, h, 1.0)
                    .expect("checked scenario");
                out.push(Outcome {
                    length: r.cost(),
                    expansions: Some(r.expansions),
                });
            }
        }
        "jps" => {
            for s in scens {
                let r = searcher
                    .jps(grid, s.start, s.goal)
                    .expect("checked scenario");
                out.push(Outcome {
                    length: r.cost(),
                    expansions: Some(r.expansions),
                });
            }
        }
        "jps-plus" => {
            let table = table.expect("a jump table for jps-plus");
            for s in scens {
                let r = searcher
                    .jps_plus(table, s.start, s.goal)
                    .expect("checked scenario");
                out.push(Outcome {
                    length: r.cost(),
                    expansions: Some(r.expansions),
                });
            }
        }
        _ => {
            for s in scens {
                out.push(Outcome {
                    length: peer_astar(peer, s),
                    expansions: None,
                });
            }
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = match (c0, thread_cpu()) {
        (Some(a), Some(b)) => b - a,
        _ => wall,
    };
    (wall, cpu)
}

struct MapResult {
    name: String,
    scenarios: usize,
    /// Per algorithm: median pass CPU time, matches, median expansions, median wall time.
    per_algo: Vec<(String, f64, usize, Option<f64>, f64)>,
    /// Median CPU seconds to build the JPS+ jump table (when jps-plus ran).
    table_build: Option<f64>,
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let data = args
        .data
        .clone()
        .unwrap_or_else(|| PathBuf::from("fixtures/movingai"));
    let algos: Vec<String> = if args.planners.is_empty() {
        ALGOS.iter().map(|s| s.to_string()).collect()
    } else {
        args.planners.clone()
    };
    for a in &algos {
        if !KNOWN.contains(&a.as_str()) {
            return Err(format!("unknown planner {a:?}: use {}", KNOWN.join(", ")));
        }
    }
    let mut scens = Vec::new();
    find_scens(&data, &mut scens)?;
    if !args.problems.is_empty() {
        scens.retain(|p| {
            args.problems
                .iter()
                .any(|f| p.to_string_lossy().contains(f.as_str()))
        });
    }
    if scens.is_empty() {
        return Err(format!("no .map.scen files under {}", data.display()));
    }
    let runs = args.runs.max(1);
    let mut csv = String::from(
        "map,algorithm,line,start_x,start_y,goal_x,goal_y,expected,length,match,expansions\n",
    );
    let mut results = Vec::new();
    let bar = progress((scens.len() * runs * algos.len()) as u64, "movingai");
    for scen in &scens {
        let scenarios = load_scenarios(scen).map_err(|e| e.to_string())?;
        let map = scenario_map_path(scen, &scenarios)
            .ok_or_else(|| format!("{}: no scenarios", scen.display()))?;
        let grid = Grid::load_movingai(&map).map_err(|e| e.to_string())?;
        check_scenarios(&grid, &scenarios, scen).map_err(|e| e.to_string())?;
        let peer = PeerGrid::new(&grid);
        let mut searcher = GridSearcher::new(&grid);
        let plus = algos.iter().any(|a| a == "jps-plus");
        let mut builds = Vec::new();
        let mut table = None;
        if plus {
            for _ in 0..runs {
                let c0 = thread_cpu();
                let t = JumpTable::new(&grid).map_err(|e| format!("{}: {e}", map.display()))?;
                let c1 = thread_cpu();
                builds.push(c1.zip(c0).map_or(0.0, |(b, a)| b - a));
                table = Some(t);
            }
        }
        let name = scen
            .strip_prefix(&data)
            .unwrap_or(scen)
            .to_string_lossy()
            .trim_end_matches(".map.scen")
            .to_string();
        bar.set_message(name.clone());
        let mut times: Vec<Vec<f64>> = vec![Vec::new(); algos.len()];
        let mut walls: Vec<Vec<f64>> = vec![Vec::new(); algos.len()];
        let mut first: Vec<Vec<Outcome>> = vec![Vec::new(); algos.len()];
        let mut buf = Vec::new();
        for r in 0..runs {
            for (k, a) in algos.iter().enumerate() {
                let (w, c) = run_pass(
                    a,
                    &grid,
                    &peer,
                    &mut searcher,
                    table.as_ref(),
                    &scenarios,
                    &mut buf,
                );
                times[k].push(c);
                walls[k].push(w);
                if r == 0 {
                    first[k] = buf.clone();
                }
                bar.inc(1);
            }
        }
        let mut per_algo = Vec::new();
        for (k, a) in algos.iter().enumerate() {
            let mut matches = 0;
            let mut exps = Vec::new();
            for (s, o) in scenarios.iter().zip(&first[k]) {
                let ok = o.length.is_some_and(|l| s.matches(l));
                matches += ok as usize;
                if let Some(e) = o.expansions {
                    exps.push(e as f64);
                }
                let _ = writeln!(
                    csv,
                    "{},{a},{},{},{},{},{},{},{},{},{}",
                    csv_field(&name),
                    s.line,
                    s.start.0,
                    s.start.1,
                    s.goal.0,
                    s.goal.1,
                    s.optimal,
                    o.length.map_or("".into(), |l| format!("{l:.8}")),
                    ok,
                    o.expansions.map_or("".into(), |e| e.to_string())
                );
            }
            per_algo.push((
                a.clone(),
                median(&times[k]).unwrap_or(f64::NAN),
                matches,
                median(&exps),
                median(&walls[k]).unwrap_or(f64::NAN),
            ));
        }
        results.push(MapResult {
            name,
            scenarios: scenarios.len(),
            per_algo,
            table_build: plus.then(|| median(&builds).unwrap_or(f64::NAN)),
        });
    }
    bar.finish_and_clear();
    let out = args.out_dir();
    write_file(&out, "raw.csv", &csv)?;
    let md = summary(&results, &algos, runs, &data);
    write_file(&out, "summary.md", &md)?;
    print!("{md}");
    let all_optimal = results
        .iter()
        .all(|m| m.per_algo.iter().all(|p| p.2 == m.scenarios));
    if all_optimal {
        Ok(())
    } else {
        Err("some lengths differ from the scenario optima (see summary.md)".into())
    }
}

fn summary(results: &[MapResult], algos: &[String], runs: usize, data: &Path) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# movingai: {} maps from {}\n",
        results.len(),
        data.display()
    );
    let _ = writeln!(md, "machine: {}", machine_description());
    let _ = writeln!(
        md,
        "runs per map: {runs}; times are the median over runs of one pass (every scenario of the map once), \
         in CPU seconds of the benchmark thread (wall-clock totals below); ratios are peer ÷ piano CPU time; \
         \"jps-plus table s\" is the CPU time to build the map's jump table, once per map, not in \"jps-plus s\"\n"
    );
    let idx = |a: &str| algos.iter().position(|x| x == a);
    let peer = idx("pathfinding");
    let plus = idx("jps-plus");
    // The piano algorithms compared with the peer, in the order given.
    let compared: Vec<usize> = match peer {
        Some(p) => (0..algos.len()).filter(|&k| k != p).collect(),
        None => Vec::new(),
    };
    let mut header: Vec<String> = vec!["map".into(), "scenarios".into()];
    for a in algos {
        header.push(format!("{a} s"));
        header.push(format!("{a} optimal"));
        if a != "pathfinding" {
            header.push(format!("{a} median exp."));
        }
        if a == "jps-plus" {
            header.push("jps-plus table s".into());
        }
    }
    for &k in &compared {
        header.push(format!("pathfinding ÷ {}", algos[k]));
    }
    if peer.is_some() && plus.is_some() {
        header.push("pathfinding ÷ (jps-plus + table)".into());
    }
    let ratio = |p: f64, a: f64| format!("{:.1}×", p / a);
    let mut rows = Vec::new();
    let mut totals = vec![0.0f64; algos.len()];
    let mut wall_totals = vec![0.0f64; algos.len()];
    let mut total_matches = vec![0usize; algos.len()];
    let mut total_build = 0.0f64;
    let mut total_scen = 0;
    for m in results {
        let mut row = vec![m.name.clone(), m.scenarios.to_string()];
        for (k, (a, t, ok, e, w)) in m.per_algo.iter().enumerate() {
            totals[k] += t;
            wall_totals[k] += w;
            total_matches[k] += ok;
            row.push(format!("{t:.4}"));
            row.push(format!("{ok}/{}", m.scenarios));
            if a != "pathfinding" {
                row.push(e.map_or("-".into(), |e| format!("{e:.0}")));
            }
            if a == "jps-plus" {
                let b = m.table_build.unwrap_or(f64::NAN);
                total_build += b;
                row.push(format!("{b:.4}"));
            }
        }
        if let Some(p) = peer {
            for &k in &compared {
                row.push(ratio(m.per_algo[p].1, m.per_algo[k].1));
            }
            if let Some(j) = plus {
                let b = m.table_build.unwrap_or(f64::NAN);
                row.push(ratio(m.per_algo[p].1, m.per_algo[j].1 + b));
            }
        }
        total_scen += m.scenarios;
        rows.push(row);
    }
    let mut row = vec!["**all**".into(), total_scen.to_string()];
    for (k, a) in algos.iter().enumerate() {
        row.push(format!("{:.4}", totals[k]));
        row.push(format!("{}/{total_scen}", total_matches[k]));
        if a != "pathfinding" {
            row.push("".into());
        }
        if a == "jps-plus" {
            row.push(format!("{total_build:.4}"));
        }
    }
    if let Some(p) = peer {
        for &k in &compared {
            row.push(format!("**{}**", ratio(totals[p], totals[k])));
        }
        if let Some(j) = plus {
            row.push(format!("**{}**", ratio(totals[p], totals[j] + total_build)));
        }
    }
    rows.push(row);
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    md.push_str(&markdown_table(&h, &rows));
    let _ = writeln!(md);
    for (k, a) in algos.iter().enumerate() {
        let _ = writeln!(md, "wall-clock total {a}: {:.3} s", wall_totals[k]);
    }
    if let Some(p) = peer {
        for &k in &compared {
            let _ = writeln!(
                md,
                "wall-clock ratio pathfinding ÷ {}: {:.1}×",
                algos[k],
                wall_totals[p] / wall_totals[k]
            );
        }
    }
    md
}

//! The MotionBenchMaker Panda problems (`--data ../shared/benchmarks/mbm`): piano-arm's
//! [`ArmRrtConnect`] on the 699 valid problems of the 7 sets, and with `--peer` VAMP's
//! RRT-Connect on the same problems in the same command, side by side.
//!
//! ```text
//! cargo xtask bench --suite mbm --data ../shared/benchmarks/mbm [--runs 3]
//!     [--peer ../shared/tools/vamp-bench/run.py] [--problems cage,box] [--time-limit 10]
//! ```
//!
//! Settings are VAMP's run's (`run.py`'s defaults): RRT-Connect with range 1.0
//! ([`piano_arm::DEFAULT_RANGE`], `ArmRrtConnectParams::default()`), dynamic
//! domain and tree balancing, collision resolution 32, one trial per problem, each
//! problem replayed `--runs` times from the same seed (the same computation each time:
//! piano's seed is derived from `--seed`, the set and the problem index) keeping the
//! fastest planning time and, separately, the fastest simplification time (run.py's
//! `--repeat-same`). Timed: the planner call alone (the scene is compiled into lanes
//! before the clock starts, as VAMP builds its environment before planning), then the
//! simplification of the planner's path, twice from the same path: piano-sampling's
//! [`Pipeline::vamp`] (VAMP's default: straight line, greedy shortcut, B-spline; the
//! figures of the main table) and OMPL's sequence ([`simplify_with`], the second table),
//! both with every motion checked by the arm's rake (1 s budget each). Every planner path
//! and every simplified path is re-checked in f64 at resolution 32 and 128; path lengths
//! are joint-space L2 after simplification, VAMP's `cost`.
//! "lane checks/s" is the number of configurations that went through the 8-lane FK and
//! collision check during planning, divided by the planning time.
//!
//! The peer: `--peer` names VAMP's `run.py` (or the folder holding it); it is started
//! with `$VAMP_BUILD_DIR/venv/bin/python` when that exists (default `VAMP_BUILD_DIR`
//! `/tmp/vamp-bench`), else `python3`, with `--repeat-same <runs> --no-path`. Without
//! `--peer` (or `$PIANO_VAMP_RUN`) only piano runs, and the table says so.
//!
//! Output (`bench-results/mbm/`): `results.md` (the table), `piano.json` (one record
//! per problem), `vamp.json` (run.py's document) when the peer ran.

use crate::BenchArgs;
use crate::report::{machine_description, markdown_table, write_file};
use piano_arm::{
    ArmChecker, ArmModel, ArmRrtConnect, ArmRrtConnectParams, DisabledPairs, PANDA_RESOLUTION,
    ProblemSet, Robot, SimdLevel, SphereModel,
};
use piano_cspace::seeded_rng;
use piano_sampling::Termination;
use piano_sampling::simplify::{Pipeline, simplify_with};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::Instant;

/// One problem's result (the fastest of the replays).
struct Row {
    set: String,
    problem: u32,
    solved: bool,
    plan_us: f64,
    simplify_us: f64,
    ompl_simplify_us: f64,
    iterations: u64,
    lane_configs: u64,
    initial_length: f64,
    length: f64,
    ompl_length: f64,
    bad32: bool,
    bad128: bool,
    /// The simplified path fails the f64 check at 32 / at 128.
    simplified_bad: (bool, bool),
    ompl_simplified_bad: (bool, bool),
    deterministic: bool,
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let data = args
        .data
        .clone()
        .ok_or("the mbm suite needs --data ../shared/benchmarks/mbm")?;
    let panda = if data.join("panda/index.json").is_file() {
        data.join("panda")
    } else {
        data.clone()
    };
    let index: Value = read_json(&panda.join("index.json"))?;
    let mut sets: Vec<String> = index["sets"]
        .as_object()
        .ok_or("index.json: no `sets` object")?
        .keys()
        .cloned()
        .collect();
    if !args.problems.is_empty() {
        sets.retain(|s| args.problems.iter().any(|p| s.contains(p.as_str())));
    }
    let raw = panda.join("raw");
    let robot = Robot::from_urdf_file(&raw.join("panda.urdf")).map_err(|e| e.to_string())?;
    let spheres = SphereModel::from_urdf_file(&raw.join("panda_spherized.urdf"))
        .map_err(|e| e.to_string())?;
    let srdf = DisabledPairs::from_srdf_file(&raw.join("panda.srdf")).map_err(|e| e.to_string())?;
    let model = Arc::new(ArmModel::new(&robot, &spheres, Some(&srdf)).map_err(|e| e.to_string())?);
    let runs = args.runs.max(1);
    let vamp_pipeline = Pipeline::vamp();
    let load_start = loadavg();
    let wall = Instant::now();
    let mut rows = Vec::new();
    for (si_set, set) in sets.iter().enumerate() {
        let file = panda.join(
            index["sets"][set]["file"]
                .as_str()
                .ok_or_else(|| format!("index.json: set {set} has no file"))?,
        );
        let ps = ProblemSet::load(&file).map_err(|e| e.to_string())?;
        ps.check_robot(&model).map_err(|e| e.to_string())?;
        for p in ps.problems.iter().filter(|p| p.valid) {
            let checker = Arc::new(
                ArmChecker::<7>::new(model.clone(), ps.environment(p), PANDA_RESOLUTION)
                    .map_err(|e| e.to_string())?,
            );
            let si = Arc::new(checker.clone().space_information());
            let start = p.start::<7>().map_err(|e| e.to_string())?;
            let goals = p.goals::<7>().map_err(|e| e.to_string())?;
            let seed = args.seed ^ ((si_set as u64) << 32) ^ p.index as u64;
            let mut best: Option<Row> = None;
            for _ in 0..runs {
                let mut planner = ArmRrtConnect::new(ArmRrtConnectParams::default());
                let mut rng = seeded_rng(seed);
                let mut termination = Termination::time(args.time_limit);
                let before = checker.rake_counts().blocks;
                let t0 = Instant::now();
                let outcome = planner.solve(&checker, &start, &goals, &mut termination, &mut rng);
                let plan_us = t0.elapsed().as_secs_f64() * 1e6;
                let lane_configs = 8 * (checker.rake_counts().blocks - before);
                let solved = outcome.status.is_exact() && outcome.path.is_some();
                let mut row = Row {
                    set: set.clone(),
                    problem: p.index,
                    solved,
                    plan_us,
                    simplify_us: 0.0,
                    ompl_simplify_us: 0.0,
                    iterations: outcome.stats.iterations,
                    lane_configs,
                    initial_length: f64::NAN,
                    length: f64::NAN,
                    ompl_length: f64::NAN,
                    bad32: false,
                    bad128: false,
                    simplified_bad: (false, false),
                    ompl_simplified_bad: (false, false),
                    deterministic: true,
                };
                if let (true, Some(planned)) = (solved, outcome.path) {
                    let recheck = |path: &[[f64; 7]]| {
                        (
                            !checker.check_path_f64(path, PANDA_RESOLUTION),
                            !checker.check_path_f64(path, 4.0 * PANDA_RESOLUTION),
                        )
                    };
                    (row.bad32, row.bad128) = recheck(&planned);
                    row.initial_length = si.path_length(&planned);
                    let mut path = planned.clone();
                    let mut budget = Termination::time(1.0);
                    let mut srng = seeded_rng(seed ^ 0x5151);
                    let t0 = Instant::now();
                    vamp_pipeline.run(&*checker, &mut path, &mut budget, &mut srng);
                    row.simplify_us = t0.elapsed().as_secs_f64() * 1e6;
                    row.simplified_bad = recheck(&path);
                    row.length = si.path_length(&path);
                    let mut path = planned;
                    let mut budget = Termination::time(1.0);
                    let mut srng = seeded_rng(seed ^ 0x5151);
                    let t0 = Instant::now();
                    simplify_with(&*checker, &mut path, &mut budget, &mut srng);
                    row.ompl_simplify_us = t0.elapsed().as_secs_f64() * 1e6;
                    row.ompl_simplified_bad = recheck(&path);
                    row.ompl_length = si.path_length(&path);
                }
                best = Some(match best {
                    None => row,
                    Some(b) => {
                        let same = b.iterations == row.iterations
                            && b.solved == row.solved
                            && b.lane_configs == row.lane_configs
                            && b.length.total_cmp(&row.length).is_eq()
                            && b.ompl_length.total_cmp(&row.ompl_length).is_eq();
                        Row {
                            plan_us: b.plan_us.min(row.plan_us),
                            simplify_us: b.simplify_us.min(row.simplify_us),
                            ompl_simplify_us: b.ompl_simplify_us.min(row.ompl_simplify_us),
                            deterministic: b.deterministic && same,
                            ..b
                        }
                    }
                });
            }
            rows.extend(best);
        }
    }
    let piano_wall = wall.elapsed().as_secs_f64();
    let load_piano_end = loadavg();
    let out = args.out_dir();
    let piano_json: Vec<Value> = rows
        .iter()
        .map(|r| {
            json!({"set": r.set, "problem": r.problem, "solved": r.solved, "plan_us": r.plan_us,
                   "simplify_us": r.simplify_us, "ompl_simplify_us": r.ompl_simplify_us,
                   "iterations": r.iterations, "lane_configs": r.lane_configs,
                   "initial_length": r.initial_length, "length": r.length,
                   "ompl_length": r.ompl_length, "invalid_at_32": r.bad32,
                   "invalid_at_128": r.bad128,
                   "simplified_invalid_at_32": r.simplified_bad.0,
                   "simplified_invalid_at_128": r.simplified_bad.1,
                   "ompl_simplified_invalid_at_32": r.ompl_simplified_bad.0,
                   "ompl_simplified_invalid_at_128": r.ompl_simplified_bad.1,
                   "deterministic": r.deterministic})
        })
        .collect();
    write_file(
        &out,
        "piano.json",
        &serde_json::to_string_pretty(&piano_json).map_err(|e| e.to_string())?,
    )?;

    let peer = args
        .peer
        .clone()
        .or_else(|| std::env::var_os("PIANO_VAMP_RUN").map(PathBuf::from));
    let vamp = match &peer {
        Some(p) => Some(run_vamp(p, &data, &sets, runs, &out)?),
        None => None,
    };

    let mut table_rows = Vec::new();
    let mut ompl_rows = Vec::new();
    let mut groups: Vec<(String, Vec<&Row>)> = sets
        .iter()
        .map(|s| (s.clone(), rows.iter().filter(|r| &r.set == s).collect()))
        .collect();
    groups.push(("**all**".to_string(), rows.iter().collect()));
    for (name, rs) in &groups {
        let ok: Vec<&&Row> = rs.iter().filter(|r| r.solved).collect();
        let med = |f: &dyn Fn(&Row) -> f64| pct(&ok.iter().map(|r| f(r)).collect::<Vec<_>>(), 0.5);
        let plan: Vec<f64> = ok.iter().map(|r| r.plan_us).collect();
        let configs: u64 = ok.iter().map(|r| r.lane_configs).sum();
        let rate = configs as f64 / (plan.iter().sum::<f64>() * 1e-6);
        let count = |f: &dyn Fn(&Row) -> bool| ok.iter().filter(|r| f(r)).count();
        let (pm, sm, om) = (
            pct(&plan, 0.5),
            med(&|r| r.simplify_us),
            med(&|r| r.ompl_simplify_us),
        );
        let mut row = vec![
            name.clone(),
            format!("{}/{}", ok.len(), rs.len()),
            f1(pm),
            f1(pct(&plan, 0.95)),
            f1(sm),
            f1(med(&|r| r.iterations as f64)),
            format!("{:.1} M", rate / 1e6),
            format!(
                "{} → {}",
                f2(med(&|r| r.initial_length)),
                f2(med(&|r| r.length))
            ),
            format!(
                "{} / {} / {} / {}",
                count(&|r| r.bad32),
                count(&|r| r.bad128),
                count(&|r| r.simplified_bad.0),
                count(&|r| r.simplified_bad.1)
            ),
        ];
        let mut orow = vec![
            name.clone(),
            f1(om),
            f2(med(&|r| r.ompl_length)),
            format!(
                "{} / {}",
                count(&|r| r.ompl_simplified_bad.0),
                count(&|r| r.ompl_simplified_bad.1)
            ),
            ratio(om, sm),
        ];
        if let Some(v) = &vamp {
            let key = if name.starts_with("**") {
                None
            } else {
                Some(name.as_str())
            };
            let st = match key {
                Some(k) => &v["summary"]["sets"][k],
                None => &v["summary"]["all"],
            };
            let vp = st["plan_median_us"].as_f64();
            let vs = st["simplify_median_us"].as_f64();
            row.extend([
                format!(
                    "{}/{}",
                    st["solved"].as_u64().unwrap_or(0),
                    st["attempts"].as_u64().unwrap_or(0)
                ),
                f1(vp),
                f1(st["plan_p95_us"].as_f64()),
                f1(vs),
                f1(st["iterations_median"].as_f64()),
                f2(st["cost_median"].as_f64()),
                format!(
                    "{}/{}",
                    st["path_valid_vamp"].as_u64().unwrap_or(0),
                    st["solved"].as_u64().unwrap_or(0)
                ),
                ratio(pm, vp),
                ratio(sm, vs),
            ]);
            orow.push(ratio(om, vs));
        }
        table_rows.push(row);
        ompl_rows.push(orow);
    }
    let mut header = vec![
        "set",
        "piano solved",
        "plan median µs",
        "plan p95 µs",
        "simplify median µs",
        "iterations median",
        "lane checks/s",
        "length median, planned → simplified",
        "invalid @32 / @128: planned, simplified",
    ];
    let mut ompl_header = vec![
        "set",
        "OMPL-sequence simplify median µs",
        "length median",
        "invalid @32 / @128",
        "time ÷ piano's VAMP pipeline",
    ];
    if vamp.is_some() {
        header.extend([
            "VAMP solved",
            "VAMP plan median µs",
            "VAMP plan p95 µs",
            "VAMP simplify median µs",
            "VAMP iterations median",
            "VAMP length median",
            "VAMP simplified valid (its check @32)",
            "plan ratio piano/VAMP",
            "simplify ratio piano/VAMP",
        ]);
        ompl_header.push("time ÷ VAMP's simplify");
    }
    let mut md = String::new();
    md.push_str(&format!(
        "# MBM Panda: piano-arm ArmRrtConnect{}\n\n",
        if vamp.is_some() { " vs VAMP" } else { "" }
    ));
    md.push_str(&format!(
        "{}; lane SIMD level {}; runs (best of identical replays) {runs}; piano wall {piano_wall:.1} s; \
         load average {:.2} → {:.2} during piano{}.\n\n",
        machine_description(),
        SimdLevel::detect().name(),
        load_start,
        load_piano_end,
        match &vamp {
            Some(v) => format!(
                ", {} → {} during VAMP (wall {} s, iteration mean {} over the 699: 471.542 identifies a correct build)",
                fmt_load(&v["summary"]["summary"]["loadavg_start"]),
                fmt_load(&v["summary"]["summary"]["loadavg_end"]),
                v["summary"]["summary"]["wall_s"],
                v["summary"]["all"]["iterations_mean"]
                    .as_f64()
                    .map(|x| format!("{x:.3}"))
                    .unwrap_or_else(|| "n/a".into())
            ),
            None => "; VAMP not run (no --peer or $PIANO_VAMP_RUN): piano only".to_string(),
        }
    ));
    md.push_str(
        "Simplification: piano-sampling's `Pipeline::vamp()` (straight line, then up to 5 rounds \
         of greedy shortcut + one B-spline step), every motion through the arm's rake.\n\n",
    );
    md.push_str(&markdown_table(&header, &table_rows));
    md.push_str(
        "\nThe same planner paths simplified by OMPL's sequence (`simplify_with`: reductions, \
         collapse, random shortcuts, B-spline; through the rake):\n\n",
    );
    md.push_str(&markdown_table(&ompl_header, &ompl_rows));
    let nondet = rows.iter().filter(|r| !r.deterministic).count();
    md.push_str(&format!(
        "\nReplays that differed from the first run of their problem (iterations, lane checks, simplified lengths): {nondet}.\n"
    ));
    write_file(&out, "results.md", &md)?;
    println!("{md}");
    println!("written to {}", out.display());
    Ok(())
}

/// Runs VAMP's run.py and returns `{"summary": <its summary line>}`.
fn run_vamp(
    peer: &Path,
    data: &Path,
    sets: &[String],
    runs: usize,
    out: &Path,
) -> Result<Value, String> {
    let script = if peer.is_dir() {
        peer.join("run.py")
    } else {
        peer.to_path_buf()
    };
    if !script.is_file() {
        return Err(format!("--peer: {} is not VAMP's run.py", script.display()));
    }
    let build = std::env::var_os("VAMP_BUILD_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/tmp/vamp-bench"));
    let venv_py = build.join("venv/bin/python");
    let python = if venv_py.is_file() {
        venv_py
    } else {
        PathBuf::from("python3")
    };
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let json_out = out.join("vamp.json");
    let output = Command::new(&python)
        .arg(&script)
        .arg("--data")
        .arg(data)
        .args(["--sets", &sets.join(",")])
        .args(["--repeat-same", &runs.to_string(), "--no-path"])
        .arg("--json-out")
        .arg(&json_out)
        .output()
        .map_err(|e| format!("starting {} {}: {e}", python.display(), script.display()))?;
    if !output.status.success() {
        return Err(format!(
            "VAMP's run.py failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let last = stdout
        .lines()
        .rev()
        .find(|l| l.contains("\"summary\""))
        .ok_or("VAMP's run.py printed no summary line")?;
    let summary: Value =
        serde_json::from_str(last).map_err(|e| format!("VAMP's summary line: {e}"))?;
    Ok(json!({ "summary": summary }))
}

fn read_json(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The 1-minute load average, NaN where /proc/loadavg cannot be read.
fn loadavg() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(f64::NAN)
}

fn fmt_load(v: &Value) -> String {
    v.get(0)
        .and_then(Value::as_f64)
        .map(|x| format!("{x:.2}"))
        .unwrap_or_else(|| "n/a".into())
}

/// run.py's percentile: linear interpolation between order statistics.
fn pct(xs: &[f64], q: f64) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let k = (v.len() - 1) as f64 * q;
    let f = k.floor() as usize;
    let c = (f + 1).min(v.len() - 1);
    Some(v[f] + (v[c] - v[f]) * (k - f as f64))
}

fn f2(x: Option<f64>) -> String {
    x.map(|x| format!("{x:.2}")).unwrap_or_else(|| "n/a".into())
}

fn f1(x: Option<f64>) -> String {
    x.map(|x| format!("{x:.1}")).unwrap_or_else(|| "n/a".into())
}

fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => format!("{:.2}", a / b),
        _ => "n/a".into(),
    }
}

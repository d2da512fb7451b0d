//! `--suite omplapp`: OMPL.app's rigid-body problems, read from `--data` (the files may
//! not be copied into this repository). With `--peer PATH/ompl_bench` the OMPL harness
//! (`../shared/tools/ompl-bench`) runs the same planner on the same problem in the same
//! session, and every piano path is validated by it independently (FCL at 1% resolution).
//!
//! ```text
//! cargo xtask bench --suite omplapp --data ../shared/benchmarks/omplapp \
//!     --planners rrt-connect,rrt,prm,est --runs 20 --time-limit 30 --peer /tmp/ompl-bench/ompl_bench
//! ```
//!
//! `--data` may be any folder of OMPL.app cfgs (a user's own: the robot's reference
//! point is computed from its mesh, no `problems.json` needed); the shared set's nine
//! problems run in the table's order, any other folder's `.cfg` files in name order.
//! Without `--data` the suite writes piano's generated problems
//! (`piano_collision::omplapp_gen::standard_set`: walls with gaps and clutter, SE(2) and
//! SE(3)) into `<out>/generated/` and runs those, with the peer when given.

use super::geometric::{BenchProblem, PeerResult, RunRecord, parse_ompl_log, run_suite};
use crate::BenchArgs;
use piano_collision::omplapp::{OmplAppProblem, OmplSpace};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The geometric problems, in the order of the issue's table.
pub const PROBLEMS: &[&str] = &[
    "2D/RandomPolygons_planar.cfg",
    "2D/Maze_planar.cfg",
    "2D/BugTrap_planar.cfg",
    "3D/cubicles.cfg",
    "3D/Twistycool.cfg",
    "3D/Home.cfg",
    "3D/Apartment.cfg",
    "3D/alpha-1.0.cfg",
    "3D/alpha-1.5.cfg",
];

/// The cfgs of a data folder: the shared set's [`PROBLEMS`] in order when they are
/// there, else every `.cfg` directly in the folder, by name.
fn cfgs(data: &Path) -> Result<Vec<String>, String> {
    if PROBLEMS.iter().all(|rel| data.join(rel).is_file()) {
        return Ok(PROBLEMS.iter().map(|s| s.to_string()).collect());
    }
    let entries = std::fs::read_dir(data).map_err(|e| format!("{}: {e}", data.display()))?;
    let mut out: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".cfg"))
        .collect();
    out.sort();
    if out.is_empty() {
        return Err(format!(
            "{}: no OMPL.app problems here (neither the shared set's 2D/ and 3D/ cfgs nor .cfg files)",
            data.display()
        ));
    }
    Ok(out)
}

/// Loads the suite's problems from the data folder ([`cfgs`]).
pub fn load(data: &Path, filter: &[String]) -> Result<Vec<BenchProblem>, String> {
    let mut out = Vec::new();
    for rel in cfgs(data)? {
        let path = data.join(&rel);
        if !filter.is_empty() && !filter.iter().any(|f| rel.contains(f.as_str())) {
            continue;
        }
        let p = OmplAppProblem::load(&path).map_err(|e| e.to_string())?;
        let mut b = match p.space {
            OmplSpace::SE2 => BenchProblem::new(&p.name, p.se2_problem().expect("SE2")),
            OmplSpace::SE3 => BenchProblem::new(&p.name, p.se3_problem().expect("SE3")),
        };
        b.cfg = Some(path.clone());
        b.planner_params = p.planners.clone();
        b.sampler = (p.sampler != "uniform").then(|| p.sampler.clone());
        out.push(b);
    }
    Ok(out)
}

fn ompl_planner(planner: &str) -> String {
    piano_optimal::registry::find_geometric(planner)
        .map_or_else(|| planner.replace('-', ""), |p| p.ompl.to_string())
}

/// Runs the OMPL harness on one problem and planner.
fn run_peer(
    bin: &Path,
    out: &Path,
    problem: &BenchProblem,
    planner: &str,
    args: &BenchArgs,
) -> Option<PeerResult> {
    let cfg = problem.cfg.as_ref()?;
    let logs = out.join("ompl-logs");
    std::fs::create_dir_all(&logs).ok()?;
    let log = logs.join(format!("{}_{}.log", problem.name, ompl_planner(planner)));
    let status = Command::new(bin)
        .arg("bench")
        .arg(cfg)
        .arg(ompl_planner(planner))
        .arg(args.time_limit.to_string())
        .arg(args.runs.to_string())
        .arg(&log)
        .arg("0.01")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .ok()?;
    if !status.success() {
        eprintln!(
            "piano-bench: the OMPL harness failed on {} with {planner}",
            problem.name
        );
        return None;
    }
    parse_ompl_log(&log, args.time_limit)
}

/// Validates a piano path with the OMPL harness (FCL, 1% resolution).
fn validate_with_peer(
    bin: &Path,
    out: &Path,
    problem: &BenchProblem,
    record: &RunRecord,
) -> Option<bool> {
    let cfg = problem.cfg.as_ref()?;
    let path = record.path.as_ref()?;
    if !record.solved() {
        return None;
    }
    let dir = out.join("paths");
    std::fs::create_dir_all(&dir).ok()?;
    let file = dir.join(format!(
        "{}_{}_{}.path",
        problem.name, record.planner, record.seed
    ));
    let mut text = String::new();
    for s in path {
        writeln!(
            text,
            "{}",
            s.iter()
                .map(|x| format!("{x:.17}"))
                .collect::<Vec<_>>()
                .join(" ")
        )
        .unwrap();
    }
    std::fs::write(&file, text).ok()?;
    let output = Command::new(bin)
        .arg("validate")
        .arg(cfg)
        .arg(&file)
        .output()
        .ok()?;
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).ok()?;
    let ok =
        json["invalid_states"].as_u64() == Some(0) && json["invalid_motions"].as_u64() == Some(0);
    if !ok {
        eprintln!(
            "piano-bench: OMPL's validator rejects {}: {}",
            file.display(),
            String::from_utf8_lossy(&output.stdout).trim()
        );
    }
    Some(ok)
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    run_as("omplapp", args)
}

/// Runs the OMPL.app problems under another suite's name (its outputs and summary
/// title), as `--suite convergence --data ...` does.
pub fn run_as(suite: &str, args: &BenchArgs) -> Result<(), String> {
    let out = args.out_dir();
    let data: PathBuf = match &args.data {
        Some(d) => d.clone(),
        None => {
            let dir = out.join("generated");
            for spec in piano_collision::omplapp_gen::standard_set() {
                spec.generate().write(&dir).map_err(|e| e.to_string())?;
            }
            dir
        }
    };
    let problems = load(&data, &args.problems)?;
    let peer_bin = args.peer.clone();
    let peer = |p: &BenchProblem, planner: &str| {
        peer_bin
            .as_ref()
            .and_then(|b| run_peer(b, &out, p, planner, args))
    };
    let validate = |p: &BenchProblem, r: &RunRecord| {
        peer_bin
            .as_ref()
            .and_then(|b| validate_with_peer(b, &out, p, r))
    };
    run_suite(suite, &problems, args, &peer, &validate)
}

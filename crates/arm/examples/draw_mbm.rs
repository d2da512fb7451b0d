//! Plans one MotionBenchMaker Panda problem with piano-sampling's RRT-Connect through
//! [`ArmChecker`], shortens the path with piano-sampling's simplifier, re-checks it in f64
//! and writes the pictures: `NAME.svg` (top, front and side views) and `NAME.html` (the
//! 3D player).
//!
//! ```text
//! cargo run --release -p piano-arm --example draw_mbm -- \
//!     [--problems fixtures/arm/panda/bookshelf_small.json] [--index 1] [--seed 1] \
//!     [--iterations 100000] [--out docs/modules/06_learning_and_arms] [--name bookshelf_small]
//! ```
//!
//! The robot is the fixture Panda (`fixtures/arm/panda/panda_spherized.urdf` for the
//! kinematics and the spheres, `panda.srdf` for the disabled pairs). Planning is budgeted
//! by iterations, not time, so the pictures are the same on every machine.

use piano_arm::draw::{DrawOptions, orthographic_svg, player_html};
use piano_arm::{ArmChecker, ArmModel, PANDA_RESOLUTION, ProblemSet};
use piano_cspace::seeded_rng;
use piano_sampling::simplify::simplify;
use piano_sampling::{Planner, RrtConnect, RrtConnectParams, Termination};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

struct Args {
    problems: PathBuf,
    index: Option<u32>,
    seed: u64,
    iterations: u64,
    out: PathBuf,
    name: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        problems: PathBuf::from(ROOT).join("fixtures/arm/panda/bookshelf_small.json"),
        index: None,
        seed: 1,
        iterations: 100_000,
        out: PathBuf::from(ROOT).join("docs/modules/06_learning_and_arms"),
        name: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--problems" => a.problems = PathBuf::from(value()?),
            "--out" => a.out = PathBuf::from(value()?),
            "--name" => a.name = Some(value()?),
            "--index" => {
                a.index = Some(
                    value()?
                        .parse()
                        .map_err(|_| "--index takes a problem number (0 to 4294967295)")?,
                )
            }
            "--seed" => {
                a.seed = value()?
                    .parse()
                    .map_err(|_| "--seed takes a non-negative integer")?
            }
            "--iterations" => {
                a.iterations = value()?
                    .parse()
                    .ok()
                    .filter(|&n: &u64| (1..=100_000_000).contains(&n))
                    .ok_or("--iterations takes an integer from 1 to 100000000")?
            }
            other => {
                return Err(format!(
                    "unknown flag {other} (--problems, --index, --seed, --iterations, --out, --name)"
                ));
            }
        }
    }
    Ok(a)
}

fn run(args: &Args) -> Result<(), String> {
    let urdf = PathBuf::from(ROOT).join("fixtures/arm/panda/panda_spherized.urdf");
    let srdf = PathBuf::from(ROOT).join("fixtures/arm/panda/panda.srdf");
    let model =
        Arc::new(ArmModel::from_files(&urdf, &urdf, Some(&srdf)).map_err(|e| e.to_string())?);
    let set = ProblemSet::load(&args.problems).map_err(|e| e.to_string())?;
    set.check_robot(&model).map_err(|e| e.to_string())?;
    let problem = match args.index {
        Some(i) => set.problems.iter().find(|p| p.index == i),
        None => set.problems.iter().find(|p| p.valid),
    }
    .ok_or_else(|| format!("{}: no such (valid) problem", set.file))?;
    let env = set.environment(problem);
    let checker = Arc::new(
        ArmChecker::<7>::new(model.clone(), env.clone(), PANDA_RESOLUTION)
            .map_err(|e| e.to_string())?,
    );
    let si = Arc::new(checker.clone().space_information());
    let pp = problem
        .planning_problem(si.clone())
        .map_err(|e| e.to_string())?;
    let mut rng = seeded_rng(args.seed);
    let outcome = RrtConnect::new(RrtConnectParams { range: Some(2.0) }).solve(
        &pp,
        &mut Termination::iterations(args.iterations),
        &mut rng,
    );
    let mut path = match (outcome.status.is_exact(), outcome.path) {
        (true, Some(p)) => p,
        _ => {
            return Err(format!(
                "no path within {} iterations (status {:?})",
                args.iterations, outcome.status
            ));
        }
    };
    let raw = path.len();
    simplify(
        &si,
        &mut path,
        &mut Termination::iterations(1_000),
        &mut rng,
    );
    if !checker.check_path_f64(&path, 4.0 * PANDA_RESOLUTION) {
        return Err("the simplified path fails the f64 re-check at resolution 128".into());
    }
    let name = args.name.clone().unwrap_or_else(|| set.set.clone());
    let options = DrawOptions {
        title: format!("{} #{}", set.set, problem.index),
        ..Default::default()
    };
    let svg = orthographic_svg(&model, &env, &path, &options).map_err(|e| e.to_string())?;
    let html = player_html(&model, &env, &path, &options).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    for (ext, text) in [("svg", &svg), ("html", &html)] {
        let file = args.out.join(format!("{name}.{ext}"));
        std::fs::write(&file, text).map_err(|e| format!("{}: {e}", file.display()))?;
        println!("wrote {} ({} bytes)", file.display(), text.len());
    }
    println!(
        "{} #{}: {} waypoints from RRT-Connect ({} iterations), {} after simplification, valid in f64 at resolution 128",
        set.set,
        problem.index,
        raw,
        outcome.stats.iterations,
        path.len()
    );
    Ok(())
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("draw_mbm: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("draw_mbm: {e}");
            ExitCode::from(1)
        }
    }
}

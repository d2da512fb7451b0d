//! Plans the MotionBenchMaker Panda problems with piano-sampling's generic RRT-Connect
//! through [`ArmChecker`] (f64 state checks, raked f32 lane motion checks) and with
//! piano-arm's specialised [`ArmRrtConnect`], and prints per set the solved count and
//! the median and 95th-percentile planning time.
//!
//! ```text
//! cargo run --release -p piano-arm --example mbm [-- --set cage --set box --seed 1
//!     --time 10 --range 2 --planner generic|arm|both --data ../shared/benchmarks/mbm]
//! cargo run --release -p piano-arm --example mbm -- --checks 100000 [--set …]
//! ```
//!
//! With `--checks N` it plans nothing and measures the checks instead, on the first valid
//! problem of each set: N uniformly random configurations checked one at a time in f64
//! and 8 at a time in f32 lanes (every lane checked completely), then N/100 random
//! motions checked in f64 at the planner's resolution (stopping at the first invalid
//! configuration) and with the rake; it prints nanoseconds per configuration and per
//! motion and how often the two verdicts differ.
//!
//! Timed: `solve` only (the scene is compiled into lanes before the clock starts, as
//! VAMP builds its environment before planning). Every returned path is re-checked in
//! f64 at the planner's resolution (32) and at 4× (128); the invalid ones are counted.
//! Each problem's generator is seeded from (seed, set, problem index), so a run is
//! reproducible. The SIMD level the lane checks picked at run time is printed (`avx2` on
//! x86_64 CPUs with AVX2 and FMA, whatever the build flags).

use piano_arm::{
    ArmChecker, ArmModel, ArmRrtConnect, ArmRrtConnectParams, DisabledPairs, PANDA_RESOLUTION,
    ProblemSet, Robot, SphereModel,
};
use piano_cspace::seeded_rng;
use piano_sampling::{Planner, RrtConnect, RrtConnectParams, Termination};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

struct Args {
    sets: Vec<String>,
    data: PathBuf,
    seed: u64,
    time: f64,
    range: f64,
    planner: Which,
    checks: Option<usize>,
}

#[derive(Clone, Copy, PartialEq)]
enum Which {
    Generic,
    Arm,
    Both,
}

impl Which {
    fn accepts(self, generic: bool) -> bool {
        self == Which::Both || (self == Which::Generic) == generic
    }
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        sets: Vec::new(),
        data: PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/benchmarks/mbm"
        )),
        seed: 1,
        time: 10.0,
        // VAMP's RRTCSettings::range (rrtc_settings.hh); piano's default would be
        // 0.2 × the joint box's diagonal, 2.7 rad for the Panda.
        range: 2.0,
        planner: Which::Both,
        checks: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--set" => args.sets.push(value()?),
            "--data" => args.data = PathBuf::from(value()?),
            "--seed" => {
                args.seed = value()?
                    .parse()
                    .map_err(|_| "--seed takes a non-negative integer".to_string())?
            }
            "--time" => {
                args.time = value()?
                    .parse()
                    .ok()
                    .filter(|t: &f64| t.is_finite() && *t > 0.0)
                    .ok_or("--time takes a positive number of seconds")?
            }
            "--range" => {
                args.range = value()?
                    .parse()
                    .ok()
                    .filter(|r: &f64| r.is_finite() && *r > 0.0)
                    .ok_or("--range takes a positive joint-space distance")?
            }
            "--checks" => {
                args.checks = Some(
                    value()?
                        .parse()
                        .ok()
                        .filter(|n: &usize| (800..=100_000_000).contains(n))
                        .ok_or("--checks takes an integer from 800 to 100000000")?,
                )
            }
            "--planner" => {
                args.planner = match value()?.as_str() {
                    "generic" => Which::Generic,
                    "arm" => Which::Arm,
                    "both" => Which::Both,
                    _ => return Err("--planner takes generic, arm or both".to_string()),
                }
            }
            other => {
                return Err(format!(
                    "unknown flag {other} (--set, --data, --seed, --time, --range, --planner, --checks)"
                ));
            }
        }
    }
    if args.sets.is_empty() {
        args.sets = piano_arm::mbm::MBM_PANDA_SETS
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    Ok(args)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[k]
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("mbm: {e}");
            return ExitCode::from(2);
        }
    };
    let raw = args.data.join("panda/raw");
    let model = (|| -> Result<ArmModel, piano_arm::ArmError> {
        let robot = Robot::from_urdf_file(&raw.join("panda.urdf"))?;
        let spheres = SphereModel::from_urdf_file(&raw.join("panda_spherized.urdf"))?;
        let srdf = DisabledPairs::from_srdf_file(&raw.join("panda.srdf"))?;
        ArmModel::new(&robot, &spheres, Some(&srdf))
    })();
    let model = match model {
        Ok(m) => Arc::new(m),
        Err(e) => {
            eprintln!("mbm: {e}");
            return ExitCode::from(2);
        }
    };
    println!(
        "piano-arm MBM Panda, RRT-Connect (piano-sampling, range {}), resolution {PANDA_RESOLUTION}, \
         limit {} s/problem, seed {}, lane SIMD {}",
        args.range,
        args.time,
        args.seed,
        piano_arm::SimdLevel::detect().name()
    );
    if let Some(n) = args.checks {
        return measure_checks(&args, &model, n);
    }
    for generic in [true, false]
        .into_iter()
        .filter(|&g| args.planner.accepts(g))
    {
        println!(
            "\n{}",
            if generic {
                "piano-sampling RrtConnect through SpaceInformation (generic)"
            } else {
                "piano-arm ArmRrtConnect (specialised: dynamic domain, balance, rake only)"
            }
        );
        println!(
            "{:<18} {:>7} {:>7} {:>11} {:>11} {:>11} {:>9} {:>9}",
            "set", "valid", "solved", "median µs", "p95 µs", "mean µs", "bad@32", "bad@128"
        );
        let mut all_times = Vec::new();
        let mut total = (0usize, 0usize, 0usize, 0usize);
        for (si_set, set) in args.sets.iter().enumerate() {
            let file = args.data.join(format!("panda/problems/{set}.json"));
            let ps = match ProblemSet::load(&file).and_then(|ps| ps.check_robot(&model).map(|_| ps))
            {
                Ok(ps) => ps,
                Err(e) => {
                    eprintln!("mbm: {e}");
                    return ExitCode::from(2);
                }
            };
            let mut times = Vec::new();
            let (mut valid, mut solved, mut bad32, mut bad128) = (0, 0, 0, 0);
            for p in ps.problems.iter().filter(|p| p.valid) {
                valid += 1;
                let checker = Arc::new(
                    ArmChecker::<7>::new(model.clone(), ps.environment(p), PANDA_RESOLUTION)
                        .expect("the Panda has 7 joints"),
                );
                let mut rng = seeded_rng(args.seed ^ ((si_set as u64) << 32) ^ p.index as u64);
                let mut termination = Termination::time(args.time);
                let (outcome, dt) = if generic {
                    let si = Arc::new(checker.clone().space_information());
                    let problem = p.planning_problem(si).expect("7 joints per problem");
                    let mut planner = RrtConnect::new(RrtConnectParams {
                        range: Some(args.range),
                    });
                    let t0 = Instant::now();
                    let outcome = planner.solve(&problem, &mut termination, &mut rng);
                    (outcome, t0.elapsed().as_secs_f64() * 1e6)
                } else {
                    let start = p.start::<7>().expect("7 joints per problem");
                    let goals = p.goals::<7>().expect("7 joints per problem");
                    let mut planner = ArmRrtConnect::new(ArmRrtConnectParams {
                        range: args.range,
                        ..Default::default()
                    });
                    let t0 = Instant::now();
                    let outcome =
                        planner.solve(&checker, &start, &goals, &mut termination, &mut rng);
                    (outcome, t0.elapsed().as_secs_f64() * 1e6)
                };
                if let (true, Some(path)) = (outcome.status.is_exact(), outcome.path) {
                    solved += 1;
                    times.push(dt);
                    if !checker.check_path_f64(&path, PANDA_RESOLUTION) {
                        bad32 += 1;
                    }
                    if !checker.check_path_f64(&path, 4.0 * PANDA_RESOLUTION) {
                        bad128 += 1;
                    }
                }
            }
            times.sort_by(f64::total_cmp);
            let mean = times.iter().sum::<f64>() / times.len().max(1) as f64;
            println!(
                "{:<18} {:>7} {:>7} {:>11.1} {:>11.1} {:>11.1} {:>9} {:>9}",
                set,
                valid,
                solved,
                percentile(&times, 0.5),
                percentile(&times, 0.95),
                mean,
                bad32,
                bad128
            );
            all_times.extend(times);
            total.0 += valid;
            total.1 += solved;
            total.2 += bad32;
            total.3 += bad128;
        }
        all_times.sort_by(f64::total_cmp);
        let mean = all_times.iter().sum::<f64>() / all_times.len().max(1) as f64;
        println!(
            "{:<18} {:>7} {:>7} {:>11.1} {:>11.1} {:>11.1} {:>9} {:>9}",
            "all",
            total.0,
            total.1,
            percentile(&all_times, 0.5),
            percentile(&all_times, 0.95),
            mean,
            total.2,
            total.3
        );
    }
    ExitCode::SUCCESS
}

/// `--checks`: the cost of one configuration check and of one motion check, f64 against
/// lanes, on the first valid problem of each set.
fn measure_checks(args: &Args, model: &Arc<ArmModel>, n: usize) -> ExitCode {
    use piano_cspace::StateSpace;
    println!(
        "\n{:<18} {:>11} {:>11} {:>7} {:>8} {:>12} {:>12} {:>7}",
        "set", "f64 ns/q", "lanes ns/q", "ratio", "differ", "f64 ns/mot", "rake ns/mot", "differ"
    );
    for (si_set, set) in args.sets.iter().enumerate() {
        let file = args.data.join(format!("panda/problems/{set}.json"));
        let ps = match ProblemSet::load(&file).and_then(|ps| ps.check_robot(model).map(|_| ps)) {
            Ok(ps) => ps,
            Err(e) => {
                eprintln!("mbm: {e}");
                return ExitCode::from(2);
            }
        };
        let Some(p) = ps.problems.iter().find(|p| p.valid) else {
            continue;
        };
        let checker = ArmChecker::<7>::new(model.clone(), ps.environment(p), PANDA_RESOLUTION)
            .expect("the Panda has 7 joints");
        let space = checker.space();
        let mut rng = seeded_rng(args.seed ^ ((si_set as u64) << 32));
        let qs: Vec<[f64; 7]> = (0..n).map(|_| space.sample_uniform(&mut rng)).collect();
        let t0 = Instant::now();
        let scalar: Vec<bool> = qs.iter().map(|q| checker.is_valid_f64(q)).collect();
        let t_scalar = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let lanes = checker.is_valid_lanes(&qs);
        let t_lanes = t0.elapsed().as_secs_f64();
        let differ = scalar.iter().zip(&lanes).filter(|(a, b)| a != b).count();
        // Motions between valid configurations, as a planner asks for them: short ones
        // (at most the planner's range of 2 rad apart).
        let valid: Vec<[f64; 7]> = qs
            .iter()
            .zip(&scalar)
            .filter(|(_, v)| **v)
            .map(|(q, _)| *q)
            .collect();
        let m = (n / 100).min(valid.len().saturating_sub(1));
        let pairs: Vec<([f64; 7], [f64; 7])> = (0..m)
            .map(|i| {
                let a = valid[i];
                let b = valid[i + 1];
                let d = space.distance(&a, &b);
                (a, space.interpolate(&a, &b, (args.range / d).min(1.0)))
            })
            .collect();
        let t0 = Instant::now();
        let f64_ok: Vec<bool> = pairs
            .iter()
            .map(|(a, b)| checker.check_motion_f64(a, b, PANDA_RESOLUTION))
            .collect();
        let t_mf = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let rake_ok: Vec<bool> = pairs
            .iter()
            .map(|(a, b)| checker.check_motion_rake(a, b))
            .collect();
        let t_mr = t0.elapsed().as_secs_f64();
        let mdiffer = f64_ok.iter().zip(&rake_ok).filter(|(a, b)| a != b).count();
        println!(
            "{:<18} {:>11.0} {:>11.0} {:>7.2} {:>8} {:>12.0} {:>12.0} {:>7}   ({} of {} q valid, {} of {} motions valid)",
            set,
            t_scalar * 1e9 / n as f64,
            t_lanes * 1e9 / n as f64,
            t_scalar / t_lanes,
            differ,
            t_mf * 1e9 / m.max(1) as f64,
            t_mr * 1e9 / m.max(1) as f64,
            mdiffer,
            valid.len(),
            n,
            f64_ok.iter().filter(|v| **v).count(),
            m
        );
    }
    ExitCode::SUCCESS
}

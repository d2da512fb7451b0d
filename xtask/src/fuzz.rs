//! `cargo xtask fuzz` — runs every cargo-fuzz target in `fuzz/` for a while and reports the
//! executions each made.
//!
//! Each target starts from a corpus seeded with the project's fixtures of its format (the
//! corpus lives in `fuzz/corpus/<target>`, ignored by git, and grows from run to run). The
//! limits are the findings' definitions: an input that needs more than `RSS_LIMIT_MB` of
//! memory or more than `TIMEOUT_S` seconds is reported like a crash. Findings land in
//! `fuzz/artifacts/<target>/`; each one becomes a regression test in the reader's crate.

use crate::{cargo, root};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Memory a single input may use before libFuzzer reports it (`-rss_limit_mb`).
const RSS_LIMIT_MB: u32 = 2048;
/// Time a single input may take before libFuzzer reports it (`-timeout`, seconds).
const TIMEOUT_S: u32 = 10;
/// The largest input libFuzzer builds (`-max_len`, bytes).
const MAX_LEN: u32 = 65_536;

/// Every target with the fixture files that seed its corpus: (target, folder under
/// `fixtures/`, file-name suffixes).
const TARGETS: &[(&str, &str, &[&str])] = &[
    ("scene_json", "", &[".scene.json"]),
    ("omplapp_cfg", "", &[".cfg"]),
    ("movingai_map", "movingai", &[".map"]),
    ("movingai_scen", "movingai", &[".scen"]),
    ("pddl", "pddl", &[".pddl"]),
    ("pomdp", "pomdp", &[".pomdp", ".POMDP", ".pomdp.gz"]),
    ("mdp_json", "mdp", &[".mdp.json"]),
    ("obj_mesh", "meshes", &[".obj"]),
    (
        "omplapp_mesh",
        "omplapp/meshes",
        &[".obj", ".dae", ".stl", ".off"],
    ),
    ("arm_urdf", "arm", &[".urdf"]),
    ("arm_srdf", "arm", &[".srdf"]),
    ("mbm_problems", "arm", &[".json"]),
    ("sarsop_policy", "pomdp", &[".policy"]),
    // Plain models: the target compresses its input before reading it.
    ("pomdp_gz", "pomdp", &[".pomdp", ".POMDP"]),
    // An optional first byte (a control or non-ASCII byte) chooses the task or algorithm.
    ("pddl_plan", "pddl", &[".plan"]),
    ("visgraph_json", "visgraph", &[".json"]),
    ("tamp_scene", "tamp", &[".tamp.json"]),
    // Experience databases are generated (`piano learn collect`); their seed is in fuzz/seeds.
    ("learn_db", "learn", &[".db.json"]),
    ("learn_family", "learn", &[".json"]),
];

pub(crate) const USAGE: &str = "usage: cargo xtask fuzz [--time SECONDS] [--runs N] [--target NAME]
  runs each fuzz target (nightly + cargo-fuzz; installs cargo-fuzz if missing) for SECONDS
  (default 60) or N executions, whichever comes first, and prints the executions, rate,
  peak memory and corpus size per target; findings go to fuzz/artifacts/";

pub(crate) fn fuzz(args: &[String]) -> Result<(), String> {
    let mut seconds: u64 = 60;
    let mut runs_limit: Option<u64> = None;
    let mut only: Option<String> = None;
    let mut iter = args.iter();
    while let Some(arg) = iter.next() {
        match arg.as_str() {
            "--time" => {
                seconds = iter
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|&s| s > 0)
                    .ok_or("--time takes a whole number of seconds > 0")?;
            }
            "--runs" => {
                runs_limit = Some(
                    iter.next()
                        .and_then(|v| v.parse().ok())
                        .filter(|&n| n > 0)
                        .ok_or("--runs takes a whole number of executions > 0")?,
                );
            }
            "--target" => only = Some(iter.next().ok_or("--target takes a name")?.clone()),
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("fuzz: unknown argument {other:?}\n{USAGE}")),
        }
    }
    if let Some(name) = &only
        && !TARGETS.iter().any(|(t, _, _)| t == name)
    {
        let names: Vec<_> = TARGETS.iter().map(|(t, _, _)| *t).collect();
        return Err(format!(
            "fuzz: no target {name:?}; targets: {}",
            names.join(", ")
        ));
    }
    ensure_cargo_fuzz()?;
    let fuzz_dir = root().join("fuzz");
    // Build every target once, then run the binaries: a source edit during the campaign
    // must not rebuild (or break) the targets between runs.
    let mut build = Command::new("cargo");
    build
        .current_dir(&fuzz_dir)
        .args(["+nightly", "fuzz", "build"]);
    crate::run(build, "cargo +nightly fuzz build")?;
    // cargo-fuzz builds for the host (Linux here): target/<arch>-unknown-linux-gnu/release.
    let host = format!("{}-unknown-linux-gnu", std::env::consts::ARCH);
    let binaries = fuzz_dir.join("target").join(host).join("release");
    let mut rows = Vec::new();
    for (target, folder, suffixes) in TARGETS {
        if only.as_deref().is_some_and(|o| o != *target) {
            continue;
        }
        let corpus = fuzz_dir.join("corpus").join(target);
        let seeded = if *target == "pddl" {
            seed_pddl(&corpus, &root().join("fixtures").join(folder))
        } else {
            seed_corpus(&corpus, &root().join("fixtures").join(folder), suffixes)
        };
        seeded
            .and_then(|()| seed_corpus(&corpus, &fuzz_dir.join("seeds").join(target), &[""]))
            .map_err(|e| format!("seeding {}: {e}", corpus.display()))?;
        let artifacts = fuzz_dir.join("artifacts").join(target);
        std::fs::create_dir_all(&artifacts).map_err(|e| e.to_string())?;
        let upto = runs_limit.map_or(String::new(), |n| format!(" or {n} executions"));
        eprintln!("xtask: fuzzing {target} for {seconds} s{upto}");
        let mut command = Command::new(binaries.join(target));
        if let Some(n) = runs_limit {
            command.arg(format!("-runs={n}"));
        }
        let started = std::time::Instant::now();
        let output = command
            .current_dir(&fuzz_dir)
            // As cargo fuzz run sets it: the sanitizer's ODR check trips on Rust's symbols.
            .env("ASAN_OPTIONS", "detect_odr_violation=0")
            .arg(&corpus)
            .arg(format!("-max_total_time={seconds}"))
            .arg(format!("-rss_limit_mb={RSS_LIMIT_MB}"))
            .arg(format!("-malloc_limit_mb={RSS_LIMIT_MB}"))
            .arg(format!("-timeout={TIMEOUT_S}"))
            .arg(format!("-max_len={MAX_LEN}"))
            .arg(format!("-artifact_prefix={}/", artifacts.display()))
            .output()
            .map_err(|e| format!("could not start {target}: {e}"))?;
        let elapsed = started.elapsed().as_secs_f64();
        let log = String::from_utf8_lossy(&output.stderr);
        let runs = executions(&log);
        let rss = peak_rss_mb(&log);
        let corpus_files = std::fs::read_dir(&corpus).map_or(0, |d| d.count());
        let verdict = if output.status.success() {
            "no finding".to_string()
        } else {
            let lines: Vec<&str> = log.lines().collect();
            eprintln!("{}", lines[lines.len().saturating_sub(30)..].join("\n"));
            format!("FINDING (see {})", artifacts.display())
        };
        rows.push(Row {
            target,
            runs,
            elapsed,
            rss,
            corpus_files,
            verdict,
        });
    }
    println!("| target | executions | seconds | exec/s | peak rss MB | corpus files | result |");
    println!("|---|---:|---:|---:|---:|---:|---|");
    let mut failed = false;
    for r in &rows {
        failed |= r.verdict.starts_with("FINDING");
        let runs = r.runs.map_or("?".to_string(), |n| n.to_string());
        let rate = r
            .runs
            .map_or("?".to_string(), |n| format!("{:.0}", n as f64 / r.elapsed));
        let rss = r.rss.map_or("?".to_string(), |m| m.to_string());
        println!(
            "| {} | {runs} | {:.0} | {rate} | {rss} | {} | {} |",
            r.target, r.elapsed, r.corpus_files, r.verdict
        );
    }
    if failed {
        Err("fuzzing found inputs that crash, leak or hang".into())
    } else {
        Ok(())
    }
}

/// One target's run, as the summary table shows it.
struct Row {
    target: &'static str,
    runs: Option<u64>,
    elapsed: f64,
    rss: Option<u64>,
    corpus_files: usize,
    verdict: String,
}

/// The largest resident set size libFuzzer's status lines report ("rss: 57Mb").
fn peak_rss_mb(log: &str) -> Option<u64> {
    log.split("rss: ")
        .skip(1)
        .filter_map(|rest| rest.split("Mb").next()?.trim().parse().ok())
        .max()
}

/// The executions libFuzzer reports at the end ("Done N runs in S second(s)"), or the
/// last progress line's count ("#N ...").
fn executions(log: &str) -> Option<u64> {
    for line in log.lines().rev() {
        if let Some(rest) = line.strip_prefix("Done ") {
            return rest.split_whitespace().next()?.parse().ok();
        }
        if let Some(rest) = line.strip_prefix('#')
            && let Some(n) = rest.split_whitespace().next().and_then(|n| n.parse().ok())
        {
            return Some(n);
        }
    }
    None
}

/// Copies the files no longer than `MAX_LEN` whose names end in one of `suffixes` from
/// `from` (recursively, if it exists) into `corpus`, if not there yet.
fn seed_corpus(corpus: &Path, from: &Path, suffixes: &[&str]) -> std::io::Result<()> {
    std::fs::create_dir_all(corpus)?;
    if !from.is_dir() {
        return Ok(());
    }
    let mut stack: Vec<PathBuf> = vec![from.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir)? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let name = path.file_name().unwrap_or_default().to_string_lossy();
            // Inputs longer than libFuzzer's -max_len would only slow every mutation down.
            let small = std::fs::metadata(&path)?.len() <= u64::from(MAX_LEN);
            if !small || !suffixes.iter().any(|s| name.ends_with(s)) {
                continue;
            }
            let flat = path
                .strip_prefix(from)
                .unwrap_or(&path)
                .to_string_lossy()
                .replace('/', "__");
            let target = corpus.join(flat);
            if !target.exists() {
                std::fs::copy(&path, target)?;
            }
        }
    }
    Ok(())
}

/// Seeds the PDDL target, which reads a domain and a problem separated by a NUL byte,
/// with every fixture problem joined to the `domain.pddl` of its folder.
fn seed_pddl(corpus: &Path, from: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(corpus)?;
    let mut stack: Vec<PathBuf> = vec![from.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let domain = std::fs::read(dir.join("domain.pddl")).ok();
        for entry in std::fs::read_dir(&dir)? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let name = path.file_name().unwrap_or_default().to_string_lossy();
            let Some(domain) = &domain else { continue };
            let small = domain.len() as u64 + std::fs::metadata(&path)?.len() < u64::from(MAX_LEN);
            if !small || !name.ends_with(".pddl") || name == "domain.pddl" {
                continue;
            }
            let flat = path
                .strip_prefix(from)
                .unwrap_or(&path)
                .to_string_lossy()
                .replace('/', "__");
            let target = corpus.join(flat);
            if !target.exists() {
                let mut bytes = domain.clone();
                bytes.push(0);
                bytes.extend(std::fs::read(&path)?);
                std::fs::write(target, bytes)?;
            }
        }
    }
    Ok(())
}

/// Installs cargo-fuzz with the stable toolchain's cargo when `cargo fuzz` is missing.
fn ensure_cargo_fuzz() -> Result<(), String> {
    let present = Command::new("cargo")
        .args(["+nightly", "fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if present {
        return Ok(());
    }
    let mut install = cargo();
    install.args(["install", "cargo-fuzz", "--locked"]);
    crate::run(install, "cargo install cargo-fuzz (missing)")
}

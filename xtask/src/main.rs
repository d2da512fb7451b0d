//! `cargo xtask` — the project's tasks, run through the alias in `.cargo/config.toml`.
//!
//! ```text
//! cargo xtask test        the whole test suite (what the README and .ci/run run)
//! cargo xtask ci          tests, then `lint`
//! cargo xtask lint        fmt check, clippy -D warnings (also piano-kinodynamic without
//!                         its collision feature), docs, exercises, fixtures
//! cargo xtask exercises   every exercise: solution passes, unsolved fails, tests identical
//! cargo xtask fixtures    parse every fixture and check that start and goal are valid
//! cargo xtask bench ...   the benchmark runner (release build); see `cargo xtask bench --help`
//! cargo xtask fuzz ...    every cargo-fuzz target for a while (nightly); see `cargo xtask fuzz --help`
//! ```
//!
//! Each task is a module; they shell out to cargo and need no dependencies.

mod exercises;
mod fuzz;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(task) = args.first() else {
        eprintln!("{}", USAGE);
        return ExitCode::from(2);
    };
    let rest = &args[1..];
    let result = match task.as_str() {
        "test" => test(rest),
        "ci" => test(&[]).and_then(|()| lint()),
        "lint" => lint(),
        "exercises" => exercises::check(&root()),
        "fixtures" => fixtures(),
        "bench" => bench(rest),
        "fuzz" => fuzz::fuzz(rest),
        "-h" | "--help" | "help" => {
            println!("{}", USAGE);
            Ok(())
        }
        other => Err(format!("unknown task {other:?}\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

const USAGE: &str = "usage: cargo xtask <test|ci|lint|exercises|fixtures|bench|fuzz> [args]
  test       cargo test for the whole workspace (extra args go to cargo test)
  ci         tests, then everything `lint` does
  lint       fmt check, clippy with warnings denied, doc build, exercises, fixtures
  exercises  check every exercise the rustlings way
  fixtures   parse every fixture and check start and goal
  bench      build and run the benchmark runner in release mode (args go to piano-bench;
             `cargo xtask bench --help` lists the suites and flags)
  fuzz       run every fuzz target briefly (nightly, cargo-fuzz): --time SECONDS, --runs N, --target NAME";

/// The workspace root (the parent of this crate's folder).
pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

pub(crate) fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c
}

pub(crate) fn run(mut command: Command, what: &str) -> Result<(), String> {
    eprintln!("xtask: {what}");
    let status = command
        .status()
        .map_err(|e| format!("{what}: could not start: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

fn test(extra: &[String]) -> Result<(), String> {
    let mut c = cargo();
    c.arg("test").args(extra);
    run(c, "cargo test")
}

fn lint() -> Result<(), String> {
    let mut fmt = cargo();
    fmt.args(["fmt", "--all", "--", "--check"]);
    run(fmt, "cargo fmt --check")?;
    let mut clippy = cargo();
    clippy.args([
        "clippy",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ]);
    run(clippy, "cargo clippy -D warnings")?;
    // The kinodynamic planners build without parry (the `collision` feature is off):
    // nothing may creep back that needs the collision crate.
    let mut kino = cargo();
    kino.args([
        "clippy",
        "-p",
        "piano-kinodynamic",
        "--no-default-features",
        "--",
        "-D",
        "warnings",
    ]);
    run(
        kino,
        "cargo clippy -p piano-kinodynamic --no-default-features",
    )?;
    let mut doc = cargo();
    doc.args(["doc", "--workspace", "--no-deps"])
        .env("RUSTDOCFLAGS", "-D warnings");
    run(doc, "cargo doc")?;
    exercises::check(&root())?;
    fixtures()
}

fn fixtures() -> Result<(), String> {
    let mut c = cargo();
    c.args(["run", "--quiet", "--bin", "piano", "--", "check", "--all"])
        .arg(root().join("fixtures"));
    run(c, "piano check --all fixtures/")
}

fn bench(extra: &[String]) -> Result<(), String> {
    // The release build can take minutes: build first with cargo's own progress (its
    // bar on a terminal, `Compiling` lines elsewhere), then run without cargo's chatter.
    let target = ["-p", "piano-benches", "--bin", "piano-bench"];
    let mut build = cargo();
    build.args(["build", "--release"]).args(target);
    run(build, "cargo build --release piano-bench")?;
    let mut c = cargo();
    c.args(["run", "--release", "--quiet"])
        .args(target)
        .arg("--")
        .args(extra);
    run(c, "piano-bench (release)")
}

//! # piano-bench — the benchmark runner behind `cargo xtask bench`
//!
//! ```text
//! cargo xtask bench --suite SUITE [--data DIR] [--out DIR] [--runs N] [--time S]
//!                   [--planners a,b,c] [--jobs N] [--seed N] [--configs a,b] [--solvers a,b]
//! ```
//!
//! Each suite is a module of `suites/`; it reads its problems (from the project's
//! fixtures or from `--data`), runs every configuration, seeds each run reproducibly from
//! `--seed` and the run index, shows a progress bar on stderr, and writes its outputs
//! under `--out` (default `bench-results/<suite>/`). No file is read inside a timed region.

mod report;
mod suites;

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options shared by every suite; a suite ignores those it does not use.
#[derive(Parser, Debug, Clone)]
#[command(
    name = "piano-bench",
    about = "piano's benchmark runner",
    after_help = suites_help()
)]
pub struct BenchArgs {
    /// Which suite to run (listed below).
    #[arg(long)]
    pub suite: String,
    /// Folder of external problems (for example ../shared/benchmarks/omplapp).
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Output folder (default: `bench-results/<suite>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Runs per planner and problem.
    #[arg(long, default_value_t = 10)]
    pub runs: usize,
    /// Time limit per run, in seconds (`--time-limit` is an alias, as in `piano plan`).
    #[arg(
        long = "time",
        visible_alias = "time-limit",
        value_name = "S",
        default_value_t = 10.0
    )]
    pub time_limit: f64,
    /// Comma-separated planner names.
    #[arg(long, value_delimiter = ',')]
    pub planners: Vec<String>,
    /// Comma-separated configurations (task planning: e.g. gbfs-hff,astar-hmax,sat).
    #[arg(long, value_delimiter = ',')]
    pub configs: Vec<String>,
    /// Comma-separated solver names (planning under uncertainty).
    #[arg(long, value_delimiter = ',')]
    pub solvers: Vec<String>,
    /// Only problems whose name contains one of these (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub problems: Vec<String>,
    /// Parallel runs (default 0: the machine's cores; 1 = sequential). Each run has its
    /// own seed (seed + run index), so the runs' answers are the same at any job count.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Base seed; run i of a configuration uses seed + i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A peer to run side by side where the suite supports it (a binary or tool path).
    #[arg(long)]
    pub peer: Option<PathBuf>,
}

/// The text after `--help`: every suite of [`suites::SUITES`] with its description.
fn suites_help() -> String {
    let width = suites::SUITES.iter().map(|s| s.0.len()).max().unwrap_or(0);
    let mut text = String::from("Suites (--suite):\n");
    for (name, doc) in suites::SUITES {
        text.push_str(&format!("  {name:<width$}  {doc}\n"));
    }
    text.trim_end().to_string()
}

impl BenchArgs {
    /// The parallel runs: `--jobs`, or the machine's cores when it is 0.
    pub fn jobs(&self) -> usize {
        if self.jobs == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            self.jobs
        }
    }

    /// The output folder for this suite.
    pub fn out_dir(&self) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from("bench-results").join(&self.suite))
    }
}

fn main() -> ExitCode {
    let args = BenchArgs::parse();
    match suites::run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("piano-bench: {message}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn time_is_the_flag_and_time_limit_its_alias() {
        let parse = |flag: &str| {
            BenchArgs::try_parse_from(["piano-bench", "--suite", "pddl", flag, "2.5"])
                .unwrap()
                .time_limit
        };
        assert_eq!(parse("--time"), 2.5);
        assert_eq!(parse("--time-limit"), 2.5);
        let help = BenchArgs::command().render_long_help().to_string();
        assert!(
            help.contains("--time <S>") && help.contains("time-limit"),
            "{help}"
        );
    }

    #[test]
    fn help_lists_every_suite_the_runner_knows() {
        let help = BenchArgs::command().render_help().to_string();
        for (name, _) in suites::SUITES {
            assert!(help.contains(&format!("  {name} ")), "{name}: {help}");
        }
    }
}

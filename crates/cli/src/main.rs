//! # piano — the command-line front end
//!
//! One subcommand per job; each lives in its own module under `cmd/`. Exit status: 0 when
//! the job succeeded (a path or plan was found), 1 when it ran but found nothing, 2 for
//! bad input (the message on stderr names the file and what is wrong).
//!
//! ```text
//! piano demo                          solve the bundled default problem, write piano-demo.svg
//! piano plan SCENE [--planner NAME] [--time S] [--iterations N] [--seed N] [--json] [--svg FILE]
//! piano plan SET.json --problem N [--planner NAME|arm-rrt-connect] [--robot-urdf F --robot-srdf F]   arm (MBM) problems, docs/arm-format.md
//! piano cspace SCENE [--svg FILE]      draw the configuration space next to the workspace
//! piano check FILE... | --all DIR     parse files and check their start and goal
//! piano grid MAP [--scen FILE | --start X,Y --goal X,Y] [--algo astar|dijkstra|bfs|jps|wastar|dstar-lite] [--svg FILE] [--json]
//! piano visgraph SCENE [--method auto|sweep|naive] [--json] [--svg FILE]
//! piano bug SCENE --algo bug0|bug1|bug2|tangent [--svg FILE] [--json]
//! piano pddl DOMAIN PROBLEM [--search astar|gbfs|bfs|wastar|sat] [--heuristic hff|hadd|hmax|lmcut|blind] [--json]
//! piano tamp DOMAIN PROBLEM SCENE [--planner sat|search] [--constraint state|plan|objects] [--json] [--verbose] [--svg FILE]
//! piano pomdp MODEL [--solver qmdp|fib|blind|pbvi|perseus|sarsop|pomcp] [--time S] [--simulate RUNS] [--json]
//! piano mdp MODEL [--solver vi|pi|mpi|lrtdp] [--json] [--svg FILE]
//! piano serve [--port N] [--bind ADDR]   the browser playground (http://127.0.0.1:8080/)
//! piano learn collect SET.json --out DB.json [--problems 1-80] | eval SET.json --db DB.json [--problems 81-100]   learned sampling, docs/learn-format.md
//! ```

mod cmd;
mod error;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub use error::CliError;

/// piano: motion planning from bug algorithms to POMDPs.
#[derive(Parser)]
#[command(name = "piano", version, about, long_about = None, propagate_version = true)]
struct Cli {
    /// Worker threads for the parallel parts of planners and solvers (1..=1024; default:
    /// the machine's cores). Results are the same on any number of threads.
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

/// The most threads `--threads` accepts.
const MAX_THREADS: usize = 1024;

#[derive(Subcommand)]
enum Command {
    /// Solve the bundled default problem (the Piano Mover's Problem) and write a picture.
    Demo(cmd::demo::Args),
    /// Plan a path for the robot of a scene file.
    Plan(cmd::plan::Args),
    /// Draw a scene's configuration space next to its workspace.
    Cspace(cmd::cspace::Args),
    /// Parse input files and check that their start and goal are valid.
    Check(cmd::check::Args),
    /// Grid search on a Moving AI map: A*, Dijkstra, BFS, JPS, weighted A*, D* Lite.
    Grid(cmd::grid::Args),
    /// The visibility graph of a planar scene and its shortest path.
    Visgraph(cmd::visgraph::Args),
    /// Simulate a bug algorithm (Bug0, Bug1, Bug2, TangentBug) on a planar scene.
    Bug(cmd::bug::Args),
    /// Classical planning on a PDDL domain and problem (search or SATPlan).
    Pddl(cmd::pddl::Args),
    /// Task and motion planning: task plans refined by the motion planner, failures fed back.
    Tamp(cmd::tamp::Args),
    /// Solve a POMDP (.pomdp file) and simulate its policy.
    Pomdp(cmd::pomdp::Args),
    /// Solve an MDP (JSON or Cassandra format): values and policy.
    Mdp(cmd::mdp::Args),
    /// Learning to plan: collect experience, evaluate learned sampling (piano-learn).
    Learn(cmd::learn::Args),
    /// The browser playground: a local web server with the course's algorithms.
    Serve(cmd::serve::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                e.exit();
            }
            // clap echoes a rejected value whole: cap it as every other message is.
            eprint!(
                "{}",
                piano_cspace::text::cap_tokens(&e.render().to_string())
            );
            return ExitCode::from(2);
        }
    };
    if let Some(n) = cli.threads {
        if !(1..=MAX_THREADS).contains(&n) {
            eprintln!("piano: --threads must be between 1 and {MAX_THREADS}, got {n}");
            return ExitCode::from(2);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("piano: --threads: {e}");
            return ExitCode::from(2);
        }
    }
    let result = match cli.command {
        Command::Demo(args) => cmd::demo::run(args),
        Command::Plan(args) => cmd::plan::run(args),
        Command::Cspace(args) => cmd::cspace::run(args),
        Command::Check(args) => cmd::check::run(args),
        Command::Grid(args) => cmd::grid::run(args),
        Command::Visgraph(args) => cmd::visgraph::run(args),
        Command::Bug(args) => cmd::bug::run(args),
        Command::Pddl(args) => cmd::pddl::run(args),
        Command::Tamp(args) => cmd::tamp::run(args),
        Command::Pomdp(args) => cmd::pomdp::run(args),
        Command::Mdp(args) => cmd::mdp::run(args),
        Command::Learn(args) => cmd::learn::run(args),
        Command::Serve(args) => cmd::serve::run(args),
    };
    match result {
        Ok(outcome) => outcome.exit_code(),
        Err(error) => {
            // One `piano:` prefix even where a message already starts with `piano …:`,
            // and no runaway token echoed from the input.
            let message = piano_cspace::text::cap_tokens(&error.to_string());
            let message = message.strip_prefix("piano: ").unwrap_or(&message);
            match message.strip_prefix("piano ") {
                Some(rest) => eprintln!("piano: {rest}"),
                None => eprintln!("piano: {message}"),
            }
            ExitCode::from(2)
        }
    }
}

/// What a subcommand achieved, mapped to the exit status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The job succeeded: exit 0.
    Success,
    /// The job ran but found no solution: exit 1.
    NotFound,
}

impl Outcome {
    fn exit_code(self) -> ExitCode {
        match self {
            Outcome::Success => ExitCode::SUCCESS,
            Outcome::NotFound => ExitCode::from(1),
        }
    }

    /// `Success` when `found`, else `NotFound`.
    pub fn from_found(found: bool) -> Self {
        if found {
            Outcome::Success
        } else {
            Outcome::NotFound
        }
    }
}

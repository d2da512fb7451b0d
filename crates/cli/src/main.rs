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
//! piano completions bash|zsh|fish|elvish|powershell   a shell completion script, on stdout
//! piano man [SUBCOMMAND]              the man page (roff), on stdout
//! ```
//!
//! One vocabulary across the subcommands: `--time S` (alias `--time-limit`) is the time
//! limit in seconds, `--iterations N` the iteration cap, `--seed N` the seed, `--json` one
//! JSON object on stdout with `time_s`, `seed` and `status` where they apply, `--svg FILE`
//! a picture (the command says where it wrote it). Negative numbers parse as values
//! (`--time -1`) and are refused with the flag's range.

mod cmd;
mod error;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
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
    /// Print a shell completion script on stdout (see README: Installing).
    Completions(CompletionsArgs),
    /// Print the man page (roff) of piano or of one subcommand on stdout.
    Man(ManArgs),
    /// The browser playground: a local web server with the course's algorithms.
    Serve(cmd::serve::Args),
}

/// Arguments of `piano completions`.
#[derive(clap::Args)]
struct CompletionsArgs {
    /// The shell.
    shell: clap_complete::Shell,
}

/// Arguments of `piano man`.
#[derive(clap::Args)]
struct ManArgs {
    /// A subcommand (default: the page of `piano` itself).
    subcommand: Option<String>,
}

/// The command line's definition: the derived one, with negative numbers accepted as
/// values everywhere (so `--time -1` reaches the flag's own range check). Parsing, the
/// completions and the man page all come from it.
fn command() -> clap::Command {
    fn negatives(cmd: clap::Command) -> clap::Command {
        cmd.allow_negative_numbers(true).mut_subcommands(negatives)
    }
    negatives(Cli::command())
}

/// Prints the completion script or the man page.
fn generate(what: &Command) -> Result<Outcome, CliError> {
    let mut out = std::io::stdout().lock();
    let io = |e| CliError::io("<stdout>", e);
    match what {
        Command::Completions(a) => {
            clap_complete::generate(a.shell, &mut command(), "piano", &mut out);
        }
        Command::Man(a) => {
            let page = match &a.subcommand {
                None => command(),
                Some(name) => {
                    let cmd = command();
                    let sub = cmd.find_subcommand(name).cloned().ok_or_else(|| {
                        CliError::Input(format!(
                            "piano man: no subcommand {name:?}; `piano --help` lists them"
                        ))
                    })?;
                    // Printed once before exit: leaking the page's name is harmless.
                    let sub_name: &'static str =
                        Box::leak(format!("piano-{}", sub.get_name()).into_boxed_str());
                    sub.name(sub_name)
                }
            };
            clap_mangen::Man::new(page).render(&mut out).map_err(io)?;
        }
        _ => unreachable!("generate is called for completions and man only"),
    }
    Ok(Outcome::Success)
}

fn main() -> ExitCode {
    let parsed = command()
        .try_get_matches()
        .and_then(|mut m| Cli::from_arg_matches_mut(&mut m));
    let cli = match parsed {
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
        c @ (Command::Completions(_) | Command::Man(_)) => generate(&c),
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

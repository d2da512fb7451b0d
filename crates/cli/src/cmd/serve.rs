//! `piano serve`: the browser playground (piano_cli::serve) on a local port.
//!
//! ```text
//! piano serve [--port N] [--bind ADDR] [--max-jobs N] [--max-time S]
//! ```
//!
//! Binds 127.0.0.1 unless `--bind` names another address; `--port 0` takes a free port.
//! The first line printed is `piano serve: listening on http://ADDR:PORT/` (tests read it
//! to find an ephemeral port).

use crate::{CliError, Outcome};
use piano_cli::serve::{Limits, serve};
use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};

/// The longest `--max-time` accepted, in seconds.
const MAX_TIME_S: f64 = 3600.0;

/// Arguments of `piano serve`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The TCP port (0: any free port).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// The address to listen on (default: loopback only).
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    pub bind: IpAddr,
    /// Planning jobs the server holds at once, running or waiting (1 to 10 000); more
    /// requests are answered 503.
    #[arg(long = "max-jobs", default_value_t = 64)]
    pub max_jobs: usize,
    /// The longest planner time budget a request may ask for, in seconds (up to 3600).
    #[arg(long = "max-time", default_value_t = 10.0)]
    pub max_time: f64,
}

/// Runs `piano serve` until the process is stopped.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    if !(1..=10_000).contains(&args.max_jobs) {
        return Err(CliError::Input(format!(
            "--max-jobs must be between 1 and 10000, got {}",
            args.max_jobs
        )));
    }
    if !(args.max_time > 0.0 && args.max_time <= MAX_TIME_S) {
        return Err(CliError::Input(format!(
            "--max-time must be a number of seconds > 0 and <= {MAX_TIME_S}, got {}",
            args.max_time
        )));
    }
    let limits = Limits {
        held: args.max_jobs,
        time_s: args.max_time,
        ..Limits::default()
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| CliError::Input(format!("piano serve: cannot start the runtime: {e}")))?;
    let addr = SocketAddr::new(args.bind, args.port);
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr)
            .await
            .map_err(|e| CliError::Input(format!("piano serve: cannot listen on {addr}: {e}")))?;
        let local = listener
            .local_addr()
            .map_err(|e| CliError::Input(format!("piano serve: {e}")))?;
        println!("piano serve: listening on http://{local}/");
        let _ = std::io::stdout().flush();
        serve(listener, limits)
            .await
            .map_err(|e| CliError::Input(format!("piano serve: {e}")))
    })?;
    Ok(Outcome::Success)
}

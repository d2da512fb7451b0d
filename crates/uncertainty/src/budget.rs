//! When an anytime solver must stop, and the only clock the solvers read: the wall clock
//! through piano-termination's [`Stopwatch`], or the caller's own clock function.

use piano_termination::Stopwatch;

/// A solver's budget: a wall-clock limit, an iteration cap, or both (whichever comes
/// first). Tests use iteration caps only, so that their results do not depend on the
/// machine; benchmarks and the CLI use time limits.
#[derive(Clone, Copy, Debug, Default)]
pub struct Budget {
    /// Seconds of wall-clock time.
    pub time_limit_s: Option<f64>,
    /// Iterations, in the solver's own unit (sweeps, backups, trials, expansions).
    pub max_iterations: Option<usize>,
    /// A clock (seconds, from any origin) to measure time with instead of the wall
    /// clock; the benchmark passes the thread's CPU time, so that limits and traces mean
    /// CPU seconds as SARSOP's do.
    pub clock: Option<fn() -> f64>,
}

impl Budget {
    /// A time limit only.
    pub fn seconds(s: f64) -> Self {
        Budget {
            time_limit_s: Some(s),
            ..Budget::default()
        }
    }
    /// An iteration cap only.
    pub fn iterations(n: usize) -> Self {
        Budget {
            max_iterations: Some(n),
            ..Budget::default()
        }
    }
}

/// CPU seconds of the calling thread, read through piano-termination's clock: pass it as
/// [`Budget::clock`] to measure a limit as SARSOP's `--timeout` does (the solvers poll
/// their clock from the thread that calls them).
pub fn thread_cpu_s() -> f64 {
    piano_termination::Clock::ThreadCpu.now().as_secs_f64()
}

/// Measures a solver's elapsed time against its [`Budget`].
#[derive(Clone, Debug)]
pub struct Clock {
    watch: Stopwatch,
    origin: f64,
    budget: Budget,
}

impl Clock {
    /// Starts the clock.
    pub fn start(budget: Budget) -> Self {
        Clock {
            watch: Stopwatch::start(),
            origin: budget.clock.map_or(0.0, |c| c()),
            budget,
        }
    }
    /// Seconds since the start.
    pub fn elapsed_s(&self) -> f64 {
        match self.budget.clock {
            Some(c) => c() - self.origin,
            None => self.watch.elapsed_s(),
        }
    }
    /// Whether the time limit (if any) has passed; solvers also ask this inside an
    /// iteration, so that one long iteration cannot overrun the limit.
    pub fn time_up(&self) -> bool {
        self.budget
            .time_limit_s
            .is_some_and(|t| self.elapsed_s() >= t)
    }
    /// Whether the budget is used up after `iterations` iterations.
    pub fn expired(&self, iterations: usize) -> bool {
        self.budget.max_iterations.is_some_and(|m| iterations >= m)
            || self
                .budget
                .time_limit_s
                .is_some_and(|t| self.elapsed_s() >= t)
    }
}

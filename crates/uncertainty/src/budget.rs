//! When an anytime solver must stop: a [`Budget`] as plain data in the solvers' parameter
//! structs, tracked during a run on piano's one termination condition
//! ([`piano_termination::Termination`]), which holds the time limit and the clock, so this
//! crate never reads a clock itself.

use piano_termination::Termination;
use std::time::Duration;

/// A solver's budget: a time limit, an iteration cap, or both (whichever comes first).
/// Tests use iteration caps only, so that their results do not depend on the machine;
/// benchmarks and the CLI use time limits.
#[derive(Clone, Copy, Debug, Default)]
pub struct Budget {
    /// Seconds of time, on `clock` (the wall clock unless one is given). A limit that is
    /// not a number or infinite never runs out; one of 0 or less runs out at once.
    pub time_limit_s: Option<f64>,
    /// Iterations, in the solver's own unit (sweeps, backups, trials, expansions).
    pub max_iterations: Option<usize>,
    /// A clock (time since any fixed origin) to measure the limit with instead of the wall
    /// clock: [`thread_cpu_time`] makes limits and traces mean CPU seconds, as SARSOP's
    /// `--timeout` does. The same kind of clock as piano-task's `Limits::clock`.
    pub clock: Option<fn() -> Duration>,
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
    /// The termination condition of this budget's time limit, started now on its clock
    /// (the iteration cap stays with the solver, which counts in its own unit).
    pub fn termination(&self) -> Termination {
        let clock = self.clock.map_or(
            piano_termination::Clock::Wall,
            piano_termination::Clock::Custom,
        );
        let term = Termination::unlimited().with_clock(clock);
        match self.time_limit_s {
            Some(t) if t < f64::INFINITY => term.with_time(t),
            _ => term,
        }
    }
}

/// CPU time of the calling thread, read through piano-termination's clock: pass it as
/// [`Budget::clock`] to measure a limit as SARSOP's `--timeout` does (the solvers poll
/// their clock from the thread that calls them).
pub fn thread_cpu_time() -> Duration {
    piano_termination::Clock::ThreadCpu.now()
}

/// Measures a solver's run against its [`Budget`]: the time on the budget's termination
/// condition, the iterations against its cap.
#[derive(Clone, Debug)]
pub struct Clock {
    term: Termination,
    max_iterations: Option<usize>,
}

impl Clock {
    /// Starts the clock.
    pub fn start(budget: Budget) -> Self {
        Clock {
            term: budget.termination(),
            max_iterations: budget.max_iterations,
        }
    }
    /// Seconds since the start.
    pub fn elapsed_s(&self) -> f64 {
        self.term.elapsed()
    }
    /// Whether the time limit (if any) has passed; solvers also ask this inside an
    /// iteration, so that one long iteration cannot overrun the limit.
    pub fn time_up(&self) -> bool {
        self.term.is_exhausted()
    }
    /// Whether the budget is used up after `iterations` iterations.
    pub fn expired(&self, iterations: usize) -> bool {
        self.max_iterations.is_some_and(|m| iterations >= m) || self.time_up()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    static NANOS: AtomicU64 = AtomicU64::new(0);
    fn manual() -> Duration {
        Duration::from_nanos(NANOS.load(Ordering::Relaxed))
    }

    #[test]
    fn the_budget_runs_out_on_its_clock_or_at_its_cap() {
        let budget = Budget {
            time_limit_s: Some(2.0),
            max_iterations: Some(5),
            clock: Some(manual),
        };
        let clock = Clock::start(budget);
        assert!(!clock.expired(4) && !clock.time_up());
        assert!(clock.expired(5));
        NANOS.fetch_add(1_500_000_000, Ordering::Relaxed);
        assert_eq!(clock.elapsed_s(), 1.5);
        assert!(!clock.time_up());
        NANOS.fetch_add(500_000_000, Ordering::Relaxed);
        assert!(clock.time_up() && clock.expired(0));
        // Limits that cannot run out, and one that has run out already.
        for t in [f64::NAN, f64::INFINITY] {
            assert!(!Clock::start(Budget::seconds(t)).time_up(), "{t}");
        }
        assert!(Clock::start(Budget::seconds(0.0)).time_up());
    }
}

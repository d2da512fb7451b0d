//! When a planner or solver must stop: one termination condition for every piano crate.
//!
//! A motion planner, a task search, a POMDP solver and a value iteration all run until some
//! budget is spent: time, iterations, memory, a good-enough cost, or a user pressing
//! cancel. piano gives them one type for that, [`Termination`], in the manner of OMPL's
//! `PlannerTerminationCondition`: every limit that is set can stop the run (they combine
//! by "any of"), the condition is polled once per iteration, and it remembers which limit
//! stopped the run ([`StopReason`]) so that reports can say so.
//!
//! Time is read from a pluggable [`Clock`] — the wall clock, the thread's or the process's
//! CPU time, a [`ManualClock`] for tests, or any function — and this crate is the only
//! place in piano's libraries that reads a clock. That is what makes "the same seed and
//! iteration budget give the same result" checkable, and what lets a benchmark limit piano
//! by CPU seconds as its peers are limited.
//!
//! # Example
//! ```
//! use piano_termination::{StopReason, Termination};
//! use std::sync::Arc;
//! use std::sync::atomic::{AtomicBool, Ordering};
//!
//! // A planner's loop: stop after 1 000 iterations, 5 s, a cost of 10 or a cancel.
//! let cancel = Arc::new(AtomicBool::new(false));
//! let mut t = Termination::iterations(1_000)
//!     .with_time(5.0)
//!     .with_cost_threshold(10.0)
//!     .with_cancel(cancel.clone());
//! let mut cost = 100.0;
//! while !t.should_stop() {
//!     cost *= 0.9; // one iteration of work improves the best cost
//!     t.report_cost(cost);
//! }
//! assert_eq!(t.stop_reason(), Some(StopReason::CostThreshold));
//! assert!(cost <= 10.0);
//! assert_eq!(t.iterations_done(), 22);
//! ```

pub mod clock;

pub use clock::{Clock, ManualClock, Stopwatch};

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The longest time limit accepted, in seconds (about 31.7 years): longer limits are
/// almost certainly a unit mistake, and the bound keeps every deadline representable.
pub const MAX_TIME_LIMIT_S: f64 = 1e9;

/// Which limit stopped a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StopReason {
    /// The time limit ran out.
    TimeLimit,
    /// The iteration budget was spent.
    IterationLimit,
    /// A cost at least as good as the threshold was reported.
    CostThreshold,
    /// The memory reported reached the limit.
    MemoryLimit,
    /// The cancel flag was raised (for example by another thread).
    Cancelled,
}

impl StopReason {
    /// The name used in JSON reports: `time_limit`, `iteration_limit`, `cost_threshold`,
    /// `memory_limit`, `cancelled`.
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::TimeLimit => "time_limit",
            StopReason::IterationLimit => "iteration_limit",
            StopReason::CostThreshold => "cost_threshold",
            StopReason::MemoryLimit => "memory_limit",
            StopReason::Cancelled => "cancelled",
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StopReason::TimeLimit => "time limit",
            StopReason::IterationLimit => "iteration limit",
            StopReason::CostThreshold => "cost threshold",
            StopReason::MemoryLimit => "memory limit",
            StopReason::Cancelled => "cancelled",
        })
    }
}

/// A limit given with a value outside its range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{what} must be {range}, got {value}")]
pub struct LimitError {
    /// The limit (or the flag that sets it), e.g. `--time`.
    pub what: String,
    /// The allowed range, in words.
    pub range: &'static str,
    /// The value given, printed readably.
    pub value: String,
}

/// Checks a time limit in seconds: finite, greater than 0 and at most
/// [`MAX_TIME_LIMIT_S`]. `what` names the limit in the error (a flag such as `--time`).
///
/// # Errors
/// [`LimitError`] for NaN, infinite, zero, negative or larger values.
///
/// # Example
/// ```
/// use piano_termination::seconds;
/// assert_eq!(seconds("--time", 1.5).unwrap().as_millis(), 1500);
/// assert!(seconds("--time", -1.0).unwrap_err().to_string().contains("--time"));
/// ```
pub fn seconds(what: &str, value: f64) -> Result<Duration, LimitError> {
    if value.is_finite() && value > 0.0 && value <= MAX_TIME_LIMIT_S {
        Ok(Duration::from_secs_f64(value))
    } else {
        Err(LimitError {
            what: what.to_string(),
            range: "a number of seconds > 0 and <= 1e9",
            value: readable(value),
        })
    }
}

/// A number as a person reads it: plain between 1e-4 and 1e9, in scientific notation with
/// six significant digits elsewhere (never 300 digits of 1e300).
pub fn readable(value: f64) -> String {
    if value.is_nan() {
        "NaN".into()
    } else if value.is_infinite() {
        if value > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else if value == 0.0 || (1e-4..1e9).contains(&value.abs()) {
        let s = format!("{value:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.into() }
    } else {
        format!("{value:.5e}")
    }
}

/// A termination condition: any limit that is set can stop the run.
///
/// Planners call [`should_stop`](Self::should_stop) once at the top of every iteration
/// (it counts the iteration), report their best cost with
/// [`report_cost`](Self::report_cost) and their memory with
/// [`report_memory`](Self::report_memory) where those limits matter, and read time only
/// through [`elapsed`](Self::elapsed).
///
/// Cloning gives an independent condition with the same limits, start time and cancel
/// flag (the flag is shared: cancelling one cancels all its clones).
#[derive(Clone, Debug)]
pub struct Termination {
    clock: Clock,
    started: Duration,
    time_limit: Option<Duration>,
    max_iterations: Option<u64>,
    iterations: u64,
    cost_threshold: Option<f64>,
    best_cost: Option<f64>,
    memory_limit: Option<usize>,
    memory: usize,
    cancel: Vec<Arc<AtomicBool>>,
    stopped: Option<StopReason>,
}

impl Default for Termination {
    fn default() -> Self {
        Self::unlimited()
    }
}

impl Termination {
    /// No limit at all: the run stops only when cancelled or when it finishes on its own.
    /// The wall clock starts now.
    pub fn unlimited() -> Self {
        Termination {
            clock: Clock::Wall,
            started: Clock::Wall.now(),
            time_limit: None,
            max_iterations: None,
            iterations: 0,
            cost_threshold: None,
            best_cost: None,
            memory_limit: None,
            memory: 0,
            cancel: Vec::new(),
            stopped: None,
        }
    }

    /// Stop after `seconds` of time from now (see [`with_time`](Self::with_time)).
    pub fn time(seconds: f64) -> Self {
        Self::unlimited().with_time(seconds)
    }

    /// Stop after `n` iterations.
    pub fn iterations(n: u64) -> Self {
        Self::unlimited().with_iterations(n)
    }

    /// Also stop after `seconds` from the start. A value that is not a number, or not
    /// positive, means "no time at all" (the run stops at its first poll); values above
    /// [`MAX_TIME_LIMIT_S`] are capped there. Use [`seconds`] first to reject such values
    /// with an error instead.
    pub fn with_time(self, seconds: f64) -> Self {
        let limit = if seconds.is_finite() && seconds > 0.0 {
            Duration::from_secs_f64(seconds.min(MAX_TIME_LIMIT_S))
        } else {
            Duration::ZERO
        };
        self.with_time_limit(limit)
    }

    /// Also stop after `limit` from the start.
    pub fn with_time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// Also stop after `n` iterations.
    pub fn with_iterations(mut self, n: u64) -> Self {
        self.max_iterations = Some(n);
        self
    }

    /// Also stop once a cost `<= threshold` is reported (costs are minimised; a planner
    /// with an objective to maximise reports the negated value).
    pub fn with_cost_threshold(mut self, threshold: f64) -> Self {
        self.cost_threshold = Some(threshold);
        self
    }

    /// Also stop once the memory reported reaches `bytes`.
    pub fn with_memory_limit(mut self, bytes: usize) -> Self {
        self.memory_limit = Some(bytes);
        self
    }

    /// Also stop when `flag` becomes true (set by another thread, a signal handler, a
    /// server's cancel request). Each call adds a flag: any one of them stops the run (a
    /// portfolio gives each member its own flag on top of the caller's).
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel.push(flag);
        self
    }

    /// Measures time on `clock` instead of the wall clock; the start is now, on that clock.
    pub fn with_clock(mut self, clock: Clock) -> Self {
        self.started = clock.now();
        self.clock = clock;
        self
    }

    /// Counts one iteration and tells whether the run must stop now (before doing the
    /// iteration). Call it once at the top of every iteration.
    #[inline]
    pub fn should_stop(&mut self) -> bool {
        if self.check().is_some() {
            return true;
        }
        self.iterations += 1;
        false
    }

    /// The limit that stops the run now, if any, without counting an iteration. Once a
    /// limit has stopped the run, it keeps answering with that limit.
    pub fn check(&mut self) -> Option<StopReason> {
        if self.stopped.is_none() {
            self.stopped = self.reached();
        }
        self.stopped
    }

    /// Whether some limit is reached, without counting an iteration or remembering it.
    #[inline]
    pub fn is_exhausted(&self) -> bool {
        self.stopped.is_some() || self.reached().is_some()
    }

    /// The first limit reached, in a fixed order: cancel, iterations, cost, memory, time.
    fn reached(&self) -> Option<StopReason> {
        if self.cancel.iter().any(|c| c.load(Ordering::Relaxed)) {
            Some(StopReason::Cancelled)
        } else if self.max_iterations.is_some_and(|m| self.iterations >= m) {
            Some(StopReason::IterationLimit)
        } else if let (Some(threshold), Some(best)) = (self.cost_threshold, self.best_cost)
            && best <= threshold
        {
            Some(StopReason::CostThreshold)
        } else if self.memory_limit.is_some_and(|m| self.memory >= m) {
            Some(StopReason::MemoryLimit)
        } else if self
            .time_limit
            .is_some_and(|t| self.elapsed_duration() >= t)
        {
            Some(StopReason::TimeLimit)
        } else {
            None
        }
    }

    /// The limit that stopped the run, once [`should_stop`](Self::should_stop) or
    /// [`check`](Self::check) has seen one; `None` while the run may go on (or when it
    /// finished on its own).
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stopped
    }

    /// Reports the best cost so far (for the cost threshold).
    pub fn report_cost(&mut self, cost: f64) {
        if !cost.is_nan() && self.best_cost.is_none_or(|b| cost < b) {
            self.best_cost = Some(cost);
        }
    }

    /// Reports the memory in use, in bytes (for the memory limit).
    pub fn report_memory(&mut self, bytes: usize) {
        self.memory = bytes;
    }

    /// Iterations counted so far.
    pub fn iterations_done(&self) -> u64 {
        self.iterations
    }

    /// The iteration budget, if one is set.
    pub fn iteration_limit(&self) -> Option<u64> {
        self.max_iterations
    }

    /// The time limit, if one is set.
    pub fn time_limit(&self) -> Option<Duration> {
        self.time_limit
    }

    /// The memory limit in bytes, if one is set.
    pub fn memory_limit(&self) -> Option<usize> {
        self.memory_limit
    }

    /// Time since the start, on this condition's clock.
    pub fn elapsed_duration(&self) -> Duration {
        self.clock.now().saturating_sub(self.started)
    }

    /// Seconds since the start, on this condition's clock.
    pub fn elapsed(&self) -> f64 {
        self.elapsed_duration().as_secs_f64()
    }

    /// Time left before the time limit (`None` when there is none).
    pub fn remaining(&self) -> Option<Duration> {
        self.time_limit
            .map(|t| t.saturating_sub(self.elapsed_duration()))
    }

    /// The clock this condition reads.
    pub fn clock(&self) -> &Clock {
        &self.clock
    }

    /// Restarts the clock, the iteration count, the reported cost and memory and the stop
    /// reason; the limits and the cancel flag stay.
    pub fn restart(&mut self) {
        self.started = self.clock.now();
        self.iterations = 0;
        self.best_cost = None;
        self.memory = 0;
        self.stopped = None;
    }
}

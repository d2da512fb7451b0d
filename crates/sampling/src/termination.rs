//! When a planner must stop: a wall-clock limit, an iteration budget, an external
//! signal, or any combination.
//!
//! Planners read the clock only through this type (an architecture invariant), so the
//! same iteration budget gives the same result on any machine, and a time limit stops a
//! planner promptly: the condition is polled once per planner iteration.

use piano_geom::Real;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A termination condition. Any limit that is set can stop the planner.
///
/// # Example
/// ```
/// use piano_sampling::Termination;
/// let mut t = Termination::iterations(3);
/// assert!(!t.should_stop());
/// assert!(!t.should_stop());
/// assert!(!t.should_stop());
/// assert!(t.should_stop());
/// assert_eq!(t.iterations_done(), 3);
/// ```
#[derive(Clone, Debug)]
pub struct Termination {
    started: Instant,
    deadline: Option<Instant>,
    max_iterations: Option<u64>,
    iterations: u64,
    signal: Option<Arc<AtomicBool>>,
}

impl Termination {
    /// No limit at all (stop only on a signal, or when the planner finishes on its own).
    pub fn unlimited() -> Self {
        Self {
            started: Instant::now(),
            deadline: None,
            max_iterations: None,
            iterations: 0,
            signal: None,
        }
    }

    /// Stop after `seconds` of wall time from now.
    pub fn time(seconds: Real) -> Self {
        Self::unlimited().with_time(seconds)
    }

    /// Stop after `n` planner iterations.
    pub fn iterations(n: u64) -> Self {
        Self::unlimited().with_iterations(n)
    }

    /// Also stop after `seconds` of wall time from the creation of this condition.
    pub fn with_time(mut self, seconds: Real) -> Self {
        let secs = if seconds.is_finite() && seconds > 0.0 {
            seconds
        } else {
            0.0
        };
        self.deadline = Some(self.started + Duration::from_secs_f64(secs.min(1e9)));
        self
    }

    /// Also stop after `n` planner iterations.
    pub fn with_iterations(mut self, n: u64) -> Self {
        self.max_iterations = Some(n);
        self
    }

    /// Also stop when `signal` becomes true (for example set by another thread).
    pub fn with_signal(mut self, signal: Arc<AtomicBool>) -> Self {
        self.signal = Some(signal);
        self
    }

    /// Counts one iteration and tells whether the planner must stop now (before doing
    /// the iteration). Call it once at the top of every planner iteration.
    #[inline]
    pub fn should_stop(&mut self) -> bool {
        if self.is_exhausted() {
            return true;
        }
        self.iterations += 1;
        false
    }

    /// Whether a limit is reached, without counting an iteration.
    #[inline]
    pub fn is_exhausted(&self) -> bool {
        self.max_iterations
            .is_some_and(|max| self.iterations >= max)
            || self
                .signal
                .as_ref()
                .is_some_and(|s| s.load(Ordering::Relaxed))
            || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Iterations counted so far.
    pub fn iterations_done(&self) -> u64 {
        self.iterations
    }

    /// Seconds since the condition was created.
    pub fn elapsed(&self) -> Real {
        self.started.elapsed().as_secs_f64()
    }

    /// Restarts the clock and the iteration count (the limits stay).
    pub fn restart(&mut self) {
        let now = Instant::now();
        if let Some(d) = self.deadline {
            self.deadline = Some(now + (d - self.started));
        }
        self.started = now;
        self.iterations = 0;
    }
}

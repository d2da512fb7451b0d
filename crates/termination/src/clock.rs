//! The clocks a termination condition can measure time with. This module is the only place
//! in piano's library crates that reads a clock (an architecture invariant checked by the
//! tidy test), so every planner's notion of time can be swapped: the wall clock for users,
//! the thread's CPU time for benchmarks that compare with peers measuring CPU seconds, and a
//! manual clock that tests advance by hand.

use std::sync::Arc;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// A source of time. Readings are durations since an origin fixed per clock; only their
/// differences mean anything.
#[derive(Clone, Debug, Default)]
pub enum Clock {
    /// Monotonic wall-clock time (`std::time::Instant`).
    #[default]
    Wall,
    /// CPU time of the calling thread (`CLOCK_THREAD_CPUTIME_ID`; the wall clock where the
    /// platform has no such clock). A condition measured this way must be polled from the
    /// thread that does the work.
    ThreadCpu,
    /// CPU time of the whole process (`CLOCK_PROCESS_CPUTIME_ID`; the wall clock where the
    /// platform has none).
    ProcessCpu,
    /// Time that moves only when told to ([`ManualClock::advance`]): for tests of time
    /// limits that must not depend on the machine.
    Manual(ManualClock),
    /// Any other source, as a plain function (for example a simulated clock).
    Custom(fn() -> Duration),
}

impl Clock {
    /// The current reading.
    pub fn now(&self) -> Duration {
        match self {
            Clock::Wall => wall(),
            Clock::ThreadCpu => cpu(CpuClock::Thread),
            Clock::ProcessCpu => cpu(CpuClock::Process),
            Clock::Manual(m) => m.now(),
            Clock::Custom(f) => f(),
        }
    }

    /// A short name for reports: `wall`, `thread-cpu`, `process-cpu`, `manual`, `custom`.
    pub fn name(&self) -> &'static str {
        match self {
            Clock::Wall => "wall",
            Clock::ThreadCpu => "thread-cpu",
            Clock::ProcessCpu => "process-cpu",
            Clock::Manual(_) => "manual",
            Clock::Custom(_) => "custom",
        }
    }
}

/// Wall time since the first reading in this process.
fn wall() -> Duration {
    static ORIGIN: OnceLock<Instant> = OnceLock::new();
    ORIGIN.get_or_init(Instant::now).elapsed()
}

#[derive(Clone, Copy)]
enum CpuClock {
    Thread,
    Process,
}

#[cfg(unix)]
fn cpu(which: CpuClock) -> Duration {
    use rustix::time::{ClockId, clock_gettime};
    let id = match which {
        CpuClock::Thread => ClockId::ThreadCPUTime,
        CpuClock::Process => ClockId::ProcessCPUTime,
    };
    let t = clock_gettime(id);
    // The kernel never returns negative CPU times; clamp rather than wrap if it did.
    Duration::new(
        u64::try_from(t.tv_sec).unwrap_or(0),
        u32::try_from(t.tv_nsec).unwrap_or(0),
    )
}

#[cfg(not(unix))]
fn cpu(_which: CpuClock) -> Duration {
    wall()
}

/// A clock shared by whoever holds a copy, advanced by hand.
///
/// # Example
/// ```
/// use piano_termination::{Clock, ManualClock, Termination};
/// use std::time::Duration;
/// let clock = ManualClock::default();
/// let mut t = Termination::unlimited()
///     .with_clock(Clock::Manual(clock.clone()))
///     .with_time_limit(Duration::from_secs(2));
/// assert!(!t.should_stop());
/// clock.advance(Duration::from_secs(2));
/// assert!(t.should_stop());
/// ```
#[derive(Clone, Debug, Default)]
pub struct ManualClock {
    nanos: Arc<AtomicU64>,
}

impl ManualClock {
    /// The current reading.
    pub fn now(&self) -> Duration {
        Duration::from_nanos(self.nanos.load(Ordering::Relaxed))
    }

    /// Moves the clock forward by `by` (saturating at about 584 years).
    pub fn advance(&self, by: Duration) {
        let add = u64::try_from(by.as_nanos()).unwrap_or(u64::MAX);
        let _ = self
            .nanos
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |n| {
                Some(n.saturating_add(add))
            });
    }
}

/// Measures elapsed time on a [`Clock`]: what the CLI and the benchmarks use to report
/// `time_s`, so that they read time the way the planners do.
#[derive(Clone, Debug)]
pub struct Stopwatch {
    clock: Clock,
    started: Duration,
}

impl Stopwatch {
    /// Starts measuring on the wall clock.
    pub fn start() -> Self {
        Self::start_on(Clock::Wall)
    }

    /// Starts measuring on `clock`.
    pub fn start_on(clock: Clock) -> Self {
        let started = clock.now();
        Stopwatch { clock, started }
    }

    /// Time since the start.
    pub fn elapsed(&self) -> Duration {
        self.clock.now().saturating_sub(self.started)
    }

    /// Seconds since the start.
    pub fn elapsed_s(&self) -> f64 {
        self.elapsed().as_secs_f64()
    }
}

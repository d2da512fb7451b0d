//! When a planner must stop: piano's one termination condition, from `piano-termination`
//! (time on a pluggable clock, iterations, a cost threshold, memory, a cancel flag, any
//! combination), re-exported here so that a user of this crate needs no other.
//!
//! Planners read the clock only through [`Termination`] (an architecture invariant), so
//! the same iteration budget gives the same result on any machine, and a time limit stops
//! a planner promptly: the condition is polled once per planner iteration.
//!
//! # Example
//! ```
//! use piano_sampling::Termination;
//! let mut t = Termination::iterations(3);
//! assert!(!t.should_stop());
//! assert!(!t.should_stop());
//! assert!(!t.should_stop());
//! assert!(t.should_stop());
//! assert_eq!(t.iterations_done(), 3);
//! ```

pub use piano_termination::{Clock, ManualClock, StopReason, Stopwatch, Termination};

//! The termination condition's limits, each alone and combined, on a manual clock so that
//! no test depends on the machine's speed.

use piano_termination::{
    Clock, ManualClock, StopReason, Stopwatch, Termination, readable, seconds,
};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

fn run(t: &mut Termination) -> u64 {
    let mut done = 0;
    while !t.should_stop() {
        done += 1;
        assert!(done <= 1_000_000, "the condition never stopped");
    }
    done
}

#[test]
fn an_iteration_budget_allows_exactly_that_many_iterations() {
    for n in [0, 1, 7, 1000] {
        let mut t = Termination::iterations(n);
        assert_eq!(run(&mut t), n);
        assert_eq!(t.iterations_done(), n);
        assert_eq!(t.stop_reason(), Some(StopReason::IterationLimit));
    }
}

#[test]
fn a_time_limit_holds_on_a_manual_clock() {
    let clock = ManualClock::default();
    let mut t = Termination::unlimited()
        .with_clock(Clock::Manual(clock.clone()))
        .with_time_limit(Duration::from_millis(10));
    let mut done = 0;
    while !t.should_stop() {
        clock.advance(Duration::from_millis(1));
        done += 1;
    }
    assert_eq!(done, 10);
    assert_eq!(t.stop_reason(), Some(StopReason::TimeLimit));
    assert_eq!(t.remaining(), Some(Duration::ZERO));
    assert!((t.elapsed() - 0.010).abs() < 1e-12);
}

#[test]
fn the_first_limit_reached_stops_the_run_and_is_remembered() {
    let clock = ManualClock::default();
    let mut t = Termination::iterations(100)
        .with_clock(Clock::Manual(clock.clone()))
        .with_time_limit(Duration::from_secs(5))
        .with_memory_limit(1 << 20);
    for i in 0..50 {
        assert!(!t.should_stop());
        t.report_memory(i * 1024);
    }
    t.report_memory(1 << 20);
    assert!(t.should_stop());
    assert_eq!(t.stop_reason(), Some(StopReason::MemoryLimit));
    // Later limits do not overwrite the reason.
    clock.advance(Duration::from_secs(10));
    assert_eq!(t.check(), Some(StopReason::MemoryLimit));
    assert_eq!(t.iterations_done(), 50);
}

#[test]
fn a_cost_threshold_stops_at_the_first_good_enough_cost() {
    let mut t = Termination::iterations(1000).with_cost_threshold(5.0);
    let mut cost = 20.0;
    while !t.should_stop() {
        cost -= 1.0;
        t.report_cost(cost);
        // A worse cost reported later never hides a better one.
        t.report_cost(cost + 100.0);
    }
    assert_eq!(cost, 5.0);
    assert_eq!(t.stop_reason(), Some(StopReason::CostThreshold));
    assert_eq!(t.iterations_done(), 15);
}

#[test]
fn a_cancel_flag_raised_by_another_thread_stops_the_run() {
    let flag = Arc::new(AtomicBool::new(false));
    let mut t = Termination::unlimited().with_cancel(flag.clone());
    let raiser = {
        let flag = flag.clone();
        std::thread::spawn(move || flag.store(true, Ordering::Relaxed))
    };
    raiser.join().unwrap();
    assert!(t.should_stop());
    assert_eq!(t.stop_reason(), Some(StopReason::Cancelled));
    // Clones share the flag.
    let clone = Termination::iterations(10).with_cancel(flag);
    assert!(clone.is_exhausted());
}

#[test]
fn every_cancel_flag_stops_the_run_and_a_clone_keeps_them_all() {
    let caller = Arc::new(AtomicBool::new(false));
    let own = Arc::new(AtomicBool::new(false));
    let t = Termination::iterations(10).with_cancel(caller.clone());
    let member = t.clone().with_cancel(own.clone());
    assert!(!member.is_exhausted());
    own.store(true, Ordering::Relaxed);
    assert!(member.is_exhausted());
    assert!(
        !t.is_exhausted(),
        "the member's own flag does not cancel the caller"
    );
    own.store(false, Ordering::Relaxed);
    caller.store(true, Ordering::Relaxed);
    assert!(
        member.is_exhausted(),
        "the caller's flag still cancels the member"
    );
    assert!(t.is_exhausted());
}

#[test]
fn restart_keeps_the_limits_and_forgets_the_progress() {
    let clock = ManualClock::default();
    let mut t = Termination::iterations(3).with_clock(Clock::Manual(clock.clone()));
    assert_eq!(run(&mut t), 3);
    clock.advance(Duration::from_secs(1));
    t.restart();
    assert_eq!(t.stop_reason(), None);
    assert_eq!(t.elapsed(), 0.0);
    assert_eq!(run(&mut t), 3);
}

#[test]
fn with_time_treats_nonsense_as_no_time_and_seconds_rejects_it() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0, 0.0, 1e30] {
        let err = seconds("--time", bad).unwrap_err();
        let message = err.to_string();
        assert!(message.starts_with("--time must be"), "{message}");
        assert!(message.len() < 80, "{message}");
    }
    assert_eq!(seconds("--time", 2.5).unwrap(), Duration::from_millis(2500));
    let mut t = Termination::time(f64::NAN);
    assert!(t.should_stop());
    assert_eq!(
        Termination::time(1e30).time_limit(),
        Some(Duration::from_secs(1_000_000_000))
    );
}

#[test]
fn numbers_print_readably() {
    assert_eq!(readable(1e308), "1.00000e308");
    assert_eq!(readable(2.5), "2.5");
    assert_eq!(readable(-3.0), "-3");
    assert_eq!(readable(0.0), "0");
    assert_eq!(readable(f64::NAN), "NaN");
    assert_eq!(readable(f64::NEG_INFINITY), "-inf");
    assert_eq!(readable(1.5e-7), "1.50000e-7");
}

#[test]
fn cpu_clocks_and_the_stopwatch_move_forward() {
    for clock in [Clock::Wall, Clock::ThreadCpu, Clock::ProcessCpu] {
        let watch = Stopwatch::start_on(clock.clone());
        let mut x = 0u64;
        for i in 0..2_000_000u64 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
        }
        std::hint::black_box(x);
        assert!(
            watch.elapsed() > Duration::ZERO,
            "{} did not move",
            clock.name()
        );
    }
}

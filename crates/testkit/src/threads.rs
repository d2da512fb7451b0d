//! The same answer on any number of threads: run one seeded computation on rayon pools of
//! 1, 2, 3 and 8 threads (more than a small machine's cores included) and compare.

use std::fmt::Debug;

/// The pool sizes compared with the one-thread reference.
pub const THREAD_COUNTS: [usize; 3] = [2, 3, 8];

/// Runs `f` on a fresh rayon pool of `threads` threads.
///
/// # Panics
/// If the pool cannot be built (the operating system refuses threads): a test failure.
pub fn on_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap_or_else(|e| panic!("a pool of {threads} threads: {e}"))
        .install(f)
}

/// Asserts that `run(seed)` gives equal results on one thread and on every pool of
/// [`THREAD_COUNTS`], for each seed; `what` names the computation in the failure message.
///
/// Make `run` report everything a computation produces as exact values (floats as bits,
/// counts, sizes), so that "equal" means bit-identical.
///
/// # Panics
/// On the first seed and pool size whose result differs from the one-thread result.
pub fn same_on_any_threads<T: PartialEq + Debug + Send>(
    what: &str,
    seeds: &[u64],
    run: impl Fn(u64) -> T + Sync,
) {
    for &seed in seeds {
        let reference = on_threads(1, || run(seed));
        for threads in THREAD_COUNTS {
            assert_eq!(
                reference,
                on_threads(threads, || run(seed)),
                "{what}, seed {seed}, {threads} threads"
            );
        }
    }
}

/// Runs `f` on every item in parallel (rayon's global pool, one task per item) and returns
/// the results in item order.
///
/// For the data-backed tests whose items are long and independent (a benchmark set's
/// files or problems): the test runner runs such a test alone at the end of its binary, so
/// a serial loop would leave all cores but one idle. A panic in `f` (a failed assertion)
/// fails the test with its own message.
pub fn map_in_parallel<T: Send, R: Send>(
    items: Vec<T>,
    f: impl Fn(T) -> R + Sync + Send,
) -> Vec<R> {
    use rayon::prelude::*;
    items.into_par_iter().map(f).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_in_parallel_keeps_item_order_on_any_pool() {
        let items: Vec<u64> = (0..1_000).collect();
        let squares: Vec<u64> = items.iter().map(|i| i * i).collect();
        for threads in [1, 2, 8] {
            assert_eq!(
                on_threads(threads, || map_in_parallel(items.clone(), |i| i * i)),
                squares
            );
        }
    }
}

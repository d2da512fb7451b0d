//! Deterministic parallelism: the one rule the parallel parts of piano's planners follow.
//!
//! A parallel step maps independent work items (motion checks, validity checks,
//! nearest-neighbour queries) to results that are **collected in the items' order** and
//! only then applied to the planner's data, one after another, exactly as a loop would.
//! No item sees another item's result, so the outcome — roadmap, tree, path, costs and the
//! validator's counts — is the same on any number of threads, and on one thread it is the
//! loop itself. The threads are rayon's current pool: run `solve` inside
//! `rayon::ThreadPool::install` to choose them (`piano --threads N` does).
//!
//! ```
//! use piano_sampling::parallel::map_in_order;
//! let pool = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
//! let squares = pool.install(|| map_in_order(&[1u64, 2, 3, 4], |&x| x * x));
//! assert_eq!(squares, vec![1, 4, 9, 16]);
//! ```

use rayon::prelude::*;

/// `items.iter().map(f).collect()`, run in parallel on rayon's current pool when it has
/// more than one thread and there is more than one item; the results are in `items`'
/// order either way.
///
/// Each item is its own task (work items here are collision checks, microseconds to
/// milliseconds long, too uneven to chunk).
pub fn map_in_order<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    if items.len() > 1 && rayon::current_num_threads() > 1 {
        items.par_iter().with_max_len(1).map(f).collect()
    } else {
        items.iter().map(f).collect()
    }
}

/// Whether a parallel step would run on more than one thread (rayon's current pool has
/// more than one). Planners use it only to choose *how* to compute something whose value
/// does not depend on the choice.
pub fn is_parallel() -> bool {
    rayon::current_num_threads() > 1
}

/// Runs `f` with a rayon pool of `threads` worker threads as the current pool, so every
/// parallel step inside it uses that many (what `piano --threads N` does for the whole
/// program; for a library user who wants to choose without depending on rayon).
///
/// # Errors
/// When the operating system refuses the threads.
pub fn with_threads<R: Send>(
    threads: usize,
    f: impl FnOnce() -> R + Send,
) -> Result<R, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()?;
    Ok(pool.install(f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_item_order_on_any_pool() {
        let items: Vec<u64> = (0..1000).collect();
        let expect: Vec<u64> = items.iter().map(|x| x * 7 + 1).collect();
        for threads in [1, 2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            assert_eq!(pool.install(|| map_in_order(&items, |x| x * 7 + 1)), expect);
            assert_eq!(pool.install(is_parallel), threads > 1);
            assert_eq!(with_threads(threads, is_parallel).unwrap(), threads > 1);
        }
    }
}

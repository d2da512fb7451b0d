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

use crate::sampler::Sampler;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Rng, StateSpace};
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

/// The states `sampler` gives for `seeds` ([`Sampler::sample_seeded`]: one per seed, from
/// its own generator), each checked valid — in parallel — unless the sampler validates
/// its states itself; an invalid or missing state is `None`. In the seeds' order, and the
/// same on any number of threads.
pub fn draw_valid<S: StateSpace>(
    sampler: &mut dyn Sampler<S>,
    si: &SpaceInformation<S>,
    seeds: &[u64],
) -> Vec<Option<S::State>> {
    let mut states = sampler.sample_seeded(si, seeds);
    if !sampler.returns_valid_states() {
        let ok = map_in_order(&states, |s| s.as_ref().is_some_and(|s| si.is_valid(s)));
        for (s, ok) in states.iter_mut().zip(ok) {
            if !ok {
                *s = None;
            }
        }
    }
    states
}

/// A sampler's valid states drawn ahead, `batch` at a time, for a planner whose
/// iterations each take one sample that does not depend on the planner's data (PRM*,
/// FMT*): a refill draws `batch` seeds from the planner's generator, in order, and then
/// the states for them in parallel ([`draw_valid`]). The states a run gets therefore
/// depend on the seed and `batch` only, never on the threads.
#[derive(Clone, Debug)]
pub struct Prefetch<T> {
    batch: usize,
    queue: std::collections::VecDeque<Option<T>>,
}

impl<T> Prefetch<T> {
    /// An empty queue refilled `batch` (at least 1) states at a time.
    pub fn new(batch: usize) -> Self {
        Self {
            batch: batch.max(1),
            queue: Default::default(),
        }
    }

    /// The next drawn state (`None`: that draw gave no valid state), refilling first
    /// when the queue is empty.
    pub fn next<S: StateSpace<State = T>>(
        &mut self,
        sampler: &mut dyn Sampler<S>,
        si: &SpaceInformation<S>,
        rng: &mut dyn Rng,
    ) -> Option<T> {
        if self.queue.is_empty() {
            let seeds: Vec<u64> = (0..self.batch).map(|_| rng.next_u64()).collect();
            self.queue.extend(draw_valid(sampler, si, &seeds));
        }
        self.queue.pop_front().flatten()
    }

    /// Forgets the states drawn ahead.
    pub fn clear(&mut self) {
        self.queue.clear();
    }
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

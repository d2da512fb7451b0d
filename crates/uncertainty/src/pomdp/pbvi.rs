//! Point-based value iteration (PBVI) and Perseus.

use crate::budget::{Budget, Clock};
use crate::error::Result;
use crate::pomdp::backup::{PointBackup, best_at};
use crate::pomdp::bounds::{BoundParams, blind_vectors};
use crate::pomdp::simulate::sample_row;
use crate::pomdp::solution::require_discount;
use crate::pomdp::{
    AlphaPolicy, AlphaVector, Belief, BeliefUpdater, Pomdp, PomdpSolution, TracePoint,
};
use rand::{Rng, RngExt};
use rayon::prelude::*;

/// Parameters of [`pbvi`].
#[derive(Clone, Copy, Debug)]
pub struct PbviParams {
    /// Stops after this time or this many belief-set expansions.
    pub budget: Budget,
    /// Rounds of backups over the whole belief set between expansions.
    pub backups_per_expansion: usize,
    /// The belief set stops growing at this size (backups go on).
    pub max_beliefs: usize,
    /// Tolerance of the blind-policy initialisation.
    pub init: BoundParams,
}

impl Default for PbviParams {
    fn default() -> Self {
        PbviParams {
            budget: Budget::iterations(8),
            backups_per_expansion: 10,
            max_beliefs: 1000,
            init: BoundParams {
                tolerance: 1e-4,
                max_iterations: 10_000,
            },
        }
    }
}

fn blind_set(pomdp: &Pomdp, params: &BoundParams) -> Vec<AlphaVector> {
    blind_vectors(pomdp, params)
        .vectors
        .into_iter()
        .enumerate()
        .map(|(action, values)| AlphaVector { action, values })
        .collect()
}

/// Draws a successor belief of `b` under `a` by simulating one step from a sampled state.
fn sample_successor<R: Rng + ?Sized>(
    pomdp: &Pomdp,
    updater: &mut BeliefUpdater,
    b: &Belief,
    a: usize,
    rng: &mut R,
) -> Option<Belief> {
    let s = b.sample_state(rng);
    let (idx, val) = pomdp.transition_table(a).row(s);
    let s2 = sample_row(idx, val, rng)?;
    let (oidx, oval) = pomdp.observation_table(a).row(s2);
    let o = sample_row(oidx, oval, rng)?;
    updater.update(pomdp, b, a, o).map(|x| x.0)
}

fn lower_at(gamma: &[AlphaVector], b: &Belief) -> f64 {
    best_at(gamma, b).1
}

/// Removes exact duplicates (vectors equal entry by entry).
fn dedup(gamma: &mut Vec<AlphaVector>) {
    let mut out: Vec<AlphaVector> = Vec::with_capacity(gamma.len());
    for v in gamma.drain(..) {
        if !out.iter().any(|w| w.values == v.values) {
            out.push(v);
        }
    }
    *gamma = out;
}

/// PBVI (Pineau, Gordon & Thrun 2003): backs up every belief of a growing set B, then
/// grows B with, for each b ∈ B, the sampled successor (one per action) farthest in L1
/// from B (stochastic simulation with explorative actions).
///
/// # Guarantees
/// Starts from the blind-policy lower bound and every vector is the backup of valid
/// lower-bound vectors, so `max_α α·b₀` is a lower bound on V*(b₀) at every stage, and it
/// never decreases. The error at the beliefs of B shrinks with B's density (Pineau et al.,
/// Theorem 1). No upper bound. Reproducible given `rng`.
///
/// # Parallelism
/// A round's backups are independent (each reads the previous Γ only) and run in parallel
/// on rayon's current pool, in chunks of 64 beliefs between looks at the clock; the
/// vectors are kept in belief order, so without a time limit the solution (vectors,
/// bounds, trace values) is the same on any number of threads. Belief expansion (one
/// generator) stays sequential.
///
/// # Complexity
/// One round of backups costs `|B| · |A| · (successors + |Γ| · |Ω| · support)`; one
/// expansion `O(|B|² · |A|)` distance computations.
///
/// # References
/// Pineau, Gordon & Thrun, IJCAI 2003; *JAIR* 27 (2006).
///
/// # Errors
/// A model with discount 1.
pub fn pbvi<R: Rng + ?Sized>(
    pomdp: &Pomdp,
    params: &PbviParams,
    rng: &mut R,
) -> Result<PomdpSolution> {
    require_discount(pomdp)?;
    let clock = Clock::start(params.budget);
    let mut gamma = blind_set(pomdp, &params.init);
    let mut beliefs = vec![pomdp.initial_belief().clone()];
    let mut backup = PointBackup::new(pomdp);
    let mut updater = BeliefUpdater::new(pomdp);
    let b0 = pomdp.initial_belief().clone();
    let mut trace = vec![TracePoint {
        time_s: clock.elapsed_s(),
        lower_bound: Some(lower_at(&gamma, &b0)),
        upper_bound: None,
        iterations: 0,
        vectors: gamma.len(),
    }];
    let mut expansions = 0;
    let mut out_of_time = false;
    'outer: loop {
        for _ in 0..params.backups_per_expansion.max(1) {
            // Every belief's backup reads the old Γ only, so a round's backups are
            // independent: they run in parallel on rayon's current pool, a fixed chunk of
            // beliefs at a time (the time limit is checked between chunks), each thread
            // with its own scratch space, and the vectors are kept in belief order.
            let mut next = Vec::with_capacity(beliefs.len());
            for chunk in beliefs.chunks(BACKUP_CHUNK) {
                if rayon::current_num_threads() > 1 && chunk.len() > 1 {
                    let g = &gamma;
                    next.par_extend(chunk.par_iter().with_max_len(1).map_init(
                        || PointBackup::new(pomdp),
                        |scratch, b| scratch.backup(pomdp, b, g),
                    ));
                } else {
                    // One thread: the clock after every belief, as before.
                    for b in chunk {
                        next.push(backup.backup(pomdp, b, &gamma));
                        if params.budget.time_limit_s.is_some() && clock.expired(0) {
                            out_of_time = true;
                            break;
                        }
                    }
                }
                if out_of_time || (params.budget.time_limit_s.is_some() && clock.expired(0)) {
                    out_of_time = true;
                    break;
                }
            }
            if out_of_time {
                // Keep the old vectors too, so an interrupted round cannot lose value.
                gamma.extend(next);
                dedup(&mut gamma);
                break 'outer;
            }
            gamma = next;
            dedup(&mut gamma);
        }
        expansions += 1;
        trace.push(TracePoint {
            time_s: clock.elapsed_s(),
            lower_bound: Some(lower_at(&gamma, &b0)),
            upper_bound: None,
            iterations: expansions,
            vectors: gamma.len(),
        });
        if clock.expired(expansions) {
            break;
        }
        if beliefs.len() < params.max_beliefs {
            let mut added = Vec::new();
            for b in &beliefs {
                let mut best: Option<(f64, Belief)> = None;
                for a in 0..pomdp.num_actions() {
                    let Some(c) = sample_successor(pomdp, &mut updater, b, a, rng) else {
                        continue;
                    };
                    let d = beliefs
                        .iter()
                        .chain(added.iter())
                        .map(|x: &Belief| x.l1_distance(&c))
                        .fold(f64::INFINITY, f64::min);
                    if d > 1e-9 && best.as_ref().is_none_or(|(bd, _)| d > *bd) {
                        best = Some((d, c));
                    }
                }
                if let Some((_, c)) = best {
                    added.push(c);
                }
                if beliefs.len() + added.len() >= params.max_beliefs {
                    break;
                }
            }
            beliefs.extend(added);
        }
    }
    let lb = lower_at(&gamma, &b0);
    let time_s = clock.elapsed_s();
    trace.push(TracePoint {
        time_s,
        lower_bound: Some(lb),
        upper_bound: None,
        iterations: expansions,
        vectors: gamma.len(),
    });
    Ok(PomdpSolution {
        solver: "pbvi",
        policy: AlphaPolicy::new(gamma),
        lower_bound: Some(lb),
        upper_bound: None,
        iterations: expansions,
        converged: false,
        trace,
        time_s,
    })
}

/// Beliefs backed up between two looks at the clock in a PBVI round (a fixed number, so
/// the chunks, and with them the result, do not depend on the thread count).
const BACKUP_CHUNK: usize = 64;

/// Parameters of [`perseus`].
#[derive(Clone, Copy, Debug)]
pub struct PerseusParams {
    /// Stops after this time or this many backup stages.
    pub budget: Budget,
    /// Size of the belief set collected by random exploration.
    pub beliefs: usize,
    /// Exploration restarts from b₀ after this many steps.
    pub walk_length: usize,
    /// Stops when a stage raises no belief's value by more than this.
    pub tolerance: f64,
    /// Tolerance of the blind-policy initialisation.
    pub init: BoundParams,
}

impl Default for PerseusParams {
    fn default() -> Self {
        PerseusParams {
            budget: Budget::iterations(100),
            beliefs: 1000,
            walk_length: 50,
            tolerance: 1e-6,
            init: BoundParams {
                tolerance: 1e-4,
                max_iterations: 10_000,
            },
        }
    }
}

/// Perseus (Spaan & Vlassis 2005): collects a fixed belief set by random walks from b₀,
/// then runs randomised backup stages; each stage backs up randomly chosen beliefs until
/// every belief's value has improved (or kept) — usually with far fewer backups than
/// beliefs, since one vector improves many beliefs at once.
///
/// # Guarantees
/// Each stage keeps `V(b)` non-decreasing at every collected belief, starting from the
/// blind lower bound, so `max_α α·b₀` is a lower bound on V*(b₀) that never decreases.
/// No upper bound. Reproducible given `rng`.
///
/// # Complexity
/// A stage costs (backups) × (one backup) + (backups) × |B| dot products.
///
/// # References
/// Spaan & Vlassis, *JAIR* 24 (2005).
///
/// # Errors
/// A model with discount 1.
pub fn perseus<R: Rng + ?Sized>(
    pomdp: &Pomdp,
    params: &PerseusParams,
    rng: &mut R,
) -> Result<PomdpSolution> {
    require_discount(pomdp)?;
    let clock = Clock::start(params.budget);
    let mut gamma = blind_set(pomdp, &params.init);
    let b0 = pomdp.initial_belief().clone();
    let mut updater = BeliefUpdater::new(pomdp);
    let mut beliefs = vec![b0.clone()];
    let mut b = b0.clone();
    let mut steps = 0;
    while beliefs.len() < params.beliefs.max(1) {
        let a = rng.random_range(0..pomdp.num_actions());
        match sample_successor(pomdp, &mut updater, &b, a, rng) {
            Some(next) if steps < params.walk_length => {
                beliefs.push(next.clone());
                b = next;
                steps += 1;
            }
            _ => {
                b = b0.clone();
                steps = 0;
            }
        }
        if clock.expired(0) {
            break;
        }
    }
    let mut backup = PointBackup::new(pomdp);
    let mut trace = vec![TracePoint {
        time_s: clock.elapsed_s(),
        lower_bound: Some(lower_at(&gamma, &b0)),
        upper_bound: None,
        iterations: 0,
        vectors: gamma.len(),
    }];
    let mut stages = 0;
    let mut converged = false;
    while !clock.expired(stages) {
        stages += 1;
        let values: Vec<f64> = beliefs.iter().map(|b| lower_at(&gamma, b)).collect();
        let mut new_values = vec![f64::NEG_INFINITY; beliefs.len()];
        let mut todo: Vec<usize> = (0..beliefs.len()).collect();
        let mut next: Vec<AlphaVector> = Vec::new();
        let mut interrupted = false;
        while !todo.is_empty() {
            let pick = todo[rng.random_range(0..todo.len())];
            let mut alpha = backup.backup(pomdp, &beliefs[pick], &gamma);
            if alpha.dot(&beliefs[pick]) < values[pick] {
                alpha = gamma[best_at(&gamma, &beliefs[pick]).0].clone();
            }
            for &j in &todo {
                new_values[j] = new_values[j].max(alpha.dot(&beliefs[j]));
            }
            todo.retain(|&j| new_values[j] < values[j]);
            next.push(alpha);
            if params.budget.time_limit_s.is_some() && clock.expired(0) {
                interrupted = true;
                break;
            }
        }
        if interrupted {
            // Beliefs not yet improved keep their old best vector.
            for &j in &todo {
                next.push(gamma[best_at(&gamma, &beliefs[j]).0].clone());
            }
        }
        dedup(&mut next);
        let gain = beliefs
            .iter()
            .zip(&values)
            .map(|(b, v)| lower_at(&next, b) - v)
            .fold(0.0, f64::max);
        gamma = next;
        trace.push(TracePoint {
            time_s: clock.elapsed_s(),
            lower_bound: Some(lower_at(&gamma, &b0)),
            upper_bound: None,
            iterations: stages,
            vectors: gamma.len(),
        });
        if gain < params.tolerance {
            converged = true;
            break;
        }
    }
    let lb = lower_at(&gamma, &b0);
    Ok(PomdpSolution {
        solver: "perseus",
        policy: AlphaPolicy::new(gamma),
        lower_bound: Some(lb),
        upper_bound: None,
        iterations: stages,
        converged,
        trace,
        time_s: clock.elapsed_s(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pomdp::examples::tiger;
    use piano_cspace::seeded_rng;

    #[test]
    fn pbvi_and_perseus_climb_towards_the_tiger_value_from_below() {
        let p = tiger();
        let v_star = 19.3711;
        let s = pbvi(
            &p,
            &PbviParams {
                budget: Budget::iterations(20),
                ..Default::default()
            },
            &mut seeded_rng(2),
        )
        .unwrap();
        let lb = s.lower_bound.unwrap();
        assert!(lb <= v_star + 1e-3 && lb > 19.0, "pbvi {lb}");
        let bounds: Vec<f64> = s.trace.iter().map(|t| t.lower_bound.unwrap()).collect();
        assert!(bounds.windows(2).all(|w| w[1] >= w[0] - 1e-9), "{bounds:?}");
        let s = perseus(
            &p,
            &PerseusParams {
                budget: Budget::iterations(400),
                beliefs: 200,
                ..Default::default()
            },
            &mut seeded_rng(2),
        )
        .unwrap();
        let lb = s.lower_bound.unwrap();
        assert!(lb <= v_star + 1e-3 && lb > 19.0, "perseus {lb}");
        // Reproducible.
        let again = perseus(
            &p,
            &PerseusParams {
                budget: Budget::iterations(400),
                beliefs: 200,
                ..Default::default()
            },
            &mut seeded_rng(2),
        )
        .unwrap();
        assert_eq!(again.lower_bound, s.lower_bound);
    }
}

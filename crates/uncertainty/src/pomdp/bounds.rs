//! The classic cheap bounds: QMDP and the fast informed bound from above, the blind
//! policy from below.
//!
//! All three iterate a monotone operator from a trivial bound (`R_max/(1−γ)` above,
//! `R_min/(1−γ)` below), so *every* iterate is a valid bound and stopping early loses
//! tightness, never validity.

use crate::budget::{Budget, Clock};
use crate::error::Result;
use crate::pomdp::solution::require_discount;
use crate::pomdp::{AlphaPolicy, AlphaVector, Pomdp, PomdpSolution, TracePoint};

/// Parameters of [`qmdp`], [`fib`] and [`blind`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundParams {
    /// Stop once no entry changes by more than this in a sweep.
    pub tolerance: f64,
    /// Upper limit on sweeps.
    pub max_iterations: usize,
}

impl Default for BoundParams {
    fn default() -> Self {
        BoundParams {
            tolerance: 1e-6,
            max_iterations: 100_000,
        }
    }
}

/// One vector per action and how the iteration ended.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundVectors {
    /// `vectors[a][s]`.
    pub vectors: Vec<Vec<f64>>,
    /// Sweeps done.
    pub iterations: usize,
    /// The largest change in the last sweep.
    pub last_change: f64,
}

impl BoundVectors {
    /// `max_a vectors[a] · b`.
    pub fn value(&self, b: &crate::pomdp::Belief) -> f64 {
        self.vectors
            .iter()
            .map(|v| b.dot(v))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// As an α-vector policy.
    pub fn to_policy(&self) -> AlphaPolicy {
        AlphaPolicy::new(
            self.vectors
                .iter()
                .enumerate()
                .map(|(a, v)| AlphaVector {
                    action: a,
                    values: v.clone(),
                })
                .collect(),
        )
    }
}

/// `R_max/(1−γ)` (at least 0 when some rows are terminal, where the value is 0).
pub(crate) fn trivial_upper(pomdp: &Pomdp) -> f64 {
    let (_, hi) = pomdp.reward_range();
    let hi = if pomdp.terminal_rows() > 0 {
        hi.max(0.0)
    } else {
        hi
    };
    hi / (1.0 - pomdp.discount())
}

/// `R_min/(1−γ)` (at most 0 when some rows are terminal).
pub(crate) fn trivial_lower(pomdp: &Pomdp) -> f64 {
    let (lo, _) = pomdp.reward_range();
    let lo = if pomdp.terminal_rows() > 0 {
        lo.min(0.0)
    } else {
        lo
    };
    lo / (1.0 - pomdp.discount())
}

/// The Q-values of the fully observable MDP: `Q(s, a) = R(s, a) + γ Σ T(s, a, s')
/// max_a' Q(s', a')`, iterated down from `R_max/(1−γ)`.
///
/// # Guarantees
/// Every iterate is an upper bound on the POMDP's Q-values, hence `max_a Q_a · b ≥ V*(b)`.
///
/// # Complexity
/// `O(nnz(T))` per sweep.
///
/// # References
/// Littman, Cassandra & Kaelbling, ICML 1995.
pub fn qmdp_vectors(pomdp: &Pomdp, params: &BoundParams) -> BoundVectors {
    qmdp_vectors_until(pomdp, params, &Clock::start(Budget::default()))
}

/// [`qmdp_vectors`], also stopping between sweeps when `clock`'s time is up.
fn qmdp_vectors_until(pomdp: &Pomdp, params: &BoundParams, clock: &Clock) -> BoundVectors {
    let (ns, na, gamma) = (pomdp.num_states(), pomdp.num_actions(), pomdp.discount());
    let mut v = vec![trivial_upper(pomdp); ns];
    let mut q = vec![vec![0.0; ns]; na];
    let mut iterations = 0;
    let mut change = f64::INFINITY;
    while iterations < params.max_iterations {
        iterations += 1;
        for (a, qa) in q.iter_mut().enumerate() {
            let t = pomdp.transition_table(a);
            let r = pomdp.rewards(a);
            for (s, out) in qa.iter_mut().enumerate() {
                let (idx, val) = t.row(s);
                let mut f = 0.0;
                for (&j, &p) in idx.iter().zip(val) {
                    f += p * v[j as usize];
                }
                *out = r[s] + gamma * f;
            }
        }
        change = 0.0;
        for s in 0..ns {
            let best = (0..na).map(|a| q[a][s]).fold(f64::NEG_INFINITY, f64::max);
            change = f64::max(change, (v[s] - best).abs());
            v[s] = best;
        }
        if change < params.tolerance || clock.time_up() {
            break;
        }
    }
    BoundVectors {
        vectors: q,
        iterations,
        last_change: change,
    }
}

/// The fast informed bound (Hauskrecht 2000): `α_a(s) = R(s, a) + γ Σ_o max_a' Σ_{s'}
/// T(s, a, s') O(a, s', o) α_a'(s')`, iterated down from the QMDP vectors (in place).
///
/// # Guarantees
/// Every iterate is an upper bound, and at least as tight as QMDP's: FIB knows that the
/// observation will be seen before the next action, QMDP assumes the state will.
///
/// # Complexity
/// `O(|A| · Σ_{a,s} Σ_{s'∈T(s,a)} nnz(O(a, s')))` per sweep.
///
/// # References
/// Hauskrecht, *JAIR* 13 (2000).
pub fn fib_vectors(pomdp: &Pomdp, params: &BoundParams) -> BoundVectors {
    fib_vectors_until(pomdp, params, &Clock::start(Budget::default()))
}

/// [`fib_vectors`], also stopping between sweeps when `clock`'s time is up (every iterate
/// is a valid bound).
pub(crate) fn fib_vectors_until(
    pomdp: &Pomdp,
    params: &BoundParams,
    clock: &Clock,
) -> BoundVectors {
    let (ns, na, no, gamma) = (
        pomdp.num_states(),
        pomdp.num_actions(),
        pomdp.num_observations(),
        pomdp.discount(),
    );
    let mut alpha = qmdp_vectors_until(pomdp, params, clock).vectors;
    let mut acc = vec![0.0; no.max(1) * na];
    let mut touched: Vec<u32> = Vec::new();
    let mut seen = vec![false; no.max(1)];
    let mut iterations = 0;
    let mut change = f64::INFINITY;
    while iterations < params.max_iterations {
        iterations += 1;
        change = 0.0;
        for a in 0..na {
            let t = pomdp.transition_table(a);
            let o = pomdp.observation_table(a);
            for s in 0..ns {
                let (idx, val) = t.row(s);
                for (&s2, &p) in idx.iter().zip(val) {
                    let (oidx, oval) = o.row(s2 as usize);
                    for (&ob, &q) in oidx.iter().zip(oval) {
                        let w = p * q;
                        let base = ob as usize * na;
                        if !seen[ob as usize] {
                            seen[ob as usize] = true;
                            touched.push(ob);
                        }
                        for (a2, al) in alpha.iter().enumerate() {
                            acc[base + a2] += w * al[s2 as usize];
                        }
                    }
                }
                let mut future = 0.0;
                for &ob in &touched {
                    let base = ob as usize * na;
                    let row = &mut acc[base..base + na];
                    future += row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    row.iter_mut().for_each(|x| *x = 0.0);
                    seen[ob as usize] = false;
                }
                touched.clear();
                let new = pomdp.reward(s, a) + gamma * future;
                let old = alpha[a][s];
                // Rounding could push an entry up by an ulp; the bound only ever decreases.
                if new < old {
                    change = f64::max(change, old - new);
                    alpha[a][s] = new;
                }
            }
        }
        if change < params.tolerance || clock.time_up() {
            break;
        }
    }
    BoundVectors {
        vectors: alpha,
        iterations,
        last_change: change,
    }
}

/// The blind policies' values: `α_a = R_a + γ T_a α_a` (always doing `a`), iterated up
/// from `R_min/(1−γ)`.
///
/// # Guarantees
/// Every iterate is a lower bound on the value of "always `a`", hence `max_a α_a · b ≤ V*(b)`.
///
/// # Complexity
/// `O(nnz(T))` per sweep.
///
/// # References
/// Hauskrecht, *JAIR* 13 (2000), §5.
pub fn blind_vectors(pomdp: &Pomdp, params: &BoundParams) -> BoundVectors {
    blind_vectors_until(pomdp, params, &Clock::start(Budget::default()))
}

/// [`blind_vectors`], also stopping between sweeps when `clock`'s time is up.
pub(crate) fn blind_vectors_until(
    pomdp: &Pomdp,
    params: &BoundParams,
    clock: &Clock,
) -> BoundVectors {
    let (ns, na, gamma) = (pomdp.num_states(), pomdp.num_actions(), pomdp.discount());
    let mut alpha = vec![vec![trivial_lower(pomdp); ns]; na];
    let mut iterations = 0;
    let mut change = f64::INFINITY;
    while iterations < params.max_iterations {
        iterations += 1;
        change = 0.0;
        for (a, al) in alpha.iter_mut().enumerate() {
            let t = pomdp.transition_table(a);
            for s in 0..ns {
                let (idx, val) = t.row(s);
                let mut f = 0.0;
                for (&j, &p) in idx.iter().zip(val) {
                    f += p * al[j as usize];
                }
                let new = pomdp.reward(s, a) + gamma * f;
                if new > al[s] {
                    change = f64::max(change, new - al[s]);
                    al[s] = new;
                }
            }
        }
        if change < params.tolerance || clock.time_up() {
            break;
        }
    }
    BoundVectors {
        vectors: alpha,
        iterations,
        last_change: change,
    }
}

fn solution(
    pomdp: &Pomdp,
    name: &'static str,
    bv: BoundVectors,
    upper: bool,
    params: &BoundParams,
    clock: &Clock,
) -> PomdpSolution {
    let value = bv.value(pomdp.initial_belief());
    let (lower_bound, upper_bound) = if upper {
        (None, Some(value))
    } else {
        (Some(value), None)
    };
    let time_s = clock.elapsed_s();
    let trace = vec![TracePoint {
        time_s,
        lower_bound,
        upper_bound,
        iterations: bv.iterations,
        vectors: bv.vectors.len(),
    }];
    PomdpSolution {
        solver: name,
        policy: bv.to_policy(),
        lower_bound,
        upper_bound,
        iterations: bv.iterations,
        converged: bv.last_change < params.tolerance,
        trace,
        time_s,
    }
}

/// QMDP as a solver: the upper bound at b₀ and the greedy policy on the Q-vectors.
///
/// # Errors
/// A model with discount 1.
pub fn qmdp(pomdp: &Pomdp, params: &BoundParams) -> Result<PomdpSolution> {
    require_discount(pomdp)?;
    let clock = Clock::start(Default::default());
    let bv = qmdp_vectors(pomdp, params);
    Ok(solution(pomdp, "qmdp", bv, true, params, &clock))
}

/// FIB as a solver: the upper bound at b₀ and the greedy policy on the FIB vectors.
///
/// # Errors
/// A model with discount 1.
pub fn fib(pomdp: &Pomdp, params: &BoundParams) -> Result<PomdpSolution> {
    require_discount(pomdp)?;
    let clock = Clock::start(Default::default());
    let bv = fib_vectors(pomdp, params);
    Ok(solution(pomdp, "fib", bv, false, params, &clock).into_upper())
}

/// The blind policy as a solver: the lower bound at b₀ and its vectors.
///
/// # Errors
/// A model with discount 1.
pub fn blind(pomdp: &Pomdp, params: &BoundParams) -> Result<PomdpSolution> {
    require_discount(pomdp)?;
    let clock = Clock::start(Default::default());
    let bv = blind_vectors(pomdp, params);
    Ok(solution(pomdp, "blind", bv, false, params, &clock))
}

impl PomdpSolution {
    fn into_upper(mut self) -> Self {
        self.upper_bound = self.lower_bound.take();
        for t in &mut self.trace {
            t.upper_bound = t.lower_bound.take();
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pomdp::examples::tiger;

    #[test]
    fn tiger_bounds_are_ordered_and_known() {
        let p = tiger();
        let b0 = p.initial_belief();
        let params = BoundParams {
            tolerance: 1e-9,
            ..Default::default()
        };
        let q = qmdp_vectors(&p, &params);
        let f = fib_vectors(&p, &params);
        let l = blind_vectors(&p, &params);
        // Listening forever costs 1/(1 − 0.95) = 20.
        assert!((l.value(b0) + 20.0).abs() < 1e-6);
        // QMDP pretends the tiger will be seen after one step: then +10 every step.
        let listen_then_know: f64 = -1.0 + 0.95 * 200.0;
        assert!(
            (q.value(b0) - listen_then_know).abs() < 1e-6,
            "{}",
            q.value(b0)
        );
        // By symmetry FIB's listen value l solves l = −1 + γ(10 + γ l): l = 8.5 / 0.0975.
        let listen = 8.5 / 0.0975;
        assert!((f.value(b0) - listen).abs() < 1e-6, "{}", f.value(b0));
        // Its corner values max_a α_a(s) = 10 + γ l interpolate to 92.8205 at b₀: the
        // initial upper bound SARSOP's log prints for tiger.95 (92.8206).
        let corner: f64 = (0..2)
            .map(|s| 0.5 * f.vectors.iter().map(|v| v[s]).fold(f64::MIN, f64::max))
            .sum();
        assert!((corner - 92.8206).abs() < 1e-3, "{corner}");
        let v_star = 19.3716;
        assert!(l.value(b0) < v_star && v_star < f.value(b0) && f.value(b0) <= q.value(b0));
        let s = fib(&p, &params).unwrap();
        assert_eq!(s.lower_bound, None);
        assert!((s.upper_bound.unwrap() - listen).abs() < 1e-6);
    }
}

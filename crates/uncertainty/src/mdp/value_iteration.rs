//! Value iteration with the Bellman-residual stopping rule.
//!
//! The sweeps are synchronous (Jacobi): every state's new value is computed from the
//! previous sweep's vector only, so the states of a sweep are independent and run in
//! parallel on rayon's current thread pool — with bit-identical results on any number of
//! threads, since each value is computed by the same sequence of operations whichever
//! thread does it, and the residual is a maximum (order-free). Run the call inside
//! `rayon::ThreadPool::install` to choose the number of threads.

use crate::mdp::Mdp;
use rayon::prelude::*;

/// States per parallel task: below this many a sweep stays on one thread, where splitting
/// it would cost more than it saves.
pub(crate) const STATES_PER_TASK: usize = 2048;

/// Parameters of [`value_iteration`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValueIterationParams {
    /// Target accuracy ε. With γ < 1 the sweeps stop once the Bellman residual
    /// `δ = ‖V_{k+1} − V_k‖∞` is below `ε (1 − γ) / (2γ)`, which makes the greedy policy
    /// ε-optimal and the values ε/2-accurate. With γ = 1 (a goal-directed problem) they
    /// stop once `δ < ε`; no a-priori bound follows from the residual then.
    pub epsilon: f64,
    /// Upper limit on the number of sweeps.
    pub max_iterations: usize,
}

impl Default for ValueIterationParams {
    fn default() -> Self {
        ValueIterationParams {
            epsilon: 1e-6,
            max_iterations: 100_000,
        }
    }
}

/// What an MDP solver returns.
#[derive(Clone, Debug, PartialEq)]
pub struct MdpSolution {
    /// The value of every state.
    pub values: Vec<f64>,
    /// The greedy action in every state (`None` at terminal states).
    pub policy: Vec<Option<usize>>,
    /// Sweeps (value iteration), improvement steps (policy iteration) or trials (LRTDP).
    pub iterations: usize,
    /// The last Bellman residual: for value iteration `‖V_k − V_{k−1}‖∞`, for the other
    /// solvers `‖B V − V‖∞` of the returned values.
    pub residual: f64,
    /// When γ < 1: `γ δ / (1 − γ)`, a bound on `‖V − V*‖∞` from the last residual δ.
    pub value_error_bound: Option<f64>,
    /// When γ < 1: `2 γ δ / (1 − γ)`, a bound on how much worse than optimal the greedy
    /// policy can be in any state.
    pub policy_loss_bound: Option<f64>,
    /// Whether the stopping rule was met (rather than the iteration limit).
    pub converged: bool,
}

/// Error bounds `(value, policy loss)` from a Bellman residual δ (Williams & Baird 1993;
/// Puterman 1994, Theorem 6.3.1): `‖V − V*‖ ≤ γδ/(1−γ)` and the greedy policy π satisfies
/// `‖V^π − V*‖ ≤ 2γδ/(1−γ)`.
pub fn residual_bounds(discount: f64, residual: f64) -> (Option<f64>, Option<f64>) {
    if discount < 1.0 {
        let b = discount * residual / (1.0 - discount);
        (Some(b), Some(2.0 * b))
    } else {
        (None, None)
    }
}

/// Value iteration: repeat the Bellman backup `V(s) ← max_a R(s, a) + γ Σ T(s, a, s')
/// V(s')` over all states until the residual meets the stopping rule.
///
/// # Guarantees
/// With γ < 1 the backup is a γ-contraction, so the sweeps converge to V* from any start;
/// when the rule of [`ValueIterationParams::epsilon`] stops them, the greedy policy is
/// ε-optimal. With γ = 1 they converge when every policy reaches a terminal state with
/// probability one, or improper policies have infinitely negative value (stochastic
/// shortest paths, Bertsekas & Tsitsiklis 1996).
///
/// # Complexity
/// `O(nnz(T))` per sweep; `O(log(1/ε(1−γ)) / (1−γ))` sweeps.
///
/// # Parallelism
/// Each sweep runs its states in parallel on rayon's current pool (chunks of at least
/// 2 048 states); the result is bit-identical on any number of threads.
///
/// # References
/// Bellman, *Dynamic Programming* (1957); Puterman, *Markov Decision Processes* (1994),
/// §6.3; Russell & Norvig, *AIMA*, §17.2.
pub fn value_iteration(mdp: &Mdp, params: &ValueIterationParams) -> MdpSolution {
    value_iteration_observed(mdp, params, &mut |_, _| {})
}

/// [`value_iteration`] that shows `observe` the values after every sweep: the sweep's
/// number (from 1) and the value vector `V_k` (for animations of the values spreading,
/// and for watching convergence). The sweeps and the result are exactly
/// [`value_iteration`]'s; the last call sees the returned values.
///
/// ```
/// use piano_uncertainty::mdp::{GridWorld, ValueIterationParams, value_iteration_observed};
/// let world = GridWorld::russell_norvig();
/// let mdp = world.to_mdp();
/// let mut sweeps = Vec::new();
/// let sol = value_iteration_observed(&mdp.mdp, &ValueIterationParams::default(), &mut |k, v| {
///     sweeps.push((k, v.to_vec()))
/// });
/// assert_eq!(sweeps.len(), sol.iterations);
/// assert_eq!(sweeps.last().unwrap().1, sol.values);
/// ```
pub fn value_iteration_observed(
    mdp: &Mdp,
    params: &ValueIterationParams,
    observe: &mut dyn FnMut(usize, &[f64]),
) -> MdpSolution {
    let n = mdp.num_states();
    let gamma = mdp.discount();
    let threshold = if gamma < 1.0 {
        params.epsilon * (1.0 - gamma) / (2.0 * gamma)
    } else {
        params.epsilon
    };
    let mut v = vec![0.0; n];
    let mut next = vec![0.0; n];
    let mut residual = f64::INFINITY;
    let mut iterations = 0;
    while iterations < params.max_iterations {
        iterations += 1;
        residual = next
            .par_iter_mut()
            .enumerate()
            .with_min_len(STATES_PER_TASK)
            .map(|(s, out)| {
                *out = mdp.backup(s, &v).0;
                (*out - v[s]).abs()
            })
            .reduce(|| 0.0, f64::max);
        std::mem::swap(&mut v, &mut next);
        observe(iterations, &v);
        if residual < threshold {
            break;
        }
    }
    let converged = residual < threshold;
    let (value_error_bound, policy_loss_bound) = residual_bounds(gamma, residual);
    MdpSolution {
        policy: mdp.greedy_policy(&v),
        values: v,
        iterations,
        residual,
        value_error_bound,
        policy_loss_bound,
        converged,
    }
}

//! Policy iteration (exact evaluation) and modified policy iteration (partial
//! evaluation).

use crate::error::{Result, UncertaintyError};
use crate::mdp::Mdp;
use crate::mdp::value_iteration::{MdpSolution, residual_bounds};

/// Parameters of [`policy_iteration`].
#[derive(Clone, Debug, PartialEq)]
pub struct PolicyIterationParams {
    /// Upper limit on improvement steps.
    pub max_iterations: usize,
    /// The starting policy; by default [`proper_policy`] (which with γ = 1 is needed for
    /// the first evaluation to have a solution).
    pub initial: Option<Vec<Option<usize>>>,
    /// Models with at most this many states are evaluated exactly (Gaussian elimination,
    /// `O(n³)`); larger ones by sweeps until the values change less than
    /// `evaluation_tolerance`.
    pub exact_limit: usize,
    /// Convergence test of iterative evaluation.
    pub evaluation_tolerance: f64,
}

impl Default for PolicyIterationParams {
    fn default() -> Self {
        PolicyIterationParams {
            max_iterations: 10_000,
            initial: None,
            exact_limit: 2_000,
            evaluation_tolerance: 1e-12,
        }
    }
}

/// A policy that reaches a terminal state with probability one from every state that
/// can reach one: each state takes an action with a positive chance of moving closer
/// (in steps) to a terminal state. States that cannot reach a terminal state get their
/// first available action.
///
/// # Complexity
/// `O(|S| · nnz(T))` in the worst case (one pass per distance level).
pub fn proper_policy(mdp: &Mdp) -> Vec<Option<usize>> {
    let n = mdp.num_states();
    let mut done: Vec<bool> = (0..n).map(|s| mdp.is_terminal(s)).collect();
    let mut policy: Vec<Option<usize>> = vec![None; n];
    loop {
        let mut newly = Vec::new();
        for s in 0..n {
            if done[s] {
                continue;
            }
            'actions: for a in 0..mdp.num_actions() {
                for &s2 in mdp.transition_table(a).row(s).0 {
                    if done[s2 as usize] && s2 as usize != s {
                        newly.push((s, a));
                        break 'actions;
                    }
                }
            }
        }
        if newly.is_empty() {
            break;
        }
        for (s, a) in newly {
            done[s] = true;
            policy[s] = Some(a);
        }
    }
    for (s, p) in policy.iter_mut().enumerate() {
        if p.is_none() && !mdp.is_terminal(s) {
            *p = (0..mdp.num_actions()).find(|&a| mdp.is_available(s, a));
        }
    }
    policy
}

/// The exact value of a policy: solves `(I − γ T_π) V = R_π` by Gaussian elimination with
/// partial pivoting.
///
/// # Errors
/// [`UncertaintyError::Singular`] when the system has no unique solution (with γ = 1, a
/// policy that can loop forever), or a policy that picks an unavailable action.
///
/// # Complexity
/// `O(n³)` time, `O(n²)` memory.
pub fn evaluate_policy(mdp: &Mdp, policy: &[Option<usize>]) -> Result<Vec<f64>> {
    let n = mdp.num_states();
    check_policy(mdp, policy)?;
    let gamma = mdp.discount();
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n];
    for s in 0..n {
        a[s * n + s] = 1.0;
        if let Some(act) = policy[s] {
            b[s] = mdp.reward(s, act);
            let (idx, val) = mdp.transition_table(act).row(s);
            for (&s2, &p) in idx.iter().zip(val) {
                a[s * n + s2 as usize] -= gamma * p;
            }
        }
    }
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
            .unwrap();
        if a[pivot * n + col].abs() < 1e-12 {
            return Err(UncertaintyError::Singular(format!(
                "the policy's evaluation has no unique solution (near state `{}`): with discount 1 it never reaches a terminal state",
                mdp.state_names()[col]
            )));
        }
        if pivot != col {
            for k in 0..n {
                a.swap(pivot * n + k, col * n + k);
            }
            b.swap(pivot, col);
        }
        let d = a[col * n + col];
        for r in col + 1..n {
            let f = a[r * n + col] / d;
            if f != 0.0 {
                for k in col..n {
                    a[r * n + k] -= f * a[col * n + k];
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut v = vec![0.0; n];
    for r in (0..n).rev() {
        let mut sum = b[r];
        for k in r + 1..n {
            sum -= a[r * n + k] * v[k];
        }
        v[r] = sum / a[r * n + r];
    }
    Ok(v)
}

fn check_policy(mdp: &Mdp, policy: &[Option<usize>]) -> Result<()> {
    if policy.len() != mdp.num_states() {
        return Err(UncertaintyError::PolicyMismatch(format!(
            "the policy has {} entries for {} states",
            policy.len(),
            mdp.num_states()
        )));
    }
    for (s, p) in policy.iter().enumerate() {
        match *p {
            Some(a) if a >= mdp.num_actions() || !mdp.is_available(s, a) => {
                return Err(UncertaintyError::PolicyMismatch(format!(
                    "action {a} is not available in state {s}"
                )));
            }
            None if !mdp.is_terminal(s) => {
                return Err(UncertaintyError::PolicyMismatch(format!(
                    "no action for non-terminal state {s}"
                )));
            }
            _ => {}
        }
    }
    Ok(())
}

/// `sweeps` in-place sweeps of `V ← R_π + γ T_π V`; returns the last change.
fn partial_evaluation(mdp: &Mdp, policy: &[Option<usize>], v: &mut [f64], sweeps: usize) -> f64 {
    let mut change = 0.0;
    for _ in 0..sweeps {
        change = 0.0;
        for s in 0..v.len() {
            if let Some(a) = policy[s] {
                let q = mdp.q_value(s, a, v);
                change = f64::max(change, (q - v[s]).abs());
                v[s] = q;
            }
        }
    }
    change
}

fn iterative_evaluation(
    mdp: &Mdp,
    policy: &[Option<usize>],
    v: &mut [f64],
    tolerance: f64,
) -> Result<()> {
    for _ in 0..1_000_000 {
        let change = partial_evaluation(mdp, policy, v, 1);
        if !change.is_finite() || v.iter().any(|x| x.abs() > 1e15) {
            break;
        }
        if change < tolerance {
            return Ok(());
        }
    }
    Err(UncertaintyError::Singular("iterative policy evaluation does not converge: with discount 1 the policy never reaches a terminal state".into()))
}

/// `‖B V − V‖∞`.
fn bellman_residual(mdp: &Mdp, v: &[f64]) -> f64 {
    (0..v.len())
        .map(|s| (mdp.backup(s, v).0 - v[s]).abs())
        .fold(0.0, f64::max)
}

/// Howard's policy iteration: evaluate the policy, make it greedy, until it is stable.
///
/// # Guarantees
/// Terminates with an optimal policy and its exact values after finitely many steps (at
/// most the number of deterministic policies; in practice a handful). Ties keep the
/// current action, so it cannot cycle. With γ = 1 the initial policy must be proper
/// (the default is) and improper policies must have infinitely negative value.
///
/// # Complexity
/// Per step one evaluation (`O(n³)` exact) and one improvement (`O(nnz(T))`).
///
/// # References
/// Howard, *Dynamic Programming and Markov Processes* (1960); Puterman (1994), §6.4.
pub fn policy_iteration(mdp: &Mdp, params: &PolicyIterationParams) -> Result<MdpSolution> {
    let n = mdp.num_states();
    let mut policy = params.initial.clone().unwrap_or_else(|| proper_policy(mdp));
    let mut v = vec![0.0; n];
    let mut iterations = 0;
    let mut stable = false;
    while iterations < params.max_iterations {
        iterations += 1;
        if n <= params.exact_limit {
            v = evaluate_policy(mdp, &policy)?;
        } else {
            check_policy(mdp, &policy)?;
            iterative_evaluation(mdp, &policy, &mut v, params.evaluation_tolerance)?;
        }
        stable = true;
        for (s, action) in policy.iter_mut().enumerate() {
            let Some(current) = *action else { continue };
            let q_current = mdp.q_value(s, current, &v);
            let (q_best, best) = mdp.backup(s, &v);
            if q_best > q_current + 1e-10 * (1.0 + q_current.abs()) {
                *action = best;
                stable = false;
            }
        }
        if stable {
            break;
        }
    }
    let residual = bellman_residual(mdp, &v);
    let (value_error_bound, policy_loss_bound) = residual_bounds(mdp.discount(), residual);
    Ok(MdpSolution {
        values: v,
        policy,
        iterations,
        residual,
        value_error_bound,
        policy_loss_bound,
        converged: stable,
    })
}

/// Parameters of [`modified_policy_iteration`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModifiedPolicyIterationParams {
    /// Target accuracy ε, with the stopping rule of value iteration.
    pub epsilon: f64,
    /// Evaluation sweeps per improvement (m); m = 0 is value iteration, m → ∞ policy
    /// iteration.
    pub sweeps: usize,
    /// Upper limit on improvement steps.
    pub max_iterations: usize,
}

impl Default for ModifiedPolicyIterationParams {
    fn default() -> Self {
        ModifiedPolicyIterationParams {
            epsilon: 1e-6,
            sweeps: 20,
            max_iterations: 100_000,
        }
    }
}

/// Modified policy iteration (Puterman & Shin 1978): a greedy improvement, then `m`
/// sweeps of partial evaluation of that policy, repeated until the Bellman residual meets
/// value iteration's stopping rule.
///
/// # Guarantees
/// Starting from values with `B V₀ ≥ V₀` (the constant `min R / (1 − γ)` when γ < 1; the
/// value of [`proper_policy`] when γ = 1) the values increase monotonically to V*, and the
/// returned greedy policy is ε-optimal when γ < 1.
///
/// # Complexity
/// `O((m + |A|) · nnz(T))` per step.
///
/// # References
/// Puterman & Shin, *Management Science* 24 (1978); Puterman (1994), §6.5.
pub fn modified_policy_iteration(
    mdp: &Mdp,
    params: &ModifiedPolicyIterationParams,
) -> Result<MdpSolution> {
    let n = mdp.num_states();
    let gamma = mdp.discount();
    let threshold = if gamma < 1.0 {
        params.epsilon * (1.0 - gamma) / (2.0 * gamma)
    } else {
        params.epsilon
    };
    let mut v = if gamma < 1.0 {
        let mut min_r = f64::INFINITY;
        for s in 0..n {
            for a in 0..mdp.num_actions() {
                if mdp.is_available(s, a) {
                    min_r = min_r.min(mdp.reward(s, a));
                }
            }
        }
        let base = if min_r.is_finite() {
            min_r.min(0.0) / (1.0 - gamma)
        } else {
            0.0
        };
        (0..n)
            .map(|s| if mdp.is_terminal(s) { 0.0 } else { base })
            .collect()
    } else {
        let mut v = vec![0.0; n];
        iterative_evaluation(mdp, &proper_policy(mdp), &mut v, 1e-9)?;
        v
    };
    let mut policy = vec![None; n];
    let mut iterations = 0;
    let mut residual = f64::INFINITY;
    let mut next = vec![0.0; n];
    while iterations < params.max_iterations {
        iterations += 1;
        residual = 0.0;
        for s in 0..n {
            let (q, a) = mdp.backup(s, &v);
            next[s] = q;
            policy[s] = a;
            residual = f64::max(residual, (q - v[s]).abs());
        }
        std::mem::swap(&mut v, &mut next);
        if residual < threshold {
            break;
        }
        partial_evaluation(mdp, &policy, &mut v, params.sweeps);
    }
    let converged = residual < threshold;
    let (value_error_bound, policy_loss_bound) = residual_bounds(gamma, residual);
    Ok(MdpSolution {
        policy: mdp.greedy_policy(&v),
        values: v,
        iterations,
        residual,
        value_error_bound,
        policy_loss_bound,
        converged,
    })
}

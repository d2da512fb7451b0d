//! What the offline POMDP solvers return.

use crate::error::{Result, UncertaintyError};
use crate::pomdp::{AlphaPolicy, Pomdp};

/// One sample of a solver's progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracePoint {
    /// Seconds since the solver started.
    pub time_s: f64,
    /// Lower bound at the initial belief, if the solver has one.
    pub lower_bound: Option<f64>,
    /// Upper bound at the initial belief, if the solver has one.
    pub upper_bound: Option<f64>,
    /// Iterations so far (the solver's unit).
    pub iterations: usize,
    /// α-vectors in the value function.
    pub vectors: usize,
}

/// An offline solver's result: an α-vector policy and bounds on the optimal value at the
/// initial belief.
#[derive(Clone, Debug)]
pub struct PomdpSolution {
    /// The solver's name as the CLI spells it.
    pub solver: &'static str,
    /// The policy (for QMDP and FIB: one vector per action, an upper-bound value function
    /// used greedily).
    pub policy: AlphaPolicy,
    /// A lower bound on V*(b₀): the value the policy's vectors guarantee.
    pub lower_bound: Option<f64>,
    /// An upper bound on V*(b₀).
    pub upper_bound: Option<f64>,
    /// Iterations done, in the solver's unit.
    pub iterations: usize,
    /// Whether the solver met its convergence test (rather than its budget).
    pub converged: bool,
    /// Progress over time (at least the first and the last point).
    pub trace: Vec<TracePoint>,
    /// Seconds spent.
    pub time_s: f64,
}

/// Refuses models the offline solvers cannot bound: undiscounted ones, and ones whose
/// trivial bounds `R/(1−γ)` overflow to infinity (rewards near `f64::MAX`), which would
/// otherwise come back as `inf` bounds.
pub(crate) fn require_discount(pomdp: &Pomdp) -> Result<()> {
    if pomdp.discount() >= 1.0 {
        return Err(UncertaintyError::InvalidModel(
            "the offline POMDP solvers need a discount below 1 (their bounds are R/(1−γ)); use POMCP for undiscounted models".into(),
        ));
    }
    let (lo, hi) = pomdp.reward_range();
    let scale = lo.abs().max(hi.abs()) / (1.0 - pomdp.discount());
    // Headroom of 1e6 below f64::MAX: the solvers add and multiply values of that size.
    if !(scale.is_finite() && scale <= f64::MAX / 1e6) {
        return Err(UncertaintyError::InvalidModel(format!(
            "rewards in [{lo:e}, {hi:e}] with discount {} give values up to {scale:e}, too large to bound in floating point (at most {:e})",
            pomdp.discount(),
            f64::MAX / 1e6
        )));
    }
    Ok(())
}

//! Markov decision processes from files (piano's JSON format, Cassandra's `.mdp` /
//! `.pomdp` text without observations): value iteration, policy iteration, modified
//! policy iteration.

use crate::value_error;
use numpy::{IntoPyArray, PyArray1};
use piano_uncertainty::mdp::{
    ModifiedPolicyIterationParams, PolicyIterationParams, ValueIterationParams,
    modified_policy_iteration, policy_iteration, read_mdp_file, value_iteration,
};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The values and greedy policy of an MDP.
#[pyclass(module = "piano._native", frozen)]
pub struct MdpResult {
    /// The solver that ran (`"vi"`, `"pi"`, `"mpi"`).
    #[pyo3(get)]
    solver: String,
    /// The states' names.
    #[pyo3(get)]
    states: Vec<String>,
    /// The value of every state (a float array in the order of `states`).
    #[pyo3(get)]
    values: Py<PyArray1<f64>>,
    /// The greedy action's name in every state (`None` at terminal states).
    #[pyo3(get)]
    policy: Vec<Option<String>>,
    /// The discount factor.
    #[pyo3(get)]
    discount: f64,
    /// Sweeps or improvement steps.
    #[pyo3(get)]
    iterations: usize,
    /// Whether the stopping rule was met (not the iteration cap).
    #[pyo3(get)]
    converged: bool,
    /// The last Bellman residual.
    #[pyo3(get)]
    residual: f64,
    /// A bound on `max |V - V*|` (`None` when the discount is 1).
    #[pyo3(get)]
    value_error_bound: Option<f64>,
    /// A bound on the greedy policy's loss (`None` when the discount is 1).
    #[pyo3(get)]
    policy_loss_bound: Option<f64>,
}

#[pymethods]
impl MdpResult {
    fn __repr__(&self) -> String {
        format!(
            "MdpResult(solver={:?}, states={}, converged={}, iterations={})",
            self.solver,
            self.states.len(),
            if self.converged { "True" } else { "False" },
            self.iterations
        )
    }
}

/// Solves an MDP file with `solver` `"vi"` (value iteration to accuracy `epsilon`),
/// `"pi"` (policy iteration) or `"mpi"` (modified policy iteration, `sweeps`
/// evaluation sweeps per step); `iterations` caps the sweeps or steps. Raises
/// ValueError naming the file and line of a bad model.
#[pyfunction]
#[pyo3(signature = (path, *, solver="vi", epsilon=1e-6, iterations=None, sweeps=20))]
pub fn solve_mdp(
    py: Python<'_>,
    path: PathBuf,
    solver: &str,
    epsilon: f64,
    iterations: Option<usize>,
    sweeps: usize,
) -> PyResult<MdpResult> {
    if !path.exists() {
        return Err(PyFileNotFoundError::new_err(format!(
            "{}: no such file",
            path.display()
        )));
    }
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(value_error(format!(
            "epsilon={epsilon}: a finite number > 0 was expected"
        )));
    }
    if iterations == Some(0) || sweeps == 0 {
        return Err(value_error("iterations and sweeps must be at least 1"));
    }
    if !["vi", "pi", "mpi"].contains(&solver) {
        return Err(value_error(format!(
            "solver={solver:?}: choose vi, pi or mpi"
        )));
    }
    let name = solver.to_string();
    let file = path.display().to_string();
    let (solution, mdp) = py
        .detach(move || -> Result<_, String> {
            let model = read_mdp_file(&path).map_err(|e| e.to_string())?;
            let mdp = model.mdp().clone();
            let solution = match name.as_str() {
                "vi" => value_iteration(
                    &mdp,
                    &ValueIterationParams {
                        epsilon,
                        max_iterations: iterations
                            .unwrap_or(ValueIterationParams::default().max_iterations),
                    },
                ),
                "pi" => policy_iteration(
                    &mdp,
                    &PolicyIterationParams {
                        max_iterations: iterations.unwrap_or(10_000),
                        ..PolicyIterationParams::default()
                    },
                )
                .map_err(|e| format!("{file}: {e}"))?,
                _ => modified_policy_iteration(
                    &mdp,
                    &ModifiedPolicyIterationParams {
                        epsilon,
                        sweeps,
                        max_iterations: iterations.unwrap_or(100_000),
                    },
                )
                .map_err(|e| format!("{file}: {e}"))?,
            };
            Ok((solution, mdp))
        })
        .map_err(value_error)?;
    let actions = mdp.action_names();
    Ok(MdpResult {
        solver: solver.to_string(),
        states: mdp.state_names().to_vec(),
        values: solution.values.into_pyarray(py).unbind(),
        policy: solution
            .policy
            .iter()
            .map(|a| a.map(|a| actions[a].clone()))
            .collect(),
        discount: mdp.discount(),
        iterations: solution.iterations,
        converged: solution.converged,
        residual: solution.residual,
        value_error_bound: solution.value_error_bound,
        policy_loss_bound: solution.policy_loss_bound,
    })
}

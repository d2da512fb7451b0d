//! # piano-python — piano as a Python package
//!
//! The extension module `piano._native` of the Python package `piano` (PyO3, the stable
//! ABI of CPython 3.9, so one wheel serves every later CPython; built by maturin from
//! `python/pyproject.toml`). The package's `__init__.py` re-exports it; the type stubs
//! are `piano/_native.pyi`.
//!
//! What it binds, in Python's idiom (keyword arguments with defaults, NumPy arrays in
//! and out, `ValueError` naming the file, line or field of bad input):
//! * geometric planning ([`plan`]): scene files and OMPL.app `.cfg`s, or the user's own
//!   problem in R^n, SE(2) or SE(3) with a Python validity function, by any planner of
//!   the registry piano-optimal keeps, with the CLI's seeds and statistics;
//! * grid search on NumPy occupancy arrays ([`grid`]): A*, JPS, Dijkstra, BFS and D* Lite;
//! * PDDL planning from files or text ([`task`]) and MDP solvers ([`mdp`]).
//!
//! The GIL is released while piano runs; a Python validity function takes it back for
//! each call (or each batch of states).
//!
//! Tested from Python (`python/tests`, pytest): the crate has no Rust tests.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pub mod grid;
pub mod mdp;
pub mod plan;
pub mod task;

/// The dimensions of R^n problems built from Python (the same range as scene chains).
pub mod dims {
    /// The most dimensions of an R^n problem.
    pub const MAX: usize = 8;
}

/// A `ValueError` with this message.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// The geometric planners: `(name, description)` pairs, piano's names (OMPL's spellings
/// such as `"rrtconnect"` are accepted too).
#[pyfunction]
fn planners() -> Vec<(&'static str, &'static str)> {
    piano_cli::planners::geometric_planners().collect()
}

/// The extension module `piano._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(planners, m)?)?;
    m.add_class::<plan::Plannable>()?;
    m.add_class::<plan::Scene>()?;
    m.add_class::<plan::Problem>()?;
    m.add_class::<plan::PlanResult>()?;
    m.add_class::<grid::GridMap>()?;
    m.add_class::<grid::GridPath>()?;
    m.add_class::<grid::DStarLite>()?;
    m.add_function(wrap_pyfunction!(grid::load_map, m)?)?;
    m.add_function(wrap_pyfunction!(grid::navigate, m)?)?;
    m.add_class::<task::TaskPlan>()?;
    m.add_function(wrap_pyfunction!(task::pddl_plan, m)?)?;
    m.add_class::<mdp::MdpResult>()?;
    m.add_function(wrap_pyfunction!(mdp::solve_mdp, m)?)?;
    Ok(())
}

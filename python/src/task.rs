//! Classical planning from PDDL (domain and problem as files or as text): heuristic
//! search (A*, GBFS, BFS, weighted A*) or SATPlan, each plan validated before it is
//! returned.

use crate::value_error;
use piano_task::{
    HeuristicKind, Limits, SatEncoding, SatParams, SatStatus, SearchAlgorithm, SearchParams,
    SearchStatus, ground_with, pddl, satplan, validate,
};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::path::PathBuf;
use std::time::Duration;

/// A PDDL plan and how it was found.
#[pyclass(module = "piano._native", frozen)]
pub struct TaskPlan {
    /// Whether a plan was found.
    #[pyo3(get)]
    solved: bool,
    /// How the run ended, in words.
    #[pyo3(get)]
    status: String,
    /// The ground actions in order, written as in PDDL (`"(unstack c a)"`).
    #[pyo3(get)]
    plan: Vec<String>,
    /// The plan's cost (its length in a unit-cost task).
    #[pyo3(get)]
    cost: u64,
    /// States expanded (heuristic search; 0 for SATPlan).
    #[pyo3(get)]
    expanded: u64,
    /// The search or `"sat"`.
    #[pyo3(get)]
    search: String,
}

#[pymethods]
impl TaskPlan {
    fn __repr__(&self) -> String {
        format!(
            "TaskPlan(solved={}, search={:?}, steps={}, cost={})",
            if self.solved { "True" } else { "False" },
            self.search,
            self.plan.len(),
            self.cost
        )
    }

    fn __len__(&self) -> usize {
        self.plan.len()
    }

    fn __bool__(&self) -> bool {
        self.solved
    }
}

/// PDDL text and the name its messages use: a path is read, text is taken as it is.
fn source(what: &str, arg: &Bound<'_, PyAny>) -> PyResult<(String, String)> {
    if let Ok(s) = arg.cast::<PyString>() {
        let s: String = s.extract()?;
        let t = s.trim_start();
        if t.starts_with('(') || t.starts_with(';') {
            return Ok((s.clone(), format!("<{what} text>")));
        }
    }
    let path: PathBuf = arg
        .extract()
        .map_err(|_| value_error(format!("{what}: a path or PDDL text was expected")))?;
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok((text, path.display().to_string())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(PyFileNotFoundError::new_err(
            format!("{}: no such file ({what})", path.display()),
        )),
        Err(e) => Err(value_error(format!("{}: {e}", path.display()))),
    }
}

/// Plans a PDDL problem.
///
/// `domain` and `problem` are paths or PDDL text. `search`: `"astar"` (optimal with an
/// admissible heuristic; default heuristic `"lmcut"`), `"gbfs"` (default heuristic
/// `"hff"`), `"bfs"`, `"wastar"` (weight `weight`) or `"sat"` (SATPlan up to
/// `max_steps`, `sat_encoding` `"sequential"` or `"forall"`). `heuristic`: `"hff"`,
/// `"hadd"`, `"hmax"`, `"lmcut"` or `"blind"`. `time` bounds grounding and search
/// (seconds). Raises ValueError naming file, line and column for bad PDDL.
#[pyfunction]
#[pyo3(signature = (domain, problem, *, search="gbfs", heuristic=None, weight=5, time=None, max_steps=200, sat_encoding="sequential"))]
#[allow(clippy::too_many_arguments)]
pub fn pddl_plan(
    py: Python<'_>,
    domain: &Bound<'_, PyAny>,
    problem: &Bound<'_, PyAny>,
    search: &str,
    heuristic: Option<&str>,
    weight: u64,
    time: Option<f64>,
    max_steps: usize,
    sat_encoding: &str,
) -> PyResult<TaskPlan> {
    let (dtext, dname) = source("domain", domain)?;
    let (ptext, pname) = source("problem", problem)?;
    let time = match time {
        None => None,
        Some(t) if t > 0.0 && t <= 1e6 => Some(Duration::from_secs_f64(t)),
        Some(t) => {
            return Err(value_error(format!(
                "time={t}: a number of seconds in (0, 1e6] was expected"
            )));
        }
    };
    if weight == 0 {
        return Err(value_error(
            "weight=0: weighted A* needs a weight of at least 1",
        ));
    }
    let sat = search == "sat";
    let algorithm = if sat {
        None
    } else {
        Some(SearchAlgorithm::parse(search).ok_or_else(|| {
            value_error(format!(
                "search={search:?}: choose astar, gbfs, bfs, wastar or sat"
            ))
        })?)
    };
    let encoding = match sat_encoding {
        "sequential" => SatEncoding::Sequential,
        "forall" => SatEncoding::ForallStep,
        other => {
            return Err(value_error(format!(
                "sat_encoding={other:?}: choose sequential or forall"
            )));
        }
    };
    let heuristic_kind = match (algorithm, heuristic) {
        (_, Some(h)) => HeuristicKind::parse(h).ok_or_else(|| {
            value_error(format!(
                "heuristic={h:?}: choose hff, hadd, hmax, lmcut or blind"
            ))
        })?,
        (Some(SearchAlgorithm::Astar), None) => HeuristicKind::LmCut,
        _ => HeuristicKind::Hff,
    };
    let search_name = search.to_string();
    let outcome = py.detach(move || -> Result<TaskPlan, String> {
        let d = pddl::parse_domain(&dtext, &dname).map_err(|e| e.to_string())?;
        let p = pddl::parse_problem(&ptext, &pname, &d).map_err(|e| e.to_string())?;
        let limits = Limits {
            time,
            ..Default::default()
        };
        let task = ground_with(&d, &p, &limits).map_err(|e| e.to_string())?;
        let (plan, solved, status, expanded) = match algorithm {
            None => {
                let r = satplan(
                    &task,
                    &SatParams {
                        encoding,
                        max_steps,
                        limits,
                    },
                );
                let status = match r.status {
                    SatStatus::Solved => format!("solved at horizon {}", r.steps),
                    SatStatus::NoPlanWithin(k) => format!("no plan within {k} steps"),
                    SatStatus::LimitReached => "a limit was reached".to_string(),
                };
                (r.plan, r.status == SatStatus::Solved, status, 0)
            }
            Some(algorithm) => {
                let r = piano_task::search(
                    &task,
                    &SearchParams {
                        algorithm,
                        heuristic: heuristic_kind,
                        weight,
                        limits,
                        ..Default::default()
                    },
                );
                let status = match r.status {
                    SearchStatus::Solved => "solved".to_string(),
                    SearchStatus::Unsolvable => {
                        "no plan: the reachable state space was exhausted".to_string()
                    }
                    SearchStatus::LimitReached => "a limit was reached".to_string(),
                };
                (
                    r.plan,
                    r.status == SearchStatus::Solved,
                    status,
                    r.stats.expanded,
                )
            }
        };
        if solved {
            validate(&task, &plan).map_err(|e| format!("internal error: invalid plan: {e}"))?;
        }
        Ok(TaskPlan {
            solved,
            status,
            cost: plan.iter().map(|&i| task.operators[i].cost).sum(),
            plan: plan
                .iter()
                .map(|&i| task.operators[i].name.clone())
                .collect(),
            expanded,
            search: search_name,
        })
    });
    outcome.map_err(value_error)
}

//! Grid search on NumPy occupancy arrays: [`GridMap`] (A*, weighted A*, Dijkstra, BFS,
//! JPS), [`DStarLite`] (replanning after map edits), `navigate` and `load_map`.
//!
//! Conventions: an occupancy array is indexed `occupancy[y, x]`, `True` for a blocked
//! cell; cells are `(x, y)` pairs, as in Moving AI files and `piano grid`.

use crate::value_error;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use piano_search::SearchError;
use piano_search::grid::{Connectivity, Grid, GridSearcher, Heuristic};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use std::path::PathBuf;

type Cell = (usize, usize);

fn search_error(e: SearchError) -> PyErr {
    value_error(e.to_string())
}

/// The grid of an occupancy array (`True` = blocked), indexed `[y, x]`.
fn grid_of(occupancy: &Bound<'_, PyAny>) -> PyResult<Grid> {
    let py = occupancy.py();
    let kw = pyo3::types::PyDict::new(py);
    kw.set_item("dtype", "bool")?;
    let array = py
        .import("numpy")?
        .call_method("ascontiguousarray", (occupancy,), Some(&kw))
        .map_err(|e| value_error(format!("occupancy: not a boolean array: {e}")))?;
    let occupancy: PyReadonlyArray2<'_, bool> = array.extract().map_err(|_| {
        value_error(format!(
            "occupancy: a 2-D array indexed [y, x] was expected, got {} dimensions",
            array
                .getattr("ndim")
                .and_then(|n| n.extract::<usize>())
                .unwrap_or(0)
        ))
    })?;
    let a = occupancy.as_array();
    let (h, w) = a.dim();
    if h == 0 || w == 0 {
        return Err(value_error(format!(
            "occupancy: a {h} x {w} array has no cells"
        )));
    }
    if w.saturating_mul(h) > piano_search::grid::MAX_CELLS {
        return Err(value_error(format!(
            "occupancy: {w} x {h} cells, more than the {} piano's grids hold",
            piano_search::grid::MAX_CELLS
        )));
    }
    Ok(Grid::from_fn(w, h, |x, y| !a[(y, x)]))
}

/// The cells as an `(k, 2)` integer array of `(x, y)` rows.
fn cells_array(py: Python<'_>, cells: &[Cell]) -> Py<PyArray2<i64>> {
    let flat: Vec<i64> = cells
        .iter()
        .flat_map(|&(x, y)| [x as i64, y as i64])
        .collect();
    Array2::from_shape_vec((cells.len(), 2), flat)
        .expect("two numbers per cell")
        .into_pyarray(py)
        .unbind()
}

fn occupancy_array(py: Python<'_>, grid: &Grid) -> Py<PyArray2<bool>> {
    let (w, h) = (grid.width(), grid.height());
    let mut flat = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            flat.push(!grid.is_free(x, y));
        }
    }
    Array2::from_shape_vec((h, w), flat)
        .expect("w x h cells")
        .into_pyarray(py)
        .unbind()
}

fn endpoint(grid: &Grid, what: &str, (x, y): Cell) -> PyResult<()> {
    if !grid.in_bounds(x, y) {
        return Err(value_error(format!(
            "{what} ({x}, {y}) is outside the {} x {} grid (x < {}, y < {})",
            grid.width(),
            grid.height(),
            grid.width(),
            grid.height()
        )));
    }
    if !grid.is_free(x, y) {
        return Err(value_error(format!("{what} ({x}, {y}) is a blocked cell")));
    }
    Ok(())
}

/// A path on a grid: the cells, their length, the search effort.
#[pyclass(module = "piano._native", frozen)]
pub struct GridPath {
    /// Whether the goal was reached.
    #[pyo3(get)]
    found: bool,
    /// The cells from start to goal as `(k, 2)` rows `(x, y)` (`k = 0` when unreachable).
    #[pyo3(get)]
    path: Py<PyArray2<i64>>,
    /// The path length (1 per straight step, √2 per diagonal; `None` when unreachable).
    #[pyo3(get)]
    length: Option<f64>,
    /// Expanded nodes (cells; jump points for JPS).
    #[pyo3(get)]
    expansions: usize,
    /// The algorithm that ran.
    #[pyo3(get)]
    algorithm: String,
}

#[pymethods]
impl GridPath {
    fn __repr__(&self) -> String {
        format!(
            "GridPath(found={}, algorithm={:?}, length={}, expansions={})",
            if self.found { "True" } else { "False" },
            self.algorithm,
            self.length.map_or("None".into(), |l| format!("{l:.6}")),
            self.expansions
        )
    }

    fn __bool__(&self) -> bool {
        self.found
    }
}

/// The grid algorithms `GridMap.search` runs.
pub const ALGORITHMS: [&str; 5] = ["astar", "dijkstra", "bfs", "jps", "wastar"];

/// An occupancy grid ready for many searches (its node table is reused): built from a
/// boolean array `occupancy[y, x]` (`True` = blocked).
#[pyclass(module = "piano._native")]
pub struct GridMap {
    grid: Grid,
    searcher: GridSearcher,
}

#[pymethods]
impl GridMap {
    /// The grid of a boolean occupancy array indexed `[y, x]`, `True` for blocked cells.
    #[new]
    fn new(occupancy: &Bound<'_, PyAny>) -> PyResult<Self> {
        let grid = grid_of(occupancy)?;
        let searcher = GridSearcher::new(&grid);
        Ok(Self { grid, searcher })
    }

    /// `(height, width)`, the shape of the occupancy array.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.grid.height(), self.grid.width())
    }

    /// The occupancy array (`True` = blocked), indexed `[y, x]`.
    #[getter]
    fn occupancy(&self, py: Python<'_>) -> Py<PyArray2<bool>> {
        occupancy_array(py, &self.grid)
    }

    /// Shortest path from `start` to `goal` (cells `(x, y)`).
    ///
    /// `algorithm`: `"astar"` (octile or Manhattan heuristic), `"dijkstra"`, `"bfs"`
    /// (fewest steps), `"jps"` (jump point search, 8-connected only) or `"wastar"`
    /// (weighted A*, `weight` ≥ 1). `connectivity`: 8 (diagonals without corner cutting,
    /// the Moving AI rules) or 4. The GIL is released during the search.
    #[pyo3(signature = (start, goal, *, algorithm="astar", connectivity=8, weight=2.0))]
    fn search(
        &mut self,
        py: Python<'_>,
        start: Cell,
        goal: Cell,
        algorithm: &str,
        connectivity: u32,
        weight: f64,
    ) -> PyResult<GridPath> {
        let conn = match connectivity {
            8 => Connectivity::Eight,
            4 => Connectivity::Four,
            c => {
                return Err(value_error(format!(
                    "connectivity={c}: grids are 4- or 8-connected"
                )));
            }
        };
        if !ALGORITHMS.contains(&algorithm) {
            return Err(value_error(format!(
                "algorithm={algorithm:?}: not a grid search ({})",
                ALGORITHMS.join(", ")
            )));
        }
        if algorithm == "jps" && conn == Connectivity::Four {
            return Err(value_error("jps needs 8-connected moves (connectivity=8)"));
        }
        if algorithm == "wastar" && !(1.0..=1e6).contains(&weight) {
            return Err(value_error(format!("weight={weight}: outside [1, 1e6]")));
        }
        endpoint(&self.grid, "start", start)?;
        endpoint(&self.grid, "goal", goal)?;
        let (grid, searcher) = (&self.grid, &mut self.searcher);
        let r = py
            .detach(|| match algorithm {
                "astar" => searcher.astar(grid, start, goal, conn, Heuristic::natural(conn), 1.0),
                "dijkstra" => searcher.astar(grid, start, goal, conn, Heuristic::Zero, 1.0),
                "wastar" => {
                    searcher.astar(grid, start, goal, conn, Heuristic::natural(conn), weight)
                }
                "bfs" => searcher.bfs(grid, start, goal, conn),
                _ => searcher.jps(grid, start, goal),
            })
            .map_err(search_error)?;
        let length = r.cost();
        let cells = r.path.map(|p| p.cells).unwrap_or_default();
        Ok(GridPath {
            found: length.is_some(),
            path: cells_array(py, &cells),
            length,
            expansions: r.expansions,
            algorithm: algorithm.to_string(),
        })
    }

    /// Marks cells blocked (`blocked=True`) or free; `cells` is a sequence of `(x, y)`.
    #[pyo3(signature = (cells, *, blocked=true))]
    fn set_cells(&mut self, cells: Vec<Cell>, blocked: bool) -> PyResult<()> {
        for &(x, y) in &cells {
            if !self.grid.in_bounds(x, y) {
                return Err(value_error(format!(
                    "cell ({x}, {y}) is outside the {} x {} grid",
                    self.grid.width(),
                    self.grid.height()
                )));
            }
        }
        for (x, y) in cells {
            self.grid.set_free(x, y, !blocked);
        }
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "GridMap(width={}, height={})",
            self.grid.width(),
            self.grid.height()
        )
    }
}

/// D* Lite (Koenig and Likhachev 2002): a shortest path from the robot's cell to the
/// goal, repaired incrementally after map edits instead of searched again.
#[pyclass(module = "piano._native")]
pub struct DStarLite {
    inner: piano_search::dstar_lite::DStarLite,
}

#[pymethods]
impl DStarLite {
    /// A planner on the known map `occupancy` (`[y, x]`, `True` = blocked) from `start`
    /// to `goal`; call `compute()` before reading the path.
    #[new]
    fn new(occupancy: &Bound<'_, PyAny>, start: Cell, goal: Cell) -> PyResult<Self> {
        let grid = grid_of(occupancy)?;
        for (what, (x, y)) in [("start", start), ("goal", goal)] {
            if !grid.in_bounds(x, y) {
                return Err(value_error(format!(
                    "{what} ({x}, {y}) is outside the {} x {} grid",
                    grid.width(),
                    grid.height()
                )));
            }
        }
        let inner =
            piano_search::dstar_lite::DStarLite::new(grid, start, goal).map_err(search_error)?;
        Ok(Self { inner })
    }

    /// (Re)computes the shortest path; returns the expansions of this call.
    fn compute(&mut self, py: Python<'_>) -> usize {
        let inner = &mut self.inner;
        py.detach(|| inner.compute())
    }

    /// The shortest-path cost from the robot to the goal (`inf` when unreachable).
    #[getter]
    fn cost(&self) -> f64 {
        self.inner.cost_to_goal()
    }

    /// The planned path from the robot's cell to the goal, `(k, 2)` rows `(x, y)`.
    #[getter]
    fn path(&self, py: Python<'_>) -> Py<PyArray2<i64>> {
        let cells = if self.inner.cost_to_goal().is_finite() {
            self.inner.planned_path()
        } else {
            Vec::new()
        };
        cells_array(py, &cells)
    }

    /// The robot's cell.
    #[getter]
    fn position(&self) -> Cell {
        self.inner.position()
    }

    /// The expansions of all `compute()` calls so far.
    #[getter]
    fn expansions(&self) -> usize {
        self.inner.expansions()
    }

    /// The planner's map (`True` = blocked).
    #[getter]
    fn occupancy(&self, py: Python<'_>) -> Py<PyArray2<bool>> {
        occupancy_array(py, self.inner.known())
    }

    /// The best next cell (`None` at the goal or when the goal is unreachable).
    fn next_step(&self) -> Option<Cell> {
        self.inner.next_step()
    }

    /// Moves the robot to `cell` (normally `next_step()`).
    fn move_to(&mut self, cell: Cell) -> PyResult<()> {
        self.inner.move_to(cell).map_err(search_error)
    }

    /// Marks cells blocked (`blocked=True`) or free; returns how many changed. Call
    /// `compute()` afterwards.
    #[pyo3(signature = (cells, *, blocked=true))]
    fn set_cells(&mut self, cells: Vec<Cell>, blocked: bool) -> PyResult<usize> {
        let mut changed = 0;
        for cell in cells {
            changed += self.inner.set_cell(cell, !blocked).map_err(search_error)? as usize;
        }
        Ok(changed)
    }
}

/// Reads a Moving AI `.map` file into an occupancy array (`[y, x]`, `True` = blocked).
#[pyfunction]
pub fn load_map(py: Python<'_>, path: PathBuf) -> PyResult<Py<PyArray2<bool>>> {
    if !path.exists() {
        return Err(PyFileNotFoundError::new_err(format!(
            "{}: no such file",
            path.display()
        )));
    }
    let grid = Grid::load_movingai(&path).map_err(search_error)?;
    Ok(occupancy_array(py, &grid))
}

/// A robot that knows nothing of the map at first drives from `start` to `goal`,
/// sensing the cells within `sensor_range` (Chebyshev) after each step and replanning
/// with D* Lite: returns `(path, length, reached)`.
#[pyfunction]
#[pyo3(signature = (occupancy, start, goal, *, sensor_range=2))]
pub fn navigate(
    py: Python<'_>,
    occupancy: &Bound<'_, PyAny>,
    start: Cell,
    goal: Cell,
    sensor_range: usize,
) -> PyResult<(Py<PyArray2<i64>>, f64, bool)> {
    let grid = grid_of(occupancy)?;
    endpoint(&grid, "start", start)?;
    endpoint(&grid, "goal", goal)?;
    if sensor_range == 0 {
        return Err(value_error(
            "sensor_range=0: the robot must sense its neighbours (at least 1)",
        ));
    }
    let nav = py
        .detach(|| piano_search::dstar_lite::navigate(&grid, start, goal, sensor_range))
        .map_err(search_error)?;
    Ok((cells_array(py, &nav.path), nav.length, nav.reached))
}

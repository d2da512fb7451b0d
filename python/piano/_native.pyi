"""Type stubs of piano's extension module (kept by hand beside python/src/*.rs; the
tests check that every public name of the module is declared here)."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, PathLike]
_Cell = Tuple[int, int]
_Params = Dict[str, Union[str, int, float, bool]]

def planners() -> List[Tuple[str, str]]:
    """The geometric planners: (name, description) pairs."""

class PlanResult:
    """The outcome of a planning run (the fields of `piano plan --json`)."""

    @property
    def solved(self) -> bool: ...
    @property
    def status(self) -> str:
        """"exact_solution", "approximate_solution", or the limit that stopped the run
        ("time_limit", "iteration_limit", "cancelled", ...), as in the CLI's JSON."""
    @property
    def stopped_by(self) -> Optional[str]: ...
    @property
    def planner(self) -> str: ...
    @property
    def problem(self) -> str: ...
    @property
    def space(self) -> str: ...
    @property
    def time_s(self) -> float: ...
    @property
    def path(self) -> npt.NDArray[np.float64]:
        """(n, d) states, n = 0 without a path."""
    @property
    def length(self) -> Optional[float]: ...
    @property
    def simplified_path(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def simplified_length(self) -> Optional[float]: ...
    @property
    def collision_checks(self) -> int: ...
    @property
    def motion_checks(self) -> int: ...
    @property
    def iterations(self) -> int: ...
    @property
    def graph_states(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def best_cost(self) -> Optional[float]: ...
    @property
    def cost_history(self) -> npt.NDArray[np.float64]:
        """(k, 2) rows (seconds, cost), one per improvement."""
    def to_svg(self) -> str: ...
    def _repr_svg_(self) -> Optional[str]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def __bool__(self) -> bool: ...

class Plannable:
    """The base class of Scene and Problem: planning with any planner by name."""

    def plan(
        self,
        planner: str = "rrt-connect",
        *,
        seed: int = 1,
        time: Optional[float] = None,
        iterations: Optional[int] = None,
        params: Optional[_Params] = None,
        goal_tolerance: Optional[float] = None,
        simplify: bool = False,
        sampler: Optional[str] = None,
    ) -> PlanResult:
        """Plans from the start to the goal (seed as `piano plan --seed`); raises what
        a Python validity function raised."""

class Scene(Plannable):
    """A scene file or an OMPL.app .cfg, ready to plan."""

    def __init__(self, path: _Path) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def space(self) -> str: ...

class Problem(Plannable):
    """The user's own problem: space "rn" (1..8 dimensions), "se2" or "se3", bounds,
    start, goal and a Python validity function."""

    def __init__(
        self,
        space: str,
        low: Sequence[float],
        high: Sequence[float],
        start: Sequence[float],
        goal: Sequence[float],
        *,
        is_valid: Optional[Callable[[Tuple[float, ...]], bool]] = None,
        is_valid_batch: Optional[Callable[[npt.NDArray[np.float64]], Any]] = None,
        goal_tolerance: float = 0.0,
        resolution: float = 0.01,
    ) -> None: ...
    @property
    def dimension(self) -> int: ...
    def check(self, states: npt.ArrayLike) -> npt.NDArray[np.bool_]: ...

class GridPath:
    """A grid search's answer."""

    @property
    def found(self) -> bool: ...
    @property
    def path(self) -> npt.NDArray[np.int64]:
        """(k, 2) cells (x, y)."""
    @property
    def length(self) -> Optional[float]: ...
    @property
    def expansions(self) -> int: ...
    @property
    def algorithm(self) -> str: ...
    def __bool__(self) -> bool: ...

class GridMap:
    """An occupancy grid (occupancy[y, x], True = blocked) for repeated searches."""

    def __init__(self, occupancy: npt.ArrayLike) -> None: ...
    @property
    def shape(self) -> Tuple[int, int]: ...
    @property
    def occupancy(self) -> npt.NDArray[np.bool_]: ...
    def search(
        self,
        start: _Cell,
        goal: _Cell,
        *,
        algorithm: str = "astar",
        connectivity: int = 8,
        weight: float = 2.0,
    ) -> GridPath: ...
    def set_cells(self, cells: Sequence[_Cell], *, blocked: bool = True) -> None: ...

class DStarLite:
    """D* Lite: a shortest path repaired after map edits."""

    def __init__(self, occupancy: npt.ArrayLike, start: _Cell, goal: _Cell) -> None: ...
    def compute(self) -> int: ...
    @property
    def cost(self) -> float: ...
    @property
    def path(self) -> npt.NDArray[np.int64]: ...
    @property
    def position(self) -> _Cell: ...
    @property
    def expansions(self) -> int: ...
    @property
    def occupancy(self) -> npt.NDArray[np.bool_]: ...
    def next_step(self) -> Optional[_Cell]: ...
    def move_to(self, cell: _Cell) -> None: ...
    def set_cells(self, cells: Sequence[_Cell], *, blocked: bool = True) -> int: ...

def load_map(path: _Path) -> npt.NDArray[np.bool_]:
    """A Moving AI .map as an occupancy array (True = blocked)."""

def navigate(
    occupancy: npt.ArrayLike, start: _Cell, goal: _Cell, *, sensor_range: int = 2
) -> Tuple[npt.NDArray[np.int64], float, bool]:
    """D* Lite navigation on an unknown map: (path, length, reached)."""

class TaskPlan:
    """A PDDL plan: ground actions in order."""

    @property
    def solved(self) -> bool: ...
    @property
    def status(self) -> str: ...
    @property
    def plan(self) -> List[str]: ...
    @property
    def cost(self) -> int: ...
    @property
    def expanded(self) -> int: ...
    @property
    def search(self) -> str: ...
    def __len__(self) -> int: ...
    def __bool__(self) -> bool: ...

def pddl_plan(
    domain: Union[_Path, str],
    problem: Union[_Path, str],
    *,
    search: str = "gbfs",
    heuristic: Optional[str] = None,
    weight: int = 5,
    time: Optional[float] = None,
    max_steps: int = 200,
    sat_encoding: str = "sequential",
) -> TaskPlan:
    """Plans a PDDL problem given as files or text."""

class MdpResult:
    """Values and greedy policy of an MDP."""

    @property
    def solver(self) -> str: ...
    @property
    def states(self) -> List[str]: ...
    @property
    def values(self) -> npt.NDArray[np.float64]: ...
    @property
    def policy(self) -> List[Optional[str]]: ...
    @property
    def discount(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def converged(self) -> bool: ...
    @property
    def residual(self) -> float: ...
    @property
    def value_error_bound(self) -> Optional[float]: ...
    @property
    def policy_loss_bound(self) -> Optional[float]: ...

def solve_mdp(
    path: _Path,
    *,
    solver: str = "vi",
    epsilon: float = 1e-6,
    iterations: Optional[int] = None,
    sweeps: int = 20,
) -> MdpResult:
    """Solves an MDP file (piano's JSON or Cassandra's text)."""

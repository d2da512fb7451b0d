"""piano: motion planning end to end, from Python.

Plan on a scene file, an OMPL.app ``.cfg`` or your own problem with a Python validity
function; search grids given as NumPy boolean arrays. Results carry NumPy arrays
(``result.path`` is ``(n, d)`` float64) and draw themselves in Jupyter.

>>> import piano
>>> r = piano.plan("fixtures/scenes/narrow_passage.scene.json", "rrt-connect", seed=3)
>>> r.solved, r.path.shape[1]
(True, 2)

The same seed gives the same path as ``piano plan --seed`` on the command line.
"""

from __future__ import annotations

from os import PathLike
from typing import Any, Optional, Tuple, Union

from . import _native
from ._native import (
    DStarLite,
    GridMap,
    GridPath,
    MdpResult,
    PlanResult,
    Plannable,
    Problem,
    Scene,
    TaskPlan,
    load_map,
    navigate,
    pddl_plan,
    planners,
    solve_mdp,
)

__version__ = _native.__version__

__all__ = [
    "DStarLite",
    "GridMap",
    "GridPath",
    "MdpResult",
    "PlanResult",
    "Plannable",
    "Problem",
    "Scene",
    "TaskPlan",
    "grid_search",
    "load",
    "load_map",
    "navigate",
    "pddl_plan",
    "plan",
    "planners",
    "solve_mdp",
]


def load(path: Union[str, PathLike]) -> Scene:
    """Reads a scene file (``*.scene.json``) or an OMPL.app ``.cfg``.

    Raises FileNotFoundError for a missing file and ValueError (naming the file, line
    and field) for one that is not a valid problem.
    """
    return Scene(path)


def plan(path: Union[str, PathLike], planner: str = "rrt-connect", **kwargs: Any) -> PlanResult:
    """Loads a problem file and plans it: ``load(path).plan(planner, **kwargs)``.

    Keyword arguments: ``seed`` (default 1), ``time`` (seconds), ``iterations``,
    ``params`` (dict of the planner's parameters by OMPL name), ``goal_tolerance``,
    ``simplify``, ``sampler``. See ``Plannable.plan`` (Scene's and Problem's).
    """
    return Scene(path).plan(planner, **kwargs)


def grid_search(
    occupancy: Any,
    start: Tuple[int, int],
    goal: Tuple[int, int],
    *,
    algorithm: str = "astar",
    connectivity: int = 8,
    weight: float = 2.0,
) -> GridPath:
    """Shortest path on a boolean occupancy array (``occupancy[y, x]``, True = blocked)
    from cell ``start`` to ``goal`` (``(x, y)`` pairs).

    For many queries on one map build a ``GridMap`` once and call its ``search``.
    """
    import numpy as np

    grid = GridMap(np.ascontiguousarray(occupancy, dtype=bool))
    return grid.search(start, goal, algorithm=algorithm, connectivity=connectivity, weight=weight)

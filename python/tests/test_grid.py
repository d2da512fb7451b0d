"""Grid search on NumPy occupancy arrays: optimal lengths of the Moving AI scenarios, the
CLI's answers, D* Lite after map edits, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

import piano
from conftest import FIXTURES

MAPS = FIXTURES / "movingai"


def scenarios(name: str):
    """(start, goal, optimal length, its rounding) rows of a .scen file (Moving AI's
    published optima, printed with a few decimals; `piano grid` accepts 1e-4 or that precision)."""
    rows = []
    for line in filter(None, (MAPS / name).read_text().splitlines()[1:]):
        f = line.split("\t")
        decimals = len(f[8].partition(".")[2])
        rows.append(((int(f[4]), int(f[5])), (int(f[6]), int(f[7])), float(f[8]), max(1e-4, 10.0 ** -decimals)))
    return rows


def test_load_map_gives_a_boolean_array_indexed_y_x():
    occ = piano.load_map(MAPS / "arena.map")
    assert occ.dtype == np.bool_ and occ.shape == (49, 49)
    text = (MAPS / "arena.map").read_text().splitlines()
    rows = text[text.index("map") + 1:]
    for y in (0, 10, 30):
        for x in (0, 7, 25):
            assert occ[y, x] == (rows[y][x] not in ".G")


@pytest.mark.parametrize("algorithm", ["astar", "jps", "dijkstra"])
@pytest.mark.parametrize("name", ["arena.map", "den312d.map"])
def test_the_scenarios_optimal_lengths(name, algorithm):
    grid = piano.GridMap(piano.load_map(MAPS / name))
    for start, goal, optimal, tol in scenarios(name + ".scen"):
        r = grid.search(start, goal, algorithm=algorithm)
        assert r.found
        assert abs(r.length - optimal) <= tol, (start, goal)


def test_paths_step_between_free_neighbours_without_cutting_corners():
    occ = piano.load_map(MAPS / "den312d.map")
    grid = piano.GridMap(occ)
    for start, goal, _, _ in scenarios("den312d.map.scen")[-20:]:
        p = grid.search(start, goal).path
        assert p.dtype == np.int64 and p.shape[1] == 2
        assert tuple(p[0]) == start and tuple(p[-1]) == goal
        assert not occ[p[:, 1], p[:, 0]].any()
        steps = np.diff(p, axis=0)
        assert (np.abs(steps).max(axis=1) == 1).all()
        for (x, y), (dx, dy) in zip(p[:-1], steps):
            if dx and dy:
                assert not occ[y, x + dx] and not occ[y + dy, x]
        length = sum(math.sqrt(2) if dx and dy else 1 for dx, dy in steps)
        assert math.isclose(length, grid.search(start, goal).length, rel_tol=1e-12)


def test_the_cli_finds_the_same_lengths_and_expansions(cli):
    for algorithm in ["astar", "jps"]:
        expected = cli("grid", str(MAPS / "arena2.map"), "--scen", str(MAPS / "arena2.map.scen"),
                       "--algo", algorithm)
        grid = piano.GridMap(piano.load_map(MAPS / "arena2.map"))
        for row in expected["results"]:
            r = grid.search(tuple(row["start"]), tuple(row["goal"]), algorithm=algorithm)
            assert r.length == row["length"] and r.expansions == row["expansions"]


def test_a_hand_made_array_four_and_eight_connected():
    occ = np.zeros((5, 7), dtype=bool)
    occ[0:4, 3] = True  # a wall in column x = 3 with a gap at the bottom row y = 4
    r8 = piano.grid_search(occ, (0, 0), (6, 0))
    r4 = piano.grid_search(occ, (0, 0), (6, 0), connectivity=4)
    bfs = piano.grid_search(occ, (0, 0), (6, 0), algorithm="bfs", connectivity=4)
    assert r4.length == 14 and bfs.length == 14
    # Into the gap (3, 4) and out of it only straight (no corner cutting past the wall):
    # (0, 0) -> (2, 4) is 2 diagonal + 2 straight steps, then 2 straight, then back up.
    assert math.isclose(r8.length, 6 + 4 * math.sqrt(2), rel_tol=1e-12)
    closed = occ.copy()
    closed[4, 3] = True
    unreachable = piano.grid_search(closed, (0, 0), (6, 0))
    assert not unreachable.found and unreachable.length is None and len(unreachable.path) == 0


def test_weighted_astar_is_within_its_bound():
    grid = piano.GridMap(piano.load_map(MAPS / "ht_chantry.map"))
    for start, goal, optimal, tol in scenarios("ht_chantry.map.scen")[::50]:
        r = grid.search(start, goal, algorithm="wastar", weight=3.0)
        assert optimal - tol <= r.length <= 3.0 * (optimal + tol)


def test_dstar_lite_repairs_its_path_after_edits():
    occ = piano.load_map(MAPS / "arena.map")
    start, goal, optimal, tol = scenarios("arena.map.scen")[-1]
    d = piano.DStarLite(occ, start, goal)
    first = d.compute()
    assert first > 0 and abs(d.cost - optimal) <= tol
    path = d.path
    assert tuple(path[0]) == start and tuple(path[-1]) == goal
    # Block the middle of the planned path and repair; the new cost is A*'s on the
    # edited map, found with fewer expansions than the first search.
    middle = [tuple(c) for c in path[len(path) // 2 - 1: len(path) // 2 + 2]]
    assert d.set_cells(middle, blocked=True) == len(middle)
    repair = d.compute()
    edited = occ.copy()
    for x, y in middle:
        edited[y, x] = True
    assert abs(d.cost - piano.grid_search(edited, start, goal).length) < 1e-9
    assert repair < first
    assert not edited[d.path[:, 1], d.path[:, 0]].any()
    step = d.next_step()
    d.move_to(step)
    assert d.position == step


def test_navigate_reaches_the_goal():
    occ = piano.load_map(MAPS / "arena.map")
    start, goal, optimal, tol = scenarios("arena.map.scen")[-1]
    path, length, reached = piano.navigate(occ, start, goal, sensor_range=3)
    assert reached and length >= optimal - tol
    assert tuple(path[0]) == start and tuple(path[-1]) == goal


@pytest.mark.parametrize(
    "occupancy,start,goal,kwargs,needle",
    [
        (np.zeros((4, 4), bool), (0, 0), (9, 0), {}, "outside"),
        (np.eye(4, dtype=bool), (0, 0), (3, 0), {}, "blocked"),
        (np.zeros((4, 4), bool), (0, 0), (3, 3), {"algorithm": "dfs"}, "algorithm"),
        (np.zeros((4, 4), bool), (0, 0), (3, 3), {"connectivity": 6}, "connectivity"),
        (np.zeros((4, 4), bool), (0, 0), (3, 3), {"algorithm": "jps", "connectivity": 4}, "jps"),
        (np.zeros((4, 4), bool), (0, 0), (3, 3), {"algorithm": "wastar", "weight": 0.5}, "weight"),
        (np.zeros(4, bool), (0, 0), (3, 3), {}, "2-D"),
        (np.zeros((0, 4), bool), (0, 0), (3, 3), {}, "no cells"),
    ],
)
def test_bad_grid_input_raises_value_errors(occupancy, start, goal, kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        piano.grid_search(occupancy, start, goal, **kwargs)


def test_a_broken_map_file_names_its_line(tmp_path):
    bad = tmp_path / "bad.map"
    bad.write_text("type octile\nheight 2\nwidth 2\nmap\n..\n.\n")
    with pytest.raises(ValueError, match=r"bad\.map:6: row 1"):
        piano.load_map(bad)
    with pytest.raises(FileNotFoundError):
        piano.load_map(tmp_path / "none.map")

"""Planning on scene files and OMPL.app problems: results, pictures, bad input, and the
same answers as `piano plan --json` for the same seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

import piano
from conftest import FIXTURES, SHARED, needs_shared

SCENES = FIXTURES / "scenes"
NARROW = SCENES / "narrow_passage.scene.json"


def test_the_registry_lists_the_planners():
    names = [name for name, _ in piano.planners()]
    for expected in ["rrt-connect", "prm", "rrt-star", "bit-star", "fmt-star"]:
        assert expected in names
    assert all(doc for _, doc in piano.planners())


def test_a_solved_path_is_an_array_from_start_to_goal():
    r = piano.plan(NARROW, "rrt-connect", seed=3, iterations=20000)
    assert r.solved and bool(r)
    assert r.status == "exact_solution"
    assert isinstance(r.path, np.ndarray) and r.path.dtype == np.float64
    assert r.path.ndim == 2 and r.path.shape[1] == 2
    np.testing.assert_array_equal(r.path[0], [1.0, 5.0])
    assert np.linalg.norm(r.path[-1] - [9.0, 5.0]) <= 1e-9
    # The length is the sum of the segments (R^2's metric is Euclidean).
    segments = np.linalg.norm(np.diff(r.path, axis=0), axis=1).sum()
    assert math.isclose(r.length, segments, rel_tol=1e-12)
    # The wall at x in [4.7, 5.3] has its gap for y in [6.2, 6.7]: the disc of radius
    # 0.2 must cross it there, so some state lies right of the wall and one left.
    assert (r.path[:, 0] < 4.5).any() and (r.path[:, 0] > 5.5).any()
    assert r.collision_checks > 0 and r.iterations > 0 and r.graph_states >= len(r.path)


@pytest.mark.parametrize(
    "scene,planner,extra",
    [
        ("narrow_passage.scene.json", "rrt-connect", []),
        ("narrow_passage.scene.json", "prm", []),
        ("piano_movers.scene.json", "rrt-connect", []),
        ("two_link_arm.scene.json", "rrt", []),
        ("point_maze.scene.json", "rrt-star", ["--param", "range=1.5"]),
    ],
)
def test_the_same_seed_gives_the_cli_s_answer(cli, scene, planner, extra):
    params = {}
    for flag, kv in zip(extra[::2], extra[1::2]):
        assert flag == "--param"
        k, v = kv.split("=")
        params[k] = v
    expected = cli(
        "plan", str(SCENES / scene), "--planner", planner, "--seed", "7", "--iterations", "3000", *extra
    )
    r = piano.plan(SCENES / scene, planner, seed=7, iterations=3000, params=params)
    got = r.to_dict()
    for key in ["solved", "status", "stopped_by", "planner", "problem", "space", "length",
                "collision_checks", "motion_checks", "iterations", "graph_states", "seed", "path"]:
        assert got[key] == expected[key], key
    # Costs are the same numbers; the times of the improvements are not.
    assert [c for _, c in got["cost_history"]] == [c for _, c in expected["cost_history"]]


def test_seeds_fix_the_result_and_differ_from_each_other():
    a = piano.plan(NARROW, "rrt", seed=11, iterations=5000)
    b = piano.plan(NARROW, "rrt", seed=11, iterations=5000)
    c = piano.plan(NARROW, "rrt", seed=12, iterations=5000)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.path.shape != c.path.shape or not np.array_equal(a.path, c.path)


def test_an_optimising_planner_reports_a_falling_cost_history():
    r = piano.plan(SCENES / "point_maze.scene.json", "rrt-star", seed=2, iterations=4000)
    assert r.solved
    h = r.cost_history
    assert h.ndim == 2 and h.shape[1] == 2 and len(h) >= 1
    assert (np.diff(h[:, 1]) < 0).all() and (np.diff(h[:, 0]) >= 0).all()
    assert math.isclose(h[-1, 1], r.best_cost)
    assert r.best_cost <= r.length + 1e-9


def test_parameters_and_simplification():
    r = piano.plan(NARROW, "rrt-connect", seed=3, iterations=20000, params={"range": 0.5}, simplify=True)
    assert r.solved
    steps = np.linalg.norm(np.diff(r.path, axis=0), axis=1)
    assert steps.max() <= 0.5 + 1e-9
    assert r.simplified_path is not None and r.simplified_length <= r.length + 1e-9


def test_a_result_draws_itself():
    r = piano.plan(SCENES / "piano_movers.scene.json", seed=1, iterations=20000)
    svg = r.to_svg()
    assert svg.lstrip().startswith("<svg") and svg.rstrip().endswith("</svg>")
    assert r._repr_svg_() == svg
    assert "piano" in repr(r) or "PlanResult" in repr(r)


def test_scene_objects_can_be_planned_again():
    scene = piano.load(SCENES / "two_link_arm.scene.json")
    assert scene.name == "two-link arm" and scene.space == "Tn"
    a = scene.plan("rrt-connect", seed=4, iterations=5000)
    b = scene.plan("rrt-connect", seed=4, iterations=5000)
    assert a.solved and np.array_equal(a.path, b.path)
    # A 2-link arm: two joint angles, wrapped into [-pi, pi).
    assert a.path.shape[1] == 2 and (np.abs(a.path) <= math.pi + 1e-12).all()


def test_a_problem_without_a_path_is_not_solved():
    r = piano.plan(SCENES / "unsolvable" / "enclosed_goal.scene.json", "rrt-connect", iterations=2000)
    assert not r.solved and not r
    assert r.length is None or r.status != "exact_solution"
    assert r.path.shape[0] == 0 or r.status == "approximate_solution"
    # The CLI's vocabulary: the status names the limit that stopped the run.
    if r.status != "approximate_solution":
        assert r.status == r.stopped_by == "iteration_limit"


@pytest.mark.parametrize(
    "kwargs,needle",
    [
        ({"planner": "no-such-planner"}, "no-such-planner"),
        ({"params": {"not_a_parameter": 1}}, "not_a_parameter"),
        ({"params": {"range": -1}}, "range"),
        ({"iterations": 0}, "iterations"),
        ({"time": -1.0}, "time"),
        ({"goal_tolerance": float("nan")}, "goal_tolerance"),
        ({"planner": "rrt", "sampler": "gaussian"}, "sampler"),
    ],
)
def test_bad_arguments_raise_value_errors_naming_them(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        piano.plan(NARROW, **{"iterations": 10, **kwargs})


def test_bad_files_raise_errors_naming_file_and_line(tmp_path):
    with pytest.raises(FileNotFoundError):
        piano.load(tmp_path / "missing.scene.json")
    bad = tmp_path / "bad.scene.json"
    bad.write_text('{\n  "name": "x",\n  "space": "R2",\n  "bounds": 5\n}\n')
    with pytest.raises(ValueError, match=r"bad\.scene\.json.*(line|bounds)"):
        piano.load(bad)
    broken = tmp_path / "broken.scene.json"
    broken.write_text('{\n  "name": "x",\n  "space": \n')
    with pytest.raises(ValueError, match=r"broken\.scene\.json.*line 4"):
        piano.load(broken)


def test_a_start_in_collision_is_bad_input(tmp_path):
    scene = NARROW.read_text().replace('"start": [1.0, 5.0]', '"start": [5.0, 2.0]')
    path = tmp_path / "start_in_wall.scene.json"
    path.write_text(scene)
    with pytest.raises(ValueError, match="start"):
        piano.plan(path, iterations=100)


@needs_shared("omplapp")
def test_an_omplapp_cfg_plans_like_the_cli(cli):
    cfg = SHARED / "omplapp" / "2D" / "Maze_planar.cfg"
    expected = cli("plan", str(cfg), "--seed", "5", "--iterations", "20000")
    r = piano.plan(cfg, "rrt-connect", seed=5, iterations=20000)
    got = r.to_dict()
    for key in ["solved", "length", "collision_checks", "iterations", "path"]:
        assert got[key] == expected[key], key
    assert r.path.shape[1] == 3

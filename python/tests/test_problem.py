"""The user's own problem: a space, bounds and a Python validity function (per state or
batched), as with OMPL's Python bindings."""

from __future__ import annotations

import math

import numpy as np
import pytest

import piano

# A square obstacle [4, 6] x [0, 8] in a 10 x 10 box: paths must pass above y = 8.
def free(q) -> bool:
    return not (4.0 <= q[0] <= 6.0 and q[1] <= 8.0)


def free_batch(qs: np.ndarray) -> np.ndarray:
    return ~((qs[:, 0] >= 4.0) & (qs[:, 0] <= 6.0) & (qs[:, 1] <= 8.0))


def r2(**kw) -> piano.Problem:
    return piano.Problem("rn", [0, 0], [10, 10], [1, 1], [9, 1], **kw)


def densely_valid(path: np.ndarray, margin: float = 0.15, step: float = 1e-3) -> bool:
    """Every state along the path's segments, every `step`, is outside the obstacle shrunk
    by `margin`: motions are checked at discrete states (every 1% of the extent, 0.14 here),
    so a segment may clip a corner of the obstacle by less than that."""
    def deep(q):
        return 4.0 + margin <= q[0] <= 6.0 - margin and q[1] <= 8.0 - margin
    for a, b in zip(path[:-1], path[1:]):
        n = max(2, int(np.linalg.norm(b - a) / step) + 1)
        for t in np.linspace(0.0, 1.0, n):
            if deep(a + t * (b - a)):
                return False
    return True


def test_a_python_validity_function_steers_the_path():
    r = r2(is_valid=free).plan("rrt-connect", seed=1, iterations=20000)
    assert r.solved and r.path.shape[1] == 2
    np.testing.assert_allclose(r.path[0], [1, 1])
    np.testing.assert_allclose(r.path[-1], [9, 1])
    assert all(free(q) for q in r.path)
    # Motions are checked every 1% of the extent (0.14 here) and the wall is 2 wide.
    assert (r.path[:, 1] > 8.0).any()
    assert densely_valid(r.path)
    assert r.length >= 2 * math.hypot(3.0, 7.0) - 1e-9  # around the corner (4, 8) .. (6, 8)


def test_the_batched_function_decides_whole_motions_with_fewer_calls():
    calls = {"single": 0, "batch": 0}

    def single(q):
        calls["single"] += 1
        return free(q)

    def batch(qs):
        calls["batch"] += 1
        return free_batch(qs)

    a = r2(is_valid=single).plan("rrt-connect", seed=2, iterations=20000)
    single_calls = calls["single"]
    calls["single"] = 0
    b = r2(is_valid=single, is_valid_batch=batch).plan("rrt-connect", seed=2, iterations=20000)
    assert a.solved and b.solved
    assert densely_valid(b.path)
    assert calls["single"] + calls["batch"] < single_calls
    assert calls["batch"] > 0
    # The batched run checks the same states, so it finds the same path.
    np.testing.assert_array_equal(a.path, b.path)


def test_a_batch_function_alone_suffices():
    r = r2(is_valid_batch=free_batch).plan("prm", seed=3, time=5.0, iterations=3000)
    assert r.solved and densely_valid(r.path)


def test_same_seed_same_path_and_check():
    p = r2(is_valid=free)
    a = p.plan("rrt", seed=9, iterations=20000)
    b = p.plan("rrt", seed=9, iterations=20000)
    np.testing.assert_array_equal(a.path, b.path)
    ok = p.check(np.array([[1.0, 1.0], [5.0, 5.0], [5.0, 9.0], [11.0, 1.0]]))
    assert ok.tolist() == [True, False, True, False]


def test_se2_with_a_python_function():
    def car_free(q):
        x, y, theta = q
        # The wall again, for the reference point and a point 0.5 ahead of it.
        return free((x, y)) and free((x + 0.5 * math.cos(theta), y + 0.5 * math.sin(theta)))

    p = piano.Problem("se2", [0, 0], [10, 10], [1, 1, 0.0], [9, 1, math.pi / 2], is_valid=car_free)
    r = p.plan("rrt-connect", seed=1, iterations=20000)
    assert r.solved and r.path.shape[1] == 3
    assert all(car_free(q) for q in r.path)
    assert (np.abs(r.path[:, 2]) <= math.pi + 1e-12).all()
    assert r.to_svg().lstrip().startswith("<svg")


def test_se3_and_higher_dimensions():
    p = piano.Problem("se3", [0, 0, 0], [1, 1, 1], [0.1, 0.1, 0.1, 0, 0, 0, 1],
                      [0.9, 0.9, 0.9, 0, 0, 1, 0], is_valid=lambda q: True)
    r = p.plan("rrt-connect", seed=1, iterations=1000)
    assert r.solved and r.path.shape[1] == 7
    np.testing.assert_allclose(np.linalg.norm(r.path[:, 3:], axis=1), 1.0)
    # A 7-D box with a slab in the middle that leaves a hole around the origin.
    def slab(q):
        return abs(q[0]) > 0.1 or np.linalg.norm(q[1:]) < 0.5
    p7 = piano.Problem("rn", [-1] * 7, [1] * 7, [-0.9] + [0] * 6, [0.9] + [0] * 6, is_valid=slab)
    r7 = p7.plan("rrt-connect", seed=1, iterations=20000)
    assert r7.solved and r7.path.shape[1] == 7 and all(slab(q) for q in r7.path)


def test_an_exception_in_the_callback_is_raised_not_swallowed():
    def broken(q):
        if q[0] > 5:
            raise ZeroDivisionError("deliberate")
        return True

    with pytest.raises(ZeroDivisionError, match="deliberate"):
        r2(is_valid=broken).plan("rrt-connect", seed=1, iterations=20000)

    def wrong_shape(qs):
        return np.ones((len(qs), 3))[:, :, None] + "x"  # a TypeError in NumPy

    with pytest.raises(TypeError):
        r2(is_valid_batch=wrong_shape).plan(seed=1, iterations=100)


@pytest.mark.parametrize(
    "args,kwargs,needle",
    [
        (("rn", [0, 0], [10], [1, 1], [9, 1]), {}, "high"),
        (("rn", [0, 0], [10, 10], [1, 1, 1], [9, 1]), {}, "start"),
        (("rn", [0, 0], [10, 10], [1, 1], [9, float("nan")]), {}, "goal"),
        (("rn", [0, 10], [10, 0], [1, 1], [9, 1]), {}, "low"),
        (("rn", [0] * 9, [1] * 9, [0.5] * 9, [0.5] * 9), {}, "dimensions"),
        (("se4", [0, 0], [1, 1], [0, 0], [1, 1]), {}, "se4"),
        (("rn", [0, 0], [10, 10], [1, 1], [9, 1]), {"is_valid": 3}, "callable"),
        (("rn", [0, 0], [10, 10], [1, 1], [9, 1]), {"resolution": 0}, "resolution"),
    ],
)
def test_bad_problems_raise_value_errors_naming_the_field(args, kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        piano.Problem(*args, **kwargs)


def test_endpoints_in_collision_or_out_of_bounds_are_bad_input():
    with pytest.raises(ValueError, match="start.*collision"):
        piano.Problem("rn", [0, 0], [10, 10], [5, 5], [9, 1], is_valid=free).plan(iterations=10)
    with pytest.raises(ValueError, match="goal.*outside"):
        piano.Problem("rn", [0, 0], [10, 10], [1, 1], [11, 1], is_valid=free).plan(iterations=10)


def test_plan_s_goal_tolerance_replaces_the_problem_s():
    # The goal (9, 1) itself is free; a tolerance of 3 lets a path stop at the goal
    # region's edge, which (from the start's side) lies left of the goal.
    p = r2(is_valid=free)
    exact = p.plan("rrt-connect", seed=2, iterations=5000)
    loose = p.plan("rrt", seed=2, iterations=5000, goal_tolerance=3.0)
    assert exact.solved and np.allclose(exact.path[-1], [9, 1])
    assert loose.solved and np.linalg.norm(loose.path[-1] - [9, 1]) <= 3.0 + 1e-9
    assert not np.allclose(loose.path[-1], [9, 1])
    with pytest.raises(ValueError, match="goal_tolerance"):
        p.plan(goal_tolerance=-1.0)

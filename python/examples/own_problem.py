"""Module 'configuration spaces': your own problem, a point among circles in pure
Python, planned per state and with a batched (NumPy) validity function."""

import numpy as np

import piano

CIRCLES = np.array([[3.0, 3.0, 1.5], [6.0, 6.5, 2.0], [7.5, 2.5, 1.0]])


def is_valid(q):
    return all((q[0] - x) ** 2 + (q[1] - y) ** 2 > r * r for x, y, r in CIRCLES)


def is_valid_batch(qs):
    d2 = ((qs[:, None, :] - CIRCLES[None, :, :2]) ** 2).sum(axis=2)
    return (d2 > CIRCLES[:, 2] ** 2).all(axis=1)


for kw in [dict(is_valid=is_valid), dict(is_valid_batch=is_valid_batch)]:
    p = piano.Problem("rn", [0, 0], [10, 10], [0.5, 0.5], [9.5, 9.5], **kw)
    r = p.plan("rrt-connect", seed=1, iterations=20000, simplify=True)
    assert r.solved and all(is_valid(q) for q in r.path)
    print(list(kw)[0], "length", round(r.length, 3), "checks", r.collision_checks)

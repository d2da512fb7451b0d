"""Side by side: piano's Python-callback path against OMPL's Python bindings on the same
problems with the same pure-Python validity function, and grid A* against PyPI's
`pathfinding` and networkx. Not part of the package or its tests: run it by hand in a
virtual environment that has piano, ompl, pathfinding and networkx
(`pip install ./python ompl pathfinding networkx`), from the repository root:

    python python/bench/side_by_side.py [--seeds 20] [--skip-ompl] [--skip-grid]

It prints Markdown tables of medians (time to solution over the seeds, per-call costs).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import piano

# Polygon obstacles in a 10 x 10 box (the same for every library).
POLYGONS = [
    [(2.0, 0.0), (3.0, 0.0), (3.0, 7.0), (2.0, 7.0)],
    [(5.0, 3.0), (6.0, 3.0), (6.0, 10.0), (5.0, 10.0)],
    [(7.5, 1.0), (9.0, 2.5), (8.0, 5.5), (7.0, 3.0)],
]
START2, GOAL2 = (1.0, 1.0), (9.0, 9.0)


def inside(x: float, y: float, poly) -> bool:
    """Ray casting: whether (x, y) is inside the polygon."""
    c = False
    n = len(poly)
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < (x2 - x1) * (y - y1) / (y2 - y1) + x1:
            c = not c
    return c


def free_point(x: float, y: float) -> bool:
    return not any(inside(x, y, p) for p in POLYGONS)


# SE(2): a 0.6 x 0.3 rectangle, checked at its centre and corners.
CORNERS = [(0.0, 0.0), (0.3, 0.15), (0.3, -0.15), (-0.3, 0.15), (-0.3, -0.15)]


def free_pose(x: float, y: float, yaw: float) -> bool:
    c, s = math.cos(yaw), math.sin(yaw)
    return all(free_point(x + c * u - s * v, y + s * u + c * v) for u, v in CORNERS)


# The same geometry on NumPy arrays, for piano's batched form (every interior state of a
# motion in one call): ray casting over all points and edges at once.
EDGES = [(np.array(p), np.roll(np.array(p), -1, axis=0)) for p in POLYGONS]


def free_points(xs, ys) -> bool:
    """Whether all points (xs[i], ys[i]) are outside every polygon."""
    for a, b in EDGES:
        x1, y1, x2, y2 = a[:, 0, None], a[:, 1, None], b[:, 0, None], b[:, 1, None]
        crosses = (y1 > ys) != (y2 > ys)
        with np.errstate(divide="ignore", invalid="ignore"):
            left = xs < (x2 - x1) * (ys - y1) / (y2 - y1) + x1
        if (np.count_nonzero(crosses & left, axis=0) % 2).any():
            return False
    return True


CORNER_U = np.array([u for u, _ in CORNERS])
CORNER_V = np.array([v for _, v in CORNERS])


def free_poses(q) -> bool:
    """Whether all poses (rows x, y, yaw) are free: their corners as one point set."""
    x, y, yaw = q[:, 0, None], q[:, 1, None], q[:, 2, None]
    c, s = np.cos(yaw), np.sin(yaw)
    return free_points((x + c * CORNER_U - s * CORNER_V).ravel(), (y + s * CORNER_U + c * CORNER_V).ravel())


def piano_run(space, planner, seed, batched=False):
    if space == "R2":
        p = piano.Problem("rn", [0, 0], [10, 10], START2, GOAL2, is_valid=lambda q: free_point(q[0], q[1]),
                          is_valid_batch=(lambda q: free_points(q[:, 0], q[:, 1])) if batched else None)
    else:
        p = piano.Problem("se2", [0, 0], [10, 10], (*START2, 0.0), (*GOAL2, 0.0),
                          is_valid=lambda q: free_pose(q[0], q[1], q[2]),
                          is_valid_batch=free_poses if batched else None)
    t = time.perf_counter()
    r = p.plan(planner, seed=seed, time=30.0)
    return time.perf_counter() - t, r.solved, r.collision_checks


def ompl_run(space, planner, seed):
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    # OMPL takes a seed only before its first random draw in a process, so only the first
    # run is seeded (it says so at LOG_ERROR, silenced here); medians do not need seeds.
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed)
    ou.setLogLevel(ou.LOG_WARN)
    if space == "R2":
        sp = ob.RealVectorStateSpace(2)
    else:
        sp = ob.SE2StateSpace()
    b = ob.RealVectorBounds(2)
    b.setLow(0.0)
    b.setHigh(10.0)
    sp.setBounds(b)
    ss = og.SimpleSetup(sp)
    checks = [0]
    if space == "R2":
        def valid(s):
            checks[0] += 1
            return free_point(s[0], s[1])
    else:
        def valid(s):
            checks[0] += 1
            return free_pose(s.getX(), s.getY(), s.getYaw())
    ss.setStateValidityChecker(valid)
    start, goal = sp.allocState(), sp.allocState()
    if space == "R2":
        start[0], start[1] = START2
        goal[0], goal[1] = GOAL2
    else:
        start.setXY(*START2)
        start.setYaw(0.0)
        goal.setXY(*GOAL2)
        goal.setYaw(0.0)
    ss.setStartAndGoalStates(start, goal)
    si = ss.getSpaceInformation()
    ss.setPlanner(og.RRTConnect(si) if planner == "rrt-connect" else og.PRM(si))
    t = time.perf_counter()
    solved = ss.solve(30.0)
    return time.perf_counter() - t, bool(solved) and ss.haveExactSolutionPath(), checks[0]


def callbacks(seeds: int, skip_ompl: bool):
    print("| space | planner | piano's function | piano median s | OMPL median s | OMPL / piano | piano checks | OMPL checks | solved piano/OMPL |")
    print("|---|---|---|---|---|---|---|---|---|")
    for space in ["R2", "SE2"]:
        for planner in ["rrt-connect", "prm"]:
            # Interleaved per seed, so that a change of the machine's load hits all sides.
            pr, pb, orr = [], [], []
            for s in range(1, seeds + 1):
                pr.append(piano_run(space, planner, s))
                pb.append(piano_run(space, planner, s, batched=True))
                if not skip_ompl:
                    orr.append(ompl_run(space, planner, s))
            om = statistics.median(t for t, _, _ in orr) if orr else None
            oc = statistics.median(c for _, _, c in orr) if orr else None
            for how, runs in [("per state", pr), ("batched", pb)]:
                pm = statistics.median(t for t, _, _ in runs)
                pc = statistics.median(c for _, _, c in runs)
                if orr:
                    print(f"| {space} | {planner} | {how} | {pm:.4f} | {om:.4f} | {om / pm:.2f} | {pc:.0f} | {oc:.0f} | "
                          f"{sum(s for _, s, _ in runs)}/{sum(s for _, s, _ in orr)} |")
                else:
                    print(f"| {space} | {planner} | {how} | {pm:.4f} | – | – | {pc:.0f} | – | {sum(s for _, s, _ in runs)}/– |")


def overhead(runs: int = 9):
    """Per-call cost of a Python validity function while piano plans: RRT without goal
    bias in an empty box (it runs all its iterations: an exact goal is never sampled) with
    `lambda q: True` against the same run without a function (the same seed makes the same
    checks), and the same call in a plain Python loop."""
    f = lambda q: True  # noqa: E731
    args = ("rn", [0, 0], [1, 1], [0.1, 0.1], [0.9, 0.9])
    opts = dict(seed=1, iterations=20_000, params={"goal_bias": 0.0})
    with_f, without = [], []
    for _ in range(runs):
        r = piano.Problem(*args, is_valid=f).plan("rrt", **opts)
        with_f.append(r.time_s / r.collision_checks)
        r0 = piano.Problem(*args).plan("rrt", **opts)
        assert r0.collision_checks == r.collision_checks
        without.append(r0.time_s / r0.collision_checks)
    through = statistics.median(with_f) - statistics.median(without)
    qs = [tuple(q) for q in np.random.default_rng(1).random((200_000, 2))]
    t = time.perf_counter()
    for q in qs:
        f(q)
    loop = (time.perf_counter() - t) / len(qs)
    print(f"\nper call while planning ({r.collision_checks} checks a run, medians of {runs}): "
          f"piano -> Python {through * 1e6:.2f} us, plain Python loop {loop * 1e6:.2f} us")


def grids():
    import networkx as nx
    from pathfinding.core.diagonal_movement import DiagonalMovement
    from pathfinding.core.grid import Grid as PfGrid
    from pathfinding.finder.a_star import AStarFinder

    print("\n| map | queries | piano A* median ms | pathfinding median ms | networkx median ms | pathfinding / piano | networkx / piano |")
    print("|---|---|---|---|---|---|---|")
    for name in ["arena2.map", "den312d.map"]:
        occ = piano.load_map(f"fixtures/movingai/{name}")
        rows = [l.split("\t") for l in open(f"fixtures/movingai/{name}.scen").read().splitlines()[1:] if l]
        queries = [((int(r[4]), int(r[5])), (int(r[6]), int(r[7])), float(r[8])) for r in rows][-30:]
        gm = piano.GridMap(occ)
        tp, tf, tn = [], [], []
        h, w = occ.shape
        g = nx.Graph()
        for y in range(h):
            for x in range(w):
                if occ[y, x]:
                    continue
                for dx, dy in [(1, 0), (0, 1), (1, 1), (-1, 1)]:
                    X, Y = x + dx, y + dy
                    if 0 <= X < w and 0 <= Y < h and not occ[Y, X]:
                        if dx and dy and (occ[y, X] or occ[Y, x]):
                            continue
                        g.add_edge((x, y), (X, Y), weight=math.sqrt(2) if dx and dy else 1.0)
        for s, t, opt in queries:
            a = time.perf_counter(); r = gm.search(s, t); tp.append(time.perf_counter() - a)
            assert abs(r.length - opt) < 1e-3  # the .scen optima are printed with 3 to 8 decimals
            matrix = (~occ).astype(int).tolist()
            pg = PfGrid(matrix=matrix)
            a = time.perf_counter()
            AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle).find_path(
                pg.node(*s), pg.node(*t), pg)
            tf.append(time.perf_counter() - a)
            oct_h = lambda u, v: max(abs(u[0] - v[0]), abs(u[1] - v[1])) + (math.sqrt(2) - 1) * min(abs(u[0] - v[0]), abs(u[1] - v[1]))  # noqa: E731
            a = time.perf_counter()
            nx.astar_path_length(g, s, t, heuristic=oct_h, weight="weight")
            tn.append(time.perf_counter() - a)
        mp, mf, mn = (statistics.median(v) * 1e3 for v in (tp, tf, tn))
        print(f"| {name} | {len(queries)} | {mp:.3f} | {mf:.3f} | {mn:.3f} | {mf / mp:.0f} | {mn / mp:.0f} |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--skip-ompl", action="store_true")
    ap.add_argument("--skip-grid", action="store_true")
    a = ap.parse_args()
    callbacks(a.seeds, a.skip_ompl)
    overhead()
    if not a.skip_grid:
        grids()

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


def piano_run(space, planner, seed):
    if space == "R2":
        p = piano.Problem("rn", [0, 0], [10, 10], START2, GOAL2, is_valid=lambda q: free_point(q[0], q[1]))
    else:
        p = piano.Problem("se2", [0, 0], [10, 10], (*START2, 0.0), (*GOAL2, 0.0),
                          is_valid=lambda q: free_pose(q[0], q[1], q[2]))
    t = time.perf_counter()
    r = p.plan(planner, seed=seed, time=30.0)
    return time.perf_counter() - t, r.solved, r.collision_checks


def ompl_run(space, planner, seed):
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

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
    print("| space | planner | piano median s | OMPL median s | OMPL / piano | piano checks | OMPL checks | solved piano/OMPL |")
    print("|---|---|---|---|---|---|---|---|")
    for space in ["R2", "SE2"]:
        for planner in ["rrt-connect", "prm"]:
            pr = [piano_run(space, planner, s) for s in range(1, seeds + 1)]
            orr = [] if skip_ompl else [ompl_run(space, planner, s) for s in range(1, seeds + 1)]
            pm = statistics.median(t for t, _, _ in pr)
            pc = statistics.median(c for _, _, c in pr)
            if orr:
                om = statistics.median(t for t, _, _ in orr)
                oc = statistics.median(c for _, _, c in orr)
                print(f"| {space} | {planner} | {pm:.4f} | {om:.4f} | {om / pm:.2f} | {pc:.0f} | {oc:.0f} | "
                      f"{sum(s for _, s, _ in pr)}/{sum(s for _, s, _ in orr)} |")
            else:
                print(f"| {space} | {planner} | {pm:.4f} | – | – | {pc:.0f} | – | {sum(s for _, s, _ in pr)}/– |")


def overhead(n: int = 200_000):
    """Per-call cost of a trivial validity function, through piano and in a Python loop."""
    f = lambda q: True  # noqa: E731
    p = piano.Problem("rn", [0, 0], [1, 1], [0, 0], [1, 1], is_valid=f)
    qs = np.random.default_rng(1).random((n, 2))
    t = time.perf_counter()
    p.check(qs)
    through = (time.perf_counter() - t) / n
    rows = [q for q in qs]
    t = time.perf_counter()
    for q in rows:
        f(q)
    loop = (time.perf_counter() - t) / n
    print(f"\nper call: piano -> Python {through * 1e6:.2f} us, plain Python loop {loop * 1e6:.2f} us")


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

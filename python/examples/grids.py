"""Module 'graph search': A*, JPS and D* Lite on a Moving AI map as a NumPy array."""

import piano

occ = piano.load_map("fixtures/movingai/den312d.map")
grid = piano.GridMap(occ)
start, goal = (60, 12), (63, 76)  # the last scenario of den312d.map.scen (optimum 125.971)
for algorithm in ["astar", "jps", "dijkstra"]:
    r = grid.search(start, goal, algorithm=algorithm)
    print(f"{algorithm:9} length={r.length:.4f} expansions={r.expansions}")
d = piano.DStarLite(occ, start, goal)
d.compute()
blocked = [tuple(c) for c in d.path[10:13]]
d.set_cells(blocked)
print("D* Lite repair expansions", d.compute(), "new cost", round(d.cost, 4))

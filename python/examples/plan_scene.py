"""Module 'sampling-based planning': plan the repository's scenes with several planners
and write the pictures (run from the repository root)."""

import sys
from pathlib import Path

import piano

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
for scene, planner in [("narrow_passage", "rrt-connect"), ("piano_movers", "rrt-connect"),
                       ("point_maze", "rrt-star")]:
    r = piano.plan(f"fixtures/scenes/{scene}.scene.json", planner, seed=1, iterations=20000)
    print(f"{scene:16} {planner:12} solved={r.solved} length={r.length:.3f} states={len(r.path)}")
    (out / f"{scene}.svg").write_text(r.to_svg())

"""Modules 'task planning' and 'MDPs': a PDDL plan from text, the 4x3 world's policy."""

from pathlib import Path

import piano

blocks = Path("fixtures/pddl/blocksworld")
r = piano.pddl_plan((blocks / "domain.pddl").read_text(), blocks / "p00-sussman.pddl", search="astar")
print("Sussman anomaly:", " ".join(r.plan))
m = piano.solve_mdp("fixtures/mdp/russell_norvig_4x3.mdp.json", solver="pi")
for state, value, action in zip(m.states, m.values, m.policy):
    print(f"{state:6} {value:+.3f} {action}")

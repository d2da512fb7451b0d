"""PDDL planning (files or text) against the recorded optimal plan lengths and the CLI,
and MDP solvers against Russell and Norvig's published values of the 4x3 world."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import piano
from conftest import FIXTURES

PDDL = FIXTURES / "pddl"
MDP = FIXTURES / "mdp"


def optimal_lengths():
    with open(PDDL / "optimal-lengths.csv") as f:
        rows = list(csv.DictReader(f))
    return [(r["domain"], r["problem"], int(r["optimal_length"])) for r in rows]


SMALL = [r for r in optimal_lengths() if r[0] in ("blocksworld", "gripper")][:6]


@pytest.mark.parametrize("domain,problem,optimal", SMALL)
def test_astar_with_lmcut_finds_the_optimal_length(domain, problem, optimal):
    r = piano.pddl_plan(PDDL / domain / "domain.pddl", PDDL / domain / problem, search="astar", time=60)
    assert r.solved and len(r.plan) == optimal == r.cost


@pytest.mark.parametrize("search", ["gbfs", "bfs", "wastar", "sat"])
def test_every_search_finds_a_plan_no_shorter_than_the_optimum(search):
    r = piano.pddl_plan(PDDL / "blocksworld" / "domain.pddl", PDDL / "blocksworld" / "probBLOCKS-4-0.pddl",
                        search=search, time=60)
    assert r.solved and len(r) >= 6
    if search in ("bfs", "sat"):
        assert len(r) == 6  # both are step-optimal


def test_pddl_text_and_the_cli_agree(cli):
    domain = (PDDL / "blocksworld" / "domain.pddl").read_text()
    problem = (PDDL / "blocksworld" / "p00-sussman.pddl").read_text()
    r = piano.pddl_plan(domain, problem, search="astar")
    expected = cli("pddl", str(PDDL / "blocksworld" / "domain.pddl"),
                   str(PDDL / "blocksworld" / "p00-sussman.pddl"), "--search", "astar")
    assert r.plan == expected["plan"] and r.expanded == expected["expansions"]
    assert r.plan[0] == "(unstack c a)"


def test_bad_pddl_names_the_line(tmp_path):
    with pytest.raises(ValueError, match=r"<domain text>.*line 2"):
        piano.pddl_plan("(define (domain d)\n  (:predicates (p)\n", "(define (problem q))")
    with pytest.raises(FileNotFoundError):
        piano.pddl_plan(tmp_path / "none.pddl", tmp_path / "none.pddl")
    with pytest.raises(ValueError, match="search"):
        piano.pddl_plan(PDDL / "blocksworld" / "domain.pddl", PDDL / "blocksworld" / "p00-sussman.pddl",
                        search="dfs")
    with pytest.raises(ValueError, match="heuristic"):
        piano.pddl_plan(PDDL / "blocksworld" / "domain.pddl", PDDL / "blocksworld" / "p00-sussman.pddl",
                        heuristic="hgc")


# Russell and Norvig, AIMA 3rd ed., Figure 17.3: the utilities of the 4x3 world
# (step reward -0.04, discount 1), rows from the top.
AIMA = {"(1,3)": 0.812, "(2,3)": 0.868, "(3,3)": 0.918, "(1,2)": 0.762, "(3,2)": 0.660,
        "(1,1)": 0.705, "(2,1)": 0.655, "(3,1)": 0.611, "(4,1)": 0.388}


@pytest.mark.parametrize("solver", ["vi", "pi", "mpi"])
def test_the_4x3_world_has_the_textbook_values(solver):
    r = piano.solve_mdp(MDP / "russell_norvig_4x3.mdp.json", solver=solver)
    assert r.converged and r.discount == 1.0
    values = dict(zip(r.states, r.values))
    for state, v in AIMA.items():
        assert abs(values[state] - v) < 1e-3, state
    policy = dict(zip(r.states, r.policy))
    assert policy["(1,1)"] == "north" and policy["(3,1)"] == "west" and policy["(3,2)"] == "north"


def test_value_iteration_matches_the_cli(cli):
    expected = cli("mdp", str(MDP / "maze_slip.mdp.json"))
    r = piano.solve_mdp(MDP / "maze_slip.mdp.json")
    assert isinstance(r.values, np.ndarray)
    assert r.values.tolist() == expected["values"] and r.policy == expected["policy"]
    assert r.iterations == expected["iterations"]


def test_bad_mdp_input(tmp_path):
    with pytest.raises(ValueError, match="solver"):
        piano.solve_mdp(MDP / "two_states.mdp.json", solver="sarsa")
    with pytest.raises(ValueError, match="epsilon"):
        piano.solve_mdp(MDP / "two_states.mdp.json", epsilon=0)
    bad = tmp_path / "bad.mdp.json"
    bad.write_text('{\n  "states": 3\n}\n')
    with pytest.raises(ValueError, match=r"bad\.mdp\.json"):
        piano.solve_mdp(bad)

"""Action costs from static numeric functions, `(increase (total-cost) (road-length ?a ?b))`
with `(= (road-length a b) 7)` in the initial state: each ground action's cost reaches the
planner, the reports give the real cost, and the virtual actions' C is the largest ground
cost. Checked on our own template and on competition tasks, against Fast Downward run
directly on the original files."""

from __future__ import annotations

import re
import subprocess
import sys
from importlib.resources import files
from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.errors import Va2pddlError

from .conftest import TEMPLATES

ROADS = TEMPLATES / "pddl/roads"
SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "solvable"
FAST_DOWNWARD = files("up_fast_downward").joinpath("downward/fast-downward.py")
COMPETITION = [
    "transport-opt08-strips/p01",
    "elevators-opt08-strips/p01",
    "woodworking-opt08-strips/p11",
]


def fd_optimal_cost(domain: Path, problem: Path, tmp: Path) -> int:
    """The cost of Fast Downward's A* LM-cut plan, read off its log."""
    out = subprocess.run(
        [sys.executable, str(FAST_DOWNWARD), "--plan-file", str(tmp / "plan")]
        + [str(domain), str(problem), "--search", "astar(lmcut())"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp,
    ).stdout
    return int(re.search(r"Plan cost: (\d+)", out).group(1))


def test_the_road_lengths_decide_the_optimal_plan():
    task = api.load(ROADS / "domain.pddl", ROADS / "problem.pddl")
    result = api.plan(task, "fast-downward-opt")
    assert result.cost == 3 + 4 + 1 + 1  # through the farm, not the direct road of 9
    assert [s.action for s in result.outcome.plan] == ["load", "drive", "drive", "unload"]


def test_the_virtual_actions_cost_the_largest_ground_cost_times_n():
    task = api.load(ROADS / "domain.pddl", ROADS / "problem.pddl")
    vset = api.virtual(task)
    assert vset.c == 9 and {a.cost for a in vset.semi} == {9 * vset.n}


def test_compiled_pddl_keeps_the_cost_function(tmp_path):
    task = api.load(ROADS / "domain.pddl", ROADS / "problem.pddl")
    d, p = api.compile_pddl(task, tmp_path)
    assert "(increase (total-cost) (road-length ?a ?b))" in d.read_text()
    assert "(= (road-length depot market) 9)" in p.read_text()
    assert fd_optimal_cost(d, p, tmp_path) == 9


@pytest.mark.parametrize("mode", ["naive", "fast"])
def test_a_missing_action_with_function_costs_is_a_lack_of_action(mode):
    task = api.load(ROADS / "domain_no_load.pddl", ROADS / "problem.pddl")
    e = api.explain(task, mode=mode)
    assert (e.status, e.stage) == ("lack_of_action", 1)
    assert [str(s) for s in e.virtual_steps] == ["full_e_loaded(crate1, van1)"]
    if mode == "naive":
        assert [str(s) for s in e.plan][1:3] == [
            "drive(van1, depot, farm)",
            "drive(van1, farm, market)",
        ]


def test_no_road_to_the_goal_is_an_unmet_static_fact():
    e = api.explain(api.load(ROADS / "domain.pddl", ROADS / "problem_no_way.pddl"))
    # only the fact a modeller could add: unload's need of parcel(van1), a type, is dropped
    assert e.status == "static_unmet" and e.static_unmet == ("road(?a,market)",)


@pytest.mark.skipif(not SHARED.is_dir(), reason="needs ../shared/benchmarks")
@pytest.mark.parametrize("name", COMPETITION)
def test_competition_costs_match_fast_downward_on_the_original_files(name, tmp_path):
    d, p = SHARED / name / "domain.pddl", SHARED / name / "problem.pddl"
    result = api.plan(api.load(d, p), "fast-downward-opt")
    assert result.outcome.status == "solved" and result.outcome.optimal
    assert result.cost == fd_optimal_cost(d, p, tmp_path)
    e = api.explain(api.load(d, p))
    assert e.status == "solved" and e.confirmed


def test_a_cost_that_is_no_whole_number_is_refused_at_its_position(tmp_path):
    text = (
        (ROADS / "problem.pddl")
        .read_text()
        .replace("(road-length depot farm) 3", "(road-length depot farm) 2.5")
    )
    bad = tmp_path / "problem.pddl"
    bad.write_text(text)
    with pytest.raises(Va2pddlError, match=r"problem.pddl:\d+:\d+: .*whole number"):
        api.load(ROADS / "domain.pddl", bad)

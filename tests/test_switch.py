"""engines/switch.py: a planner call that has not ended after SWITCH_SECONDS hands the rest of
its time to the planner's `then` (fd-greedy to fd-greedy-2q). Unit tests with a scripted run,
then the real planners through engines.solve."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.bench.flaws import variants
from va2pddl.defaults import SWITCH_SECONDS
from va2pddl.engines import PLANNERS, Outcome
from va2pddl.engines import switch as switch_module
from va2pddl.engines.solve import solve
from va2pddl.engines.switch import in_turn, led_by
from va2pddl.pddl.build import to_up
from va2pddl.repair import Bounds

from .conftest import load

GREEDY = PLANNERS["fd-greedy"]


def scripted(answers: dict[str, Outcome]):
    """A run that answers by planner name, and records (planner, limit) of each call."""
    made: list[tuple[str, float | None]] = []

    def run(p, limit):
        made.append((p.name, limit))
        return answers[p.name]

    return run, made


def test_a_stalled_call_hands_the_rest_of_its_time_over():
    run, made = scripted(
        {
            "fd-greedy": Outcome("timeout", "fd-greedy", seconds=SWITCH_SECONDS + 0.5),
            "fd-greedy-2q": Outcome("solved", "fd-greedy-2q", plan=(), seconds=2.0),
        }
    )
    o = in_turn(GREEDY, 60.0, run)
    assert made == [("fd-greedy", SWITCH_SECONDS), ("fd-greedy-2q", 60.0 - SWITCH_SECONDS - 0.5)]
    assert o.status == "solved" and o.planner == "fd-greedy-2q"
    assert o.seconds == SWITCH_SECONDS + 2.5
    assert "fd-greedy had not ended after" in o.reason


@pytest.mark.parametrize("status", ["solved", "unsolvable", "unknown", "error"])
def test_a_call_that_ends_in_time_is_its_own_answer(status):
    run, made = scripted({"fd-greedy": Outcome(status, "fd-greedy", seconds=1.0)})
    assert in_turn(GREEDY, None, run).status == status
    assert made == [("fd-greedy", SWITCH_SECONDS)]


def test_a_call_limited_to_the_switch_time_runs_once_with_its_whole_limit():
    run, made = scripted({"fd-greedy": Outcome("timeout", "fd-greedy", seconds=3.0)})
    assert in_turn(GREEDY, 3.0, run).status == "timeout"
    assert made == [("fd-greedy", 3.0)]


def test_no_time_left_after_the_first_call_gives_its_timeout():
    run, made = scripted({"fd-greedy": Outcome("timeout", "fd-greedy", seconds=12.0)})
    assert in_turn(GREEDY, 11.0, run).planner == "fd-greedy"
    assert made == [("fd-greedy", SWITCH_SECONDS)]


def test_a_planner_without_then_never_switches():
    lama = PLANNERS["fast-downward"]
    run, made = scripted({"fast-downward": Outcome("timeout", "fast-downward", seconds=60.0)})
    in_turn(lama, 60.0, run)
    assert made == [("fast-downward", 60.0)]


def test_the_then_planner_leads_a_race_as_its_planner_would():
    assert led_by(Outcome("solved", "fd-greedy-2q"), GREEDY)
    assert led_by(Outcome("solved", "fd-greedy"), GREEDY)
    assert not led_by(Outcome("solved", "symk-opt"), GREEDY)


@pytest.mark.parametrize("name", ["fd-greedy", "greedy+symk"])
def test_real_planners_switch_and_the_second_plan_validates(monkeypatch, name):
    # no Fast Downward call ends within 10 ms (its process alone takes longer), so every
    # call switches: the plan comes from fd-greedy-2q's real search, validated by solve
    if "symk-opt" in PLANNERS[name].members and importlib.util.find_spec("up_symk") is None:
        pytest.skip("up-symk is not installed")
    monkeypatch.setattr(switch_module, "SWITCH_SECONDS", 0.01)
    o = solve(to_up(load("greet")), PLANNERS[name], 60.0)
    assert o.status == "solved", o.reason
    assert o.planner == "fd-greedy-2q"
    assert "fd-greedy had not ended after 0.01 s" in o.reason


SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmarks"
BARMAN = SHARED / "solvable" / "barman-opt11-strips" / "pfile01-002"


@pytest.mark.skipif(not BARMAN.is_dir(), reason="needs ../shared/benchmarks")
def test_barman_without_shaked_is_explained_after_the_hand_over(tmp_path):
    """Barman whose shake no longer adds shaked(?s): fd-greedy's stage-1 call on the real
    costs ran past 60 s; after SWITCH_SECONDS fd-greedy-2q finds the plan with the full
    virtual step, and the lack of an action making shaked(shaker1) true is the verdict."""
    domain = (BARMAN / "domain.pddl").read_text()
    problem = (BARMAN / "problem.pddl").read_text()
    (v,) = [
        v
        for v in variants(domain, problem)["add_effect"]
        if v.flaw["action"] == "shake" and v.flaw["predicate"] == "shaked"
    ]
    (tmp_path / "domain.pddl").write_text(v.domain)
    (tmp_path / "problem.pddl").write_text(v.problem)
    task = api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    e = api.explain(task, timeout=60, repair=Bounds(max_calls=0))
    assert e.status == "lack_of_action", e.text
    assert "shaked(shaker1)" in e.text
    stage1 = [c for c in e.calls if c.stage == 1 and c.purpose == "stage"]
    assert stage1 and stage1[0].planner == "fd-greedy-2q" and stage1[0].status == "solved"
    assert stage1[0].seconds >= SWITCH_SECONDS
    assert "fd-greedy-2q does not minimise cost" in e.text

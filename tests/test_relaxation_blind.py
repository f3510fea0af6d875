"""Acceptance: failures that the delete relaxation cannot see, with the real planners.

The translator's relaxed reachability reaches the goal in these tasks, so stage 0's "no
plan" must come from a search's own proof, a pruned stage-2 call finds no plan and is made
again unpruned, and the re-checks of the fast mode run on real plans.
"""

from __future__ import annotations

import pytest

from va2pddl import api
from va2pddl.dsl.syntax import Atom, Const
from va2pddl.engines import PLANNERS, Outcome, Step
from va2pddl.engines.solve import solve
from va2pddl.orchestrate import Caller
from va2pddl.orchestrate.checks import without_full
from va2pddl.reach import relaxed_reachable

from .conftest import load

RUNS = [("naive", "fast-downward-opt"), ("naive", "enhsp-opt"), ("fast", "auto")]

#: the subgoal that can be had, but not where the plan one level up needs it
REACHED_ALONE = {
    # the fast mode may end on robAt(room1): the robot can be there, but not with the key
    "rooms-oneway": {"isHeld(key13,hand1)", "robAt(room1)"},
    "rooms-one-hand": {"robAt(room2)", "isHeld(key12,hand1)", "isHeld(key23,hand1)"},
}


@pytest.mark.parametrize("name", list(REACHED_ALONE))
def test_the_relaxation_reaches_the_goal(name):
    task = load(name)
    reach, _ = relaxed_reachable(task)
    assert reach is not None and Atom("robAt", (Const("room3"),)) in reach


@pytest.mark.parametrize("run", RUNS, ids=lambda r: "-".join(r))
@pytest.mark.parametrize("name", list(REACHED_ALONE))
def test_a_search_proves_no_plan_and_the_layout_is_named(name, run):
    mode, planner = run
    e = api.explain(load(name), planner, mode=mode)
    first = next(c for c in e.calls if c.purpose == "stage")
    assert first.status == "unsolvable" and first.stage == 0
    assert (e.status, e.stage, e.ring) == ("layout", 2, None)
    assert e.goal_list[-1] in REACHED_ALONE[name]
    assert e.to_dict()["reached_alone"] == e.goal_list[-1]
    assert "can be reached with the normal actions alone" in e.text
    assert e.confirmed and e.minimal
    if mode == "fast":
        # the pruned call found no plan: the same goal again without the pruning
        assert "unpruned" in [c.purpose for c in e.calls]


def test_the_fast_mode_drops_a_needless_virtual_step_on_the_oneway_task():
    e = api.explain(load("rooms-oneway"))
    minimised = [c for c in e.calls if c.purpose == "minimise"]
    assert any(c.status == "solved" for c in minimised)
    assert len(e.virtual_steps) == 0  # the last plan: isHeld(key13, hand1) alone


CASE1 = (
    Step("semi_e_handStatus", ("hand1", "full")),
    Step("moveTo", ("room1", "room0", "door01")),
    Step("full_e_doorStatus", ("door12", "opened")),
    Step("moveTo", ("room2", "room1", "door12")),
    Step("moveTo", ("room5", "room2", "door25")),
)


@pytest.mark.parametrize(
    "no_virtual, layout_alone", [((), True), (("robAt",), False)], ids=["all", "no-robAt"]
)
def test_the_full_step_recheck_with_a_real_planner(no_virtual, layout_alone):
    """Case 1 (no openDoor): with robAt's semi virtual actions, a plan without any full
    step exists (the robot is put in room2), so a greedy plan's full step is no proof of a
    missing action; without them, there is none, and the full step is confirmed."""
    task = load("rooms-case1")
    vset = api.virtual(task, no_virtual=no_virtual)
    c = Caller(task, vset, solve, PLANNERS["fd-greedy"])
    o, sure, note = without_full(c, task.problem.goal, Outcome("solved", "fd-greedy", CASE1))
    assert sure and c.calls[-1].purpose == "recheck"
    assert c.calls[-1].status == ("solved" if layout_alone else "unsolvable")
    assert (o.plan != CASE1) == layout_alone
    assert ("no action is missing there" in note) == layout_alone

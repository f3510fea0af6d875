"""Acceptance: the paper's case studies explained by the real planners, both of them, in
both modes: the paper's method (naive: one cost-optimal planner at every stage) and the
fast mode (its default planners, or ENHSP named at every stage)."""

from __future__ import annotations

import json
from collections import Counter

import pytest

from va2pddl import api
from va2pddl.cli import app
from va2pddl.orchestrate import calls

from .conftest import load, template

PLANNERS = ["fast-downward-opt", "enhsp-opt"]
#: (mode, planner): the paper's method under both planners, the fast mode's defaults (Fast
#: Downward's lama-first and greedy h^FF), and the fast mode with ENHSP named
RUNS = [
    ("naive", "fast-downward-opt"),
    ("naive", "enhsp-opt"),
    ("fast", "auto"),
    ("fast", "enhsp-opt"),
]


def _explain(name, run, **kw):
    mode, planner = run if isinstance(run, tuple) else ("naive", run)
    return api.explain(load(name), planner, mode=mode, **kw)


@pytest.mark.parametrize("planner", RUNS)
def test_case1_lack_of_action_gives_the_papers_four_step_plan(planner):
    e = _explain("rooms-case1", planner)
    assert (e.status, e.stage) == ("lack_of_action", 1)
    steps = [str(s).replace(" ", "") for s in e.plan]
    assert Counter(steps) == Counter(
        [
            "moveTo(room1,room0,door01)",
            "full_e_doorStatus(door12,opened)",
            "moveTo(room2,room1,door12)",
            "moveTo(room5,room2,door25)",
        ]
    )
    assert steps.index("full_e_doorStatus(door12,opened)") < steps.index(
        "moveTo(room2,room1,door12)"
    )
    assert [(s.action, s.args, s.kind) for s in e.virtual_steps] == [
        ("full_e_doorStatus", ("door12", "opened"), "full")
    ]
    assert "no action makes doorStatus(door12, opened) true (1 step of the plan needs it)" in e.text
    assert e.confirmed and e.minimal and e.optimal == (planner[1] != "auto")
    assert ("trust: confirmed" in e.text) and "robot" not in e.text


@pytest.mark.parametrize("planner", RUNS)
def test_case2_ring_between_room5_and_room4(planner):
    e = _explain("rooms-case2", planner)
    assert (e.status, e.stage) == ("layout", 2)
    assert e.ring == ("robAt(room5)", "robAt(room4)")
    assert (
        "robAt(room5) needs robAt(room4) (for moveTo(room5, room4, door45)), which needs "
        "robAt(room5) (for moveTo(room4, room5, door45)) again"
    ) in e.text
    assert e.confirmed and e.minimal


@pytest.mark.parametrize("planner", RUNS)
def test_case2_without_robat_virtual_actions_key34_is_out_of_reach(planner):
    e = _explain("rooms-case2", planner, no_virtual=("robAt",))
    assert (e.status, e.stage) == ("layout", 2)
    assert e.goal_list[:3] == ("robAt(room5)", "doorStatus(door34,opened)", "isHeld(key34,hand1)")
    assert e.ring is not None and e.ring[0] == "isHeld(key34,hand1)"
    assert e.ring == ("isHeld(key34,hand1)", "isPlaced(key34,table0)")


@pytest.mark.parametrize("planner", RUNS)
def test_case3_static_precondition_is_card_key14(planner):
    e = _explain("rooms-case3", planner)
    assert (e.status, e.stage) == ("static_unmet", 3)
    assert e.static_unmet == ("isCard(key14)",)
    assert e.goal_list == ("robAt(room5)", "doorStatus(door14,opened)")
    assert (
        "pickup(key14, ?G, ?L, ?R) cannot be done for any ?G, ?L, ?R because isCard(key14) "
        "does not hold, yet isHeld(key14, ?G) is needed for openDoor(door14"
    ) in e.text
    assert e.confirmed and (e.optimal, e.minimal) == (None, None)


@pytest.mark.parametrize("planner", RUNS)
def test_solvable_task_is_solved_at_stage_0_with_no_virtual_step(planner):
    e = _explain("rooms-solvable", planner)
    assert (e.status, e.stage) == ("solved", 0)
    planned = [c for c in e.calls if c.purpose == "stage"]
    assert e.virtual_steps == () and len(e.plan) == 5 and len(planned) == 1
    # the deciding call's planner: lama-first solves it in the fast mode under auto
    assert e.planner == ("fast-downward" if planner == ("fast", "auto") else planner[1])
    assert planned[0].planner == e.planner
    # the fast mode's portfolio looks at the relaxed-reachable atoms first (to choose its
    # planner); a planner named is used as it is
    portfolio = planner == ("fast", "auto")
    assert [c.purpose for c in e.calls] == ["reachability"] * portfolio + ["stage"]


def test_explain_json_has_exactly_the_documented_keys(runner):
    d, p = template("rooms-case1")
    result = runner.invoke(app, ["explain", str(d), str(p), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data) == {
        "status",
        "stage",
        "planner",
        "confirmed",
        "optimal",
        "minimal",
        "plan",
        "virtual_steps",
        "goal_list",
        "ring",
        "reached_alone",
        "static_unmet",
        "static_findings",
        "missing_fact",
        "no_plan_alone",
        "unknown_achievers",
        "needed_for",
        "goal_subset",
        "no_action_for",
        "lacks",
        "reason",
        "notes",
        "calls",
        "text",
        "repairs",
        "repair_search",
        "alternatives",
    }
    stages = [(c["stage"], c["purpose"]) for c in data["calls"] if c["purpose"] != "repair"]
    # then the search for a missing initial fact: handStatus(hand1, full) tried, no plan
    assert stages[:3] == [(0, "reachability"), (0, "stage"), (1, "stage")]
    facts = [c for c in data["calls"][3:] if c["purpose"] == "facts"]
    assert len(stages) == 3 + len(facts), stages
    assert all(c["status"] == "unsolvable" for c in facts), facts
    assert data["missing_fact"] is None
    assert any(c["purpose"] == "repair" for c in data["calls"])
    assert set(data["calls"][0]) == {
        "stage",
        "goal",
        "status",
        "seconds",
        "in_planner",
        "planner",
        "purpose",
    }
    # no door opens, so Case 1's goal is beyond the relaxation: stage 0 needs no planner
    assert data["calls"][1]["planner"] == "relaxed-reachability"
    assert data["calls"][2]["planner"] == "fd-greedy"
    assert (data["confirmed"], data["optimal"], data["minimal"]) == (True, False, True)
    assert data["virtual_steps"] == [
        {
            "action": "full_e_doorStatus",
            "args": ["door12", "opened"],
            "kind": "full",
            "atom": "doorStatus(door12,opened)",
            "positive": True,
        }
    ]


def test_explain_progress_goes_to_stderr_and_markdown_to_a_file(tmp_path, runner):
    d, p = template("rooms-case2")
    report = tmp_path / "report.md"
    result = runner.invoke(app, ["explain", str(d), str(p), "-f", "markdown", "-o", str(report)])
    assert result.exit_code == 0, result.output
    assert "stage 0 (normal actions)" in result.stderr and "stage 0" not in result.stdout
    text = report.read_text()
    assert text.startswith("## va2pddl: layout problem") and "Ring:" in text


@pytest.mark.parametrize("name, status", [("rooms-solvable", "solved"), ("rooms-oneway", "layout")])
def test_a_large_task_s_stage_0_is_planned_by_fd_ff_first(monkeypatch, name, status):
    """With the threshold lowered to 1 atom, the real planner of a large task's stage 0:
    a plan, or a proof by search (the relaxation reaches the goal of rooms-oneway)."""
    monkeypatch.setattr(calls, "SHARE_ATOMS", 1)
    e = api.explain(load(name), share=False)
    first = next(c for c in e.calls if c.purpose == "stage")
    assert (first.stage, first.planner, e.status) == (0, "fd-ff-first", status)
    assert first.status == ("solved" if status == "solved" else "unsolvable")
    if status == "solved":
        assert len(e.plan) == 5


def test_a_goal_beyond_the_relaxation_is_proved_unreachable_before_any_planner():
    """Case 2's goal is not reached even with deletes ignored (key34 lies behind its own
    door): the relaxed model of the fast mode is stage 0's proof, and no planner is called
    for it."""
    e = api.explain(load("rooms-case2"), no_virtual=("robAt",))
    assert [(c.stage, c.purpose, c.planner, c.status) for c in e.calls[:2]] == [
        (0, "reachability", "", "done"),
        (0, "stage", "relaxed-reachability", "unsolvable"),
    ]
    assert e.status == "layout" and e.confirmed

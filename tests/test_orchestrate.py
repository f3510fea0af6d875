"""The orchestration logic with a scripted planner (a fake, for unit tests only), and the
choices README.md documents where the paper is ambiguous."""

from __future__ import annotations

import pytest

from va2pddl import api
from va2pddl import orchestrate as orch
from va2pddl.dsl.syntax import Atom, Const, Not
from va2pddl.engines import PLANNERS, Outcome, Step
from va2pddl.virtual import DISABLED_PREFIX, disable

from .conftest import load


def atom(text: str) -> Atom:
    pred, args = text.rstrip(")").split("(")
    return Atom(pred, tuple(Const(a) for a in args.split(",")))


class Scripted:
    """Answers planner calls from a list, and records the goals and actions it was given."""

    def __init__(self, answers):
        self.answers = list(answers)
        self.seen = []

    def __call__(self, problem, planner, timeout):
        self.seen.append(problem)
        return self.answers.pop(0)


def run(monkeypatch, name, answers, **kw):
    fake = Scripted(answers)
    monkeypatch.setattr(orch, "solve", fake)
    task = load(name)
    vset = api.virtual(task, **kw)
    return orch.Orchestrator(task, vset, PLANNERS["fast-downward-opt"]).run(), fake


def plan(*steps):
    out = []
    for s in steps:
        action, args = s.rstrip(")").split("(")
        out.append(Step(action, tuple(a.strip() for a in args.split(","))))
    return Outcome("solved", "fake", tuple(out), True, 0.01)


NO = Outcome("unsolvable", "fake", seconds=0.01)


def test_stage_1_is_skipped_without_full_virtual_actions(monkeypatch):
    r, fake = run(
        monkeypatch,
        "rooms-case2",
        [
            NO,
            plan("semi_e_robAt(room4)", "moveTo(room5, room4, door45)"),
            plan("semi_e_robAt(room5)", "moveTo(room4, room5, door45)"),
        ],
    )
    assert [c.stage for c in r.calls] == [0, 2, 2]
    assert r.verdict == "layout" and r.ring == ((atom("robAt(room5)"),), (atom("robAt(room4)"),))


def test_a_timeout_is_reported_never_explained(monkeypatch):
    r, _ = run(monkeypatch, "rooms-case2", [NO, Outcome("timeout", "fake", seconds=5)])
    assert r.verdict == "unexplained" and r.limited and "timeout" in r.reason


def test_an_incomplete_search_at_stage_0_stops_the_run(monkeypatch):
    r, fake = run(monkeypatch, "rooms-case2", [Outcome("unknown", "fake")])
    assert r.verdict == "unexplained" and r.limited and len(fake.seen) == 1


def test_a_full_virtual_step_in_stage_2_is_lack_of_action_and_layout(monkeypatch):
    r, _ = run(
        monkeypatch,
        "rooms-case1",
        [NO, NO, plan("full_e_doorStatus(door12, opened)", "semi_e_robAt(room5)")],
    )
    assert r.verdict == "lack_of_action_and_layout" and r.stage == 2


def test_choice_a_subgoal_reached_with_normal_actions_alone_is_a_layout_problem(monkeypatch):
    """README: a subgoal whose plan has no virtual step."""
    r, _ = run(
        monkeypatch,
        "rooms-case2",
        [
            NO,
            plan("semi_e_isHeld(key34, hand1)", "moveTo(room1, room0, door01)"),
            plan("pickup(key34, hand1, table4, room4)"),
        ],
    )
    assert r.verdict == "layout" and r.ring is None
    assert r.reached_alone == (atom("isHeld(key34,hand1)"),)


def test_choice_the_first_semi_step_gives_the_next_goal_and_the_last_plan_is_reported(
    monkeypatch,
):
    """README: the effect of the first semi step in plan order is the new goal."""
    last = plan("semi_e_robAt(room5)", "moveTo(room4, room5, door45)")
    r, _ = run(
        monkeypatch,
        "rooms-case2",
        [
            NO,
            plan(
                "moveTo(room1, room0, door01)",
                "semi_e_robAt(room4)",
                "semi_e_doorStatus(door34, opened)",
            ),
            last,
        ],
    )
    assert r.goal_list[1] == (atom("robAt(room4)"),)
    assert r.plan == last.plan


def test_choice_a_delete_effect_becomes_a_not_goal():
    """README: the effect of semi_d_robAt(room0) is the goal `not robAt(room0)`."""
    from va2pddl.virtual import ground_effect

    vset = api.virtual(load("rooms-case2"))
    d = next(a for a in vset.semi if a.name == "semi_d_robAt")
    assert ground_effect(d, ("room0",)) == Not(atom("robAt(room0)"))
    assert orch.show_goal((Not(atom("robAt(room0)")), atom("robAt(room1)"))) == (
        "not robAt(room0) & robAt(room1)"
    )


def test_choice_conjunctive_goal_disables_the_virtual_action_of_every_atom():
    """README: for G = a & b, every virtual action whose effect is a or b is disabled, only
    for those groundings."""
    task = load("rooms-case2")
    vset = api.virtual(task)
    goal = (atom("robAt(room5)"), atom("isHeld(key34,hand1)"))
    from va2pddl.model import Problem, Task

    t = Task(task.domain, Problem(task.problem.objects, task.problem.init, goal))
    new_task, actions = disable(t, vset.semi, goal)
    off = {a.pred for a in new_task.problem.init if a.pred.startswith(DISABLED_PREFIX)}
    assert off == {DISABLED_PREFIX + "semi_e_robAt", DISABLED_PREFIX + "semi_e_isHeld"}
    changed = [a.name for a, b in zip(actions, vset.semi, strict=True) if a != b]
    assert changed == ["semi_e_isHeld", "semi_e_robAt"]


def test_every_call_is_recorded_with_stage_goal_status_and_seconds(monkeypatch):
    r, _ = run(monkeypatch, "rooms-case1", [NO, plan("full_e_doorStatus(door12, opened)")])
    assert [(c.stage, c.goal, c.status) for c in r.calls] == [
        (0, "robAt(room5)", "unsolvable"),
        (1, "robAt(room5)", "solved"),
    ]
    assert all(c.seconds >= 0 for c in r.calls)


@pytest.mark.parametrize("planner", ["fd-hmax", "enhsp-opt"])
def test_conditional_effect_and_disjunctive_requirement_yield_a_lack_of_action(planner):
    """Real planners: bob is in the office and no action moves between rooms."""
    from .conftest import TEMPLATES

    task = api.load(TEMPLATES / "greet/domain.va", TEMPLATES / "greet/lack.va")
    e = api.explain(task, planner)
    assert (e.status, e.stage) == ("lack_of_action", 1)
    assert [str(s) for s in e.virtual_steps] == ["full_e_inRoom(office)"]
    assert {s.action for s in e.plan} == {"full_e_inRoom", "moveTo", "wave"}


def test_a_pruned_call_without_a_plan_is_made_again_without_the_pruning(monkeypatch):
    """Fast mode: the semi virtual actions of relaxed-reachable atoms are off in the first
    try; if that try finds no plan, the same goal is planned again with all of them."""
    fake = Scripted(
        [
            NO,  # stage 0
            NO,  # stage 2, pruned
            plan("semi_e_robAt(room4)", "moveTo(room5, room4, door45)"),  # unpruned
            plan("semi_e_robAt(room5)", "moveTo(room4, room5, door45)"),  # pruned again
        ]
    )
    monkeypatch.setattr(orch, "solve", fake)
    monkeypatch.setattr(
        orch, "relaxed_reachable", lambda task, limit: (frozenset([atom("robAt(room4)")]), 0.1)
    )
    task = load("rooms-case2")
    r = orch.Orchestrator(task, api.virtual(task), PLANNERS["fast-downward-opt"], prune=True).run()
    assert r.verdict == "layout" and r.ring == ((atom("robAt(room5)"),), (atom("robAt(room4)"),))
    goals = [c.goal for c in r.calls]
    assert goals == [
        "robAt(room5)",
        "(relaxed reachability)",
        "robAt(room5) [pruned]",
        "robAt(room5)",
        "robAt(room4) [pruned]",
    ]
    pruned = fake.seen[1]
    facts = {str(f) for f, v in pruned.explicit_initial_values.items() if v.is_true()}
    assert f"{DISABLED_PREFIX}semi_e_robAt(room4)".lower() in {f.lower() for f in facts}


def test_stage_0_may_take_another_planner(monkeypatch):
    names = []

    def fake(problem, planner, timeout):
        names.append(planner.name)
        return (
            NO if len(names) == 1 else plan("semi_e_robAt(room5)", "moveTo(room4, room5, door45)")
        )

    monkeypatch.setattr(orch, "solve", fake)
    task = load("rooms-case2")
    orch.Orchestrator(
        task, api.virtual(task), PLANNERS["fd-hmax"], first=PLANNERS["fast-downward"]
    ).run()
    assert names[0] == "fast-downward" and set(names[1:]) == {"fd-hmax"}

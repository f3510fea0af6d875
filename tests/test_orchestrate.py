"""The orchestration logic with a scripted planner (a fake, for unit tests only), and the
choices README.md documents where the paper is ambiguous."""

from __future__ import annotations

from dataclasses import replace

import pytest
from unified_planning.plans import ActionInstance, SequentialPlan

from va2pddl import api
from va2pddl import orchestrate as orch
from va2pddl.defaults import RECHECK_SHARE
from va2pddl.dsl.syntax import Atom, Const, Not
from va2pddl.engines import PLANNERS, Outcome, Step
from va2pddl.engines.solve import _valid
from va2pddl.errors import PlannerChoiceError
from va2pddl.orchestrate import stages
from va2pddl.orchestrate.calls import RELAXATION
from va2pddl.reach import Relaxed
from va2pddl.virtual import ALLOWED_PREFIX, DISABLED_PREFIX, SPARE, disable

from .conftest import load


def atom(text: str) -> Atom:
    pred, args = text.rstrip(")").split("(")
    return Atom(pred, tuple(Const(a) for a in args.split(",")))


def _instances(problem, steps):
    """A plan of Steps as a UP plan of the problem's own actions and objects."""
    return SequentialPlan(
        [
            ActionInstance(problem.action(s.action), tuple(problem.object(a) for a in s.args))
            for s in steps
        ]
    )


class Scripted:
    """Answers planner calls from a list, and records the problems it was given. Every
    scripted plan is replayed by UP's validator on the problem of its call, so that no test
    scripts a plan that no planner could return."""

    def __init__(self, answers):
        self.answers = list(answers)
        self.seen = []
        self.limits = []  # each call's time limit

    def __call__(self, problem, planner, timeout):
        self.seen.append(problem)
        self.limits.append(timeout)
        answer = self.answers.pop(0)
        if answer.plan is not None:
            steps = _instances(problem, answer.plan)
            assert _valid(problem, steps), f"invalid scripted plan {answer.plan}"
        return replace(answer, planner=planner.name)


def caller(name, answers, planner="fast-downward-opt", **kw):
    fake = Scripted(answers)
    task = load(name)
    vset = api.virtual(task, **kw.pop("vkw", {}))
    return orch.Caller(task, vset, fake, PLANNERS[planner], **kw), fake


def run(name, answers, **kw):
    c, fake = caller(name, answers, **kw)
    return orch.orchestrate(c), fake


def plan(*steps, optimal=True):
    out = []
    for s in steps:
        action, args = s.rstrip(")").split("(")
        out.append(Step(action, tuple(a.strip() for a in args.split(","))))
    return Outcome("solved", "fake", tuple(out), optimal, 0.01)


NO = Outcome("unsolvable", "fake", seconds=0.01)
#: Case 2: the ring robAt(room5) <-> robAt(room4), as Fast Downward plans it
TO_5 = ("semi_e_robAt(room4)", "moveTo(room5, room4, door45)")
TO_4 = ("semi_e_robAt(room5)", "moveTo(room4, room5, door45)")
#: Case 1 (no openDoor): the paper's plan, with a needless full step before it
CASE1 = (
    "moveTo(room1, room0, door01)",
    "full_e_doorStatus(door12, opened)",
    "moveTo(room2, room1, door12)",
    "moveTo(room5, room2, door25)",
)


def test_stage_1_is_skipped_without_full_virtual_actions():
    r, fake = run("rooms-case2", [NO, plan(*TO_5), plan(*TO_4)])
    assert [c.stage for c in r.calls] == [0, 2, 2]
    assert r.verdict == "layout" and r.ring == ((atom("robAt(room5)"),), (atom("robAt(room4)"),))
    assert [str(s) for s in r.needed_for] == [
        "moveTo(room5, room4, door45)",
        "moveTo(room4, room5, door45)",
    ]


def test_a_timeout_is_reported_never_explained():
    r, _ = run("rooms-case2", [NO, Outcome("timeout", "fake", seconds=5)])
    assert r.verdict == "unexplained" and r.why is orch.Why.TIMEOUT and r.limited
    assert not r.confirmed


def test_an_incomplete_search_at_stage_0_stops_the_run():
    r, fake = run("rooms-case2", [Outcome("unknown", "fake")])
    assert r.why is orch.Why.INCOMPLETE and r.limited and len(fake.seen) == 1


def test_a_planner_error_is_typed_not_searched_for_in_a_string():
    r, _ = run("rooms-case2", [Outcome("error", "fake", reason="it crashed")])
    assert r.why is orch.Why.PLANNER_ERROR and not r.limited


def test_a_full_virtual_step_in_an_optimal_stage_2_plan_is_lack_of_action_and_layout():
    r, fake = run("rooms-case1", [NO, NO, plan("semi_e_handStatus(hand1, full)", *CASE1)])
    assert r.verdict == "lack_of_action_and_layout" and r.stage == 2
    assert r.confirmed and r.optimal and r.minimal and len(fake.seen) == 3


def test_a_greedy_full_step_is_rechecked_without_full_virtual_actions():
    """A plan with a full step from a planner that does not minimise cost: stage 2 again
    without the full virtual actions; a plan then makes it a layout problem there, and a
    proof of none (one level down) confirms the full step."""
    r, fake = run(
        "rooms-case1",
        [
            NO,
            NO,
            plan("semi_e_handStatus(hand1, full)", *CASE1, optimal=False),
            plan("semi_e_robAt(room2)", "moveTo(room5, room2, door25)", optimal=False),
            plan(*CASE1[:3], optimal=False),  # for robAt(room2)
            NO,  # robAt(room2) without full virtual actions
            NO,  # robAt(room2) with the normal actions alone
        ],
        planner="fd-greedy",
    )
    assert [(c.stage, c.purpose) for c in r.calls] == [
        (0, "stage"),
        (1, "stage"),
        (2, "stage"),
        (2, "recheck"),
        (2, "stage"),
        (2, "recheck"),
        (2, "minimise"),
    ]
    recheck = fake.seen[3]
    assert not any(a.name.startswith("full_") for a in recheck.actions)
    assert r.verdict == "lack_of_action_and_layout"
    assert r.goal_list == ((atom("robAt(room5)"),), (atom("robAt(room2)"),))
    assert r.confirmed and r.minimal and r.optimal is False
    assert any("no action is missing there" in n for n in r.notes)
    assert any(n.startswith("confirmed: without the full virtual actions") for n in r.notes)


def test_an_inconclusive_recheck_leaves_the_verdict_unconfirmed():
    r, _ = run(
        "rooms-case1",
        [
            NO,
            NO,
            plan("semi_e_handStatus(hand1, full)", *CASE1, optimal=False),
            Outcome("timeout", "fake"),
            NO,
            NO,
        ],
        planner="fd-greedy",
    )
    assert r.verdict == "lack_of_action_and_layout" and not r.confirmed


#: Case 1 with fd-greedy: stage 0 proves no plan, stage 1's plan takes a needless
#: full_d_doorStatus(door12, closed), and the plan without it is found
NEEDLESS_STEP = (
    NO,
    plan("full_d_doorStatus(door12, closed)", *CASE1, optimal=False),
    plan(*CASE1, optimal=False),
)


def test_a_needless_virtual_step_is_dropped():
    """Stage 1 with a planner that does not minimise cost: full_d_doorStatus(door12,closed)
    is needless, since a plan exists with the other full step alone."""
    r, fake = run(
        "rooms-case1",
        NEEDLESS_STEP,
        planner="fd-greedy",
    )
    assert [c.purpose for c in r.calls] == ["stage", "stage", "minimise"]
    restricted = fake.seen[2]
    assert [a.name for a in restricted.actions if "_e_" in a.name or "_d_" in a.name] == [
        "full_e_doorStatus"
    ]
    allowed = {str(f) for f, v in restricted.explicit_initial_values.items() if v.is_true()}
    assert f"{ALLOWED_PREFIX}full_e_doorStatus(door12, opened)" in allowed
    assert r.verdict == "lack_of_action" and r.minimal and r.plan == plan(*CASE1).plan
    # the last step is needed without a call: stage 0 proved no plan with none


@pytest.mark.parametrize("timeout", [100.0, None])
def test_a_minimise_call_takes_at_most_a_share_of_the_time_left(timeout):
    # it only refines a plan that decides already (defaults.RECHECK_SHARE): on bag-barman
    # prob01 one took 266 of 300 s and left the goal-list loop none
    c, _fake = caller(
        "rooms-case1",
        NEEDLESS_STEP,
        planner="fd-greedy",
        timeout=timeout,
    )
    limits: list = []
    inner = c.solver
    c.solver = lambda problem, p, t: (limits.append(t), inner(problem, p, t))[1]
    r = orch.orchestrate(c)
    assert [x.purpose for x in r.calls] == ["stage", "stage", "minimise"]
    if timeout is None:
        assert limits == [None, None, None]
    else:
        assert limits[1] > 90 and 20 < limits[2] <= timeout * RECHECK_SHARE


def test_the_recheck_budget_is_bounded_and_reported():
    r, fake = run(
        "rooms-case1",
        [NO, plan("full_d_doorStatus(door12, closed)", *CASE1, optimal=False)],
        planner="fd-greedy",
        max_checks=0,
    )
    assert len(fake.seen) == 2 and r.minimal is False and len(r.plan) == 5


def test_an_inconclusive_minimise_call_keeps_the_step_and_says_so():
    r, _ = run(
        "rooms-case1",
        [
            NO,
            plan("full_d_doorStatus(door12, closed)", *CASE1, optimal=False),
            Outcome("timeout", "fake"),
            NO,  # the other step is needed
            NO,  # and no single virtual step does it
        ],
        planner="fd-greedy",
    )
    assert r.minimal is False and len(r.plan) == 5 and r.confirmed


def test_two_needed_virtual_steps_give_way_to_one_that_does_it_alone():
    """A greedy plan's two full steps are each needed beside the other, yet one full step
    alone does it: a call where a token `va_spare` lets one virtual step be taken finds
    that plan, and it is the one reported (the paper's costs would never pay for two)."""
    r, fake = run(
        "rooms-case1",
        [
            NO,
            plan("full_d_doorStatus(door12, closed)", *CASE1, optimal=False),
            NO,  # without full_d_doorStatus(door12, closed)
            NO,  # without full_e_doorStatus(door12, opened)
            plan(*CASE1, optimal=False),  # one virtual step at most
        ],
        planner="fd-greedy",
    )
    assert [c.purpose for c in r.calls] == ["stage", "stage", "minimise", "minimise", "minimise"]
    one = fake.seen[4]
    virtual = [a for a in one.actions if a.name.startswith("full_")]
    assert virtual and all(SPARE in str(a.preconditions) for a in virtual)
    assert all(SPARE in str(a.effects) for a in virtual)
    assert not any(SPARE in str(a.preconditions) for a in one.actions if a not in virtual)
    assert r.verdict == "lack_of_action" and r.minimal and r.plan == plan(*CASE1).plan
    assert r.calls[-1].goal.endswith("[one virtual step]")


def test_no_single_virtual_step_keeps_the_plan_with_two():
    r, _ = run(
        "rooms-case1",
        [
            NO,
            plan("full_d_doorStatus(door12, closed)", *CASE1, optimal=False),
            NO,
            NO,
            NO,  # no plan with one virtual step
        ],
        planner="fd-greedy",
    )
    assert r.minimal and len(r.plan) == 5


def test_a_planner_that_ignores_costs_plans_stage_0_only():
    c, fake = caller("rooms-case1", [NO], planner="fast-downward")
    with pytest.raises(PlannerChoiceError, match="ignores action costs.*fd-greedy"):
        orch.orchestrate(c)
    assert len(fake.seen) == 1


def test_the_goal_list_stops_at_max_goals(monkeypatch):
    monkeypatch.setattr(stages, "MAX_GOALS", 1)
    r, _ = run("rooms-case2", [NO, plan(*TO_5)])
    assert r.why is orch.Why.GOAL_LIST_LIMIT and len(r.goal_list) == 2


def test_choice_a_subgoal_reached_with_normal_actions_alone_is_a_layout_problem():
    """README: a subgoal whose plan has no virtual step (here on the solvable task, with a
    scripted "no plan" at stage 0)."""
    r, _ = run(
        "rooms-solvable",
        [
            NO,
            plan(
                "semi_e_isHeld(key12, hand1)",
                "moveTo(room1, room0, door01)",
                "openDoor(door12, hand1, key12, room1, room2)",
                "moveTo(room2, room1, door12)",
                "moveTo(room5, room2, door25)",
            ),
            plan("pickup(key12, hand1, table0, room0)"),
        ],
    )
    assert r.verdict == "layout" and r.ring is None
    assert r.reached_alone == (atom("isHeld(key12,hand1)"),)


def test_choice_the_first_semi_step_gives_the_next_goal_and_the_last_plan_is_reported():
    """README: the effect of the first semi step in plan order is the new goal."""
    last = plan(*TO_4)
    first = plan(
        "moveTo(room1, room0, door01)",
        "semi_e_robAt(room4)",
        "semi_e_doorStatus(door34, opened)",
        "moveTo(room5, room4, door45)",
    )
    r, _ = run("rooms-case2", [NO, first, last])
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


def test_every_call_is_recorded_with_stage_goal_status_planner_and_purpose():
    r, _ = run("rooms-case1", [NO, plan(*CASE1)])
    assert [(c.stage, c.goal, c.status, c.planner, c.purpose) for c in r.calls] == [
        (0, "robAt(room5)", "unsolvable", "fast-downward-opt", "stage"),
        (1, "robAt(room5)", "solved", "fast-downward-opt", "stage"),
    ]
    assert r.planner == "fast-downward-opt"


@pytest.mark.parametrize("planner", ["fd-hmax", "enhsp-opt"])
def test_conditional_effect_and_disjunctive_requirement_yield_a_lack_of_action(planner):
    """Real planners: bob is in the office and no action moves between rooms."""
    from .conftest import TEMPLATES

    task = api.load(TEMPLATES / "greet/domain.va", TEMPLATES / "greet/lack.va")
    e = api.explain(task, planner)
    assert (e.status, e.stage) == ("lack_of_action", 1)
    assert [str(s) for s in e.virtual_steps] == ["full_e_inRoom(office)"]
    assert {s.action for s in e.plan} == {"full_e_inRoom", "moveTo", "wave"}


def _reaching(monkeypatch, atoms: frozenset[Atom], goal: bool = True) -> None:
    """reach.py answers with these atoms (and whether the goal is reached), unasked."""
    found = Relaxed(atoms, goal)
    monkeypatch.setattr(orch.calls, "relaxed_model", lambda task, limit, actions=None: (found, 0.1))


def test_a_pruned_call_without_a_plan_is_made_again_without_the_pruning(monkeypatch):
    """Fast mode: the semi virtual actions of relaxed-reachable atoms are off in the first
    try; if that try finds no plan, the same goal is planned again with all of them."""
    _reaching(monkeypatch, frozenset([atom("robAt(room4)")]))
    # the last plan came from a pruned call, so it is minimised (its one step is needed)
    r, fake = run("rooms-case2", [NO, NO, plan(*TO_5), plan(*TO_4), NO], prune=True)
    assert r.verdict == "layout" and r.ring == ((atom("robAt(room5)"),), (atom("robAt(room4)"),))
    assert [(c.goal, c.purpose) for c in r.calls] == [
        ("robAt(room5)", "stage"),
        ("(relaxed reachability)", "reachability"),
        ("robAt(room5) [pruned]", "stage"),
        ("robAt(room5)", "unpruned"),
        ("robAt(room4) [pruned]", "stage"),
        ("robAt(room4)", "minimise"),
    ]
    pruned = fake.seen[1]
    facts = {str(f) for f, v in pruned.explicit_initial_values.items() if v.is_true()}
    assert f"{DISABLED_PREFIX}semi_e_robAt(room4)".lower() in {f.lower() for f in facts}


def test_a_subgoal_the_relaxation_does_not_reach_needs_no_minimise_call(monkeypatch):
    """The goal list's second goal robAt(room4), planned with one virtual step: without it
    there is no plan, since the relaxed model of stage 0 does not reach robAt(room4). That
    proof is the re-check, and no planner is called for it."""
    _reaching(monkeypatch, frozenset([atom("robAt(room4)")]))
    # the model computed before stage 0 (where a planner has a `large` one) lacks it
    model = Relaxed(frozenset([atom("robAt(room1)")]), True)
    monkeypatch.setattr(orch.calls.Caller, "_stage0_model", lambda self: model)
    r, fake = run("rooms-case2", [NO, NO, plan(*TO_5), plan(*TO_4)], prune=True)
    assert r.verdict == "layout" and r.minimal
    last = r.calls[-1]
    assert (last.goal, last.purpose, last.planner, last.stage) == (
        "robAt(room4)", "minimise", RELAXATION, 2
    )  # fmt: skip
    assert len(fake.seen) == 4  # the stage calls only


def test_statically_blocked_atoms_are_tried_last(monkeypatch):
    """With `blocked_last`, a goal-list call goes first without the semi virtual actions of
    statically blocked atoms, pruned and then whole, and takes them only where neither try
    finds a plan; a plan that needs one is no plan of those tries."""
    _reaching(monkeypatch, frozenset())
    blocked = frozenset([atom("robAt(room4)")])
    monkeypatch.setattr(orch.calls, "blocked_atoms", lambda task, vset: blocked)
    answers = [NO, NO, NO, plan(*TO_5), plan(*TO_4), NO]
    r, fake = run("rooms-case2", answers, prune=True, blocked_last=True)
    assert r.verdict == "layout" and r.ring == ((atom("robAt(room5)"),), (atom("robAt(room4)"),))
    assert [(c.goal, c.purpose) for c in r.calls] == [
        ("robAt(room5)", "stage"),
        ("(relaxed reachability)", "reachability"),
        ("robAt(room5) [pruned, blocked atoms off]", "stage"),
        ("robAt(room5) [blocked atoms off]", "unpruned"),
        ("robAt(room5)", "unpruned"),
        ("robAt(room4) [pruned, blocked atoms off]", "stage"),
        ("robAt(room4)", "minimise"),
    ]
    for problem in fake.seen[1:3]:
        assert not _valid(problem, _instances(problem, plan(*TO_5).plan))
    assert _valid(fake.seen[3], _instances(fake.seen[3], plan(*TO_5).plan))


def test_pruning_switches_off_semi_virtual_actions_only(monkeypatch):
    """A full X_e_s may have a relaxed-reachable s (true at the start, deleted by an action,
    added by none); it must stay on."""
    reach = frozenset([atom("doorStatus(door01,closed)"), atom("robAt(room1)")])
    _reaching(monkeypatch, reach)
    c, _ = caller("rooms-case1", [], prune=True)
    task, actions = c._pruned_base(2)
    guarded = {p.name for p in task.domain.predicates if p.name.startswith(DISABLED_PREFIX)}
    assert guarded == {DISABLED_PREFIX + "semi_e_robAt"}
    assert [a for a in actions if a.kind == "full"] == list(c.virtual.full)


def test_stage_0_may_take_another_planner():
    c, fake = caller("rooms-case2", [NO, plan(*TO_5), plan(*TO_4)], planner="fd-hmax")
    c.first = PLANNERS["fast-downward"]
    r = orch.orchestrate(c)
    assert [x.planner for x in r.calls] == ["fast-downward", "fd-hmax", "fd-hmax"]
    assert r.planner == "fd-hmax"


def test_an_optimal_plan_of_a_pruned_call_is_not_taken_for_optimal(monkeypatch):
    """A semi step switched off by the pruning might have been cheaper than the full step
    the pruned plan takes, so the plan is re-checked as a greedy one would be."""
    _reaching(monkeypatch, frozenset([atom("robAt(room2)")]))
    r, fake = run(
        "rooms-case1",
        [NO, NO, plan("semi_e_handStatus(hand1, full)", *CASE1), NO, NO, plan(*CASE1)],
        prune=True,
    )
    assert [c.purpose for c in r.calls if c.stage == 2] == [
        "reachability", "stage", "recheck", "recheck", "minimise"
    ]  # fmt: skip
    assert r.verdict == "lack_of_action_and_layout" and r.optimal is False and r.minimal


SOLVABLE_PLAN = (
    "pickup(key12, hand1, table0, room0)",
    "moveTo(room1, room0, door01)",
    "openDoor(door12, hand1, key12, room1, room2)",
    "moveTo(room2, room1, door12)",
    "moveTo(room5, room2, door25)",
)


@pytest.mark.parametrize("reachable, expected", [(3, "lama+blind"), (60_000, "fd-ff-first")])
def test_stage_0_of_a_large_task_takes_the_registry_s_large_planner(
    monkeypatch, reachable, expected
):
    """lama-first's landmarks did not finish on a 512-room corridor (10.6 GB after 3.5 min),
    so at or above SHARE_ATOMS relaxed-reachable atoms stage 0 plans without them; the atoms
    are found once, before stage 0, and that is recorded first."""
    reach = frozenset(atom(f"robAt(room{i})") for i in range(reachable))
    _reaching(monkeypatch, reach)
    c, _ = caller("rooms-solvable", [plan(*SOLVABLE_PLAN)], planner="fd-greedy", prune=True)
    c.first = PLANNERS["lama+blind"]
    r = orch.orchestrate(c)
    assert (r.verdict, [(x.purpose, x.planner) for x in r.calls]) == (
        "solved",
        [("reachability", ""), ("stage", expected)],
    )
    assert c.first_planner().name == expected


@pytest.mark.parametrize("reachable, expected", [(3, "greedy+symk"), (60_000, "fd-greedy")])
def test_after_stage_0_a_large_task_takes_the_registry_s_large_planner(
    monkeypatch, reachable, expected
):
    """The fast mode's SymK beside fd-greedy is for tasks below SHARE_ATOMS: on a large one
    its own translation would take a core and as much memory again for the whole call."""
    reach = frozenset(atom(f"robAt(room{i})") for i in range(reachable))
    _reaching(monkeypatch, reach)
    c, _ = caller("rooms-case2", [], planner="greedy+symk", prune=True)
    c.first = PLANNERS["lama+blind"]
    c.first_planner()  # the relaxed model, computed before stage 0
    assert c._planner(1).name == expected and c._planner(2).name == expected
    assert c._planner(0).name == ("lama+blind" if reachable < 50_000 else "fd-ff-first")


def test_without_pruning_stage_0_keeps_its_planner(monkeypatch):
    monkeypatch.setattr(orch.calls, "relaxed_model", lambda *a: pytest.fail("computed"))
    c, _ = caller("rooms-solvable", [plan(*SOLVABLE_PLAN)], planner="fd-greedy")
    c.first = PLANNERS["lama+blind"]
    assert [x.planner for x in orch.orchestrate(c).calls] == ["lama+blind"]


def test_a_goal_the_relaxed_model_does_not_reach_is_stage_0_s_proof(monkeypatch):
    """The fast mode's relaxed model, computed before stage 0, proves "no plan" where it
    does not reach the goal: no planner is called for stage 0."""
    _reaching(monkeypatch, frozenset([atom("robAt(room1)")]), goal=False)
    c, fake = caller("rooms-case2", [plan(*TO_5), plan(*TO_4), NO], planner="fd-greedy")
    c.first, c.prune = PLANNERS["lama+blind"], True
    r = orch.orchestrate(c)
    assert [(x.stage, x.purpose, x.planner, x.status) for x in r.calls[:2]] == [
        (0, "reachability", "", "done"),
        (0, "stage", "relaxed-reachability", "unsolvable"),
    ]
    assert all(x.stage == 2 for x in r.calls[2:]) and r.verdict == "layout"


@pytest.mark.parametrize("with_full", [False, True])
def test_stage_1_s_goal_that_the_relaxed_model_does_not_reach_with_the_full_actions_is_its_proof(
    monkeypatch, with_full
):
    """Where stage 0's "no plan" was the relaxed model's, the model is asked again with the
    full virtual actions added: if it still does not reach the goal, stage 1 has no plan
    and no planner is called for it; if it does, stage 1's planner is called as before."""
    asked = []

    def model(task, limit, actions=None):
        asked.append(actions)
        reached = actions is not None and with_full
        return Relaxed(frozenset([atom("robAt(room1)")]), reached), 0.1

    monkeypatch.setattr(orch.calls, "relaxed_model", model)
    semi = plan("semi_e_handStatus(hand1, full)", *CASE1)
    answers = [plan(*CASE1)] if with_full else [semi, *[NO] * 4]  # re-checks, minimising
    c, fake = caller("rooms-case1", answers, planner="fd-greedy")
    c.first, c.prune = PLANNERS["lama+blind"], True
    r = orch.orchestrate(c)
    stage_1 = [(x.purpose, x.planner, x.status) for x in r.calls if x.stage == 1]
    if with_full:
        assert stage_1 == [("stage", "fd-greedy", "solved")] and r.verdict == "lack_of_action"
    else:
        assert stage_1 == [("stage", "relaxed-reachability", "unsolvable")]
        assert (r.stage, r.verdict) == (2, "lack_of_action_and_layout")
    assert not fake.answers
    kinds = [a.kind for a in asked[1]]
    assert asked[0] is None and "full" in kinds and "semi" not in kinds


def test_a_goal_subset_with_an_atom_the_relaxed_model_does_not_reach_needs_no_planner(
    monkeypatch,
):
    """For a part of the goal (goal_subset.py), an atom that the model does not reach and
    that is not true at the start is a proof; reached atoms, atoms true at the start and
    negated atoms are none, and such a goal goes to the planner."""
    _reaching(monkeypatch, frozenset([atom("robAt(room1)")]), goal=False)
    c, _ = caller("rooms-case2", [], planner="fd-greedy")
    c.first, c.prune = PLANNERS["lama+blind"], True
    o = c.relaxed_proof((atom("robAt(room1)"), atom("robAt(room4)")), "goal_subset")
    assert o is not None and (o.status, o.planner) == ("unsolvable", "relaxed-reachability")
    assert (c.calls[-1].purpose, c.calls[-1].planner) == ("goal_subset", "relaxed-reachability")
    # true at the start (a static fact, which the model does not list), reached, or negated
    for goal in (
        (atom("connected(door01,room0,room1)"),),
        (atom("robAt(room1)"),),
        (Not(atom("robAt(room4)")),),
    ):
        assert c.relaxed_proof(goal, "goal_subset") is None

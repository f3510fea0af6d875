"""Planners: every registered planner on every template (real planners, no fakes), and the
capabilities the registry claims, checked against what the planners really do."""

from __future__ import annotations

import pytest
from unified_planning.engines import PlanGenerationResultStatus as S

from va2pddl import api
from va2pddl.engines import AUTO_ORDER, PLANNERS, planner
from va2pddl.engines.solve import _status
from va2pddl.errors import PlannerChoiceError
from va2pddl.model import features
from va2pddl.pddl import environment, to_up

from .conftest import TEMPLATE_TASKS, load


@pytest.mark.parametrize("template_name", sorted(TEMPLATE_TASKS))
@pytest.mark.parametrize("planner_name", sorted(PLANNERS))
def test_every_planner_on_every_template(planner_name, template_name):
    """A planner that claims what a template needs gets its known answer; one that does
    not is refused before it is called, naming what it lacks."""
    task = load(template_name)
    needed = features(task.domain.actions, task.problem.goal)
    p = PLANNERS[planner_name]
    if p.lacks(needed):
        with pytest.raises(PlannerChoiceError, match="lacks"):
            api.plan(task, planner_name)
        return
    result = api.plan(task, planner_name, timeout=120)
    optimum = TEMPLATE_TASKS[template_name][2]
    if optimum is None:
        assert result.outcome.status == "unsolvable", result.outcome.reason
    else:
        assert result.outcome.status == "solved", result.outcome.reason
        if p.optimal:
            assert result.outcome.optimal and result.cost == optimum


def test_a_claimed_lack_is_real_lmcut_rejects_genuine_conditional_effects():
    """Called anyway, fast-downward-opt stops on the greet template (FD exit code 34)."""
    from va2pddl.engines import solve
    from va2pddl.pddl import to_up

    outcome = solve(to_up(load("greet")), PLANNERS["fast-downward-opt"])
    assert outcome.status == "error" and "does not support" in outcome.reason


def test_the_self_cancelling_conditional_effect_is_no_real_condition():
    assert "conditional_effects" not in features(load("moveto").domain.actions)
    assert "conditional_effects" in features(load("greet").domain.actions)


def test_auto_picks_a_planner_that_fits():
    assert planner("auto", features(load("rooms-solvable").domain.actions)).name == AUTO_ORDER[0]
    chosen = planner("auto", features(load("greet").domain.actions))
    assert "conditional_effects" in chosen.supports and chosen.optimal


def test_default_planner_solves_the_genuine_conditional_effect_optimally():
    result = api.plan(load("greet"))
    assert result.outcome.status == "solved" and result.cost == 3
    assert [s.action for s in result.outcome.plan] == ["moveTo", "wave"]


def test_the_goal_needs_the_conditional_delete_over_l1():
    """isNear(sofa) is false in the goal: only moveTo's (¬isNear(L1) ← isNear(L1)) does it."""
    result = api.plan(load("moveto"), "fast-downward-opt")
    assert [str(s) for s in result.outcome.plan] == ["moveTo(tv, kitchen)"]


def test_unknown_planner_lists_the_ones_on_offer():
    with pytest.raises(PlannerChoiceError) as e:
        planner("nope")
    assert "fast-downward-opt" in str(e.value) and "auto" in str(e.value)


@pytest.mark.parametrize(
    "up_status, log, expected",
    [
        (S.UNSOLVABLE_PROVEN, "Grounding..\nProblem unsolvable", "unsolvable"),
        (
            S.UNSOLVABLE_PROVEN,
            "SEVERE: java.lang.RuntimeException: bad input\nUnsolvable Problem",
            "error",
        ),
        (S.UNSOLVABLE_INCOMPLETELY, "", "unknown"),
        (S.TIMEOUT, "", "timeout"),
        (S.UNSUPPORTED_PROBLEM, "", "error"),
        (S.INTERNAL_ERROR, "", "error"),
    ],
)
def test_a_status_is_not_believed_on_its_face(up_status, log, expected):
    assert _status(up_status, False, log)[0] == expected


def test_an_enhsp_proof_is_confirmed_and_a_disagreement_wins(monkeypatch):
    """Unit test with scripted calls: ENHSP's "unsolvable" (its heuristic can overflow on
    long plans) is checked by fd-hmax; when fd-hmax finds a plan, that answer is returned."""
    import importlib

    from va2pddl.engines import Outcome, Step

    solve_module = importlib.import_module("va2pddl.engines.solve")

    answers = {
        "enhsp-opt": Outcome("unsolvable", "enhsp-opt", seconds=1.0),
        "fd-hmax": Outcome("solved", "fd-hmax", (Step("a", ()),), True, 2.0),
    }
    monkeypatch.setattr(solve_module, "_solve_once", lambda _prob, p, _t: answers[p.name])
    outcome = solve_module.solve(None, PLANNERS["enhsp-opt"], 10)
    assert outcome.status == "solved" and outcome.seconds == 3.0
    assert "enhsp-opt answered unsolvable, but fd-hmax answered solved" in outcome.reason
    answers["fd-hmax"] = Outcome("unsolvable", "fd-hmax", seconds=2.0)
    assert solve_module.solve(None, PLANNERS["enhsp-opt"], 10).status == "unsolvable"


def test_validation_on_the_plans_part_of_the_problem_still_rejects_a_bad_plan():
    from unified_planning.plans import SequentialPlan

    from va2pddl.engines.solve import _relevant_part, _valid

    task = load("rooms-solvable")
    problem = to_up(task)
    with environment().factory.OneshotPlanner(name="fast-downward") as engine:
        plan = engine.solve(problem).plan
    assert _valid(problem, plan)
    part = _relevant_part(problem, plan)
    assert {a.name for a in part.actions} <= {a.name for a in problem.actions}
    assert len(part.explicit_initial_values) <= len(problem.explicit_initial_values)
    assert not _valid(problem, SequentialPlan(plan.actions[1:]))  # first step gone
    assert not _valid(problem, SequentialPlan(plan.actions[:-1]))  # goal not reached


def test_the_translator_options_of_the_registry_reach_fast_downward():
    """lama-first (stage 0) skips the variable reordering; the option is on the driver's
    command line. The planners of the virtual stages keep it, since the order steers
    their ties and so their explanations."""
    from va2pddl.engines import PLANNERS
    from va2pddl.engines.registry import SKIP_REORDERING
    from va2pddl.pddl import environment

    for name in ("fast-downward",):
        p = PLANNERS[name]
        assert p.translate_options == (SKIP_REORDERING,)
        params = dict(p.params) | {"fast_downward_translate_options": list(p.translate_options)}
        with environment().factory.OneshotPlanner(name=p.engine, params=params) as engine:
            cmd = [str(w) for w in engine._get_cmd("d.pddl", "p.pddl", "plan")]
        at = cmd.index("--translate-options")
        assert cmd[at + 1] == SKIP_REORDERING
    assert PLANNERS["fast-downward-opt"].translate_options == ()  # its UP engine takes none
    assert PLANNERS["fd-greedy"].translate_options == PLANNERS["fd-hmax"].translate_options == ()

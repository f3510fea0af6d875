"""Planners: every registered planner on every template (real planners, no fakes), and the
capabilities the registry claims, checked against what the planners really do."""

from __future__ import annotations

import pytest
from unified_planning.engines import PlanGenerationResultStatus as S

from va2pddl import api
from va2pddl.engines import AUTO_ORDER, PLANNERS
from va2pddl.engines.solve import _status, planner
from va2pddl.errors import PlannerChoiceError
from va2pddl.model import features
from va2pddl.pddl.build import environment, to_up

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
    from va2pddl.engines.solve import solve
    from va2pddl.pddl.build import to_up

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


@pytest.mark.parametrize("name", ["enhsp-opt", "enhsp"])
def test_an_enhsp_proof_is_confirmed_and_a_disagreement_wins(monkeypatch, name):
    """Unit test with scripted calls: ENHSP's "unsolvable" (its heuristic can overflow on
    long plans; up_enhsp takes any exit 0 without a plan for a proof) is checked by fd-hmax,
    for the satisficing entry as for the optimal one; when fd-hmax finds a plan, that answer
    is returned."""
    import importlib

    from va2pddl.engines import Outcome, Step

    solve_module = importlib.import_module("va2pddl.engines.solve")

    answers = {
        name: Outcome("unsolvable", name, seconds=1.0),
        "fd-hmax": Outcome("solved", "fd-hmax", (Step("a", ()),), True, 2.0),
    }
    monkeypatch.setattr(solve_module, "_solve_once", lambda _prob, p, _t: answers[p.name])
    outcome = solve_module.solve(None, PLANNERS[name], 10)
    assert outcome.status == "solved" and outcome.seconds == 3.0
    assert f"{name} answered unsolvable, but fd-hmax answered solved" in outcome.reason
    answers["fd-hmax"] = Outcome("unsolvable", "fd-hmax", seconds=2.0)
    assert solve_module.solve(None, PLANNERS[name], 10).status == "unsolvable"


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
    from va2pddl.pddl.build import environment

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


class _Racer:
    """A scripted member of a race: it answers after `delay` seconds, or at once with
    `killed` when the race kills it."""

    def __init__(self, outcome, delay: float):
        import threading

        self.outcome, self.delay, self.stop = outcome, delay, threading.Event()
        self.running = False


def _scripted_race(monkeypatch, racers: dict):
    import importlib

    from va2pddl.engines import Outcome

    solve_module = importlib.import_module("va2pddl.engines.solve")
    killed: list[str] = []

    def once(_problem, p, _timeout, started=lambda _n, _e: None, _over=None):
        r = racers[p.name]
        r.running = True
        started(p.name, r)
        killed_now = r.stop.wait(r.delay)
        r.running = False
        return Outcome("error", p.name, reason="killed") if killed_now else r.outcome

    def kill(engine):  # as killing a process group: nothing to do once it has ended
        if engine.running and not engine.stop.is_set():
            killed.append(next(n for n, r in racers.items() if r is engine))
            engine.stop.set()

    monkeypatch.setattr(solve_module, "_solve_once", once)
    monkeypatch.setattr(solve_module.up_inside, "kill", kill)
    return solve_module, killed


def test_a_provers_proof_ends_the_race_and_the_other_is_killed(monkeypatch):
    """Unit test of the race with scripted members: fd-blind's proof wins over a lama-first
    still searching, which is killed; the outcome names the prover."""
    from va2pddl.engines import Outcome

    solve_module, killed = _scripted_race(
        monkeypatch,
        {
            "fast-downward": _Racer(Outcome("timeout", "fast-downward"), 30),
            "fd-blind": _Racer(Outcome("unsolvable", "fd-blind", seconds=0.1), 0.1),
        },
    )
    outcome = solve_module.solve(None, PLANNERS["lama+blind"], 60)
    assert outcome.status == "unsolvable" and outcome.planner == "fd-blind"
    assert killed == ["fast-downward"] and outcome.seconds < 10


def test_a_provers_plan_is_not_taken_so_the_reported_plan_is_lamas(monkeypatch):
    from va2pddl.engines import Outcome, Step

    solve_module, killed = _scripted_race(
        monkeypatch,
        {
            "fast-downward": _Racer(Outcome("solved", "fast-downward", (Step("b", ()),)), 0.3),
            "fd-blind": _Racer(Outcome("solved", "fd-blind", (Step("a", ()),)), 0.0),
        },
    )
    outcome = solve_module.solve(None, PLANNERS["lama+blind"], 60)
    assert outcome.planner == "fast-downward" and outcome.plan == (Step("b", ()),)
    assert killed == []


def test_without_a_plan_or_proof_the_race_gives_the_first_members_answer(monkeypatch):
    from va2pddl.engines import Outcome

    solve_module, _ = _scripted_race(
        monkeypatch,
        {
            "fast-downward": _Racer(Outcome("timeout", "fast-downward", reason="t"), 0.2),
            "fd-blind": _Racer(Outcome("error", "fd-blind", reason="memory"), 0.0),
        },
    )
    outcome = solve_module.solve(None, PLANNERS["lama+blind"], 60)
    assert (outcome.status, outcome.planner) == ("timeout", "fast-downward")


_SYMK_LOG = "BOUND: 2147483647 < 2147483647 [0/1 plans], dir: FW\nSearch stopped without"


@pytest.mark.parametrize(
    "log, expected",
    [
        (_SYMK_LOG, "unsolvable"),  # the proved bound reached infinity: all was searched
        ("BOUND: 41 < 2147483647 [0/1 plans]\nSearch stopped without", "unknown"),
        ("", "unknown"),
    ],
)
def test_symk_exit_12_is_a_proof_only_when_its_bound_reached_infinity(log, expected):
    rule = PLANNERS["symk-opt"].proof_in_log
    assert _status(S.UNSOLVABLE_INCOMPLETELY, False, log, rule)[0] == expected
    assert _status(S.UNSOLVABLE_INCOMPLETELY, False, _SYMK_LOG)[0] == "unknown"  # no rule


def test_the_shared_translation_of_fd_greedy_skips_the_reordering_and_engines_shows_it(runner):
    """The one translation that the goal-list calls of a large task share (engines/sas.py)
    takes the registry's shared_translate_options, shown by `va2pddl engines`."""
    from va2pddl.cli import app
    from va2pddl.engines.registry import SKIP_REORDERING

    assert PLANNERS["fd-greedy"].shared_translate_options == (SKIP_REORDERING,)
    r = runner.invoke(app, ["engines"])
    assert r.exit_code == 0
    line = next(ln for ln in r.output.splitlines() if ln.strip().startswith("fd-greedy:"))
    assert f"shared translation: {SKIP_REORDERING}" in line
    line = next(ln for ln in r.output.splitlines() if ln.strip().startswith("lama+blind:"))
    assert "on a large task: fd-ff-first" in line


def test_a_planner_process_gets_what_is_left_of_the_calls_limit():
    """UP gives the process the whole timeout from its own start; with within_deadline it
    gets what is left of the call's limit, so the time before the process (UP writing the
    PDDL files, a race's turn) is inside the limit."""
    import time
    from types import SimpleNamespace

    from unified_planning.engines import pddl_planner

    from va2pddl.engines import up_inside

    engine = SimpleNamespace(_process=None)
    up_inside.within_deadline(engine, time.perf_counter() + 1.0)
    time.sleep(0.5)  # as if the PDDL files took half a second to write
    start = time.perf_counter()
    timed_out, _out, _code = pddl_planner.run_command(engine, ["sleep", "5"], timeout=1.0)
    assert timed_out and time.perf_counter() - start < 0.9
    other = SimpleNamespace(_process=None)  # no deadline: UP's own timeout
    start = time.perf_counter()
    timed_out, _out, _code = pddl_planner.run_command(other, ["sleep", "5"], timeout=0.3)
    assert timed_out and time.perf_counter() - start >= 0.3

"""Translate once, search many times (engines/sas.py) against the UP path, on the same
tasks and with the real Fast Downward."""

from __future__ import annotations

from dataclasses import replace

import pytest

from va2pddl import api
from va2pddl.dsl.syntax import Atom, Not
from va2pddl.engines import PLANNERS, sas
from va2pddl.engines.solve import solve
from va2pddl.model import Task
from va2pddl.orchestrate import Caller, orchestrate
from va2pddl.pddl.build import to_up
from va2pddl.virtual import disable, disabled_grounds

from .conftest import TEMPLATES, load

#: tasks whose goal-list calls the comparison makes: (domain, problem, no_virtual)
TASKS = {
    "rooms-case2": ("rooms/domain.va", "rooms/case2.va", ()),
    "rooms-one-hand": ("rooms/domain.va", "rooms/one_hand.va", ()),
    "logistics-no-city": ("pddl/logistics/domain.pddl", "pddl/logistics/problem_no_city.pddl", ()),
    "gripper-no-drop": ("pddl/gripper/domain_no_drop.pddl", "pddl/gripper/problem.pddl", ()),
}


def _task(name: str) -> tuple[Task, object]:
    d, p, no = TASKS[name]
    task = api.load(TEMPLATES / d, TEMPLATES / p)
    return task, api.virtual(task, None, no)


def _goals(task: Task) -> list[Atom | Not]:
    """Goals for single calls: the task's own goal atoms, each alone, and the negation
    of each."""
    goal = [g for g in task.problem.goal if isinstance(g, Atom)]
    return goal + [Not(g) for g in goal]


def _up_path(task, vset, goal, p):
    one = Task(task.domain, replace(task.problem, goal=(goal,)))
    t, kept = disable(one, vset.all, (goal,))
    problem = to_up(t, task.domain.actions + kept)
    return problem, solve(problem, p)


@pytest.mark.parametrize("name", sorted(TASKS))
def test_a_search_of_the_shared_sas_task_answers_as_the_up_path(name):
    """For each goal (with its own virtual actions off), the search of the SAS task
    translated once gives the UP path's status and, with the optimal fd-hmax, a plan of
    the same cost; each plan is replayed on the call's own problem by UP's validator."""
    task, vset = _task(name)
    p = PLANNERS["fd-hmax"]
    goals = _goals(task)
    first = Task(task.domain, replace(task.problem, goal=(goals[0],)))
    t = sas.translate(to_up(first, task.domain.actions + vset.all), (), None)
    assert isinstance(t, sas.Translated)
    compared = 0
    for g in goals:
        problem, up = _up_path(task, vset, g, p)
        off = disabled_grounds(vset.all, (g,))
        atom, positive = (g.atom, False) if isinstance(g, Not) else (g, True)
        lit = (atom.pred, positive, tuple(map(str, atom.args)))
        o = sas.search(t, problem, (lit,), {t.operator(g) for g in off}, p, None)
        if o is None:  # not in the SAS task (a negation of a many-valued variable)
            continue
        compared += 1
        assert o.status == up.status, g
        if o.status == "solved":
            assert task.plan_cost(o.plan, vset.all) == task.plan_cost(up.plan, vset.all), g
    assert compared >= len(goals) // 2


def test_the_sas_task_written_with_its_own_goal_and_every_operator_is_the_translators(tmp_path):
    """Cutting the SAS file and writing it again loses nothing."""
    task, vset = _task("rooms-case2")
    t = sas.translate(to_up(task, task.domain.actions + vset.all), (), None)
    assert isinstance(t, sas.Translated)
    start, end = t.goal_at
    lines = t.text[start:end].splitlines()[2:-2]
    goal = [tuple(int(x) for x in ln.split()) for ln in lines]
    out = tmp_path / "task.sas"
    t.write(out, goal, set())
    assert out.read_text() == t.text
    t.write(out, goal, {t.operators[0][0]})
    assert out.read_text().count("begin_operator") == len(t.operators) - 1


def test_a_goal_outside_the_sas_task_takes_the_up_path():
    task, vset = _task("rooms-case2")
    t = sas.translate(to_up(task, task.domain.actions + vset.all), (), None)
    assert isinstance(t, sas.Translated)
    problem = to_up(task, task.domain.actions + vset.all)
    nowhere = ("robAt", True, ("no-such-room",))
    assert sas.search(t, problem, (nowhere,), set(), PLANNERS["fd-hmax"], None) is None


def test_a_run_that_shares_its_translation_gives_the_same_kind_of_explanation(monkeypatch):
    """The fast mode's goal-list loop on the one-hand task, with and without sharing: the
    same verdict (the ties of fd-greedy may break otherwise, so the ring may differ), and
    one translation for each task its goal-list calls are made on (the pruned one, and the
    unpruned one of a retry) instead of one per call."""
    translations = []
    real = sas.translate

    def counted(*a, **k):
        translations.append(1)
        return real(*a, **k)

    monkeypatch.setattr(sas, "translate", counted)
    runs = []
    for share in (False, True):
        task = load("rooms-one-hand")
        vset = api.virtual(task, None, ())
        first, p = api._planners(task, vset, "auto", "fast")
        c = Caller(task, vset, solve, p, first, prune=True, share=share)
        runs.append(orchestrate(c))
    plain, shared = runs
    goal_list = [c for c in shared.calls if c.stage == 2 and c.purpose in ("stage", "unpruned")]
    bases = {c.purpose for c in goal_list}
    assert len(translations) == len(bases) < len(goal_list)
    recorded = [c for c in shared.calls if c.purpose == "translation"]
    assert len(recorded) == len(translations) and all(c.status == "done" for c in recorded)
    assert not any(c.purpose == "translation" for c in plain.calls)
    assert shared.verdict == plain.verdict == "layout"
    assert shared.goal_list[0] == plain.goal_list[0]


def test_only_fast_downward_searches_run_on_a_sas_file():
    assert sas.search_config(PLANNERS["fd-greedy"]) is not None
    assert sas.search_config(PLANNERS["fd-hmax"]) is not None
    assert sas.search_config(PLANNERS["fast-downward-opt"]) is None  # its own engine
    assert sas.search_config(PLANNERS["fast-downward"]) is None  # an alias, lama-first
    assert sas.search_config(PLANNERS["lama+blind"]) is None
    assert sas.search_config(PLANNERS["enhsp-opt"]) is None


@pytest.mark.parametrize("threshold, shared", [(None, False), (1, True)])
def test_by_default_only_a_task_with_many_reachable_atoms_shares(monkeypatch, threshold, shared):
    """share=None (the default) shares where pruning found at least SHARE_ATOMS atoms
    reachable: not on the small one-hand task, unless the threshold is lowered."""
    from va2pddl.orchestrate import calls

    if threshold is not None:
        monkeypatch.setattr(calls, "SHARE_ATOMS", threshold)
    translations = []
    real = sas.translate
    monkeypatch.setattr(sas, "translate", lambda *a, **k: translations.append(1) or real(*a, **k))
    task = load("rooms-one-hand")
    vset = api.virtual(task, None, ())
    first, p = api._planners(task, vset, "auto", "fast")
    run = orchestrate(Caller(task, vset, solve, p, first, prune=True, share=None))
    assert run.verdict == "layout"
    assert bool(translations) == shared


def test_a_re_check_with_only_some_virtual_steps_answers_on_the_shared_task_as_on_up():
    """After a shared run, `restricted` (the re-checks' call) searches the shared SAS task
    with every other virtual operator left out: with the plan's own virtual steps a plan
    exists, with none of them there is none (stage 0's proof), as on the UP path; an
    allowed step that the SAS task lacks takes the UP path."""
    from va2pddl.orchestrate.checks import grounds

    task = load("rooms-case2")
    vset = api.virtual(task, None, ())
    first, p = api._planners(task, vset, "auto", "fast")
    shared = Caller(task, vset, solve, p, first, prune=True, share=True)
    run = orchestrate(shared)
    plain = Caller(task, vset, solve, p, first, prune=True, share=False)
    goal = run.goal_list[-1]
    steps = frozenset(grounds(run.plan, vset))
    assert steps
    for allowed, expected in ((steps, "solved"), (frozenset(), "unsolvable")):
        assert shared._shared_restricted(2, goal, allowed) is not None
        a = shared.restricted(2, goal, allowed, "minimise")
        b = plain.restricted(2, goal, allowed, "minimise")
        assert a.status == b.status == expected
    t = next(iter(shared._translated.values()))
    assert t.all_but(set(vset.by_name), frozenset({("semi_e_robAt", ("nowhere",))})) is None
    off = t.all_but(set(vset.by_name), steps)
    assert off and not {t.operator(g) for g in steps} & off

"""virtual.prune: the fast mode's pruning, by the guard that takes fewer facts (issue 13).

The translator is real: both encodings of the same pruning must give the same SAS file."""

from __future__ import annotations

from dataclasses import replace
from itertools import product

import pytest

from va2pddl import tasks
from va2pddl.bench.worlds import corridor_world
from va2pddl.engines import sas
from va2pddl.model import Task
from va2pddl.pddl.build import to_up
from va2pddl.reach import relaxed_reachable
from va2pddl.virtual import DISABLED_PREFIX, UNREACHED_PREFIX, disable, prune

from .conftest import TEMPLATES


@pytest.fixture(scope="module")
def corridor(tmp_path_factory):
    world = corridor_world(8, False)
    problem = tmp_path_factory.mktemp("corridor") / "corridor8.va"
    problem.write_text(world.problem)
    task = tasks.load(TEMPLATES / world.domain, problem)
    vset = tasks.virtual(task, None, ("robAt",))
    reach, _ = relaxed_reachable(task)
    assert reach is not None
    return task, vset, reach


def _guards(task: Task, prefix: str) -> set[str]:
    assert task.problem is not None
    return {f.pred for f in task.problem.init if f.pred.startswith(prefix)}


def test_each_schema_takes_the_guard_with_fewer_facts(corridor):
    task, vset, reach = corridor
    pruned, _ = prune(task, vset.semi, reach)
    # isPlaced: 7 keys x 8 tables, most of them reachable; doorStatus: 7 x 2 and isHeld: 7,
    # each with one unreached (door7 opened, key7 held: key7 lies behind door7)
    assert _guards(pruned, UNREACHED_PREFIX) == {
        UNREACHED_PREFIX + "semi_e_isPlaced",
        UNREACHED_PREFIX + "semi_e_doorStatus",
        UNREACHED_PREFIX + "semi_e_isHeld",
    }
    facts = {str(f) for f in pruned.problem.init if f.pred.startswith(UNREACHED_PREFIX)}
    assert {f for f in facts if "isPlaced" not in f} == {
        f"{UNREACHED_PREFIX}semi_e_doorStatus(door7,opened)",
        f"{UNREACHED_PREFIX}semi_e_isHeld(key7,hand1)",
    }
    # handStatus(hand1, empty) is reached, handStatus(hand1, full) not: one fact either way
    assert _guards(pruned, DISABLED_PREFIX) == {DISABLED_PREFIX + "semi_e_handStatus"}
    objects = {
        p: {str(f.args[0]) for f in task.problem.init if f.pred == p} for p in ("key", "table")
    }
    reached = {tuple(map(str, a.args)) for a in reach if a.pred == "isPlaced"}
    unreached = {
        tuple(map(str, f.args))
        for f in pruned.problem.init
        if f.pred == UNREACHED_PREFIX + "semi_e_isPlaced"
    }
    assert unreached and not unreached & reached
    assert unreached | reached == set(product(objects["key"], objects["table"]))
    assert len(pruned.problem.init) < len(disable(task, vset.semi, tuple(reach))[0].problem.init)


def test_both_guards_give_the_translator_the_same_ground_task(corridor):
    task, vset, reach = corridor
    assert task.problem is not None
    texts = []
    for base, semi in (
        prune(task, vset.semi, reach),
        disable(task, vset.semi, tuple(sorted(reach, key=str))),
    ):
        assert base.problem is not None
        whole = Task(base.domain, replace(base.problem, goal=task.problem.goal))
        t = sas.translate(to_up(whole, task.domain.actions + vset.full + semi), (), 120)
        assert isinstance(t, sas.Translated)
        texts.append(t.text)
    assert texts[0] == texts[1]


def test_nothing_reached_switches_nothing_off(corridor):
    task, vset, _ = corridor
    assert prune(task, vset.semi, ()) == (task, vset.semi)

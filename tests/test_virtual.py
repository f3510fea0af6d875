"""Virtual actions (Algorithm 1): kinds, names, preconditions, costs and the counts of the paper."""

from __future__ import annotations

import json

import pytest

from va2pddl import api
from va2pddl.cli import app
from va2pddl.dsl.parser import parse
from va2pddl.errors import Va2pddlError
from va2pddl.model import FULL, SEMI, build
from va2pddl.virtual import default_max_steps, virtual_actions

from .conftest import load, template


def test_full_domain_has_the_papers_ten_semi_virtual_actions():
    vset = api.virtual(load("rooms-case2"))
    assert len(vset.semi) == 10 and not vset.full
    assert {a.name for a in vset.semi} == {
        f"semi_{p}_{s}"
        for p in "ed"
        for s in ("doorStatus", "handStatus", "isPlaced", "isHeld", "robAt")
    }


def test_without_open_door_the_door_status_actions_are_full():
    vset = api.virtual(load("rooms-case1"))
    assert sorted(a.name for a in vset.full) == ["full_d_doorStatus", "full_e_doorStatus"]
    assert len(vset.semi) == 8


def test_preconditions_effects_and_costs_follow_table_4():
    vset = virtual_actions(load("rooms-case1").domain, max_steps=50)
    e = next(a for a in vset.full if a.name == "full_e_doorStatus")
    d = next(a for a in vset.full if a.name == "full_d_doorStatus")
    assert str(e.precondition) == "door(A) & doorStatusValue(B) & not doorStatus(A,B)"
    assert str(e.effects[0]) == "doorStatus(A,B)" and str(d.effects[0]) == "-doorStatus(A,B)"
    assert str(d.precondition) == "door(A) & doorStatusValue(B) & doorStatus(A,B)"
    assert e.cost == 1 * 50 * 50 and vset.semi[0].cost == 1 * 50
    assert e.kind == FULL and vset.semi[0].kind == SEMI


def test_c_is_the_largest_normal_cost():
    vset = virtual_actions(load("greet").domain, max_steps=10)  # wave costs 2
    assert vset.c == 2 and {a.cost for a in vset.semi} == {20}


def test_a_conditional_effect_makes_its_literal_semi():
    vset = api.virtual(load("greet"))
    kinds = {a.name: a.kind for a in vset.all}
    assert kinds["semi_e_greeted"] == SEMI  # only wave's conditional effect yields it
    assert kinds["full_d_greeted"] == FULL
    assert kinds["semi_d_isNear"] == SEMI  # moveTo's (¬isNear(L1) ← isNear(L1))


def test_novirtual_in_the_file_and_no_virtual_on_the_command_line_agree():
    from_file = api.virtual(load("rooms-case3"))
    d, p = template("rooms-case3")
    text = d.read_text().replace("novirtual robAt", "robAt")
    flag = virtual_actions(build(parse(text, "x.va")).domain, 100, ("robAt",))
    assert [a.name for a in from_file.all] == [a.name for a in flag.all]
    assert not any("robAt" in a.name for a in flag.all) and len(flag.semi) == 8


def test_no_virtual_of_an_unknown_predicate_is_an_error():
    with pytest.raises(Va2pddlError, match="not a dynamic predicate"):
        api.virtual(load("rooms-case2"), no_virtual=("room",))


def test_default_n_exceeds_the_normal_plan_of_a_252_room_corridor():
    """A 252-room corridor needs more than 1000 normal steps (4 objects a room)."""
    assert default_max_steps(4 * 252) == 4032
    assert default_max_steps(3) == 100


def test_virtual_json_lists_the_documented_keys(runner):
    d, _ = template("rooms-case1")
    result = runner.invoke(app, ["virtual", str(d), "--format", "json", "--max-steps", "10"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)
    assert set(rows[0]) == {
        "name",
        "kind",
        "polarity",
        "predicate",
        "parameters",
        "precondition",
        "effect",
        "cost",
        "requirement_from",
    }
    full = [r for r in rows if r["kind"] == "full"]
    assert [(r["name"], r["polarity"], r["predicate"], r["cost"]) for r in full] == [
        ("full_e_doorStatus", "e", "doorStatus", 100),
        ("full_d_doorStatus", "d", "doorStatus", 100),
    ]


@pytest.mark.parametrize(
    "kinds, expect",
    [
        ("none", set()),
        ("full", {"full_e_doorstatus"}),
        ("semi", {"semi_e_robat"}),
        ("all", {"full_e_doorstatus", "semi_e_robat"}),
    ],
)
def test_compile_writes_the_virtual_actions_asked_for(kinds, expect, tmp_path, runner):
    d, p = template("rooms-case1")
    result = runner.invoke(
        app, ["compile", str(d), str(p), "-o", str(tmp_path), "--virtual", kinds]
    )
    assert result.exit_code == 0, result.output
    domain = (tmp_path / "domain.pddl").read_text()
    for name in ("full_e_doorstatus", "semi_e_robat"):
        assert (f"(:action {name}" in domain) == (name in expect)


def test_only_the_virtual_actions_whose_literal_is_asked_for_are_of_use():
    """In the rooms world no precondition or goal reads a negated atom, so no semi_d_
    action is of use; each semi_e_ one is (issue 13)."""
    from va2pddl.virtual import asked_for, of_use

    task = load("rooms-case2")
    vset = api.virtual(task)
    asked = asked_for(task)
    assert ("doorStatus", True) in asked and ("robAt", True) in asked
    assert not any(not positive for _p, positive in asked)
    kept = of_use(vset.all, asked)
    assert {a.name for a in kept} == {a.name for a in vset.all if a.name.startswith("semi_e_")}


def test_a_negated_goal_makes_the_delete_virtual_action_of_use():
    """gripper reads every atom positively only; a goal `not at(Ball1, roomA)` asks for
    the negation of `at`."""
    from dataclasses import replace

    from va2pddl.dsl.syntax import Atom, Const, Not
    from va2pddl.model import Task
    from va2pddl.virtual import asked_for, of_use

    from .conftest import TEMPLATES

    task = api.load(TEMPLATES / "pddl/gripper/domain.pddl", TEMPLATES / "pddl/gripper/problem.pddl")
    goal = (Not(Atom("at", (Const("Ball1"), Const("roomA")))),)
    negated = Task(task.domain, replace(task.problem, goal=goal))
    names = {a.name for a in of_use(api.virtual(negated).all, asked_for(negated))}
    assert any(n.startswith("semi_d_at") for n in names)
    names = {a.name for a in of_use(api.virtual(task).all, asked_for(task))}
    assert not any(n.startswith("semi_d_") for n in names)


def test_an_atom_that_an_effect_condition_reads_keeps_both_virtual_actions():
    """lit(T) is read only by a conditional effect: without a step that deletes it, the
    effect could fire where it did not, so the virtual action that deletes it (full_d_lit:
    no action deletes lit) stays of use; nothing reads not done(T), so the one that
    deletes done does not."""
    from va2pddl.virtual import asked_for, of_use

    text = """
static { thing(T). }
dynamic { lit(T) : thing(T). done(T) : thing(T). }
action { name: light(T). precondition: thing(T). effect: lit(T). }
action { name: finish(T). precondition: thing(T). effect: (done(T) <- lit(T)). }
init { thing(a). }
goal { done(a). }
"""
    task = build(parse(text, "x.va"))
    asked = asked_for(task)
    assert ("lit", True) in asked and ("lit", False) in asked
    kept = {(a.target.predicate, a.target.positive) for a in of_use(api.virtual(task).all, asked)}
    assert kept == {("lit", True), ("lit", False), ("done", True)}

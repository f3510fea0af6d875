"""PDDL in: reading with UP's PDDLReader, inferred requirements, and the flaws explained.

The acceptance tests run the real planner on the PDDL templates (gripper untyped,
blocksworld typed, logistics typed with costs), each with one injected flaw.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.cli import app
from va2pddl.dsl.syntax import conjuncts
from va2pddl.errors import Va2pddlError

from .conftest import TEMPLATES

PDDL = TEMPLATES / "pddl"


def task(domain: str, problem: str | None = None):
    return api.load(PDDL / domain, PDDL / problem if problem else None)


def test_gripper_keeps_the_names_as_the_file_writes_them():
    t = task("gripper/domain.pddl", "gripper/problem.pddl")
    assert "Ball1" in t.problem.objects and "roomA" in t.problem.objects
    assert [str(g) for g in t.problem.goal][0] == "at(Ball1,roomB)"


def test_static_predicates_are_those_in_no_effect():
    t = task("gripper/domain.pddl", "gripper/problem.pddl")
    assert {p.name for p in t.domain.predicates if p.static} == {"room", "ball", "gripper"}
    assert {p.name for p in t.domain.dynamic} == {"at-robby", "at", "free", "carry"}


def test_untyped_requirements_come_from_the_unary_static_preconditions():
    d = task("gripper/domain.pddl", "gripper/problem.pddl").domain
    assert str(d.predicate("at").requirement) == "ball(b) & room(r)"
    assert d.predicate("at").inferred == ("static", "static")
    assert str(d.predicate("carry").requirement) == "ball(b) & gripper(g)"
    assert api.warnings(Task := task("gripper/domain.pddl", "gripper/problem.pddl")) == []
    assert Task.domain.predicate("at-robby").universal == ()


def test_typed_requirements_come_from_the_types():
    d = task("logistics/domain.pddl", "logistics/problem.pddl").domain
    assert str(d.predicate("in-truck").requirement) == "package(p) & truck(t)"
    assert d.predicate("at").inferred == ("type", "type")
    # a type with every object narrows nothing, and is no reason to warn
    bw = task("blocksworld/domain.pddl", "blocksworld/problem.pddl")
    assert bw.domain.predicate("on").inferred == ("type", "type") and api.warnings(bw) == []


def test_an_argument_nothing_narrows_ranges_over_every_object_with_a_warning(tmp_path):
    d = tmp_path / "d.pddl"
    d.write_text(
        "(define (domain w) (:predicates (p ?x) (q ?x))"
        " (:action a :parameters (?x) :precondition (q ?x) :effect (and (p ?x) (not (q ?x)))))"
    )
    t = api.load(d)
    assert t.domain.predicate("p").inferred == ("universe",)
    assert any("narrows x of p;" in w for w in api.warnings(t))


def test_action_costs_are_read_from_the_increase_effects():
    t = task("logistics/domain.pddl", "logistics/problem.pddl")
    costs = {a.name: a.cost for a in t.domain.actions}
    assert costs == {
        "load-truck": 1,
        "unload-truck": 1,
        "load-plane": 1,
        "unload-plane": 1,
        "drive": 2,
        "fly": 5,
    }


def test_equality_quantifiers_and_implications_are_rewritten(tmp_path):
    d = tmp_path / "d.pddl"
    d.write_text(
        "(define (domain e) (:requirements :adl) (:types t)"
        " (:predicates (p ?x - t) (q ?x - t) (s ?x - t))"
        " (:action a :parameters (?x - t ?y - t)"
        "  :precondition (and (not (= ?x ?y)) (forall (?z - t) (imply (s ?z) (q ?z))))"
        "  :effect (and (p ?x) (forall (?z - t) (when (q ?z) (not (q ?z)))))))"
    )
    p = tmp_path / "p.pddl"
    p.write_text(
        "(define (problem e1) (:domain e) (:objects o1 o2 - t)"
        " (:init (s o1) (q o1)) (:goal (p o1)))"
    )
    t = api.load(d, p)
    (a,) = t.domain.actions
    # s is static: s(o1) holds and s(o2) does not, so the forall leaves q(o1) alone
    assert str(a.precondition) == "not va_equal(x,y) & q(o1)"
    assert api.plan(t).outcome.status == "solved"


@pytest.mark.parametrize(
    "domain, problem, status, expected",
    [
        ("gripper/domain.pddl", "gripper/problem.pddl", "solved", None),
        ("gripper/domain_no_drop.pddl", "gripper/problem.pddl", "lack_of_action", "full_e_at"),
        ("gripper/domain.pddl", "gripper/problem_nowhere.pddl", "layout", "Ball3"),
        ("gripper/domain.pddl", "gripper/problem_no_ball_fact.pddl", "static_unmet", "ball(Ball3)"),
        ("blocksworld/domain.pddl", "blocksworld/problem.pddl", "solved", None),
        (
            "blocksworld/domain_no_stack.pddl",
            "blocksworld/problem.pddl",
            "lack_of_action",
            "full_e_on",
        ),
        ("blocksworld/domain.pddl", "blocksworld/problem_cycle.pddl", "layout", "clear(C)"),
        ("logistics/domain.pddl", "logistics/problem.pddl", "solved", None),
        (
            "logistics/domain_no_load_plane.pddl",
            "logistics/problem.pddl",
            "lack_of_action",
            "full_e_in-plane",
        ),
        (
            "logistics/domain.pddl",
            "logistics/problem_no_truck.pddl",
            "layout",
            "at(truck2,office1)",
        ),
        (
            "logistics/domain.pddl",
            "logistics/problem_no_city.pddl",
            "static_unmet",
            "in-city(office2,?c)",
        ),
    ],
)
def test_each_injected_flaw_yields_its_explanation(domain, problem, status, expected):
    e = api.explain(task(domain, problem), "fast-downward-opt", timeout=120)
    assert e.status == status, e.text
    if status == "lack_of_action":
        assert e.virtual_steps and {s.action for s in e.virtual_steps} == {expected}
    elif status == "layout":
        assert e.ring is not None and any(expected in g.replace(" ", "") for g in e.ring)
    elif status == "static_unmet":
        assert expected in e.static_unmet
    else:
        assert all(s.kind == "normal" for s in e.plan)


def test_the_lack_of_action_names_the_missing_literals():
    e = api.explain(task("gripper/domain_no_drop.pddl", "gripper/problem.pddl"), timeout=120)
    assert sorted(str(s) for s in e.virtual_steps) == [
        f"full_e_at(Ball{i}, roomB)" for i in (1, 2, 3)
    ]


# -- refused with a position, never a traceback ------------------------------------------


def _error(tmp_path: Path, domain: str, problem: str | None = None) -> Va2pddlError:
    d = tmp_path / "d.pddl"
    d.write_text(domain)
    p = None
    if problem is not None:
        p = tmp_path / "p.pddl"
        p.write_text(problem)
    with pytest.raises(Va2pddlError) as info:
        api.load(d, p)
    return info.value


@pytest.mark.parametrize(
    "text, where, words",
    [
        (
            "(define (domain x)\n (:durative-action a :parameters ()\n"
            "  :duration (= ?duration 1) :condition () :effect ()))",
            (2, 3),
            "durative actions are not supported",
        ),
        (
            "(define (domain x) (:predicates (p) (q))\n  (:derived (q) (p)))",
            (2, 4),
            "derived predicates are not supported",
        ),
        (
            "(define (domain x) (:predicates (p))\n (:functions (fuel))\n"
            " (:action a :parameters () :precondition (p) :effect (increase (fuel) 1)))",
            (2, 15),
            "numeric fluent fuel is not supported",
        ),
        (
            "(define (domain x) (:predicates (p))\n (:action a :parameters ()\n"
            "  :precondition (and (p) :effect (p)))",
            (3, 39),
            "PDDL syntax error",
        ),
    ],
)
def test_unsupported_features_and_syntax_errors_are_refused_at_their_position(
    tmp_path, text, where, words
):
    e = _error(tmp_path, text)
    assert e.span is not None and (e.span.line, e.span.column) == where, str(e)
    assert words in e.message


def test_a_disjunctive_goal_is_refused(tmp_path):
    e = _error(
        tmp_path,
        "(define (domain x) (:predicates (p) (q)) (:action a :parameters () :effect (p)))",
        "(define (problem y) (:domain x)\n (:init) (:goal (or (p) (q))))",
    )
    assert "conjunction of literals" in e.message and e.span.line == 2


def test_a_dsl_domain_with_a_pddl_problem_is_refused(tmp_path):
    p = tmp_path / "p.pddl"
    p.write_text("(define (problem y) (:domain x) (:init) (:goal (p)))")
    with pytest.raises(Va2pddlError, match="give both in one language"):
        api.load(TEMPLATES / "rooms/domain.va", p)


def test_the_cli_reports_a_pddl_error_without_a_traceback(runner, tmp_path):
    d = tmp_path / "d.pddl"
    d.write_text("(define (domain x) (:predicates (p))\n (:derived (p) (p)))")
    result = runner.invoke(app, ["explain", str(d)])
    assert result.exit_code == 2
    assert f"{d}:2:3: derived predicates are not supported" in result.output
    assert "Traceback" not in result.output


def test_virtual_shows_what_was_inferred(runner):
    result = runner.invoke(
        app, ["virtual", str(PDDL / "gripper/domain.pddl"), str(PDDL / "gripper/problem.pddl")]
    )
    assert result.exit_code == 0, result.output
    assert "at(b, r): ball(b) & room(r)  [b by static, r by static]" in result.stdout
    rows = json.loads(
        runner.invoke(app, ["virtual", str(PDDL / "gripper/domain.pddl"), "-f", "json"]).stdout
    )
    assert next(r for r in rows if r["name"] == "semi_e_at")["requirement_from"] == {
        "b": "static",
        "r": "static",
    }


def test_compile_round_trips_and_keeps_the_virtual_operators(runner, tmp_path):
    d, p = PDDL / "logistics/domain.pddl", PDDL / "logistics/problem.pddl"
    result = runner.invoke(
        app, ["compile", str(d), str(p), "--virtual", "all", "-o", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    original, back = api.load(d, p), api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    vset = api.virtual(original)
    assert len(back.domain.actions) == len(original.domain.actions) + len(vset.all)
    # the compiled task has the same optimal cost as the original (virtual steps cost more)
    assert api.plan(back).cost == api.plan(original).cost == 26


def test_a_goal_predicate_that_no_action_changes_is_a_lack_of_action(tmp_path):
    """Its only add effect removed, `lit` would be static, with no virtual action, and the
    run would end unexplained; a goal predicate is dynamic, so the false goal atom is the
    cause."""
    (tmp_path / "d.pddl").write_text(
        "(define (domain lights) (:requirements :typing) (:types light)"
        " (:predicates (wired ?l - light) (lit ?l - light))"
        " (:action wire :parameters (?l - light) :precondition (not (wired ?l))"
        " :effect (wired ?l)))"
    )
    (tmp_path / "p.pddl").write_text(
        "(define (problem one) (:domain lights) (:objects lamp1 - light)"
        " (:init) (:goal (and (wired lamp1) (lit lamp1))))"
    )
    e = api.explain(api.load(tmp_path / "d.pddl", tmp_path / "p.pddl"))
    assert (e.status, e.stage) == ("lack_of_action", 1)
    assert [str(s) for s in e.virtual_steps] == ["full_e_lit(lamp1)"]
    assert "no action makes lit(lamp1) true" in e.text


def test_an_achiever_blocked_by_a_type_alone_is_no_cause():
    """Stage 3 on the logistics city without in-city: unload-truck(truck1, ...) needs
    package(truck1) and fly(truck1, ...) airplane(truck1), types that never hold of a
    truck; only the missing fact is reported."""
    d = TEMPLATES / "pddl/logistics/domain.pddl"
    e = api.explain(api.load(d, TEMPLATES / "pddl/logistics/problem_no_city.pddl"))
    assert e.status == "static_unmet" and e.static_unmet == ("in-city(office2,?c)",)
    assert e.goal_list[-1] == "at(truck1,office2)"


def test_without_statically_blocked_atoms_no_cause_then_with_them():
    """at(truck1, office2) is statically blocked (office2 is in no city): with
    --blocked-last the goal list goes without it, takes truck2 (stuck at office2) and ends
    with no cause; the virtual stages then run again with it and find the missing fact."""
    d = TEMPLATES / "pddl/logistics/domain.pddl"
    task = api.load(d, TEMPLATES / "pddl/logistics/problem_no_city.pddl")
    e = api.explain(task, blocked_last=True)
    assert e.status == "static_unmet" and e.static_unmet == ("in-city(office2,?c)",)
    assert "without the statically blocked atoms the goal list found no cause" in e.notes
    goals = [c.goal for c in e.calls if c.stage == 2]
    assert goals[0].endswith("[pruned, blocked atoms off]")
    assert goals[-1] == "at(truck1,office2)"


LIFTS = (
    "(define (domain lifts) (:requirements :typing) (:types lift floor)"
    " (:predicates (at ?l - lift ?f - floor) (serves ?l - lift ?f - floor)"
    "  (above ?a - floor ?b - floor))"
    " (:action up :parameters (?l - lift ?a - floor ?b - floor)"
    "  :precondition (and (at ?l ?a) (above ?a ?b) (serves ?l ?b))"
    "  :effect (and (at ?l ?b) (not (at ?l ?a))))"
    " (:action down :parameters (?l - lift ?a - floor ?b - floor)"
    "  :precondition (and (at ?l ?a) (above ?b ?a) (serves ?l ?b))"
    "  :effect (and (at ?l ?b) (not (at ?l ?a)))))"
)


def _lifts(tmp_path, init: str):
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(LIFTS)
    p.write_text(
        "(define (problem l1) (:domain lifts) (:objects l - lift f0 f1 f2 - floor)"
        f" (:init (above f0 f1) (above f1 f2) (above f0 f2) {init}) (:goal (at l f0)))"
    )
    return api.load(d, p)


def test_a_relation_every_adder_requires_joins_the_requirement(tmp_path):
    # every action that adds at(?l, ?f) requires serves(?l, ?f): a virtual step may not
    # put a lift on a floor it does not serve
    t = _lifts(tmp_path, "(at l f1) (serves l f1) (serves l f2)")
    assert str(t.domain.predicate("at").requirement) == "lift(l) & floor(f) & serves(l,f)"
    semi = next(v for v in api.virtual(t).semi if v.name == "semi_e_at")
    assert "serves(l,f)" in str(semi.precondition)
    # the goal at(l, f0) is then out of every step's reach, and stage 3 names the fact
    e = api.explain(t, missing_fact=False)
    assert e.status == "static_unmet"
    assert "serves(l,f0)" in e.static_unmet


def test_a_relation_an_initial_fact_breaks_is_not_required(tmp_path):
    t = _lifts(tmp_path, "(at l f1) (serves l f2)")  # the lift stands where it serves not
    assert str(t.domain.predicate("at").requirement) == "lift(l) & floor(f)"
    assert "serves" not in str(api.load(tmp_path / "d.pddl").domain.predicate("at").requirement)


CARDS = (
    "(define (domain cards) (:predicates (on ?a ?b) (clear ?a) (stacks ?a ?b) (next ?n ?m)"
    "  (free ?n) (made ?x))"
    " (:action move :parameters (?a ?b ?c ?n ?m)"
    "  :precondition (and (on ?a ?b) (clear ?a) (clear ?c) (stacks ?a ?c) (free ?n) (next ?n ?m))"
    "  :effect (and (on ?a ?c) (clear ?b) (not (on ?a ?b)) (not (clear ?c))"
    "   (free ?m) (not (free ?n))))"
    " (:action make :parameters (?x) :precondition (free ?x) :effect (made ?x)))"
)


def test_untyped_positions_hold_the_objects_that_can_stand_there(tmp_path):
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(CARDS)
    p.write_text(
        "(define (problem c1) (:domain cards) (:objects c1 c2 c3 n0 n1)"
        " (:init (on c1 c2) (clear c1) (clear c3) (stacks c1 c3) (free n0) (next n0 n1))"
        " (:goal (on c1 c3)))"
    )
    t = api.load(d, p)
    on = t.domain.predicate("on")
    assert on.inferred == ("kind", "kind") and on.universal == ()
    kind = {
        a.pred: sorted(str(f.args[0]) for f in t.problem.init if f.pred == a.pred)
        for a in conjuncts(on.requirement)
    }
    # cards, never the numbers that `free` and `next` hold
    assert kind == {"va_kind_on_1": ["c1", "c2", "c3"]}
    assert [str(a) for a in conjuncts(t.domain.predicate("free").requirement)] == [
        "va_kind_free_1(n)"
    ]
    # `made` takes what `free` holds: the numbers
    assert str(t.domain.predicate("made").requirement) == "va_kind_free_1(x)"
    assert api.plan(t).outcome.status == "solved"
    assert not any("narrows" in w for w in api.warnings(t))


def test_a_position_an_unbound_variable_fills_stays_every_object(tmp_path):
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(
        "(define (domain u) (:predicates (p ?x) (q ?x))"
        " (:action a :parameters (?x ?y) :precondition (q ?x) :effect (p ?y)))"
    )
    p.write_text("(define (problem u1) (:domain u) (:objects o1 o2) (:init (q o1)) (:goal (p o2)))")
    t = api.load(d, p)
    # ?y is bound by no precondition: p may hold of any object
    assert t.domain.predicate("p").inferred == ("universe",)
    assert any("narrows x of p;" in w for w in api.warnings(t))

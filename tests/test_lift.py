"""Ground lacks of one predicate and polarity told as one lifted cause (va2pddl/lift.py):
the grouping itself, and a real explain run whose three missing loads are one cause."""

from __future__ import annotations

import json

from va2pddl import api
from va2pddl.bench.score import groups
from va2pddl.dsl.syntax import Atom, Const, Not
from va2pddl.lift import lifted, shown, values_text


def _atom(pred: str, *args: str) -> Atom:
    return Atom(pred, tuple(Const(a) for a in args))


HAUL_DOMAIN = """(define (domain haul)
  (:requirements :typing)
  (:types package truck place)
  (:predicates (at ?p - package ?l - place) (in ?p - package ?t - truck)
               (truck-at ?t - truck ?l - place) (near ?obj ?obj))
  (:action unload
    :parameters (?p - package ?t - truck ?l - place)
    :precondition (and (in ?p ?t) (truck-at ?t ?l))
    :effect (and (at ?p ?l) (not (in ?p ?t))))
  (:action part
    :parameters (?a ?b)
    :precondition (near ?a ?b)
    :effect (not (near ?a ?b))))
"""

HAUL_PROBLEM = """(define (problem three) (:domain haul)
  (:objects p1 p2 p3 - package t0 - truck a b - place)
  (:init (at p1 a) (at p2 a) (at p3 a) (truck-at t0 b))
  (:goal (and (at p1 b) (at p2 b) (at p3 b))))
"""


def _haul(tmp_path):
    (tmp_path / "domain.pddl").write_text(HAUL_DOMAIN)
    (tmp_path / "problem.pddl").write_text(HAUL_PROBLEM)
    return api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")


def test_members_that_differ_in_one_place_get_the_predicates_parameter(tmp_path):
    domain = _haul(tmp_path).domain
    lits = [_atom("in", "p2", "t0"), _atom("in", "p1", "t0"), _atom("in", "p2", "t0")]
    (g,) = lifted(lits, domain)
    assert shown(g) == "in(?p,t0)"  # the declared ?p, the shared t0 kept
    assert g.members == (lits[0], lits[1])  # in the order given, each once
    assert values_text(g) == "?p = p2, p1"


def test_groups_keep_apart_predicates_and_polarities(tmp_path):
    domain = _haul(tmp_path).domain
    lits = [
        _atom("at", "p1", "a"),
        Not(_atom("at", "p2", "b")),
        _atom("at", "p2", "b"),
        Not(_atom("at", "p3", "b")),
        _atom("in", "p1", "t0"),
    ]
    out = lifted(lits, domain)
    assert [shown(g) for g in out] == ["at(?p,?l)", "not at(?p,b)", "in(p1,t0)"]
    assert values_text(out[0]) == "(?p, ?l) = (p1, a), (p2, b)"
    assert values_text(out[2]) == ""  # a group of one stays ground, and says no values


def test_a_parameter_name_declared_twice_is_told_apart(tmp_path):
    """`(near ?obj ?obj)`, as a competition logistics domain writes `in`: read as two
    parameters (normalize.py, rewrite 6), and the second position told apart from the
    first."""
    domain = _haul(tmp_path).domain
    assert domain.predicate("near").arity == 2
    (g,) = lifted([_atom("near", "a", "b"), _atom("near", "b", "a")], domain)
    assert shown(g) == "near(?obj,?obj_2)"


def test_three_missing_loads_are_told_as_one_cause(tmp_path, runner):
    """No action puts a package in a truck: a real planner's plan takes three full steps,
    and the report names in(?p, t0) once, with its three packages."""
    from va2pddl.cli import app

    _haul(tmp_path)
    d, p = str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl")
    result = runner.invoke(app, ["explain", d, p, "-f", "json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["status"] == "lack_of_action"
    ((lack,),) = [report["lacks"]]
    assert lack["literal"] == "in(?p,t0)"
    assert sorted(lack["ground"]) == ["in(p1,t0)", "in(p2,t0)", "in(p3,t0)"]
    (line,) = [ln for ln in report["text"].splitlines() if "no action makes" in ln]
    assert line.startswith("  no action makes in(?p, t0) true, for ?p = ")
    assert line.endswith("(3 steps need them)")
    assert report["alternatives"][0]["lacks"] == report["lacks"]
    # the bench tells the three members as one cause, each as its rows write causes
    assert [sorted(g) for g in groups(report)] == [["in(p1,t0)", "in(p2,t0)", "in(p3,t0)"]]


def test_a_lone_lack_is_told_as_before(tmp_path, runner):
    from va2pddl.cli import app

    _haul(tmp_path)
    (tmp_path / "problem.pddl").write_text(HAUL_PROBLEM.replace("(at p2 b) (at p3 b)", ""))
    d, p = str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl")
    report = json.loads(runner.invoke(app, ["explain", d, p, "-f", "json"]).stdout)
    assert report["lacks"] == [{"literal": "in(p1,t0)", "ground": ["in(p1,t0)"]}]
    assert "  no action makes in(p1, t0) true (1 step of the plan needs it)" in report["text"]
    assert groups(report) == []

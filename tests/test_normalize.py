"""PDDL that Fast Downward reads and UP's reader does not: each rewrite of pddl/normalize.py
on a small task written here, read end to end with a real planner, and the lines kept."""

from __future__ import annotations

from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.errors import Va2pddlError
from va2pddl.pddl.normalize import normalize

DOMAIN = """(define (domain hall)
  (:requirements :typing)
  (:types spot thing - object tool - thing)
  (:predicates (at ?t - thing ?s - spot) (free ?s - spot) (marked ?s - (either spot thing)))
  (:constants lamp - thing)
  (:action carry
    :parameters (?t - thing ?a ?b - spot)
    :precondition (and (at ?t ?a) (free ?b) (at key.2 ?a))
    :effect (and (not (at ?t ?a)) (at ?t ?b) (marked ?b))))
"""
PROBLEM = """(define (problem hall-c0.5-s7)
  (:domain hall)
  (:objects s.1 s.2 - spot key.2 - tool)
  (:init (at lamp s.1) (at key.2 s.1) (free s.2))
  (:goal (at lamp s.2)))
"""


def write(tmp_path: Path, domain: str = DOMAIN, problem: str = PROBLEM) -> tuple[Path, Path]:
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    d.write_text(domain)
    p.write_text(problem)
    return d, p


def test_every_rewrite_keeps_the_lines():
    d, p = normalize(DOMAIN, PROBLEM)
    assert d.count("\n") == DOMAIN.count("\n") and p.count("\n") == PROBLEM.count("\n")
    lines = d.splitlines()
    assert lines[3].lstrip().startswith("(:constants key_2 - tool lamp - thing)")
    assert "(either" not in d and "(:constants" not in lines[4]
    assert "hall-c0_5-s7" in p and "key_2 - tool" not in p  # moved to the domain


def test_the_task_is_read_planned_and_named_as_written(tmp_path):
    task = api.load(*write(tmp_path))
    assert "key.2" in task.domain.constants and "s.1" in task.problem.objects
    result = api.plan(task, "fast-downward-opt")
    assert [str(s) for s in result.outcome.plan] == ["carry(lamp, s.1, s.2)"]


def test_constants_after_predicates_and_a_type_declared_twice(tmp_path):
    domain = DOMAIN.replace(
        "(:types spot thing - object tool - thing)",
        "(:types spot thing tool - object tool - thing)",
    )
    task = api.load(*write(tmp_path, domain))
    e = api.explain(task)
    assert e.status == "solved" and e.plan[0].args == ("lamp", "s.1", "s.2")


def test_a_syntax_error_after_a_rewrite_is_still_at_its_line(tmp_path):
    broken = PROBLEM.replace("(:goal (at lamp s.2)))", "(:goal (at lamp s.2))")
    with pytest.raises(Va2pddlError) as err:
        api.load(*write(tmp_path, problem=broken))
    assert "problem.pddl:5:24: PDDL syntax error: expected `)`: the `(` of line 1" in str(err.value)


def test_an_unreachable_goal_in_the_rewritten_task_is_explained(tmp_path):
    problem = PROBLEM.replace("(free s.2)", "")
    e = api.explain(api.load(*write(tmp_path, problem=problem)))
    assert e.status != "unexplained" and "s.2" in e.text


def test_comments_stay_comments_through_the_rewrites():
    domain = DOMAIN.replace(
        "(:constants lamp - thing)", "(:constants lamp - thing ; the only lamp (not moved)\n)"
    ).replace(
        "(:types spot thing - object tool - thing)", "(:types spot thing - object tool - thing);x"
    )
    d, _ = normalize(domain, PROBLEM)
    assert d.count("\n") == domain.count("\n")
    assert "(:constants key_2 - tool lamp - thing ) (:predicates" in d
    assert ";x" in d


def test_a_moved_name_takes_no_untyped_constant_with_it():
    domain = DOMAIN.replace("(:constants lamp - thing)", "").replace(
        "(:requirements :typing)", "(:requirements :typing) (:constants home)"
    )
    d, _ = normalize(domain, PROBLEM)
    assert "(:constants key_2 - tool home)" in d


PAIR_DOMAIN = """(define (domain pair)
  (:predicates (in ?obj ?obj) (box ?obj) (item ?obj))
  (:action put
    :parameters (?i ?b)
    :precondition (and (item ?i) (box ?b))
    :effect (in ?i ?b)))
"""
PAIR_PROBLEM = """(define (problem p) (:domain pair)
  (:objects cup crate)
  (:init (item cup) (box crate))
  (:goal (in cup crate)))
"""


def test_a_parameter_name_declared_twice_is_two_parameters(tmp_path):
    """`(in ?obj ?obj)`, as a classic logistics domain declares it: UP's reader took it
    for one parameter and refused every use of `in` at 1:1; Fast Downward reads it."""
    d, _ = normalize(PAIR_DOMAIN, PAIR_PROBLEM)
    assert "(in ?obj ?obj_2)" in d and d.count("\n") == PAIR_DOMAIN.count("\n")
    task = api.load(*write(tmp_path, PAIR_DOMAIN, PAIR_PROBLEM))
    assert task.domain.predicate("in").arity == 2
    result = api.plan(task, "fast-downward-opt")
    assert [str(s) for s in result.outcome.plan] == ["put(cup, crate)"]
    # a third ?obj, and a name ?obj_2 of the declaration's own, stay apart too
    d3, _ = normalize(PAIR_DOMAIN.replace("(in ?obj ?obj)", "(in ?obj ?obj_2 ?obj)"), None)
    assert "(in ?obj ?obj_2 ?obj_3)" in d3


SHELF_DOMAIN = """(define (domain shelf)
  (:requirements :typing)
  (:types box place)
  (:predicates (on ?b - box ?p - place) (clear ?p - place))
  (:action shift
    :parameters (?b - box ?from ?to - place)
    :precondition (and (on ?b ?from) (clear ?to))
    :effect (and (not (on ?b ?from)) (on ?b ?to) (clear ?from) (not (clear ?to)))))
"""
SHELF_PROBLEM = """(define (problem shelf-1)
  (:domain shelf)
  (:objects b1 - box p1 p2 - place label - object note)
  (:init (on b1 p1) (clear p2))
  (:goal (on b1 p2)))
"""


def test_objects_of_type_object_in_a_domain_without_it_are_read(tmp_path):
    """`label - object` and the untyped `note`, in a typed domain none of whose arguments
    is `object`: UP's reader failed with a bare `'object'` at 1:1; Fast Downward reads
    it (rewrite 7)."""
    d, p = normalize(SHELF_DOMAIN, SHELF_PROBLEM)
    assert "(:types box place object)" in d and d.count("\n") == SHELF_DOMAIN.count("\n")
    assert p == SHELF_PROBLEM
    task = api.load(*write(tmp_path, SHELF_DOMAIN, SHELF_PROBLEM))
    assert {"label", "note", "b1"} <= set(task.problem.objects)
    result = api.plan(task, "fast-downward-opt")
    assert [str(s) for s in result.outcome.plan] == ["shift(b1, p1, p2)"]


def test_a_domain_that_has_the_type_object_is_left_as_it_is():
    """Declaring `object` where UP's reader has it already would break its typing."""
    untyped_arg = SHELF_DOMAIN.replace("(clear ?p - place)", "(clear ?p)")
    assert normalize(untyped_arg, SHELF_PROBLEM)[0] == untyped_arg
    typed_only = SHELF_PROBLEM.replace(" label - object note", "")
    assert normalize(SHELF_DOMAIN, typed_only)[0] == SHELF_DOMAIN


def test_object_declared_last_keeps_the_first_groups_parent(tmp_path):
    """`(:types truck van - vehicle box place)`: `object` first would join the group of
    `truck van` and, in UP's reader, take their parent `vehicle` from them."""
    domain = SHELF_DOMAIN.replace("(:types box place)", "(:types box - thing place thing)")
    d, _ = normalize(domain, SHELF_PROBLEM)
    assert "(:types box - thing place thing object)" in d
    task = api.load(*write(tmp_path, domain, SHELF_PROBLEM))
    result = api.plan(task, "fast-downward-opt")
    assert [str(s) for s in result.outcome.plan] == ["shift(b1, p1, p2)"]

"""After the stages: which static fact, added to the initial state, gives the task a plan
(beyond the paper; README, "A missing static fact").

The candidates are missing_facts.near_misses: static atoms that are the only static
precondition some grounding of an action lacks. A call lets a plan add one of them
(`virtual.at_most_one`). Only its plan claims anything: it is validated, and without its
fact step it is a plan of the task with that fact added; since stage 0 proved that the
task has no plan, no fewer facts do. A "no plan" or a timeout claims nothing.
"""

from __future__ import annotations

from ..defaults import FACTS_SECONDS
from ..dsl.syntax import Atom
from ..engines import Outcome
from ..missing_facts import added_facts, near_misses, with_fact_actions
from ..peers import odd
from ..static_check import instance_of
from ..virtual import at_most_one
from .calls import Caller
from .run import Missing

ONE = " [one static fact added]"
NAMED = " [one unmet static fact added]"
ODD = " [one static fact added, that peers have]"


def missing_fact(c: Caller, named: tuple[Atom, ...] = ()) -> tuple[Missing | None, str]:
    """The static fact that gives the task a plan, if a call found one; and a note for the
    report where the search ended without an answer. The candidates that match an unmet
    static atom the stages `named` are tried first: where one of them does it, it is the
    one reported (the paper's Case 3 names isCard(key14), and keyDoor(key12, door14) would
    do as well). Then those that put an object where its peers stand and it does not
    (peers.odd: grid's `place(node0-2)`, where every other node is a place, before a lock
    of another shape); the others only where those are proved not to."""
    found = near_misses(c.task)
    if not found.atoms:
        return None, ""
    cut = " (some actions' candidates left out: past a bound)" if found.cut else ""
    c.progress(
        f"  {len(found.atoms)} static atoms are each the one an action's grounding lacks{cut}"
    )
    first = tuple(a for a in found.atoms if any(instance_of(x, a) for x in named))
    one: Outcome | None = None
    tried: set[Atom] = set()
    for atoms, tag in ((first, NAMED), (odd(c.task, found.atoms), ODD), (found.atoms, ONE)):
        if one is not None and one.status != "unsolvable":
            break  # a plan, or a try that ran out: one with more candidates fares no better
        if atoms and not set(atoms) <= tried:
            one = _call(c, atoms, tag)
            tried |= set(atoms)
    assert one is not None  # the last tier holds every candidate
    if one.status == "solved":
        (fact,) = added_facts(one.plan or ())
        return Missing(fact, one.planner), ""
    if one.status == "unsolvable":
        return None, ""
    why = f" ({one.reason})" if one.reason else ""
    return None, f"the search for a missing static fact ended {one.status}{why}: none is named"


def _call(c: Caller, atoms: tuple[Atom, ...], tag: str) -> Outcome:
    """A call for the task's goal with the normal actions and one of `atoms` that a plan
    may add."""
    assert c.task.problem is not None
    task, actions = with_fact_actions(c.task, atoms, c.virtual.c * c.virtual.n)
    normal = len(c.task.domain.actions)
    task, one = at_most_one(task, actions[normal:])
    goal = c.task.problem.goal
    return c.call(3, goal, task, actions[:normal] + one, "facts", tag, within=FACTS_SECONDS)

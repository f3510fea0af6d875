"""After the stages: which static facts, added to the initial state, give the task a plan
(beyond the paper; README, "Missing static facts").

The candidates are missing_facts.near_misses: static atoms that are the only static
precondition some grounding of an action lacks. One call lets a plan add one of them
(`virtual.at_most_one`); where it proves that no single fact does, a second lets it add
any, and the facts of its plan are reduced one at a time within the run's re-checks.
Only a plan claims anything: it is validated, and without its fact steps it is a plan of
the task with those facts added. A "no plan" or a timeout claims nothing about the facts.
"""

from __future__ import annotations

from ..defaults import FACTS_SECONDS
from ..dsl.syntax import Atom, Var
from ..engines import Outcome
from ..missing_facts import added_facts, near_misses, with_fact_actions
from ..virtual import at_most_one
from .calls import Caller
from .run import Missing

ONE = " [one static fact added]"
NAMED = " [one unmet static fact added]"
ANY = " [static facts added]"


def missing_facts(c: Caller, named: tuple[Atom, ...] = ()) -> tuple[Missing | None, str]:
    """The static facts that give the task a plan, if a call found some; and a note for
    the report where the search for them ended without an answer. The candidates that
    match an unmet static atom the stages `named` are tried alone first: where one of
    them does it, it is the one reported (the paper's Case 3 names isCard(key14), and
    keyDoor(key12, door14) would do as well)."""
    found = near_misses(c.task)
    if not found.atoms:
        return None, ""
    c.progress(f"  {len(found.atoms)} static atoms are each the one an action's grounding lacks")
    first = tuple(a for a in found.atoms if any(_matches(x, a) for x in named))
    one = _call(c, first, NAMED, single=True) if first else None
    # after a named try without an answer, one with more candidates would fare no better
    if one is None or (one.status == "unsolvable" and len(first) < len(found.atoms)):
        one = _call(c, found.atoms, ONE, single=True)
    if one.status == "solved":
        return Missing(added_facts(one.plan or (), c.task), one.planner, fewest=True), ""
    if one.status != "unsolvable":
        return None, _open(one)
    many = _call(c, found.atoms, ANY, single=False)
    if many.status != "solved":
        return None, "" if many.status == "unsolvable" else _open(many)
    facts = added_facts(many.plan or (), c.task)
    if many.optimal:
        return Missing(facts, many.planner, fewest=True), ""
    facts, minimal = _reduced(c, facts)
    return Missing(facts, many.planner, fewest=False, minimal=minimal), ""


def _matches(pattern: Atom, atom: Atom) -> bool:
    """Whether the ground `atom` is an instance of `pattern` (`road(?a,market)`)."""
    return pattern.pred == atom.pred and all(
        isinstance(p, Var) or p == a for p, a in zip(pattern.args, atom.args, strict=True)
    )


def _reduced(c: Caller, facts: tuple[Atom, ...]) -> tuple[tuple[Atom, ...], bool]:
    """Drop each fact that a plan does without, within the run's re-checks (as
    checks.minimise does for virtual steps); whether the set is known subset-minimal."""
    minimal = True
    for f in tuple(facts):
        if f not in facts:
            continue  # a plan before did without it
        rest = tuple(x for x in facts if x != f)
        if c.checks_left() <= 0:
            return facts, False
        o = _call(c, rest, f" [without {f}]", single=False, purpose="minimise")
        if o.status == "solved":
            facts = added_facts(o.plan or (), c.task)
        elif o.status != "unsolvable":
            minimal = False
    return facts, minimal


def _call(
    c: Caller, atoms: tuple[Atom, ...], tag: str, single: bool, purpose: str = "facts"
) -> Outcome:
    """A call for the task's goal with the normal actions and facts a plan may add."""
    assert c.task.problem is not None
    task, actions = with_fact_actions(c.task, atoms, c.virtual.c * c.virtual.n)
    normal = len(c.task.domain.actions)
    if single:
        task, one = at_most_one(task, actions[normal:])
        actions = actions[:normal] + one
    return c.call(3, c.task.problem.goal, task, actions, purpose, tag, within=FACTS_SECONDS)


def _open(o: Outcome) -> str:
    why = f" ({o.reason})" if o.reason else ""
    return f"the search for missing static facts ended {o.status}{why}: no fact is named"

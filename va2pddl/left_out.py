"""left_out(task, lits) -> the initial facts of a predicate that the initial state holds
none of, read off the atoms that the actions add together with it.

Where the initial state holds no atom of a predicate that a cause names (visitall without
`at-robot(loc-x1-y1)`: the robot is nowhere), any place would do for the planner, and the
layout's own atoms are guesses. An action that adds an atom of the predicate often adds
another that names all its terms (`move` adds `at-robot(?nextpos)` and
`visited(?nextpos)`): each initial fact of that other atom's predicate gives the grounding
that the actions would have left (`visited(loc-x1-y1)` gives `at-robot(loc-x1-y1)`).
They are the first initial facts tried by the search for a missing one
(orchestrate/facts.missing_start) and the first repair candidates (repair/candidates.py).
"""

from __future__ import annotations

from .dsl.syntax import Add, Atom, Const, Not, Var, atom_of
from .model import Task, facts_by_predicate

Literal = Atom | Not

#: the facts offered at most for one predicate
MAX_LEFT_OUT = 5


def left_out(task: Task, lits: list[Literal]) -> list[Atom]:
    """The facts, of each predicate of a true literal of `lits` that no initial fact has,
    that the atoms added beside it ground; at most MAX_LEFT_OUT a predicate."""
    assert task.problem is not None
    facts = facts_by_predicate(task.problem)
    preds = dict.fromkeys(
        atom_of(x).pred for x in lits if isinstance(x, Atom) and atom_of(x).pred not in facts
    )
    out: list[Atom] = []
    for pred in preds:
        found: dict[Atom, None] = {}
        for a in task.domain.actions:
            adds = [e.atom for e in a.effects if isinstance(e, Add)]
            for made in (x for x in adds if x.pred == pred):
                terms = set(made.args)
                for beside in adds:
                    if beside.pred == pred or not terms <= set(beside.args):
                        continue
                    for row in facts.get(beside.pred, {}):
                        atom = _ground(made, beside, row)
                        if atom is not None:
                            found.setdefault(atom)
        out += list(found)[:MAX_LEFT_OUT]
    return out


def _ground(made: Atom, beside: Atom, row: tuple[str, ...]) -> Atom | None:
    """`made` with the terms that `beside` binds to the initial fact `row` (None where the
    fact does not match beside's constants or repeated variables)."""
    if len(row) != len(beside.args):
        return None
    binding: dict = {}
    for t, obj in zip(beside.args, row, strict=True):
        if isinstance(t, Const) and t.name != obj:
            return None
        if binding.setdefault(t, obj) != obj:
            return None
    return Atom(made.pred, tuple(Const(binding[t]) if isinstance(t, Var) else t for t in made.args))

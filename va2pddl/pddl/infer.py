"""requirement(...) -> R: a dynamic predicate's static requirement, inferred from PDDL.

The DSL declares R with each dynamic predicate (paper Sec. 3); PDDL does not. A virtual
action `X_e_s` may make s true of any objects that satisfy R, so R must be narrow enough
that a virtual step names sensible objects. For each argument position:
  - a declared type that does not hold every object gives its type predicate;
  - otherwise, the unary static predicates that *every* action using that position requires
    of its argument (gripper: `(ball ?b)` for the first argument of `at`);
  - otherwise nothing narrows it: the position ranges over every object, and the caller
    warns (Predicate.universal).
"""

from __future__ import annotations

from ..dsl.syntax import And, Atom, Formula, Var, When, atoms_of, conjuncts
from ..model import BY_STATIC, BY_TYPE, UNIVERSE, Action


def requirement(
    pred: str,
    params: tuple[str, ...],
    declared: tuple[Atom | bool, ...],
    actions: tuple[Action, ...],
    unary_statics: set[str],
) -> tuple[Formula, tuple[str, ...]]:
    """R over `params`, and for each parameter how it was found (type, static or universe).

    `declared` holds the type atom of each parameter; True where its declared type holds
    every object (it narrows nothing, and needs no warning); False where it is untyped.
    """
    parts: list[Atom] = []
    how: list[str] = []
    for i, (param, typed) in enumerate(zip(params, declared, strict=True)):
        if typed is not False:
            if isinstance(typed, Atom):
                parts.append(typed)
            how.append(BY_TYPE)
            continue
        common = _common_statics(pred, i, actions, unary_statics)
        if common:
            parts += [Atom(s, (Var(param),)) for s in common]
            how.append(BY_STATIC)
        else:
            how.append(UNIVERSE)
    return And(tuple(parts)), tuple(how)


def _common_statics(pred: str, i: int, actions: tuple[Action, ...], unary: set[str]) -> list[str]:
    """The unary static predicates required of argument i at every use of `pred`."""
    common: list[str] | None = None
    for a in actions:
        for atom, guard in _uses(a, pred):
            arg = atom.args[i]
            required = [
                c.pred
                for c in conjuncts(guard)
                if isinstance(c, Atom) and c.pred in unary and c.args == (arg,)
            ]
            if not isinstance(arg, Var):
                required = []  # a constant says nothing about the other objects
            common = required if common is None else [s for s in common if s in required]
            if not common:
                return []
    return common or []


def _uses(a: Action, pred: str) -> list[tuple[Atom, Formula]]:
    """Each atom of `pred` in the action, with the formula that guards its variables."""
    uses = [(atom, a.precondition) for atom, _ in atoms_of(a.precondition) if atom.pred == pred]
    for e in a.effects:
        if isinstance(e, When):
            guard = And((a.precondition, e.condition))
            uses += [(atom, guard) for atom, _ in atoms_of(e.condition) if atom.pred == pred]
            uses += [(s.atom, guard) for s in e.effects if s.atom.pred == pred]
        elif e.atom.pred == pred:
            uses.append((e.atom, a.precondition))
    return uses

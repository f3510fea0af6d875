"""Ground literals of one predicate and polarity, told as one lifted literal: the lack of
an action that loads into t0 is one cause, `no action makes in(?p, t0) true, for ?p = p2,
p1, p0`, not three (explain.py, bench/score.py).

A group keeps its members in the order given; a position where the members differ becomes
the predicate's own parameter there (`?p` of `(in ?p ?t)`, `?I` of the DSL's `inside(I)`),
a position where they agree keeps its object. A group of one member stays ground.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import static_check
from .dsl.syntax import Atom, Not, Var, atom_of
from .model import Domain

Literal = Atom | Not


@dataclass(frozen=True)
class Lifted:
    literal: Literal  # in(?p,t0), or a ground literal for a group of one
    members: tuple[Literal, ...]  # in(p2,t0), in(p1,t0), in(p0,t0)

    @property
    def open(self) -> tuple[int, ...]:
        """The positions where the members differ."""
        return tuple(i for i, t in enumerate(atom_of(self.literal).args) if isinstance(t, Var))

    def values(self) -> list[tuple[str, ...]]:
        """The members' objects at the open positions: [('p2',), ('p1',), ('p0',)]."""
        return [tuple(str(atom_of(m).args[i]) for i in self.open) for m in self.members]


def lifted(literals: list[Literal], domain: Domain) -> list[Lifted]:
    """The literals grouped by predicate and polarity, in the order of each group's first
    member; a literal given twice counts once."""
    groups: dict[tuple[str, bool], list[Literal]] = {}
    for lit in dict.fromkeys(literals):
        groups.setdefault((atom_of(lit).pred, isinstance(lit, Atom)), []).append(lit)
    params = {p.name: p.params for p in domain.predicates}
    return [_lift(members, params.get(pred, ())) for (pred, _), members in groups.items()]


def _lift(members: list[Literal], params: tuple[str, ...]) -> Lifted:
    first = atom_of(members[0])
    if len(members) == 1:
        return Lifted(members[0], tuple(members))
    args: list = []
    for i, t in enumerate(first.args):
        if all(atom_of(m).args[i] == t for m in members):
            args.append(t)
            continue
        name = (params[i] if i < len(params) else "").lstrip("?") or f"x{i + 1}"
        if Var(name) in args:  # `(in ?obj ?obj)`: a second ?obj would read as the first
            name = f"{name}{i + 1}"
        args.append(Var(name))
    atom = Atom(first.pred, tuple(args))
    return Lifted(atom if isinstance(members[0], Atom) else Not(atom), tuple(members))


def shown(g: Lifted) -> str:
    """`in(?p,t0)`, `not at(?x,?y)`: the literal, a variable marked `?` (static_check)."""
    return static_check.shown(g.literal)


def atom_text(g: Lifted) -> str:
    """`in(?p,t0)`: its atom, as static_check.show marks a variable."""
    return static_check.show(atom_of(g.literal))


def values_text(g: Lifted) -> str:
    """`?p = p2, p1, p0`, or `(?x, ?y) = (package1, l3), (package2, l1)`; '' for one member."""
    if len(g.members) < 2:
        return ""
    atom = atom_of(g.literal)
    names = [f"?{atom.args[i]}" for i in g.open]
    rows = g.values()
    if len(names) == 1:
        return f"{names[0]} = " + ", ".join(r[0] for r in rows)
    return f"({', '.join(names)}) = " + ", ".join(f"({', '.join(r)})" for r in rows)

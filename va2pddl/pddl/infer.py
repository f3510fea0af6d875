"""requirement(...) -> R: a dynamic predicate's static requirement, inferred from PDDL.

The DSL declares R with each dynamic predicate (paper Sec. 3); PDDL does not. A virtual
action `X_e_s` may make s true of any objects that satisfy R, so R must be narrow enough
that a virtual step names sensible objects. For each argument position:
  - a declared type that does not hold every object gives its type predicate;
  - otherwise, the unary static predicates that *every* action using that position requires
    of its argument (gripper: `(ball ?b)` for the first argument of `at`);
  - otherwise, with the problem, the objects that can ever stand there (`kinds`): the
    static predicate `va_kind_<pred>_<i>` of them (freecell's untyped `on` holds cards, not
    suits or numbers);
  - otherwise nothing narrows it: the position ranges over every object, and the caller
    warns (Predicate.universal).
With the problem, R also gains the static relations among its parameters that every
action adding the predicate requires (`relations`): elevators' `lift-at(?lift, ?floor)`
is added only where `reachable-floor(?lift, ?floor)` holds, so a virtual step may not put
a lift on a floor it cannot serve. A relation that some initial fact of the predicate
breaks is not one (freecell's `on` is dealt without `canstack`).
"""

from __future__ import annotations

from collections.abc import Iterable

from ..dsl.syntax import Add, And, Atom, Const, Del, Formula, Var, When, atoms_of, conjuncts
from ..model import BY_KIND, BY_STATIC, BY_TYPE, UNIVERSE, Action, Predicate

#: the static predicate that stands for PDDL's equality (read.py, rewrite 2)
EQUAL = "va_equal"
#: prefix of the static predicate of the objects a position can hold (`kinds`)
KIND_PREFIX = "va_kind_"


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
    return uses + [(s.atom, guard) for s, guard in _guarded(a) if s.atom.pred == pred]


def _guarded(a: Action) -> list[tuple[Add | Del, Formula]]:
    """Each simple effect of the action, with the formula that guards it: the precondition,
    and a conditional effect's condition beside it (the very `a.precondition` object where
    there is none)."""
    out: list[tuple[Add | Del, Formula]] = []
    for e in a.effects:
        if isinstance(e, When):
            guard = And((a.precondition, e.condition))
            out += [(s, guard) for s in e.effects]
        else:
            out.append((e, a.precondition))
    return out


def relations(
    pred: str,
    params: tuple[str, ...],
    actions: tuple[Action, ...],
    statics: set[str],
    init: Iterable[Atom],
) -> tuple[Atom, ...]:
    """The static atoms over two or more of `params` that every add effect of `pred`
    requires (its action's precondition, or a conditional effect's guard), and that every
    initial fact of `pred` satisfies. None where some action adds `pred` with a constant
    or a repeated variable, or where no action adds it."""
    common: set[tuple[str, tuple[str, ...]]] | None = None
    for a in actions:
        for atom, guard in _adds(a, pred):
            args = atom.args
            if not all(isinstance(x, Var) for x in args) or len(set(args)) < len(args):
                return ()
            at = dict(zip(args, params, strict=True))
            found = {
                (c.pred, tuple(at[x] for x in c.args))
                for c in conjuncts(guard)
                if isinstance(c, Atom)
                and c.pred in statics
                and len(c.args) >= 2
                and all(x in at for x in c.args)
            }
            common = found if common is None else common & found
            if not common:
                return ()
    if not common:
        return ()  # no action adds it: a full virtual action's, with nothing to go by
    facts = {(f.pred, tuple(str(x) for x in f.args)) for f in init}
    mine = [dict(zip(params, map(str, f.args), strict=True)) for f in init if f.pred == pred]
    return tuple(
        Atom(s, tuple(Var(v) for v in args))
        for s, args in sorted(common)
        if all((s, tuple(m[v] for v in args)) in facts for m in mine)
    )


def _adds(a: Action, pred: str) -> list[tuple[Atom, Formula]]:
    """Each add effect of `pred` in the action, with the formula that guards it."""
    return [(s.atom, g) for s, g in _guarded(a) if isinstance(s, Add) and s.atom.pred == pred]


Position = tuple[str, int]


def kinds(
    actions: tuple[Action, ...], facts: Iterable[Atom]
) -> tuple[dict[Position, int], dict[int, frozenset[str] | None]]:
    """The objects that can ever stand at each argument position of a predicate, by the
    type inference of TIM (Fox and Long 1998) at its simplest: positions that an action's
    variable joins form one class, and a class holds the objects that `facts` (the initial
    state and the goal) put at its positions, and the constants that an add effect puts
    there. That over-approximates: an added atom's variable is bound by a positive
    precondition, whose atom holds, so its object is in that class already. A class
    where an add effect takes a variable that no positive precondition binds holds every
    object (None). Returns the class of each position seen, and each class's objects."""
    parent: dict[Position, Position] = {}

    def find(x: Position) -> Position:
        parent.setdefault(x, x)
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    seen: dict[Position, set[str]] = {}
    unbound: set[Position] = set()
    for a in actions:
        places: dict[Var, list[Position]] = {}
        for atom, _ in atoms_of(a.precondition):
            _place(atom, places)
        for simple, guard in _guarded(a):
            if guard is not a.precondition:  # a conditional effect's condition
                for atom, _ in atoms_of(guard):
                    _place(atom, places)
            _place(simple.atom, places)
            if not isinstance(simple, Add):
                continue
            bound = _bound(guard)
            for i, x in enumerate(simple.atom.args):
                at = (simple.atom.pred, i)
                if not isinstance(x, Var):
                    seen.setdefault(at, set()).add(x.name)
                elif x not in bound:
                    unbound.add(at)
        for where in places.values():
            for other in where[1:]:
                parent[find(other)] = find(where[0])
    for f in facts:
        for i, x in enumerate(f.args if f.pred != EQUAL else ()):
            seen.setdefault((f.pred, i), set()).add(str(x))
    cls: dict[Position, int] = {}
    objects: dict[int, frozenset[str] | None] = {}
    roots: dict[Position, int] = {}
    for at in sorted({*parent, *seen, *unbound}):
        n = roots.setdefault(find(at), len(roots))
        cls[at] = n
        held = objects.get(n, frozenset())
        if held is not None:
            objects[n] = None if at in unbound else held | seen.get(at, set())
    return cls, objects


def _place(atom: Atom, places: dict[Var, list[Position]]) -> None:
    if atom.pred == EQUAL:
        return  # `(= ?a ?b)` says nothing of kinds; it would join every compared position
    for i, x in enumerate(atom.args):
        if isinstance(x, Var):
            places.setdefault(x, []).append((atom.pred, i))


def _bound(f: Formula) -> set[Var]:
    """The variables of the positive atoms among a formula's conjuncts."""
    return {x for c in conjuncts(f) if isinstance(c, Atom) for x in c.variables()}


class Kinds:
    """The `va_kind_*` predicates that narrow a requirement's untyped positions."""

    def __init__(
        self,
        actions: tuple[Action, ...],
        facts: Iterable[Atom],
        objects: Iterable[str],
        taken: set[str],
    ):
        self.cls, self.held = kinds(actions, facts)
        self.everything = frozenset(objects)
        self.taken = taken
        self.names: dict[int, str] = {}  # class -> its predicate

    def narrow(
        self, pred: str, params: tuple[str, ...], req: Formula, how: tuple[str, ...]
    ) -> tuple[Formula, tuple[str, ...]]:
        """R with a kind atom for each parameter that nothing else narrows."""
        added, found = [], list(how)
        for i, v in enumerate(params):
            n = self.cls.get((pred, i))
            if how[i] != UNIVERSE or n is None:
                continue
            held = self.held[n]
            if held is None or held >= self.everything:
                continue
            if n not in self.names:
                name = f"{KIND_PREFIX}{pred}_{i + 1}"
                while name in self.taken:
                    name += "_"
                self.taken.add(name)
                self.names[n] = name
            added.append(Atom(self.names[n], (Var(v),)))
            found[i] = BY_KIND
        if not added:
            return req, how
        return And((*conjuncts(req), *added)), tuple(found)

    def predicates(self) -> list[Predicate]:
        return [Predicate(p, 1, True, ("x",), is_type=True) for p in self.names.values()]

    def facts(self) -> list[Atom]:
        return [
            Atom(p, (Const(o),)) for n, p in self.names.items() for o in sorted(self.held[n] or ())
        ]

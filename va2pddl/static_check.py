"""Stage 3 (Sec. 5.1, Table 6): which static preconditions no grounding can meet.

For the achievers of the last goal, it finds the static preconditions that no grounding
consistent with that goal meets. If every achiever has some grounding, it does the same for
the normal and virtual achievers of their dynamic preconditions (the former first, as the
paper says). Pure model logic: no planner is called.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace

from .dsl.syntax import And, Atom, Const, Not, Var, When, conjuncts, dnf
from .model import NORMAL, Action, Task, facts_by_predicate
from .pddl.infer import EQUAL
from .virtual import DISABLED_PREFIX

Binding = dict[str, str]

#: bindings the whole check may examine (a join step each); past it, the achiever being
#: examined is reported as unknown, never as blocked. The largest task at hand, the
#: 200-room corridor, needs far fewer (see the issue note of issue 9).
MAX_BINDINGS = 1_000_000
#: the negated static facts a finding names one by one; more are named with variables
MAX_HOLDING = 3
#: join steps for each test of the search for static atoms that cannot hold together; a
#: test past it keeps its atom (the set stays one that no binding meets, if not minimal)
CONFLICT_BINDINGS = 20_000


class _OutOfBudget(Exception):
    """The check examined MAX_BINDINGS bindings."""


@dataclass(frozen=True)
class Finding:
    """An achiever whose static preconditions cannot be met, and what it was needed for."""

    unmet: tuple[Atom, ...]  # with the known constants filled in; the rest stay variables
    achiever: str  # the achiever, variables marked: pickup(key14,?G,?L,?R)
    needed: str  # the literal it would achieve, e.g. isHeld(key14,?G)
    needed_by: str | None  # the goal-related action that needs it, e.g. openDoor(door14,...)
    virtual: bool = False  # the achiever is a virtual action
    open: tuple[str, ...] = ()  # the achiever's parameters that no binding fixes
    together: bool = False  # each unmet atom alone has a match, no binding meets them all
    # negated static preconditions that hold (facts) where the positive ones are met:
    # hop(s1, s2)'s `not blocked(s2)`, with link(s1, s2) and road(s1, s2) facts
    holding: tuple[Atom, ...] = ()


@dataclass(frozen=True)
class Result:
    """The findings, and the achievers whose check did not finish (never called blocked)."""

    findings: tuple[Finding, ...]
    unknown: tuple[str, ...] = ()


def show(atom: Atom) -> str:
    """An atom with its variables marked: `destin(p0,?f)` means "for no object f". PDDL's
    equality, which the reader makes a static predicate (pddl/infer.EQUAL), as `?x=?y`."""
    args = [f"?{t.name.lstrip('?')}" if isinstance(t, Var) else t.name for t in atom.args]
    if atom.pred == EQUAL and len(args) == 2:
        return f"{args[0]}={args[1]}"
    return f"{atom.pred}({','.join(args)})"


def check(
    task: Task, actions: tuple[Action, ...], goal: tuple[Atom | Not, ...], depth: int = 2
) -> Result:
    """The static preconditions that block every way to `goal` (no findings: none found).

    Only a literal that no achiever can reach is reported: the static atoms of an achiever
    count when every other achiever of the same literal is blocked too (issue 10, section
    5). `depth` 1 looks at the achievers of the goal only, 2 also at those of their
    dynamic preconditions (Table 6)."""
    assert task.problem is not None
    ctx = _context(task, actions)
    statics = ctx.statics
    open_goals = [g for g in goal if not ctx.holds(g, {})]
    unknown: list[str] = []
    # The goal-related actions first.
    first: list[Finding] = []
    possible: list[tuple[Action, list[Binding], Atom | Not]] = []
    for g in open_goals:
        for a, theta in ctx.achievers(g, {}):
            if ctx.switched_off(a, theta):
                continue  # the goal-list loop disabled it for this goal: no static cause
            try:
                groundings = list(ctx.groundings(a, theta))
            except _OutOfBudget:
                unknown.append(_show(a, theta))
                continue
            if groundings:
                possible.append((a, groundings, g))
            else:
                first.append(ctx.finding(a, theta, g, None))
        mine = [f for f in first if f.needed == _lit(g, {})]
        if not any(p[2] == g for p in possible) and mine and not unknown:
            return Result(_without_kinds(mine, task))
    if depth < 2:
        # a goal that some achiever reaches is not blocked by the others' static atoms
        reached = {_lit(p[2], {}) for p in possible}
        first = [f for f in first if f.needed not in reached]
        return Result(_without_kinds(first, task), tuple(dict.fromkeys(unknown)))
    # Then the achievers of their dynamic preconditions: a goal's findings count when each
    # of its achievers is blocked, on a static atom or one level down.
    by_goal: dict[str, list[list[Finding]]] = {}
    for a, groundings, g in possible:
        found_here: list[Finding] = []
        by_goal.setdefault(_lit(g, {}), []).append(found_here)
        for pre in _dynamic_preconditions(a, statics):
            blocked: list[Finding] = []
            for theta in groundings:
                if ctx.holds(pre, theta):
                    blocked = []
                    break
                achievers = [
                    (b, t) for b, t in ctx.achievers(pre, theta) if not ctx.switched_off(b, t)
                ]
                try:
                    met = any(next(ctx.groundings(b, t), None) is not None for b, t in achievers)
                except _OutOfBudget:
                    unknown.append(_show(a, theta))
                    met = True  # not known to be blocked: claim nothing
                if met:
                    blocked = []
                    break
                needed = _lit(pre, theta)
                blocked += [
                    replace(ctx.finding(b, t, pre, _show(a, theta)), needed=needed)
                    for b, t in achievers
                ]
            found_here += blocked
    reached = {g for g, lists in by_goal.items() if not all(lists)}
    first = [f for f in first if f.needed not in reached]
    second = [f for g, lists in by_goal.items() if g not in reached for one in lists for f in one]
    # One finding an achiever and need: other groundings of the same action say the same.
    unique: dict[tuple, Finding] = {}
    for finding in first + second:
        unique.setdefault((finding.unmet, finding.achiever, finding.needed), finding)
    return Result(_without_kinds(list(unique.values()), task), tuple(dict.fromkeys(unknown)))


def without_achiever(
    task: Task, actions: tuple[Action, ...], goal: tuple[Atom | Not, ...]
) -> tuple[Atom | Not, ...]:
    """The open literals of `goal` that no normal action's effect unifies with: no action
    makes them so, whatever the state (a lack of action that a schema-level full or semi
    choice can hide: one airport segment's only move removed, the others' kept)."""
    ctx = _context(task, actions)
    return tuple(
        g
        for g in goal
        if not ctx.holds(g, {}) and not any(a.kind == NORMAL for a, _ in ctx.achievers(g, {}))
    )


def static_join(task: Task) -> Callable[[list[Atom], int], list[Binding] | None]:
    """A join of static atoms over the task's initial facts, through the check's index:
    `join(atoms, limit)` gives every binding of their variables that makes each atom a
    fact, or None past `limit` join steps (ground_kinds.py)."""
    ctx = _context(task, ())

    def join(atoms: list[Atom], limit: int) -> list[Binding] | None:
        with ctx.budget(limit):
            try:
                return list(ctx._join(atoms, {}))
            except _OutOfBudget:
                return None

    return join


def _context(task: Task, actions: tuple[Action, ...]) -> _Context:
    """The task's initial facts, static predicates and objects, for `actions`."""
    assert task.problem is not None
    statics = {p.name for p in task.domain.predicates if p.static}
    init = frozenset((f.pred, tuple(str(a) for a in f.args)) for f in task.problem.init)
    types = {p.name for p in task.domain.predicates if p.is_type}
    return _Context(statics, facts_by_predicate(task.problem), actions, init, task.objects, types)


def _without_kinds(findings: list[Finding], task: Task) -> tuple[Finding, ...]:
    """Drop the achievers blocked by a PDDL type (`unload(van1, ...)` needs `parcel(van1)`:
    it never applies to that kind of object, whatever else it lacks) where another finding
    names facts that could be added; a type is no fact a modeller forgets."""
    return without_types(findings, task) or tuple(findings)


def without_types(findings, task: Task) -> tuple[Finding, ...]:
    """The findings whose unmet atoms are facts that could be added: none is a type."""
    types = {p.name for p in task.domain.predicates if p.is_type}
    return tuple(f for f in findings if f.unmet and all(a.pred not in types for a in f.unmet))


class _Context:
    def __init__(self, statics, facts, actions, init, objects, types):
        self.statics, self.facts, self.actions, self.init = statics, facts, actions, init
        self.objects, self.types = objects, types  # types: the PDDL types among the statics
        self.spent = 0
        self.limit = MAX_BINDINGS
        self._index: dict[tuple, dict[tuple, list[tuple[str, ...]]]] = {}

    def holds(self, lit: Atom | Not, theta: Binding) -> bool:
        """True when the literal holds initially for some value of its unbound variables:
        a variable that the bindings leave open (the hand G of isHeld(key14, G)) asks
        whether some object makes it hold."""
        atom = lit.atom if isinstance(lit, Not) else lit
        args = [_value(t, theta) for t in atom.args]
        if all(a is not None for a in args):
            return ((atom.pred, tuple(args)) in self.init) != isinstance(lit, Not)
        matches = sum(_matches(atom, row, theta) for row in self.facts.get(atom.pred, ()))
        if isinstance(lit, Not):  # some grounding of the open variables is no fact
            return matches < len(self.objects) ** sum(a is None for a in args)
        return matches > 0

    def achievers(self, lit: Atom | Not, theta: Binding) -> Iterator[tuple[Action, Binding]]:
        """Each action with an effect that unifies with `lit` under theta, and its binding."""
        atom = lit.atom if isinstance(lit, Not) else lit
        want = [_value(t, theta) for t in atom.args]
        for a in self.actions:
            for e_atom, positive in a.literal_effects():
                if e_atom.pred != atom.pred or positive == isinstance(lit, Not):
                    continue
                binding: Binding = {}
                if all(_unify(t, w, binding) for t, w in zip(e_atom.args, want, strict=True)):
                    yield a, binding

    def groundings(self, a: Action, theta: Binding) -> Iterator[Binding]:
        """Bindings that meet the static part of a's precondition (some DNF case of it)."""
        for case in dnf(_precondition_with_conditions(a)):
            atoms = [lit for lit in case if isinstance(lit, Atom) and lit.pred in self.statics]
            negated = [
                lit.atom for lit in case if isinstance(lit, Not) and lit.atom.pred in self.statics
            ]
            for b in self._join(atoms, dict(theta)):
                if any(self._is_fact(x, b) for x in negated):
                    continue  # e.g. a grounding switched off by va_disabled_*
                yield b

    def switched_off(self, a: Action, theta: Binding) -> bool:
        """True when theta grounds `a` where a `va_disabled_*` fact switches it off."""
        return any(
            isinstance(x, Not)
            and x.atom.pred.startswith(DISABLED_PREFIX)
            and self._is_fact(x.atom, theta)
            for x in conjuncts(a.precondition)
        )

    def _is_fact(self, atom: Atom, theta: Binding) -> bool:
        args = [_value(t, theta) for t in atom.args]
        return None not in args and tuple(args) in self.facts.get(atom.pred, ())

    def _join(self, atoms: list[Atom], theta: Binding, spend: bool = True) -> Iterator[Binding]:
        if not atoms:
            yield theta
            return
        # the atom with the fewest matching facts first, found through an index on the
        # arguments already bound: a join over unindexed facts grew as their product
        # (a fuel-level domain examined a million bindings for one achiever)
        options = [(self._rows(x, theta), i) for i, x in enumerate(atoms)]
        rows, at = min(options, key=lambda o: len(o[0]))
        first, rest = atoms[at], atoms[:at] + atoms[at + 1 :]
        for row in rows:
            if spend:
                self.spent += 1
                if self.spent > self.limit:
                    raise _OutOfBudget
            b = dict(theta)
            if all(_unify(t, v, b) for t, v in zip(first.args, row, strict=True)):
                yield from self._join(rest, b, spend)

    def _rows(self, atom: Atom, theta: Binding) -> list[tuple[str, ...]]:
        """The facts of atom's predicate that agree with its bound arguments."""
        bound = tuple(
            (i, v) for i, t in enumerate(atom.args) if (v := _value(t, theta)) is not None
        )
        positions = tuple(i for i, _ in bound)
        index = self._index.get((atom.pred, positions))
        if index is None:
            index = {}
            for row in self.facts.get(atom.pred, ()):
                index.setdefault(tuple(row[i] for i in positions), []).append(row)
            self._index[(atom.pred, positions)] = index
        return index.get(tuple(v for _, v in bound), [])

    def finding(self, a: Action, theta: Binding, lit: Atom | Not, needed_by: str | None):
        """Why `a` has no grounding under theta: the static atoms that no fact matches,
        or, when each alone is met, a few that cannot be met together (_together)."""
        unmet: list[Atom] = []
        holding: list[Atom] = []
        together: list[bool] = []  # per case that adds unmet atoms: met alone, not at once
        for case in dnf(_precondition_with_conditions(a)):
            atoms = [x for x in case if isinstance(x, Atom) and x.pred in self.statics]
            # one atom at a time, through the index: cheap, and no part of the budget
            alone = [x for x in atoms if not self._has_match(x, theta)]
            if not alone and (conflict := self._together(atoms, theta)) is not None:
                alone = conflict
                together.append(True)
            elif not alone and (held := self._holding(atoms, case, theta)):
                holding += [x for x in held if x not in holding]
                continue  # the positive atoms hold at once: none of them is the cause
            else:
                together.append(False)
            unmet += [fill(x, theta) for x in (alone or atoms) if fill(x, theta) not in unmet]
        free = tuple(p for p in a.params if p not in theta)
        return Finding(
            tuple(unmet),
            _show(a, theta),
            _lit(lit, theta),
            needed_by,
            a.kind != NORMAL,
            free,
            # a disjunction's cases are told as one list: "cannot hold at once" only where
            # one case adds to it, and its atoms are such a set
            together == [True] and len(unmet) > 1,
            tuple(holding),
        )

    def _holding(self, atoms: list[Atom], case, theta: Binding) -> list[Atom]:
        """The negated static atoms of a DNF case that hold where its positive `atoms` are
        met: the facts themselves where they are at most MAX_HOLDING, else those atoms
        filled with theta (each one a binding of `atoms` makes a fact). Past
        CONFLICT_BINDINGS, those that some fact matches (one of them holds for each
        binding: the case has no grounding). None where the positive atoms do not hold at
        once, or where only va2pddl's own switches (`va_disabled_*`) are negated."""
        negated = [
            x.atom
            for x in case
            if isinstance(x, Not)
            and x.atom.pred in self.statics
            and not x.atom.pred.startswith(DISABLED_PREFIX)
        ]
        if not negated or self._met(atoms, theta) is not True:
            return []
        found: list[Atom] = []
        ground: list[Atom] = []  # the facts themselves, where the bindings make few
        with self.budget(CONFLICT_BINDINGS):
            try:
                for b in self._join(atoms, dict(theta)):
                    for x in (x for x in negated if self._is_fact(x, b)):
                        found += [x] if x not in found else []
                        ground += [fill(x, b)] if fill(x, b) not in ground else []
            except _OutOfBudget:
                # not every binding was seen: those that some fact matches, one of which
                # holds for each binding (the case has no grounding)
                return [fill(x, theta) for x in negated if self._has_match(x, theta)]
        return ground if len(ground) <= MAX_HOLDING else [fill(x, theta) for x in found]

    def _has_match(self, atom: Atom, theta: Binding) -> bool:
        """Whether some fact matches `atom` under theta (one atom, through the index)."""
        return next(self._join([atom], dict(theta), False), None) is not None

    def _together(self, atoms: list[Atom], theta: Binding) -> list[Atom] | None:
        """A subset-minimal set of `atoms` that no binding meets at once, each alone being
        met: `MOVE-DIR(?ppos, pos-4-2, ?dir)` and `MOVE-DIR(pos-4-2, ?to, ?dir)` for a
        corner, not also `player(player-01)`, which holds. A fact drops out at once (it
        holds whatever the rest binds); then each atom, types first, whose removal leaves
        the rest still unmet together. A test past CONFLICT_BINDINGS keeps its atom. None
        where they do hold at once, or that is not known within the bound (a negated static
        precondition blocks the grounding instead): no such set is claimed."""
        keep = [x for x in atoms if not self._is_fact(x, theta)]
        if self._met(keep, theta) is not False:
            return None
        for x in sorted(keep, key=lambda x: x.pred not in self.types):
            rest = [y for y in keep if y is not x]
            if self._met(rest, theta) is False:
                keep = rest
        return keep

    def _met(self, atoms: list[Atom], theta: Binding) -> bool | None:
        """Whether one binding meets all `atoms` at once; None past CONFLICT_BINDINGS."""
        with self.budget(CONFLICT_BINDINGS):
            try:
                return next(self._join(atoms, dict(theta)), None) is not None
            except _OutOfBudget:
                return None

    @contextmanager
    def budget(self, limit: int) -> Iterator[None]:
        """Join steps counted afresh against `limit` inside, the check's own count after."""
        saved = self.spent, self.limit
        self.spent, self.limit = 0, limit
        try:
            yield
        finally:
            self.spent, self.limit = saved


def _precondition_with_conditions(a: Action):
    """The precondition; for an achiever through a conditional effect, its condition too."""
    conds = [e.condition for e in a.effects if isinstance(e, When)]
    return And((a.precondition, *conds)) if conds else a.precondition


def _dynamic_preconditions(a: Action, statics: set[str]) -> list[Atom]:
    """Positive dynamic atoms that every case of the precondition requires."""
    cases = dnf(a.precondition)
    common = None
    for case in cases:
        atoms = {x for x in case if isinstance(x, Atom) and x.pred not in statics}
        common = atoms if common is None else common & atoms
    order = [x for x in (cases[0] if cases else ()) if isinstance(x, Atom)]
    return [x for x in order if common and x in common]


def instance_of(pattern: Atom, atom: Atom) -> bool:
    """Whether the ground `atom` is an instance of `pattern` (`road(?a,market)`), a
    variable taking one object wherever it stands."""
    return pattern.pred == atom.pred and _matches(pattern, tuple(map(str, atom.args)), {})


def _matches(atom: Atom, row: tuple[str, ...], theta: Binding) -> bool:
    b = dict(theta)
    return all(_unify(t, v, b) for t, v in zip(atom.args, row, strict=True))


def _value(t, theta: Binding) -> str | None:
    return theta.get(t.name) if isinstance(t, Var) else t.name


def _unify(t, value: str | None, binding: Binding) -> bool:
    if value is None:
        return True
    if isinstance(t, Const):
        return t.name == value
    old = binding.get(t.name)
    if old is None:
        binding[t.name] = value
        return True
    return old == value


def fill(atom: Atom, theta: Binding) -> Atom:
    """The atom with the bound variables replaced by their objects."""
    return Atom(
        atom.pred,
        tuple(
            Const(theta[t.name]) if isinstance(t, Var) and t.name in theta else t for t in atom.args
        ),
    )


def _show(a: Action, theta: Binding) -> str:
    return show(fill(Atom(a.name, tuple(Var(p) for p in a.params)), theta))


def shown(lit: Atom | Not) -> str:
    """A literal as a finding's `needed` shows it: `not p(a,?b)`."""
    return _lit(lit, {})


def _lit(lit: Atom | Not, theta: Binding) -> str:
    atom = lit.atom if isinstance(lit, Not) else lit
    text = show(fill(atom, theta))
    return f"not {text}" if isinstance(lit, Not) else text

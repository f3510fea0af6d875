"""The checked model: predicates, actions, domain, problem and task (frozen values)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from ..dsl.syntax import Add, And, Atom, Const, Del, Effect, Formula, Not, Or, Var, When, atoms_of
from ..errors import Span

NORMAL, SEMI, FULL = "normal", "semi", "full"

#: how an inferred requirement was found (Predicate.inferred)
BY_TYPE, BY_STATIC, BY_KIND, UNIVERSE = "type", "static", "kind", "universe"


@dataclass(frozen=True)
class Predicate:
    """A static or dynamic predicate; a dynamic one has head parameters and requirements R."""

    name: str
    arity: int
    static: bool
    params: tuple[str, ...] = ()
    requirement: Formula | None = None
    virtual: bool = True  # False: no virtual actions (paper Case 2 drops robAt's)
    span: Span | None = field(default=None, compare=False, repr=False)
    # Where R came from, a parameter each, for PDDL input: "type", "static" (the unary
    # static preconditions of the actions that use it), "kind" (the objects that can stand
    # there, pddl/infer.kinds) or "universe" (none found).
    # Empty when R is declared, as in the DSL.
    inferred: tuple[str, ...] = ()
    is_type: bool = False  # a PDDL type, as a static unary predicate (pddl/read.py)

    @property
    def universal(self) -> tuple[str, ...]:
        """The parameters that range over every object because nothing narrows them."""
        if not self.inferred:
            return ()  # declared in the DSL
        return tuple(
            v for v, how in zip(self.params, self.inferred, strict=True) if how == UNIVERSE
        )


@dataclass(frozen=True)
class Target:
    """What a virtual action does, as data: make `predicate` (over the action's own
    parameters) true, or false when not `positive` (Alg. 1's `X_e_s` and `X_d_s`)."""

    predicate: str
    positive: bool


@dataclass(frozen=True)
class Action:
    """An operator schema. `kind` is normal, or semi/full for a virtual action (Alg. 1),
    which also has its `target`."""

    name: str
    params: tuple[str, ...]
    precondition: Formula
    effects: tuple[Effect, ...]
    cost: int = 1
    kind: str = NORMAL
    span: Span | None = field(default=None, compare=False, repr=False)
    target: Target | None = None
    # A cost read from a static numeric function, `(increase (total-cost) (f ?a ?b))`: the
    # term f(?a, ?b); `cost` is then the largest value f takes in the problem (C's share).
    cost_term: Atom | None = None

    def literal_effects(self) -> tuple[tuple[Atom, bool], ...]:
        """Every (atom, polarity) the action may produce, conditional effects included."""
        out: list[tuple[Atom, bool]] = []
        for e in self.effects:
            for simple in e.effects if isinstance(e, When) else (e,):
                out.append((simple.atom, isinstance(simple, Add)))
        return tuple(out)


@dataclass(frozen=True)
class Domain:
    predicates: tuple[Predicate, ...]
    actions: tuple[Action, ...]
    constants: tuple[str, ...] = ()
    # read from PDDL (pddl/read.py): its PDDL is written by UP, which read it (pddl/text.py)
    from_pddl: bool = field(default=False, compare=False)

    @cached_property
    def by_name(self) -> dict[str, Predicate]:
        return {p.name: p for p in self.predicates}

    def predicate(self, name: str) -> Predicate:
        return self.by_name[name]

    @property
    def dynamic(self) -> tuple[Predicate, ...]:
        return tuple(p for p in self.predicates if not p.static)


@dataclass(frozen=True)
class Problem:
    """Objects, the initial facts (closed world) and a conjunctive goal of literals."""

    objects: tuple[str, ...]
    init: tuple[Atom, ...]  # in file order, without repeats
    goal: tuple[Atom | Not, ...]
    # the values of the static numeric functions that action costs read: f(a, b) = 7
    values: tuple[tuple[Atom, int], ...] = ()


def facts_by_predicate(problem: Problem) -> dict[str, dict[tuple[str, ...], None]]:
    """The initial facts as rows of object names, by predicate, in the order of the file
    (a dict, not a set: the static check names the first grounding it finds, and a set's
    order changes with Python's hash seed from one run to the next)."""
    out: dict[str, dict[tuple[str, ...], None]] = {}
    for f in problem.init:
        out.setdefault(f.pred, {})[tuple(str(a) for a in f.args)] = None
    return out


@dataclass(frozen=True)
class Task:
    domain: Domain
    problem: Problem | None = None

    def step_cost(self, action: Action, args: tuple[str, ...]) -> int:
        """The cost of one ground step: its function's value, or the action's cost."""
        if action.cost_term is None or self.problem is None:
            return action.cost
        binding = dict(zip(action.params, args, strict=True))
        ground = Atom(
            action.cost_term.pred,
            tuple(
                Const(binding[t.name]) if isinstance(t, Var) else t for t in action.cost_term.args
            ),
        )
        return dict(self.problem.values).get(ground, action.cost)

    def plan_cost(self, steps, actions: tuple[Action, ...] = ()) -> int:
        """The cost of a plan of Steps over the domain's actions and `actions`."""
        by_name = {a.name: a for a in self.domain.actions + tuple(actions)}
        return sum(self.step_cost(by_name[s.action], s.args) for s in steps)

    @property
    def objects(self) -> tuple[str, ...]:
        seen = dict.fromkeys(self.domain.constants)
        if self.problem is not None:
            seen.update(dict.fromkeys(self.problem.objects))
        return tuple(seen)


def features(actions: tuple[Action, ...], goal: tuple[Atom | Not, ...] = ()) -> frozenset[str]:
    """What a planner must support for these actions (names as in engines.registry)."""
    found = {"action_costs"}
    for a in actions:
        if any(not pos for _, pos in atoms_of(a.precondition)):
            found.add("negative_preconditions")
        if _has_or(a.precondition):
            found.add("disjunctive_preconditions")
        for e in a.effects:
            if isinstance(e, When):
                if any(not pos for _, pos in atoms_of(e.condition)):
                    found.add("negative_preconditions")
                if _has_or(e.condition):
                    found.add("disjunctive_preconditions")
                if e.forall:
                    found.add("forall_effects")
                if not _self_cancelling(e):
                    found.add("conditional_effects")
    if any(isinstance(g, Not) for g in goal):
        found.add("negative_preconditions")
    return frozenset(found)


def _has_or(f: Formula) -> bool:
    if isinstance(f, Or):
        return len(f.items) > 1
    if isinstance(f, And):
        return any(_has_or(i) for i in f.items)
    return False


def _self_cancelling(e: When) -> bool:
    """`(-p <- p)` or `(p <- not p)`: the condition changes nothing, so it is no real condition.

    Fast Downward's translator drops such conditions, so heuristics without support for
    conditional effects (lmcut) still accept them; the paper's moveTo uses one.
    """
    if len(e.effects) != 1:
        return False
    (eff,) = e.effects
    if isinstance(eff, Del):
        return e.condition == eff.atom
    return isinstance(e.condition, Not) and e.condition.atom == eff.atom

"""The static facts a task may lack, and a task in which a plan may add them (issue 10).

`near_misses(task)` finds the candidates: a ground static atom that is no fact, yet the only
static precondition that some grounding of a normal action lacks (all its other static
preconditions are facts). A static fact removed from a solvable task is one of them, by
construction, wherever the task needed it.

`with_fact_actions(task, atoms, cost)` gives the task in which a plan may make any of them
true, at `cost` a fact: each static predicate p with candidates is read through a dynamic
copy `va_has_p`, true at the start of p's facts, and the action `va_fact_p` adds
`va_has_p` for exactly the candidates (the static `va_may_p`). A plan of it, without its
`va_fact_*` steps, is a plan of the task with those facts added: no precondition reads a
candidate predicate negated (such predicates are left out), so the facts can as well hold
from the start. Beyond the paper, which names unmet static preconditions (Table 6) but
never asks which added facts give a plan.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from itertools import product

from .dsl.syntax import Add, And, Atom, Const, Del, Formula, Not, Or, Var, When, atoms_of, dnf
from .model import Action, Predicate, Task, facts_by_predicate
from .static_check import fill, static_join
from .virtual import FRESH, HAS_PREFIX, MAY_PREFIX

#: prefix of the actions of `with_fact_actions` (its predicates' are virtual.HAS_PREFIX and
#: virtual.MAY_PREFIX, reserved with the others)
FACT_PREFIX = "va_fact_"
#: join steps over the static facts for one action and omitted atom; past it, that
#: omission gives no candidates
JOIN_STEPS = 100_000
#: candidates one action and omitted atom may give; past it (a static predicate that alone
#: relates the action's parameters, as sokoban's `move-dir`), it gives none
MAX_PER_OMISSION = 500
#: candidates of a whole task; past it, none is tried
MAX_CANDIDATES = 5_000


@dataclass(frozen=True)
class Candidates:
    """The near misses, and whether some omission gave none because of a bound."""

    atoms: tuple[Atom, ...]
    cut: bool = False


def near_misses(task: Task) -> Candidates:
    """The ground static atoms that are no fact and the only static precondition that
    some grounding of a normal action lacks (see the module's docstring)."""
    assert task.problem is not None
    statics = candidate_predicates(task)
    negated = negated_predicates(task.domain.actions)
    every_static = {p.name for p in task.domain.predicates if p.static}
    facts = facts_by_predicate(task.problem)
    join = static_join(task)
    found: dict[Atom, None] = {}
    cut = False
    for a in task.domain.actions:
        for case in dnf(a.precondition):
            pos = [x for x in case if isinstance(x, Atom) and x.pred in every_static]
            neg = [x.atom for x in case if isinstance(x, Not) and x.atom.pred in every_static]
            for i, s in enumerate(pos):
                if s.pred not in statics or s.pred in negated or not s.args:
                    continue
                here = omitting(s, pos[:i] + pos[i + 1 :], neg, join, facts, task.objects)
                if here is None:
                    cut = True
                    continue
                found.update(dict.fromkeys(here))
                if len(found) > MAX_CANDIDATES:
                    return Candidates((), True)
    return Candidates(tuple(found), cut)


def omitting(s: Atom, rest: list[Atom], neg: list[Atom], join, facts, objects):
    """The groundings of s, no fact, where the other static atoms `rest` are facts and no
    negated one `neg` is (a variable that none of them binds takes every object); None
    past a bound."""
    bindings = join(rest, JOIN_STEPS)
    if bindings is None:
        return None
    out: dict[Atom, None] = {}
    for b in bindings:
        free = sorted({v.name for v in s.variables() if v.name not in b})
        for values in product(objects, repeat=len(free)):
            full = {**b, **dict(zip(free, values, strict=True))}
            atom = fill(s, full)
            if _holds(atom, facts) or any(_holds(fill(x, full), facts) for x in neg):
                continue
            out[atom] = None
            if len(out) > MAX_PER_OMISSION:
                return None
    return list(out)


def covered(task: Task) -> frozenset[str]:
    """The static predicates whose every fact, added alone, either is a near miss or makes
    no new grounding of a precondition hold: where a proof shows that no near miss gives a
    plan, no one fact of them does (repair/candidates.py). A predicate that a precondition
    reads negated, or an effect's condition reads, is not covered; nor is one of no
    arguments, which near_misses leaves out."""
    conditions = {
        x.pred
        for a in task.domain.actions
        for e in a.effects
        if isinstance(e, When)
        for x, _ in atoms_of(e.condition)
    }
    out = candidate_predicates(task) - negated_predicates(task.domain.actions) - conditions
    return frozenset(p for p in out if task.domain.predicate(p).arity > 0)


def candidate_predicates(task: Task) -> set[str]:
    statics = {p.name for p in task.domain.predicates if p.static and not p.is_type}
    return {s for s in statics if not s.startswith("va_")}  # va2pddl's own, as va_equal


def _holds(atom: Atom, facts) -> bool:
    return atom.is_ground and tuple(str(t) for t in atom.args) in facts.get(atom.pred, ())


def negated_predicates(actions: tuple[Action, ...]) -> set[str]:
    """The predicates some precondition or effect condition reads negated."""
    out = set()
    for a in actions:
        conds = [a.precondition] + [e.condition for e in a.effects if isinstance(e, When)]
        out |= {x.pred for f in conds for x, positive in atoms_of(f) if not positive}
    return out


def with_fact_actions(
    task: Task, atoms: tuple[Atom, ...], cost: int
) -> tuple[Task, tuple[Action, ...]]:
    """The task and its actions (the normal ones reading the copies, then one `va_fact_p`
    a predicate) in which a plan may make any of `atoms` true at `cost` a fact. The atoms
    must be of static predicates: the normal actions read the copies but do not write them,
    so a proof of no plan holds for each atom added alone at the start (Run.futile)."""
    assert task.problem is not None
    by_pred = _by_predicate(atoms)
    preds = list(task.domain.predicates)
    init = list(task.problem.init)
    added: list[Action] = []
    for name, rows in by_pred.items():
        p = task.domain.predicate(name)
        assert p.static, f"{name} is dynamic: with_start_facts adds its facts"
        may, allowed = _may(p, rows)
        preds += [Predicate(HAS_PREFIX + name, p.arity, False), may]
        init += [Atom(HAS_PREFIX + name, f.args) for f in task.problem.init if f.pred == name]
        init += allowed
        added.append(_fact_action(p, HAS_PREFIX + name, cost))
    copied = set(by_pred)
    normal = tuple(_reading_copies(a, copied) for a in task.domain.actions)
    goal = tuple(_formula(g, copied) for g in task.problem.goal)
    domain = replace(task.domain, predicates=tuple(preds))
    problem = replace(task.problem, init=tuple(init), goal=goal)  # type: ignore[arg-type]
    return Task(domain, problem), normal + tuple(added)


def with_start_facts(
    task: Task, atoms: tuple[Atom, ...], cost: int
) -> tuple[Task, tuple[Action, ...]]:
    """The task and its actions (the normal ones, each deleting the token `va_fresh`, then
    one `va_fact_p` a predicate) in which a plan may make any of `atoms` true at `cost` a
    fact, before its first normal step: `va_fact_p` needs `va_fresh`, true at the start.
    A plan of it, without its `va_fact_*` steps, is a plan of the task with those facts in
    the initial state, for atoms of any predicate (an initial fact of a dynamic predicate,
    which a plan may delete, and a precondition may read negated)."""
    assert task.problem is not None
    token = Atom(FRESH, ())
    preds = [*task.domain.predicates, Predicate(FRESH, 0, False)]
    init = [*task.problem.init, token]
    added: list[Action] = []
    for name, rows in _by_predicate(atoms).items():
        p = task.domain.predicate(name)
        may, allowed = _may(p, rows)
        preds.append(may)
        init += allowed
        added.append(_fact_action(p, name, cost, token))
    normal = tuple(replace(a, effects=(*a.effects, Del(token))) for a in task.domain.actions)
    domain = replace(task.domain, predicates=tuple(preds))
    problem = replace(task.problem, init=tuple(init))
    return Task(domain, problem), normal + tuple(added)


def _by_predicate(atoms: tuple[Atom, ...]) -> dict[str, list[Atom]]:
    by_pred: dict[str, list[Atom]] = {}
    for x in atoms:
        by_pred.setdefault(x.pred, []).append(x)
    return by_pred


def _may(p: Predicate, rows: list[Atom]) -> tuple[Predicate, list[Atom]]:
    """The static `va_may_p` and its facts: those of `rows` a plan may make true."""
    return Predicate(MAY_PREFIX + p.name, p.arity, True), [
        Atom(MAY_PREFIX + p.name, x.args) for x in rows
    ]


def _fact_action(p: Predicate, adds: str, cost: int, also: Atom | None = None) -> Action:
    """`va_fact_p(x0, ...)`: where `va_may_p(x0, ...)` (and `also`) holds, it makes
    `adds(x0, ...)` true at `cost`."""
    head = tuple(Var(f"x{i}") for i in range(p.arity))
    may = Atom(MAY_PREFIX + p.name, head)
    return Action(
        FACT_PREFIX + p.name,
        tuple(v.name for v in head),
        may if also is None else And((may, also)),
        (Add(Atom(adds, head)),),
        cost,
        kind="fact",
    )


def added_facts(steps) -> tuple[Atom, ...]:
    """The facts a plan of `with_fact_actions` adds, in plan order: p(args) for each
    `va_fact_p(args)` step."""
    out: dict[Atom, None] = {}
    for s in steps:
        if s.action.startswith(FACT_PREFIX):
            out[Atom(s.action[len(FACT_PREFIX) :], tuple(Const(x) for x in s.args))] = None
    return tuple(out)


def without_facts(steps) -> tuple:
    """The plan's steps but its fact steps (`va_fact_p(args)`): a plan of the task with
    those facts in its initial state, where each fact step adds a static fact (no action
    deletes it) or comes before the first normal step (with_start_facts); the repair
    search replays it on that task, and UP's validator decides (repair/search.py)."""
    return tuple(s for s in steps if not s.action.startswith(FACT_PREFIX))


def _reading_copies(a: Action, copied: set[str]) -> Action:
    effects = tuple(
        replace(e, condition=_formula(e.condition, copied)) if isinstance(e, When) else e
        for e in a.effects
    )
    return replace(a, precondition=_formula(a.precondition, copied), effects=effects)


def _formula(f: Formula, copied: set[str]) -> Formula:
    """f with each atom of a copied predicate p read as `va_has_p`."""
    if isinstance(f, Atom):
        return Atom(HAS_PREFIX + f.pred, f.args, f.span) if f.pred in copied else f
    if isinstance(f, Not):
        return Not(_formula(f.atom, copied), f.span)  # type: ignore[arg-type]
    if isinstance(f, And):
        return And(tuple(_formula(x, copied) for x in f.items))
    if isinstance(f, Or):
        return Or(tuple(_formula(x, copied) for x in f.items))
    raise TypeError(f"not a formula: {f!r}")


__all__ = [
    "Candidates",
    "FACT_PREFIX",
    "HAS_PREFIX",
    "MAY_PREFIX",
    "added_facts",
    "covered",
    "near_misses",
    "with_fact_actions",
]

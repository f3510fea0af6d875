"""ground_kinds(task, vset) -> VirtualSet: full or semi decided per ground atom, an
extension of Algorithm 1 (the fast mode's; the paper decides on the schema).

Algorithm 1 makes `X_e_s` semi when some action has `s` among its add effects. But an
action may add `at(?v, ?p)` for vans only: then no action makes `at(crate1, market)` true,
yet the paper's semi `semi_e_at` covers that atom, and a run blames unrelated static
preconditions. Here a ground atom counts as produced when some action with that effect
admits its arguments, position by position, by the unary static preconditions that the
action puts on those variables (its types); a constant there admits every object (it is a
value such as `opened`, not a kind). That over-approximates the ground actions, so an atom
reported as unproduced is one that no ground action adds. For the goal's atoms the test is
tighter: an action admits one only through a grounding whose static preconditions are all
facts (the static part of the translator's grounding), within JOIN_STEPS; other atoms keep
the test by kinds, since inside a plan a statically blocked atom is where the paper finds
layout problems (README, "Full or semi per ground atom").

Each semi schema with unproduced groundings gets a twin `full_<pol>_<pred>` for exactly
those (the static `va_unproduced_<name>(params)`, true of them), and the semi schema the
negation of it; the full twin costs C x N x N like any full virtual action.
"""

from __future__ import annotations

from dataclasses import replace
from itertools import product

from .dsl.syntax import And, Atom, Const, Not, Var, atoms_of, conjuncts, dnf
from .model import FULL, SEMI, Action, Predicate, Task, facts_by_predicate
from .static_check import static_join
from .virtual import UNPRODUCED_PREFIX, VirtualSet, admitted

#: ground atoms one schema may enumerate at most; past it, the schema stays as it is
MAX_ATOMS = 200_000
#: join steps over the static facts for one producer's groundings; past it, the producer
#: admits each argument by its unary static preconditions alone
JOIN_STEPS = 100_000


def ground_kinds(task: Task, vset: VirtualSet) -> tuple[Task, VirtualSet]:
    """The task (with the `va_unproduced_*` facts) and the virtual set with full twins."""
    assert task.problem is not None
    facts = facts_by_predicate(task.problem)
    preds = list(task.domain.predicates)
    init = list(task.problem.init)
    semi, full = [], list(vset.full)
    join = static_join(task)
    for v in vset.semi:
        assert v.target is not None
        unproduced = _unproduced(task, facts, v, join)
        if not unproduced:
            semi.append(v)
            continue
        name = UNPRODUCED_PREFIX + v.name
        preds.append(Predicate(name, len(v.params), True, v.params))
        init += [Atom(name, tuple(Const(a) for a in args)) for args in unproduced]
        guard = Atom(name, tuple(Var(p) for p in v.params))
        semi.append(replace(v, precondition=And((v.precondition, Not(guard)))))
        twin = "full" + v.name[len(SEMI) :]
        cost = vset.c * vset.n * vset.n
        full.append(
            replace(v, name=twin, kind=FULL, cost=cost, precondition=And((v.precondition, guard)))
        )
    if len(full) == len(vset.full):
        return task, vset
    domain = replace(task.domain, predicates=tuple(preds))
    new = Task(domain, replace(task.problem, init=tuple(init)))
    return new, VirtualSet(tuple(full), tuple(semi), vset.c, vset.n)


def _unproduced(task: Task, facts, v: Action, join) -> list[tuple[str, ...]]:
    """The groundings of v's target that its requirement allows and no action adds."""
    assert task.problem is not None and v.target is not None
    pred, positive = v.target.predicate, v.target.positive
    goal = {
        tuple(str(x) for x in atom.args)
        for g in task.problem.goal
        for atom, pos in atoms_of(g)
        if atom.pred == pred and pos == positive
    }
    found = _producers(task, facts, v, join, joined=bool(goal))
    if found is None:
        return []
    required, by_kinds, covered = found
    return [
        args
        for args in product(*(sorted(r) for r in required))
        if not by_kinds(args) or (covered is not None and args in goal and not covered(args))
    ]


def blocked_atoms(task: Task, vset: VirtualSet) -> frozenset[Atom]:
    """The atoms of the positive semi virtual actions that some action adds for their kind
    of objects, yet through no grounding whose static preconditions are facts: no card may
    be stacked there, no slow lift serves that floor. A virtual step for one changes what
    the task fixes; with `blocked_last` a goal-list call goes without them first (README,
    "Statically blocked atoms last"). Empty for a schema past MAX_ATOMS or JOIN_STEPS."""
    assert task.problem is not None
    facts = facts_by_predicate(task.problem)
    join = static_join(task)
    out: set[Atom] = set()
    for v in vset.semi:
        assert v.target is not None
        found = _producers(task, facts, v, join, joined=True) if v.target.positive else None
        if found is None:
            continue
        required, by_kinds, covered = found
        if covered is None:
            continue  # past the join's budget: nothing is called blocked
        for args in product(*(sorted(r) for r in required)):
            if by_kinds(args) and not covered(args):
                out.add(Atom(v.target.predicate, tuple(Const(a) for a in args)))
    return frozenset(out)


def _producers(task: Task, facts, v: Action, join, joined: bool):
    """For v's target: the objects its requirement allows at each argument, a test of
    whether some producer admits an argument tuple by kinds, and (with `joined`) a test of
    whether one admits it through a grounding whose static preconditions are facts (None
    past the join's budget). None when the atoms the requirement allows exceed MAX_ATOMS."""
    assert v.target is not None
    statics = {p.name for p in task.domain.predicates if p.static}
    objects = task.objects
    pred, positive = v.target.predicate, v.target.positive
    found: set[tuple[str | None, ...]] | None = set() if joined else None
    admits = []
    for a in task.domain.actions:
        cases = dnf(a.precondition) or [()]
        for atom, pos in a.literal_effects():
            if atom.pred == pred and pos == positive:
                for case in cases:  # some case of the precondition admits it
                    admits.append(admitted(atom.args, case, statics, facts, objects))
                    if found is not None:  # None past the join's budget: by kinds alone
                        more = _produced(atom.args, case, statics, join)
                        found = None if more is None else found | more
    # the atoms the virtual action's requirement allows (its unary statics), as a product
    required = admitted(
        tuple(Var(p) for p in v.params), tuple(conjuncts(v.precondition)), statics, facts, objects
    )
    size = 1
    for r in required:
        size *= len(r)
    if size > MAX_ATOMS:
        return None

    def by_kinds(args: tuple[str, ...]) -> bool:
        return any(all(x in e for x, e in zip(args, ext, strict=True)) for ext in admits)

    return required, by_kinds, None if found is None else _covered_by(found)


def _produced(args, case, statics, join) -> set[tuple[str | None, ...]] | None:
    """The argument tuples of an effect over the bindings that meet the static atoms of one
    case of its action's precondition (None: the join took more than JOIN_STEPS). None in
    a tuple admits every object there: a constant (a value, see `virtual.admitted`) or a
    variable that no static atom binds."""
    atoms = [x for x in case if isinstance(x, Atom) and x.pred in statics]
    bindings = join(atoms, JOIN_STEPS)
    if bindings is None:
        return None
    return {tuple(b.get(t.name) if isinstance(t, Var) else None for t in args) for b in bindings}


def _covered_by(patterns: set[tuple[str | None, ...]]):
    """A test of whether an argument tuple matches one of the patterns (None: any object),
    through a set per pattern shape."""
    shapes: dict[tuple[bool, ...], set[tuple[str, ...]]] = {}
    for p in patterns:
        shape = tuple(x is not None for x in p)
        shapes.setdefault(shape, set()).add(tuple(x for x in p if x is not None))

    def covered(args: tuple[str, ...]) -> bool:
        return any(
            tuple(a for a, bound in zip(args, shape, strict=True) if bound) in keys
            for shape, keys in shapes.items()
        )

    return covered

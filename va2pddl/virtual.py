"""virtual_actions(domain) -> VirtualSet: Algorithm 1 of the paper, with its costs (Sec. 5.1)."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from functools import cached_property
from itertools import product

from .dsl.syntax import Add, And, Atom, Const, Del, Not, Var, When, atoms_of, conjuncts
from .errors import Va2pddlError
from .model import FULL, SEMI, Action, Domain, Predicate, Target, Task, facts_by_predicate

#: the step bound N when --max-steps is not given: max(MIN_STEPS, STEPS_PER_OBJECT * objects)
MIN_STEPS = 100
STEPS_PER_OBJECT = 4

#: prefix of the static predicate that switches ground virtual actions off (Sec. 5.1 step 2)
DISABLED_PREFIX = "va_disabled_"
#: prefix of the static predicate that lists the only groundings left on (`allow_only`)
ALLOWED_PREFIX = "va_allowed_"
#: prefix of the static predicate of the ground atoms no ground action adds (ground_kinds.py)
UNPRODUCED_PREFIX = "va_unproduced_"
#: prefix of the static predicate of the groundings the relaxation does not reach (`prune`)
UNREACHED_PREFIX = "va_unreached_"
#: the 0-ary dynamic predicate that lets a plan take one virtual step at most (`at_most_one`)
SPARE = "va_spare"
#: prefixes of the dynamic copy of a static predicate and of its candidate facts, in the
#: task where a plan may add a missing static fact (missing_facts.with_fact_actions)
HAS_PREFIX = "va_has_"
MAY_PREFIX = "va_may_"
#: the 0-ary dynamic predicate true until the first normal step, in the task where a plan
#: may add a missing initial fact (missing_facts.with_start_facts)
FRESH = "va_fresh"
RESERVED = (
    DISABLED_PREFIX,
    ALLOWED_PREFIX,
    UNPRODUCED_PREFIX,
    UNREACHED_PREFIX,
    SPARE,
    HAS_PREFIX,
    MAY_PREFIX,
    FRESH,
)

#: a ground virtual action: its name and arguments
Ground = tuple[str, tuple[str, ...]]


def default_max_steps(objects: int) -> int:
    """N, the bound on the number of normal steps in a plan (the paper's second assumption).

    A virtual action must cost more than any plan of normal actions the search may prefer to
    it; C x N is that bound when a normal plan has at most N steps. A fixed N fails on large
    worlds (a 252-room corridor needs a normal plan of more than 1000 steps), so N grows
    with the objects: in the rooms world each object is passed, opened, picked up or put
    down a bounded number of times.
    """
    return max(MIN_STEPS, STEPS_PER_OBJECT * objects)


@dataclass(frozen=True)
class VirtualSet:
    """The full and semi virtual actions of a domain, and the C and N of their costs."""

    full: tuple[Action, ...]
    semi: tuple[Action, ...]
    c: int
    n: int

    @property
    def all(self) -> tuple[Action, ...]:
        return self.full + self.semi

    @cached_property
    def by_name(self) -> dict[str, Action]:
        return {a.name: a for a in self.all}

    def literals(self, steps) -> dict:
        """The virtual steps among `steps` (plan steps: action and args), each once in plan
        order, with the ground literal each makes so."""
        return {
            s: ground_effect(self.by_name[s.action], s.args)
            for s in steps
            if s.action in self.by_name
        }


def produced(domain: Domain) -> set[tuple[str, bool]]:
    """The (predicate, polarity) of every literal that some action's effect makes so,
    conditional effects included: where Algorithm 1 makes a semi virtual action."""
    return {(atom.pred, pos) for a in domain.actions for atom, pos in a.literal_effects()}


def virtual_actions(domain: Domain, max_steps: int, exclude: Iterable[str] = ()) -> VirtualSet:
    """Algorithm 1: two virtual actions a dynamic predicate, semi where some action has the
    literal (with its polarity, conditional effects included) among its effects, else full.

    `exclude` names predicates that get none (as `novirtual` does in the domain file).
    """
    excluded = set(exclude)
    unknown = sorted(excluded - {p.name for p in domain.dynamic})
    if unknown:
        raise Va2pddlError(
            f"--no-virtual {unknown[0]}: not a dynamic predicate; expected one of: "
            + ", ".join(p.name for p in domain.dynamic)
        )
    if max_steps < 1:
        raise Va2pddlError(f"--max-steps must be at least 1, got {max_steps}")
    reserved = next((p for p in domain.predicates if p.name.startswith(RESERVED)), None)
    if reserved is not None:
        raise Va2pddlError(
            f"predicate {reserved.name}: the prefixes {' and '.join(RESERVED)} are reserved "
            f"by va2pddl; rename it",
            reserved.span,
        )
    made = produced(domain)
    c = max((a.cost for a in domain.actions), default=1) or 1
    costs = {SEMI: c * max_steps, FULL: c * max_steps * max_steps}
    names = {a.name.lower() for a in domain.actions}
    full: list[Action] = []
    semi: list[Action] = []
    for p in domain.dynamic:
        if not p.virtual or p.name in excluded:
            continue
        for positive in (True, False):
            kind = SEMI if (p.name, positive) in made else FULL
            action = _virtual(p, positive, kind, costs[kind])
            if action.name.lower() in names:
                raise Va2pddlError(
                    f"action {action.name} is also the name of a virtual action; rename it",
                    domain.actions[
                        [a.name.lower() for a in domain.actions].index(action.name.lower())
                    ].span,
                )
            (semi if kind == SEMI else full).append(action)
    return VirtualSet(tuple(full), tuple(semi), c, max_steps)


def split_virtual(task: Task) -> tuple[Task, VirtualSet | None]:
    """Take back out the virtual operators of a domain that `compile --virtual` wrote.

    An action named `full_e_s`, `full_d_s`, `semi_e_s` or `semi_d_s` for a dynamic predicate
    s is taken for a virtual action of that kind. None when the domain has no such action.
    """
    dynamic = {p.name.lower() for p in task.domain.dynamic}
    normal: list[Action] = []
    found: dict[str, list[Action]] = {FULL: [], SEMI: []}
    for a in task.domain.actions:
        kind, _, rest = a.name.partition("_")
        polarity, _, pred = rest.partition("_")
        if kind in found and polarity in ("e", "d") and pred.lower() in dynamic:
            ((atom, positive),) = a.literal_effects()
            found[kind].append(replace(a, kind=kind, target=Target(atom.pred, positive)))
        else:
            normal.append(a)
    if not found[FULL] and not found[SEMI]:
        return task, None
    c = max((a.cost for a in normal), default=1) or 1
    semi_cost = found[SEMI][0].cost if found[SEMI] else None
    n = semi_cost // c if semi_cost else math.isqrt(found[FULL][0].cost // c)
    domain = replace(task.domain, actions=tuple(normal))
    return replace(task, domain=domain), VirtualSet(
        tuple(found[FULL]), tuple(found[SEMI]), c, max(n, 1)
    )


def _virtual(p: Predicate, positive: bool, kind: str, cost: int) -> Action:
    """`X_e_s`: precondition R & not s, effect s; `X_d_s`: precondition R & s, effect -s."""
    head = Atom(p.name, tuple(Var(v) for v in p.params))
    assert p.requirement is not None  # every dynamic predicate has one (checked by the model)
    guard = Not(head) if positive else head
    effect: Add | Del = Add(head) if positive else Del(head)
    name = f"{kind}_{'e' if positive else 'd'}_{p.name}"
    pre = And((*conjuncts(p.requirement), guard))  # R may be empty (`true`) in PDDL input
    return Action(name, p.params, pre, (effect,), cost, kind, p.span, Target(p.name, positive))


def ground_effect(action: Action, args: tuple[str, ...]) -> Atom | Not:
    """The effect of a ground virtual step, as a ground goal literal: the target predicate
    over the step's arguments (a virtual action's parameters are its predicate's)."""
    if action.target is None:
        raise TypeError(f"{action.name} is no virtual action")
    atom = Atom(action.target.predicate, tuple(Const(a) for a in args))
    return atom if action.target.positive else Not(atom)


def _key(lit: Atom | Not) -> tuple[str, bool]:
    return (lit.atom.pred, False) if isinstance(lit, Not) else (lit.pred, True)


def disable(
    task: Task, virtual: tuple[Action, ...], literals: tuple[Atom | Not, ...]
) -> tuple[Task, tuple[Action, ...]]:
    """Switch off the ground virtual actions whose effect is one of `literals` (Sec. 5.1,
    step 2), leaving the other groundings of the same schema on.

    Each such schema gets a fresh static predicate `va_disabled_<name>` with one fact a
    disabled grounding, and the precondition `not va_disabled_<name>(params)`: only
    negative preconditions, which every planner here supports, and no equality.
    """
    facts: dict[str, list[Atom]] = {}
    for name, args in _targeting(virtual, literals):
        facts.setdefault(name, []).append(Atom(DISABLED_PREFIX + name, args))
    if not facts:
        return task, virtual
    return _guard(task, virtual, DISABLED_PREFIX, set(facts), facts, negated=True)


def prune(
    task: Task, semi: tuple[Action, ...], reached: Iterable[Atom]
) -> tuple[Task, tuple[Action, ...]]:
    """Switch off the groundings of the semi `X_e_s` whose s is relaxed-reachable (the fast
    mode's pruning, reach.py), each schema by whichever guard takes fewer facts:
    `disable`'s `not va_disabled_<name>(params)`, a fact per reachable atom, or
    `va_unreached_<name>(params)`, a fact per grounding that the requirement's kinds admit
    (`admitted`) and the relaxation does not reach. The two switch off the same ground
    actions, since the requirement stays in the precondition, so the ground task is the
    same; the second keeps a large task small: at 512 corridor rooms, 1,021 facts for
    `semi_e_isPlaced` instead of 260,611 (issue 13)."""
    assert task.problem is not None
    statics = {p.name for p in task.domain.predicates if p.static}
    facts = facts_by_predicate(task.problem)
    rows: dict[str, set[tuple[str, ...]]] = {}
    for a in reached:
        rows.setdefault(a.pred, set()).add(tuple(str(x) for x in a.args))
    unreached: dict[str, list[Atom]] = {}
    negated: set[str] = set()  # the predicates whose reachable atoms switch off by disable
    for v in semi:
        if v.target is None or not v.target.positive or v.target.predicate not in rows:
            continue
        params = tuple(Var(p) for p in v.params)
        kinds = admitted(params, tuple(conjuncts(v.precondition)), statics, facts, task.objects)
        hit = {r for r in rows[v.target.predicate] if all(map(set.__contains__, kinds, r))}
        if math.prod(map(len, kinds)) - len(hit) >= len(hit):
            negated.add(v.target.predicate)
            continue
        unreached[v.name] = [
            Atom(UNREACHED_PREFIX + v.name, tuple(Const(x) for x in args))
            for args in product(*(sorted(k) for k in kinds))
            if args not in hit
        ]
    off = sorted((a for a in reached if a.pred in negated), key=str)
    task, semi = disable(task, semi, tuple(off))
    if not unreached:
        return task, semi
    return _guard(task, semi, UNREACHED_PREFIX, set(unreached), unreached, negated=False)


def admitted(atom_args, pre, statics, facts, objects) -> list[set[str]]:
    """For each argument, the objects that the unary static preconditions in `pre` admit
    there by their kind (the type predicates of an action or a requirement).

    A constant admits every object: constants in effects are values (`opened`, `empty`),
    and the question is which *kinds* of object an action serves; so the rooms world keeps
    the paper's classification (and its speed), while a drive for vans only is found.
    """
    out = []
    for t in atom_args:
        if isinstance(t, Const):
            out.append(set(objects))
            continue
        kind = set(objects)
        for c in pre:
            if isinstance(c, Atom) and c.pred in statics and c.args == (t,):
                kind &= {row[0] for row in facts.get(c.pred, ())}
        out.append(kind)
    return out


def asked_for(task: Task) -> frozenset[tuple[str, bool]]:
    """The (predicate, polarity) pairs that some precondition or goal literal of `task`
    reads, and both polarities of each predicate an effect condition reads. A virtual
    action whose literal is none of them is never of use to a plan: without it, every plan
    that took it is still a plan, and a cheaper one (issue 13: "ground fewer virtual
    actions"). A condition takes both: without a step that deletes p, a conditional effect
    on p may fire where it did not, and delete what a later step needs."""
    assert task.problem is not None
    asked = {(a.pred, pos) for g in task.problem.goal for a, pos in atoms_of(g)}
    for action in task.domain.actions:
        asked |= {(a.pred, pos) for a, pos in atoms_of(action.precondition)}
        for e in action.effects:
            if isinstance(e, When):
                asked |= {(a.pred, pos) for a, _ in atoms_of(e.condition) for pos in (True, False)}
    return frozenset(asked)


def of_use(virtual: tuple[Action, ...], asked: frozenset[tuple[str, bool]]):
    """The virtual actions whose literal is asked for (`asked_for`)."""
    return tuple(
        v for v in virtual if v.target is None or (v.target.predicate, v.target.positive) in asked
    )


def disabled_grounds(virtual: tuple[Action, ...], literals: tuple[Atom | Not, ...]) -> set[Ground]:
    """The ground virtual actions that `disable` switches off for `literals`."""
    return {(name, tuple(map(str, args))) for name, args in _targeting(virtual, literals)}


def _targeting(virtual: tuple[Action, ...], literals: tuple[Atom | Not, ...]):
    """(schema name, arguments) of each grounding of `virtual` whose effect is one of
    `literals`."""
    by_target: dict[tuple[str, bool], list[Action]] = {}
    for v in virtual:
        if v.target:  # two schemas share a target where ground_kinds split one
            by_target.setdefault((v.target.predicate, v.target.positive), []).append(v)
    for lit in literals:
        atom = lit.atom if isinstance(lit, Not) else lit
        for v in by_target.get(_key(lit), ()):
            yield v.name, atom.args


def allow_only(
    task: Task, virtual: tuple[Action, ...], allowed: frozenset[Ground]
) -> tuple[Task, tuple[Action, ...]]:
    """Leave on only the `allowed` ground virtual actions: each schema with some allowed
    grounding gets the precondition `va_allowed_<name>(params)`, true of exactly those;
    a schema with none is dropped. The re-checks ask with it whether a plan exists
    without one virtual step and with no new one (issue 9)."""
    facts: dict[str, list[Atom]] = {}
    for name, args in sorted(allowed):
        facts.setdefault(name, []).append(
            Atom(ALLOWED_PREFIX + name, tuple(Const(a) for a in args))
        )
    kept = tuple(v for v in virtual if v.name in facts)
    return _guard(task, kept, ALLOWED_PREFIX, set(facts), facts, negated=False)


def at_most_one(task: Task, virtual: tuple[Action, ...]) -> tuple[Task, tuple[Action, ...]]:
    """Let a plan take at most one of the `virtual` steps: a dynamic token `va_spare`,
    true at the start, that each of them needs and deletes (the re-checks ask with it
    whether one virtual step does what a plan did with several)."""
    assert task.problem is not None
    token = Atom(SPARE, ())
    actions = tuple(
        replace(v, precondition=And((v.precondition, token)), effects=(*v.effects, Del(token)))
        for v in virtual
    )
    domain = replace(task.domain, predicates=(*task.domain.predicates, Predicate(SPARE, 0, False)))
    problem = replace(task.problem, init=(*task.problem.init, token))
    return Task(domain, problem), actions


def _guard(task, virtual, prefix, names, facts, negated: bool):
    """Add the static guard `prefix<name>(params)` (negated, or not) to the named virtual
    schemas, and the given facts to the initial state."""
    assert task.problem is not None
    # A schema guarded before (by pruning, or an earlier goal) keeps its guard and
    # predicate; only the new facts are added.
    taken = {p.name for p in task.domain.predicates}
    preds = list(task.domain.predicates)
    actions = []
    for v in virtual:
        name = prefix + v.name
        if v.name in names and name not in taken:
            preds.append(Predicate(name, len(v.params), True, v.params))
            atom = Atom(name, tuple(Var(p) for p in v.params))
            v = replace(v, precondition=And((v.precondition, Not(atom) if negated else atom)))
        actions.append(v)
    extra = tuple(f for fs in facts.values() for f in fs)
    problem = replace(task.problem, init=task.problem.init + extra)
    domain = replace(task.domain, predicates=tuple(preds))
    return Task(domain, problem), tuple(actions)

"""Changes to the action model that a missing literal suggests (candidates.py ranks them):
an action that undoes one making the opposite literal, the literal as an effect of an
action whose parameters can carry its arguments, and an action whose only effect it is.

A parameter can carry an object when the object stands where the parameter stands in
the static atoms of the action's precondition, and has the unary kinds that the
requirements of its dynamic atoms put there: a ground action with that object can apply.
"""

from __future__ import annotations

from dataclasses import replace
from itertools import islice, product

from ..dsl.syntax import (
    Add,
    And,
    Atom,
    Const,
    Del,
    Not,
    Or,
    Var,
    When,
    atom_of,
    atoms_of,
    conjuncts,
)
from ..model import Action, Task, facts_by_predicate
from .changes import ADD_ACTION, ADD_EFFECT, Change

Literal = Atom | Not
Role = tuple[str, int]  # a static predicate and an argument position

#: the groundings of a partnered atom's other places tried at most, per atom
MAX_PARTNERS = 4


def undoing(task: Task, lit: Literal) -> list[Change]:
    """For each action with the literal's opposite as a plain effect, the action that
    undoes it (changes.py, add_action)."""
    atom = atom_of(lit)
    positive = isinstance(lit, Atom)
    taken = {a.name for a in task.domain.actions}
    out = []
    for a in task.domain.actions:
        if any(isinstance(e, When) for e in a.effects) or isinstance(a.precondition, Or):
            continue
        if not any(e.pred == atom.pred and pos != positive for e, pos in a.literal_effects()):
            continue
        pre = [c for c in conjuncts(a.precondition) if isinstance(c, (Atom, Not))]
        if len(pre) != len(conjuncts(a.precondition)):
            continue
        plain = [e for e in a.effects if isinstance(e, (Add, Del))]
        changed = {e.atom for e in plain}
        kept: list[Atom | Not] = [c for c in pre if atom_of(c) not in changed]
        left = [e.atom for e in plain if isinstance(e, Add)]  # the state a leaves
        effects = tuple(Del(e.atom) if isinstance(e, Add) else Add(e.atom) for e in plain)
        wanted = Add if positive else Del
        made = [e.atom for e in effects if isinstance(e, wanted) and e.atom.pred == atom.pred]
        if not made:
            continue
        name = _fresh("undo_" + a.name, tuple(taken))
        undo = replace(a, name=name, precondition=And((*kept, *left)), effects=effects, span=None)
        shown: Literal = made[0] if positive else Not(made[0])
        out.append(Change(ADD_ACTION, name, shown, action=undo, undoes=a.name))
    return out


def effects(task: Task, steps, lit: Literal) -> list[Change]:
    """The literal as an effect of each action that can carry its arguments (by the kinds
    its parameters are kept to), or that can with one new parameter; the actions whose
    steps in the plan bind the arguments the same way first."""
    atom = atom_of(lit)
    positive = isinstance(lit, Atom)
    where = roles(task)
    pred = task.domain.by_name.get(atom.pred)
    consts = _constants(task)
    scored: list[tuple[int, int, int, int, Change]] = []
    for n, a in enumerate(task.domain.actions):
        kinds = param_kinds(a, task)
        options: list[list[Var | Const | None]] = []
        for obj in atom.args:
            assert isinstance(obj, Const)
            carry: list[Var | Const | None] = [
                Var(v) for v in a.params if fits(kinds[v], obj, where)
            ]
            options.append(carry + ([Const(obj.name)] if obj.name in consts else []))
        if sum(not o for o in options) > 1:
            continue
        for binding in product(*(o or [None] for o in options)):
            if not _consistent(binding, atom):
                continue
            change = _effect_change(a, atom, positive, binding, pred)
            if change is None:
                continue
            bound = [(i, v.name) for i, v in enumerate(binding) if isinstance(v, Var)]
            match = sum(
                all(s.args[a.params.index(v)] == atom.args[i].name for i, v in bound)
                for s in steps
                if s.action == a.name
            )
            paired = _replaces_deleted(a, task, change.literal)
            scored.append((change.size, -min(match, 1), -paired, n, change))
    scored.sort(key=lambda t: t[:4])
    return [c for *_k, c in scored]


def _replaces_deleted(a: Action, task: Task, lit: Literal) -> bool:
    """Whether the added atom is one that `a` deletes with one term replaced by a term
    that a static precondition of `a` relates to it: board deletes passengers(?lift, ?n1)
    and needs next(?n1, ?n2), so its lost add effect is passengers(?lift, ?n2), not
    passengers(?lift, ?f); a push that leaves at(?p, ?from) arrives at(?p, ?to)."""
    if not isinstance(lit, Atom):
        return False
    for e in a.effects:
        if not (
            isinstance(e, Del) and e.atom.pred == lit.pred and len(e.atom.args) == len(lit.args)
        ):
            continue
        differ = [(x, y) for x, y in zip(e.atom.args, lit.args, strict=True) if x != y]
        if len(differ) == 1 and _linked(a, task, *differ[0]):
            return True
    return False


def _linked(a: Action, task: Task, t, u) -> bool:
    """Whether a static precondition atom of `a` names both terms (next(?n1, ?n2))."""
    static = {p.name for p in task.domain.predicates if p.static}
    return any(
        x.pred in static and t in x.args and u in x.args
        for x, positive in atoms_of(a.precondition)
        if positive
    )


def _consistent(binding, atom: Atom) -> bool:
    """No variable stands where two different objects do (`on(?x, ?x)` for on(A, B))."""
    seen: dict[Var, str] = {}
    for v, obj in zip(binding, atom.args, strict=True):
        if isinstance(v, Var) and seen.setdefault(v, obj.name) != obj.name:
            return False
    return True


def _effect_change(a: Action, atom: Atom, positive: bool, binding, pred) -> Change | None:
    """The change that adds atom's predicate over `binding` (None: a new parameter) to a,
    or None where that changes nothing (the action has the literal already, as an effect or
    a precondition, or the opposite effect on the very same arguments)."""
    new: list[str] = []
    requires: list[Atom] = []
    args: list[Var | Const] = []
    for i, v in enumerate(binding):
        if v is not None:
            args.append(v)
            continue
        head = pred.params[i] if pred is not None and i < len(pred.params) else f"x{i}"
        name = _fresh(head, a.params)
        new.append(name)
        args.append(Var(name))
        if pred is not None and pred.requirement is not None:
            for r in conjuncts(pred.requirement):
                if isinstance(r, Atom) and r.args == (Var(head),):
                    requires.append(Atom(r.pred, (Var(name),)))
    effect = Atom(atom.pred, tuple(args))
    for e_atom, _pos in a.literal_effects():
        if e_atom == effect:
            return None  # the same literal (nothing new), or its opposite (it would cancel)
    for c in conjuncts(a.precondition):
        if (c == effect and positive) or (isinstance(c, Not) and c.atom == effect and not positive):
            return None
    lit: Literal = effect if positive else Not(effect)
    return Change(ADD_EFFECT, a.name, lit, tuple(new), tuple(requires))


def new_action(task: Task, lit: Literal, made: set) -> list[Change]:
    """An action whose only effect is the literal's predicate, its parameters kept to the
    kinds the literal's objects have (the virtual action, made a normal one): once for
    each predicate and polarity."""
    atom = atom_of(lit)
    key = (atom.pred, isinstance(lit, Atom))
    if key not in made:
        return []
    made.discard(key)
    kinds = {p.name for p in task.domain.predicates if p.static and p.arity == 1}
    facts = facts_by_predicate(task.problem) if task.problem else {}
    params = tuple(f"x{i}" for i in range(1, len(atom.args) + 1))
    pre = tuple(
        Atom(k, (Var(v),))
        for v, obj in zip(params, atom.args, strict=True)
        for k in sorted(kinds)
        if (obj.name,) in facts.get(k, ())
    )
    head = Atom(atom.pred, tuple(Var(v) for v in params))
    effect = Add(head) if isinstance(lit, Atom) else Del(head)
    name = _fresh(("make_" if isinstance(lit, Atom) else "unmake_") + atom.pred, _names(task))
    action = Action(name, params, And(pre), (effect,))
    shown: Literal = head if isinstance(lit, Atom) else Not(head)
    return [Change(ADD_ACTION, name, shown, action=action)]


def param_kinds(a: Action, task: Task) -> dict[str, set[Role]]:
    """Where each parameter stands in the static atoms of the action's precondition: the
    kinds of object it is kept to (`ball(?b)`: a ball; `connected(?d, ?r1, ?r2)`: a door
    in first place); in a dynamic atom, the unary kinds its requirement puts on that place
    (`handStatus(?g, empty)` with `handStatus(A, B) : hand(A) & ...`: a hand)."""
    kinds: dict[str, set[Role]] = {v: set() for v in a.params}
    for c in conjuncts(a.precondition):
        if not isinstance(c, (Atom, Not)) or atom_of(c).pred not in task.domain.by_name:
            continue
        atom = atom_of(c)
        p = task.domain.by_name[atom.pred]
        for i, t in enumerate(atom.args):
            if not isinstance(t, Var) or t.name not in kinds:
                continue
            if p.static and isinstance(c, Atom):
                kinds[t.name].add((p.name, i))
            elif not p.static and p.requirement is not None and i < len(p.params):
                head = Var(p.params[i])
                for r in conjuncts(p.requirement):
                    if isinstance(r, Atom) and r.args == (head,):
                        kinds[t.name].add((r.pred, 0))
    return kinds


def roles(task: Task) -> dict[Role, set[str]]:
    """The objects that stand in each place of each initial fact."""
    out: dict[Role, set[str]] = {}
    for f in task.problem.init if task.problem else ():
        for i, t in enumerate(f.args):
            out.setdefault((f.pred, i), set()).add(t.name)
    return out


def fits(kinds: set[Role], obj: Const, roles: dict[Role, set[str]]) -> bool:
    """The object can stand where the parameter stands: a ground action can apply."""
    return all(obj.name in roles.get(k, ()) for k in kinds)


def _constants(task: Task) -> set[str]:
    """The constants the actions name (values such as `opened`): an effect may name them."""
    lits = [
        x
        for a in task.domain.actions
        for x in [y for y, _p in atoms_of(a.precondition)] + [y for y, _p in a.literal_effects()]
    ]
    return {t.name for x in lits for t in x.args if isinstance(t, Const)}


def _fresh(head: str, taken: tuple[str, ...]) -> str:
    name, i = head, 2
    while name in taken:
        name, i = f"{head}{i}", i + 1
    return name


def _names(task: Task) -> tuple[str, ...]:
    return tuple(a.name for a in task.domain.actions)


def idle(task: Task) -> frozenset[str]:
    """The actions that only delete: they make no progress towards any goal, so an author
    rarely writes one, and a lost add effect is likely its own (movie's rewind-movie
    without movie-rewound). Their effects are tried, and ranked, first."""
    return frozenset(
        a.name for a in task.domain.actions if not any(pos for _a, pos in a.literal_effects())
    )


def unbalanced(task: Task, pred: str) -> list[Change]:
    """Where an action deletes more atoms of `pred` than it adds (a move that leaves a place
    and arrives nowhere), where some action adds `pred` too: each deleted atom that no
    added one pairs with (the same term at a place), put back with one term replaced by
    another term of the action that can stand there. An add effect left out of a move is
    the usual slip: `push` deletes `at(?p, ?ppos)` and adds no `at` for ?p."""
    made = {pos for b in task.domain.actions for e, pos in b.literal_effects() if e.pred == pred}
    if made != {True, False}:
        return []
    where = roles(task)
    out: list[tuple[tuple[bool, bool], Change]] = []
    for a in task.domain.actions:
        if any(isinstance(e, When) for e in a.effects):
            continue
        dels = [e.atom for e in a.effects if isinstance(e, Del) and e.atom.pred == pred]
        adds = [e.atom for e in a.effects if isinstance(e, Add) and e.atom.pred == pred]
        if len(dels) <= len(adds):
            continue
        kinds = param_kinds(a, task)
        can_be = {t: _can_be(t, kinds, where, task) for t in _terms(a)}
        for d in dels:
            if any(x == y for b in adds for x, y in zip(d.args, b.args, strict=False)):
                continue  # a move: the same object, another place
            for i, t in enumerate(d.args):
                for u in can_be:
                    if u == t or not can_be[t] & can_be[u]:  # no object stands at both
                        continue
                    atom = Atom(pred, (*d.args[:i], u, *d.args[i + 1 :]))
                    change = _effect_change(a, atom, True, atom.args, None)
                    if change is not None:
                        out.append(((not _linked(a, task, t, u), type(t) is not type(u)), change))
    # a term that a static precondition relates to the one replaced first (_linked), then
    # a parameter for a parameter, a constant for a constant
    return list(dict.fromkeys(c for _key, c in sorted(out, key=lambda x: x[0])))


def partnered(task: Task, pred: str) -> list[Change]:
    """Where every other action that deletes an atom of `pred` adds, over the term at one of
    its places, an atom of another predicate (pour-shaker-to-shot deletes empty(?d) and
    adds contains(?d, ?b); move-curb-to-curb deletes at-curb-num(?car, ?curbsrc) and adds
    curb-clear(?curbsrc)), an action that deletes such an atom and adds none over that term
    gets that atom as an effect, its other places taken by terms of the action that can
    stand where the other actions' terms stand; only where every action that adds an atom
    of `pred` deletes one of the other over the same term, so that the two hold in turn
    (empty-shot deletes contains(?p, ?b) and adds empty(?p)). A lost add effect beside a
    delete: barman's fill-shot deletes empty(?s) and fills the shot with nothing."""
    plain = [a for a in task.domain.actions if not any(isinstance(e, When) for e in a.effects)]
    dels = [
        (a, e.atom) for a in plain for e in a.effects if isinstance(e, Del) and e.atom.pred == pred
    ]
    if len({a.name for a, _d in dels}) < 2:
        return []
    where = roles(task)
    added = {a.name: [e.atom for e in a.effects if isinstance(e, Add)] for a in plain}

    def pairs(a: Action, d: Atom) -> set[tuple[str, int, int]]:
        """(q, i, j): the action adds a q atom whose place j holds d's term at place i."""
        return {
            (b.pred, i, j)
            for b in added[a.name]
            if b.pred != pred
            for i, t in enumerate(d.args)
            for j, u in enumerate(b.args)
            if t == u
        }

    removed = {a.name: [e.atom for e in a.effects if isinstance(e, Del)] for a in plain}
    makers = [
        (a, e.atom) for a in plain for e in a.effects if isinstance(e, Add) and e.atom.pred == pred
    ]

    def toggled(q: str, i: int, j: int) -> bool:
        """Every action that adds an atom of pred deletes a q atom over its term at i (the
        two hold in turn, as empty(?c) and contains(?c, ?b) do)."""
        return bool(makers) and all(
            any(b.pred == q and len(b.args) > j and b.args[j] == m.args[i] for b in removed[a.name])
            for a, m in makers
        )

    shown = [pairs(a, d) for a, d in dels]
    out: list[Change] = []
    for k, (a, d) in enumerate(dels):
        others = [m for m, (b, _d) in enumerate(dels) if b.name != a.name]
        common = sorted(x for x in set.intersection(*(shown[m] for m in others)) - shown[k])
        common = [x for x in common if toggled(*x)]
        if not common:
            continue
        kinds = param_kinds(a, task)
        can_be = {t: _can_be(t, kinds, where, task) for t in _terms(a)}
        for q, i, j in common:
            model_action, model_del = dels[others[0]]
            model = next(
                b
                for b in added[model_action.name]
                if b.pred == q and len(b.args) > j and b.args[j] == model_del.args[i]
            )
            model_kinds = param_kinds(model_action, task)
            options: list[list[Var | Const]] = []
            for n, v in enumerate(model.args):
                if n == j:
                    options.append([d.args[i]])
                elif isinstance(v, Const):
                    options.append([v])
                else:
                    there = _can_be(v, model_kinds, where, task)
                    options.append([u for u in can_be if u != d.args[i] and can_be[u] & there])
            for args in islice(product(*options), MAX_PARTNERS):
                change = _effect_change(a, Atom(q, tuple(args)), True, args, None)
                if change is not None:
                    out.append(change)
    return list(dict.fromkeys(out))


def _terms(a: Action) -> list[Var | Const]:
    """The parameters of an action, then the constants its precondition and effects name."""
    atoms = [x for x, _p in atoms_of(a.precondition)] + [x for x, _p in a.literal_effects()]
    consts = [t for x in atoms for t in x.args if isinstance(t, Const)]
    return [*(Var(v) for v in a.params), *dict.fromkeys(consts)]


def _can_be(t, kinds: dict[str, set[Role]], where: dict[Role, set[str]], task) -> set[str]:
    """The objects that can stand where the term stands: a parameter's by its kinds, a
    constant's those that share its unary static places in the initial facts."""
    if isinstance(t, Var):
        return {o for o in task.objects if fits(kinds.get(t.name, set()), Const(o), where)}
    unary = {p.name for p in task.domain.predicates if p.static and p.arity == 1}
    places = [objs for (p, _i), objs in where.items() if p in unary and t.name in objs]
    return set().union(*places) if places else {t.name}

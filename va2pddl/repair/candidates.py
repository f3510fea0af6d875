"""candidates(run, task, vset) -> the changes that might make the task solvable, best first.

Each candidate is a tuple of Changes that answers every cause of the run at once; none is
a repair until a planner has found a plan with it (search.py). Where they come from:
- a lack of action (a full virtual step, or stage 3's `no_action_for`), for each predicate
  and polarity: the literal added as an effect of an action whose parameters can carry its
  arguments by kind (then with one new parameter where none can), or the facts set in the
  initial state, where one time is enough (never a goal literal: a plan of no steps says
  nothing of the cause);
- a layout problem: initial facts among the atoms of the semi steps, the ring and the
  subgoal reached alone, in sets of growing size (Goebelbecker et al.'s excuses);
- a static precondition unmet: its static facts added, a variable in them filled with the
  objects that fit; or such a fact as an effect;
- goal atoms that fail together: one of them dropped.
Fallbacks, tried only where no other candidate gave a plan: a static fact as an effect; an
action whose only effect is a missing literal (the virtual action made a normal one); a
goal atom dropped.
The rank: fewest elements changed; at equal size an effect before a fact, and an action
whose step in the plan already binds the atom's arguments first.
"""

from __future__ import annotations

from dataclasses import replace
from itertools import combinations, islice, product

from ..dsl.syntax import Add, And, Atom, Const, Del, Not, Or, Var, When, atoms_of, conjuncts
from ..model import FULL, SEMI, Action, Task, facts_by_predicate
from ..orchestrate import Run
from ..virtual import VirtualSet, ground_effect
from .changes import ADD_ACTION, ADD_EFFECT, ADD_FACT, REMOVE_FACT, REMOVE_GOAL, Change

Literal = Atom | Not
Candidate = tuple[Change, ...]

#: the largest set of initial facts a layout repair tries, and the most combinations kept
MAX_LAYOUT_FACTS = 3
MAX_COMBINATIONS = 200
#: the groundings of a finding's variables tried at most
MAX_GROUNDINGS = 50
_ORDER = {ADD_EFFECT: 0, ADD_ACTION: 0, ADD_FACT: 1, REMOVE_FACT: 1, REMOVE_GOAL: 2}


def candidates(run: Run, task: Task, vset: VirtualSet) -> list[Candidate]:
    """Every candidate for the run's causes, in rank order (see the module's docstring):
    the main ones, then the fallbacks (fallbacks())."""
    main, rest = tiers(run, task, vset)
    return main + rest


def tiers(run: Run, task: Task, vset: VirtualSet) -> tuple[list[Candidate], list[Candidate]]:
    """The main candidates, and the fallbacks that the search tries only when no main
    one gave a plan: a static fact as an effect, and a goal atom dropped."""
    assert task.problem is not None
    steps = run.plan or ()
    lits = {s: ground_effect(vset.by_name[s.action], s.args) for s in steps if _kind(vset, s)}
    lacking = [lits[s] for s in steps if _kind(vset, s) == FULL] + list(run.no_action)
    layout = [lits[s] for s in steps if _kind(vset, s) == SEMI]
    for g in (*(run.ring or ()), *([run.reached_alone] if run.reached_alone else ())):
        layout += list(g)
    init, goal = set(task.problem.init), set(task.problem.goal)
    groups: list[list[Candidate]] = [
        _lack_options(task, steps, group, init, goal) for group in _grouped(lacking)
    ]
    statics: list[Candidate] = []
    if run.verdict == "static_unmet" or (run.findings and run.verdict != "lack_of_action"):
        statics = _static_options(run, task, init)
        if statics:
            groups.append(statics)
    out = _combined(groups) if groups else []
    facts = _init_changes(layout, init, goal)
    if facts:
        sets = [c for k in range(1, MAX_LAYOUT_FACTS + 1) for c in combinations(facts, k)]
        base = out or [()]
        out = out + [b + s for s in sets[:MAX_COMBINATIONS] for b in base][:MAX_COMBINATIONS]
    main = list(dict.fromkeys(_ranked(out)))
    rest = _static_effects(task, steps, statics)
    singles = [cand[0].literal for cand in statics if len(cand) == 1]
    made = {(_atom(x).pred, isinstance(x, Atom)) for x in [*lacking, *singles]}
    rest += [
        (c,) for lit in dict.fromkeys([*lacking, *singles]) for c in _new_action(task, lit, made)
    ]
    rest += [(Change(REMOVE_GOAL, "goal", g),) for g in run.goal_subset or ()]
    return main, [c for c in dict.fromkeys(rest) if c not in main]


def _kind(vset: VirtualSet, step) -> str | None:
    v = vset.by_name.get(step.action)
    return None if v is None else v.kind


def _grouped(lits: list[Literal]) -> list[list[Literal]]:
    """The literals by predicate and polarity, each once, in plan order."""
    groups: dict[tuple[str, bool], list[Literal]] = {}
    for lit in dict.fromkeys(lits):
        atom = lit.atom if isinstance(lit, Not) else lit
        groups.setdefault((atom.pred, isinstance(lit, Atom)), []).append(lit)
    return list(groups.values())


def _init_changes(lits: list[Literal], init: set[Atom], goal) -> list[Change]:
    """The initial-state edits that make each literal hold at the start, where it does not;
    never a goal literal's (a plan of no steps says nothing about the cause)."""
    out = []
    for lit in dict.fromkeys(lits):
        if lit in goal:
            continue
        if isinstance(lit, Not) and lit.atom in init:
            out.append(Change(REMOVE_FACT, "init", lit.atom))
        elif isinstance(lit, Atom) and lit not in init:
            out.append(Change(ADD_FACT, "init", lit))
    return out


def _lack_options(
    task: Task, steps, group: list[Literal], init: set[Atom], goal
) -> list[Candidate]:
    """For one predicate and polarity that no action makes so: effects and undoing
    actions, then facts."""
    out: list[Candidate] = [(c,) for c in _undoing(task, group[0])]
    out += [(c,) for c in _effects(task, steps, group[0])]
    facts = tuple(_init_changes(group, init, goal))
    if facts:
        out.append(facts)
    return out


def _static_options(run: Run, task: Task, init: set[Atom]) -> list[Candidate]:
    """Each finding's unmet static facts, together, then each alone. A variable in them
    (`road(?a, market)`: no ?a has a road) is filled with each object that the achiever's
    kinds admit there, the objects the run's plan and goal list name first."""
    out: list[Candidate] = []
    actions = {a.name: a for a in task.domain.actions}
    roles = _roles(task)
    named = _named(run)
    objects = sorted(task.objects, key=lambda o: (o not in named, task.objects.index(o)))
    for f in run.findings:
        a = actions.get(f.achiever.split("(")[0])
        kinds = _param_kinds(a, task) if a is not None and not f.virtual else {}
        free = sorted({v.name for x in f.unmet for v in x.variables()})
        if any(v not in kinds for v in free):
            continue
        admitted = [[o for o in objects if _fits(kinds[v], Const(o), roles)] for v in free]
        for values in islice(product(*admitted), MAX_GROUNDINGS):
            binding = dict(zip(free, values, strict=True))
            atoms = [_ground(x, binding) for x in f.unmet]
            out.append(tuple(Change(ADD_FACT, "init", x) for x in atoms if x not in init))
    singles: list[Candidate] = [(c,) for cand in out for c in cand]
    return [c for c in dict.fromkeys(out + singles) if c]


def _static_effects(task: Task, steps, statics: list[Candidate]) -> list[Candidate]:
    """After the facts: each single unmet static fact that is no kind of object, as an
    effect (a predicate is static where the only action that changed it was removed: a
    grid without move keeps `at-robot` as it starts)."""
    kinds = {p.name for p in task.domain.predicates if p.is_type}
    out: list[Candidate] = []
    for cand in statics:
        if len(cand) == 1 and _atom(cand[0].literal).pred not in kinds:
            out += [(c,) for c in _effects(task, steps, cand[0].literal)]
    return out


def _new_action(task: Task, lit: Literal, made: set) -> list[Change]:
    """An action whose only effect is the literal's predicate, its parameters kept to the
    kinds the literal's objects have (the virtual action, made a normal one): once for
    each predicate and polarity."""
    atom = _atom(lit)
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


def _names(task: Task) -> tuple[str, ...]:
    return tuple(a.name for a in task.domain.actions)


def _named(run: Run) -> set[str]:
    """The objects the run's plan and goal list name."""
    names = {x for s in run.plan or () for x in s.args}
    names |= {t.name for g in run.goal_list for lit in g for t in _atom(lit).args}
    return names


def _atom(lit: Literal) -> Atom:
    return lit.atom if isinstance(lit, Not) else lit


def _ground(atom: Atom, binding: dict[str, str]) -> Atom:
    args = tuple(Const(binding[t.name]) if isinstance(t, Var) else t for t in atom.args)
    return Atom(atom.pred, args)


def _combined(groups: list[list[Candidate]]) -> list[Candidate]:
    """One option of every group, smallest in total first."""
    combos = []
    for pick in product(*groups):
        combos.append(tuple(c for option in pick for c in option))
        if len(combos) >= MAX_COMBINATIONS:
            break
    return combos


def rank(cand: Candidate) -> tuple[int, int]:
    """Fewest elements changed first; at equal size, an effect before a fact before a goal."""
    return (sum(c.size for c in cand), min(_ORDER[c.kind] for c in cand))


def _ranked(cands: list[Candidate]) -> list[Candidate]:
    return sorted(cands, key=rank)  # stable: the order they were made in breaks ties


# -- effects -----------------------------------------------------------------------------


def _effects(task: Task, steps, lit: Literal) -> list[Change]:
    """The literal as an effect of each action that can carry its arguments (by the kinds
    its parameters are kept to), or that can with one new parameter; the actions whose
    steps in the plan bind the arguments the same way first."""
    atom = lit.atom if isinstance(lit, Not) else lit
    positive = isinstance(lit, Atom)
    roles = _roles(task)
    pred = task.domain.by_name.get(atom.pred)
    consts = _constants(task)
    scored: list[tuple[int, int, int, Change]] = []
    for n, a in enumerate(task.domain.actions):
        kinds = _param_kinds(a, task)
        options: list[list[Var | Const | None]] = []
        for obj in atom.args:
            assert isinstance(obj, Const)
            fits: list[Var | Const | None] = [
                Var(v) for v in a.params if _fits(kinds[v], obj, roles)
            ]
            options.append(fits + ([Const(obj.name)] if obj.name in consts else []))
        if sum(not o for o in options) > 1:
            continue
        for binding in product(*(o or [None] for o in options)):
            change = _effect_change(a, atom, positive, binding, pred)
            if change is None:
                continue
            bound = [(i, v.name) for i, v in enumerate(binding) if isinstance(v, Var)]
            match = sum(
                all(s.args[a.params.index(v)] == atom.args[i].name for i, v in bound)
                for s in steps
                if s.action == a.name
            )
            scored.append((change.size, -min(match, 1), n, change))
    scored.sort(key=lambda t: t[:3])
    return [c for *_k, c in scored]


def _undoing(task: Task, lit: Literal) -> list[Change]:
    """For each action with the literal's opposite as a plain effect, the action that
    undoes it (changes.py, add_action)."""
    atom = lit.atom if isinstance(lit, Not) else lit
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
        kept: list[Atom | Not] = [
            c for c in pre if (c.atom if isinstance(c, Not) else c) not in changed
        ]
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


Role = tuple[str, int]  # a static predicate and an argument position


def _param_kinds(a: Action, task: Task) -> dict[str, set[Role]]:
    """Where each parameter stands in the static atoms of the action's precondition: the
    kinds of object it is kept to (`ball(?b)`: a ball; `connected(?d, ?r1, ?r2)`: a door
    in first place); in a dynamic atom, the unary kinds its requirement puts on that place
    (`handStatus(?g, empty)` with `handStatus(A, B) : hand(A) & ...`: a hand)."""
    kinds: dict[str, set[Role]] = {v: set() for v in a.params}
    for c in conjuncts(a.precondition):
        atom = c.atom if isinstance(c, Not) else c
        if not isinstance(atom, Atom) or atom.pred not in task.domain.by_name:
            continue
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


def _roles(task: Task) -> dict[Role, set[str]]:
    """The objects that stand in each place of each initial fact."""
    out: dict[Role, set[str]] = {}
    for f in task.problem.init if task.problem else ():
        for i, t in enumerate(f.args):
            out.setdefault((f.pred, i), set()).add(t.name)
    return out


def _fits(kinds: set[Role], obj: Const, roles: dict[Role, set[str]]) -> bool:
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


def _fresh(head: str, taken: tuple[str, ...]) -> str:
    name, i = head, 2
    while name in taken:
        name, i = f"{head}{i}", i + 1
    return name

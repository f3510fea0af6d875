"""PDDL text of a DSL task without UP: `compile` and `compile --virtual` must start at once,
and importing UP's model costs a third of a second (networkx), more than the command may.

The text is the one UP's PDDLWriter gives for `to_up(task, actions)`, up to the names of
variables, the order of the objects and white space: tests/test_pddl_text.py checks that on
every DSL task of the project. Only names that PDDLWriter keeps as they are (lower-cased)
are written here; a task with any other name returns None, and the caller writes it with
UP, whose renaming the plan reader (engines/plan_file.py) maps back.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from ..dsl.syntax import Add, And, Atom, Formula, Not, Or, Var, When, atoms_of
from ..model import Action, Task, features

#: the one type (as in build.py, which UP's writer declares)
OBJECT_TYPE = "entity"

#: words PDDLWriter renames when a name is one of them (PDDL's own words)
KEYWORDS = frozenset(
    """define domain requirements types constants predicates problem either number action
    parameters precondition effect and forall or not imply exists scale-up scale-down
    increase decrease derived objects init goal when metric minimize maximize total-time
    strips negative-preconditions typing disjunctive-preconditions equality
    existential-preconditions universal-preconditions quantified-preconditions
    conditional-effects fluents adl durative-actions derived-predicates timed-initial-literals
    timed-initial-effects contingent time continuous-effects""".split()
)
_PLAIN = re.compile(r"[a-z][a-z0-9_-]*")


def plain_names(task: Task, actions: Sequence[Action], name: str) -> bool:
    """Whether PDDLWriter would write every name of the task lower-cased and unchanged:
    each is a PDDL name once lower-cased, no keyword, and no two lower-case alike."""
    names = [
        name,
        OBJECT_TYPE,
        "total-cost",
        *(p.name for p in task.domain.predicates),
        *(a.name for a in actions),
        *task.objects,
    ]
    lower = [n.lower() for n in names]
    if any(not _PLAIN.fullmatch(n) or n in KEYWORDS for n in lower):
        return False
    # PDDL input is left to UP, which read it anyway (and writes it in its own way: no
    # types for an untyped task, no cost for an action without effects); so is anything
    # only PDDL input has (a cost function, an action without effects)
    pddl_only = task.domain.from_pddl or any(
        a.cost_term is not None or not a.effects for a in actions
    )
    return len(set(lower)) == len(lower) and not pddl_only


def pddl_texts(
    task: Task, actions: Sequence[Action], name: str = "task"
) -> tuple[str, str | None] | None:
    """The domain text and the problem text (None without a problem) of `task` with
    `actions`, or None when a name needs UP's renaming."""
    if not plain_names(task, actions, name):
        return None
    used = _constants(actions)
    constants = [o for o in task.objects if o in used]
    domain = _domain(task, actions, name, constants)
    if task.problem is None:
        return domain, None
    objects = [o for o in task.objects if o not in used]
    return domain, _problem(task, name, objects)


def _requirements(task: Task, actions: Sequence[Action]) -> str:
    """The requirements PDDLWriter declares for this kind of task, in its order. It declares
    conditional effects for every `when` (model.features leaves out the self-cancelling
    ones, which Fast Downward drops), so those are counted here."""
    found = features(tuple(actions), task.problem.goal if task.problem else ())
    cond = any(isinstance(e, When) and e.condition != And(()) for a in actions for e in a.effects)
    words = [":strips", ":typing"]
    words += [":negative-preconditions"] * ("negative_preconditions" in found)
    words += [":disjunctive-preconditions"] * ("disjunctive_preconditions" in found)
    words += [":conditional-effects"] * cond + [":action-costs"]
    return " ".join(words)


def _domain(task: Task, actions: Sequence[Action], name: str, constants: list[str]) -> str:
    lines = [
        f"(define (domain {name.lower()}-domain)",
        f" (:requirements {_requirements(task, actions)})",
        f" (:types {OBJECT_TYPE})",
    ]
    if constants:
        lines += [" (:constants", f"   {' '.join(constants).lower()} - {OBJECT_TYPE}", " )"]
    lines.append(" (:predicates")
    for p in task.domain.predicates:
        params = p.params if len(p.params) == p.arity else tuple(f"x{i}" for i in range(p.arity))
        lines.append(f"   ({p.name.lower()}{_typed(_variables(params))})")
    lines += [" )", " (:functions (total-cost))"]
    for a in actions:
        scope = _variables(a.params)
        lines.append(f" (:action {a.name.lower()}")
        lines.append(f"  :parameters ({_typed(scope).strip()})")
        if a.precondition != And(()):
            lines.append(f"  :precondition {_formula(a.precondition, scope, top=True)}")
        effects = [_effect(e, scope) for e in a.effects] + [f"(increase (total-cost) {a.cost})"]
        lines.append(f"  :effect (and {' '.join(effects)}))")
    lines.append(")")
    return "\n".join(lines) + "\n"


def _problem(task: Task, name: str, objects: list[str]) -> str:
    assert task.problem is not None
    lines = [f"(define (problem {name.lower()}-problem)", f" (:domain {name.lower()}-domain)"]
    if objects:
        lines += [" (:objects", f"   {' '.join(objects).lower()} - {OBJECT_TYPE}", " )"]
    lines.append(" (:init")
    lines += [f"   {_atom(f, {})}" for f in task.problem.init]
    lines += ["   (= (total-cost) 0)", " )"]
    goals = " ".join(_formula(g, {}) for g in task.problem.goal)
    lines += [f" (:goal (and {goals}))", " (:metric minimize (total-cost))", ")"]
    return "\n".join(lines) + "\n"


def _variables(names: Sequence[str], taken: dict[str, str] | None = None) -> dict[str, str]:
    """`?name` for each DSL variable: lower-cased, made a PDDL name, and unique in scope."""
    scope = dict(taken or {})
    used = set(scope.values())
    for n in names:
        base = n.lower() if n[:1].isalpha() else f"v{n.lower()}"
        base = re.sub(r"[^a-z0-9_-]", "_", base)
        v, i = f"?{base}", 0
        while v in used:
            v, i = f"?{base}_{i}", i + 1
        scope[n] = v
        used.add(v)
    return scope


def _typed(scope: dict[str, str]) -> str:
    return "".join(f" {v} - {OBJECT_TYPE}" for v in scope.values())


def _atom(a: Atom, scope: dict[str, str]) -> str:
    args = (scope[t.name] if isinstance(t, Var) else t.name.lower() for t in a.args)
    return "(" + " ".join((a.pred.lower(), *args)) + ")"


def _formula(f: Formula, scope: dict[str, str], top: bool = False) -> str:
    if isinstance(f, Atom):
        return f"(and {_atom(f, scope)})" if top else _atom(f, scope)
    if isinstance(f, Not):
        inner = f"(not {_atom(f.atom, scope)})"
        return f"(and {inner})" if top else inner
    parts = " ".join(_formula(i, scope) for i in f.items)
    if isinstance(f, Or):
        inner = f"(or {parts})" if len(f.items) != 1 else parts
        return f"(and {inner})" if top else inner
    return f"(and {parts})"


def _effect(e, scope: dict[str, str]) -> str:
    if isinstance(e, When):
        inner = _variables([v.name for v in e.forall], scope)
        cond = _formula(e.condition, inner)
        bound = _typed({v.name: inner[v.name] for v in e.forall}).strip()
        # one simple effect at a time, as UP holds them; no `when` for a true condition
        plain = e.condition == And(())
        parts = [
            _literal(s, inner) if plain else f"(when {cond} {_literal(s, inner)})"
            for s in e.effects
        ]
        return " ".join(f"(forall ({bound}) {p})" if e.forall else p for p in parts)
    return _literal(e, scope)


def _literal(e, scope: dict[str, str]) -> str:
    text = _atom(e.atom, scope)
    return text if isinstance(e, Add) else f"(not {text})"


def _constants(actions: Sequence[Action]) -> set[str]:
    """The objects the actions name: PDDL's constants."""
    atoms = [
        atom
        for a in actions
        for f in (a.precondition, *(e.condition for e in a.effects if isinstance(e, When)))
        for atom, _ in atoms_of(f)
    ]
    atoms += [atom for a in actions for atom, _ in a.literal_effects()]
    return {t.name for atom in atoms for t in atom.args if not isinstance(t, Var)}

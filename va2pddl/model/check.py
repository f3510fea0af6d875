"""build(spec) -> Task: every semantic check of the DSL, each reported at its position."""

from __future__ import annotations

from collections.abc import Iterable

from ..dsl.syntax import (
    ActionDecl,
    Add,
    Atom,
    Const,
    DefaultNegatedEffect,
    Del,
    Effect,
    Formula,
    Not,
    Or,
    Spec,
    Var,
    When,
    atoms_of,
    conjuncts,
    dnf,
)
from ..errors import Span, Va2pddlError
from .domain import Action, Domain, Predicate, Problem, Task


def build(spec: Spec) -> Task:
    """Check a parsed Spec and build the Task (a problem only when init or goal is given)."""
    predicates = _predicates(spec)
    by_name = {p.name: p for p in predicates}
    actions = tuple(_action(d, by_name) for d in spec.actions)
    _unique_lowercase(((a.name, a.span) for a in actions), "action")
    constants = _constants_of(a for a in spec.actions)
    domain = Domain(predicates, actions, tuple(dict.fromkeys(c.name for c in constants)))
    problem = _problem(spec, by_name) if (spec.init or spec.goals) else None
    _unique_lowercase(
        ((c.name, c.span) for c in constants + _problem_constants(spec)), "constant", same_ok=True
    )
    return Task(domain, problem)


# -- predicates ------------------------------------------------------------------------


def _predicates(spec: Spec) -> tuple[Predicate, ...]:
    declared: dict[str, Predicate] = {}

    def declare(p: Predicate) -> None:
        old = declared.get(p.name)
        if old is not None:
            kind = "static" if old.static else "dynamic"
            raise Va2pddlError(
                f"predicate {p.name} is already declared as {kind} at {old.span}", p.span
            )
        declared[p.name] = p

    for s in spec.statics:
        names = [a.name for a in s.head.args if isinstance(a, Var)]
        placeholders = tuple(names) if len(set(names)) == len(s.head.args) else ()
        declare(Predicate(s.head.pred, len(s.head.args), True, placeholders, span=s.head.span))
    statics = dict(declared)
    for d in spec.dynamics:
        head = d.head
        params: list[str] = []
        for a in head.args:
            if not isinstance(a, Var):
                raise Va2pddlError(
                    f"parameter {a} of dynamic predicate {head.pred} must be a variable", a.span
                )
            if a.name in params:
                raise Va2pddlError(f"parameter {a} appears twice in {head.pred}", a.span)
            params.append(a.name)
        _unique_lowercase(((a.name, a.span) for a in head.variables()), "variable")
        _check_requirement(head, d.requirement, statics)
        declare(
            Predicate(
                head.pred, len(params), False, tuple(params), d.requirement, d.virtual, head.span
            )
        )
    preds = tuple(declared.values())
    _unique_lowercase(((p.name, p.span) for p in preds), "predicate")
    return preds


def _check_requirement(head: Atom, req: Formula, statics: dict[str, Predicate]) -> None:
    """Requirements are static atoms; each disjunct restricts every head parameter (Sec. 3.2)."""
    params = {v.name for v in head.variables()}
    for atom, positive in atoms_of(req):
        if not positive:
            raise Va2pddlError(
                f"requirements of {head.pred} are static atoms joined by '&' and '|'; "
                f"'not' is not allowed here",
                atom.span,
            )
        if atom.pred not in statics:
            raise Va2pddlError(
                f"requirement {atom.pred} of {head.pred} is not a declared static predicate",
                atom.span,
            )
        _check_arity(atom, statics[atom.pred])
        for v in atom.variables():
            if v.name not in params:
                raise Va2pddlError(
                    f"variable {v} in the requirements of {head.pred} is not one of its "
                    f"parameters ({', '.join(sorted(params)) or 'none'})",
                    v.span,
                )
    for case in dnf(req):
        bound = {v.name for lit in case for v in _lit_atom(lit).variables()}
        missing = [p for p in head.variables() if p.name not in bound]
        if missing:
            shown = " & ".join(str(lit) for lit in case) or "(nothing)"
            raise Va2pddlError(
                f"parameter {missing[0]} of {head.pred} is not restricted by a static "
                f"predicate in the case '{shown}'; expected every parameter in every case",
                missing[0].span or head.span,
            )


def _lit_atom(lit: Atom | Not) -> Atom:
    return lit.atom if isinstance(lit, Not) else lit


def _check_arity(atom: Atom, pred: Predicate) -> None:
    if len(atom.args) != pred.arity:
        raise Va2pddlError(
            f"{atom.pred} takes {pred.arity} argument{'s' * (pred.arity != 1)}, "
            f"got {len(atom.args)}",
            atom.span,
        )


def _declared(atom: Atom, preds: dict[str, Predicate]) -> Predicate:
    pred = preds.get(atom.pred)
    if pred is None:
        raise Va2pddlError(
            f"undeclared predicate {atom.pred}; expected one declared in 'static' or 'dynamic'",
            atom.span,
        )
    _check_arity(atom, pred)
    return pred


# -- actions ---------------------------------------------------------------------------


def _action(d: ActionDecl, preds: dict[str, Predicate]) -> Action:
    head = d.head
    params: list[str] = []
    for a in head.args:
        if not isinstance(a, Var):
            raise Va2pddlError(f"parameter {a} of action {head.pred} must be a variable", a.span)
        if a.name in params:
            raise Va2pddlError(f"parameter {a} appears twice in action {head.pred}", a.span)
        params.append(a.name)
    cost = 1
    if d.cost is not None:
        if d.cost != int(d.cost):
            raise Va2pddlError(
                f"cost of {head.pred} must be a whole number (planners take integer costs), "
                f"got {d.cost:g}",
                d.cost_span,
            )
        cost = int(d.cost)
    scope = set(params)
    for atom, _ in atoms_of(d.precondition):
        _declared(atom, preds)
        _bound(atom, scope, f"the precondition of {head.pred}")
    effects = tuple(_effect(e, head.pred, scope, preds) for e in d.effects)
    variables = [v for v in head.variables()] + [
        v for e in effects if isinstance(e, When) for v in e.forall
    ]
    _unique_lowercase(((v.name, v.span) for v in variables), "variable")
    return Action(head.pred, tuple(params), d.precondition, effects, cost, span=head.span)


def _effect(
    e: Effect | DefaultNegatedEffect, action: str, scope: set[str], preds: dict[str, Predicate]
) -> Effect:
    if isinstance(e, DefaultNegatedEffect):
        raise Va2pddlError(
            f"'not' is default negation and cannot be an effect of {action}; "
            f"write '-{e.atom}' or '¬{e.atom}' to make it false",
            e.span,
        )
    if isinstance(e, (Add, Del)):
        _effect_atom(e.atom, action, preds)
        _bound(e.atom, scope, f"the effects of {action}")
        return e
    # A conditional effect: its variables that are not parameters are universally
    # quantified, as the paper's `(¬isNear(L1) ← isNear(L1))`; they must occur in the
    # condition, otherwise nothing binds them.
    forall: dict[str, Var] = {}
    for atom, _ in atoms_of(e.condition):
        _declared(atom, preds)
        for v in atom.variables():
            if v.name not in scope:
                forall.setdefault(v.name, v)
    inner = scope | set(forall)
    for simple in e.effects:
        if isinstance(simple, DefaultNegatedEffect):
            return _effect(simple, action, scope, preds)
        _effect_atom(simple.atom, action, preds)
        _bound(simple.atom, inner, f"the effects of {action}")
    return When(e.effects, e.condition, tuple(forall.values()), e.span)


def _effect_atom(atom: Atom, action: str, preds: dict[str, Predicate]) -> None:
    if _declared(atom, preds).static:
        raise Va2pddlError(
            f"{atom.pred} is static and cannot be an effect of {action}; "
            f"expected a dynamic predicate",
            atom.span,
        )


def _bound(atom: Atom, scope: set[str], where: str) -> None:
    for v in atom.variables():
        if v.name not in scope:
            raise Va2pddlError(
                f"variable {v} in {where} is bound nowhere; expected a parameter of the action "
                f"(or, in a conditional effect, a variable of its condition)",
                v.span,
            )


def _constants_of(decls: Iterable[ActionDecl]) -> tuple[Const, ...]:
    out: list[Const] = []
    for d in decls:
        atoms = [a for a, _ in atoms_of(d.precondition)]
        for e in d.effects:
            if isinstance(e, When):
                atoms += [a for a, _ in atoms_of(e.condition)] + [x.atom for x in e.effects]
            else:
                atoms.append(e.atom)
        out += [t for a in atoms for t in a.args if isinstance(t, Const)]
    return tuple(out)


# -- problem ---------------------------------------------------------------------------


def _problem(spec: Spec, preds: dict[str, Predicate]) -> Problem:
    for fact in spec.init:
        _declared(fact, preds)
        _ground(fact, "a fact of init")
    if not spec.goals:
        raise Va2pddlError("the problem has 'init' but no 'goal' block", spec.init[0].span)
    if len(spec.goals) > 1:
        raise Va2pddlError(
            f"a second 'goal' block; the first is at {spec.goals[0][1]}", spec.goals[1][1]
        )
    formula, _ = spec.goals[0]
    goal: list[Atom | Not] = []
    for lit in conjuncts(formula):
        if isinstance(lit, Or):
            first = atoms_of(lit)[0][0]
            raise Va2pddlError(
                "a goal is ground atoms and 'not' atoms joined by '&'; '|' is not allowed",
                first.span,
            )
        assert isinstance(lit, (Atom, Not))  # conjuncts() flattens every And
        atom = lit.atom if isinstance(lit, Not) else lit
        _declared(atom, preds)
        _ground(atom, "the goal")
        goal.append(lit)
    objects = dict.fromkeys(c.name for c in _problem_constants(spec))
    return Problem(tuple(objects), tuple(dict.fromkeys(spec.init)), tuple(goal))


def _problem_constants(spec: Spec) -> tuple[Const, ...]:
    atoms = list(spec.init) + [a for f, _ in spec.goals for a, _ in atoms_of(f)]
    return tuple(t for a in atoms for t in a.args if isinstance(t, Const))


def _ground(atom: Atom, where: str) -> None:
    for v in atom.variables():
        raise Va2pddlError(
            f"variable {v} in {where}; expected constants only (lower-case or digits)", v.span
        )


# -- names -----------------------------------------------------------------------------


def _unique_lowercase(
    names: Iterable[tuple[str, Span | None]], what: str, same_ok: bool = False
) -> None:
    """PDDL does not tell case apart, so two names equal once lower-cased are an error."""
    seen: dict[str, tuple[str, Span | None]] = {}
    for name, span in names:
        key = name.lower()
        if key in seen:
            other, where = seen[key]
            if other == name and same_ok:
                continue
            if other == name:
                raise Va2pddlError(f"{what} {name} is declared twice (first at {where})", span)
            raise Va2pddlError(
                f"{what} {name} and {other} (at {where}) are the same name in PDDL, "
                f"which does not tell case apart",
                span,
            )
        seen[key] = (name, span)

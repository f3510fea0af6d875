"""to_up(task, actions) -> a Unified Planning Problem with action costs, built in memory."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from functools import lru_cache

import unified_planning as up
from unified_planning.model import Fluent, InstantaneousAction, Object, Problem, Variable
from unified_planning.model.metrics import MinimizeActionCosts

from ..dsl.syntax import Add, And, Atom, Const, Formula, Not, Or, Var, When
from ..model import Action, Predicate, Task

#: the one type of the DSL, which has none. Not `object`: the `pddl` package rejects an
#: undeclared `object` type, and UP declares no (:types) for it.
OBJECT_TYPE = "entity"


class SparseProblem(Problem):
    """A Problem whose `initial_values` lists only the facts that were set.

    UP's `Problem.initial_values` builds an entry for every possible ground atom, which makes
    writing PDDL cost time in the number of ground atoms (N^3 and worse). Every fluent of a
    va2pddl task is Boolean with default false, and PDDLWriter skips false values, so the
    explicit facts give the same text at a cost proportional to the facts.
    """

    @property
    def initial_values(self):
        return dict(self.explicit_initial_values)

    def clone(self):
        """A SparseProblem again: up_fast_downward clones the problem before writing it
        (to add its goal action), and a plain clone would write dense again (18 s instead
        of 0.2 s at 20 corridor rooms)."""
        new = super().clone()
        new.__class__ = SparseProblem
        return new


@lru_cache(maxsize=1)
def environment() -> up.environment.Environment:
    """The UP environment of va2pddl: no credits banner, and one namespace a kind of name."""
    env = up.environment.get_environment()
    env.credits_stream = None
    # PDDL keeps predicates, actions and objects apart; UP would reject `opened` as both a
    # constant and a predicate. Its writer renames the object in the PDDL and maps it back.
    env.error_used_name = False
    warnings.filterwarnings("ignore", message=".*already defined.*")
    warnings.filterwarnings("ignore", message="We cannot establish whether.*")
    # UP's PDDLReader calls pyparsing's old names; the user can do nothing about it.
    warnings.filterwarnings("ignore", message=".*deprecated - use.*")
    return env


def _parameters(p: Predicate, obj, env) -> list[up.model.Parameter]:
    """The predicate's own placeholder names where it has them, x0, x1, ... otherwise."""
    names = p.params if len(p.params) == p.arity else tuple(f"x{i}" for i in range(p.arity))
    return [up.model.Parameter(n, obj, env) for n in names]


def to_up(task: Task, actions: Sequence[Action] | None = None, name: str = "task") -> Problem:
    """Build the UP problem of `task` with `actions` (default: the domain's own actions)."""
    env = environment()
    tm, em = env.type_manager, env.expression_manager
    obj = tm.UserType(OBJECT_TYPE)
    problem = SparseProblem(name, env)
    fluents = {
        p.name: Fluent(p.name, tm.BoolType(), _parameters(p, obj, env), env)
        for p in task.domain.predicates
    }
    for f in fluents.values():
        problem.add_fluent(f, default_initial_value=False)
    # static numeric functions that action costs read (their values set below)
    functions = {}
    for a in task.domain.actions if actions is None else actions:
        t = a.cost_term
        if t is not None and t.pred not in functions:
            params = [up.model.Parameter(f"x{i}", obj, env) for i in range(len(t.args))]
            functions[t.pred] = Fluent(t.pred, tm.IntType(), params, env)
            problem.add_fluent(functions[t.pred])
    objects = {o: Object(o, obj, env) for o in task.objects}
    problem.add_objects(objects.values())

    def term(t, scope):
        return scope[t.name] if isinstance(t, Var) else objects[t.name]

    def atom(a: Atom, scope):
        return fluents[a.pred](*(term(t, scope) for t in a.args))

    def formula(f: Formula, scope):
        if isinstance(f, Atom):
            return atom(f, scope)
        if isinstance(f, Not):
            return em.Not(atom(f.atom, scope))
        parts = [formula(i, scope) for i in f.items]
        if isinstance(f, And):
            return em.And(*parts) if parts else em.TRUE()
        assert isinstance(f, Or)
        return em.Or(*parts)

    costs = {}
    for a in task.domain.actions if actions is None else actions:
        ua = InstantaneousAction(a.name, {p: obj for p in a.params}, _env=env)
        scope = {p: ua.parameter(p) for p in a.params}
        pre = formula(a.precondition, scope)
        if not pre.is_true():
            ua.add_precondition(pre)
        for e in a.effects:
            if isinstance(e, When):
                inner = dict(scope)
                inner.update({v.name: Variable(v.name, obj, env) for v in e.forall})
                cond = formula(e.condition, inner)
                for s in e.effects:
                    ua.add_effect(
                        atom(s.atom, inner),
                        isinstance(s, Add),
                        cond,
                        forall=[inner[v.name] for v in e.forall],
                    )
            else:
                ua.add_effect(atom(e.atom, scope), isinstance(e, Add))
        problem.add_action(ua)
        if a.cost_term is not None:
            costs[ua] = functions[a.cost_term.pred](*(term(t, scope) for t in a.cost_term.args))
        else:
            costs[ua] = em.Int(a.cost)
    problem.add_quality_metric(MinimizeActionCosts(costs, environment=env))
    if task.problem is not None:
        for fact in task.problem.init:
            problem.set_initial_value(atom(fact, {}), True)
        for fact, value in task.problem.values:
            if fact.pred in functions:
                args = (objects[t.name] for t in fact.args)
                problem.set_initial_value(functions[fact.pred](*args), em.Int(value))
        for g in task.problem.goal:
            problem.add_goal(formula(g, {}))
    return problem


__all__ = ["to_up", "SparseProblem", "environment", "Const"]

"""Change: one edit of a task, as data; apply(task, changes) makes the edited copy.

The kinds (README, "Repairs"):
- add_fact / remove_fact: a ground atom added to or removed from the initial state
  (`where` is "init"); a static fact is added the same way;
- add_effect: an effect over an action's parameters (`where` is the action); `params`
  are parameters it gains for arguments its own ones cannot carry, each kept to its
  kind by the unary static preconditions in `requires`;
- add_action: a new action (`where` is its name) that undoes an action which makes the
  literal's opposite: its precondition is the state that action leaves (what it adds, and
  what it needs and leaves alone), its effects the reverse of that action's (gripper's
  drop, made from pick), or, as a last resort, one whose only effect is the literal;
- remove_goal: a goal literal dropped (`where` is "goal").
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..dsl.syntax import Add, And, Atom, Del, Not, atom_of, conjuncts
from ..errors import Va2pddlError
from ..model import Action, Task
from ..static_check import show

ADD_FACT, REMOVE_FACT, ADD_EFFECT, ADD_ACTION, REMOVE_GOAL = (
    "add_fact",
    "remove_fact",
    "add_effect",
    "add_action",
    "remove_goal",
)
KINDS = (ADD_FACT, REMOVE_FACT, ADD_EFFECT, ADD_ACTION, REMOVE_GOAL)


_PLACES = {
    ADD_FACT: "add {} to the initial state",
    REMOVE_FACT: "remove {} from the initial state",
    REMOVE_GOAL: "drop {} from the goal",
}


@dataclass(frozen=True)
class Change:
    kind: str
    where: str  # "init", "goal", or the name of the action that gains the effect
    literal: Atom | Not  # ground, or over the action's parameters for add_effect
    params: tuple[str, ...] = ()
    requires: tuple[Atom, ...] = ()
    action: Action | None = None  # add_action: the new action
    undoes: str = ""  # add_action: the action it undoes, if any

    @property
    def size(self) -> int:
        """What a repair's rank counts: each fact, effect, goal, new action and new
        parameter is one."""
        return 1 + len(self.params)

    def shown(self) -> str:
        """The literal in the user's words: `at(ball1, roomb)`, `not at(?b, ?r)`."""
        return _lit(self.literal)

    def sentence(self) -> str:
        """`add isCard(key14) to the initial state`."""
        if self.kind in _PLACES:
            return _PLACES[self.kind].format(self.shown())
        if self.kind == ADD_ACTION:
            assert self.action is not None
            head = f"{self.where}({', '.join('?' + p for p in self.action.params)})"
            if self.undoes:
                return f"add an action {head} that undoes {self.undoes}, making {self.shown()}"
            pre = " & ".join(
                _lit(c) for c in conjuncts(self.action.precondition) if isinstance(c, (Atom, Not))
            )
            return f"add an action {head} whose only effect is {self.shown()}" + (
                f" (precondition {pre})" if pre else ""
            )
        what = (
            f"the delete effect {self.shown()[4:]}"
            if isinstance(self.literal, Not)
            else self.shown()
        )
        text = f"add {what} to the effects of {self.where}"
        if self.params:
            kinds = " & ".join(show(r).replace(",", ", ") for r in self.requires)
            new = ", ".join(f"?{p.lstrip('?')}" for p in self.params)
            text += f", with the new parameter{'s' if len(self.params) > 1 else ''} {new}"
            text += f" ({kinds})" if kinds else ""
        return text

    def to_dict(self) -> dict:
        return {
            "kind": self.kind,
            "where": self.where,
            "literal": _compact(self.literal),
            "params": [f"?{p.lstrip('?')}" for p in self.params],
            **(_action_dict(self.action) if self.action is not None else {}),
        }


def _lit(lit: Atom | Not) -> str:
    atom = atom_of(lit)
    text = show(atom).replace(",", ", ")
    return f"not {text}" if isinstance(lit, Not) else text


def _compact(lit: Atom | Not) -> str:
    """A literal as the JSON report writes atoms: `at(?b,?r)`."""
    return _lit(lit).replace(", ", ",")


def _action_dict(a: Action) -> dict:
    """A new action in the JSON report: its parameters, precondition and effects."""
    return {
        "action": {
            "name": a.name,
            "params": [f"?{p}" for p in a.params],
            "precondition": [
                _compact(c) for c in conjuncts(a.precondition) if isinstance(c, (Atom, Not))
            ],
            "effects": [
                _compact(e.atom if isinstance(e, Add) else Not(e.atom))
                for e in a.effects
                if isinstance(e, (Add, Del))
            ],
        }
    }


def apply(task: Task, changes: tuple[Change, ...]) -> Task:
    """The task with every change made (the task itself is left as it is)."""
    assert task.problem is not None
    init, goal = list(task.problem.init), list(task.problem.goal)
    actions = {a.name: a for a in task.domain.actions}
    for c in changes:
        if c.kind == ADD_FACT and c.literal not in init:
            assert isinstance(c.literal, Atom)
            init.append(c.literal)
        elif c.kind == REMOVE_FACT:
            init = [f for f in init if f != c.literal]
        elif c.kind == REMOVE_GOAL:
            goal = [g for g in goal if g != c.literal]
        elif c.kind == ADD_ACTION:
            assert c.action is not None
            actions[c.where] = c.action
        elif c.kind == ADD_EFFECT:
            a = actions[c.where]
            if set(c.params) & set(a.params):
                raise Va2pddlError(f"{c.where} has a parameter {c.params} already")
            lit = c.literal
            effect = Del(lit.atom) if isinstance(lit, Not) else Add(lit)
            pre = a.precondition if not c.requires else And((a.precondition, *c.requires))
            actions[c.where] = replace(
                a, params=a.params + c.params, precondition=pre, effects=a.effects + (effect,)
            )
    domain = replace(task.domain, actions=tuple(actions.values()))
    problem = replace(task.problem, init=tuple(init), goal=tuple(goal))
    return Task(domain, problem)


def describe(changes: tuple[Change, ...]) -> str:
    """The changes in one sentence, facts of one kind gathered: `add a, b and c to the
    initial state; add p(?x) to the effects of move`."""
    parts: list[str] = []
    gathered: dict[str, list[str]] = {}
    for c in changes:
        if c.kind in _PLACES:
            if c.kind not in gathered:
                gathered[c.kind] = []
                parts.append(c.kind)
            gathered[c.kind].append(c.shown())
        else:
            parts.append(c.sentence())
    out = []
    for p in parts:
        if p in gathered:
            items = gathered[p]
            listed = items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]
            out.append(_PLACES[p].format(listed))
        else:
            out.append(p)
    return "; ".join(out)

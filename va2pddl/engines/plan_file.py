"""read_plan(path, problem) -> steps: a plan file another planner wrote, in the task's names.

A plan file (Fast Downward's `sas_plan`, and most planners' output) has one step a line,
`(action arg ...)`, with `;` comments; a `0.000:` time stamp before a step and a `[1]`
duration after it are allowed. Names are PDDL's, as UP's PDDLWriter wrote them for this
very problem, so the writer's own name map turns them back into the task's names (it
renames an object that shares a predicate's name, e.g. `opened_0`). The plan is replayed
with UP's plan validator before it is believed.
"""

from __future__ import annotations

import re
from pathlib import Path

from unified_planning.exceptions import UPException
from unified_planning.io import PDDLWriter
from unified_planning.model import Action as UPAction
from unified_planning.model import Object
from unified_planning.model import Problem as UPProblem
from unified_planning.plans import ActionInstance, SequentialPlan

from ..errors import Source, Span, Va2pddlError, read_source
from ..pddl.build import environment
from .solve import Step

_STEP = re.compile(r"\(([^()]*)\)")


def read_plan(path: str | Path, problem: UPProblem) -> tuple[Step, ...]:
    """The steps of the plan file, checked to apply in order and to reach the goal."""
    src = read_source(path)
    writer = PDDLWriter(problem)
    writer.get_domain(), writer.get_problem()  # fills the writer's name map
    instances: list[ActionInstance] = []
    spans: list[Span] = []
    for line_no, line in enumerate(src.text.splitlines(), 1):
        text = line.split(";", 1)[0]
        for m in _STEP.finditer(text):
            span = Span(src, line_no, m.start() + 1)
            instances.append(_instance(m.group(1).split(), writer, span))
            spans.append(span)
        if text.strip() and not _STEP.search(text):
            raise Va2pddlError("expected a plan step `(action arg ...)`", Span(src, line_no, 1))
    _validate(problem, instances, spans, src)
    return tuple(
        Step(ai.action.name, tuple(str(p) for p in ai.actual_parameters)) for ai in instances
    )


def _instance(words: list[str], writer: PDDLWriter, span: Span) -> ActionInstance:
    if not words:
        raise Va2pddlError("an empty plan step", span)
    name, *args = (w.lower() for w in words)
    action = _item(writer, name, UPAction, "action", span)
    if len(args) != len(action.parameters):
        raise Va2pddlError(
            f"{name} takes {len(action.parameters)} arguments, the step gives {len(args)}", span
        )
    objects = [_item(writer, a, Object, "object", span) for a in args]
    return ActionInstance(action, tuple(objects))


def _item(writer: PDDLWriter, name: str, kind: type, what: str, span: Span):
    try:
        item = writer.get_item_named(name)
    except UPException:
        item = None
    if not isinstance(item, kind):
        raise Va2pddlError(f"unknown {what} {name}: the task has no {what} of that name", span)
    return item


def _validate(
    problem: UPProblem, instances: list[ActionInstance], spans: list[Span], src: Source
) -> None:
    with environment().factory.PlanValidator(name="sequential_plan_validator") as v:
        result = v.validate(problem, SequentialPlan(instances, environment()))
    if result.status.name == "VALID":
        return
    bad = result.inapplicable_action
    if bad is not None:
        i = next((i for i, ai in enumerate(instances) if ai is bad), None)
        if i is None:
            i = instances.index(bad)
        raise Va2pddlError(
            f"step {i + 1} does not apply to this task: its precondition does not hold",
            spans[i],
        )
    end = Span(src, max(len(src.text.splitlines()), 1), 1)
    raise Va2pddlError("the plan does not reach the goal of this task", end)

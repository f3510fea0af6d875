"""What one plan over the normal and the virtual actions shows (for `explain-plan`), and
the stage calls that would confirm it (`--confirm`).

A single plan shows less than the stages: a full step is a lack of action only when the
task has no plan with the normal actions (stage 0); a plan of semi steps alone is a
candidate layout problem only, for a lack of action may hide behind it when stage 1 was
never asked (as in the paper's Case 1).
"""

from __future__ import annotations

from dataclasses import replace

from ..engines import Outcome, Step
from ..model import FULL, SEMI, Task
from ..virtual import VirtualSet, ground_effect
from .calls import Caller
from .checks import minimise, without_full
from .run import Goal, Run, show_goal


def plan_verdict(task: Task, virtual: VirtualSet, plan: tuple[Step, ...], source: str) -> Run:
    """The verdict a plan alone suggests, unconfirmed: no virtual step, solved; a full step,
    a lack of action (with a semi step too, and a layout problem); semi steps alone, a
    layout problem whose first subgoal is the first semi step's effect."""
    assert task.problem is not None
    kinds = [virtual.by_name[s.action].kind if s.action in virtual.by_name else None for s in plan]
    goals: tuple[Goal, ...] = (task.problem.goal,)
    common = Run("solved", 0, source, plan, goals, optimal=False, minimal=False, confirmed=False)
    unasked = "the stage calls it rests on were not made; `--confirm` makes them"
    if FULL in kinds:
        both = SEMI in kinds
        verdict = "lack_of_action_and_layout" if both else "lack_of_action"
        note = "a candidate: it holds only if the task has no plan with the normal actions"
        if both:
            note += " nor with the full virtual actions alone"
        return replace(common, verdict=verdict, stage=2 if both else 1, notes=(note, unasked))
    if SEMI in kinds:
        step = plan[kinds.index(SEMI)]
        sub = (ground_effect(virtual.by_name[step.action], step.args),)
        notes = (
            "a candidate layout problem: a lack of action may hide behind it unless the "
            "task has no plan with the full virtual actions alone",
            f"{show_goal(sub)} is the first subgoal; `va2pddl explain` follows the goal list",
            unasked,
        )
        return replace(common, verdict="layout", stage=2, notes=notes, goal_list=goals + (sub,))
    return Run("solved", 0, source, plan=plan, goal_list=goals, confirmed=True, optimal=False)


def confirm(c: Caller, run: Run) -> Run:
    """Make the stage calls the plan's verdict rests on: stage 0 must prove no plan, and
    for a plan with semi steps, stage 1 too (where there are full virtual actions). A plan
    that either call finds replaces the verdict; then the plan's virtual steps are reduced."""
    assert c.task.problem is not None
    if run.verdict == "solved" or run.plan is None:
        return replace(run, calls=tuple(c.calls))
    goal = c.task.problem.goal
    asks: list[tuple[int, tuple[str, ...]]] = [(0, ())]
    if run.verdict != "lack_of_action" and c.virtual.full:
        asks.append((1, (FULL,)))
    for stage, kinds in asks:
        o = c.attempt(stage, kinds, goal, disable_goal=False, purpose="confirm").outcome
        if o.status == "unsolvable":
            continue
        if o.status != "solved":
            note = f"not confirmed: the stage-{stage} call ended {o.status}"
            return replace(run, notes=(note,), calls=tuple(c.calls))
        note = f"the stage-{stage} call found a plan, so the plan file's verdict does not hold"
        if stage == 0:
            return Run("solved", 0, o.planner, plan=o.plan, goal_list=(goal,),
                       optimal=o.optimal, notes=(note,), calls=tuple(c.calls))  # fmt: skip
        r = minimise(c, 1, goal, o, none_without_virtual=True)
        return Run(
            "lack_of_action",
            1,
            o.planner,
            plan=r.outcome.plan,
            goal_list=(goal,),
            optimal=r.outcome.optimal,
            minimal=r.minimal,
            notes=(note,),
            calls=tuple(c.calls),
        )
    plan = Outcome("solved", run.planner, run.plan)
    sure, notes = True, ["confirmed by the stage calls below"]
    if run.verdict == "lack_of_action_and_layout":
        # a full step beside semi ones: is there a plan without any full step?
        plan, sure, said = without_full(c, goal, plan)
        notes.append(said)
    r = minimise(c, run.stage, goal, plan, none_without_virtual=True)
    again = plan_verdict(c.task, c.virtual, r.outcome.plan or (), run.planner)
    notes += [n for n in again.notes[1:] if "--confirm" not in n]
    return replace(
        again, confirmed=sure, minimal=r.minimal, notes=tuple(notes), calls=tuple(c.calls)
    )

"""The re-checks that make a plan from a planner that does not minimise cost say no more
than the paper's method would (issue 9).

- `minimise`: drop needless virtual steps. A ground virtual action v of the plan is
  needless when a plan exists with the normal actions and the plan's other virtual steps
  only (no new one); that plan is kept instead. One pass in plan order gives a
  subset-minimal set when every "no plan" on the way is a proof: a step found needed
  stays needed for every subset of the steps around it. Where several steps are left,
  one more call asks whether a single virtual step of the same kind does it instead (a
  greedy plan may take two where one would do, as the paper's costs would not), and
  keeps that plan.
- `without_full`: stage 2 again with the full virtual actions off, for a plan with a full
  step; a plan then means a layout problem alone.
A cost-optimal plan needs neither: under the paper's step bound N it never pays C x N
for a virtual step it can do without, nor C x N x N for a full step where semi ones do.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..engines import Outcome, Step
from ..model import SEMI
from ..virtual import Ground, VirtualSet
from .calls import Caller
from .run import Goal, show_goal


def grounds(plan: tuple[Step, ...], virtual: VirtualSet) -> list[Ground]:
    """The distinct ground virtual actions of a plan, in plan order."""
    seen = {(s.action, s.args): None for s in plan if s.action in virtual.by_name}
    return list(seen)


@dataclass(frozen=True)
class Reduced:
    """A plan after `minimise`: the plan kept, whether it is known to be minimal, and what
    was dropped."""

    outcome: Outcome
    minimal: bool
    dropped: tuple[Ground, ...] = ()


def minimise(
    c: Caller, stage: int, goal: Goal, outcome: Outcome, none_without_virtual: bool
) -> Reduced:
    """Reduce the plan's virtual steps to a subset-minimal set, within the run's budget of
    re-check calls. `none_without_virtual`: the goal is known to have no plan with the
    normal actions alone (stage 0's proof), so the last step needs no call; nor does it
    where the relaxed model of stage 0 does not reach the goal (Caller.relaxed_proof)."""
    if outcome.optimal:
        return Reduced(outcome, True)
    assert outcome.plan is not None
    current, minimal = outcome, True
    tested: set[Ground] = set()
    dropped: list[Ground] = []
    asked_one = False
    while True:
        steps = grounds(current.plan or (), c.virtual)
        todo = [g for g in steps if g not in tested]
        if not todo:
            one = None if asked_one else _one_step(c, stage, goal, steps)
            asked_one = True
            if one is None:
                break
            dropped += [g for g in steps if g not in grounds(one.plan or (), c.virtual)]
            current = one
            continue
        v = todo[0]
        tested.add(v)
        rest = frozenset(steps) - {v}
        if not rest and (none_without_virtual or c.relaxed_proof(goal, "minimise", stage)):
            continue  # no plan without any virtual step: known, or the relaxation proves it
        if c.checks_left() <= 0:
            c.progress("  re-check budget spent: the virtual steps may not be minimal")
            return Reduced(current, False, tuple(dropped))
        answer = c.restricted(stage, goal, rest, "minimise")
        if answer.status == "solved":
            current = answer
            dropped.append(v)
        elif answer.status != "unsolvable":
            minimal = False  # no proof either way: v stays
    return Reduced(current, minimal, tuple(dropped))


def _one_step(c: Caller, stage: int, goal: Goal, steps: list[Ground]) -> Outcome | None:
    """A plan with one virtual step for what `steps` (two or more, of one kind: semi at
    stage 2, full at stage 1) did, or None: none found, or no re-check left."""
    kinds = {c.virtual.by_name[name].kind for name, _ in steps}
    if len(steps) < 2 or len(kinds) != 1 or c.checks_left() <= 0:
        return None
    answer = c.one_step(stage, goal, kinds.pop(), disable_goal=stage == 2)
    return answer if answer.status == "solved" else None


def without_full(c: Caller, g: Goal, o: Outcome) -> tuple[Outcome, bool, str]:
    """A plan with a full step from a planner that does not minimise cost: plan g again
    without the full virtual actions. A plan then makes it a layout problem alone; a proof
    of none confirms the full step. Returns the plan to go on with, whether the kind is
    confirmed, and a note for the report."""
    if c.checks_left() <= 0:
        return o, False, "not confirmed: no re-check call was left to plan without full steps"
    again = c.attempt(2, (SEMI,), g, disable_goal=True, purpose="recheck").outcome
    if again.status == "solved":
        return (
            again,
            True,
            (
                f"{o.planner} first found a plan with a full virtual step for "
                f"{show_goal(g)}; without full virtual actions a plan exists, so no action is "
                f"missing there"
            ),
        )
    if again.status == "unsolvable":
        return o, True, "confirmed: without the full virtual actions there is no plan"
    return (
        o,
        False,
        (
            f"not confirmed: planning without the full virtual actions ended {again.status}, "
            f"so a layout problem alone may explain it"
        ),
    )

"""The goal atoms that fail together (issue 10): a subset-minimal set of goal atoms with no
plan, found with stage-0 calls before the virtual stages, which then explain that subset.

First each atom alone (a plan for each is cheap to find; an atom with no plan of its own
is the subset at once), then a deletion filter over the goal: an atom whose removal still
leaves no plan is dropped. Every "no plan" on the way is a proof, so an atom kept is one
without which a plan exists. Within a time share of the run (SUBSET_SHARE) and a number of
calls (two a goal atom); past either, the search stops and the whole goal is explained.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from ..engines import Outcome
from .calls import Caller
from .run import Goal

#: the share of the run's time limit the subset search may take
SUBSET_SHARE = 0.25


@dataclass(frozen=True)
class Subset:
    """The goal atoms to explain, and what the search established about them."""

    goal: Goal  # the subset, or the whole goal when the search stopped
    minimal: bool  # no atom of it can be dropped (every call on the way was a proof)
    singles_reached: bool  # each goal atom alone has a plan
    note: str = ""


def goal_subset(c: Caller, goal: Goal) -> Subset:
    """The subset-minimal unsolvable subset of `goal` (which stage 0 proved has no plan)."""
    start = time.perf_counter()
    budget = None if c.timeout is None else c.timeout * SUBSET_SHARE

    def spent() -> bool:
        return budget is not None and time.perf_counter() - start > budget

    singles = True
    for g in goal:
        if spent():
            return Subset(goal, False, False, "the goal-subset search ran out of its time")
        o = _stage0(c, (g,))
        if o.status == "unsolvable":
            return Subset((g,), True, False)
        singles = singles and o.status == "solved"
    kept = list(goal)
    minimal = True
    for g in goal:
        if len(kept) == 1:
            break
        rest = tuple(x for x in kept if x != g)
        if spent():
            return Subset(goal, False, singles, "the goal-subset search ran out of its time")
        o = _stage0(c, rest)
        if o.status == "unsolvable":
            kept = list(rest)
        elif o.status != "solved":
            minimal = False  # no proof either way: g stays
    return Subset(tuple(kept), minimal, singles)


def _stage0(c: Caller, goal: Goal) -> Outcome:
    """A stage-0 answer for a part of the goal: the relaxed model's proof where it gives
    one (an atom it does not reach), else a planner call."""
    purpose = "goal_subset"
    return c.relaxed_proof(goal, purpose) or c.attempt(0, (), goal, False, purpose).outcome

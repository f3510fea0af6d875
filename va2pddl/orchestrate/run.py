"""What the stages find: the verdict of a run, and how sure it is."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from ..dsl.syntax import Atom, Not
from ..engines import Step
from ..static_check import Finding

Goal = tuple[Atom | Not, ...]


def show_goal(goal: Goal) -> str:
    """`robAt(room5)`, `not robAt(room0)`, conjunctions joined by ` & `."""
    return " & ".join(str(g) for g in goal)


class Why(str, Enum):
    """Why a run is unexplained."""

    TIMEOUT = "timeout"  # a planner call or the total time limit ran out
    INCOMPLETE = "incomplete"  # a search ended with neither a plan nor a proof
    PLANNER_ERROR = "planner_error"  # a planner failed, or gave a plan that does not validate
    GOAL_LIST_LIMIT = "goal_list_limit"  # the goal-list loop grew past MAX_GOALS
    NO_STATIC_CAUSE = "no_static_cause"  # stage 3 found every static precondition met
    UNKNOWN_STATIC = "unknown_static"  # stage 3 found none unmet, but did not finish


#: the reasons of a run stopped by a limit (exit code 5), not by a planner's failure
LIMITS = (Why.TIMEOUT, Why.INCOMPLETE)


@dataclass(frozen=True)
class Call:
    """One planner call (or the relaxed-reachability run) of a run."""

    stage: int
    goal: str
    status: str
    seconds: float  # the whole call: building the UP problem, writing PDDL, the planner
    in_planner: float = 0.0  # inside the planner's processes (UP's engine_internal_time)
    planner: str = ""
    # stage: the stage's own call; goal_subset: a call of the goal-subset search;
    # unpruned: its retry without the pruning; recheck: stage 2
    # without the full virtual actions; minimise: a plan without one virtual step; confirm:
    # a stage call made for `explain-plan --confirm`; reachability: reach.py (no planner);
    # translation: the translation the goal-list calls share (engines/sas.py, no search);
    # facts: a call with static facts that a plan may add one of (facts.py)
    purpose: str = "stage"


@dataclass(frozen=True)
class Missing:
    """A fact that, added to the initial state, gives the task a plan (facts.py): a plan
    of the task with it was found and validated. `static`: of a static predicate (else a
    dynamic one's initial fact, facts.missing_start). `not_alone`: the unmet static atoms
    that stage 3 named and that calls proved, each added alone, to give no plan. `others`:
    more candidates of the same call that, each added alone, give a plan too (validated;
    the task alone does not tell which one it lacks); `others_ruled_out`: how many of the
    candidates left after those a call proved to give no plan, each added alone (0: no
    such proof)."""

    fact: Atom
    planner: str
    static: bool = True
    not_alone: tuple[Atom, ...] = ()
    others: tuple[Atom, ...] = ()
    others_ruled_out: int = 0
    # the normal steps of the validated plan of each of (fact, *others), in that order:
    # the repair search replays them on the task with the fact added (repair/search.py)
    plans: tuple[tuple[Step, ...], ...] = ()

    @property
    def kind(self) -> str:
        return "static fact" if self.static else "initial fact"


@dataclass(frozen=True)
class Run:
    """What the stages found. `verdict` is one of the explanation statuses.

    `confirmed`: every call the verdict rests on ended in a proof or a validated plan.
    `optimal`: the deciding plan came from a cost-optimal planner (None: no plan decides).
    `minimal`: no virtual step of the plans the verdict rests on can be dropped (None: no
    virtual step).
    """

    verdict: str
    stage: int
    planner: str  # the planner of the deciding call
    plan: tuple[Step, ...] | None = None
    goal_list: tuple[Goal, ...] = ()
    ring: tuple[Goal, ...] | None = None
    findings: tuple[Finding, ...] = ()
    calls: tuple[Call, ...] = ()
    why: Why | None = None  # set when the verdict is unexplained
    reason: str = ""
    reached_alone: Goal | None = None  # a subgoal planned with no virtual step
    confirmed: bool = True
    optimal: bool | None = None
    minimal: bool | None = None
    notes: tuple[str, ...] = ()  # what the re-checks did, in a person's words
    unknown: tuple[str, ...] = ()  # achievers whose static check did not finish
    # For each subgoal of the goal list after the first (and the one that closes a ring):
    # the normal step of the plan one level up that needs it, when one does.
    needed_for: tuple[Step | None, ...] = ()
    goal_subset: Goal | None = None  # the goal atoms that fail together, when searched
    # Stage 3: literals of the last goal that no normal action's effect can make so
    no_action: Goal = ()
    # Beyond the paper: a static fact whose addition gives the task a plan (facts.py)
    missing: Missing | None = None
    # Beyond the paper: how many candidate static facts calls proved, each added alone, to
    # give no plan (facts.py; 0: no such proof), so the repair search skips them
    ruled_out: int = 0
    # Beyond the paper: the facts that calls proved, each added alone, to give no plan
    # (facts.py), whether or not they were all the candidates: the repair search skips them,
    # and the report names those of them in the ring or a semi step (explain._no_fix)
    futile: frozenset[Atom] = frozenset()

    @property
    def limited(self) -> bool:
        """Unexplained because of a time limit or an incomplete search."""
        return self.why in LIMITS

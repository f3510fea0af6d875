"""The orchestrator: the progressive stages (stages.py) over recorded planner calls
(calls.py), with the re-checks of plans that a planner did not minimise (checks.py), and
what one plan alone shows (one_plan.py)."""

from .alternatives import alternatives, used_literals
from .calls import MAX_CHECKS, REACHABILITY, TRANSLATION, Attempt, Caller, Solver, cost_aware
from .one_plan import confirm, plan_verdict
from .run import LIMITS, Call, Goal, Missing, Run, Why, show_goal
from .stages import MAX_GOALS, STAGES, Found, Stage, orchestrate

__all__ = [
    "LIMITS",
    "MAX_CHECKS",
    "MAX_GOALS",
    "REACHABILITY",
    "TRANSLATION",
    "STAGES",
    "Attempt",
    "Call",
    "Caller",
    "Found",
    "Goal",
    "Missing",
    "Run",
    "Solver",
    "Stage",
    "Why",
    "alternatives",
    "confirm",
    "cost_aware",
    "orchestrate",
    "plan_verdict",
    "show_goal",
    "used_literals",
]

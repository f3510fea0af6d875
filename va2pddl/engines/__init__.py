"""Planners: the registry and one call to a UP OneshotPlanner."""

from .registry import AUTO_ORDER, DEFAULT_PLANNER, FEATURES, PLANNERS, Planner
from .solve import Outcome, Step, engines_of, oneshot_names, planner, solve

__all__ = [
    "AUTO_ORDER",
    "DEFAULT_PLANNER",
    "FEATURES",
    "PLANNERS",
    "Planner",
    "Outcome",
    "Step",
    "engines_of",
    "oneshot_names",
    "planner",
    "solve",
]

"""Planners: the registry (registry.py) and one call to a UP OneshotPlanner (solve.py).

Only the registry and the outcome types are imported here: solve.py imports UP's engines,
which cost seconds, so commands that do not plan never import it."""

from .outcome import Outcome, Step
from .registry import AUTO_ORDER, DEFAULT_PLANNER, FEATURES, PLANNERS, Planner, engines_of, lead

__all__ = [
    "AUTO_ORDER",
    "DEFAULT_PLANNER",
    "FEATURES",
    "PLANNERS",
    "Planner",
    "Outcome",
    "Step",
    "engines_of",
    "lead",
]

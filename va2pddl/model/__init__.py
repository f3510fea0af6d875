"""The checked model built from the DSL."""

from .check import build
from .domain import (
    BY_KIND,
    BY_STATIC,
    BY_TYPE,
    FULL,
    NORMAL,
    SEMI,
    UNIVERSE,
    Action,
    Domain,
    Predicate,
    Problem,
    Target,
    Task,
    facts_by_predicate,
    features,
)

__all__ = [
    "build",
    "Action",
    "Domain",
    "Predicate",
    "Problem",
    "Task",
    "Target",
    "features",
    "facts_by_predicate",
    "NORMAL",
    "SEMI",
    "FULL",
    "BY_TYPE",
    "BY_STATIC",
    "BY_KIND",
    "UNIVERSE",
]

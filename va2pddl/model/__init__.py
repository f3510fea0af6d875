"""The checked model built from the DSL."""

from .check import build
from .domain import FULL, NORMAL, SEMI, Action, Domain, Predicate, Problem, Task, features

__all__ = [
    "build",
    "Action",
    "Domain",
    "Predicate",
    "Problem",
    "Task",
    "features",
    "NORMAL",
    "SEMI",
    "FULL",
]

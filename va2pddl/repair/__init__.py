"""Repairs (issue 11): changes derived from an explanation (candidates.py), each kept only
when a planner finds a plan with it (search.py); changes.py holds the edits as data."""

from .candidates import candidates, tiers
from .changes import KINDS, Change, apply
from .search import (
    DEFAULT_BOUNDS,
    MAX_REPAIR_CALLS,
    NO_REPAIRS,
    REPAIR_CALL_SECONDS,
    REPAIR_SECONDS,
    WANTED,
    Bounds,
    Repair,
    Repairs,
    search,
)

__all__ = [
    "DEFAULT_BOUNDS",
    "NO_REPAIRS",
    "REPAIR_CALL_SECONDS",
    "KINDS",
    "MAX_REPAIR_CALLS",
    "REPAIR_SECONDS",
    "WANTED",
    "Bounds",
    "Change",
    "Repair",
    "Repairs",
    "apply",
    "candidates",
    "search",
    "tiers",
]

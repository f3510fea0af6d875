"""PDDL with action costs: the UP problem and its text."""

from .build import SparseProblem, environment, to_up
from .write import pddl_texts, write_pddl

__all__ = ["to_up", "SparseProblem", "environment", "pddl_texts", "write_pddl"]

"""PDDL text of a UP problem (UP's PDDLWriter), written atomically (files.py)."""

from __future__ import annotations

from pathlib import Path

from unified_planning.io import PDDLWriter
from unified_planning.model import Problem

from .files import write_texts


def pddl_texts(problem: Problem, with_problem: bool = True) -> tuple[str, str | None]:
    """The domain and problem text of `problem` (the problem text only when it has goals)."""
    writer = PDDLWriter(problem)
    domain = writer.get_domain()
    return domain, (writer.get_problem() if with_problem else None)


def write_pddl(problem: Problem, out_dir: str | Path, with_problem: bool = True) -> list[Path]:
    """Write `domain.pddl` (and `problem.pddl`) into out_dir; nothing half-written is left."""
    return write_texts(out_dir, *pddl_texts(problem, with_problem))

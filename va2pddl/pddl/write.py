"""PDDL text of a UP problem (UP's PDDLWriter), written atomically."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from unified_planning.io import PDDLWriter
from unified_planning.model import Problem

from ..errors import Va2pddlError


def pddl_texts(problem: Problem, with_problem: bool = True) -> tuple[str, str | None]:
    """The domain and problem text of `problem` (the problem text only when it has goals)."""
    writer = PDDLWriter(problem)
    domain = writer.get_domain()
    return domain, (writer.get_problem() if with_problem else None)


def write_pddl(problem: Problem, out_dir: str | Path, with_problem: bool = True) -> list[Path]:
    """Write `domain.pddl` (and `problem.pddl`) into out_dir; nothing half-written is left."""
    domain, prob = pddl_texts(problem, with_problem)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise Va2pddlError(f"{out}: exists and is not a directory")
    written = []
    for name, text in (("domain.pddl", domain), ("problem.pddl", prob)):
        if text is not None:
            written.append(write_atomically(out / name, text))
    return written


def write_atomically(target: str | Path, text: str) -> Path:
    """Write text to a temporary file beside target, then rename it into place."""
    target = Path(target)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError as e:
        raise Va2pddlError(f"{target}: cannot write: {e.strerror}") from None
    return target

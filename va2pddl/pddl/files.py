"""Files in and out, without UP: whether a file is PDDL, and writing text atomically (no
half-written output is ever left behind)."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from ..errors import Source, Va2pddlError


def is_pddl(src: Source) -> bool:
    """A PDDL file starts with `(` once comments and blanks are skipped; a DSL file never does."""
    text = re.sub(r";[^\n]*", "", src.text).lstrip()
    return text.startswith("(")


def write_texts(out_dir: str | Path, domain: str, problem: str | None) -> list[Path]:
    """Write `domain.pddl` (and `problem.pddl`) into out_dir; nothing half-written is left."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise Va2pddlError(f"{out}: exists and is not a directory")
    written = []
    for name, text in (("domain.pddl", domain), ("problem.pddl", problem)):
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

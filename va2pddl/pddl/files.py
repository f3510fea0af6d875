"""Files in and out, without UP: whether a file is PDDL, and writing text atomically (no
half-written output is ever left behind)."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from ..errors import Source, Span, Va2pddlError


def uncommented(text: str) -> str:
    """The text with each `;` comment blanked, every offset kept."""
    return re.sub(r";[^\n]*", lambda m: " " * len(m.group()), text)


def is_pddl(src: Source) -> bool:
    """A PDDL file starts with `(` once comments and blanks are skipped; a DSL file never does."""
    return uncommented(src.text).lstrip().startswith("(")


#: `define (domain NAME)` / `define (problem NAME)`: a DSL atom `define(domain)` has no name
#: after the word, and a DSL comment (`%`) is left out of the search
_DEFINE = re.compile(r"define\s*\(\s*(domain|problem)\s+[^\s(),]+\s*\)", re.IGNORECASE)


def broken_pddl(src: Source) -> Va2pddlError | None:
    """The error for a file that holds `(define (domain ...` or `(define (problem ...` but
    does not start with `(` (a stray word or character before it, or its `(` lost), where
    it would be read as a DSL file: at the first word, which PDDL does not allow there."""
    if is_pddl(src):
        return None
    if not _DEFINE.search(re.sub(r"%[^\n]*", "", uncommented(src.text))):
        return None
    span, word = first_word(src)
    return Va2pddlError(
        f"PDDL syntax error: expected '(' to open the file's (define ...), found '{word}'", span
    )


def first_word(src: Source) -> tuple[Span, str]:
    """Where the file's text begins, past blanks and `;` comments, and its first word (at
    most 20 characters; empty for a file of blanks and comments, at 1:1)."""
    text = uncommented(src.text)
    at = len(text) - len(text.lstrip())
    if at == len(text):
        return Span(src, 1, 1), ""
    return Span.at(src, at), text[at:].split(maxsplit=1)[0][:20]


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

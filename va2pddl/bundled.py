"""Where the bundled templates are: the package data of `va2pddl.templates` (the top-level
templates/ of a checkout, mapped so by pyproject.toml)."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path


def templates() -> Path:
    """The folder of the bundled templates, in a checkout or an install alike."""
    return Path(str(files("va2pddl.templates")))


def listing() -> list[Path]:
    """Every template file, relative to the folder."""
    root = templates()
    return sorted(p.relative_to(root) for p in root.rglob("*") if p.suffix in (".va", ".pddl"))

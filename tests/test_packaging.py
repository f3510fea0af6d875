"""pyproject.toml lists every package of va2pddl (the list is explicit, because templates/
is mapped into the package va2pddl.templates), and its package data takes every template."""

from __future__ import annotations

import tomllib

from .conftest import ROOT, TEMPLATES

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def test_every_package_is_listed():
    found = {
        ".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "va2pddl").rglob("__init__.py")
    }
    assert set(PYPROJECT["packages"]) == found | {"va2pddl.templates"}


def test_every_template_is_package_data():
    patterns = PYPROJECT["package-data"]["va2pddl.templates"]
    files = [
        p.relative_to(TEMPLATES).as_posix()
        for p in TEMPLATES.rglob("*")
        if p.is_file() and p.suffix in (".va", ".pddl")
    ]
    assert files
    taken = {p.relative_to(TEMPLATES).as_posix() for pat in patterns for p in TEMPLATES.glob(pat)}
    assert sorted(set(files) - taken) == []

"""Shared helpers: template paths, loading, and a CLI runner."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from va2pddl import api

ROOT = Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "templates"

#: every bundled (domain, problem) pair, with its optimal cost, or None if unsolvable
TEMPLATE_TASKS = {
    "rooms-solvable": ("rooms/domain.va", "rooms/solvable.va", 5),
    "rooms-case1": ("rooms/domain_no_open.va", "rooms/case1.va", None),
    "rooms-case2": ("rooms/domain.va", "rooms/case2.va", None),
    "rooms-case3": ("rooms/domain_card.va", "rooms/case3.va", None),
    "rooms-oneway": ("rooms/domain.va", "rooms/oneway.va", None),
    "rooms-one-hand": ("rooms/domain.va", "rooms/one_hand.va", None),
    "moveto": ("moveto/domain.va", "moveto/problem.va", 1),
    "greet": ("greet/domain.va", "greet/problem.va", 3),
}


def template(name: str) -> tuple[Path, Path]:
    d, p, _ = TEMPLATE_TASKS[name]
    return TEMPLATES / d, TEMPLATES / p


def load(name: str):
    return api.load(*template(name))


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()

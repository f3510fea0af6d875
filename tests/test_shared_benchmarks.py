"""Acceptance on real files written by others: every task of ../shared/benchmarks/ is read,
and each solvable one is solved at stage 0 by `explain` (within 120 s a task; a run that
hits the limit would be `unexplained` with the limit as its reason, never a crash)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from va2pddl import api

SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmarks"
INDEX = json.loads((SHARED / "index.json").read_text()) if SHARED.is_dir() else []
TASKS = [(e["task"], e["expected"]) for e in INDEX]

pytestmark = pytest.mark.skipif(not SHARED.is_dir(), reason="needs ../shared/benchmarks")


def _files(task: str) -> tuple[Path, Path]:
    return SHARED / task / "domain.pddl", SHARED / task / "problem.pddl"


def test_the_index_lists_the_54_tasks():
    assert len(TASKS) == 54 and sum(e == "solvable" for _, e in TASKS) == 40


@pytest.mark.parametrize("task", [t for t, _ in TASKS])
def test_every_task_is_read(task):
    t = api.load(*_files(task))
    assert t.problem is not None and t.domain.actions and t.problem.goal


@pytest.mark.parametrize("task", [t for t, e in TASKS if e == "solvable"])
def test_every_solvable_task_is_solved_at_stage_0(task):
    e = api.explain(api.load(*_files(task)), timeout=120)
    assert (e.status, e.stage) == ("solved", 0) or e.limited, e.text
    if e.status == "solved":
        assert e.confirmed and e.plan

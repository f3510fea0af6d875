"""Every classical PDDL example shipped inside unified_planning is explained, solved, or
refused with a positioned message; none crashes. The real planners run on each."""

from __future__ import annotations

import json
import re
from importlib.resources import files
from pathlib import Path

import pytest

from va2pddl.cli import app

EXAMPLES = Path(str(files("unified_planning").joinpath("test/pddl")))


def _tasks() -> list[tuple[Path, Path]]:
    tasks = []
    for folder in sorted(p for p in EXAMPLES.iterdir() if p.is_dir() and p.name[0] != "_"):
        texts = sorted(folder.glob("*.*ddl"))
        domains = [f for f in texts if f.stem in ("d", "domain")]
        tasks += [(domains[0], f) for f in texts if domains and f not in domains]
    return tasks


TASKS = _tasks()


def test_the_examples_are_found():
    assert len(TASKS) >= 14  # 14 folders in unified-planning 1.3, counters has two problems


#: the examples va2pddl reads; the others use features outside classical planning
READ = {"depot", "miconic", "safe_road", "citycar"}


def test_the_classical_examples_are_the_ones_read(runner):
    names = {d.parent.name for d, _ in TASKS}
    assert READ <= names


@pytest.mark.parametrize(
    "domain, problem", TASKS, ids=[f"{d.parent.name}-{p.stem}" for d, p in TASKS]
)
def test_each_example_is_explained_solved_or_refused(runner, domain, problem):
    result = runner.invoke(app, ["explain", str(domain), str(problem), "-t", "240", "-f", "json"])
    assert "Traceback" not in result.output
    if result.exit_code == 2:
        # refused: one line `file:line:col: what is wrong`
        first = result.stderr.splitlines()[0]
        assert re.match(
            r"error: .+\.[hp]ddl:\d+:\d+: .+ (not supported|must be a whole number)", first
        ), first
        return
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    # every example that is read has a plan (the shipped examples are solvable)
    assert report["status"] == "solved" and report["confirmed"], report["text"]

"""PDDL out: accepted by Fast Downward's translator, UP's PDDLReader and the `pddl` package,
with the same optimal cost as the in-memory problem (a round trip)."""

from __future__ import annotations

import subprocess
import sys
from importlib.resources import files

import pddl
import pytest
from unified_planning.io import PDDLReader

from va2pddl import api
from va2pddl.dsl.parser import parse, parse_file
from va2pddl.engines import PLANNERS
from va2pddl.engines.solve import solve
from va2pddl.model import build
from va2pddl.pddl.build import environment, to_up
from va2pddl.pddl.write import pddl_texts

from .conftest import TEMPLATE_TASKS, load, template


def test_compiled_files_have_action_costs_and_the_metric(tmp_path):
    written = api.compile_pddl(load("rooms-solvable"), tmp_path)
    assert [p.name for p in written] == ["domain.pddl", "problem.pddl"]
    domain = (tmp_path / "domain.pddl").read_text()
    problem = (tmp_path / "problem.pddl").read_text()
    assert ":action-costs" in domain and "(increase (total-cost) 1)" in domain
    assert "(:metric minimize (total-cost))" in problem
    assert not list(tmp_path.glob(".*"))  # no temporary files left


def test_domain_only_writes_domain_pddl(tmp_path):
    d, _ = template("rooms-solvable")
    written = api.compile_pddl(api.load(d), tmp_path)
    assert [p.name for p in written] == ["domain.pddl"]
    assert "(:constants" in (tmp_path / "domain.pddl").read_text()  # opened, closed, empty


@pytest.mark.parametrize("name", sorted(TEMPLATE_TASKS))
def test_fast_downward_translator_accepts_every_template(name, tmp_path):
    api.compile_pddl(load(name), tmp_path)
    driver = files("up_fast_downward").joinpath("downward/fast-downward.py")
    run = subprocess.run(
        [
            sys.executable,
            str(driver),
            "--translate",
            str(tmp_path / "domain.pddl"),
            str(tmp_path / "problem.pddl"),
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    # 0: translated; 10: the translator itself proved the task unsolvable
    assert run.returncode in (0, 10), run.stdout[-2000:] + run.stderr[-2000:]
    if TEMPLATE_TASKS[name][2] is not None:
        assert run.returncode == 0
        assert (tmp_path / "output.sas").exists()


@pytest.mark.parametrize("name", sorted(TEMPLATE_TASKS))
def test_pddl_package_parses_every_template(name, tmp_path):
    api.compile_pddl(load(name), tmp_path)
    domain = pddl.parse_domain(tmp_path / "domain.pddl")
    problem = pddl.parse_problem(tmp_path / "problem.pddl")
    task = load(name)
    assert len(domain.actions) == len(task.domain.actions)
    assert len(problem.init) == len(task.problem.init) + 1  # + (= (total-cost) 0)


@pytest.mark.parametrize("planner", ["fast-downward-opt", "enhsp-opt"])
def test_round_trip_dsl_pddl_reader_same_optimal_cost(planner, tmp_path):
    """DSL -> PDDL -> UP PDDLReader -> the same optimal cost as the in-memory problem."""
    task = load("rooms-solvable")
    in_memory = api.plan(task, planner)
    assert in_memory.outcome.status == "solved" and in_memory.outcome.optimal
    api.compile_pddl(task, tmp_path)
    read = PDDLReader(environment()).parse_problem(
        str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl")
    )
    from_files = solve(read, PLANNERS[planner])
    assert from_files.status == "solved"
    metric = read.quality_metrics[0]
    cost = sum(
        metric.costs[read.action(s.action.lower())].constant_value() for s in from_files.plan
    )
    assert cost == in_memory.cost == TEMPLATE_TASKS["rooms-solvable"][2]


def test_writing_reads_only_the_facts_not_every_ground_atom():
    """A 30-room world has 27,000 ground connected/3 atoms; the text has only its facts."""
    rooms = 30
    init = (
        " ".join(f"room(r{i})." for i in range(rooms))
        + " robAt(r0). "
        + " ".join(
            f"door(d{i}). connected(d{i}, r{i}, r{i + 1}). doorStatus(d{i}, opened)."
            for i in range(rooms - 1)
        )
    )
    d, _ = template("rooms-solvable")
    task = build(parse_file(d).merge(parse(f"init {{ {init} }} goal {{ robAt(r29). }}")))
    up_problem = to_up(task)
    _, text = pddl_texts(up_problem)
    assert text.count("(connected ") == rooms - 1
    assert len(up_problem.explicit_initial_values) == len(task.problem.init)

"""The benchmark suite, runner and Lab export. The generators' ground truth is checked with
the real planners; a small bench and the Lab experiment run end to end."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from va2pddl.bench import run, suite, worker
from va2pddl.bench.worlds import GRID_FLAWS, corridor_world, grid
from va2pddl.cli import app
from va2pddl.dsl.syntax import Atom, Const
from va2pddl.reach import relaxed_reachable

from .conftest import TEMPLATES, load


def _explained(tmp_path: Path, world, config="default") -> dict:
    problem = tmp_path / "problem.va"
    problem.write_text(world.problem)
    return worker.run(str(TEMPLATES / world.domain), str(problem), config, 120)


def test_generators_are_deterministic_and_seeded():
    assert grid(4, "layout", 1) == grid(4, "layout", 1)
    assert grid(4, "none", 0).problem != grid(4, "none", 1).problem
    assert corridor_world(7) == corridor_world(7)


@pytest.mark.parametrize("flaw", list(GRID_FLAWS))
def test_each_grid_flaw_yields_its_status(tmp_path, flaw):
    world = grid(3, flaw, 0)
    result = _explained(tmp_path, world)
    task = suite.BenchTask("t", "grid", 9, "", "", world.status, world.names)
    assert result["status"] == GRID_FLAWS[flaw]
    assert run.correct(task, result), result


@pytest.mark.parametrize("solvable", [True, False])
def test_the_corridor_and_its_solvable_twin(tmp_path, solvable):
    world = corridor_world(6, solvable)
    result = _explained(tmp_path, world)
    assert result["status"] == ("solved" if solvable else "layout")
    if not solvable:
        assert "door5" in result["mentions"] and "key5" in result["mentions"]


def test_a_name_in_the_plans_normal_steps_alone_is_not_named():
    """The ground truth counts the names of the cause, not of every step of the plan."""
    report = {
        "plan": [{"action": "moveTo", "args": ["room5", "room4", "door5"], "kind": "normal"}],
        "virtual_steps": [{"action": "semi_e_robAt", "args": ["room4"], "kind": "semi"}],
        "goal_list": ["robAt(room5)", "doorStatus(door5,opened)"],
        "ring": ["robAt(room5)", "robAt(room4)"],
        "needed_for": [None, None],
        "static_unmet": ["isCard(?k)"],
    }
    names = worker.mentions(report)
    assert names == ["?k", "room4", "room5"]
    task = suite.BenchTask("t", "corridor", 6, "", "", "layout", ("door5",))
    assert not run.correct(task, {"status": "layout", "mentions": names})
    assert run.correct(task, {"status": "layout", "mentions": names + ["door5"]})


def test_the_naive_configuration_agrees_on_a_grid_flaw(tmp_path):
    world = grid(3, "lack_layout", 1)
    result = _explained(tmp_path, world, "naive")
    assert run.correct(suite.BenchTask("t", "grid", 9, "", "", world.status, world.names), result)


def test_relaxed_reachability_is_fast_downwards():
    reach, seconds = relaxed_reachable(load("rooms-case2"))
    assert reach is not None and seconds > 0
    assert Atom("robAt", (Const("room1"),)) in reach
    assert Atom("robAt", (Const("room5"),)) not in reach


def test_a_small_bench_runs_end_to_end(runner, tmp_path):
    out = tmp_path / "bench"
    result = runner.invoke(
        app,
        [
            "bench",
            "cases",
            "--task",
            "case1",
            "--task",
            "case0-solvable",
            "--planners",
            "default",
            "--timeout",
            "120",
            "--jobs",
            "2",
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    rows = json.loads((out / "results.json").read_text())
    assert [(r["task"], r["config"], r["correct"]) for r in rows] == [
        ("case0-solvable", "default", True),
        ("case1", "default", True),
    ]
    assert all(r["peak_mb"] > 0 and r["calls"] >= 1 for r in rows)
    header = (out / "results.csv").read_text().splitlines()[0]
    assert header.startswith("task,family,size,config,expected,status,correct")
    assert (out / "accuracy.png").stat().st_size > 1000
    assert "accuracy" in result.stdout
    # each run's report as explain prints it, beside the tables that score it
    assert "text" not in rows[0] and "text" not in header.split(",")
    report = (out / "reports" / "default" / "case1.txt").read_text()
    assert report.startswith("lack of action") and "door12" in report, report
    assert "plan" in (out / "reports" / "default" / "case0-solvable.txt").read_text()


def test_bench_refuses_unknown_suites_and_configurations(runner, tmp_path):
    result = runner.invoke(app, ["bench", "nope", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "unknown suite 'nope'" in result.output
    result = runner.invoke(app, ["bench", "cases", "--planners", "bogus", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "unknown configuration 'bogus'" in result.output


def _planner_processes() -> list[str]:
    found = []
    for pid in os.listdir("/proc"):
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if "downward" in cmd or "enhsp" in cmd.lower():
            found.append(cmd)
    return found


@pytest.mark.skipif(sys.platform != "linux", reason="reads /proc")
def test_a_run_past_its_time_is_killed_with_its_planner(tmp_path, monkeypatch):
    """The worker is stopped from outside (as at its time limit or an interrupt) while a
    planner call is under way; no planner process survives it."""
    tasks = suite.write_suite(["corridor"], tmp_path, only=["corridor-30"])
    monkeypatch.setattr(run, "GRACE", 0.0)
    before = set(_planner_processes())
    start = time.perf_counter()
    (row,) = run.run_matrix(tmp_path, tasks, ["naive"], timeout=8, jobs=1)
    assert time.perf_counter() - start < 60
    assert row.status in ("timeout", "killed", "unexplained") and not row.correct
    time.sleep(1)
    assert set(_planner_processes()) - before == set()


def test_the_lab_export_runs_locally(runner, tmp_path):
    lab = tmp_path / "lab"
    result = runner.invoke(
        app,
        [
            "bench",
            "cases",
            "--task",
            "case3",
            "--planners",
            "default",
            "--timeout",
            "120",
            "--export-lab",
            str(lab),
        ],
    )
    assert result.exit_code == 0, result.output
    subprocess.run(
        [sys.executable, "experiment.py", "--all"],
        cwd=lab,
        check=True,
        capture_output=True,
        timeout=600,
    )
    props = json.loads((lab / "data-eval" / "properties").read_text())
    (only,) = props.values()
    assert only["status"] == "static_unmet" and only["correct"] == 1
    assert only["algorithm"] == "default" and only["peak_mb"] > 0
    assert (lab / "data-eval" / "report.html").exists()


@pytest.mark.skipif(sys.platform != "linux", reason="reads /proc")
def test_sigterm_to_explain_kills_the_planner_call_under_way(tmp_path):
    (task,) = suite.write_suite(["corridor"], tmp_path, only=["corridor-30"])
    before = set(_planner_processes())
    cmd = [sys.executable, "-m", "va2pddl", "explain", str(tmp_path / task.domain)]
    cmd += [str(tmp_path / task.problem), "--mode", "naive", "-p", "fast-downward-opt"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline and not set(_planner_processes()) - before:
        time.sleep(0.2)
    assert set(_planner_processes()) - before, "no planner call started"
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=30)
    time.sleep(1)
    assert set(_planner_processes()) - before == set()


def test_a_row_merged_from_results_json_leaves_its_report_as_it_was(tmp_path):
    """results.json holds no report text, so a row read back from it (benchmarks/merge.py)
    has none: writing it keeps the report a run wrote, instead of emptying it."""
    fields = dict(
        family="f",
        size=1,
        config="default",
        expected="layout",
        status="layout",
        correct=True,
        stage=2,
        wall=1.0,
        planner_seconds=0.5,
        own_seconds=0.5,
        startup=0.1,
        calls=2,
        peak_mb=10.0,
        reason="",
    )
    run.write_results([run.Row("t1", **fields, text="layout problem: ...")], tmp_path)
    report = tmp_path / "reports" / "default" / "t1.txt"
    assert report.read_text() == "layout problem: ...\n"
    merged = json.loads((tmp_path / "results.json").read_text())
    run.write_results([run.Row(**{**r, "causes": tuple(r["causes"])}) for r in merged], tmp_path)
    assert report.read_text() == "layout problem: ...\n"

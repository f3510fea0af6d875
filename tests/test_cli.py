"""The CLI through CliRunner: compile, plan and engines, with their formats and exit codes."""

from __future__ import annotations

import json

from va2pddl.cli import app

from .conftest import TEMPLATES, template


def test_compile_writes_both_files(tmp_path, runner):
    d, p = template("rooms-solvable")
    result = runner.invoke(app, ["compile", str(d), str(p), "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "domain.pddl").exists() and (tmp_path / "problem.pddl").exists()


def test_plan_json_has_the_documented_keys_and_dsl_names(runner):
    d, p = template("rooms-solvable")
    result = runner.invoke(app, ["plan", str(d), str(p), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data) == {"status", "planner", "cost", "plan"}
    assert data["status"] == "solved" and data["cost"] == 5
    assert data["plan"][2] == {
        "action": "openDoor",
        "args": ["door12", "hand1", "key12", "room1", "room2"],
    }


def test_plan_text_and_unsolvable_exit_code(runner):
    d, p = template("rooms-case2")
    result = runner.invoke(app, ["plan", str(d), str(p)])
    assert result.exit_code == 4 and "unsolvable" in result.stdout
    d, p = template("rooms-solvable")
    result = runner.invoke(app, ["plan", str(d), str(p), "-p", "enhsp-opt"])
    assert result.exit_code == 0 and "cost 5" in result.stdout
    assert "openDoor(door12, hand1, key12, room1, room2)" in result.stdout


def test_plan_with_unknown_or_unfit_planner_exits_3(runner):
    d, p = template("greet")
    result = runner.invoke(app, ["plan", str(d), str(p), "-p", "nope"])
    assert result.exit_code == 3 and "expected one of" in result.stderr
    result = runner.invoke(app, ["plan", str(d), str(p), "-p", "fast-downward-opt"])
    assert result.exit_code == 3 and "lacks conditional_effects" in result.stderr


def test_engines_lists_capabilities_and_fit(runner):
    d, p = template("greet")
    result = runner.invoke(app, ["engines", str(d), str(p)])
    assert result.exit_code == 0, result.output
    rows = {
        line.split("│")[1].strip(): line
        for line in result.stdout.splitlines()
        if line.startswith("│")
    }
    assert "no: lacks cond-eff" in rows["fast-downward-opt"]
    assert "ignores" in rows["fast-downward"] and "ignores" in rows["enhsp"]
    assert rows["fd-hmax"].rstrip("│ ").endswith("yes")


def test_explain_refuses_a_planner_that_ignores_costs_at_the_virtual_stages(runner):
    """Stage 0 may use it (the solvable task is solved); after a stage-0 "no plan", exit 3
    with the cost-aware planners named."""
    d, p = template("rooms-solvable")
    result = runner.invoke(app, ["explain", str(d), str(p), "-p", "fast-downward"])
    assert result.exit_code == 0 and "solved (stage 0, planner fast-downward)" in result.stdout
    d, p = template("rooms-case1")
    result = runner.invoke(app, ["explain", str(d), str(p), "-p", "fast-downward"])
    assert result.exit_code == 3, result.output
    assert "ignores action costs" in result.stderr and "fd-greedy" in result.stderr
    assert "Traceback" not in result.output


def test_engines_says_what_auto_means_for_explain(runner):
    result = runner.invoke(app, ["engines"])
    said = "for `explain` (--mode fast), lama+blind at stage 0 and greedy+symk after it"
    assert said in result.stdout and "(fd-greedy where up-symk is not installed)" in result.stdout


def test_explain_tries_statically_blocked_atoms_last_when_told(runner):
    """No road leads into the market, so at(van1, market) is statically blocked: with
    `--blocked-last` each goal-list call is made first without its semi virtual action,
    which is taken when no plan exists otherwise; by default the calls are as before. The
    cause is the same."""
    roads = TEMPLATES / "pddl/roads"
    args = ["explain", str(roads / "domain.pddl"), str(roads / "problem_no_way.pddl")]
    args += ["-f", "json", "--repairs", "0"]
    goals = {}
    for flag in ("--blocked-last", "--prune"):
        result = runner.invoke(app, [*args, flag])
        assert result.exit_code == 0, result.output
        data = json.loads(result.stdout)
        assert data["status"] == "static_unmet" and data["static_unmet"] == ["road(?a,market)"]
        goals[flag] = [c["goal"] for c in data["calls"] if c["stage"] == 2]
    assert goals["--blocked-last"][:3] == [
        "at(crate1,market) [pruned, blocked atoms off]",
        "at(crate1,market) [blocked atoms off]",
        "at(crate1,market)",
    ]
    assert not any("blocked" in g for g in goals["--prune"])


def test_blocked_last_without_pruning_is_refused(runner):
    d, p = template("rooms-case2")
    result = runner.invoke(app, ["explain", str(d), str(p), "--mode", "naive", "--blocked-last"])
    assert result.exit_code != 0 and "--blocked-last" in result.output
    assert "needs pruning" in result.output and "Traceback" not in result.output

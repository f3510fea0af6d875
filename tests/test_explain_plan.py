"""Virtual-action PDDL out, a foreign planner on it, and `explain-plan` mapping its plan back.

Fast Downward is run here directly on the files `compile --virtual all` writes, as a user
would run any PDDL planner, without going through va2pddl or UP.
"""

from __future__ import annotations

import json
import subprocess
import sys
from importlib.resources import files
from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.cli import app
from va2pddl.errors import Va2pddlError

from .conftest import TEMPLATES, template

FAST_DOWNWARD = files("up_fast_downward").joinpath("downward/fast-downward.py")


def fast_downward(domain: Path, problem: Path, plan: Path) -> None:
    """Cost-optimal A* with LM-cut, the naive configuration of the paper's costs."""
    subprocess.run(
        [
            sys.executable,
            str(FAST_DOWNWARD),
            "--plan-file",
            str(plan),
            str(domain),
            str(problem),
            "--search",
            "astar(lmcut())",
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )


def compiled(
    runner, tmp_path: Path, domain: Path, problem: Path, kinds: str = "all"
) -> tuple[Path, Path, Path]:
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["compile", str(domain), str(problem), "--virtual", kinds, "-o", str(out)]
    )
    assert result.exit_code == 0, result.output
    plan = tmp_path / "sas_plan"
    fast_downward(out / "domain.pddl", out / "problem.pddl", plan)
    return out / "domain.pddl", out / "problem.pddl", plan


def test_fast_downward_on_compiled_dsl_output_maps_back_to_case1(runner, tmp_path):
    """Stage 1 by hand: the full virtual actions only (`--virtual full`)."""
    d, p = template("rooms-case1")
    cd, cp, plan = compiled(runner, tmp_path, d, p, "full")
    assert "full_e_doorstatus" in plan.read_text()  # PDDL names, lower-case
    for files_given in ((d, p), (cd, cp)):  # the original task or the compiled files
        result = runner.invoke(
            app, ["explain-plan", *map(str, files_given), str(plan), "-f", "json"]
        )
        assert result.exit_code == 0, result.output
        report = json.loads(result.stdout)
        assert report["status"] == "lack_of_action"
        # the compiled files write PDDL's lower-case names, and these are reported
        assert json.loads(json.dumps(report["virtual_steps"]).lower()) == [
            {
                "action": "full_e_doorstatus",
                "args": ["door12", "opened"],
                "kind": "full",
                "atom": "doorstatus(door12,opened)",
                "positive": True,
            }
        ]
        assert report["virtual_steps"][0]["action"] == (
            "full_e_doorStatus" if files_given == (d, p) else "full_e_doorstatus"
        )
        assert report["planner"] == "plan file sas_plan"


def test_with_all_virtual_actions_a_semi_step_is_cheaper_than_a_full_one(runner, tmp_path):
    """`--virtual all` is the first call of stage 2: the goal's own virtual actions are off,
    and C*N for a semi step beats C*N*N for a full one, so case 1 reads as a layout problem
    one room short of the goal (which is why stage 1, `--virtual full`, comes first)."""
    d, p = template("rooms-case1")
    cd, _, plan = compiled(runner, tmp_path, d, p, "all")
    assert "va_disabled_semi_e_robat" in cd.read_text()
    e = api.explain_plan(api.load(d, p), plan)
    assert e.status == "layout" and not e.confirmed
    assert e.goal_list[1:] == ("robAt(room2)",)
    assert "va2pddl explain follows the goal list" in e.text.replace("`", "")
    assert "a candidate layout problem: a lack of action may hide behind it" in e.text
    assert "trust: NOT confirmed" in e.text and e.calls == ()


def test_confirm_makes_the_missing_stage_calls_and_finds_the_lack_of_action(runner, tmp_path):
    """Case 1: the semi-only plan of `--virtual all` is a candidate; --confirm asks stage 0
    and stage 1, and stage 1's plan (a full step) replaces it: a lack of action."""
    d, p = template("rooms-case1")
    _, _, plan = compiled(runner, tmp_path, d, p, "all")
    e = api.explain_plan(api.load(d, p), plan, confirm_calls=True)
    assert [(c.stage, c.purpose, c.status) for c in e.calls] == [
        (0, "confirm", "unsolvable"),
        (1, "confirm", "solved"),
    ]
    assert e.status == "lack_of_action"
    assert [str(s) for s in e.virtual_steps] == ["full_e_doorStatus(door12, opened)"]
    assert "the stage-1 call found a plan" in e.text


def test_confirm_confirms_a_lack_of_action(runner, tmp_path):
    d = TEMPLATES / "pddl/gripper/domain_no_drop.pddl"
    p = TEMPLATES / "pddl/gripper/problem.pddl"
    _, _, plan = compiled(runner, tmp_path, d, p, "full")
    result = runner.invoke(
        app, ["explain-plan", str(d), str(p), str(plan), "--confirm", "-f", "json"]
    )
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["status"] == "lack_of_action" and report["confirmed"]
    assert [c["purpose"] for c in report["calls"]][:1] == ["confirm"]
    assert "confirmed by the stage calls below" in report["notes"]


def test_fast_downward_on_compiled_pddl_output_maps_back_with_the_files_names(runner, tmp_path):
    d = TEMPLATES / "pddl/gripper/domain_no_drop.pddl"
    p = TEMPLATES / "pddl/gripper/problem.pddl"
    _, _, plan = compiled(runner, tmp_path, d, p, "full")
    e = api.explain_plan(api.load(d, p), plan)
    assert e.status == "lack_of_action" and not e.confirmed
    assert "a candidate: it holds only if the task has no plan with the normal actions" in e.text
    assert sorted(str(s) for s in e.virtual_steps) == [
        f"full_e_at(Ball{i}, roomB)" for i in (1, 2, 3)
    ]


def test_a_plan_with_semi_steps_only_is_a_layout_problem(runner, tmp_path):
    d, p = template("rooms-case2")
    _, _, plan = compiled(runner, tmp_path, d, p)
    e = api.explain_plan(api.load(d, p), plan)
    assert e.status == "layout" and e.stage == 2
    assert len(e.goal_list) == 2 and e.virtual_steps[0].kind == "semi"


def test_a_plan_of_normal_steps_says_the_task_is_solved(runner, tmp_path):
    d, p = template("rooms-solvable")
    _, _, plan = compiled(runner, tmp_path, d, p)
    e = api.explain_plan(api.load(d, p), plan)
    assert e.status == "solved" and not e.virtual_steps


@pytest.mark.parametrize(
    "text, where, words",
    [
        ("(moveTo room1 room0 door01)\n(fly room1)\n", (2, 1), "unknown action fly"),
        ("(moveto room1 room0)\n", (1, 1), "takes 3 arguments, the step gives 2"),
        ("(moveto room1 room0 door99)\n", (1, 1), "unknown object door99"),
        ("; cost = 1\n(moveto room2 room1 door12)\n", (2, 1), "step 1 does not apply"),
        ("(moveto room1 room0 door01)\n", (1, 1), "does not reach the goal"),
        ("moveto room1 room0 door01\n", (1, 1), "expected a plan step"),
    ],
)
def test_a_bad_plan_file_is_refused_at_its_line(tmp_path, text, where, words):
    plan = tmp_path / "plan"
    plan.write_text(text)
    with pytest.raises(Va2pddlError) as info:
        api.explain_plan(api.load(*template("rooms-case1")), plan)
    e = info.value
    assert words in e.message
    if words != "does not reach the goal":
        assert (e.span.line, e.span.column) == where

"""The README's snippets run: its DSL example plans, and its first command's parts work."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from importlib.resources import files

from va2pddl import api
from va2pddl.cli import app
from va2pddl.dsl.parser import parse
from va2pddl.model import build

from .conftest import ROOT

README = (ROOT / "README.md").read_text(encoding="utf-8")


def test_the_dsl_example_parses_and_plans():
    (block,) = re.findall(r"## The DSL.*?```\n(.*?)```", README, re.S)
    task = build(parse(block, "README.md"))
    result = api.plan(task)
    assert result.outcome.status == "solved" and result.cost == 1


def test_the_install_command_runs_compile_and_plan(tmp_path, runner, monkeypatch):
    (command,) = re.findall(r"```sh\n(bash scripts/install.sh .*?)\n```", README)
    parts = [shlex.split(p) for p in command.split("&&")]
    assert parts[0] == ["bash", "scripts/install.sh"]
    assert parts[1] == [".", ".venv/bin/activate"]
    monkeypatch.chdir(ROOT)
    for argv in parts[2:]:
        assert argv[0] == "va2pddl"
        args = [str(tmp_path / "out") if a == "out" else a for a in argv[1:]]
        result = runner.invoke(app, args)
        assert result.exit_code == 0, result.output
    assert (tmp_path / "out" / "problem.pddl").exists()


def test_the_test_command_is_what_ci_runs():
    (command,) = re.findall(r"```sh\n(\.venv/bin/python -m pytest[^\n]*)\n```", README)
    ci = (ROOT / ".ci" / "run").read_text()
    assert ci.strip().splitlines()[-1] == command


def test_the_pddl_users_example_runs(tmp_path, runner, monkeypatch):
    """Its commands in order; `fast-downward.py` is the driver up_fast_downward ships."""
    (block,) = re.findall(r"## For PDDL users.*?```sh\n(.*?)```", README, re.S)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "templates").symlink_to(ROOT / "templates")
    outputs = []
    for line in block.strip().splitlines():
        argv = shlex.split(line)
        if argv[0] == "fast-downward.py":
            driver = files("up_fast_downward").joinpath("downward/fast-downward.py")
            subprocess.run(
                [sys.executable, str(driver), *argv[1:]], check=True, capture_output=True
            )
            continue
        assert argv[0] == "va2pddl"
        result = runner.invoke(app, argv[1:])
        assert result.exit_code == 0, result.output
        outputs.append(result.stdout)
    assert "carry(Ball3, left)" in outputs[0] and "at(Ball3, roomA)" in outputs[0]
    assert "no action makes at(?b, roomB) true, for ?b = Ball" in outputs[-1]

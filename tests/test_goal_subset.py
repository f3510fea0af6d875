"""The goal atoms that fail together, found with real stage-0 calls before the virtual
stages (`--goal-subset`; off by default, see the README)."""

from __future__ import annotations

from pathlib import Path

from va2pddl import api

from .conftest import TEMPLATES

SWITCH = """(define (domain switch)
  (:predicates (on) (off) (down))
  (:action flip-on :parameters () :precondition (off) :effect (and (on) (not (off))))
  (:action flip-off :parameters () :precondition (on) :effect (and (off) (not (on)))))
"""
PROBLEM = """(define (problem both) (:domain switch)
  (:init (off)) (:goal (and (on) (off))))
"""


def _write(tmp_path: Path) -> tuple[Path, Path]:
    (tmp_path / "d.pddl").write_text(SWITCH)
    (tmp_path / "p.pddl").write_text(PROBLEM)
    return tmp_path / "d.pddl", tmp_path / "p.pddl"


def test_one_goal_atom_with_no_plan_of_its_own_is_the_subset():
    d = TEMPLATES / "pddl/gripper/domain.pddl"
    e = api.explain(api.load(d, TEMPLATES / "pddl/gripper/problem_nowhere.pddl"), goal_subset=True)
    assert e.goal_subset == ("at(Ball3,roomB)",)
    assert e.goal_list[0] == "at(Ball3,roomB)" and e.status == "layout"
    assert "the goal atom at(Ball3, roomB) alone has no plan" in e.text
    assert {c.purpose for c in e.calls if c.stage == 0} == {
        "reachability",
        "stage",
        "goal_subset",
        "repair",
    }
    # Ball3 is in no room: the relaxed model proves that atom alone, and no planner is
    # called for it; the other two atoms alone are planned
    subset = [(c.goal, c.planner) for c in e.calls if c.purpose == "goal_subset"]
    assert subset[-1] == ("at(Ball3,roomB)", "relaxed-reachability")
    assert all(planner != "relaxed-reachability" for _g, planner in subset[:-1])


def test_atoms_that_only_fail_together_are_named_together(tmp_path):
    e = api.explain(api.load(*_write(tmp_path)), goal_subset=True)
    assert e.goal_subset == ("on()", "off()")
    assert (
        "these goal atoms cannot hold together: on(), off(); without any one of them a plan "
        "exists; each goal atom alone can be reached"
    ) in e.text
    subset_calls = [c for c in e.calls if c.purpose == "goal_subset"]
    assert [c.status for c in subset_calls] == ["solved", "solved", "solved", "solved"]


def test_by_default_the_whole_goal_is_explained(tmp_path):
    e = api.explain(api.load(*_write(tmp_path)))
    assert e.goal_subset is None and e.goal_list[0] == "on() & off()"
    assert not any(c.purpose == "goal_subset" for c in e.calls)


def test_the_cli_option(tmp_path, runner):
    from va2pddl.cli import app

    d, p = _write(tmp_path)
    result = runner.invoke(app, ["explain", str(d), str(p), "--goal-subset", "-f", "json"])
    assert '"goal_subset": [' in result.stdout and result.exit_code == 4

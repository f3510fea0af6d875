"""bench on folders of PDDL tasks, the flaws with their ground truth, and the scoring of an
explanation against a flaw. The flaws are proved with the real planner and explained by
the real stages, on the bundled roads task."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.bench import flaws, run, score
from va2pddl.bench.folders import discover
from va2pddl.cli import app

from .conftest import TEMPLATES

ROADS = TEMPLATES / "pddl" / "roads"


def _copy(src: Path, dst: Path) -> Path:
    dst.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(src, dst)
    return dst


def test_the_competitions_layouts_are_found(tmp_path):
    d, p = ROADS / "domain.pddl", ROADS / "problem.pddl"
    _copy(d, tmp_path / "one-domain" / "domain.pddl")
    _copy(p, tmp_path / "one-domain" / "p01.pddl")
    _copy(p, tmp_path / "one-domain" / "p02.pddl")
    _copy(d, tmp_path / "pairs" / "p01-domain.pddl")
    _copy(p, tmp_path / "pairs" / "p01.pddl")
    _copy(d, tmp_path / "pairs" / "p02-domain.pddl")
    _copy(p, tmp_path / "pairs" / "p02.pddl")
    _copy(d, tmp_path / "numbered" / "domain01.pddl")
    _copy(p, tmp_path / "numbered" / "prob01.pddl")
    _copy(d, tmp_path / "numbered" / "domain02.pddl")
    _copy(p, tmp_path / "numbered" / "prob02.pddl")
    _copy(d, tmp_path / "per-task" / "roads" / "t1" / "domain.pddl")
    _copy(p, tmp_path / "per-task" / "roads" / "t1" / "problem.pddl")
    (tmp_path / "per-task" / "roads" / "t1" / "truth.json").write_text('{"solvable": true}')
    _copy(p, tmp_path / "no-domain" / "p01.pddl")
    tasks, lost = discover(tmp_path)
    pairs = {t.name: (Path(t.domain).name, Path(t.problem).name) for t in tasks}
    root = tmp_path.name
    assert pairs == {
        f"{root}/one-domain/p01": ("domain.pddl", "p01.pddl"),
        f"{root}/one-domain/p02": ("domain.pddl", "p02.pddl"),
        f"{root}/pairs/p01": ("p01-domain.pddl", "p01.pddl"),
        f"{root}/pairs/p02": ("p02-domain.pddl", "p02.pddl"),
        f"{root}/numbered/prob01": ("domain01.pddl", "prob01.pddl"),
        f"{root}/numbered/prob02": ("domain02.pddl", "prob02.pddl"),
        f"{root}/per-task/roads/t1": ("domain.pddl", "problem.pddl"),
    }
    assert [p.name for p in lost] == ["p01.pddl"]
    by_name = {t.name: t for t in tasks}
    task = by_name[f"{root}/per-task/roads/t1"]
    assert task.family == "roads" and task.status == "solved" and task.size == 5
    assert by_name[f"{root}/pairs/p01"].status == "any"


def test_a_bad_truth_file_is_named_with_its_position(tmp_path):
    _copy(ROADS / "domain.pddl", tmp_path / "t" / "domain.pddl")
    _copy(ROADS / "problem.pddl", tmp_path / "t" / "problem.pddl")
    (tmp_path / "t" / "truth.json").write_text('{"solvable": tru}')
    with pytest.raises(api.Va2pddlError, match=r"truth.json:1:\d+: not JSON"):
        discover(tmp_path)


def test_each_flaw_cuts_out_one_part_and_keeps_the_lines():
    domain = (ROADS / "domain.pddl").read_text()
    problem = (ROADS / "problem.pddl").read_text()
    found = flaws.variants(domain, problem)
    assert {k: len(v) for k, v in found.items()} == {
        "action": 3,
        "add_effect": 3,
        "static_fact": 6,
        "dynamic_fact": 2,
    }
    for vs in found.values():
        for v in vs:
            assert v.domain.count("\n") == domain.count("\n")
            assert v.problem.count("\n") == problem.count("\n")
    drive = next(v for v in found["action"] if v.flaw["action"] == "drive")
    assert ":action drive" not in drive.domain and ":action load" in drive.domain
    assert sorted(map(tuple, drive.flaw["effects"])) == [("at", False), ("at", True)]
    loaded = next(v for v in found["add_effect"] if v.flaw["predicate"] == "loaded")
    assert "(loaded ?c ?v) (increase" not in loaded.domain
    assert loaded.flaw["atom"] == "loaded(?c,?v)" and loaded.flaw["action"] == "load"
    facts = {v.flaw["atom"] for v in found["dynamic_fact"]}
    assert facts == {"at(van1,depot)", "at(crate1,depot)"}


def test_scoring_a_report_against_a_flaw():
    report = {
        "virtual_steps": [
            {"action": "full_e_at", "args": ["van1", "depot"], "atom": "at(van1,depot)"}
            | {"positive": True, "kind": "full"}
        ],
        "ring": None,
        "goal_subset": ["at(crate1,market)"],
        "static_unmet": ["road(depot,?b)"],
    }
    found = score.causes(report)
    assert ("at", True, "at(van1,depot)") in found
    assert ("road", True, "road(depot,?b)") in found
    fact = {"type": "dynamic_fact", "predicate": "at", "atom": "at(van1, depot)"}
    assert score.names_flaw(fact, found) == "exact"
    other = {"type": "dynamic_fact", "predicate": "at", "atom": "at(crate1,depot)"}
    assert score.names_flaw(other, found) == "predicate"
    action = {"type": "action", "effects": [["loaded", True]]}
    assert score.names_flaw(action, found) == "no"
    negative = {"type": "add_effect", "predicate": "at", "positive": False}
    assert score.names_flaw(negative, found) == "no"
    # a layout without a ring names the subgoal that the normal actions reach alone
    alone = {"ring": None, "reached_alone": "not_occupied(seg1)", "virtual_steps": []}
    assert score.causes(alone) == [("not_occupied", True, "not_occupied(seg1)")]
    # an unmet static atom that the report says gives no plan alone, beside a missing
    # fact that does, is no cause; the fact is
    superseded = {
        "static_unmet": ["road(depot,farm)", "road(farm,market)"],
        "missing_fact": {"fact": "road(depot,market)", "not_alone": ["road(depot,farm)"]},
    }
    assert score.causes(superseded) == [
        ("road", True, "road(farm,market)"),
        ("road", True, "road(depot,market)"),
    ]


def _prove(domain: Path, problem: Path) -> str:
    return api.plan(api.load(domain, problem), api.SATISFICING, 60).outcome.status


def test_flaws_are_proved_then_named_by_the_real_stages(tmp_path):
    """Every variant kept has no plan; bench explains each with the default configuration
    and scores it against its truth.json."""
    src = tmp_path / "src" / "roads" / "t1"
    _copy(ROADS / "domain.pddl", src / "domain.pddl")
    _copy(ROADS / "problem.pddl", src / "problem.pddl")
    tasks, _ = discover(tmp_path / "src")
    out = tmp_path / "flawed"
    tally = flaws.make_flaws(tasks, out, _prove, per_task=3, tries=6, seed=1)
    # each action is needed, and so is each add effect; no single road is
    assert tally.kept == {"action": 3, "add_effect": 3, "static_fact": 0, "dynamic_fact": 2}
    assert tally.solvable["static_fact"] == 6
    again = flaws.make_flaws(tasks, tmp_path / "again", _prove, per_task=3, tries=6, seed=1)
    assert again.kept == tally.kept
    flawed, _ = discover(out)
    assert len(flawed) == 8 and not list(out.rglob("*.part"))
    for t in flawed:
        truth = json.loads((Path(t.problem).parent / "truth.json").read_text())
        assert truth["solvable"] is False and truth["source"] == tasks[0].name
        assert _prove(Path(t.domain), Path(t.problem)) == "unsolvable"
    rows = run.run_matrix(out, flawed, ["default"], timeout=120)
    scored = {r.task.rsplit("/", 1)[1]: r.names_flaw for r in rows}
    assert set(scored.values()) <= {"exact", "predicate"}, scored
    assert scored["t1-dynamic_fact-1"] == scored["t1-dynamic_fact-2"] == "exact", scored
    assert all(r.correct for r in rows)
    summary = run.flaw_summary(rows)
    assert {s["flaw"]: s["names_predicate"] for s in summary} == {
        "action": 3,
        "add_effect": 3,
        "dynamic_fact": 2,
    }


def test_a_truth_file_with_a_flaw_of_no_known_kind_is_refused(tmp_path):
    _copy(ROADS / "domain.pddl", tmp_path / "t" / "domain.pddl")
    _copy(ROADS / "problem.pddl", tmp_path / "t" / "problem.pddl")
    (tmp_path / "t" / "truth.json").write_text('{"flaw": {"type": "add_effect"}}')
    with pytest.raises(api.Va2pddlError, match="truth.json:1:1: `flaw` needs `predicate`"):
        discover(tmp_path)
    (tmp_path / "t" / "truth.json").write_text('{"names": "van1"}')
    with pytest.raises(api.Va2pddlError, match="`names` must be a list of strings"):
        discover(tmp_path)


def test_an_unfinished_variant_is_no_task(tmp_path):
    _copy(ROADS / "domain.pddl", tmp_path / "t-action-1.part" / "domain.pddl")
    _copy(ROADS / "problem.pddl", tmp_path / "t-action-1.part" / "problem.pddl")
    assert discover(tmp_path) == ([], [])


def test_the_flaws_command_refuses_a_folder_without_tasks_or_a_full_output(runner, tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    result = runner.invoke(app, ["flaws", str(empty), "-o", str(tmp_path / "out")])
    assert result.exit_code == 2 and "no PDDL task found" in result.output
    assert not (tmp_path / "out").exists()
    result = runner.invoke(app, ["flaws", str(tmp_path / "nope"), "-o", str(tmp_path / "out")])
    assert result.exit_code == 2 and "no such folder" in result.output
    src = tmp_path / "src" / "roads" / "t1"
    _copy(ROADS / "domain.pddl", src / "domain.pddl")
    _copy(ROADS / "problem.pddl", src / "problem.pddl")
    full = tmp_path / "full"
    (full / "old").mkdir(parents=True)
    result = runner.invoke(app, ["flaws", str(tmp_path / "src"), "-o", str(full)])
    assert result.exit_code == 2 and "not empty" in result.output

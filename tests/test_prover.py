"""The prover beside fd-greedy (`greedy+symk`, README "The prover beside fd-greedy"): which
planner the fast mode takes after stage 0, and, with the real planners on a competition
task with an action removed, that SymK's proofs end the re-checks that fd-greedy would
search for long, while the plans stay fd-greedy's."""

from __future__ import annotations

from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.bench.flaws import variants
from va2pddl.defaults import ONE_STEP_SECONDS
from va2pddl.engines import PLANNERS, lead
from va2pddl.engines.registry import installed

SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmarks"
ELEVATORS = SHARED / "solvable" / "elevators-opt08-strips" / "p03"

needs_symk = pytest.mark.skipif(not installed(PLANNERS["greedy+symk"]), reason="needs up-symk")
needs_shared = pytest.mark.skipif(not ELEVATORS.is_dir(), reason="needs ../shared/benchmarks")


@needs_symk
@needs_shared
def test_the_fast_mode_races_symk_beside_fd_greedy_where_it_is_installed():
    task = api.load(*(ELEVATORS / f for f in ("domain.pddl", "problem.pddl")))
    vset = api.virtual(task)
    assert api._planners(task, vset, "auto", "fast")[1].name == "greedy+symk"
    assert api._planners(task, vset, "auto", "fast", prover=False)[1].name == "fd-greedy"
    # a planner named is the planner used; the naive mode has no portfolio
    assert api._planners(task, vset, "fd-greedy", "fast")[1].name == "fd-greedy"
    assert api._planners(task, vset, "auto", "naive")[1].name != "greedy+symk"


def test_the_portfolio_searches_a_shared_translation_with_fd_greedy_alone():
    race = PLANNERS["greedy+symk"]
    assert race.members == ("fd-greedy", "symk-opt") and race.uses_costs
    assert lead(race) is PLANNERS["fd-greedy"] and lead(PLANNERS["fd-hmax"]).name == "fd-hmax"


@needs_symk
@needs_shared
def test_symk_proves_the_re_checks_where_fd_greedy_searches_for_long(tmp_path):
    """Elevators p03 without move-down-slow: fd-greedy's first stage-2 plan has virtual
    steps whose `minimise` re-checks have no plan; fd-greedy took 45.6 and 27.0 s to prove
    it (so a 60 s run ended unexplained), SymK 0.55 s each."""
    domain = (ELEVATORS / "domain.pddl").read_text()
    problem = (ELEVATORS / "problem.pddl").read_text()
    (v,) = [v for v in variants(domain, problem)["action"] if v.flaw["action"] == "move-down-slow"]
    (tmp_path / "domain.pddl").write_text(v.domain)
    (tmp_path / "problem.pddl").write_text(v.problem)
    e = api.explain(api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl"), timeout=60)
    assert e.status != "unexplained", e.text
    minimise = [c for c in e.calls if c.purpose == "minimise"]
    checks = [c for c in minimise if not c.goal.endswith("[one virtual step]")]
    assert checks and all(c.status == "unsolvable" for c in checks)
    assert {c.planner for c in checks} == {"symk-opt"}
    # the call that asks for one virtual step instead of the two left is bounded: fd-greedy
    # took 21 s to find that plan here
    for c in (c for c in minimise if c not in checks):
        assert c.seconds < ONE_STEP_SECONDS + 3 and c.status in ("solved", "timeout")
    # the plans that decide are fd-greedy's: SymK only proves
    assert {c.planner for c in e.calls if c.status == "solved" and c.stage > 0} == {"fd-greedy"}

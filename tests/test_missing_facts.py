"""A missing static fact (missing_facts.py, orchestrate/facts.py): the candidates, the task
in which a plan may add them, the calls with a scripted planner, and, in the acceptance
tests, the real planners on the bundled PDDL templates."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from va2pddl import api
from va2pddl import orchestrate as orch
from va2pddl.bench import score
from va2pddl.cli import app
from va2pddl.dsl.syntax import Atom, Const, Del, Var
from va2pddl.engines import PLANNERS, Outcome
from va2pddl.errors import Va2pddlError
from va2pddl.explain import explanation
from va2pddl.missing_facts import (
    FACT_PREFIX,
    HAS_PREFIX,
    MAY_PREFIX,
    Candidates,
    near_misses,
    with_fact_actions,
)
from va2pddl.orchestrate import facts
from va2pddl.orchestrate.run import Call, Run, Why
from va2pddl.peers import mirrored, missing_twins, odd
from va2pddl.repair import Bounds
from va2pddl.report.html import as_html
from va2pddl.report.text import as_markdown
from va2pddl.static_check import Finding, instance_of

from .conftest import TEMPLATES, template
from .test_orchestrate import NO, Scripted, atom, plan

PDDL = TEMPLATES / "pddl"


def _pddl_task(tmp_path, domain: str, problem: str):
    """The task of these PDDL texts, written to domain.pddl and problem.pddl."""
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(problem)
    return api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")


NO_REPAIR = Bounds(0)
NO_WAY = (PDDL / "roads" / "domain.pddl", PDDL / "roads" / "problem_no_way.pddl")
NO_CITY = (PDDL / "logistics" / "domain.pddl", PDDL / "logistics" / "problem_no_city.pddl")
#: the roads task without a road away from the depot, and a plan once road(depot, market)
#: is added
VIA_ROAD = (
    "load(crate1, van1, depot)",
    "va_fact_road(depot, market)",
    "drive(van1, depot, market)",
    "unload(crate1, van1, market)",
)


def roads_caller(answers, **kw):
    task = api.load(*NO_WAY)
    fake = Scripted(answers)
    c = orch.Caller(task, api.virtual(task), fake, PLANNERS["fd-greedy"], **kw)
    return c, fake


# -- the candidates and the task ------------------------------------------------------


def test_the_candidates_are_the_static_atoms_that_a_grounding_lacks_alone():
    found = near_misses(api.load(*NO_WAY))
    # drive(?v, ?a, ?b) needs road(?a, ?b) of two places: each pair of places that is no road
    assert {str(a) for a in found.atoms} == {
        "road(depot,depot)",
        "road(depot,farm)",
        "road(depot,market)",
        "road(farm,farm)",
        "road(farm,market)",
        "road(market,market)",
    }
    assert not found.cut
    # a fact already there is no candidate, and nor is a type
    assert "road(market,farm)" not in {str(a) for a in found.atoms}
    assert all(a.pred == "road" for a in found.atoms)


def test_a_predicate_read_negated_gives_no_candidate(tmp_path):
    domain = tmp_path / "d.pddl"
    domain.write_text(
        "(define (domain d) (:predicates (link ?a ?b) (wall ?a) (at ?a))"
        " (:action go :parameters (?a ?b)"
        "  :precondition (and (at ?a) (link ?a ?b) (not (wall ?b)))"
        "  :effect (and (at ?b) (not (at ?a)))))"
    )
    problem = tmp_path / "p.pddl"
    problem.write_text(
        "(define (problem p) (:domain d) (:objects x y z)"
        " (:init (at x) (link x y) (wall z)) (:goal (at z)))"
    )
    found = near_misses(api.load(domain, problem))
    # wall is read negated: adding a wall fact could block a step, so it is never offered
    assert found.atoms and all(a.pred == "link" for a in found.atoms)


def test_a_predicate_that_alone_relates_many_objects_is_cut(monkeypatch):
    monkeypatch.setattr("va2pddl.missing_facts.MAX_PER_OMISSION", 3)
    found = near_misses(api.load(*NO_WAY))
    assert found.atoms == () and found.cut


def test_the_copies_prefixes_are_reserved(tmp_path):
    domain = tmp_path / "d.pddl"
    domain.write_text(
        "(define (domain d) (:predicates (va_has_link ?a) (at ?a))"
        " (:action go :parameters (?a) :precondition (va_has_link ?a) :effect (at ?a)))"
    )
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem p) (:domain d) (:objects x) (:init) (:goal (at x)))")
    with pytest.raises(Va2pddlError, match="va_has_link: the prefixes .* are reserved"):
        api.virtual(api.load(domain, problem))


def test_a_named_atom_with_a_repeated_variable_matches_its_instances_only():
    loop = Atom("road", (Var("a"), Var("a")))
    assert instance_of(loop, atom("road(farm,farm)"))
    assert not instance_of(loop, atom("road(farm,market)"))


def test_the_task_with_fact_actions_reads_the_copies():
    task = api.load(*NO_WAY)
    new, actions = with_fact_actions(task, (atom("road(depot,market)"),), 400)
    assert new.problem is not None
    init = {str(f) for f in new.problem.init}
    # the copy holds every road fact, and the only candidate may be added
    assert {HAS_PREFIX + "road(farm,depot)", MAY_PREFIX + "road(depot,market)"} <= init
    drive = next(a for a in actions if a.name == "drive")
    assert HAS_PREFIX + "road" in str(drive.precondition)
    fact = actions[-1]
    assert fact.name == FACT_PREFIX + "road" and fact.cost == 400 and fact.kind == "fact"


# -- the calls, with a scripted planner -------------------------------------------------


def test_the_fact_that_gives_a_plan_is_named():
    # the second call, for another of the six candidates, proves that none gives a plan
    c, fake = roads_caller([plan(*VIA_ROAD, optimal=False), NO])
    found = facts.missing_fact(c)
    missing = found.missing
    assert missing is not None and found.note == "" and found.ruled_out == 0
    assert missing.fact == atom("road(depot,market)") and missing.planner == "fd-greedy"
    assert missing.others == () and missing.others_ruled_out == 5
    # the plan without its fact step, for the repair search to replay; the five others
    # are proved, each added alone, to give no plan
    assert [str(s) for s in missing.plans[0]] == [x for x in VIA_ROAD if "va_fact" not in x]
    assert len(found.futile) == 5 and missing.fact not in found.futile
    assert [(x.purpose, x.goal) for x in c.calls] == [
        ("facts", "at(crate1,market) [one static fact added]"),
        ("facts", "at(crate1,market) [one static fact added] [another of them]"),
    ]
    offered = {str(f) for f in fake.seen[1].initial_values if str(f).startswith(MAY_PREFIX)}
    assert len(offered) == 5 and f"{MAY_PREFIX}road(depot, market)" not in offered


def test_a_call_without_an_answer_names_no_fact_and_says_so():
    c, _ = roads_caller([Outcome("timeout", "fake", reason="the time limit was reached")])
    found = facts.missing_fact(c)
    assert found.missing is None and found.ruled_out == 0
    assert found.note.startswith("the search for a missing static fact ended timeout")


@pytest.mark.parametrize(
    "stage0, limit",
    [
        ((), 5.0),  # no stage-0 call recorded: FACTS_SECONDS
        ((("unsolvable", 1.0),), 5.0),  # a short proof: still FACTS_SECONDS
        ((("unsolvable", 3.8), ("unsolvable", 1.0)), 11.4),  # 3 times the longest proof
        ((("unsolvable", 100.0),), 30.0),  # up to FACTS_MAX_SECONDS
        ((("timeout", 50.0), ("solved", 20.0)), 5.0),  # no proof: nothing to scale by
    ],
)
def test_a_fact_call_may_take_three_times_stage_0s_proof_of_no_plan(stage0, limit):
    """A fact call searches about the states that stage 0's proof searched: its limit is
    3 times that proof's time, where that is longer than the fixed 5 s, and at most 30 s."""
    c, fake = roads_caller([NO])
    c.calls.extend(Call(0, "at(crate1,market)", s, t, purpose="stage") for s, t in stage0)
    c.calls.append(Call(0, "at(crate1,market)", "unsolvable", 90.0, purpose="goal_subset"))
    facts.missing_fact(c)
    assert fake.limits == [pytest.approx(limit)]


def test_a_proof_that_no_one_fact_gives_a_plan_rules_every_candidate_out():
    c, fake = roads_caller([NO])
    found = facts.missing_fact(c)
    assert (found.missing, found.ruled_out, found.planner) == (None, 6, "fd-greedy")
    # the six candidates that the call offered are those proved to give no plan
    offered = {str(f) for f in fake.seen[0].initial_values if str(f).startswith(MAY_PREFIX)}
    assert {MAY_PREFIX + str(a).replace(",", ", ") for a in found.futile} == offered
    assert len(offered) == 6
    assert len(c.calls) == 1


def test_where_no_atom_is_named_initial_facts_come_before_the_broadest_static_tier():
    # the near misses of `drive`, tied to nothing the cause names: the initial-fact
    # search (before_broad) is made first, and where it finds a fact, no call is made
    asked = []
    c, _ = roads_caller([])
    found = facts.missing_fact(c, (), lambda: asked.append("found") or True)
    assert asked == ["found"] and c.calls == [] and found == facts.Search()
    c, _ = roads_caller([NO])
    found = facts.missing_fact(c, (), lambda: asked.append("none") or False)
    assert asked == ["found", "none"] and found.ruled_out == 6
    assert [x.goal for x in c.calls] == ["at(crate1,market) [one static fact added]"]
    # an unmet static atom that the stages named: the static tiers keep their order
    c, _ = roads_caller([NO, NO])
    into_market = Atom("road", (Var("a"), Const("market")))
    facts.missing_fact(c, (into_market,), lambda: asked.append("named") or True)
    assert "named" not in asked and len(c.calls) == 2


def test_the_facts_the_stages_named_are_tried_alone_first():
    c, fake = roads_caller([plan(*VIA_ROAD, optimal=False), NO])
    into_market = Atom("road", (Var("a"), Const("market")))
    missing = facts.missing_fact(c, (into_market,)).missing
    assert missing is not None and missing.fact == atom("road(depot,market)")
    assert missing.not_alone == ()  # the call that found it proved nothing of the others
    assert missing.others_ruled_out == 2  # the call for another of the three did
    assert [x.goal for x in c.calls] == [
        "at(crate1,market) [one unmet static fact added]",
        "at(crate1,market) [one unmet static fact added] [another of them]",
    ]
    offered = {str(f) for f in fake.seen[0].initial_values if str(f).startswith(MAY_PREFIX)}
    assert offered == {
        f"{MAY_PREFIX}road(depot, market)",
        f"{MAY_PREFIX}road(farm, market)",
        f"{MAY_PREFIX}road(market, market)",
    }


def test_where_the_named_facts_give_no_plan_every_candidate_is_tried():
    c, _ = roads_caller([NO, plan(*VIA_ROAD, optimal=False), NO])
    missing = facts.missing_fact(c, (atom("road(market,market)"),)).missing
    assert missing is not None and missing.fact == atom("road(depot,market)")
    # the first call proved that the named atom, added alone, gives no plan
    assert missing.not_alone == (atom("road(market,market)"),)
    assert [x.goal.split(" [", 1)[1] for x in c.calls] == [
        "one unmet static fact added]",
        "one static fact added]",
        "one static fact added] [another of them]",
    ]


#: gripper without ball(Ball3), and a plan once it is added
NO_BALL = (PDDL / "gripper" / "domain.pddl", PDDL / "gripper" / "problem_no_ball_fact.pddl")
WITH_BALL3 = (
    "va_fact_ball(Ball3)",
    "pick(Ball1, roomA, left)",
    "pick(Ball2, roomA, right)",
    "move(roomA, roomB)",
    "drop(Ball1, roomB, left)",
    "drop(Ball2, roomB, right)",
    "move(roomB, roomA)",
    "pick(Ball3, roomA, left)",
    "move(roomA, roomB)",
    "drop(Ball3, roomB, left)",
)


def test_the_facts_that_peers_have_are_tried_before_every_candidate():
    # of 15 candidates (room(Ball1), gripper(roomA), ...) only ball(Ball3) puts an object
    # where its peers stand and it does not: it is tried alone first
    task = api.load(*NO_BALL)
    found = near_misses(task).atoms
    assert len(found) > 1 and odd(task, found) == (atom("ball(Ball3)"),)
    fake = Scripted([NO, plan(*WITH_BALL3, optimal=False), NO])
    c = orch.Caller(task, api.virtual(task), fake, PLANNERS["fd-greedy"])
    missing = facts.missing_fact(c).missing
    assert missing is not None and missing.fact == atom("ball(Ball3)")
    assert [x.goal.split(" [", 1)[1] for x in c.calls] == [
        "one static fact added, that peers have]",
        "one static fact added]",
        "one static fact added] [another of them]",
    ]
    offered = {str(f) for f in fake.seen[0].initial_values if str(f).startswith(MAY_PREFIX)}
    assert offered == {f"{MAY_PREFIX}ball(Ball3)"}


def test_after_a_named_try_without_an_answer_no_wider_one_is_made():
    c, _ = roads_caller([Outcome("timeout", "fake", reason="the time limit was reached")])
    found = facts.missing_fact(c, (atom("road(market,market)"),))
    assert found.missing is None and "ended timeout" in found.note and len(c.calls) == 1


def test_a_lack_of_action_that_no_static_fact_blocks_is_not_searched():
    c, fake = roads_caller([])
    out = Run("lack_of_action", 1, "fd-greedy")
    assert facts.with_missing(c, out) is out and c.calls == []


def test_a_large_task_is_not_searched(monkeypatch):
    monkeypatch.setattr(orch.Caller, "large", property(lambda _c: True))
    c, _ = roads_caller([])
    out = Run("layout", 2, "fd-greedy")
    assert facts.with_missing(c, out) is out and c.calls == []


def test_no_search_is_made_when_the_run_s_time_is_spent():
    c, _ = roads_caller([], timeout=1e-9)
    out = Run("unexplained", 2, "fd-greedy", why=Why.TIMEOUT, reason="stage 2 stopped")
    assert facts.with_missing(c, out) is out and c.calls == []


def test_an_unexplained_run_with_a_missing_fact_becomes_a_static_cause():
    c, _ = roads_caller([plan(*VIA_ROAD, optimal=False), NO])
    out = Run("unexplained", 3, "fd-greedy", why=Why.NO_STATIC_CAUSE, reason="none found")
    out = facts.with_missing(c, out)
    assert out.verdict == "static_unmet" and out.why is None and out.missing is not None
    assert any("the stages ended without a cause (none found)" in n for n in out.notes)


#: stage 3 on the roads task without a road away from the depot: no drive reaches market
INTO_MARKET = Finding(
    (Atom("road", (Var("a"), Const("market"))),), "drive(van1,?a,market)", "at(van1,market)", None
)


def _blocked(finding: Finding = INTO_MARKET) -> Run:
    goal_list = ((atom("at(crate1,market)"),), (atom("at(van1,market)"),))
    return Run("static_unmet", 3, "fd-greedy", goal_list=goal_list, findings=(finding,))


def test_the_report_says_which_unmet_atoms_give_no_plan_alone():
    task = api.load(*NO_WAY)
    fact = facts.Missing(
        atom("road(depot,market)"), "fd-greedy", not_alone=(atom("road(farm,market)"),)
    )
    e = explanation(replace(_blocked(), missing=fact), task, api.virtual(task))
    assert "static fact missing: adding road(depot, market) to the initial state" in e.text
    said = "the unmet static atom road(farm, market), added alone, gives no plan (a call proved it)"
    assert said in e.text, e.text
    assert e.to_dict()["missing_fact"]["not_alone"] == ["road(farm,market)"]


def test_blocked_achievers_and_no_one_fact_that_helps_are_a_lack_of_action():
    c, _ = roads_caller([NO, NO])
    out = facts.with_missing(c, _blocked())
    assert out.verdict == "lack_of_action" and out.no_action == (atom("at(van1,market)"),)
    assert out.findings == (INTO_MARKET,) and out.ruled_out == 6 and out.missing is None
    assert any(n.startswith("no one of the 6 static facts") for n in out.notes)


def test_without_a_proof_for_every_candidate_the_static_verdict_stays():
    timeout = Outcome("timeout", "fake", reason="the time limit was reached")
    c, _ = roads_caller([NO, timeout])
    out = facts.with_missing(c, _blocked())
    assert out.verdict == "static_unmet" and out.no_action == () and out.ruled_out == 0


#: a finding of an achiever's precondition: unload needs the van at market, and no drive
#: gets it there
DEEPER = replace(INTO_MARKET, needed_by="unload(crate1,van1,market)")


def test_a_one_literal_subgoal_blocked_one_level_down_is_a_lack_of_action():
    c, _ = roads_caller([NO, NO])
    run = replace(_blocked(DEEPER), goal_list=((atom("at(crate1,market)"),),))
    out = facts.with_missing(c, run)
    assert out.verdict == "lack_of_action" and out.no_action == (atom("at(crate1,market)"),)
    e = explanation(out, c.task, c.virtual)
    assert "no action makes at(crate1, market) true (the goal needs it)" in e.text
    assert "the actions that have such an effect need what static facts block:" in e.text


def test_a_need_one_level_down_of_two_literals_is_not_made_a_lack_of_action():
    # the last subgoal has two literals: which one the blocked need is for is not known
    c, _ = roads_caller([NO, NO])
    two = (atom("at(crate1,market)"), atom("at(van1,farm)"))
    out = facts.with_missing(c, replace(_blocked(DEEPER), goal_list=(two,)))
    assert out.verdict == "static_unmet" and out.ruled_out == 6
    # what the calls proved is said all the same
    assert out.notes == (
        "no one of the 6 static facts that a grounding of an action lacks "
        "alone gives a plan (proved by fd-greedy)",
    )


def test_the_check_runs_after_a_verdict_only_once_stage_0_proved_no_plan():
    task = api.load(*NO_WAY)
    fake = Scripted([Outcome("timeout", "fake", reason="the time limit was reached")])
    c = orch.Caller(task, api.virtual(task), fake, PLANNERS["fd-greedy"], missing_fact=True)
    r = orch.orchestrate(c)
    assert r.verdict == "unexplained" and r.missing is None
    assert [x.purpose for x in r.calls] == ["stage"]


# -- acceptance: the real planners -----------------------------------------------------


def test_a_removed_static_fact_is_named_and_its_plan_found():
    e = api.explain(api.load(*NO_CITY), timeout=120)
    report = e.to_dict()
    assert report["missing_fact"]["fact"] == "in-city(office2,city1)"
    facts_calls = [x for x in e.calls if x.purpose == "facts"]
    assert report["missing_fact"]["planner"] == facts_calls[-1].planner
    assert "static fact missing: adding in-city(office2, city1)" in e.text
    assert "facts" in {x.purpose for x in e.calls}
    # the repair search verifies it on the task with the fact added
    best = report["repairs"][0]["changes"]
    assert [(x["kind"], x["literal"]) for x in best] == [("add_fact", "in-city(office2,city1)")]
    said = "Static fact whose addition gives a plan"
    assert f"{said}: `in-city(office2,city1)`" in as_markdown(e)
    assert f"<h2>{said}</h2><p><code>in-city(office2,city1)</code>" in as_html(e)


BELTS = PDDL / "belts"


def test_a_part_that_must_ride_against_its_belt_lacks_an_action():
    # each part stands downstream of its press; an added belt would bring back one part,
    # not both: the calls prove it, and the lack is of an action that carries a part back
    e = api.explain(api.load(BELTS / "domain.pddl", BELTS / "problem_upstream.pddl"), timeout=120)
    report = e.to_dict()
    assert report["status"] == "lack_of_action" and report["stage"] == 3
    (lit,) = report["no_action_for"]
    assert lit in ("at(x,a0)", "at(y,b0)")
    assert report["static_unmet"] == [f"belt(?a,{lit[-3:-1]})"]
    assert "the actions that have such an effect are blocked by static facts:" in e.text
    assert any(n.startswith("no one of the 36 static facts") for n in report["notes"])
    assert e.confirmed and report["missing_fact"] is None
    # stage 0's proof was the relaxed model's, and with the full virtual actions it still
    # does not reach the goal: that is stage 1's proof, and no planner searched for it
    stage_1 = [(x.purpose, x.planner, x.status) for x in e.calls if x.stage == 1]
    assert stage_1 == [("stage", "relaxed-reachability", "unsolvable")]
    assert [x["planner"] for x in report["calls"] if x["stage"] == 1] == ["relaxed-reachability"]
    # no single belt fact is tried again as a repair (a belt as an effect, among the
    # fallbacks, may be); the best one carries a part back
    tried = [x for x in e.calls if x.purpose == "repair"]
    assert tried and not any(
        x.goal.startswith("add belt(") and x.goal.endswith("the initial state") for x in tried
    )
    best = report["repairs"][0]["changes"]
    assert [(x["kind"], x["where"]) for x in best] == [("add_action", "undo_ride")]


def test_in_the_paper_s_mode_the_blocked_belt_stays_a_static_precondition():
    task = api.load(BELTS / "domain.pddl", BELTS / "problem_upstream.pddl")
    e = api.explain(task, mode="naive", timeout=120, repair=NO_REPAIR)
    assert (e.status, e.stage) == ("static_unmet", 3) and e.no_action == ()
    assert [x.planner for x in e.calls if x.stage == 1] == ["fast-downward-opt"]


def test_case_3_s_missing_fact_is_the_one_stage_3_names():
    # keyDoor(key12, door14) would do as well; stage 3's isCard(key14) is tried first
    e = api.explain(api.load(*template("rooms-case3")), timeout=120, repair=NO_REPAIR)
    assert e.static_unmet == ("isCard(key14)",)
    assert e.missing is not None and str(e.missing.fact) == "isCard(key14)"


def test_the_check_is_off_in_the_paper_s_mode_and_with_the_flag(runner, tmp_path):
    e = api.explain(api.load(*NO_CITY), mode="naive", timeout=120)
    assert e.missing is None and "facts" not in {x.purpose for x in e.calls}
    out = tmp_path / "r.json"
    args = ["explain", *map(str, NO_CITY), "--no-missing-fact", "--repairs", "0"]
    result = runner.invoke(app, [*args, "--format", "json", "--output", str(out)])
    assert result.exit_code == 0, result.output
    report = json.loads(out.read_text())
    assert report["missing_fact"] is None
    assert "facts" not in {x["purpose"] for x in report["calls"]}


FINISH_DOMAIN = """(define (domain finish)
  (:requirements :typing :action-costs)
  (:types part board)
  (:predicates (ready ?o - object) (done ?p - part) (ok ?p - part) (polished ?p - part))
  (:functions (total-cost) - number)
  (:action make-ready
    :parameters (?p - part)
    :precondition (ok ?p)
    :effect (ready ?p))
  (:action polish
    :parameters (?p - part)
    :precondition (ok ?p)
    :effect (polished ?p))
  (:action finish-on-board
    :parameters (?p - part ?b - board)
    :precondition (ready ?b)
    :effect (and (done ?p) (increase (total-cost) 1)))
  (:action finish-alone
    :parameters (?p - part)
    :precondition (and (ready ?p) (polished ?p))
    :effect (and (done ?p) (increase (total-cost) 1))))
"""

FINISH_PROBLEM = """(define (problem p1) (:domain finish)
  (:objects p1 - part b1 - board)
  (:init (= (total-cost) 0))
  (:goal (done p1))
  (:metric minimize (total-cost)))
"""


def test_a_lack_that_an_action_schema_could_fill_is_searched_for_a_missing_fact(tmp_path):
    """No ground action makes ready(b1) (make-ready readies parts only), and the plan with
    the fewest virtual steps readies the board (the part would need two, ready and
    polished): a lack of action, with no static fact to blame. But make-ready has the
    effect, and ok(p1), the fact this task lacks, gives a plan another way: the search
    runs and names it (woodworking without is-smooth(smooth) ended with a
    lack on a board's surface and no word of the fact)."""
    task = _pddl_task(tmp_path, FINISH_DOMAIN, FINISH_PROBLEM)
    e = api.explain(task, repair=NO_REPAIR)
    assert e.status == "lack_of_action", e.text
    assert "no action makes ready(b1) true" in e.text, e.text
    assert e.to_dict()["missing_fact"]["fact"] == "ok(p1)", e.text
    assert "adding ok(p1) to the initial state gives a plan" in e.text


LINKS_DOMAIN = """(define (domain links)
  (:predicates (at ?x) (link ?x ?y))
  (:action go
    :parameters (?x ?y)
    :precondition (and (at ?x) (link ?x ?y))
    :effect (and (at ?y) (not (at ?x)))))
"""

#: links both ways between a, b and c, and from c to d, but none back from d
LINKS_PROBLEM = """(define (problem back) (:domain links)
  (:objects a b c d)
  (:init (at d) (link a b) (link b a) (link b c) (link c b) (link c d))
  (:goal (at a)))
"""


def test_the_twin_of_a_fact_of_a_two_way_relation_is_tried_first(tmp_path):
    """Four of the five links have their twin, so a link is a two-way relation, and
    link(d, c), the twin of link(c, d), is the one missing fact tried first. Among all
    eleven candidates a planner took a shortcut from d straight to a, which no road map
    has; the report names the road back instead."""
    task = _pddl_task(tmp_path, LINKS_DOMAIN, LINKS_PROBLEM)
    found = near_misses(task).atoms
    assert len(found) == 11 and mirrored(task, found) == (atom("link(d,c)"),)
    fake = Scripted([NO, NO])
    c = orch.Caller(task, api.virtual(task), fake, PLANNERS["fd-greedy"])
    assert facts.missing_fact(c).ruled_out == 11
    assert [x.goal.split(" [")[1] for x in c.calls] == [
        "one static fact added, the twin of a fact]",
        "one static fact added]",
    ]
    offered = {str(f) for f in fake.seen[0].initial_values if str(f).startswith(MAY_PREFIX)}
    assert offered == {f"{MAY_PREFIX}link(d, c)"}
    e = api.explain(task, repair=NO_REPAIR)
    assert e.to_dict()["missing_fact"]["fact"] == "link(d,c)", e.text


def test_a_relation_whose_facts_are_mostly_one_way_has_no_twins(tmp_path):
    """Links one way round a ring (a to b to c to a) and from c to d: no link has its
    twin, so none is missing one, and no candidate is tried before the others."""
    (tmp_path / "domain.pddl").write_text(LINKS_DOMAIN)
    (tmp_path / "problem.pddl").write_text(
        LINKS_PROBLEM.replace("(link b a) (link b c) (link c b)", "(link b c) (link c a)")
    )
    task = api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    assert mirrored(task, near_misses(task).atoms) == ()


def test_a_twin_maps_the_other_arguments_as_the_facts_own_twins_do(tmp_path):
    """step(a, b, right) has its twin step(b, a, left), and so on: the twin of step(c, d,
    right) is step(d, c, left), not step(d, c, right), nor step(b, a, right), beside
    step(b, a, left) already (sokoban got `MOVE-DIR(pos-4-5, pos-4-4, dir-right)`)."""
    (tmp_path / "domain.pddl").write_text(
        LINKS_DOMAIN.replace("(link ?x ?y)", "(step ?x ?y ?d)")
        .replace("(link ?x ?y))", "(step ?x ?y ?d))")
        .replace(":parameters (?x ?y)", ":parameters (?x ?y ?d)")
    )
    steps = "(step a b right) (step b a left) (step b c right) (step c b left) (step c d right)"
    (tmp_path / "problem.pddl").write_text(
        LINKS_PROBLEM.replace("(:objects a b c d)", "(:objects a b c d left right)").replace(
            "(link a b) (link b a) (link b c) (link c b) (link c d)", steps
        )
    )
    task = api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    wanted = ("step(d,c,left)", "step(d,c,right)", "step(b,a,right)", "step(a,d,left)")
    assert mirrored(task, tuple(atom(x) for x in wanted)) == (atom("step(d,c,left)"),)


def _steps_task(tmp_path, steps: str, objects: str = "a b c d left right"):
    """The links task with a three-place relation `step`, whose facts are `steps`."""
    (tmp_path / "domain.pddl").write_text(
        LINKS_DOMAIN.replace("(link ?x ?y)", "(step ?x ?y ?d)")
        .replace("(link ?x ?y))", "(step ?x ?y ?d))")
        .replace(":parameters (?x ?y)", ":parameters (?x ?y ?d)")
    )
    (tmp_path / "problem.pddl").write_text(
        LINKS_PROBLEM.replace("(:objects a b c d)", f"(:objects {objects})").replace(
            "(link a b) (link b a) (link b c) (link c b) (link c d)", steps
        )
    )
    return api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")


def test_the_twins_the_facts_lack_are_of_the_form_most_facts_twins_have(tmp_path):
    """A move the other way swaps the places and maps the direction (sokoban's MOVE-DIR):
    step(d, c, left) is lacking, not the reversals step(right, b, a), which no fact has. A
    line read backwards reverses all three (pegsol's IN-LINE): line(e, d, c) is lacking."""
    moves = "(step a b right) (step b a left) (step b c right) (step c b left) (step c d right)"
    task = _steps_task(tmp_path, moves)
    assert missing_twins(task, {"step"}) == (atom("step(d,c,left)"),)
    lines = "(step a b c) (step c b a) (step b c d) (step d c b) (step c d e)"
    task = _steps_task(tmp_path, lines, "a b c d e")
    assert missing_twins(task, {"step"}) == (atom("step(e,d,c)"),)
    # one way round: no relation of twins, nothing lacking
    task = _steps_task(tmp_path, "(step a b c) (step b c d) (step c d e)", "a b c d e")
    assert missing_twins(task, {"step"}) == ()


def test_the_lacking_twins_are_tried_where_a_bound_cut_the_near_misses(tmp_path, monkeypatch):
    """Where the near misses are cut by a bound and hold nothing (sokoban's MOVE-DIR, which
    relates all of move's parameters), the twin that the facts lack is still tried."""
    task = _pddl_task(tmp_path, LINKS_DOMAIN, LINKS_PROBLEM)
    monkeypatch.setattr(facts, "near_misses", lambda _t: Candidates((), True))
    fake = Scripted([NO])
    c = orch.Caller(task, api.virtual(task), fake, PLANNERS["fd-greedy"])
    found = facts.missing_fact(c)
    assert found.missing is None and found.ruled_out == 0  # a cut: no proof of the others
    assert [x.goal.split(" [")[1] for x in c.calls] == [
        "one static fact added, the twin of a fact]"
    ]
    offered = {str(f) for f in fake.seen[0].initial_values if str(f).startswith(MAY_PREFIX)}
    assert offered == {f"{MAY_PREFIX}link(d, c)"}


def test_a_lacking_twin_that_runs_out_leaves_the_near_misses_their_call(tmp_path, monkeypatch):
    """The lacking twins are no near misses: their call running out of time ends nothing,
    and the near misses' own call still proves that none of them gives a plan."""
    task = _pddl_task(tmp_path, LINKS_DOMAIN, LINKS_PROBLEM)
    near = (atom("link(d,a)"), atom("link(a,d)"))
    monkeypatch.setattr(facts, "near_misses", lambda _t: Candidates(near, False))
    fake = Scripted([Outcome("timeout", "fake", seconds=5.0), NO])
    c = orch.Caller(task, api.virtual(task), fake, PLANNERS["fd-greedy"])
    found = facts.missing_fact(c)
    assert len(c.calls) == 2 and found.ruled_out == 2 and found.missing is None


# -- a missing initial fact of a dynamic predicate -------------------------------------

LAMPS_DOMAIN = """(define (domain lamps)
  (:requirements :strips :typing)
  (:types lamp)
  (:predicates (on ?l - lamp) (off ?l - lamp) (wired ?l - lamp))
  (:action switch-on
    :parameters (?l - lamp)
    :precondition (and (off ?l) (wired ?l))
    :effect (and (on ?l) (not (off ?l))))
  (:action switch-off
    :parameters (?l - lamp)
    :precondition (on ?l)
    :effect (and (off ?l) (not (on ?l)))))
"""

#: lamp3 is neither on nor off: no action can ever switch it
LAMPS_PROBLEM = """(define (problem dark) (:domain lamps)
  (:objects lamp1 lamp2 lamp3 lamp4 - lamp)
  (:init (wired lamp1) (wired lamp2) (wired lamp3) (wired lamp4)
         (off lamp1) (off lamp2) (on lamp4))
  (:goal (and (on lamp1) (on lamp3) (on lamp4))))
"""


def lamps(tmp_path):
    return _pddl_task(tmp_path, LAMPS_DOMAIN, LAMPS_PROBLEM)


def test_a_fact_added_at_the_start_is_added_before_the_first_normal_step(tmp_path):
    from va2pddl.missing_facts import with_start_facts
    from va2pddl.virtual import FRESH

    task = lamps(tmp_path)
    new, actions = with_start_facts(task, (atom("off(lamp3)"),), 500)
    assert new.problem is not None
    assert {Atom(FRESH, ()), atom(MAY_PREFIX + "off(lamp3)")} <= set(new.problem.init)
    *normal, fact = actions
    # every normal step spends the token that the fact step needs
    assert all(Del(Atom(FRESH, ())) in a.effects for a in normal), normal
    assert fact.name == FACT_PREFIX + "off" and FRESH in str(fact.precondition)
    assert str(fact.effects[0]) == "off(x0)" and fact.cost == 500


def test_the_peers_propose_the_dynamic_fact_an_object_lacks(tmp_path):
    from va2pddl.peers import missing_facts

    task = lamps(tmp_path)
    # lamp3 is wired as its three peers are, and two of them are off; one is on, too
    # few to propose on(lamp3); lamp1's only peer (lamp2) is too few to propose anything
    assert missing_facts(task, list(task.objects), {"on", "off"}) == [atom("off(lamp3)")]
    assert missing_facts(task, list(task.objects), {"on"}) == []


def test_a_removed_initial_fact_of_a_dynamic_predicate_is_named(tmp_path):
    """The real planners: lamp3 is in neither state, stage 0 proves no plan, and the one
    call with the peers' facts finds that off(lamp3) gives one."""
    e = api.explain(lamps(tmp_path), repair=NO_REPAIR)
    got = e.to_dict()["missing_fact"]
    assert got is not None and got["static"] is False, e.text
    assert got["fact"] == "off(lamp3)", e.text
    assert f"initial fact missing: adding {got['fact']} to the initial state" in e.text
    assert any(c.goal.endswith(facts.START) and c.purpose == "facts" for c in e.calls)
    assert "Initial fact whose addition gives a plan" in as_markdown(e)


FREECELL = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "solvable" / "freecell"


@pytest.mark.skipif(not FREECELL.is_dir(), reason="needs ../shared/benchmarks")
def test_the_subgoal_whose_achievers_are_blocked_is_tried_as_an_initial_fact(tmp_path):
    """The real planners, on a competition freecell task without `(ON C2 SA)`: stage 3
    finds every move that puts C2 on SA blocked by the false `canstack(C2, SA)`, and no
    fact that peers have gives a plan. The last try, the fact that the plan one level up
    needs, is the removed one, and its plan is validated."""
    source = FREECELL / "probfreecell-2-3"
    text = (source / "problem.pddl").read_text()
    assert "(ON C2 SA)" in text
    (tmp_path / "problem.pddl").write_text(text.replace("(ON C2 SA)", ""))
    task = api.load(source / "domain.pddl", tmp_path / "problem.pddl")
    e = api.explain(task, repair=NO_REPAIR)
    report = e.to_dict()
    assert report["status"] == "static_unmet" and report["goal_list"][-1] == "on(C2,SA)"
    got = report["missing_fact"]
    assert got is not None and (got["fact"], got["static"]) == ("on(C2,SA)", False), e.text
    assert "initial fact missing: adding on(C2, SA) to the initial state" in e.text
    tags = [c.goal for c in e.calls if c.purpose == "facts"]
    assert tags[-1].endswith(facts.START_NEEDED), tags
    assert any(t.endswith(facts.START) for t in tags[:-1]), tags  # the peers' facts first


#: two lamps: lamp2 is neither on nor off, and lamp1, its one peer, is off
TWO_LAMPS = """(define (problem two) (:domain lamps)
  (:objects lamp1 lamp2 - lamp)
  (:init (wired lamp1) (wired lamp2) (off lamp1))
  (:goal (and (on lamp2))))
"""


def test_a_fact_that_one_peer_has_is_tried_where_two_peers_propose_none(tmp_path):
    """The real planners: with one peer only, the first call has no candidate; the second,
    with the facts that a single peer has, finds that off(lamp2) gives a plan."""
    from va2pddl.peers import missing_facts

    task = _pddl_task(tmp_path, LAMPS_DOMAIN, TWO_LAMPS)
    assert missing_facts(task, list(task.objects), {"on", "off"}) == []
    assert missing_facts(task, list(task.objects), {"on", "off"}, 1) == [atom("off(lamp2)")]
    e = api.explain(task, repair=NO_REPAIR)
    got = e.to_dict()["missing_fact"]
    assert got is not None and got["fact"] == "off(lamp2)" and got["static"] is False, e.text
    tags = [c.goal for c in e.calls if c.purpose == "facts"]
    assert any(t.endswith(facts.START_ONE) for t in tags), tags
    assert not any(t.endswith(facts.START) for t in tags), tags


MOVES_DOMAIN = """(define (domain moves)
  (:requirements :strips :typing)
  (:types thing place)
  (:predicates (at ?t - thing ?p - place) (held ?t - thing) (road ?a ?b - place))
  (:action go
    :parameters (?t - thing ?a ?b - place)
    :precondition (and (at ?t ?a) (road ?a ?b))
    :effect (and (at ?t ?b) (not (at ?t ?a))))
  (:action drop
    :parameters (?t - thing ?p - place)
    :precondition (held ?t)
    :effect (and (at ?t ?p) (not (held ?t)))))
"""

MOVES_PROBLEM = """(define (problem two) (:domain moves)
  (:objects box1 box2 - thing p1 p2 - place)
  (:init (at box1 p1) (road p1 p2))
  (:goal (and (at box1 p2))))
"""


def test_a_second_place_is_no_missing_fact_where_the_actions_never_give_one(tmp_path):
    """`go` alone keeps one `at` per thing (it takes the thing from where it was); `drop`
    adds one without taking one, so with it a second place cannot be ruled out."""
    from va2pddl.peers import one_per, second_value

    task = _pddl_task(tmp_path, MOVES_DOMAIN, MOVES_PROBLEM)
    go_only = replace(task, domain=replace(task.domain, actions=task.domain.actions[:1]))
    assert one_per(go_only, "at", 0) and not one_per(go_only, "at", 1)
    assert second_value(go_only, atom("at(box1,p2)"))  # box1 is at p1
    assert not second_value(go_only, atom("at(box2,p1)"))  # box2 is nowhere
    assert not one_per(task, "at", 0)  # drop
    assert not second_value(task, atom("at(box1,p2)"))


def test_an_action_for_other_objects_does_not_give_an_object_a_second_place(tmp_path):
    """`drop` adds an `at` without taking one, but only for a crate: for a cart, every
    action that puts it somewhere takes it from where it was, so a cart at a second place
    is no missing fact (transport without `drive`: no truck at two places)."""
    from va2pddl.peers import one_per, second_value

    domain = MOVES_DOMAIN.replace("(:types thing place)", "(:types crate cart - thing place)")
    domain = domain.replace("(?t - thing ?p - place)", "(?t - crate ?p - place)")
    problem = """(define (problem carts) (:domain moves)
  (:objects c1 - crate k1 - cart p1 p2 - place)
  (:init (at k1 p1) (held c1) (road p1 p2))
  (:goal (and (at c1 p2))))
"""
    task = _pddl_task(tmp_path, domain, problem)
    assert not one_per(task, "at", 0) and not one_per(task, "at", 0, "c1")
    assert one_per(task, "at", 0, "k1")
    assert second_value(task, atom("at(k1,p2)"))  # k1 is at p1, and only `go` moves it
    assert not second_value(task, atom("at(c1,p1)"))


def _many_things(tmp_path, goal: str):
    """Fifteen things, t0 to t7 at p0 to p7 and seven nowhere, with `goal`."""
    things = [f"t{i}" for i in range(15)]
    places = [f"p{i}" for i in range(8)]
    at = " ".join(f"(at t{i} p{i})" for i in range(8))
    problem = f"""(define (problem many) (:domain moves)
  (:objects {" ".join(things)} - thing {" ".join(places)} - place)
  (:init {at} (road p0 p1))
  (:goal (and {goal})))
"""
    return _pddl_task(tmp_path, MOVES_DOMAIN, problem), things


def test_candidates_left_out_take_no_place_under_the_bound(tmp_path):
    """Eight of fifteen things are at a place and seven are nowhere: up to three places
    each (peers.PER_PLACE) is 21 facts, cut at MAX_FACTS. The facts that `keep` leaves out
    are left out before the cut, so the bound is filled with ones kept."""
    from va2pddl.peers import MAX_FACTS, missing_facts

    task, things = _many_things(tmp_path, "(at t0 p1)")
    everything = missing_facts(task, things, {"at"})
    assert len(everything) == MAX_FACTS and everything[0].args[0].name == "t8"
    kept = missing_facts(task, things, {"at"}, keep=lambda a: a.args[0].name != "t8")
    assert len(kept) == MAX_FACTS and all(a.args[0].name != "t8" for a in kept)


def test_a_place_that_no_fact_puts_anything_at_is_proposed_beside_the_peers_places(tmp_path):
    """t2 is nowhere, and its peers are at p0 and p1; p2 and p3 hold nothing, but stand
    where the places stand (roads both ways): they are of the places' kind (Peers.kin).
    The fact that `keep` leaves out takes no place under the bound of three a place."""
    from va2pddl.peers import missing_facts

    problem = """(define (problem ring) (:domain moves)
  (:objects t0 t1 t2 - thing p0 p1 p2 p3 - place)
  (:init (at t0 p0) (at t1 p1) (road p0 p1) (road p1 p2) (road p2 p3) (road p3 p0))
  (:goal (and (at t2 p0))))
"""
    task = _pddl_task(tmp_path, MOVES_DOMAIN, problem)
    got = missing_facts(task, ["t2"], {"at"}, keep=lambda a: a != atom("at(t2,p0)"))
    assert got == [atom("at(t2,p1)"), atom("at(t2,p2)"), atom("at(t2,p3)")]


def test_the_initial_facts_tried_are_first_those_of_the_objects_the_cause_names(tmp_path):
    """Fifteen things, seven of them nowhere: the bound (peers.MAX_FACTS) would cut t14's
    facts, but the cause names t14, so they are offered first (a scripted planner)."""
    task, _things = _many_things(tmp_path, "(held t14)")
    fake = Scripted([NO, NO, NO])
    c = orch.Caller(task, api.virtual(task), fake, PLANNERS["fd-greedy"])
    facts.missing_start(c, [atom("held(t14)")])
    offered = {str(f) for f in fake.seen[0].initial_values if str(f).startswith(MAY_PREFIX)}
    assert f"{MAY_PREFIX}at(t14, p0)" in offered, offered
    assert f"{MAY_PREFIX}at(t11, p0)" not in offered  # cut by the bound, after t14, t8 to t10


LIFTS_DOMAIN = """(define (domain lifts)
  (:requirements :strips :typing)
  (:types lift floor)
  (:predicates (at ?l - lift ?f - floor) (reach ?l - lift ?f - floor) (served ?f - floor))
  (:action go
    :parameters (?l - lift ?a ?b - floor)
    :precondition (and (at ?l ?a) (reach ?l ?b))
    :effect (and (at ?l ?b) (not (at ?l ?a))))
  (:action serve
    :parameters (?l - lift ?f - floor)
    :precondition (at ?l ?f)
    :effect (served ?f)))
"""


def test_a_candidate_fact_meets_its_predicates_static_requirement(tmp_path):
    """`at`'s requirement, inferred from `go`, holds where the lift can reach the floor,
    and l1 starts at a floor it can reach: lift l2, at no floor, may lack at(l2, f2), but
    not at(l2, f1), which it cannot reach (elevators: a lift at a floor it cannot reach
    was told "initial fact missing")."""
    from va2pddl.peers import meets_requirement

    problem = """(define (problem two) (:domain lifts)
  (:objects l1 l2 - lift f1 f2 - floor)
  (:init (at l1 f1) (reach l1 f1) (reach l1 f2) (reach l2 f2))
  (:goal (and (served f1) (served f2))))
"""
    task = _pddl_task(tmp_path, LIFTS_DOMAIN, problem)
    assert "reach" in str(task.domain.by_name["at"].requirement)
    assert meets_requirement(task, atom("at(l2,f2)"))
    assert not meets_requirement(task, atom("at(l2,f1)"))
    assert meets_requirement(task, atom("served(f1)"))  # no requirement but the type
    # where an initial fact does not meet R (l1 starts at a floor it cannot reach), R is
    # no rule the initial facts follow, and it rules nothing out
    task = _pddl_task(tmp_path, LIFTS_DOMAIN, problem.replace("(reach l1 f1) ", ""))
    assert meets_requirement(task, atom("at(l2,f1)"))


# -- more than one fact, and a predicate with no initial fact --------------------------

TAPS_DOMAIN = """(define (domain taps)
  (:requirements :strips :typing)
  (:types tap drink)
  (:predicates (pours ?t - tap ?d - drink) (poured ?d - drink))
  (:action pour
    :parameters (?t - tap ?d - drink)
    :precondition (pours ?t ?d)
    :effect (poured ?d)))
"""

#: no tap pours d2: any one of the four taps would do
TAPS_PROBLEM = """(define (problem dry) (:domain taps)
  (:objects t1 t2 t3 t4 - tap d1 d2 - drink)
  (:init (pours t1 d1) (pours t2 d1) (pours t3 d1) (pours t4 d1))
  (:goal (poured d2)))
"""


def test_other_facts_that_give_a_plan_are_named_beside_the_one_found(tmp_path):
    """The real planners: each `pours(t, d2)` gives a plan alone. After the call that
    finds one, two more calls without the facts found before find two more (ALTERNATIVES);
    no call is made for the fourth, and no proof is claimed."""
    e = api.explain(_pddl_task(tmp_path, TAPS_DOMAIN, TAPS_PROBLEM), repair=NO_REPAIR)
    m = e.missing
    assert m is not None and len(m.others) == facts.ALTERNATIVES == 2, e.text
    taps = {str(a) for a in (m.fact, *m.others)}
    assert len(taps) == 3 and taps <= {f"pours(t{i},d2)" for i in range(1, 5)}, taps
    assert m.others_ruled_out == 0
    tags = [c.goal for c in e.calls if c.purpose == "facts"]
    assert sum(t.endswith(facts.OTHER) for t in tags) == 2, tags
    assert "so does adding pours(" in e.text and "the task does not tell which" in e.text
    assert e.to_dict()["missing_fact"]["others"] == [str(a) for a in m.others]
    assert "So does adding `pours(" in as_markdown(e)
    assert "So does adding <code>pours(" in as_html(e)
    report = e.to_dict()
    found = {atom for _p, _pos, atom in score.causes(report)}
    assert taps <= found  # the bench scores each of them as a cause
    # each fact's own plan, without its fact step, replays on the task with that fact
    # alone added (what the repair search relies on), and not on the task without it
    from va2pddl.engines.solve import replays
    from va2pddl.pddl.build import to_up
    from va2pddl.repair import Change, apply

    task = _pddl_task(tmp_path, TAPS_DOMAIN, TAPS_PROBLEM)
    steps = [s for p in m.plans for s in p]
    assert len(m.plans) == 3 and not any(s.action.startswith(FACT_PREFIX) for s in steps)
    for x, p in zip((m.fact, *m.others), m.plans, strict=True):
        assert replays(to_up(apply(task, (Change("add_fact", "init", x),))), p), (x, p)
    assert not replays(to_up(task), m.plans[0])


#: MOVES_DOMAIN without `drop`, and `go` for heavy things only
BOXES_DOMAIN = (
    MOVES_DOMAIN[: MOVES_DOMAIN.index("  (:action drop")]
    .replace("(held ?t - thing)", "(heavy ?t - thing)")
    .replace("(road ?a ?b))\n", "(road ?a ?b) (heavy ?t))\n")
    .rstrip()
    + ")\n"
)

#: box3 is nowhere; its peers are at p1 or p2, and only from p1 a road leads to p3
BOXES_PROBLEM = """(define (problem lost) (:domain moves)
  (:objects box1 box2 box3 box4 box5 - thing p1 p2 p3 - place)
  (:init (at box1 p1) (at box2 p2) (at box4 p1) (at box5 p2) (road p1 p3)
         (heavy box1) (heavy box2) (heavy box3) (heavy box4) (heavy box5))
  (:goal (and (at box3 p3))))
"""


def test_a_call_proves_that_no_other_candidate_gives_a_plan(tmp_path):
    """The real planners: of the peers' places for box3 (the goal's own at(box3, p3) is
    no candidate), only at(box3, p1) gives a plan; the call for another proves that
    at(box3, p2) gives none."""
    e = api.explain(_pddl_task(tmp_path, BOXES_DOMAIN, BOXES_PROBLEM), repair=NO_REPAIR)
    m = e.missing
    assert m is not None and str(m.fact) == "at(box3,p1)" and not m.static, e.text
    assert m.others == () and m.others_ruled_out == 1, e.text
    assert "the other candidate, added alone, gives no plan (a call proved it)" in e.text
    said = "The other candidate, added alone, gives no plan (a call proved it)."
    assert said in as_markdown(e) and f"<p>{said}</p>" in as_html(e)


WALK_DOMAIN = """(define (domain walk)
  (:requirements :strips :typing)
  (:types spot)
  (:predicates (here ?s - spot) (seen ?s - spot) (link ?a ?b - spot))
  (:action step
    :parameters (?a ?b - spot)
    :precondition (and (here ?a) (link ?a ?b))
    :effect (and (here ?b) (seen ?b) (not (here ?a)))))
"""

#: the walker is nowhere; s1 is seen, as the spot it started on would be
WALK_PROBLEM = """(define (problem nowhere) (:domain walk)
  (:objects s1 s2 s3 - spot)
  (:init (seen s1) (link s1 s2) (link s2 s3) (link s2 s1) (link s3 s2))
  (:goal (and (seen s3))))
"""


def test_a_predicate_with_no_initial_fact_is_given_the_one_its_partner_grounds(tmp_path):
    """The real planners: `here` has no initial fact, and `step` adds `here(?b)` beside
    `seen(?b)`; seen(s1) gives here(s1), the first fact tried (left_out.py)."""
    e = api.explain(_pddl_task(tmp_path, WALK_DOMAIN, WALK_PROBLEM), repair=NO_REPAIR)
    m = e.missing
    assert m is not None and str(m.fact) == "here(s1)" and not m.static, e.text
    tags = [c.goal for c in e.calls if c.purpose == "facts" and "initial fact" in c.goal]
    assert tags and tags[0].endswith(facts.START_LEFT), tags


def test_a_lacking_twin_that_matches_a_named_atom_is_tried_before_the_matching_ones(
    tmp_path, monkeypatch
):
    """Unit test of the order (the calls faked): where a bound cut the near misses, as
    sokoban's MOVE-DIR, the twin that the facts lack and a named atom matches, road(d, c),
    is tried alone before the matching near misses."""
    problem = """(define (problem back) (:domain moves)
  (:objects box1 - thing a b c d - place)
  (:init (at box1 d) (road a b) (road b a) (road b c) (road c b) (road c d))
  (:goal (and (at box1 a))))
"""
    task = _pddl_task(tmp_path, MOVES_DOMAIN, problem)
    cut = Candidates((atom("road(d,a)"), atom("road(d,b)")), cut=True)
    monkeypatch.setattr(facts, "near_misses", lambda _task: cut)
    tried = []

    def no_plan(c, atoms, tag, build=None):
        tried.append((tag, atoms))
        return NO

    monkeypatch.setattr(facts, "_call", no_plan)
    c = orch.Caller(task, api.virtual(task), Scripted([]), PLANNERS["fd-greedy"])
    found = facts.missing_fact(c, (Atom("road", (Const("d"), Var("x"))),))
    assert found.missing is None and found.ruled_out == 0  # a bound cut the candidates
    assert tried[0] == (facts.TWIN, (atom("road(d,c)"),)), tried
    assert tried[1] == (facts.NAMED, cut.atoms), tried


@pytest.mark.parametrize("verdict, offered", [("static_unmet", True), ("layout", False)])
def test_only_a_static_verdict_offers_its_blocked_subgoal_as_an_initial_fact(
    monkeypatch, verdict, offered
):
    """The initial-fact search gets the last subgoal (whose achievers stage 3 found blocked)
    for a static precondition unmet only: a layout's atoms are the repairs' candidates."""
    c, _ = roads_caller([])
    seen = []

    def start(_c, _lits, needed=()):
        seen.append(needed)
        return facts.Search()

    monkeypatch.setattr(facts, "missing_start", start)
    monkeypatch.setattr(facts, "_with_static", lambda _c, out, _before=None: out)
    facts.with_missing(c, replace(_blocked(), verdict=verdict))
    assert seen == [(atom("at(van1,market)"),) if offered else ()]

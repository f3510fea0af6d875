"""Repairs and alternatives (issue 11): unit tests of the changes, the candidates and the
search with a scripted solver; acceptance tests with the real planners on the templates,
each repair checked again by another planner on the PDDL that --repair-out writes."""

from __future__ import annotations

import importlib
import json
import threading
import time
from dataclasses import replace
from pathlib import Path

import pytest

from va2pddl import api
from va2pddl.bench.score import causes, no_fix
from va2pddl.cli import app
from va2pddl.dsl.syntax import Add, Atom, Const, Del, Not, Var
from va2pddl.engines import PLANNERS, Outcome, Step
from va2pddl.explain import explanation
from va2pddl.ground_kinds import ground_kinds as split_kinds
from va2pddl.left_out import left_out
from va2pddl.orchestrate import Run
from va2pddl.orchestrate.run import Missing
from va2pddl.repair import Bounds, Change, apply, candidates, search, tiers
from va2pddl.repair.changes import describe
from va2pddl.repair.schema import effects, partnered, unbalanced
from va2pddl.report.html import as_html
from va2pddl.report.text import as_markdown
from va2pddl.static_check import Finding

from .conftest import TEMPLATES, load, template

SEARCH = importlib.import_module("va2pddl.repair.search")
CANDIDATES = importlib.import_module("va2pddl.repair.candidates")

GRIPPER = TEMPLATES / "pddl" / "gripper"
NO_DROP = (GRIPPER / "domain_no_drop.pddl", GRIPPER / "problem.pddl")
NO_BALL = (GRIPPER / "domain.pddl", GRIPPER / "problem_no_ball_fact.pddl")
ROADS = TEMPLATES / "pddl" / "roads"


def _atom(pred, *args):
    return Atom(pred, tuple(Const(a) for a in args))


def _vset(task):
    """The virtual actions as the fast mode has them: full or semi per ground atom."""
    return split_kinds(task, api.virtual(task))[1]


# -- changes ---------------------------------------------------------------------------


def test_apply_makes_each_kind_of_change_on_a_copy():
    task = api.load(*NO_DROP)
    changes = (
        Change("add_fact", "init", _atom("at", "Ball1", "roomB")),
        Change("remove_fact", "init", _atom("free", "left")),
        Change("remove_goal", "goal", _atom("at", "Ball2", "roomB")),
        Change(
            "add_effect",
            "move",
            Atom("at", (Var("b"), Var("to"))),
            params=("b",),
            requires=(Atom("ball", (Var("b"),)),),
        ),
    )
    fixed = apply(task, changes)
    assert _atom("at", "Ball1", "roomB") in fixed.problem.init
    assert _atom("free", "left") not in fixed.problem.init
    assert _atom("at", "Ball2", "roomB") not in fixed.problem.goal
    move = next(a for a in fixed.domain.actions if a.name == "move")
    assert move.params == ("from", "to", "b")
    assert Add(Atom("at", (Var("b"), Var("to")))) in move.effects
    assert "ball(?b)" in str(move.precondition).replace("ball(b)", "ball(?b)")
    # the task itself is left as it was
    assert _atom("free", "left") in task.problem.init
    assert next(a for a in task.domain.actions if a.name == "move").params == ("from", "to")


def test_describe_gathers_facts_and_names_variables_with_a_question_mark():
    facts = tuple(Change("add_fact", "init", _atom("at", b, "roomB")) for b in ("b1", "b2"))
    effect = Change("add_effect", "drive", Not(Atom("at", (Var("t"), Var("from")))))
    text = describe(facts + (effect,))
    assert text == (
        "add at(b1, roomB) and at(b2, roomB) to the initial state; "
        "add the delete effect at(?t, ?from) to the effects of drive"
    )


# -- candidates ------------------------------------------------------------------------


def _lack_run(task, vset, lits):
    """A stage-1 run whose plan is one full virtual step for each literal."""
    steps = []
    for lit in lits:
        atom = lit.atom if isinstance(lit, Not) else lit
        sign = "e" if isinstance(lit, Atom) else "d"
        steps.append(Step(f"full_{sign}_{atom.pred}", tuple(a.name for a in atom.args)))
    return Run("lack_of_action", 1, "test", plan=tuple(steps), goal_list=(task.problem.goal,))


def test_a_missing_drop_is_first_answered_by_the_action_that_undoes_pick():
    task = api.load(*NO_DROP)
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "Ball1", "roomB")])
    first = candidates(run, task, vset)[0]
    (change,) = first
    assert change.kind == "add_action" and change.undoes == "pick"
    undo = change.action
    # drop, as gripper writes it: carry and at-robby needed; at and free made, carry undone
    pre = {str(c) for c in undo.precondition.items}
    assert {"carry(b,g)", "at-robby(r)"} <= pre and "at(b,r)" not in pre
    assert set(undo.effects) == {
        Add(Atom("at", (Var("b"), Var("r")))),
        Add(Atom("free", (Var("g"),))),
        Del(Atom("carry", (Var("b"), Var("g")))),
    }


def _idle_drop(tmp_path):
    """gripper whose drop only deletes carry (its add effects removed)."""
    text = (GRIPPER / "domain.pddl").read_text()
    text = text.replace("(and (at ?b ?r) (free ?g) (not (carry ?b ?g)))", "(not (carry ?b ?g))")
    assert "(not (carry ?b ?g))))" in text
    (tmp_path / "domain.pddl").write_text(text)
    return api.load(tmp_path / "domain.pddl", GRIPPER / "problem.pddl")


def test_a_subgoal_of_a_layout_is_tried_as_an_effect_of_an_action_that_only_deletes(tmp_path):
    """A layout whose goal list needs at(Ball1, roomB) below the task's goal: drop, which
    only deletes, gets at(?b, ?r) among the main candidates; the task's goal atoms alone
    are not tried so."""
    task = _idle_drop(tmp_path)
    vset = _vset(task)
    sub = (_atom("at", "Ball1", "roomB"),)
    ring = ((_atom("carry", "Ball1", "left"),), (_atom("carry", "Ball1", "right"),))
    for goal_list, wanted in (((task.problem.goal, sub), True), ((task.problem.goal,), False)):
        run = Run("layout", 2, "test", ring=ring, goal_list=goal_list)
        main, _fallbacks = tiers(run, task, vset)
        to_drop = [c[0] for c in main if len(c) == 1 and c[0].where == "drop"]
        assert bool(to_drop) is wanted
        # the ring's facts are still candidates alone, not only beside drop's effect
        assert ((Change("add_fact", "init", ring[0][0]),)) in main
        assert not any(len(c) > 1 and c[0].where == "drop" for c in main)
        if wanted:
            assert to_drop[0].kind == "add_effect" and str(to_drop[0].literal) == "at(b,r)"


def test_an_action_that_only_deletes_gets_the_lacking_effect_first(tmp_path):
    """drop without its add effects only deletes carry: the lost `at` is first its own,
    and its repair ranks first among those of one change, its longer plan notwithstanding."""
    task = _idle_drop(tmp_path)
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "Ball1", "roomB")])
    (first,) = candidates(run, task, vset)[0]
    assert (first.kind, first.where) == ("add_effect", "drop")

    def longer_for_drop(problem, planner, timeout):
        drop = next(a for a in problem.actions if a.name == "drop")
        n = 9 if any("at" in str(e.fluent) for e in drop.effects) else 3
        return Outcome("solved", planner.name, plan=(Step("move", ("roomA", "roomB")),) * n)

    r = search(run, task, vset, longer_for_drop, PLANNERS["fast-downward"])
    assert len(r.found) > 1 and r.found[0].changes == (first,)
    assert r.found[0].plan_length > r.found[1].plan_length


def test_the_fallbacks_are_tried_after_a_main_repair_and_rank_after_it():
    """gripper without drop: where only undo_pick (main) and the fallback make_at give a
    plan, both are repairs, the main one first, its longer plan notwithstanding."""
    task = api.load(*NO_DROP)
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "Ball1", "roomB")])
    main, fallbacks = tiers(run, task, vset)
    undo = next(c for c in main if c[0].where == "undo_pick")
    make = next(c for c in fallbacks if c[0].where == "make_at")

    def only(problem, planner, timeout):
        names = {a.name for a in problem.actions}
        n = 7 if "undo_pick" in names else 2 if "make_at" in names else 0
        if n == 0:
            return Outcome("unsolvable", planner.name)
        return Outcome("solved", planner.name, plan=(Step("move", ("roomA", "roomB")),) * n)

    r = search(run, task, vset, only, PLANNERS["fast-downward"], Bounds(40))
    assert [x.changes for x in r.found] == [undo, make]


def test_the_initial_facts_of_a_lack_keep_an_earlier_place():
    """gripper without drop, Ball3 nowhere: the fact ranks second (move's effects need a
    new parameter, so they are larger); moving the facts up never moves them down."""
    task = api.load(GRIPPER / "domain_no_drop.pddl", GRIPPER / "problem_nowhere.pddl")
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "Ball3", "roomA")])
    main, _ = tiers(run, task, vset)
    fact = (Change("add_fact", "init", _atom("at", "Ball3", "roomA")),)
    assert main.index(fact) == 1, main
    # at(Ball3, roomB) too, from Ball3's peers: roomB, where nothing is, is a room
    # (peers.Peers.kin); it is a goal atom, so it comes after the lack's own fact
    roomb = (Change("add_fact", "init", _atom("at", "Ball3", "roomB")),)
    kinds = ["add_action", "add_fact", "add_fact", "add_effect", "add_effect"]
    assert main.index(roomb) == 2 and [c[0].kind for c in main] == kinds


def test_the_initial_facts_of_a_lack_are_tried_third_at_the_latest_and_once():
    """Ranked by size, a lack's initial facts come after every effect and new action of
    their size, and a fact the task left out could go unchecked within the calls' bound
    (grid without locked(node2-3) had seven effects first): they are moved up to the
    third place, found in whatever order the combinations made them, and not repeated."""
    lacking = [_atom("p", "a"), _atom("q", "b")]
    facts = [Change("add_fact", "init", x) for x in lacking]
    effect = (Change("add_effect", "act", _atom("p", "a")),)
    early = [tuple(reversed(facts)), effect]  # the same facts, made in another order
    assert CANDIDATES._lack_facts_early(early, lacking, set(), set()) == early
    late = [effect] * 3 + [(Change("add_effect", "other", x),) for x in lacking]
    late = [*dict.fromkeys(late), tuple(reversed(facts))]
    moved = CANDIDATES._lack_facts_early(late, lacking, set(), set())
    assert moved.index(tuple(reversed(facts))) == 2 and len(moved) == len(late)


def test_a_literal_no_action_makes_false_is_answered_by_deletes_and_a_removed_fact():
    task = api.load(*NO_DROP)
    vset = _vset(task)
    lit = Not(_atom("free", "left"))
    run = Run("lack_of_action", 3, "test", no_action=(lit,), goal_list=(task.problem.goal,))
    kinds = {c.kind: c for cand in candidates(run, task, vset) for c in cand}
    assert kinds["remove_fact"].literal == _atom("free", "left")
    assert isinstance(kinds["add_effect"].literal, Not)
    assert "the delete effect free(?" in kinds["add_effect"].sentence()


def test_a_fact_that_the_peers_of_a_named_object_have_is_offered():
    """Ball3 is named by the goal; Ball1 and Ball2 are balls, Ball3 is not."""
    task = api.load(*NO_BALL)
    run = Run("layout", 2, "test", goal_list=(task.problem.goal,))
    facts = [c.literal for cand in candidates(run, task, _vset(task)) for c in cand]
    assert _atom("ball", "Ball3") in facts


def test_a_new_action_two_missing_literals_both_choose_is_one_change():
    """Without drop, neither `at` nor `free` is made: undo_pick makes both."""
    task = api.load(*NO_DROP)
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "Ball1", "roomB"), _atom("free", "left")])
    first = candidates(run, task, vset)[0]
    assert [(c.kind, c.where) for c in first] == [("add_action", "undo_pick")]


def test_no_binding_puts_one_variable_where_two_objects_stand():
    blocks = TEMPLATES / "pddl" / "blocksworld"
    task = api.load(blocks / "domain_no_stack.pddl", blocks / "problem.pddl")
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("on", "A", "B")])
    for cand in candidates(run, task, vset):
        for c in cand:
            if c.kind == "add_effect":
                x, y = c.literal.args
                assert x != y, c.sentence()


def test_a_goal_literal_no_action_makes_is_never_offered_as_an_initial_fact():
    task = api.load(*NO_DROP)
    vset = _vset(task)
    goal_atom = task.problem.goal[0]
    run = _lack_run(task, vset, [goal_atom])
    for cand in candidates(run, task, vset):
        assert all(not (c.kind == "add_fact" and c.literal == goal_atom) for c in cand)


def test_a_goal_literal_in_a_ring_is_offered_after_the_other_facts():
    # a fact left out that the goal states as holding already (briefcaseworld without
    # at(o0, l1)): put back, it breaks the ring as well as the ring's other atom does
    task = api.load(*NO_BALL)
    goal_atom = task.problem.goal[0]
    ring = ((goal_atom,), (_atom("carry", "Ball1", "left"),))
    run = Run("layout", 2, "test", ring=ring, goal_list=(task.problem.goal,))
    singles = [c[0].literal for c in candidates(run, task, _vset(task)) if len(c) == 1]
    assert goal_atom in singles
    assert singles.index(_atom("carry", "Ball1", "left")) < singles.index(goal_atom)


def test_a_repair_whose_plan_is_empty_because_of_a_goal_fact_is_none():
    # a solver that answers every candidate with a plan of no steps: only the candidates
    # without a goal literal are kept (ball(Ball3) here, which the peers suggest)
    task = api.load(*NO_BALL)
    goal = task.problem.goal

    def empty(problem, planner, timeout):
        return Outcome("solved", planner.name, plan=())

    run = Run("layout", 2, "test", ring=((goal[0],),), goal_list=(goal,))
    found = search(run, task, _vset(task), empty, PLANNERS["fd-greedy"], Bounds(20, want=20))
    assert describe((Change("add_fact", "init", goal[0]),)) in [c.goal for c in found.calls]
    assert found.found and not any(c.literal in goal for r in found.found for c in r.changes)


def test_a_change_that_makes_the_whole_goal_hold_is_not_tried():
    # the roads task's goal is one atom: put at the start, it holds there, and no planner
    # call is made for it (Case 2's robAt(room5) cost one before)
    task = api.load(ROADS / "domain.pddl", ROADS / "problem_no_way.pddl")
    (goal,) = task.problem.goal
    asked = []

    def none(problem, planner, timeout):
        asked.append(problem)
        return Outcome("unsolvable", planner.name)

    run = Run("layout", 2, "test", ring=((goal,),), goal_list=((goal,),))
    assert (Change("add_fact", "init", goal),) in candidates(run, task, _vset(task))
    found = search(run, task, _vset(task), none, PLANNERS["fd-greedy"], Bounds(20, want=20))
    assert describe((Change("add_fact", "init", goal),)) not in [c.goal for c in found.calls]
    assert len(asked) == found.tried == len(found.calls)


def test_an_effect_is_bound_only_to_parameters_that_can_carry_the_arguments():
    """A truck's missing `at` goes to drive's truck and place parameters, never to the
    package: the kinds come from the parameters' static atoms and requirements."""
    task = api.load(ROADS / "domain_no_unload.pddl", ROADS / "problem.pddl")
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "crate1", "market")])
    effects = [c for (c,) in (x for x in candidates(run, task, vset) if len(x) == 1)]
    on_drive = [c for c in effects if c.kind == "add_effect" and c.where == "drive"]
    # drive(?v, ?a, ?b) has no parameter a crate can stand in: each effect gets a new one,
    # kept to the requirement of at's first place, and the place is one of drive's own
    assert on_drive and all(len(c.params) == 1 and c.requires for c in on_drive)
    assert {str(c.literal.args[1]) for c in on_drive} <= {"a", "b"}


def _no_road_into_market():
    """The roads task without a road away from the depot, and stage 3's verdict on it."""
    task = api.load(ROADS / "domain.pddl", ROADS / "problem_no_way.pddl")
    finding = Finding(
        (Atom("road", (Var("a"), Const("market"))),),
        "drive(van1,?a,market)",
        "at(van1,market)",
        None,
        open=("a",),
    )
    run = Run("static_unmet", 3, "test", findings=(finding,), goal_list=(task.problem.goal,))
    return task, run


def test_a_variable_in_an_unmet_static_fact_is_filled_with_the_objects_that_fit():
    task, run = _no_road_into_market()
    vset = _vset(task)
    main, fallbacks = tiers(run, task, vset)
    assert all(c.kind == "add_fact" for cand in main for c in cand)
    facts = {c.literal for cand in main for c in cand}
    assert len(facts) > 1
    assert all(f.pred == "road" and f.args[1] == Const("market") for f in facts)
    # the fallbacks: the fact as an effect, or an action whose only effect it is
    assert {c.kind for cand in fallbacks for c in cand} <= {"add_effect", "add_action"}
    assert any(c.kind == "add_action" for cand in fallbacks for c in cand)


def test_static_facts_proved_to_give_no_plan_alone_are_not_tried_again():
    # the fact search proved that no one near miss gives a plan (orchestrate/facts.py):
    # the repair search tries no single road fact, only the other changes
    task, run = _no_road_into_market()
    vset = _vset(task)
    before = [c for x in tiers(run, task, vset) for c in x]
    after = [c for x in tiers(replace(run, ruled_out=6), task, vset) for c in x]
    one_road = [c for c in before if len(c) == 1 and c[0].kind == "add_fact"]
    assert one_road and all(c[0].literal.pred == "road" for c in one_road)
    assert after == [c for c in before if c not in one_road]


def test_a_static_fact_the_fact_search_found_is_the_first_candidate():
    # orchestrate/facts.py found a plan with road(depot, market) added: the repair search
    # checks it first, before the effects of the lack that rank before a fact by kind
    task, static = _no_road_into_market()
    lack = replace(static, verdict="lack_of_action", no_action=(_atom("at", "van1", "market"),))
    fact = _atom("road", "depot", "market")
    main, _ = tiers(replace(lack, missing=Missing(fact, "fd-greedy")), task, _vset(task))
    assert main[0] == (Change("add_fact", "init", fact),)
    assert main.count(main[0]) == 1
    without, _ = tiers(lack, task, _vset(task))
    assert without[0] != main[0] and without[0][0].kind != "add_fact"


def test_facts_proved_one_by_one_to_give_no_plan_are_not_candidates():
    # the fact search's calls proved these two roads, each added alone, to give no plan,
    # though not every candidate (Run.futile): only those two are left out
    task, run = _no_road_into_market()
    vset = _vset(task)
    before = [c for x in tiers(run, task, vset) for c in x]
    futile = frozenset({_atom("road", "farm", "market"), _atom("road", "market", "market")})
    after = [c for x in tiers(replace(run, futile=futile), task, vset) for c in x]
    gone = [c for c in before if len(c) == 1 and c[0].literal in futile]
    assert len(gone) == 2 and after == [c for c in before if c not in gone]


DEPOT_TO_MARKET = ("load(crate1, van1, depot)", "drive(van1, depot, market)")


def _found_road(plan):
    """The roads task and a run whose fact search found road(depot, market) with `plan`."""
    task, run = _no_road_into_market()
    steps = tuple(Step(s.split("(")[0], tuple(s[s.index("(") + 1 : -1].split(", "))) for s in plan)
    fact = _atom("road", "depot", "market")
    return task, replace(run, missing=Missing(fact, "fd-greedy", plans=(steps,))), fact


def test_a_fact_the_fact_search_found_is_verified_by_replaying_its_plan():
    task, run, fact = _found_road((*DEPOT_TO_MARKET, "unload(crate1, van1, market)"))
    solver = Script(set())  # every check would end in no plan
    r = search(run, task, _vset(task), solver, PLANNERS["fast-downward"], Bounds(want=1))
    assert [x.changes for x in r.found] == [(Change("add_fact", "init", fact),)]
    assert r.found[0].replayed and r.found[0].to_dict()["replayed"] is True
    assert (r.found[0].plan_length, solver.calls, r.tried) == (3, 0, 0)
    assert r.found[0].sentence().endswith("exists (the fact search's plan)")


def test_a_plan_that_does_not_replay_leaves_the_fact_to_a_check():
    # the plan stops short of the goal: UP's validator refuses it, and a check decides
    task, run, fact = _found_road(DEPOT_TO_MARKET)
    full = _found_road((*DEPOT_TO_MARKET, "unload(crate1, van1, market)"))[1].missing.plans[0]
    calls = []

    def solver(problem, planner, timeout):
        calls.append(problem)
        return Outcome("solved", planner.name, plan=full)

    one = Bounds(want=1, jobs=1)
    r = search(run, task, _vset(task), solver, PLANNERS["fast-downward"], one)
    assert [x.changes for x in r.found] == [(Change("add_fact", "init", fact),)]
    assert not r.found[0].replayed and (len(calls), r.tried) == (1, 1)


def test_a_lack_with_blocked_achievers_first_tries_an_action_that_makes_the_block():
    # stage 3's lack of action with its achievers blocked (orchestrate/facts.blocked_lack):
    # an action that makes the blocking static atom lets drive reach market (grid without
    # move: one that makes at-robot), and comes before one that makes at(van1, market)
    task, static = _no_road_into_market()
    lack = replace(static, verdict="lack_of_action", no_action=(_atom("at", "van1", "market"),))
    _, fallbacks = tiers(lack, task, _vset(task))
    made = [c[0].literal for c in fallbacks if c[0].kind == "add_action" and not c[0].undoes]
    kinds = [c[0].kind for c in fallbacks]
    assert made[0].pred == "road" and made[-1].pred == "at"
    assert kinds.index("add_action") < kinds.index("add_effect")


def test_a_literal_out_of_reach_is_first_answered_by_an_action_from_elsewhere():
    # stage 3 found at(van1, market) out of reach, its achievers blocked on static facts:
    # an action that reaches it another way may be what is missing (elevators without
    # move-down-slow), so the first fallback undoes the action that leaves `at` behind
    task = api.load(ROADS / "domain.pddl", ROADS / "problem_no_way.pddl")
    finding = Finding(
        (Atom("road", (Var("a"), Const("market"))),),
        "drive(van1,?a,market)",
        "at(van1,market)",
        None,
    )
    goal = (_atom("at", "van1", "market"),)
    run = Run("static_unmet", 3, "test", findings=(finding,), goal_list=(task.problem.goal, goal))
    _, fallbacks = tiers(run, task, _vset(task))
    (first,) = fallbacks[0]
    assert first.kind == "add_action" and first.undoes == "drive"
    assert str(first.literal).startswith("at(")
    # a layout problem gets no such fallback
    layout = Run("layout", 2, "test", goal_list=(task.problem.goal, goal))
    assert not any(c.undoes for cand in tiers(layout, task, _vset(task))[1] for c in cand)


# -- the search, with a scripted solver ------------------------------------------------


class Script:
    """A solver that answers `solved` (with a one-step plan) for the candidates whose
    initial state holds one of `good`, and `unsolvable` otherwise."""

    def __init__(self, good):
        self.good = set(good)
        self.calls = 0

    def __call__(self, problem, planner, timeout):
        self.calls += 1
        init = {str(k) for k, v in problem.initial_values.items() if v.is_true()}
        if init & self.good:
            return Outcome("solved", planner.name, plan=(Step("move", ("roomA", "roomB")),))
        return Outcome("unsolvable", planner.name)


def _layout_run(task):
    ring = ((_atom("carry", "Ball1", "left"),), (_atom("carry", "Ball1", "right"),))
    return Run("layout", 2, "test", ring=ring, goal_list=(task.problem.goal,))


class Slow(Script):
    """Script's answers after `seconds`, counting the checks that run at once."""

    def __init__(self, good, seconds=0.2):
        super().__init__(good)
        self.seconds, self.now, self.most = seconds, 0, 0
        self.lock = threading.Lock()

    def __call__(self, problem, planner, timeout):
        with self.lock:
            self.now += 1
            self.most = max(self.most, self.now)
        time.sleep(self.seconds)
        try:
            return super().__call__(problem, planner, timeout)
        finally:
            with self.lock:
                self.now -= 1


def test_two_checks_run_side_by_side_and_find_what_one_at_a_time_finds():
    task = api.load(*NO_BALL)
    vset, run = _vset(task), _layout_run(task)
    seen = {}
    for jobs in (1, 2):
        solver = Slow({"carry(Ball1, left)", "carry(Ball1, right)"})
        r = search(run, task, vset, solver, PLANNERS["fast-downward"], Bounds(jobs=jobs))
        seen[jobs] = ([describe(x.changes) for x in r.found], r.cut, r.tried, solver.most)
    assert seen[1][:3] == seen[2][:3] and len(seen[1][0]) == 2
    assert (seen[1][3], seen[2][3]) == (1, 2)
    # a race of two planner processes is checked one at a time
    solver = Slow({"carry(Ball1, left)"}, seconds=0.05)
    search(run, task, vset, solver, PLANNERS["greedy+symk"], Bounds(jobs=2))
    assert solver.most == 1


class Blocking:
    """A solver whose check blocks until kill_running releases it, as a killed planner
    ends its call."""

    def __init__(self):
        self.release, self.started, self.calls = threading.Event(), threading.Event(), 0

    def __call__(self, problem, planner, timeout):
        self.calls += 1
        self.started.set()
        self.release.wait(30)
        return Outcome("timeout", planner.name)


def test_an_interrupt_kills_the_running_checks_and_starts_no_more(monkeypatch):
    """An interrupt in the waiting thread (here from the progress line of the second
    check, once the first one's planner runs) kills the planners of the checks' threads,
    starts no other check, and is raised once every check has ended."""
    task = api.load(*NO_BALL)
    solver, killed = Blocking(), []

    def kill(threads):
        killed.append(set(threads))
        solver.release.set()

    monkeypatch.setattr(SEARCH, "kill_running", kill)

    starts = []

    def progress(line):
        if line.startswith("  repair:"):
            starts.append(line)
            if len(starts) == 2:  # the second check, once the first one's planner runs
                solver.started.wait(5)
                raise KeyboardInterrupt

    before = threading.active_count()
    with pytest.raises(KeyboardInterrupt):
        search(
            _layout_run(task),
            task,
            _vset(task),
            solver,
            PLANNERS["fast-downward"],
            Bounds(jobs=2),
            progress=progress,
        )
    assert killed and all(killed) and solver.calls == 1
    assert threading.active_count() == before


def _scripted_tiers(monkeypatch, main, fallbacks=()):
    monkeypatch.setattr(SEARCH, "tiers", lambda _r, _t, _v: (list(main), list(fallbacks)))


def test_a_check_that_a_running_one_may_make_needless_waits_for_it(monkeypatch):
    """Candidates A, A+x, C, D, E with A and E good and 4 calls: one at a time, A+x is
    skipped once A is a repair, and E is found; side by side too (A+x is not started
    beside A, which would spend a call on it)."""
    task = api.load(*NO_BALL)
    a, x, c, d, e = (
        (Change("add_fact", "init", _atom("carry", b, g)),)
        for b, g in (("Ball1", "left"), ("Ball1", "right"), ("Ball2", "left"), ("Ball2", "right"))
        + (("Ball3", "left"),)
    )
    _scripted_tiers(monkeypatch, [a, a + x, c, d, e])
    good = {"carry(Ball1, left)", "carry(Ball3, left)"}
    seen = {}
    for jobs in (1, 2):
        solver = Slow(good, seconds=0.05)
        r = search(
            _layout_run(task),
            task,
            _vset(task),
            solver,
            PLANNERS["fast-downward"],
            Bounds(4, jobs=jobs),
        )
        seen[jobs] = ([x.changes for x in r.found], r.tried, r.cut)
    assert seen[1] == seen[2] == ([a, e], 4, None)


def test_a_fallback_that_is_a_part_of_a_main_repair_replaces_it(monkeypatch):
    """A main candidate of two facts gives a plan, and so does a fallback of one of them:
    the repairs stay minimal among those found."""
    task = api.load(*NO_BALL)
    a = (Change("add_fact", "init", _atom("carry", "Ball1", "left")),)
    x = (Change("add_fact", "init", _atom("carry", "Ball2", "left")),)
    _scripted_tiers(monkeypatch, [a + x], [a])
    r = search(
        _layout_run(task),
        task,
        _vset(task),
        Script({"carry(Ball1, left)"}),
        PLANNERS["fast-downward"],
        Bounds(8, jobs=1),
    )
    assert [x.changes for x in r.found] == [a] and r.tried == 2


def test_a_check_made_beside_the_last_wanted_repair_counts_but_adds_nothing():
    """With one repair wanted, the check started beside the one that gives it is a call
    made (tried), and its repair is not taken: the search one at a time never made it."""
    task = api.load(*NO_BALL)
    vset, run = _vset(task), _layout_run(task)
    good = {"carry(Ball1, left)", "carry(Ball1, right)"}
    one = search(run, task, vset, Script(good), PLANNERS["fast-downward"], Bounds(want=1, jobs=1))
    two = search(run, task, vset, Slow(good), PLANNERS["fast-downward"], Bounds(want=1, jobs=2))
    assert [describe(x.changes) for x in two.found] == [describe(x.changes) for x in one.found]
    assert len(two.found) == 1 and (one.tried, two.tried) == (1, 2)


def test_a_goal_fact_ranks_after_another_fact_even_with_a_shorter_plan():
    task = api.load(*NO_BALL)
    goal = task.problem.goal
    move = Step("move", ("roomA", "roomB"))

    def shorter_with_goal(problem, planner, timeout):
        init = {
            str(k).replace(" ", "")
            for k, v in problem.initial_values.items()
            if v.bool_constant_value()
        }
        n = 1 if str(goal[0]) in init else 5
        return Outcome("solved", planner.name, plan=(move,) * n)

    run = Run("layout", 2, "test", ring=((goal[0],),), goal_list=(goal,))
    bounds = Bounds(20, want=20)
    found = search(run, task, _vset(task), shorter_with_goal, PLANNERS["fd-greedy"], bounds)
    singles = [r for r in found.found if r.size == 1]
    with_goal = [i for i, r in enumerate(singles) if r.changes[0].literal == goal[0]]
    assert with_goal and singles[with_goal[0]].plan_length == 1
    others = [i for i, r in enumerate(singles) if r.changes[0].kind == "add_fact"]
    assert len(others) > 1 and max(others) == with_goal[0]  # the goal fact is the last


def test_the_search_keeps_only_what_the_planner_solved_and_skips_supersets():
    task = api.load(*NO_BALL)
    vset = _vset(task)
    solver = Script({"carry(Ball1, left)"})
    r = search(_layout_run(task), task, vset, solver, PLANNERS["fast-downward"])
    # tried: carry left (solved), carry right (unsolvable), and ball(Ball3), which Ball3's
    # peers have (unsolvable here); the pair of carry facts holds a repair: skipped
    assert [describe(x.changes) for x in r.found] == ["add carry(Ball1, left) to the initial state"]
    assert (r.tried, solver.calls, r.cut) == (3, 3, None)
    assert all(c.purpose == "repair" for c in r.calls)
    assert r.found[0].to_dict()["verified"] is True


def test_the_search_says_when_its_call_bound_cut_it_short():
    task = api.load(*NO_BALL)
    vset = _vset(task)
    solver = Script(set())
    r = search(_layout_run(task), task, vset, solver, PLANNERS["fast-downward"], Bounds(1, 60))
    assert r.found == () and r.tried == 1 and solver.calls == 1
    assert r.cut is not None and "--repairs" in r.cut and "untried" in r.cut


def test_the_search_says_when_its_time_ran_out():
    task = api.load(*NO_BALL)
    solver = Script({"carry(Ball1, left)"})
    r = search(
        _layout_run(task), task, _vset(task), solver, PLANNERS["fast-downward"], Bounds(8, 0)
    )
    assert r.found == () and solver.calls == 0
    assert r.cut is not None and "--repair-time" in r.cut


def test_no_check_is_made_where_the_relaxed_model_alone_takes_a_check_s_time():
    """A check's translator computes the relaxed model first: where that model took 12 s on
    the task and a check may take 10, no check is made, and the cut says why."""
    task = api.load(*NO_BALL)
    solver = Script({"carry(Ball1, left)"})
    run = _layout_run(task)
    r = search(run, task, _vset(task), solver, PLANNERS["fast-downward"], least=12.0)
    assert r.found == () and solver.calls == 0 and r.tried == 0 and r.candidates > 0
    assert r.cut is not None and "relaxed model" in r.cut and "12.0 s" in r.cut
    assert r.searched
    # below the limit, the checks are made as before
    r = search(run, task, _vset(task), solver, PLANNERS["fast-downward"], least=9.0)
    assert [describe(x.changes) for x in r.found] == ["add carry(Ball1, left) to the initial state"]


class ActionScript:
    """A solver that answers `solved` only where the problem has an action whose name
    starts with `prefix`, and `unsolvable` otherwise."""

    def __init__(self, prefix):
        self.prefix, self.names = prefix, []

    def __call__(self, problem, planner, timeout):
        self.names.append(sorted(a.name for a in problem.actions))
        if any(a.name.startswith(self.prefix) for a in problem.actions):
            return Outcome("solved", planner.name, plan=(Step("move", ("roomA", "roomB")),))
        return Outcome("unsolvable", planner.name)


def test_two_calls_are_kept_for_the_fallbacks_while_no_repair_is_found():
    """Only the fallback `make_at` (an action whose only effect is `at`) gives a plan: of 3
    calls, the one fallback keeps one (two where there are two), the main candidates get
    the rest, and the report says the main ones were cut short."""
    task = api.load(*NO_DROP)
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "Ball1", "roomB")])
    main, fallbacks = tiers(run, task, vset)
    assert len(main) > 2 and fallbacks
    solver = ActionScript("make_at")
    r = search(run, task, vset, solver, PLANNERS["fast-downward"], Bounds(3, 60))
    assert len(fallbacks) == 1 and len(solver.names) == 3  # 2 main, then the fallback
    assert all(not any(n.startswith("make_") for n in names) for names in solver.names[:2])
    assert [c.kind for c in r.found[0].changes] == ["add_action"]
    assert r.found[0].changes[0].where == "make_at"
    assert r.cut is not None and "kept for the fallbacks" in r.cut


def test_a_repair_of_facts_alone_leaves_the_fallbacks_their_calls():
    """Ball3 nowhere and no drop: the fact at(Ball3, roomA) gives a plan, and so does the
    fallback make_at. The fact changes only the initial state, so the fallback keeps its
    call: of 3, undo_pick and the fact, then make_at (not move's effect)."""
    task = api.load(GRIPPER / "domain_no_drop.pddl", GRIPPER / "problem_nowhere.pddl")
    vset = _vset(task)
    run = _lack_run(task, vset, [_atom("at", "Ball3", "roomA")])
    main, fallbacks = tiers(run, task, vset)
    assert [c[0].kind for c in main[:2]] == ["add_action", "add_fact"] and fallbacks

    def solver(problem, planner, timeout):
        seen.append(sorted(a.name for a in problem.actions))
        placed = any(
            str(k) == "at(Ball3, roomA)" and v.is_true() for k, v in problem.initial_values.items()
        )
        if placed or any(a.name.startswith("make_at") for a in problem.actions):
            return Outcome("solved", planner.name, plan=(Step("move", ("roomA", "roomB")),))
        return Outcome("unsolvable", planner.name)

    seen: list = []
    r = search(run, task, vset, solver, PLANNERS["fast-downward"], Bounds(3, 60))
    assert len(seen) == 3 and "make_at" in seen[2], seen
    kinds = sorted(c.kind for f in r.found for c in f.changes)
    assert kinds == ["add_action", "add_fact"], r.found


def test_no_search_for_a_solved_task_or_with_repairs_off():
    task = api.load(*NO_BALL)
    vset = _vset(task)
    solver = Script({"carry(Ball1, left)"})
    off = search(_layout_run(task), task, vset, solver, PLANNERS["fast-downward"], Bounds(0, 60))
    solved = search(Run("solved", 0, "test"), task, vset, solver, PLANNERS["fast-downward"])
    assert off.tried == solved.tried == solver.calls == 0


# -- acceptance: the real planners -----------------------------------------------------


def _replan(tmp_path, runner, planner="enhsp"):
    """The repaired PDDL, planned by another planner than the one that verified it."""
    result = runner.invoke(
        app,
        [
            "plan",
            str(tmp_path / "domain.pddl"),
            str(tmp_path / "problem.pddl"),
            "-p",
            planner,
            "-f",
            "json",
        ],
    )
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_case3_is_repaired_by_iscard_key14(tmp_path, runner):
    d, p = template("rooms-case3")
    out = tmp_path / "repaired"
    result = runner.invoke(app, ["explain", str(d), str(p), "-f", "json", "--repair-out", str(out)])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    best = data["repairs"][0]
    assert (best["kind"], best["where"], best["literal"]) == ("add_fact", "init", "isCard(key14)")
    assert best["verified"] is True and best["plan_length"] > 0
    assert any(c["purpose"] == "repair" and c["status"] == "solved" for c in data["calls"])
    # the DSL task, repaired, as PDDL that another planner solves
    assert "(iscard key14)" in (out / "problem.pddl").read_text().lower()
    assert _replan(out, runner)["status"] == "solved"


def test_gripper_without_drop_is_repaired_by_an_action_and_another_planner_agrees(tmp_path, runner):
    out = tmp_path / "repaired"
    result = runner.invoke(
        app, ["explain", *map(str, NO_DROP), "--repair-out", str(out), "-f", "json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    kinds = [r["kind"] for r in data["repairs"][:3]]
    assert data["repairs"][0]["kind"] == "add_action"
    assert data["repairs"][0]["changes"][0]["action"]["effects"]
    assert "add_effect" in kinds
    written = (out / "domain.pddl").read_text().lower()
    assert "undo_pick" in written
    answer = _replan(out, runner)
    assert answer["status"] == "solved"
    assert any(s["action"] == "undo_pick" for s in answer["plan"])


def test_a_missing_initial_fact_is_repaired_by_that_fact():
    e = api.explain(api.load(*NO_BALL))
    assert e.status == "static_unmet"
    best = e.repairs[0]
    assert [(c.kind, str(c.literal)) for c in best.changes] == [("add_fact", "ball(Ball3)")]
    assert best.plan_length > 0
    assert "Add ball(Ball3) to the initial state: then a plan of" in e.text


def test_a_move_that_arrives_nowhere_is_repaired_by_its_lost_add_effect(tmp_path):
    # drive leaves ?a and adds no `at` for the van: the slip of a removed add effect. The
    # unbalanced action is the first place tried for the literal no action makes true
    # (the per-atom rule makes at(van1, market) a lack of action: only unload adds `at`)
    text = (ROADS / "domain.pddl").read_text(encoding="utf-8")
    domain = tmp_path / "domain.pddl"
    domain.write_text(text.replace("(not (at ?v ?a)) (at ?v ?b)", "(not (at ?v ?a))"))
    task = api.load(domain, ROADS / "problem.pddl")
    moves = [describe((c,)) for c in unbalanced(task, "at")]
    assert moves == ["add at(?v, ?b) to the effects of drive"]
    assert unbalanced(api.load(ROADS / "domain.pddl", ROADS / "problem.pddl"), "at") == []
    e = api.explain(task)
    assert e.status == "lack_of_action"
    best = e.repairs[0]
    assert [(c.kind, c.where, str(c.literal)) for c in best.changes] == [
        ("add_effect", "drive", "at(v,b)")
    ]
    assert best.plan_length >= 3  # load, drive, unload at the least


def test_an_unbalanced_action_is_a_fallback_for_a_layout(tmp_path):
    # a ring needs `at` true: the unmatched delete of drive, put back with the other
    # place, is offered; never where drive is whole. Here drive only deletes, so the ring's
    # atom is among the main candidates as its effect (schema.idle), which the fallback
    # then repeats no more
    text = (ROADS / "domain.pddl").read_text(encoding="utf-8")
    domain = tmp_path / "domain.pddl"
    domain.write_text(text.replace("(not (at ?v ?a)) (at ?v ?b)", "(not (at ?v ?a))"))
    ring = ((_atom("at", "van1", "farm"),), (_atom("loaded", "crate1", "van1"),))
    run = Run("layout", 2, "test", ring=ring, goal_list=())
    for path, offered in ((domain, True), (ROADS / "domain.pddl", False)):
        task = api.load(path, ROADS / "problem.pddl")
        main, fallbacks = tiers(run, task, _vset(task))
        found = [
            c for f in main + fallbacks for c in f if c.kind == "add_effect" and c.where == "drive"
        ]
        assert bool(found) == offered
        assert any(str(c.literal) == "at(v,b)" for c in found) == offered
        assert any(c.kind == "add_effect" for m in main for c in m) == offered


JARS = """(define (domain jars)
  (:requirements :strips :typing)
  (:types jar liquid)
  (:predicates (empty ?j - jar) (holds ?j - jar ?l - liquid) (clean ?j - jar))
  (:action pour-in
    :parameters (?j - jar ?l - liquid)
    :precondition (and (empty ?j) (clean ?j))
    :effect (and (not (empty ?j)) (not (clean ?j))))
  (:action top-up
    :parameters (?j ?k - jar ?l - liquid)
    :precondition (and (holds ?k ?l) (empty ?j))
    :effect (and (not (empty ?j)) (holds ?j ?l)))
  (:action drain
    :parameters (?j - jar ?l - liquid)
    :precondition (holds ?j ?l)
    :effect (and (not (holds ?j ?l)) (empty ?j))))
"""
JARS_PROBLEM = """(define (problem two-jars) (:domain jars)
  (:objects j1 j2 - jar water - liquid)
  (:init (empty j1) (empty j2) (clean j1) (clean j2))
  (:goal (holds j2 water)))
"""


def _jars(tmp_path, domain: str = JARS):
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(JARS_PROBLEM)
    return api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")


def test_an_action_that_deletes_without_the_atom_the_others_add_beside_it_gets_it(tmp_path):
    # pour-in deletes `empty ?j` and fills the jar with nothing, where top-up, the only
    # other action that deletes an `empty` atom, adds holds(?j, ?l) over the same jar: the
    # lost add effect, its liquid place taken by pour-in's own ?l
    task = _jars(tmp_path)
    (change,) = partnered(task, "empty")
    assert (change.kind, change.where, str(change.literal)) == (
        "add_effect",
        "pour-in",
        "holds(j,l)",
    )
    assert change.params == ()
    assert partnered(task, "holds") == []  # drain alone deletes holds atoms
    # offered for a layout that needs `empty` true, after the main candidates
    run = Run("layout", 2, "test", reached_alone=(_atom("empty", "j1"),), goal_list=())
    main, fallbacks = tiers(run, task, _vset(task))
    assert (change,) in fallbacks and (change,) not in main


def test_no_partnered_atom_where_another_action_deletes_without_it_or_none_toggles(tmp_path):
    # a second action that empties `empty` and adds nothing: the other actions no longer
    # all add holds beside the delete, so neither gets it
    smash = """  (:action smash
    :parameters (?j - jar)
    :precondition (empty ?j)
    :effect (not (empty ?j)))
"""
    task = _jars(tmp_path, JARS.replace("  (:action drain", smash + "  (:action drain"))
    assert partnered(task, "empty") == []
    # nor where the two do not hold in turn: drain makes the jar empty and keeps holds
    kept = JARS.replace("(and (not (holds ?j ?l)) (empty ?j))", "(empty ?j)")
    assert kept != JARS
    assert partnered(_jars(tmp_path, kept), "empty") == []


def test_a_lost_add_effect_is_first_put_back_over_the_term_a_static_fact_relates(tmp_path):
    # drive without `at ?v ?b`, and with a spare place ?c before ?b: the deleted at(?v, ?a)
    # comes back over ?b, which road(?a, ?b) relates to ?a, before ?c, both as a fallback
    # (unbalanced) and as the effect that a lack of `at` suggests (effects)
    text = (ROADS / "domain.pddl").read_text(encoding="utf-8")
    text = text.replace("(not (at ?v ?a)) (at ?v ?b)", "(not (at ?v ?a))")
    text = text.replace("(?v - vehicle ?a ?b - place)", "(?v - vehicle ?a ?c ?b - place)")
    (tmp_path / "domain.pddl").write_text(text)
    task = api.load(tmp_path / "domain.pddl", ROADS / "problem.pddl")
    back = [str(c.literal) for c in unbalanced(task, "at") if c.where == "drive"]
    assert back[:2] == ["at(v,b)", "at(v,c)"], back
    made = [str(c.literal) for c in effects(task, [], _atom("at", "van1", "farm"))]
    made = [m for m in made if m.startswith("at(v,")]
    assert made[:2] == ["at(v,b)", "at(v,c)"], made


TOUR = """(define (domain tour) (:requirements :strips)
  (:predicates (link ?a ?b) (here ?a) (seen ?a))
  (:action go :parameters (?a ?b) :precondition (and (here ?a) (link ?a ?b))
    :effect (and (here ?b) (not (here ?a)) (seen ?b))))"""


def test_a_predicate_that_holds_nowhere_gets_the_fact_the_atoms_added_beside_it_give(tmp_path):
    # no `here` fact at all (the walker is nowhere); `go` adds here(?b) and seen(?b), and
    # seen(c) holds at the start: here(c) is what the actions would have left
    (tmp_path / "domain.pddl").write_text(TOUR)
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        "(define (problem t) (:domain tour) (:objects a b c)"
        " (:init (link a b) (link b a) (link b c) (link c b) (seen c))"
        " (:goal (and (seen a) (seen b))))"
    )
    task = api.load(tmp_path / "domain.pddl", problem)
    assert left_out(task, [_atom("here", "a")]) == [_atom("here", "c")]
    assert left_out(task, [Not(_atom("here", "a"))]) == []  # a false literal asks no fact
    # with the real planners: the first repair is that fact
    e = api.explain(task)
    assert e.status != "solved" and e.repairs, e.text
    first = [(c.kind, str(c.literal)) for c in e.repairs[0].changes]
    assert first == [("add_fact", "here(c)")], e.text
    # where a fact of the predicate holds, it offers nothing
    problem.write_text(problem.read_text().replace("(seen c)", "(seen c) (here b)"))
    assert left_out(api.load(tmp_path / "domain.pddl", problem), [_atom("here", "a")]) == []


def test_no_repair_search_with_repairs_0(runner):
    d, p = template("rooms-case3")
    result = runner.invoke(app, ["explain", str(d), str(p), "-f", "json", "--repairs", "0"])
    data = json.loads(result.stdout)
    assert data["repairs"] == [] and data["repair_search"] is None
    assert not any(c["purpose"] == "repair" for c in data["calls"])


def test_repair_out_onto_a_file_is_refused_before_any_planning(tmp_path, runner):
    target = tmp_path / "taken"
    target.write_text("x")
    d, p = template("rooms-case3")
    result = runner.invoke(app, ["explain", str(d), str(p), "--repair-out", str(target)])
    assert result.exit_code == 2
    assert "exists and is not a directory" in result.output
    assert target.read_text() == "x"


@pytest.mark.parametrize("fmt", ["text", "markdown"])
def test_the_reports_print_the_repairs(runner, fmt):
    d, p = template("rooms-case3")
    result = runner.invoke(app, ["explain", str(d), str(p), "-f", fmt])
    assert result.exit_code == 0
    if fmt == "text":
        assert "1. Add isCard(key14) to the initial state: then a plan of" in result.stdout
    else:
        assert "### Repairs" in result.stdout and "add isCard(key14)" in result.stdout


def test_all_reports_distinct_causes_each_with_its_own_repairs(runner):
    """Case 2 has more than one ring; each further cause names a literal the others did
    not, and the JSON lists the report's own cause first."""
    d, p = template("rooms-case2")
    e = api.explain(load("rooms-case2"), alternatives=3)
    assert 1 <= len(e.alternatives) <= 2
    causes = [e.ring] + [a.ring for a in e.alternatives]
    assert len(set(causes)) == len(causes)
    result = runner.invoke(app, ["explain", str(d), str(p), "--all", "--max", "3", "-f", "json"])
    data = json.loads(result.stdout)
    assert data["alternatives"][0]["ring"] == data["ring"]
    assert 2 <= len(data["alternatives"]) <= 3
    assert all("repairs" in a for a in data["alternatives"])


def test_without_all_the_report_is_its_only_alternative():
    e = api.explain(load("rooms-case3"))
    assert e.alternatives == ()
    assert len(e.to_dict()["alternatives"]) == 1


def test_all_on_pddl_input_names_where_the_missing_truck_would_be_needed():
    """Logistics without a truck in city1: one cause is the parcel's ring, another that no
    truck reaches office1; each alternative is a distinct ring."""
    logistics = TEMPLATES / "pddl" / "logistics"
    task = api.load(logistics / "domain.pddl", logistics / "problem_no_truck.pddl")
    e = api.explain(task, alternatives=4, repair=Bounds(max_calls=0))
    rings = [e.ring] + [a.ring for a in e.alternatives]
    assert len(rings) >= 2 and len(set(rings)) == len(rings)
    assert any(r and any(atom.startswith("at(truck2,") for atom in r) for r in rings)
    assert all(a.status != "unexplained" for a in e.alternatives)


HOP = """
static { item(I). spot(S). link(A, B). free(S). }
dynamic { inside(I) : item(I). }
action {
  name: hop(I, A, B, C).
  precondition: item(I) & link(A, B) & link(B, C) & free(C).
  effect: inside(I).
}
init { item(a). SPOTS link(s7, s8). link(s8, s5). free(s9). }
goal { inside(a). }
"""


def test_atoms_that_cannot_hold_at_once_are_first_completed_by_one_fact(tmp_path):
    """hop(a, ?A, ?B, ?C) needs two links in a row that end at a free spot: s7 to s8 to
    s5, and only s9 is free. No second link ends at a free spot: link(?B, ?C) and
    free(?C) cannot hold at once. The facts that complete a binding of the other atom,
    free(s8) and free(s5), are the first candidates; filling the variables with any spots
    put eight guesses first (link(a, s9), ...), none of them free(s5), which the planner
    then verifies as the repair."""
    from va2pddl.static_check import check

    path = tmp_path / "task.va"
    path.write_text(HOP.replace("SPOTS", " ".join(f"spot(s{i})." for i in range(1, 10))))
    task = api.load(path)
    findings = check(task, task.domain.actions, task.problem.goal).findings
    assert [f.together for f in findings] == [True]
    run = Run("static_unmet", 3, "test", findings=findings, goal_list=(task.problem.goal,))
    main, _ = tiers(run, task, _vset(task))
    first = {c.literal for cand in main[:2] for c in cand}
    assert first == {_atom("free", "s8"), _atom("free", "s5")}
    e = api.explain(task)
    assert [r["literal"] for r in e.to_dict()["repairs"]][:1] == ["free(s5)"], e.text


FREECELL = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "solvable" / "freecell"


@pytest.mark.skipif(not FREECELL.is_dir(), reason="needs ../shared/benchmarks")
def test_freecell_without_a_home_cards_value_is_repaired_by_that_value(tmp_path, monkeypatch):
    """A competition freecell task without `(value diamond0 N0)`: no card can go home on
    diamond0, whose value is unknown. Each static atom of sendtohome has a match, but no
    binding meets them all, and the repair that completes the others, the home card's
    value, is tried early (its peers club0, heart0 and spade0 have theirs) and verified.
    The 8 repair calls used to go to `suit(diamondA, club)` and its like.

    The fact call that finds it takes about 4.5 s of FACTS_SECONDS' 5 on the development
    machine, and ran out on a slower CI run, where the report then said so and named no
    static fact. This test is about the repairs' order, so it gives that call room."""
    monkeypatch.setattr("va2pddl.orchestrate.facts.FACTS_SECONDS", 30.0)
    text = (FREECELL / "pfile1" / "problem.pddl").read_text()
    assert "(value diamond0 N0)" in text
    (tmp_path / "problem.pddl").write_text(text.replace("(value diamond0 N0)", ""))
    task = api.load(FREECELL / "pfile1" / "domain.pddl", tmp_path / "problem.pddl")
    e = api.explain(task)
    assert e.status == "static_unmet" and "cannot hold at once" in e.text, e.text
    best = e.to_dict()["repairs"][0]
    assert (best["kind"], best["literal"], best["verified"]) == (
        "add_fact",
        "value(diamond0,N0)",
        True,
    ), e.text


class Answers(Script):
    """Script's answers, but `timeout` for the candidates whose initial state holds one of
    `late`."""

    def __init__(self, good, late=()):
        super().__init__(good)
        self.late = set(late)

    def __call__(self, problem, planner, timeout):
        init = {str(k) for k, v in problem.initial_values.items() if v.is_true()}
        if init & self.late:
            self.calls += 1
            return Outcome("timeout", planner.name)
        return super().__call__(problem, planner, timeout)


def test_a_ring_atom_that_a_check_proved_to_give_no_plan_alone_is_said_no_fix():
    # the ring carry(Ball1, left) <-> carry(Ball1, right): only the left one gives a plan
    task = api.load(*NO_BALL)
    vset, run = _vset(task), _layout_run(task)
    run = replace(run, goal_list=(*run.goal_list, *run.ring))  # as the stages give it
    left, right = _atom("carry", "Ball1", "left"), _atom("carry", "Ball1", "right")
    r = search(run, task, vset, Script({"carry(Ball1, left)"}), PLANNERS["fast-downward"])
    assert right in r.no_plan and left not in r.no_plan  # and other facts tried
    e = explanation(run, task, vset, r)
    assert e.no_fix == (right,)
    said = "not a fix alone: adding carry(Ball1, right) to the initial state gives no plan"
    assert said in e.text
    report = e.to_dict()
    assert report["no_plan_alone"] == ["carry(Ball1,right)"]
    assert report["alternatives"][0]["no_plan_alone"] == ["carry(Ball1,right)"]
    # the ring atom still names the flaw's predicate; the precision figures leave it out
    assert [c[2] for c in causes(report)] == ["carry(ball1,left)", "carry(ball1,right)"]
    assert no_fix(report) == ["carry(ball1,right)"]
    assert "Not a fix alone: adding carry(Ball1, right)" in as_markdown(e)
    assert "Not a fix alone: adding carry(Ball1, right)" in as_html(e)


def test_a_check_that_ran_out_proves_nothing():
    task = api.load(*NO_BALL)
    vset, run = _vset(task), _layout_run(task)
    solver = Answers({"carry(Ball1, left)"}, late={"carry(Ball1, right)"})
    r = search(run, task, vset, solver, PLANNERS["fast-downward"])
    asked = [c.status for c in r.calls if "carry(Ball1, right)" in c.goal]
    right = _atom("carry", "Ball1", "right")
    assert asked == ["timeout"] and right not in r.no_plan
    e = explanation(run, task, vset, r)
    assert e.no_fix == () and "not a fix alone" not in e.text
    assert len(causes(e.to_dict())) == 2 and no_fix(e.to_dict()) == []


def test_a_ring_atom_the_fact_search_proved_futile_is_said_no_fix():
    task = api.load(*NO_BALL)
    vset, run = _vset(task), _layout_run(task)
    right = _atom("carry", "Ball1", "right")
    e = explanation(replace(run, futile=frozenset({right})), task, vset)
    assert e.no_fix == (right,) and e.to_dict()["no_plan_alone"] == ["carry(Ball1,right)"]
    # a fact proved futile that is no part of the ring is not said
    other = _atom("carry", "Ball2", "right")
    assert explanation(replace(run, futile=frozenset({other})), task, vset).no_fix == ()


TRANSPORT = FREECELL.parent / "transport-opt08-strips" / "p21"


@pytest.mark.skipif(not TRANSPORT.is_dir(), reason="needs ../shared/benchmarks")
def test_transport_without_a_packages_place_says_which_ring_atom_is_no_fix(tmp_path):
    """A competition transport task without `(at package-1 city-3-loc-1)`, with the real
    planners: package-1 is nowhere, and stage 2 ends in a ring at(package-1, ...) <->
    in(package-1, truck-2). Putting the package in the truck alone gives no plan: the
    truck's capacity level then counts one package too few, so one package always stays
    in it, and the goal places both. A call of the run proved it, and the line says so."""
    text = (TRANSPORT / "problem.pddl").read_text()
    (tmp_path / "problem.pddl").write_text(text.replace("(at package-1 city-3-loc-1)", ""))
    task = api.load(TRANSPORT / "domain.pddl", tmp_path / "problem.pddl")
    e = api.explain(task)
    assert e.ring is not None and "in(package-1,truck-2)" in e.ring, e.text
    assert any(g.startswith("at(package-1,") for g in e.ring)
    assert "not a fix alone: adding in(package-1, truck-2)" in e.text
    report = e.to_dict()
    assert report["no_plan_alone"] == ["in(package-1,truck-2)"]
    assert no_fix(report) == ["in(package-1,truck-2)"]
    # what the line rests on: that fact added alone, the stage-0 prover proves no plan
    fact = Atom("in", (Const("package-1"), Const("truck-2")))
    fixed = apply(task, (Change("add_fact", "init", fact),))
    assert api.plan(fixed, "lama+blind", 120).outcome.status == "unsolvable"


def test_an_alternative_cause_keeps_the_first_runs_proofs(monkeypatch):
    """A fact that the first run's calls proved, added alone, to give no plan gives none
    for the same task's other causes either: an alternative run carries it (Run.futile),
    so its report can say which of its ring atoms is no fix."""
    from va2pddl import orchestrate as orch

    alt = importlib.import_module("va2pddl.orchestrate.alternatives")
    task = api.load(*NO_BALL)
    c = orch.Caller(task, _vset(task), Script(set()), PLANNERS["fd-greedy"])
    right = _atom("carry", "Ball1", "right")
    first = replace(_layout_run(task), futile=frozenset({right}))
    other = Run("layout", 2, "test", ring=((right,), (_atom("at", "Ball1", "roomA"),)))
    monkeypatch.setattr(alt, "used_literals", lambda _c, r: r.ring[0] if r is first else ())
    monkeypatch.setattr(alt, "orchestrate", lambda _c, _found: other)
    (run,) = alt.alternatives(c, first, 2)
    assert run.futile == {right}
    assert explanation(run, task, _vset(task)).no_fix == (right,)

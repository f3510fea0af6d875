"""Stage 3's static check on small DSL tasks written here: only a literal that no achiever
can reach is reported (issue 10, section 5)."""

from __future__ import annotations

from va2pddl import api
from va2pddl.static_check import check, show

DOMAIN = """
static { item(I). ticket(T). gate(G). key(K). }
dynamic {
  has(I) : item(I).
  inside(I) : item(I).
  open(G) : gate(G).
}
action {
  name: pass(I, T).
  precondition: has(I) & ticket(T).
  effect: inside(I).
}
action {
  name: walk(I, G).
  precondition: has(I) & gate(G) & open(G).
  effect: inside(I).
}
action {
  name: unlock(G, K).
  precondition: gate(G) & key(K).
  effect: open(G).
}
"""


def _task(tmp_path, init: str):
    path = tmp_path / "task.va"
    path.write_text(DOMAIN + f"init {{ item(a). {init} }}\ngoal {{ inside(a). }}\n")
    return api.load(path)


def _unmet(task, depth=2) -> list[str]:
    result = check(task, task.domain.actions, task.problem.goal, depth)
    return sorted({show(a) for f in result.findings for a in f.unmet})


def test_an_achiever_blocked_where_another_reaches_the_goal_is_no_cause(tmp_path):
    """pass(a, T) lacks a ticket, but walk(a, g1) gets in: no static cause."""
    assert _unmet(_task(tmp_path, "gate(g1). has(a). open(g1).")) == []


def test_when_every_achiever_is_blocked_each_ones_atoms_are_the_cause(tmp_path):
    """No ticket and no gate: both ways in are blocked, at the first level already."""
    task = _task(tmp_path, "has(a).")
    assert _unmet(task) == _unmet(task, depth=1) == ["gate(?G)", "ticket(?T)"]


def test_a_second_level_block_counts_with_the_first_level_ones(tmp_path):
    """The gate is shut and no key opens it: walk is blocked one level down on key(?K),
    and pass lacks its ticket, so no way in is left and both are the cause. At the first
    level alone walk may get in, so nothing is reported; with a key, walk gets in."""
    task = _task(tmp_path, "gate(g1). has(a).")
    assert _unmet(task) == ["key(?K)", "ticket(?T)"]
    assert _unmet(task, depth=1) == []
    assert _unmet(_task(tmp_path, "gate(g1). has(a). key(k1).")) == []


SHUTTLE = """(define (domain shuttle)
  (:requirements :typing)
  (:types place vehicle)
  (:constants depot farm market - place)
  (:predicates (at ?v - vehicle ?p - place))
  (:action to-farm
    :parameters (?v - vehicle)
    :precondition (at ?v depot)
    :effect (and (not (at ?v depot)) (at ?v farm))))
"""

SHUTTLE_PROBLEM = """(define (problem go) (:domain shuttle)
  (:objects van - vehicle)
  (:init (at van depot))
  (:goal (at van market)))
"""


def test_a_literal_that_no_action_can_make_true_is_a_lack_of_action(tmp_path):
    """`at` has a producer, so its virtual actions are semi, but no action's effect can
    be at(van, market) (the one move there was never written): stage 3 says so, in the
    domain's own atom, instead of "every static precondition can be met"."""
    (tmp_path / "domain.pddl").write_text(SHUTTLE)
    (tmp_path / "problem.pddl").write_text(SHUTTLE_PROBLEM)
    e = api.explain(api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl"))
    assert (e.status, e.stage, e.confirmed) == ("lack_of_action", 3, True), e.text
    assert e.to_dict()["no_action_for"] == ["at(van,market)"]
    assert "no action makes at(van, market) true" in e.text


def test_the_static_finding_is_the_same_whatever_pythons_hash_seed():
    """The finding names the first grounding of the action that needs the atom; with the
    facts in a set that was a different one from run to run (hash seeds 1 and 2 gave
    openDoor(..., room4, room1) and openDoor(..., room1, room4) for Case 3)."""
    import os
    import subprocess
    import sys

    from .conftest import template

    d, p = template("rooms-case3")
    said = set()
    for seed in ("1", "2"):
        r = subprocess.run(
            [sys.executable, "-m", "va2pddl.cli", "explain", str(d), str(p), "--repairs", "0"],
            capture_output=True,
            text=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
        )
        line = next(ln for ln in r.stdout.splitlines() if "is needed for" in ln)
        said.add(line)
    assert len(said) == 1


JUMP = """
static { item(I). spot(S). link(A, B). free(S). }
dynamic { inside(I) : item(I). }
action {
  name: jump(I, A, B).
  precondition: item(I) & spot(A) & link(A, B) & free(B).
  effect: inside(I).
}
init { item(a). spot(s1). spot(s2). spot(s3). link(s1, s2). free(s3). }
goal { inside(a). }
"""


def test_atoms_that_each_hold_but_not_at_once_are_named_alone(tmp_path):
    """Each static atom of jump(a, ?A, ?B) has a fact (a link, a free spot), but no link
    ends at a free spot: the cause is link(?A, ?B) with free(?B), not also item(a), which
    holds, nor spot(?A), which any spot meets (a sokoban corner listed all nine of push's
    atoms, player(player-01) among them, as "do not hold")."""
    path = tmp_path / "task.va"
    path.write_text(JUMP)
    task = api.load(path)
    (finding,) = check(task, task.domain.actions, task.problem.goal).findings
    assert [show(a) for a in finding.unmet] == ["link(?A,?B)", "free(?B)"]
    assert finding.together
    e = api.explain(task)  # no ground jump exists: a lack of action, blocked by the two
    assert e.status == "lack_of_action", e.text
    assert "because link(?A, ?B) and free(?B) cannot hold at once" in e.text
    (told,) = e.to_dict()["static_findings"]
    assert told["unmet"] == ["link(?A,?B)", "free(?B)"] and told["together"], told
    # with a link to the free spot the two hold at once, and jump gets in
    path.write_text(JUMP.replace("free(s3).", "free(s3). link(s2, s3)."))
    assert not check(api.load(path), task.domain.actions, task.problem.goal).findings


def test_an_atom_that_no_fact_matches_is_named_without_the_others(tmp_path):
    """With no link at all, link(?A, ?B) alone is the cause: it does not hold."""
    path = tmp_path / "task.va"
    path.write_text(JUMP.replace("link(s1, s2). ", ""))
    task = api.load(path)
    (finding,) = check(task, task.domain.actions, task.problem.goal).findings
    assert [show(a) for a in finding.unmet] == ["link(?A,?B)"]
    assert not finding.together
    assert "because link(?A, ?B) does not hold" in api.explain(task).text


BLOCKED_DOMAIN = """(define (domain hop)
  (:requirements :negative-preconditions)
  (:predicates (link ?a ?b) (road ?a ?b) (blocked ?b) (at ?b))
  (:action hop
    :parameters (?a ?b)
    :precondition (and (at ?a) (link ?a ?b) (road ?a ?b) (not (blocked ?b)))
    :effect (and (at ?b) (not (at ?a)))))
"""

BLOCKED_PROBLEM = """(define (problem p) (:domain hop)
  (:objects s1 s2)
  (:init (at s1) (link s1 s2) (road s1 s2) (blocked s2))
  (:goal (at s2)))
"""


def test_atoms_that_hold_at_once_are_never_said_not_to(tmp_path):
    """hop(s1, s2)'s link and road hold, and a negated static atom, blocked(s2), switches
    it off: the cause is that blocked(s2) holds. Its positive static atoms do hold at
    once, so neither "cannot hold at once" (said once, for link(?a, s2) and road(?a, s2))
    nor "do not hold" (said after that) is claimed; the repair removes the fact."""
    (tmp_path / "domain.pddl").write_text(BLOCKED_DOMAIN)
    (tmp_path / "problem.pddl").write_text(BLOCKED_PROBLEM)
    task = api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    (finding,) = check(task, task.domain.actions, task.problem.goal).findings
    assert not finding.together and finding.unmet == ()
    assert [show(a) for a in finding.holding] == ["blocked(s2)"]
    e = api.explain(task)
    assert e.status == "static_unmet", e.text
    assert "cannot be done for any ?a because blocked(s2) holds, yet the goal" in e.text
    assert "do not hold" not in e.text and "cannot hold at once" not in e.text
    assert e.static_unmet == ("not blocked(s2)",)
    (told,) = e.to_dict()["static_findings"]
    assert told["holding"] == ["blocked(s2)"] and told["unmet"] == [] and not told["together"]
    assert told["achiever"] == "hop(?a,s2)" and told["needed"] == "at(s2)", told
    assert e.repairs[0].sentence().startswith("Remove blocked(s2) from the initial state")


def test_a_negated_equality_that_blocks_is_told_as_an_equality(tmp_path):
    """go(?a, s2) needs link(?a, s2) and ?a other than s2: the one link to s2 is a loop,
    so the equality PDDL's (not (= ?a ?b)) excludes is what blocks, shown as `s2=s2`
    and not as va2pddl's own `va_equal` predicate."""
    (tmp_path / "domain.pddl").write_text(
        BLOCKED_DOMAIN.replace("(road ?a ?b) (not (blocked ?b))", "(not (= ?a ?b))")
    )
    (tmp_path / "problem.pddl").write_text(
        BLOCKED_PROBLEM.replace("(link s1 s2) (road s1 s2) (blocked s2)", "(link s2 s2)")
    )
    task = api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    (finding,) = check(task, task.domain.actions, task.problem.goal).findings
    assert [show(a) for a in finding.holding] == ["s2=s2"] and finding.unmet == ()
    text = api.explain(task).text
    assert "because s2=s2 holds" in text and "va_equal" not in text


def test_a_disjunction_is_never_told_as_atoms_that_cannot_hold_at_once(tmp_path):
    """jump's precondition has two cases: link with free (each has a fact, not at once)
    or gate(?A) (no fact at all). Told as one list, "cannot hold at once" would say that
    gate has a fact: it is not claimed; one case alone keeps the claim (above)."""
    path = tmp_path / "task.va"
    path.write_text(
        JUMP.replace("static { ", "static { gate(S). ").replace(
            "link(A, B) & free(B).", "((link(A, B) & free(B)) | gate(A))."
        )
    )
    task = api.load(path)
    (finding,) = check(task, task.domain.actions, task.problem.goal).findings
    assert [show(a) for a in finding.unmet] == ["link(?A,?B)", "free(?B)", "gate(?A)"]
    assert not finding.together
    assert "cannot hold at once" not in api.explain(task).text


def test_past_the_binding_bound_only_negated_atoms_that_some_fact_matches_are_named(
    tmp_path, monkeypatch
):
    """hop(?a, s0) from any of six places, each blocked(?a): past the bound of bindings
    the check cannot see them all, and names the negated atoms that a fact matches,
    blocked(?a), never closed(?a), which has no fact (each binding is blocked by one of
    them, not by all)."""
    import va2pddl.static_check as sc

    (tmp_path / "domain.pddl").write_text(
        """(define (domain hop)
  (:requirements :negative-preconditions)
  (:predicates (link ?a ?b) (blocked ?b) (closed ?b) (at ?b))
  (:action hop :parameters (?a ?b)
    :precondition (and (link ?a ?b) (not (blocked ?a)) (not (closed ?a)))
    :effect (and (at ?b))))"""
    )
    places = [f"s{i}" for i in range(1, 7)]
    facts = " ".join(f"(link {p} s0) (blocked {p})" for p in places)
    (tmp_path / "problem.pddl").write_text(
        f"(define (problem p) (:domain hop) (:objects s0 {' '.join(places)})"
        f" (:init {facts}) (:goal (at s0)))"
    )
    task = api.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    (finding,) = check(task, task.domain.actions, task.problem.goal).findings
    assert [show(a) for a in finding.holding] == ["blocked(?a)"]  # more than MAX_HOLDING
    monkeypatch.setattr(sc, "CONFLICT_BINDINGS", 3)
    (finding,) = check(task, task.domain.actions, task.problem.goal).findings
    assert [show(a) for a in finding.holding] == ["blocked(?a)"], finding

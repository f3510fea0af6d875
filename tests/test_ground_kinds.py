"""Full or semi per ground atom (the fast mode's extension of Algorithm 1), against the
paper's rule per schema (the naive mode, or --schema-kinds), with the real planners."""

from __future__ import annotations

import pytest

from va2pddl import api
from va2pddl.ground_kinds import blocked_atoms, ground_kinds
from va2pddl.virtual import UNPRODUCED_PREFIX

from .conftest import TEMPLATES, load

ROADS = TEMPLATES / "pddl/roads"


def test_an_atom_no_ground_action_adds_gets_a_full_twin():
    """In the roads world drive adds at(?v, ?b) for vehicles only: the parcels' groundings
    of semi_e_at are full; the vans' stay semi."""
    task = api.load(ROADS / "domain_no_unload.pddl", ROADS / "problem.pddl")
    new, vset = ground_kinds(task, api.virtual(task))
    twin = vset.by_name["full_e_at"]
    assert twin.kind == "full" and twin.cost == vset.c * vset.n * vset.n
    facts = {str(f) for f in new.problem.init if f.pred.startswith(UNPRODUCED_PREFIX)}
    places = ("depot", "farm", "market")
    assert facts == {f"{UNPRODUCED_PREFIX}semi_e_at(crate1,{p})" for p in places}


def _van_to_market(tmp_path):
    """problem_no_way with the van itself to reach the market, where no road leads."""
    text = (ROADS / "problem_no_way.pddl").read_text()
    (tmp_path / "p.pddl").write_text(
        text.replace("(:goal (at crate1 market))", "(:goal (at van1 market))")
    )
    return api.load(ROADS / "domain.pddl", tmp_path / "p.pddl")


def test_a_goal_atom_whose_producers_static_facts_block_gets_a_full_twin(tmp_path):
    """No road leads into the market: drive(van1, ?a, market) has no grounding whose static
    preconditions are facts, so no ground action adds the goal at(van1, market) (the
    translator's grounding says the same). Atoms outside the goal keep the test by kinds:
    at(crate1, market) has unload, whose static preconditions are types."""
    task = _van_to_market(tmp_path)
    new, _vset = ground_kinds(task, api.virtual(task))
    facts = {str(f) for f in new.problem.init if f.pred.startswith(UNPRODUCED_PREFIX)}
    assert facts == {f"{UNPRODUCED_PREFIX}semi_e_at(van1,market)"}


def test_a_goal_atom_no_ground_action_adds_is_a_lack_of_action_with_its_static_block(tmp_path):
    """Per ground atom (the fast mode), the goal is a lack of action, and the static fact
    that blocks drive there is named with it, as the paper's stage 3 names it per schema;
    both fixes are offered."""
    task = _van_to_market(tmp_path)
    e = api.explain(task, ground_kinds=False)
    assert e.status == "static_unmet" and e.static_unmet == ("road(?a,market)",)
    e = api.explain(task)
    assert e.status == "lack_of_action" and e.static_unmet == ("road(?a,market)",)
    assert [s.atom for s in e.virtual_steps] == ["at(van1,market)"]
    assert "no action makes at(van1, market) true" in e.text
    assert "drive(van1, ?a, market) cannot be done for any ?a because road(?a, market)" in e.text
    assert any(c.literal.pred == "road" for r in e.repairs for c in r.changes)


def test_an_atom_that_static_facts_block_for_its_kind_is_blocked():
    """No road leads into the market: at(van1, market) is added by drive for vans, yet by
    no grounding whose static preconditions are facts. The crate's atoms are not blocked
    (unload's static preconditions are types), nor the van's at the farm (a road leads
    there from the market)."""
    task = api.load(ROADS / "domain.pddl", ROADS / "problem_no_way.pddl")
    new, vset = ground_kinds(task, api.virtual(task))
    assert {str(a) for a in blocked_atoms(new, vset)} == {"at(van1,market)"}


def test_past_its_join_budget_a_goal_atom_is_admitted_by_kinds(monkeypatch, tmp_path):
    """A join that takes more than JOIN_STEPS falls back to the test by kinds, which
    over-approximates: the road's block is not seen, and nothing is called unproduced."""
    monkeypatch.setattr("va2pddl.ground_kinds.JOIN_STEPS", 0)
    task = _van_to_market(tmp_path)
    assert ground_kinds(task, api.virtual(task))[0] == task


def test_value_constants_do_not_split_a_schema():
    """putdown adds handStatus(G, empty), openDoor doorStatus(D, opened): constants are
    values, not kinds, so the rooms world keeps the paper's classification unchanged."""
    task = load("rooms-case2")
    vset = api.virtual(task)
    assert ground_kinds(task, vset) == (task, vset)


def test_the_papers_counts_hold_per_schema():
    vset = api.virtual(load("rooms-case2"))
    assert (len(vset.semi), len(vset.full)) == (10, 0)


@pytest.mark.parametrize(
    "kw, status",
    [
        ({}, "lack_of_action"),
        ({"ground_kinds": False}, "lack_of_action"),
        ({"mode": "naive"}, "static_unmet"),
    ],
    ids=["fast", "schema-kinds", "naive"],
)
def test_an_action_missing_for_one_kind_of_object(kw, status):
    """No action unloads: `at` is still added, by drive, for vans only. Per ground atom, no
    action makes at(crate1, market) true; per schema, the paper's rule makes at's virtual
    actions semi and stage 3 ends on a type that crate1 lacks. In the fast mode the fact
    search then proves that no one static fact gives a plan, so stage 3's blocked literal
    is a lack of action too (orchestrate/facts.blocked_lack); the paper's mode keeps Table
    6's verdict."""
    e = api.explain(api.load(ROADS / "domain_no_unload.pddl", ROADS / "problem.pddl"), **kw)
    assert e.status == status
    if not kw:
        assert [str(s) for s in e.virtual_steps] == ["full_e_at(crate1, market)"]
    else:
        assert e.stage == 3 and e.static_unmet == ("vehicle(crate1)",)
    if status == "lack_of_action":
        assert "no action makes at(crate1, market) true" in e.text

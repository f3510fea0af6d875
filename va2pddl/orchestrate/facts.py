"""After the stages: which static fact, added to the initial state, gives the task a plan
(beyond the paper; README, "A missing static fact").

The candidates are missing_facts.near_misses: static atoms that are the only static
precondition some grounding of an action lacks; and the twins that the initial facts
lack (peers.missing_twins), which a bound may have cut from them. A call lets a plan add
one of them (`virtual.at_most_one`). Its plan is validated, and without its fact step it
is a plan of the task with that fact added; since stage 0 proved that the task has no
plan, no fewer facts do. Once one gives a plan, up to ALTERNATIVES more calls look for
others among the same candidates (_with_others), since the task alone may not tell which
one it lacks. A timeout claims nothing, and nor does one call's "no plan" alone. Where
every call ends in a proof of no plan and no bound left candidates out, no one candidate
gives a plan: the report says so, a static verdict may become a lack of action
(blocked_lack), and the repair search skips those facts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from ..defaults import FACTS_MAX_SECONDS, FACTS_SCALE, FACTS_SECONDS
from ..dsl.syntax import Atom, Const, Not, atom_of, atoms_of
from ..engines import Outcome
from ..left_out import left_out
from ..missing_facts import (
    added_facts,
    candidate_predicates,
    near_misses,
    negated_predicates,
    with_fact_actions,
    with_start_facts,
    without_facts,
)
from ..peers import meets_requirement, mirrored, missing_facts, missing_twins, odd, second_value
from ..static_check import instance_of, shown
from ..virtual import at_most_one, produced
from .calls import Caller
from .run import Missing, Run

ONE = " [one static fact added]"
NAMED = " [one unmet static fact added]"
ODD = " [one static fact added, that peers have]"
TWIN = " [one unmet static fact added, the twin of a fact]"
TWIN_ANY = " [one static fact added, the twin of a fact]"
START = " [one initial fact added, that peers have]"
START_ONE = " [one initial fact added, that a peer has]"
START_LEFT = " [one initial fact added, of a predicate that has none]"
START_NEEDED = " [one initial fact added, that the goal list needs]"
ODD_NAMED = " [one unmet static fact added, that peers have]"
#: how a call for one more fact, among the candidates of the call that found one, is tagged
OTHER = " [another of them]"
#: the more facts looked for, once one of a call's candidates gives a plan
ALTERNATIVES = 2


@dataclass(frozen=True)
class Search:
    """What the search found: the fact, if a call found one; a note for the report where
    it ended without an answer; and, where every call ended in a proof of no plan and no
    bound left candidates out, how many candidates were proved to give no plan (else 0)."""

    missing: Missing | None = None
    note: str = ""
    ruled_out: int = 0
    planner: str = ""  # the planner of the last call
    futile: frozenset[Atom] = frozenset()  # the candidates proved, each alone, to give none


def with_missing(c: Caller, out: Run) -> Run:
    """The run with the fact whose addition gives a plan, where a call found one: beyond
    the paper, once stage 0 proved no plan, and not on a large task (SHARE_ATOMS). First a
    static fact (_with_static), after any verdict but a lack of action that no static fact
    blocks and no action schema's effect could fill (_some_schema_makes); where none is
    found, an initial fact of a dynamic predicate (missing_start). Where the stages named
    no static atom, the initial facts come before the broadest tier of static facts (any
    near miss, tied to nothing the cause names: missing_fact's `before_broad`). Where
    stage 3 found the achievers of a subgoal blocked and the calls prove that no one
    candidate fact gives a plan, the verdict becomes a lack of action (blocked_lack)."""
    if c.large:
        return out  # its translation alone takes longer than the calls' bound
    unfillable = (
        out.verdict == "lack_of_action" and not out.findings and not _some_schema_makes(c, out)
    )  # no action has the effect: a static fact would not give it one
    lits = _cause_literals(c, out)
    # what a plan one level up needs, where stage 3 found its achievers blocked
    needed = out.goal_list[-1] if out.verdict == "static_unmet" and out.goal_list[1:] else ()
    start: list[Search] = []  # the search for an initial fact, once made

    def initial() -> bool:
        start.append(missing_start(c, lits, needed))
        return start[-1].missing is not None

    if not unfillable:  # an unexplained run becomes static_unmet with a static fact only
        out = _with_static(c, out, initial if out.verdict != "unexplained" else None)
    if out.missing is None and not start and _time_left(c):
        initial()
    if start and start[-1].futile:
        out = replace(out, futile=out.futile | start[-1].futile)
    if out.missing is not None or not start or start[-1].missing is None:
        return out
    return replace(out, missing=start[-1].missing)


def _cause_literals(c: Caller, out: Run) -> list[Atom | Not]:
    """The literals of the run's virtual steps, ring and subgoals (not the task's goal)."""
    steps = c.virtual.literals(out.plan or ()).values()
    ring = [x for g in out.ring or () for x in g]
    return [*steps, *ring, *(x for sub in out.goal_list[1:] for x in sub)]


def _time_left(c: Caller) -> bool:
    left = c.total_left()
    return left is None or left > 0  # else the run's time is spent: no call would be made


def missing_start(
    c: Caller, lits: list[Atom | Not] | tuple = (), needed: tuple[Atom | Not, ...] = ()
) -> Search:
    """The initial fact of a dynamic predicate that gives the task a plan, if a call finds
    one. First, where a true literal of `lits` (the cause's) is of a predicate that no
    initial fact has, the facts that the atoms added beside it ground (left_out.py:
    visitall's robot nowhere, and `visited(loc-x1-y1)` gives `at-robot(loc-x1-y1)`).
    Then the facts that objects' peers have at the start and they lack, those of the
    objects that `lits` name first (peers.py: an
    airport segment neither occupied nor not_occupied, where every other segment is one
    of them); where that call ends without a plan, one more with the facts that a single
    peer has too (barman's left hand neither empty nor holding, where the right one is
    empty). Last, where those give none, the atoms of `needed` (the subgoal whose
    achievers stage 3 found blocked on static facts) that are false at the start:
    freecell without `on(C2, SA)` has every move that puts C2 on SA blocked by the false
    `canstack(C2, SA)`, and the plan one level up needs `on(C2, SA)` itself. Each is one
    call in which a plan may add one of them before its first step
    (missing_facts.with_start_facts). A plan is validated; a call without one claims
    nothing (beyond the paper; README, "A missing initial fact")."""
    assert c.task.problem is not None
    dynamic = {p.name for p in c.task.domain.predicates if not p.static}
    wanted = {a for g in c.task.problem.goal for a, positive in atoms_of(g) if positive}
    init = set(c.task.problem.init)

    # a goal atom is what the task asks for, not a fact it lacks; nor is a second floor
    # for a lift that is at one (peers.second_value), or a floor it cannot reach (its
    # predicate's static requirement: peers.meets_requirement)
    def keep(a: Atom) -> bool:
        return a not in wanted and not second_value(c.task, a) and meets_requirement(c.task, a)

    def left() -> tuple[Atom, ...]:
        return tuple(a for a in left_out(c.task, list(lits)) if a.pred in dynamic and keep(a))

    # the objects that the cause names first, so that the bound on the facts proposed
    # (peers.MAX_FACTS) cuts the others
    named = [t.name for x in lits for t in atom_of(x).args if isinstance(t, Const)]
    objects = list(dict.fromkeys([*named, *c.task.objects]))

    def peers_have(least: int) -> Callable[[], tuple[Atom, ...]]:
        return lambda: tuple(missing_facts(c.task, objects, dynamic, least, keep))

    def needs() -> tuple[Atom, ...]:
        atoms = (x for x in needed if isinstance(x, Atom) and x.is_ground)
        return tuple(a for a in atoms if a.pred in dynamic and a not in init and keep(a))

    tried: set[Atom] = set()
    proved: set[Atom] = set()  # each, added alone, gives no plan
    o = None
    for candidates, tag, what in (
        (left, START_LEFT, "of a predicate that has none"),
        (peers_have(2), START, "that peers have"),
        (peers_have(1), START_ONE, "that peers have"),
        (needs, START_NEEDED, "that the goal list needs"),
    ):
        if o is not None and not _time_left(c):
            break
        atoms = candidates()
        if not atoms or set(atoms) <= tried:
            continue
        c.progress(f"a missing initial fact: {len(atoms)} {what}, added, give a plan?")
        o = _call(c, atoms, tag, with_start_facts)
        facts = added_facts(o.plan or ()) if o.status == "solved" else ()
        if len(facts) == 1:
            found = Missing(facts[0], o.planner, static=False, plans=(without_facts(o.plan or ()),))
            found, more = _with_others(c, found, atoms, tag, with_start_facts)
            return Search(found, planner=o.planner, futile=frozenset(proved | more))
        tried |= set(atoms)
        proved |= set(atoms) if o.status == "unsolvable" else set()
    return Search(planner=o.planner if o is not None else "", futile=frozenset(proved))


def _with_others(
    c: Caller, found: Missing, atoms: tuple[Atom, ...], tag: str, build
) -> tuple[Missing, frozenset[Atom]]:
    """`found` with up to ALTERNATIVES more of `atoms` that, each added alone, give a plan
    (each one call without the facts found before: barman's `dispenses(dispenser1,
    ingredient2)`, then `dispenser2` and `dispenser3`, where the task alone cannot tell
    which dispenser it lacks), and the number of those left that a call proved to give
    none (returned too, for the repair search to skip). A call that ends with neither adds
    nothing and claims nothing."""
    others: list[Atom] = []
    plans = list(found.plans)
    rest = [a for a in atoms if a != found.fact]
    while rest and len(others) < ALTERNATIVES and _time_left(c):
        o = _call(c, tuple(rest), tag + OTHER, build)
        if o.status == "unsolvable":
            more = replace(found, others=tuple(others), others_ruled_out=len(rest))
            return replace(more, plans=tuple(plans)), frozenset(rest)
        facts = added_facts(o.plan or ()) if o.status == "solved" else ()
        if len(facts) != 1:
            break
        others.append(facts[0])
        plans.append(without_facts(o.plan or ()))
        rest.remove(facts[0])
    return replace(found, others=tuple(others), plans=tuple(plans)), frozenset()


def _with_static(c: Caller, out: Run, before_broad: Callable[[], bool] | None = None) -> Run:
    """with_missing's search for a static fact (`before_broad`: see missing_fact)."""
    if not _time_left(c):
        return out
    c.progress("a missing static fact: which one, added, gives a plan")
    named = tuple(a for f in out.findings for a in f.unmet)
    found = missing_fact(c, named, before_broad)
    notes = out.notes + ((found.note,) if found.note else ())
    out = replace(out, ruled_out=found.ruled_out, futile=found.futile)
    if found.missing is not None and out.verdict == "unexplained":
        # the stages named no cause, but a validated plan shows one
        said = f"the stages ended without a cause ({out.reason}); a missing static fact is one"
        return replace(
            out,
            verdict="static_unmet",
            stage=3,
            why=None,
            reason="",
            confirmed=True,
            missing=found.missing,
            notes=notes + (said,),
        )
    if found.ruled_out and out.verdict == "static_unmet":
        lack = blocked_lack(c, replace(out, notes=notes), found)
        if lack.verdict == "lack_of_action":
            return lack
    if found.ruled_out:
        notes += (proof(found),)
    return replace(out, missing=found.missing, notes=notes)


def _some_schema_makes(c: Caller, out: Run) -> bool:
    """Whether an action schema has the literal of some virtual step of the plan among its
    effects: the lack is one of the ground actions (none reaches that atom), and a static
    fact may open another way to the goal (woodworking without `is-smooth(smooth)`: no
    action smooths board b1, but the fact lets a part be varnished where it is smooth)."""
    made = produced(c.task.domain)
    return any(
        (atom_of(lit).pred, isinstance(lit, Atom)) in made
        for lit in c.virtual.literals(out.plan or ()).values()
    )


def proof(found: Search) -> str:
    """What the calls proved, where each ended in a proof for every candidate."""
    return (
        f"no one of the {found.ruled_out} static facts that a grounding of an action lacks "
        f"alone gives a plan (proved by {found.planner})"
    )


def blocked_lack(c: Caller, out: Run, found: Search) -> Run:
    """Stage 3 found every achiever of a literal of the last subgoal blocked by static
    facts, and the fact calls proved that adding any one of the candidates gives no plan:
    then no action that the task's facts allow makes that literal, and adding one fact is
    no way to it either. It is reported as a lack of action, with the blocked achievers
    (beyond the paper, whose Table 6 stops at the unmet static atoms; elevators without
    `move-down-slow`: only `move-up-slow` puts a slow lift on n0, and no floor is below
    n0). The literals are those of the last subgoal: each whose achievers are blocked
    themselves, or, where the subgoal is one literal, it when its achievers need what
    static facts block one level down (a precondition that holds nowhere and that no
    action can make: elevators p03's slow lift must come down to n4 from above, and its
    only way up starts below n4, where it does not serve). Where there are none, the run
    is as it was."""
    assert c.task.problem is not None
    last = out.goal_list[-1] if out.goal_list else c.task.problem.goal
    blocked = {f.needed for f in out.findings if f.needed_by is None and not f.virtual}
    lits: tuple[Atom | Not, ...] = tuple(g for g in last if shown(g) in blocked)
    if not lits and len(last) == 1 and any(f.needed_by for f in out.findings):
        lits = last  # stage 3 names only what blocks this one literal's ways
    if not lits:
        return out
    said = (
        f"{proof(found)}: the static facts block every action that has the effect, or what "
        "it needs, so no action makes it"
    )
    return replace(out, verdict="lack_of_action", no_action=lits, notes=out.notes + (said,))


def missing_fact(
    c: Caller, named: tuple[Atom, ...] = (), before_broad: Callable[[], bool] | None = None
) -> Search:
    """The static fact that gives the task a plan, if a call found one (see Search). The
    candidates that match an unmet static atom the stages `named` are tried first: where
    one of them does it, it is the one reported (the paper's Case 3 names isCard(key14),
    and keyDoor(key12, door14) would do as well). Among them, first those that are the
    twin of a fact (peers.mirrored: sokoban's missing move up beside the move down, not a
    move that skips a cell); then the twins that the facts lack and that match a named
    atom (peers.missing_twins: a bound cut sokoban's `MOVE-DIR(pos-2-4, pos-2-3, dir-up)`
    from the near misses, and the matching ones gave a move that skips a cell); then
    those that put an object where its peers stand and it does not (peers.odd: freecell's
    `value(diamond0, N0)`, where the 507 matching ones took the call past its bound).
    Then the twins among all, then the twins that the facts lack and the near misses do
    not hold, then those that peers have (grid's `place(node0-2)`, where every other node
    is a place, before a lock of another shape); the others only where those are proved
    not to. Where no atom is `named`, `before_broad` (the search for an initial fact) is
    made before those others, and where it finds a fact, the search ends with none: the
    others are tied to nothing the cause names (sokoban without `clear(pos-4-3)` was told
    a move that skips a cell, found among 298)."""
    found = near_misses(c.task)
    # the twins that the facts lack, near misses or not: where a bound cut the near misses
    # (sokoban's move-dir relates all of move's parameters), the removed one may be here
    readable = candidate_predicates(c.task) - negated_predicates(c.task.domain.actions)
    lacking = missing_twins(c.task, readable)
    if not found.atoms and not lacking:
        return Search()
    cut = " (some actions' candidates left out: past a bound)" if found.cut else ""
    c.progress(
        f"  {len(found.atoms)} static atoms are each the one an action's grounding lacks{cut}"
        + (f"; {len(lacking)} twins of facts are no facts" if lacking else "")
    )
    first = tuple(a for a in found.atoms if any(instance_of(x, a) for x in named))
    one: Outcome | None = None
    gave: tuple[tuple[Atom, ...], str] = ((), "")  # the candidates and tag of a plan's call
    tried: set[Atom] = set()
    twins = mirrored(c.task, found.atoms)
    peers_have = odd(c.task, found.atoms)
    # each tier's near misses are among the last tier's; the twins that the facts lack
    # (near misses none of them) are apart: their call ends the search only with a plan
    named_lacking = tuple(
        a for a in lacking if a not in twins and any(instance_of(x, a) for x in named)
    )
    tiers = (
        (tuple(a for a in twins if a in first), TWIN, True),
        (named_lacking, TWIN, False),
        (tuple(a for a in peers_have if a in first), ODD_NAMED, True),
        (first, NAMED, True),
        (twins, TWIN_ANY, True),
        (tuple(a for a in lacking if a not in twins), TWIN_ANY, False),
        (peers_have, ODD, True),
        (found.atoms, ONE, True),
    )
    proved: set[Atom] = set()  # each, added alone, gives no plan
    for atoms, tag, nested in tiers:
        if not atoms or set(atoms) <= tried:
            continue
        if tag == ONE and not named and before_broad is not None and before_broad():
            return Search(planner=one.planner if one else "", futile=frozenset(proved))
        o = _call(c, atoms, tag)
        tried |= set(atoms)
        proved |= set(atoms) if o.status == "unsolvable" else set()
        if nested or one is None or o.status == "solved":
            one = o
            gave = (atoms, tag)
        if o.status == "solved" or (nested and o.status != "unsolvable"):
            break  # a plan, or a try that ran out: one with more candidates fares no better
    assert one is not None  # the near misses, or else the lacking twins, are some tier's
    if one.status == "solved":
        (fact,) = added_facts(one.plan or ())
        alone = tuple(dict.fromkeys(a for a in named if a in proved))
        plan = without_facts(one.plan or ())
        missing = Missing(fact, one.planner, not_alone=alone, plans=(plan,))
        missing, more = _with_others(c, missing, *gave, with_fact_actions)
        return Search(missing, planner=one.planner, futile=frozenset(proved | more))
    if one.status == "unsolvable":  # each call a proof, and together they tried them all
        ruled = 0 if found.cut else len(found.atoms)
        return Search(ruled_out=ruled, planner=one.planner, futile=frozenset(proved))
    why = f" ({one.reason})" if one.reason else ""
    note = f"the search for a missing static fact ended {one.status}{why}: none is named"
    return Search(note=note, planner=one.planner, futile=frozenset(proved))


def _call(c: Caller, atoms: tuple[Atom, ...], tag: str, build=with_fact_actions) -> Outcome:
    """A call for the task's goal with the normal actions and one of `atoms` that a plan
    may add: at any time (with_fact_actions, static facts) or before its first step
    (with_start_facts)."""
    assert c.task.problem is not None
    task, actions = build(c.task, atoms, c.virtual.c * c.virtual.n)
    normal = len(c.task.domain.actions)
    task, one = at_most_one(task, actions[normal:])
    goal = c.task.problem.goal
    return c.call(3, goal, task, actions[:normal] + one, "facts", tag, within=facts_within(c))


def facts_within(c: Caller) -> float:
    """The seconds a fact call may take: FACTS_SECONDS, or FACTS_SCALE times the run's
    longest stage-0 proof of no plan where that is longer, up to FACTS_MAX_SECONDS."""
    proofs = [
        x.seconds
        for x in c.calls
        if x.stage == 0 and x.purpose == "stage" and x.status == "unsolvable"
    ]
    scaled = min(FACTS_SCALE * max(proofs, default=0.0), FACTS_MAX_SECONDS)
    return max(FACTS_SECONDS, scaled)

"""candidates(run, task, vset) -> the changes that might make the task solvable, best first.

Each candidate is a tuple of Changes, meant to answer every cause of the run at once (the
facts of va2pddl/peers.py and the fallbacks answer one); none is a repair until a planner has
found a plan with it (search.py). Where they come from:
- a lack of action (a full virtual step, or stage 3's `no_action_for`), for each predicate
  and polarity: the literal as an effect of an action that only deletes (schema.idle),
  then of an action that deletes more atoms of its
  predicate than it adds (schema.unbalanced: a move that arrives nowhere), an action that
  undoes one making the opposite literal, the literal as an effect of any other action
  whose parameters can carry its arguments (then with one new
  parameter where none can; schema.py), or the facts set in the initial state, where one
  time is enough (never a goal literal: that no action makes it is the cause);
- a layout problem without a lack: a true literal of the layout or a subgoal of the goal
  list as an effect of an action that only deletes, alone;
- a layout problem: initial facts among the atoms of the semi steps, the ring and the
  subgoal reached alone, in sets of growing size (Goebelbecker et al.'s excuses), a goal
  literal last (a fact left out that the goal states as holding already; search.py
  keeps no plan of no steps);
- a static precondition unmet: for atoms that cannot hold at once, first each one that a
  binding of the others grounds; then its static facts added, a variable in them filled
  with the objects that fit;
- any cause: where the initial state holds no atom of a predicate that a cause needs
  true, the facts that the atoms added beside it ground (left_out.py: a robot nowhere is
  put where `visited` says it was); initial facts that an object the explanation names
  lacks where its peers have them (va2pddl/peers.py: a node that is no `place`, a truck
  that is nowhere);
- the static fact whose addition gave a plan after the verdict (orchestrate/facts.py).
Fallbacks, tried after the main candidates while fewer than the wanted repairs are found
(search.py): where a static precondition is
unmet, an action that undoes one making the opposite of a literal out of reach (the
subgoal, and its achievers' needs); for each predicate that a layout or the literals out
of reach need true, the deleted atom that an unbalanced action leaves unpaired, put back
with another of its terms (schema.unbalanced); for each such predicate, the atom that
every other action deleting one of its atoms adds over the same term, given to an action
that deletes one and adds none (schema.partnered: barman's fill-shot deletes a shot's
`empty` and fills it with nothing); an unmet static fact as an effect; an action whose
only effect is a missing literal (the virtual action made a normal one; where a lack of
action has blocked achievers, one that makes a blocking static atom comes first, before
the facts as effects); a goal atom of the goal subset dropped. Where calls proved that no
one static fact gives a plan (Run.ruled_out), no single static fact of a predicate that
the proof covers is a candidate (missing_facts.covered); nor is a fact that a call proved,
added alone, to give no plan (Run.futile).
The rank: fewest elements changed; at equal size an action or effect before a fact, and
an action whose step in the plan already binds the atom's arguments first; the initial
facts of every lack at once are moved up to the third place (LACK_FACTS_AT).
"""

from __future__ import annotations

from itertools import combinations, islice, product

from ..dsl.syntax import Atom, Const, Not, Var, atom_of
from ..left_out import left_out
from ..missing_facts import covered, omitting
from ..model import FULL, SEMI, Task, facts_by_predicate
from ..orchestrate import Run
from ..peers import mirrored, missing_facts, odd
from ..static_check import Finding, fill, static_join
from ..virtual import VirtualSet
from .changes import ADD_ACTION, ADD_EFFECT, ADD_FACT, REMOVE_FACT, REMOVE_GOAL, Change
from .schema import (
    effects,
    fits,
    idle,
    new_action,
    param_kinds,
    partnered,
    roles,
    unbalanced,
    undoing,
)

Literal = Atom | Not
Candidate = tuple[Change, ...]

#: the largest set of initial facts a layout repair tries, and the most combinations kept
MAX_LAYOUT_FACTS = 3
MAX_COMBINATIONS = 200
#: the groundings of a finding's variables tried at most
MAX_GROUNDINGS = 50
#: the effects of actions that only delete tried for one literal of a layout, at most
IDLE_EFFECTS = 2
#: the place in the rank, at the latest, of the initial facts of every lack at once
LACK_FACTS_AT = 2
_ORDER = {ADD_EFFECT: 0, ADD_ACTION: 0, ADD_FACT: 1, REMOVE_FACT: 1, REMOVE_GOAL: 2}


def candidates(run: Run, task: Task, vset: VirtualSet) -> list[Candidate]:
    """Every candidate for the run's causes, in rank order: the main ones, then the
    fallbacks (tiers())."""
    main, rest = tiers(run, task, vset)
    return main + rest


def tiers(run: Run, task: Task, vset: VirtualSet) -> tuple[list[Candidate], list[Candidate]]:
    """The main candidates, and the fallbacks that the search tries after them, while
    fewer than the wanted repairs are found (see the module's docstring)."""
    assert task.problem is not None
    steps = run.plan or ()
    lits = vset.literals(steps)
    lacking = [lits[s] for s in steps if _kind(vset, s) == FULL] + list(run.no_action)
    layout = [lits[s] for s in steps if _kind(vset, s) == SEMI]
    for g in (*(run.ring or ()), *([run.reached_alone] if run.reached_alone else ())):
        layout += list(g)
    init, goal = set(task.problem.init), set(task.problem.goal)
    groups: list[list[Candidate]] = [
        _lack_options(task, steps, group, init, goal) for group in _grouped(lacking)
    ]
    statics: list[Candidate] = []
    instead: list[Candidate] = []  # the static facts that would let an action do a full step
    if run.findings and lacking:
        instead = _static_options(run, task, init)
    elif run.verdict == "static_unmet" or run.findings:
        statics = _static_options(run, task, init)
        if statics:
            groups.append(statics)
    out = (_combined(groups) if groups else []) + instead
    facts = _init_changes(layout, init, goal, goal_last=True)
    if facts:
        sets = [c for k in range(1, MAX_LAYOUT_FACTS + 1) for c in combinations(facts, k)]
        base = out or [()]
        out = out + [b + s for s in sets[:MAX_COMBINATIONS] for b in base][:MAX_COMBINATIONS]
    if not lacking:  # alone, not combined with the facts: each answers the layout by itself
        subgoals = [g for sub in (run.goal_list or ())[1:] for g in sub]  # not the task's goal
        out += _idle_options(task, steps, [*layout, *subgoals])
    lost = missing_facts(task, _cause_objects(run, lits))
    out += [(c,) for c in _init_changes(list(lost), init, goal, goal_last=True)]
    # a predicate of which the initial state holds nothing: the groundings that the atoms
    # added beside it give, before the layout's own atoms (left_out.py)
    out = [(Change(ADD_FACT, "init", x),) for x in left_out(task, [*lacking, *layout])] + out
    main = _lack_facts_early(list(dict.fromkeys(_ranked(out))), lacking, init, goal)
    if run.missing is not None:
        # a plan with it was found already (orchestrate/facts.py): it is checked first, not
        # ranked as a fact behind every effect of its size (tidybot without a goal place
        # of an object named it, and eight effects of a lack took the calls before it)
        found = (run.missing.fact, *run.missing.others)
        known: list[Candidate] = [(Change(ADD_FACT, "init", x),) for x in found]
        main = [*known, *(c for c in main if c not in known)]
    reach = _out_of_reach(run, task)
    rest: list[Candidate] = [(c,) for lit in reach for c in undoing(task, lit)]
    # a lack of action has them among its main candidates already, bound to its atoms
    made_true = [atom_of(x).pred for x in [*layout, *reach] if isinstance(x, Atom)]
    rest += [(c,) for p in dict.fromkeys(made_true) for c in unbalanced(task, p)]
    # the atom that the other actions add beside such a delete (schema.partnered)
    rest += [(c,) for p in dict.fromkeys(made_true) for c in partnered(task, p)]
    # the static atoms that block the achievers, as effects and as new actions' effects.
    # Where a lack of action has blocked achievers, an action that makes such an atom
    # lets the actions with the effect do it (grid without move: `at-robot` is static):
    # its new actions come first, and one whose only effect is the lacking literal last
    blocked = statics or instead
    singles = [cand[0].literal for cand in blocked if len(cand) == 1]
    made = {(atom_of(x).pred, isinstance(x, Atom)) for x in [*lacking, *singles]}
    first, last = (singles, lacking) if instead else ([], [*lacking, *singles])
    rest += [(c,) for lit in dict.fromkeys(first) for c in new_action(task, lit, made)]
    rest += _static_effects(task, steps, blocked)
    rest += [(c,) for lit in dict.fromkeys(last) for c in new_action(task, lit, made)]
    if len(task.problem.goal) > 1:  # dropping the only goal would leave nothing to reach
        rest += [(Change(REMOVE_GOAL, "goal", g),) for g in run.goal_subset or ()]
    rest = [c for c in dict.fromkeys(rest) if c not in main]
    if run.futile:  # calls proved that each of these facts, added alone, gives no plan
        main, rest = ([c for c in x if not _futile(c, run.futile)] for x in (main, rest))
    if run.ruled_out:  # calls proved that no one static fact gives a plan (facts.py)
        futile = covered(task)
        main, rest = ([c for c in x if not _one_fact_of(c, futile)] for x in (main, rest))
    return main, rest


def one_fact(c: Candidate) -> Atom | None:
    """The fact of a candidate that adds one fact to the initial state and does nothing
    else; None for any other candidate."""
    if len(c) != 1 or c[0].kind != ADD_FACT or not isinstance(c[0].literal, Atom):
        return None
    return c[0].literal


def _futile(c: Candidate, facts: frozenset) -> bool:
    return one_fact(c) in facts


def _one_fact_of(c: Candidate, preds: frozenset[str]) -> bool:
    fact = one_fact(c)
    return fact is not None and fact.pred in preds


def _out_of_reach(run: Run, task: Task) -> list[Literal]:
    """A static precondition unmet: the dynamic literals that stage 3 found out of reach
    (the last subgoal, and what its achievers need one level down), one per predicate and
    polarity. Their achievers may be blocked on static facts only because an action that
    could reach them from elsewhere is missing: elevators without `move-down-slow` reach
    `lift-at(slow1-0, n4)` only from below, where `reachable-floor` is false."""
    if run.verdict != "static_unmet":
        return []
    dynamic = {p.name for p in task.domain.dynamic}
    last = run.goal_list[-1] if run.goal_list else ()
    kinds = [(atom_of(x).pred, isinstance(x, Atom)) for x in last]
    # a finding keeps its literal as text: `not p(a,?b)` (static_check.show)
    needs = [f.needed for f in run.findings if not f.virtual]
    kinds += [(t.removeprefix("not ").split("(")[0], not t.startswith("not ")) for t in needs]
    # `undoing` reads only the predicate and the polarity
    wanted = [(p, pos) for p, pos in dict.fromkeys(kinds) if p in dynamic]
    return [Atom(p, ()) if pos else Not(Atom(p, ())) for p, pos in wanted]


def _kind(vset: VirtualSet, step) -> str | None:
    v = vset.by_name.get(step.action)
    return None if v is None else v.kind


def _grouped(lits: list[Literal]) -> list[list[Literal]]:
    """The literals by predicate and polarity, each once, in plan order."""
    groups: dict[tuple[str, bool], list[Literal]] = {}
    for lit in dict.fromkeys(lits):
        atom = atom_of(lit)
        groups.setdefault((atom.pred, isinstance(lit, Atom)), []).append(lit)
    return list(groups.values())


def _lack_facts_early(
    main: list[Candidate], lacking: list[Literal], init: set[Atom], goal
) -> list[Candidate]:
    """The initial facts of every lack of action at once, moved up to the place
    LACK_FACTS_AT of the main candidates (or put there, where the combinations' bound
    left them out). Ranked by size, they come after every effect and new action of a
    lack, and a fact that the task left out (grid without locked(node2-3), where
    seven effects on other actions rank first) was never checked within the calls'
    bound; one check tells whether the literals at the start are enough."""
    facts = tuple(_init_changes(lacking, init, goal))
    if not facts:
        return main
    at = next((i for i, c in enumerate(main) if set(c) == set(facts)), None)
    if at is not None and at <= LACK_FACTS_AT:
        return main  # early enough already
    rest = [c for i, c in enumerate(main) if i != at]
    return rest[:LACK_FACTS_AT] + [main[at] if at is not None else facts] + rest[LACK_FACTS_AT:]


def _init_changes(
    lits: list[Literal], init: set[Atom], goal, goal_last: bool = False
) -> list[Change]:
    """The initial-state edits that make each literal hold at the start, where it does not;
    a goal literal's only with `goal_last`, after the others."""
    out: list[Change] = []
    last: list[Change] = []
    for lit in dict.fromkeys(lits):
        if lit in goal and not goal_last:
            continue
        to = last if lit in goal else out
        if isinstance(lit, Not) and lit.atom in init:
            to.append(Change(REMOVE_FACT, "init", lit.atom))
        elif isinstance(lit, Atom) and lit not in init:
            to.append(Change(ADD_FACT, "init", lit))
    return out + last


def _lack_options(
    task: Task, steps, group: list[Literal], init: set[Atom], goal
) -> list[Candidate]:
    """For one predicate and polarity that no action makes so: effects and undoing
    actions, then facts."""
    lit = group[0]
    moves = {c.where for c in unbalanced(task, atom_of(lit).pred)} if isinstance(lit, Atom) else ()
    made = effects(task, steps, lit)
    lazy = idle(task)  # an action that only deletes first
    out: list[Candidate] = [(c,) for c in made if c.where in lazy]
    out += [(c,) for c in made if c.where in moves and c.where not in lazy]
    out += [(c,) for c in undoing(task, lit)]
    out += [(c,) for c in made if c.where not in moves and c.where not in lazy]
    facts = tuple(_init_changes(group, init, goal))
    if facts:
        out.append(facts)
    return out


def _idle_options(task: Task, steps, needed: list[Literal]) -> list[Candidate]:
    """Each true literal that a layout or a subgoal of the goal list needs, as an effect of
    an action that only deletes (schema.idle): tyreworld's loosen without `loose`, whose lack shows
    as a ring of have and in, with loose(nuts1, the-hub1) in the goal list."""
    lazy = idle(task)
    if not lazy:
        return []
    atoms = dict.fromkeys(x for x in needed if isinstance(x, Atom))
    out: list[Candidate] = []
    for lit in atoms:  # at most IDLE_EFFECTS a literal, the best bound first (effects)
        out += [(c,) for c in effects(task, steps, lit) if c.where in lazy][:IDLE_EFFECTS]
    return out


def _static_options(run: Run, task: Task, init: set[Atom]) -> list[Candidate]:
    """Each finding's negated static facts that hold, removed; its unmet static facts,
    together, then each alone. A variable in them
    (`road(?a, market)`: no ?a has a road) is filled with each object that the achiever's
    kinds admit there, the objects the run's plan and goal list name first."""
    out: list[Candidate] = []
    actions = {a.name: a for a in task.domain.actions}
    where = roles(task)
    named = _named(run)
    objects = sorted(task.objects, key=lambda o: (o not in named, task.objects.index(o)))
    assert task.problem is not None
    # the static join and the facts, made once, where some atoms cannot hold at once
    together = any(f.together for f in run.findings)
    near = (static_join(task), facts_by_predicate(task.problem)) if together else None
    for f in run.findings:
        # a negated static precondition that holds: the fact removed
        out += [(Change(REMOVE_FACT, "init", x),) for x in f.holding if not x.variables()]
        if f.together and near:  # one fact that completes the others, before guesses
            out += [(Change(ADD_FACT, "init", x),) for x in _near_misses(f, task, *near)]
        a = actions.get(f.achiever.split("(")[0])
        kinds = param_kinds(a, task) if a is not None and not f.virtual else {}
        free = sorted({v.name for x in f.unmet for v in x.variables()})
        if not f.unmet or any(v not in kinds for v in free):
            continue
        # the unmet atoms' own places say nothing of the kind: no object stands there yet
        own = {(x.pred, i) for x in f.unmet for i, t in enumerate(x.args) if isinstance(t, Var)}
        kinds = {v: k - own for v, k in kinds.items()}
        admitted = [[o for o in objects if fits(kinds[v], Const(o), where)] for v in free]
        for values in islice(product(*admitted), MAX_GROUNDINGS):
            binding = dict(zip(free, values, strict=True))
            atoms = [fill(x, binding) for x in f.unmet]
            out.append(tuple(Change(ADD_FACT, "init", x) for x in atoms if x not in init))
    singles: list[Candidate] = [(c,) for cand in out for c in cand]
    return [c for c in dict.fromkeys(out + singles) if c]


def _near_misses(f: Finding, task: Task, join, facts) -> list[Atom]:
    """For static atoms that cannot hold at once (static_check.Finding.together): each one
    filled by a binding that meets all the others, where that grounds it (the near misses
    of missing_facts.py, for this finding's atoms alone). freecell without
    `value(diamond0, N0)`: suit, value and successor meet for every card but the home
    card's value, and this names that very fact, first of them since the other home
    cards have a value (peers.odd). `join` and `facts` are
    static_check.static_join's and the task's initial facts."""
    out: list[Atom] = []
    for x in f.unmet:
        rest = [y for y in f.unmet if y is not x]
        out += omitting(x, rest, [], join, facts, ()) or ()
    atoms = tuple(dict.fromkeys(out))
    # the twin of a fact, then a fact that an object's peers have, first (peers.py)
    first = mirrored(task, atoms) + odd(task, atoms)
    return list(dict.fromkeys(first + atoms))[:MAX_GROUNDINGS]


def _static_effects(task: Task, steps, statics: list[Candidate]) -> list[Candidate]:
    """After the facts: each single unmet static fact that is no kind of object, as an
    effect (a predicate is static where the only action that changed it was removed: a
    grid without move keeps `at-robot` as it starts)."""
    kinds = {p.name for p in task.domain.predicates if p.is_type}
    out: list[Candidate] = []
    for cand in statics:
        if len(cand) == 1 and atom_of(cand[0].literal).pred not in kinds:
            out += [(c,) for c in effects(task, steps, cand[0].literal)]
    return out


def _cause_objects(run: Run, lits) -> list[str]:
    """The objects the explanation names: in its cause first (virtual steps, ring, literals
    no action makes so, unmet static facts), then in its plan and goal list."""
    atoms = [atom_of(x) for x in lits.values()] + [atom_of(x) for x in run.no_action]
    atoms += [atom_of(x) for g in run.ring or () for x in g]
    atoms += [a for f in run.findings for a in f.unmet]
    names = [t.name for a in atoms for t in a.args if isinstance(t, Const)]
    names += sorted(_named(run))
    return list(dict.fromkeys(names))


def _named(run: Run) -> set[str]:
    """The objects the run's plan and goal list name."""
    names = {x for s in run.plan or () for x in s.args}
    names |= {t.name for g in run.goal_list for lit in g for t in atom_of(lit).args}
    return names


def _combined(groups: list[list[Candidate]]) -> list[Candidate]:
    """One option of every group, in the groups' own order, at most MAX_COMBINATIONS of
    them (ranked afterwards). A new action that two groups both choose is one change:
    undo_pick makes gripper's `at` and `free` at once."""
    combos = []
    for pick in product(*groups):
        changes: dict[tuple, Change] = {}
        for c in (c for option in pick for c in option):
            key = (c.kind, c.where) if c.kind == ADD_ACTION else (c.kind, c.where, c.literal)
            changes.setdefault(key, c)
        combos.append(tuple(changes.values()))
        if len(combos) >= MAX_COMBINATIONS:
            break
    return list(dict.fromkeys(combos))


def rank(cand: Candidate) -> tuple[int, int]:
    """Fewest elements changed first; at equal size, an effect before a fact before a goal."""
    return (sum(c.size for c in cand), min(_ORDER[c.kind] for c in cand))


def _ranked(cands: list[Candidate]) -> list[Candidate]:
    return sorted(cands, key=rank)  # stable: the order they were made in breaks ties

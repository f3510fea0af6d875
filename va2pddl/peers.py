"""What an object lacks where its peers have it: `missing_facts(task, objects)` proposes
initial facts (repair candidates, repair/candidates.py), `odd(task, atoms)` picks the
atoms that would fill such a gap (the first missing static facts tried,
orchestrate/facts.py), and `mirrored(task, atoms)` those that would be the twin of a fact
of a relation whose facts mostly come in twins (a road back, a move the other way);
`missing_twins(task, preds)` lists every such twin that the initial facts lack. Of
dynamic predicates, `missing_facts(task, task.objects, dynamic)` proposes the initial
facts tried by orchestrate/facts.py (an airport segment neither occupied nor not_occupied,
where every other segment is one of them).

An object's signature is the set of places (predicate, position) where it stands in the
initial facts. Its peers are the other objects whose signature holds all of it. When at
least two peers, and at least half of them, stand in a place the object does not (every
other node is a `place`, every other truck is `at` somewhere), the object may have lost
that fact; the search for a missing initial fact asks again with one peer
(orchestrate/facts.missing_start). A proposed fact takes its other arguments from the
peers' own facts in that place, then from the predicate's other facts, then from the
objects of those arguments' kind (Peers.kin). Only the objects asked about are looked at, so the
candidates follow from the cause.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from itertools import islice, product

from .dsl.syntax import Add, Atom, Const, Del, Not, Var, When, conjuncts, dnf
from .model import Task, facts_by_predicate
from .virtual import admitted

Role = tuple[str, int]

#: the facts proposed at most for one object and place, and in all
PER_PLACE = 3
MAX_FACTS = 12
#: the facts looked at for one object and place, kept or not
SCAN = 200
#: a relation whose facts lack more twins than this is not read as one of twins
MAX_TWINS = 20


class Peers:
    """The signatures of a task's objects, and the places each one lacks."""

    def __init__(self, task: Task, least: int = 2):
        assert task.problem is not None
        self.task = task
        self.least = least  # the peers, and the peers in a place, that a lack needs
        self.sig: dict[str, set[Role]] = {o: set() for o in task.objects}
        self.facts: dict[Role, list[Atom]] = {}
        for f in task.problem.init:
            for i, t in enumerate(f.args):
                self.sig.setdefault(t.name, set()).add((f.pred, i))
                self.facts.setdefault((f.pred, i), []).append(f)
        self._lacks: dict[str, list[tuple[Role, list[str]]]] = {}
        self._kin: dict[tuple[str, ...], list[str]] = {}

    def lacks(self, o: str) -> list[tuple[Role, list[str]]]:
        """The places that o's peers stand in and o does not, the most common first, each
        with the peers; none for an object in no initial fact (nothing to compare)."""
        if o not in self._lacks:
            mine = self.sig.get(o, set())
            out: list[tuple[Role, list[str]]] = []
            peers = [x for x in self.task.objects if x != o and mine <= self.sig.get(x, set())]
            if mine and len(peers) >= self.least:
                places = Counter(r for x in peers for r in self.sig[x] - mine)
                for role, n in sorted(places.items(), key=lambda kv: (-kv[1], kv[0])):
                    if n >= self.least and 2 * n >= len(peers):
                        out.append((role, peers))
            self._lacks[o] = out
        return self._lacks[o]

    def completed(self, pred: str, i: int, o: str, mates: list[str]):
        """`pred` with `o` in place i, each other place filled with the values that the
        peers' facts there have (the most frequent first), then those that the other
        facts of `pred` have there, then the objects of their kind (`kin`): nomystery's
        package p2 without `at(p2, l3)`, where no package is at l3 and no truck either."""
        seen = self.facts[(pred, i)]
        values = []
        for j in range(len(seen[0].args)):
            if j == i:
                values.append([o])
                continue
            counts = Counter(f.args[j].name for f in seen if f.args[i].name in mates)
            there = [v for v, _n in counts.most_common()]
            there += [v for v in dict.fromkeys(f.args[j].name for f in seen) if v not in there]
            values.append(there + [v for v in self.kin(there) if v not in there])
        for args in product(*values):
            yield Atom(pred, tuple(Const(a) for a in args))

    def kin(self, values: list[str]) -> list[str]:
        """The objects that stand in no place where none of `values` stands (their
        signature is within one of theirs), in the task's order: the locations that no
        initial fact puts anything at are of the locations' kind."""
        key = tuple(values)
        if key not in self._kin:
            sigs = [self.sig.get(v, set()) for v in values]
            self._kin[key] = [
                x for x in self.task.objects if (s := self.sig.get(x)) and any(s <= t for t in sigs)
            ]
        return self._kin[key]


def missing_facts(
    task: Task,
    objects: list[str],
    preds: set[str] | None = None,
    least: int = 2,
    keep: Callable[[Atom], bool] | None = None,
) -> list[Atom]:
    """For each object in `objects` (in that order), the facts its peers suggest, of
    `preds` only where given, and where given only those that `keep` keeps (before the
    MAX_FACTS cut); `least`: the peers a lack needs (Peers)."""
    assert task.problem is not None
    peers = Peers(task, least)
    have = set(task.problem.init)
    out: list[Atom] = []
    for o in objects:
        for (pred, i), mates in peers.lacks(o):
            if preds is not None and pred not in preds:
                continue
            fresh = (
                a
                for a in islice(peers.completed(pred, i, o, mates), SCAN)
                if a not in have and a not in out and (keep is None or keep(a))
            )
            out += list(islice(fresh, PER_PLACE))
        if len(out) >= MAX_FACTS:
            break
    return out[:MAX_FACTS]


def second_value(task: Task, atom: Atom) -> bool:
    """Whether `atom` gives an object a second fact in a place where the actions never give
    it one more (one_per): `lift-at(slow0-0, n1)` where the lift is at n2, and every move
    that puts a lift somewhere takes it from where it was. A plan may use such a fact (a
    lift at two floors), but it is no fact the task lacks."""
    assert task.problem is not None
    have = {
        (j, f.args[j]) for f in task.problem.init if f.pred == atom.pred for j in range(len(f.args))
    }
    return any(
        (j, t) in have and one_per(task, atom.pred, j, t.name) for j, t in enumerate(atom.args)
    )


def meets_requirement(task: Task, atom: Atom) -> bool:
    """Whether `atom` meets the static requirement R of its dynamic predicate (paper Sec.
    3), where every initial fact of that predicate meets it: an elevator at a floor it
    cannot reach (`reachable-floor(slow1-0, n1)` false), where every lift starts at a floor
    it can reach, is no fact the task lacks. From PDDL, R is inferred from the actions
    that add the predicate, and the initial facts need not follow it (grid's keys lie
    where the robot is not): R then rules nothing out. A literal with a variable that R
    does not bind counts as holding."""
    assert task.problem is not None
    pred = task.domain.by_name.get(atom.pred)
    if pred is None or pred.requirement is None:
        return True
    init = set(task.problem.init)
    conjunctions = dnf(pred.requirement)

    def meets(a: Atom) -> bool:
        theta = dict(zip(pred.params, (str(t) for t in a.args), strict=False))

        def holds(lit: Atom | Not) -> bool:
            x = lit.atom if isinstance(lit, Not) else lit
            args = [theta.get(t.name) if isinstance(t, Var) else t.name for t in x.args]
            if None in args:
                return True
            ground = Atom(x.pred, tuple(Const(str(v)) for v in args))
            return (ground in init) != isinstance(lit, Not)

        return any(all(holds(lit) for lit in conj) for conj in conjunctions)

    return meets(atom) or not all(meets(f) for f in init if f.pred == atom.pred)


def one_per(task: Task, pred: str, j: int, obj: str | None = None) -> bool:
    """Whether no action raises the number of `pred` facts with a given term in place j:
    every action that adds one, unconditionally, needs and deletes one with the same term
    there (a move from ?f1 to ?f2), and none adds one under a condition. With `obj`, only
    the actions whose term in place j can be that object count: not one whose parameter
    there needs a static unary fact (a type: `package(?p)`) that the object lacks, so that
    dropping a package does not count for a truck."""
    assert task.problem is not None
    static = {q.name for q in task.domain.predicates if q.static}
    facts = facts_by_predicate(task.problem)

    def cannot_be(a, term) -> bool:
        if obj is None:
            return False
        pre = tuple(conjuncts(a.precondition))
        return obj not in admitted((term,), pre, static, facts, task.objects)[0]

    for a in task.domain.actions:
        for e in a.effects:
            if isinstance(e, When) and any(
                isinstance(x, Add) and x.atom.pred == pred and not cannot_be(a, x.atom.args[j])
                for x in e.effects
            ):
                return False
        needs = {x for x in conjuncts(a.precondition) if isinstance(x, Atom) and x.pred == pred}
        gone = {e.atom for e in a.effects if isinstance(e, Del) and e.atom.pred == pred}
        for e in a.effects:
            if isinstance(e, Add) and e.atom.pred == pred:
                term = e.atom.args[j]
                if not any(x.args[j] == term for x in needs & gone) and not cannot_be(a, term):
                    return False
    return True


def odd(task: Task, atoms: tuple[Atom, ...]) -> tuple[Atom, ...]:
    """The atoms that put an object where its peers stand and it does not (`place(node0-2)`
    where every other node is a place)."""
    peers = Peers(task)
    return tuple(
        a
        for a in atoms
        if any(
            (a.pred, i) in {role for role, _m in peers.lacks(t.name)} for i, t in enumerate(a.args)
        )
    )


def mirrored(task: Task, atoms: tuple[Atom, ...]) -> tuple[Atom, ...]:
    """The atoms that are the twin of an initial fact, of a predicate at least half of
    whose facts have their twin too: roads and links both ways (`road(a, b)` beside
    `road(b, a)`), sokoban's `MOVE-DIR(pos-2-4, pos-2-3, dir-up)` beside
    `MOVE-DIR(pos-2-3, pos-2-4, dir-down)`, pegsol's `IN-LINE` read backwards (_twins)."""
    twins = {p: _twins(rows) for p, rows in _rows(task).items()}
    return tuple(
        a for a in atoms if a.pred in twins and tuple(t.name for t in a.args) in twins[a.pred]
    )


def missing_twins(task: Task, preds: set[str]) -> tuple[Atom, ...]:
    """The twins that the initial facts of `preds` lack (_twins), for each predicate that
    lacks at most MAX_TWINS: sokoban's removed `MOVE-DIR(pos-2-6, pos-3-6, dir-right)`
    beside `MOVE-DIR(pos-3-6, pos-2-6, dir-left)`, found without a grounding of an action
    (the near misses of a predicate that alone relates an action's parameters are too
    many to list)."""
    facts = {p: rows for p, rows in _rows(task).items() if p in preds}
    out: list[Atom] = []
    for pred in sorted(facts):
        lacking = sorted(_lacking(facts[pred]))
        if len(lacking) <= MAX_TWINS:
            out += [Atom(pred, tuple(Const(a) for a in args)) for args in lacking]
    return tuple(out)


def _rows(task: Task) -> dict[str, set[tuple[str, ...]]]:
    """The initial facts of each predicate, as tuples of their arguments' names."""
    assert task.problem is not None
    facts: dict[str, set[tuple[str, ...]]] = {}
    for f in task.problem.init:
        facts.setdefault(f.pred, set()).add(tuple(t.name for t in f.args))
    return facts


def _twins(rows: set[tuple[str, ...]]) -> set[tuple[str, ...]]:
    """The twins of a relation's facts that are no facts, where at least half of its
    facts have theirs (else none). A twin reverses a fact's arguments, or swaps its first
    two and maps the others as the facts' own twins do (`dir-down` to `dir-up`, learnt
    from the pairs both ways). A fact that relates an object to itself is not counted."""
    related = [r for r in rows if len(r) > 1 and r[0] != r[1]]
    forms = _forms(related)
    if not related or 2 * sum(any(f(r) in rows for f in forms) for r in related) < len(related):
        return set()
    return {t for r in related for f in forms if (t := f(r)) is not None} - rows


def _lacking(rows: set[tuple[str, ...]]) -> set[tuple[str, ...]]:
    """The twins that the facts lack, of the one form (_forms) that most facts' twins
    have, where at least half have theirs: the reversal for pegsol's IN-LINE, the swap
    with the direction mapped for sokoban's MOVE-DIR (whose reversals are no facts)."""
    related = [r for r in rows if len(r) > 1 and r[0] != r[1]]
    best: tuple[int, list] | None = None
    for f in _forms(related):
        twins = [f(r) for r in related]
        have = sum(t in rows for t in twins)
        if 2 * have >= len(related) and (best is None or have > best[0]):
            best = (have, twins)
    return set() if best is None else {t for t in best[1] if t is not None} - rows


def _forms(related: list[tuple[str, ...]]):
    """The two forms of a twin: the arguments reversed; the first two swapped and the
    others mapped as the facts' own pairs map them (None where they do not)."""
    back: dict[tuple[str, ...], list[tuple[str, ...]]] = {}
    for r in related:
        back.setdefault(r[:2], []).append(r[2:])
    counts = Counter((r[2:], rest) for r in related for rest in back.get((r[1], r[0]), ()))
    mapped: dict[tuple[str, ...], tuple[str, ...]] = {}
    for (rest, other), _n in counts.most_common():
        mapped.setdefault(rest, other)

    def reversed_(r: tuple[str, ...]) -> tuple[str, ...] | None:
        return r[::-1]

    def swapped(r: tuple[str, ...]) -> tuple[str, ...] | None:
        return (r[1], r[0]) + mapped[r[2:]] if r[2:] in mapped else None

    return (reversed_, swapped)

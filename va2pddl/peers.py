"""What an object lacks where its peers have it: `missing_facts(task, objects)` proposes
initial facts (repair candidates, repair/candidates.py), `odd(task, atoms)` picks the
atoms that would fill such a gap (the first missing static facts tried,
orchestrate/facts.py).

An object's signature is the set of places (predicate, position) where it stands in the
initial facts. Its peers are the other objects whose signature holds all of it. When at
least two peers, and at least half of them, stand in a place the object does not (every
other node is a `place`, every other truck is `at` somewhere), the object may have lost
that fact. A proposed fact takes its other arguments from the peers' own facts in that
place. Only the objects asked about are looked at, so the candidates follow from the
cause.
"""

from __future__ import annotations

from collections import Counter
from itertools import islice, product

from .dsl.syntax import Atom, Const
from .model import Task

Role = tuple[str, int]

#: the facts proposed at most for one object and place, and in all
PER_PLACE = 3
MAX_FACTS = 12


class Peers:
    """The signatures of a task's objects, and the places each one lacks."""

    def __init__(self, task: Task):
        assert task.problem is not None
        self.task = task
        self.sig: dict[str, set[Role]] = {o: set() for o in task.objects}
        self.facts: dict[Role, list[Atom]] = {}
        for f in task.problem.init:
            for i, t in enumerate(f.args):
                self.sig.setdefault(t.name, set()).add((f.pred, i))
                self.facts.setdefault((f.pred, i), []).append(f)
        self._lacks: dict[str, list[tuple[Role, list[str]]]] = {}

    def lacks(self, o: str) -> list[tuple[Role, list[str]]]:
        """The places that o's peers stand in and o does not, the most common first, each
        with the peers; none for an object in no initial fact (nothing to compare)."""
        if o not in self._lacks:
            mine = self.sig.get(o, set())
            out: list[tuple[Role, list[str]]] = []
            peers = [x for x in self.task.objects if x != o and mine <= self.sig.get(x, set())]
            if mine and len(peers) >= 2:
                places = Counter(r for x in peers for r in self.sig[x] - mine)
                for role, n in sorted(places.items(), key=lambda kv: (-kv[1], kv[0])):
                    if n >= 2 and 2 * n >= len(peers):
                        out.append((role, peers))
            self._lacks[o] = out
        return self._lacks[o]


def missing_facts(task: Task, objects: list[str]) -> list[Atom]:
    """For each object in `objects` (in that order), the facts its peers suggest."""
    assert task.problem is not None
    peers = Peers(task)
    have = set(task.problem.init)
    out: list[Atom] = []
    for o in objects:
        for (pred, i), mates in peers.lacks(o):
            seen = peers.facts[(pred, i)]
            for atom in islice(_completed(pred, i, o, seen, mates), PER_PLACE):
                if atom not in have and atom not in out:
                    out.append(atom)
        if len(out) >= MAX_FACTS:
            break
    return out[:MAX_FACTS]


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


def _completed(pred: str, i: int, o: str, seen: list[Atom], peers: list[str]):
    """`pred` with `o` in place i, the other places filled as the peers' facts fill them
    (the most frequent values first)."""
    mine = [f for f in seen if f.args[i].name in peers]
    arity = len(seen[0].args)
    values = []
    for j in range(arity):
        if j == i:
            values.append([o])
        else:
            counts = Counter(f.args[j].name for f in mine)
            values.append([v for v, _n in counts.most_common()])
    for args in product(*values):
        yield Atom(pred, tuple(Const(a) for a in args))

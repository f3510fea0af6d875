"""missing_facts(task, objects) -> initial facts that an object lacks where its peers have
them: candidate repairs for a fact left out of the initial state (candidates.py).

An object's signature is the set of places (predicate, position) where it stands in the
initial facts. Its peers are the other objects whose signature holds all of it. When at
least two peers, and at least half of them, stand in a place the object does not (every
other node is a `place`, every other truck is `at` somewhere), the object may have lost
that fact: it is proposed, the other arguments taken from the peers' own facts in that
place. Only objects that the explanation names are looked at, so the candidates follow
from the cause.
"""

from __future__ import annotations

from collections import Counter
from itertools import islice, product

from ..dsl.syntax import Atom, Const
from ..model import Task

Role = tuple[str, int]

#: the facts proposed at most for one object and place, and in all
PER_PLACE = 3
MAX_FACTS = 12


def missing_facts(task: Task, objects: list[str]) -> list[Atom]:
    """For each object in `objects` (in that order), the facts its peers suggest."""
    assert task.problem is not None
    init = task.problem.init
    sig: dict[str, set[Role]] = {o: set() for o in task.objects}
    facts: dict[Role, list[Atom]] = {}
    for f in init:
        for i, t in enumerate(f.args):
            sig.setdefault(t.name, set()).add((f.pred, i))
            facts.setdefault((f.pred, i), []).append(f)
    have = set(init)
    out: list[Atom] = []
    for o in objects:
        mine = sig.get(o, set())
        if not mine:
            continue
        peers = [x for x in task.objects if x != o and mine <= sig.get(x, set())]
        if len(peers) < 2:
            continue
        places = Counter(r for x in peers for r in sig[x] - mine)
        for (pred, i), n in sorted(places.items(), key=lambda kv: (-kv[1], kv[0])):
            if n < 2 or 2 * n < len(peers):
                continue
            for atom in islice(_completed(pred, i, o, facts[(pred, i)], peers), PER_PLACE):
                if atom not in have and atom not in out:
                    out.append(atom)
        if len(out) >= MAX_FACTS:
            break
    return out[:MAX_FACTS]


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

"""make_flaws(tasks, out) -> flawed variants of solvable PDDL tasks, each with the ground
truth of its flaw, kept only when a planner proves the variant has no plan.

The flaws (bench.score.FLAW_TYPES):
 - action: one action schema removed;
 - add_effect: one add effect of one action removed;
 - static_fact, dynamic_fact: one fact of `:init` removed, on a predicate that no action
   changes or on one that an action does.
A variant is the source file with that part cut out and blanked, so that every other line
and name stays as its author wrote it. The choice is seeded by the seed and the task's
name: the same command gives the same variants.
"""

from __future__ import annotations

import json
import random
import shutil
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from ..pddl.sexp import Node, blank, define_items
from .score import FLAW_TYPES

__all__ = ["FLAW_TYPES", "make_flaws", "variants"]
from .suite import BenchTask

_NO_ATOM = {"and", "not", "forall", "when", "increase", "decrease", "assign", "=", "exists"}


@dataclass(frozen=True)
class Variant:
    type: str
    domain: str  # the texts
    problem: str
    flaw: dict  # the truth: type, action, predicate, positive, atom, effects


@dataclass
class Tally:
    """What became of the variants tried, per flaw type."""

    kept: dict[str, int] = field(default_factory=lambda: dict.fromkeys(FLAW_TYPES, 0))
    solvable: dict[str, int] = field(default_factory=lambda: dict.fromkeys(FLAW_TYPES, 0))
    undecided: dict[str, int] = field(default_factory=lambda: dict.fromkeys(FLAW_TYPES, 0))
    unreadable: dict[str, int] = field(default_factory=lambda: dict.fromkeys(FLAW_TYPES, 0))
    sources_dropped: list[str] = field(default_factory=list)


def _cut(text: str, node: Node, piece: str = "") -> str:
    return blank(text, node.start, node.end, piece)


def _atom(node: Node) -> str:
    return f"{node.head}({','.join(i.text for i in node.items[1:])})"


def _literals(
    node: Node, positive: bool = True, in_and: bool = False
) -> Iterator[tuple[Node, bool, bool]]:
    """The atoms of an effect, with their polarity (through and, forall, when), and
    whether each is an item of an `and` (else cutting it out needs `(and)` in its place)."""
    head = node.head
    if head == "and":
        for item in node.items[1:]:
            yield from _literals(item, positive, True)
    elif head == "not" and len(node.items) > 1:
        yield from _literals(node.items[1], not positive, in_and)
    elif head in ("forall", "when") and len(node.items) > 2:
        yield from _literals(node.items[2], positive)
    elif node.items and head not in _NO_ATOM and head:
        yield node, positive, in_and


def _after(items: list[Node], key: str) -> Node | None:
    for i, item in enumerate(items[:-1]):
        if not item.items and item.text.lower() == key:
            return items[i + 1]
    return None


def variants(domain: str, problem: str) -> dict[str, list[Variant]]:
    """Every variant of each flaw type."""
    actions = [n for n in define_items(domain) if n.head == ":action" and len(n.items) > 1]
    effects = {a.items[1].text: _after(a.items, ":effect") for a in actions}
    changed = {n.head for e in effects.values() if e is not None for n, _, _ in _literals(e)}
    out: dict[str, list[Variant]] = {t: [] for t in FLAW_TYPES}
    for action in actions:
        name, effect = action.items[1].text, effects[action.items[1].text]
        lits = list(_literals(effect)) if effect is not None else []
        mine = sorted({(n.head, pos) for n, pos, _ in lits})
        base = {"action": name, "effects": [list(e) for e in mine]}
        if mine:
            pred, pos = next(((p, q) for p, q in mine if q), mine[0])
            flaw = {"type": "action", **base, "predicate": pred, "positive": pos, "atom": None}
            out["action"].append(Variant("action", _cut(domain, action), problem, flaw))
        for node, pos, in_and in lits:
            if not pos:
                continue
            text = _cut(domain, node, "" if in_and else "(and)")
            flaw = {"type": "add_effect", **base, "predicate": node.head, "positive": True}
            flaw["atom"] = _atom(node)  # with the action's variables
            out["add_effect"].append(Variant("add_effect", text, problem, flaw))
    init = next((n for n in define_items(problem, "problem") if n.head == ":init"), None)
    for fact in init.items[1:] if init is not None else []:
        if not fact.items or fact.head in _NO_ATOM:
            continue
        kind = "dynamic_fact" if fact.head in changed else "static_fact"
        flaw = {"type": kind, "action": None, "effects": [], "predicate": fact.head}
        flaw |= {"positive": True, "atom": _atom(fact)}
        out[kind].append(Variant(kind, domain, _cut(problem, fact), flaw))
    return out


#: prove(domain_file, problem_file) -> "unsolvable", "solved", or another planner status
Prover = Callable[[Path, Path], str]


def make_flaws(
    tasks: list[BenchTask],
    out: Path,
    prove: Prover,
    per_task: int = 2,
    tries: int = 6,
    seed: int = 0,
    done: Callable[[str], None] = lambda _s: None,
) -> Tally:
    """For each source task and flaw type, up to `per_task` variants proved unsolvable, of
    at most `tries` tried; each written to out/<family>/<task>-<type>-<k>/ with its
    truth.json. A source task that `prove` does not solve is dropped."""
    tally = Tally()
    for task in tasks:
        domain = Path(task.domain).read_text(encoding="utf-8")
        problem = Path(task.problem).read_text(encoding="utf-8")
        status = prove(Path(task.domain), Path(task.problem))
        if status != "solved":
            tally.sources_dropped.append(task.name)
            done(f"{task.name}: {status} as it is, not solved: no flaws made from it")
            continue
        rng = random.Random(f"{seed}:{task.name}")
        for kind, found in variants(domain, problem).items():
            rng.shuffle(found)
            kept = 0
            for v in found[:tries]:
                if kept == per_task:
                    break
                status = _try(v, prove)
                if status == "unsolvable":
                    kept += 1
                    _write(out, task, v, kept, seed)
                    tally.kept[kind] += 1
                else:
                    bucket = {"solved": tally.solvable, "unreadable": tally.unreadable}.get(
                        status, tally.undecided
                    )
                    bucket[kind] += 1
            done(f"{task.name} {kind}: {kept} kept")
    return tally


def _try(v: Variant, prove: Prover) -> str:
    with tempfile.TemporaryDirectory() as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(v.domain, encoding="utf-8")
        p.write_text(v.problem, encoding="utf-8")
        return prove(d, p)


def _write(out: Path, task: BenchTask, v: Variant, k: int, seed: int) -> None:
    """One variant's folder, written whole or not at all."""
    stem = Path(task.problem).parent.name if Path(task.problem).stem == "problem" else ""
    stem = stem or Path(task.problem).stem
    folder = out / task.family / f"{stem}-{v.type}-{k}"
    tmp = folder.with_name(folder.name + ".part")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    (tmp / "domain.pddl").write_text(v.domain, encoding="utf-8")
    (tmp / "problem.pddl").write_text(v.problem, encoding="utf-8")
    truth = {"solvable": False, "source": task.name, "seed": seed, "flaw": v.flaw}
    (tmp / "truth.json").write_text(json.dumps(truth, indent=1), encoding="utf-8")
    shutil.rmtree(folder, ignore_errors=True)
    tmp.rename(folder)

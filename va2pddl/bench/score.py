"""Whether an explanation names a known flaw: causes(report) lists the literals a report
gives as its cause, names_flaw(flaw, causes) scores them against what `va2pddl flaws`
removed, restores(flaw, repairs) says whether a verified repair puts it back, and
no_fix(report) lists the ring and semi steps' atoms that the report says are no fix alone.

A cause is a virtual step's effect, a ring atom, the layout's subgoal that the normal
actions reach alone (`reached_alone`), a goal-subset atom, an unmet static atom (issue 10,
section 4), a literal that no action makes so (`no_action_for`) or a fact whose addition
gives a plan (`missing_fact`, and its `others`, each validated alone). The plan's normal
steps and the goal list are no cause, nor an unmet static atom that the report says gives
no plan added alone, where it names a missing fact that does (`missing_fact.not_alone`).
"""

from __future__ import annotations

import re

#: (predicate, positive, atom): lower case, no blanks, `?x` for a variable
Cause = tuple[str, bool, str]

_LITERAL = re.compile(r"(not\s+)?([^\s&()]+)\(([^()]*)\)")

#: the flaw types of `va2pddl flaws`, and whether their truth is one atom
FLAW_TYPES = ("action", "add_effect", "static_fact", "dynamic_fact")
ATOM_FLAWS = ("static_fact", "dynamic_fact")


def _cause(pred: str, positive: bool, args: str) -> Cause:
    pred = pred.lower()
    return pred, positive, f"{pred}({args.replace(' ', '').lower()})"


def literals(text: str) -> list[Cause]:
    """The literals of `robAt(room5) & not isHeld(key1,hand1)`."""
    return [_cause(m.group(2), not m.group(1), m.group(3)) for m in _LITERAL.finditer(text)]


def causes(report: dict) -> list[Cause]:
    out: list[Cause] = []
    for step in report.get("virtual_steps", ()):
        if step.get("atom"):
            ((pred, _, atom),) = literals(step["atom"])
            out.append((pred, bool(step["positive"]), atom))
    alone = [report["reached_alone"]] if report.get("reached_alone") else []
    for text in [*(report.get("ring") or ()), *alone, *(report.get("goal_subset") or ())]:
        out += literals(text)
    missing = report.get("missing_fact") or {}
    superseded = {c for text in missing.get("not_alone", ()) for c in literals(text)}
    for text in [*report.get("static_unmet", ()), *report.get("no_action_for", ())]:
        out += [c for c in literals(text) if c not in superseded]
    if missing:
        for text in [missing["fact"], *missing.get("others", ())]:
            out += literals(text)
    return list(dict.fromkeys(out))


def no_fix(report: dict) -> list[str]:
    """The ring atoms and semi steps' atoms that the report says, each added alone to the
    initial state, give no plan (`no_plan_alone`: a part of the layout problem, not a way
    out of it), written as the bench's rows write causes. They still name the flaw (issue
    10 counts a ring atom); the precision figures leave them out of the causes told
    (benchmarks/precision.py)."""
    return [atom for text in report.get("no_plan_alone", ()) for _p, _pos, atom in literals(text)]


def groups(report: dict) -> list[tuple[str, ...]]:
    """The causes that the report tells as one lifted cause (`no action makes in(?p, t0)
    true, for ?p = p2, p1, p0`: lift.py), each as the literals of its members, written as
    the bench's rows write causes (`in(p2,t0)`, `not at(a,b)`); groups of one are left out."""
    out = []
    for g in report.get("lacks", ()):
        found = [c for text in g["ground"] for c in literals(text)]
        if len(found) > 1:
            out.append(tuple(atom if positive else f"not {atom}" for _p, positive, atom in found))
    return out


def names_flaw(flaw: dict, found: list[Cause]) -> str:
    """`exact` (a removed fact's very atom, with its polarity), `predicate` (a cause on the
    flaw's predicate with its polarity; for a removed action, on one of its effects), or
    `no`."""
    if flaw.get("type") == "action":
        wanted = {(p.lower(), bool(pos)) for p, pos in flaw.get("effects", ())}
    else:
        wanted = {(str(flaw["predicate"]).lower(), bool(flaw.get("positive", True)))}
    atom = str(flaw.get("atom") or "").replace(" ", "").lower()
    if flaw.get("type") in ATOM_FLAWS and any(c[2] == atom and c[1] for c in found):
        return "exact"
    return "predicate" if any((c[0], c[1]) in wanted for c in found) else "no"


def _norm(text: str) -> str:
    return text.replace(" ", "").replace("?", "").lower()


def restores(flaw: dict, repairs: list[dict], top: int = 3) -> bool:
    """Whether one of the best `top` repairs puts back what `va2pddl flaws` removed: the
    very fact (a removed fact); an effect on the flaw's predicate, with its polarity, added
    to the flaw's action (a removed add effect); an effect or a new action making one of
    the removed action's effects (a removed action)."""
    kind = flaw.get("type")
    for r in repairs[:top]:
        for c in r.get("changes", ()):
            lit = str(c.get("literal", ""))
            positive = not lit.startswith("not ")
            pred = _norm(lit.removeprefix("not ")).split("(")[0]
            if kind in ATOM_FLAWS:
                if c["kind"] == "add_fact" and _norm(lit) == _norm(str(flaw.get("atom", ""))):
                    return True
            elif kind == "add_effect":
                same = (pred, positive) == (str(flaw["predicate"]).lower(), flaw["positive"])
                if c["kind"] == "add_effect" and same:
                    if str(c["where"]).lower() == str(flaw.get("action", "")).lower():
                        return True
            elif kind == "action" and c["kind"] in ("add_effect", "add_action"):
                wanted = {(p.lower(), bool(pos)) for p, pos in flaw.get("effects", ())}
                if (pred, positive) in wanted:
                    return True
    return False

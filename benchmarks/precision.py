"""How many of the causes a report lists are real, on a bench run of flawed tasks
(`va2pddl flaws`, then `va2pddl bench DIR --out OUT`).

    python3 benchmarks/precision.py OUT [--timeout S] [--max-causes K] [--config NAME]...

For each run in OUT/results.json and each cause literal it lists (bench.score.causes), a
cause is *real* when fixing that one literal lets the task be planned (issue 10, section 5):
an unmet static atom is added to the initial state and the task planned with the normal
actions; any other literal is planned with the normal actions and the one ground virtual
action that makes it so, the others off. A static atom with a variable (`road(?a,market)`)
names no one fact and is counted apart, as `open`, and so is a call that ends without a
plan or a proof. The figures are given per cause literal and, under `told`, per cause as
the report tells it: the members of a lifted cause (`no action makes in(?p, t0) true, for
?p = p2, p1, p0`: va2pddl/lift.py) are one cause, real when fixing them all, and nothing
else, lets the task be planned, and a ring atom or a semi step's atom that the report says
is no fix alone (`no_plan_alone`: bench.score.no_fix) is no cause told; `told_with_no_fix`
counts them as before, and `no_fix` gives their own verdicts. Writes OUT/precision.json and
prints the figures per flaw type.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

from va2pddl import api
from va2pddl.bench.score import literals
from va2pddl.dsl.syntax import Atom, Const
from va2pddl.engines import PLANNERS
from va2pddl.engines.solve import solve
from va2pddl.model import Task
from va2pddl.pddl.build import to_up
from va2pddl.virtual import Target, allow_only

PROVER = "lama+blind"


def _ground(task: Task, cause: str):
    """(predicate, positive, objects) of a cause that names one ground literal of the task;
    None for a variable, a conjunction, or a name the task does not have."""
    found = literals(cause)
    if len(found) != 1 or "?" in cause:
        return None
    ((name, positive, atom),) = found
    args = atom[len(name) + 1 : -1].split(",")
    preds = {p.name.lower(): p for p in task.domain.predicates}
    objects = {o.lower(): o for o in task.objects}
    if name not in preds or any(a not in objects for a in args if a):
        return None
    return preds[name], positive, tuple(objects[a] for a in args if a)


def _fixed(task: Task, ground: list, timeout: float) -> str:
    """The status of the task with each ground static cause added as a fact (a negated
    one removed) and the one
    ground virtual action of each other cause allowed (every other virtual action off)."""
    assert task.problem is not None
    static = [(Atom(p.name, tuple(Const(a) for a in g)), pos) for p, pos, g in ground if p.static]
    facts = [a for a, pos in static if pos]
    gone = {a for a, pos in static if not pos}
    init = tuple(f for f in task.problem.init if f not in gone)
    fixed = Task(task.domain, replace(task.problem, init=(*init, *facts)))
    if all(p.static for p, _, _ in ground):
        return api.plan(fixed, PROVER, timeout).outcome.status
    vset = api.virtual(task)
    allowed = set()
    for p, positive, g in ground:
        if not p.static:
            v = next((a for a in vset.all if a.target == Target(p.name, positive)), None)
            if v is None:
                return "open"
            allowed.add((v.name, g))
    fixed, kept = allow_only(fixed, vset.all, frozenset(allowed))
    return solve(to_up(fixed, task.domain.actions + kept), PLANNERS[PROVER], timeout).status


def real(task: Task, cause: str, timeout: float) -> str:
    """`real`, `not real`, or `open` (a variable, or a call without an answer)."""
    ground = _ground(task, cause)
    if ground is None:
        return "open"
    status = _fixed(task, [ground], timeout)
    return {"solved": "real", "unsolvable": "not real"}.get(status, "open")


def real_group(task: Task, members: tuple[str, ...], timeout: float) -> str:
    """For causes the report tells as one lifted cause (bench.score.groups): `real` when
    fixing all its members, and nothing else, lets the task be planned."""
    ground = list(_fixable(task, list(members)).values())
    if len(ground) < len(members):
        return "open"
    status = _fixed(task, ground, timeout)
    return {"solved": "real", "unsolvable": "not real"}.get(status, "open")


def told(verdicts: dict[str, str], lifted: dict[str, str], groups, no_fix=()) -> list[str]:
    """The verdicts per cause as the report tells them: one a lifted cause, one each
    other cause checked, none for a ring atom or semi step's atom that the report says is
    no fix alone (bench.score.no_fix)."""
    grouped = {c for g in groups for c in g}
    left = grouped | set(no_fix)
    return list(lifted.values()) + [v for c, v in verdicts.items() if c not in left]


def _fixable(task: Task, causes: list[str]) -> dict:
    """The causes that name one ground literal a fix can make so, each with its `_ground`
    answer (a negated static atom, `not blocked(s2)`, by removing the fact)."""
    found = {c: _ground(task, c) for c in causes}
    return {c: g for c, g in found.items() if g is not None}


def together(task: Task, causes: list[str], timeout: float) -> str:
    """Whether the run's ground causes, all fixed at once, let the task be planned:
    `enough`, `not enough`, or `open` (no ground cause, or a call without an answer)."""
    ground = list(_fixable(task, causes).values())
    if not ground:
        return "open"
    status = _fixed(task, ground, timeout)
    return {"solved": "enough", "unsolvable": "not enough"}.get(status, "open")


def needed(task: Task, causes: list[str], timeout: float) -> dict[str, str]:
    """For a run whose ground causes together are enough: each ground cause is `needed`
    when the others, fixed without it, are not enough (a proof says so), `spare` when they
    are, and `open` when the call ends without an answer. A lone cause is needed: the
    variant has no plan unfixed."""
    ground = _fixable(task, causes)
    out = {}
    for c in ground:
        rest = [g for d, g in ground.items() if d != c]
        status = _fixed(task, rest, timeout) if rest else "unsolvable"
        out[c] = {"unsolvable": "needed", "solved": "spare"}.get(status, "open")
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="the folder of a bench run on flawed tasks")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds a check")
    ap.add_argument("--max-causes", type=int, default=8, help="causes checked a run")
    ap.add_argument("--config", action="append", help="only the runs of this configuration")
    args = ap.parse_args()
    rows = json.loads((args.out / "results.json").read_text(encoding="utf-8"))
    suite = json.loads((args.out / "suite.json").read_text(encoding="utf-8"))
    tasks = {t["name"]: t for t in suite}
    checked: dict[str, dict] = {}
    known: dict[tuple, str] = {}  # a task's cause is checked once for all configs
    for row in rows:
        if not row["flaw"] or not row["causes"]:
            continue
        if args.config and row["config"] not in args.config:
            continue
        t = tasks[row["task"]]
        task = api.load(t["domain"], t["problem"])
        verdicts = {}
        for c in row["causes"][: args.max_causes]:
            if (row["task"], c) not in known:
                known[row["task"], c] = real(task, c, args.timeout)
            verdicts[c] = known[row["task"], c]
        lifted = {}
        for g in map(tuple, row.get("groups") or ()):
            if (row["task"], g) not in known:
                known[row["task"], g] = real_group(task, g, args.timeout)
            lifted[" & ".join(g)] = known[row["task"], g]
        checked[f"{row['task']} {row['config']}"] = {
            "flaw": row["flaw"],
            "config": row["config"],
            "causes": verdicts,
            "lifted": lifted,
            "told": told(verdicts, lifted, row.get("groups") or (), row.get("no_fix") or ()),
            # as told before the reports said which ring atoms are no fix alone
            "told_with_no_fix": told(verdicts, lifted, row.get("groups") or ()),
            "no_fix": {c: verdicts[c] for c in row.get("no_fix") or () if c in verdicts},
        }
        print(row["task"], verdicts, lifted, flush=True)
    summary = _summary(checked.values())
    configs = dict.fromkeys(v["config"] for v in checked.values())
    by_config = {c: _summary([v for v in checked.values() if v["config"] == c]) for c in configs}
    out = {
        "command": vars(args) | {"out": args.out.name},
        "summary": summary,
        "by_config": by_config,
        "runs": checked,
    }
    (args.out / "precision.json").write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(by_config, indent=1))
    return 0


def _figures(verdicts: list[str]) -> dict:
    decided = [x for x in verdicts if x != "open"]
    return {
        "causes": len(verdicts),
        "real": decided.count("real"),
        "not_real": decided.count("not real"),
        "open": len(verdicts) - len(decided),
        "precision": round(decided.count("real") / len(decided), 3) if decided else None,
    }


def _summary(runs) -> dict:
    """The figures per flaw type and over all, of the checked runs given."""
    runs = list(runs)
    flaws = dict.fromkeys(v["flaw"] for v in runs)
    out = {
        f: _figures([x for v in runs if v["flaw"] == f for x in v["causes"].values()])
        for f in flaws
    }
    out["all"] = _figures([x for v in runs for x in v["causes"].values()])
    # per cause as the report tells it: a lifted cause (lift.py) counts once
    out["told"] = _figures([x for v in runs for x in v.get("told", v["causes"].values())])
    out["told_with_no_fix"] = _figures(
        [x for v in runs for x in v.get("told_with_no_fix", v.get("told", ()))]
    )
    out["no_fix"] = _figures([x for v in runs for x in v.get("no_fix", {}).values()])
    out["told_by_flaw"] = {
        f: _figures([x for v in runs if v["flaw"] == f for x in v.get("told", ())]) for f in flaws
    }
    return out


if __name__ == "__main__":
    sys.exit(main())

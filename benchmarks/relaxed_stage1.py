"""Where the relaxed model decides stage 1 without a planner, on a folder of PDDL tasks (a
flaw set of `va2pddl flaws`, or ../shared/benchmarks/unsolvable).

    python3 benchmarks/relaxed_stage1.py DIR... --out FILE

For each task (a problem file beside its domain, found as `va2pddl bench` finds them):
whether the relaxed model of the normal actions reaches the goal (where it does not, that
is stage 0's proof of no plan in the fast mode), and for those it does not reach, whether
it reaches the goal with stage 1's full virtual actions added, as the fast mode decides
them per ground atom (ground_kinds.py). Where it still does not, stage 1 needs no planner
call (orchestrate/calls.relaxed_stage_proof). Writes FILE with the per-task answers and
the model's seconds, and prints the counts.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from va2pddl import api
from va2pddl.bench.folders import discover
from va2pddl.ground_kinds import ground_kinds
from va2pddl.model import FULL
from va2pddl.reach import relaxed_model


def answer(domain: Path, problem: Path, timeout: float) -> dict:
    task = api.load(domain, problem)
    plain, seconds = relaxed_model(task, timeout)
    if plain is None:
        return {"stage_0": "not computed", "seconds": round(seconds, 3)}
    if plain.goal_reachable:
        return {"stage_0": "reached", "seconds": round(seconds, 3)}
    split, vset = ground_kinds(task, api.virtual(task))
    full = tuple(a for a in vset.all if a.kind == FULL)
    if not full:
        return {"stage_0": "not reached", "stage_1": "no full virtual action"}
    found, more = relaxed_model(split, timeout, split.domain.actions + full)
    stage_1 = (
        "not computed" if found is None else ("reached" if found.goal_reachable else "not reached")
    )
    return {"stage_0": "not reached", "stage_1": stage_1, "seconds": round(more, 3)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", type=Path, help="folders of PDDL tasks")
    ap.add_argument("--out", type=Path, required=True, help="the JSON file to write")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds a model")
    args = ap.parse_args()
    rows = {}
    for d in args.dirs:
        tasks, _lost = discover(d.resolve())
        for t in tasks:
            rows[t.name] = answer(Path(t.domain), Path(t.problem), args.timeout)
            print(t.name, rows[t.name], flush=True)
    counts = Counter(f"{r['stage_0']} / {r.get('stage_1', '-')}" for r in rows.values())
    seconds = sorted(r["seconds"] for r in rows.values() if "stage_1" in r and "seconds" in r)
    summary = {
        "counts (stage 0 / stage 1)": dict(counts),
        "stage 1 model seconds, median": seconds[len(seconds) // 2] if seconds else None,
    }
    out = {"command": {"dirs": [d.name for d in args.dirs]}, "summary": summary, "tasks": rows}
    args.out.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Distinct causes per second (issue 11, section 2): `explain --all --max K` against a
top-k planner (K*, the `kstar-planner` package) on the same compiled task, on each
unsolvable template.

K* runs on the task with every virtual action, full and semi, none switched off (stages 1
and 2 in one call) and returns the k cheapest plans; a cause is the set of virtual steps
of a plan, and two plans with the same set are one cause. Unlike `--all`, such a cause has
no goal list, ring or static check behind it, and no plan of it is confirmed. `--all` counts
its report and each alternative, which differ by construction.

    pip install kstar-planner   # not a dependency of va2pddl
    python3 benchmarks/alternatives.py [--k 20] [--max 5] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from repairs_templates import TASKS, T

from va2pddl import api
from va2pddl.pddl.build import to_up
from va2pddl.pddl.write import write_pddl
from va2pddl.repair import Bounds


def ours(task, k: int, timeout: float) -> dict:
    start = time.perf_counter()
    e = api.explain(task, timeout=timeout, alternatives=k, repair=Bounds(max_calls=0))
    seconds = time.perf_counter() - start
    causes = 0 if e.status == "unexplained" else 1 + len(e.alternatives)
    return {"causes": causes, "seconds": round(seconds, 3)}


def kstar(task, k: int, timeout: float) -> dict:
    from kstar_planner import planners

    vset = api.virtual(task)
    names = {a.name.lower() for a in vset.all}
    with tempfile.TemporaryDirectory() as tmp:
        write_pddl(to_up(task, task.domain.actions + vset.all, name="topk"), tmp)
        start = time.perf_counter()
        result = planners.plan_topk(
            domain_file=Path(tmp) / "domain.pddl",
            problem_file=Path(tmp) / "problem.pddl",
            number_of_plans_bound=k,
            timeout=int(timeout),
        )
        seconds = time.perf_counter() - start
    causes = set()
    plans = result.get("plans", [])
    for plan in plans:
        steps = [s.strip("()").lower() for s in plan.get("actions", [])]
        virtual = frozenset(s for s in steps if s.split()[0] in names)
        causes.add(virtual)
    return {
        "plans": len(plans),
        "causes": len([c for c in causes if c]),
        "seconds": round(seconds, 3),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--k", type=int, default=20, help="plans K* is asked for")
    ap.add_argument("--max", type=int, default=5, help="causes --all reports at most")
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--out", type=Path, default=T.parent / "benchmarks/repairs/alternatives.json")
    args = ap.parse_args()
    rows = []
    for name, (d, p, _flaw) in TASKS.items():
        task = api.load(T / d, T / p)
        row = {
            "task": name,
            "all": ours(task, args.max, args.timeout),
            "kstar": kstar(task, args.k, args.timeout),
        }
        print(json.dumps(row))
        rows.append(row)
    total = {
        side: {
            "causes": sum(r[side]["causes"] for r in rows),
            "seconds": round(sum(r[side]["seconds"] for r in rows), 2),
        }
        for side in ("all", "kstar")
    }
    for side in total.values():
        side["causes_per_second"] = round(side["causes"] / side["seconds"], 3)
    print(json.dumps(total))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    payload = {"command": vars(args) | {"out": str(args.out.name)}, "total": total, "rows": rows}
    args.out.write_text(json.dumps(payload, indent=1) + "\n")


if __name__ == "__main__":
    main()

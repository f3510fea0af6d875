"""Every explanation of the bench suites and the bundled templates, to show that a change
leaves them as they were (issue 13: "no change in any explanation").

    python3 benchmarks/explanations.py --out NEW.json [--against OLD.json] [--max-size 100]
        [--share]

Each task is explained with the default configuration, in this process, one after the
other; what is kept is the explanation's cause (the JSON report's `CAUSE_KEYS`: verdict,
stage, trust, plan, virtual steps, goal list, ring, static facts, repairs), not its
timings. With `--against`, the tasks whose cause differs are listed, key by key, and the
exit code is 1 if any does. Run it from each tree to compare (PYTHONPATH or a worktree's
own environment).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from va2pddl import api
from va2pddl.bench import suite
from va2pddl.explain import CAUSE_KEYS

ROOT = Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "templates"

#: the bundled unsolvable templates (domain, problem), each explained too
TEMPLATE_PAIRS = (
    ("rooms/domain_no_open.va", "rooms/case1.va"),
    ("rooms/domain.va", "rooms/case2.va"),
    ("rooms/domain_card.va", "rooms/case3.va"),
    ("rooms/domain.va", "rooms/oneway.va"),
    ("rooms/domain.va", "rooms/one_hand.va"),
    ("pddl/blocksworld/domain_no_stack.pddl", "pddl/blocksworld/problem.pddl"),
    ("pddl/blocksworld/domain.pddl", "pddl/blocksworld/problem_cycle.pddl"),
    ("pddl/gripper/domain_no_drop.pddl", "pddl/gripper/problem.pddl"),
    ("pddl/gripper/domain.pddl", "pddl/gripper/problem_no_ball_fact.pddl"),
    ("pddl/gripper/domain.pddl", "pddl/gripper/problem_nowhere.pddl"),
    ("pddl/logistics/domain_no_load_plane.pddl", "pddl/logistics/problem.pddl"),
    ("pddl/logistics/domain.pddl", "pddl/logistics/problem_no_city.pddl"),
    ("pddl/logistics/domain.pddl", "pddl/logistics/problem_no_truck.pddl"),
    ("pddl/roads/domain_no_load.pddl", "pddl/roads/problem.pddl"),
    ("pddl/roads/domain_no_unload.pddl", "pddl/roads/problem.pddl"),
    ("pddl/roads/domain.pddl", "pddl/roads/problem_no_way.pddl"),
)


def cause(e) -> dict:
    d = e.to_dict()
    return {k: d[k] for k in CAUSE_KEYS if k in d} | {"text": e.text}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--against", type=Path)
    ap.add_argument("--max-size", type=int, default=100)
    ap.add_argument(
        "--share", action="store_true", help="share the translation on every task (--share)"
    )
    a = ap.parse_args()
    found: dict[str, dict] = {}
    with tempfile.TemporaryDirectory() as tmp:
        names = ["cases", "corridor", "corridor-solvable", "grid"]
        tasks = suite.write_suite(names, Path(tmp), max_size=a.max_size)
        jobs = [(t.name, Path(tmp) / t.domain, Path(tmp) / t.problem) for t in tasks]
        jobs += [(f"{d} + {p}", TEMPLATES / d, TEMPLATES / p) for d, p in TEMPLATE_PAIRS]
        for name, d, p in jobs:
            start = time.perf_counter()
            e = api.explain(api.load(d, p), timeout=600, share=True if a.share else None)
            found[name] = cause(e)
            print(f"{name}: {e.status} ({time.perf_counter() - start:.1f} s)", flush=True)
    a.out.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
    if a.against is None:
        return 0
    old = json.loads(a.against.read_text())
    changed = 0
    for name in sorted(set(old) | set(found)):
        before, after = old.get(name), found.get(name)
        if before == after:
            continue
        changed += 1
        print(f"CHANGED {name}")
        for k in sorted(set(before or {}) | set(after or {})):
            if (before or {}).get(k) != (after or {}).get(k):
                print(f"  {k}: {(before or {}).get(k)!r}\n    -> {(after or {}).get(k)!r}")
    print(f"{changed} of {len(found)} explanations changed")
    return 1 if changed else 0


if __name__ == "__main__":
    sys.exit(main())

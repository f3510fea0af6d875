"""The translator option `--skip-variable-reordering` against Fast Downward's default, on
the same corridor tasks, one configuration after the other (issue 13's first lever).

    python3 benchmarks/translate_options.py [--sizes 100 200] [--out FILE]

Each task is explained in this process with the default configuration, once with the
registry's translator options and once without them; the wall, the time inside the
planner, and the verdict are recorded.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from va2pddl import api
from va2pddl.bench import suite
from va2pddl.engines import registry


def run(folder: Path, task: suite.BenchTask, options: bool) -> dict:
    saved = dict(registry.PLANNERS)
    if not options:
        for name, p in saved.items():
            registry.PLANNERS[name] = replace(p, translate_options=())
    try:
        start = time.perf_counter()
        e = api.explain(api.load(folder / task.domain, folder / task.problem), timeout=900)
        wall = time.perf_counter() - start
    finally:
        registry.PLANNERS.update(saved)
    return {
        "task": task.name,
        "skip_reordering": options,
        "status": e.status,
        "wall": round(wall, 2),
        "in_planner": round(sum(c.in_planner for c in e.calls), 2),
        "ring": e.ring,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 200])
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "translate_options.json")
    args = ap.parse_args()
    names = [f"corridor-{n}" for n in args.sizes] + [f"corridor-solvable-{n}" for n in args.sizes]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        tasks = suite.write_suite(["corridor", "corridor-solvable"], folder, only=names)
        for task in tasks:
            for options in (True, False):
                rows.append(run(folder, task, options))
                print(json.dumps(rows[-1]), flush=True)
    args.out.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

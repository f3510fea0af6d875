"""Two versions of va2pddl on the same flawed tasks, each task run by both one right after
the other (which goes first alternates), so that a machine that speeds up or slows down
during the run weighs on both alike.

    python3 benchmarks/paired.py TREE_A TREE_B SET --out FILE [--timeout S] [--tag TAG]

TREE_A and TREE_B are checkouts of the two commits (`git worktree add`); SET holds task
folders with a truth.json (`va2pddl flaws`). Each run is `va2pddl explain DOMAIN PROBLEM
--timeout S --format json`, with the checkout first on PYTHONPATH, timed as a whole
process. FILE gets, per task and version, the wall, the number of planner calls and the
seconds of the calls whose goal ends with TAG (default: the calls for another missing
fact, `[another of them]`); the last line printed sums them up.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run(tree: Path, task: Path, timeout: float, tag: str) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "report.json"
        cmd = [sys.executable, "-m", "va2pddl.cli", "explain", str(task / "domain.pddl")]
        cmd += [str(task / "problem.pddl"), "--timeout", str(timeout)]
        cmd += ["--format", "json", "--output", str(out)]
        env = dict(os.environ, PYTHONPATH=str(tree))
        began = time.perf_counter()
        subprocess.run(cmd, env=env, cwd=tree, capture_output=True, check=False)
        wall = time.perf_counter() - began
        report = json.loads(out.read_text()) if out.exists() else {"calls": []}
    tagged = [c for c in report["calls"] if str(c.get("goal", "")).endswith(tag)]
    return {
        "wall": round(wall, 3),
        "calls": len(report["calls"]),
        "tagged_seconds": round(sum(c["seconds"] for c in tagged), 3),
        "status": report.get("status"),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("set", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--tag", default="[another of them]")
    args = ap.parse_args()
    tasks = sorted(p.parent for p in args.set.glob("**/truth.json"))
    rows = []
    for i, task in enumerate(tasks):
        versions = [("a", args.a), ("b", args.b)]
        if i % 2:  # every other task, b goes first
            versions.reverse()
        got = {name: run(tree, task, args.timeout, args.tag) for name, tree in versions}
        rows.append({"task": str(task.relative_to(args.set)), **got})
        print(rows[-1]["task"], got["a"]["wall"], got["b"]["wall"], flush=True)
    args.out.write_text(json.dumps(rows, indent=1) + "\n")
    for name in ("a", "b"):
        walls = [r[name]["wall"] for r in rows]
        tagged = sum(r[name]["tagged_seconds"] for r in rows)
        print(
            f"{name}: median wall {statistics.median(walls):.2f} s, sum {sum(walls):.1f} s, "
            f"tagged calls {tagged:.1f} s, over {len(rows)} tasks"
        )


if __name__ == "__main__":
    main()

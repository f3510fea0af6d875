"""Compare two bench result tables of the same configuration: verdicts that changed kind,
correctness under each, and what the re-checks cost.

    python3 benchmarks/compare.py OLD/results.csv NEW/results.csv [--config default]
"""

from __future__ import annotations

import argparse
import csv
import statistics
import sys


def rows(path: str, config: str) -> dict[str, dict]:
    with open(path, encoding="utf-8") as f:
        return {r["task"]: r for r in csv.DictReader(f) if r["config"] == config}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--config", default="default")
    args = ap.parse_args()
    old, new = rows(args.old, args.config), rows(args.new, args.config)
    both = sorted(set(old) & set(new))
    changed = [
        (t, old[t]["status"], new[t]["status"])
        for t in both
        if old[t]["status"] != new[t]["status"]
    ]
    print(f"tasks in both: {len(both)}; verdicts that changed kind: {len(changed)}")
    for t, a, b in changed:
        print(f"  {t}: {a} -> {b}")
    for name, table in (("old", old), ("new", new)):
        ok = sum(table[t]["correct"] == "True" for t in both)
        print(f"correct ({name}): {ok}/{len(both)}")
    flips = [t for t in both if old[t]["correct"] != new[t]["correct"]]
    for t in flips:
        print(f"  correct changed on {t}: {old[t]['correct']} -> {new[t]['correct']}")
    secs = [float(new[t].get("check_seconds") or 0) for t in both]
    shares = [
        s / float(new[t]["wall"])
        for s, t in zip(secs, both, strict=True)
        if float(new[t]["wall"]) > 0
    ]
    checks = [int(new[t].get("checks") or 0) for t in both]
    print(
        f"re-check calls: median {statistics.median(checks)}, max {max(checks)}; "
        f"seconds: median {statistics.median(secs):.2f}, max {max(secs):.2f}; "
        f"share of the wall: median {statistics.median(shares):.1%}, max {max(shares):.1%}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())

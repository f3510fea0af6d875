"""The Markdown tables of RESULTS.md for the repairs (issue 11, section 3), from a bench run
on flawed tasks with the configurations `default` and `no-repairs`: per flaw type, how
many proven-unsolvable variants get a verified repair, how many have the removed element
among the best three, what the search costs, and the variants without a repair.

    python3 benchmarks/repairs_table.py benchmarks/repairs
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path


def _median(xs) -> float:
    xs = list(xs)
    return round(statistics.median(xs), 2) if xs else 0.0


def main(folder: Path) -> int:
    rows = json.loads((folder / "results.json").read_text(encoding="utf-8"))
    mine = [r for r in rows if r["flaw"] and r["config"] == "default"]
    without = {r["task"]: r for r in rows if r["flaw"] and r["config"] == "no-repairs"}
    head = ["flaw", "tasks", "a verified repair", "restored in the best three"]
    head += ["median wall s (no repairs)", "median repair s", "max repair s"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for flaw in [*dict.fromkeys(r["flaw"] for r in mine), "all"]:
        some = [r for r in mine if flaw == "all" or r["flaw"] == flaw]
        repaired = sum(r["repairs"] > 0 for r in some)
        restored = sum(bool(r["restores"]) for r in some)
        base = [without[r["task"]]["wall"] for r in some if r["task"] in without]
        cells = [
            flaw,
            len(some),
            f"{repaired} ({repaired / len(some):.0%})",
            f"{restored} ({restored / len(some):.0%})",
            f"{_median(r['wall'] for r in some)} ({_median(base)})",
            _median(r["repair_seconds"] for r in some),
            round(max(r["repair_seconds"] for r in some), 2),
        ]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    share = sum(r["repair_seconds"] for r in mine) / max(sum(r["wall"] for r in mine), 1e-9)
    lines += ["", f"The repair search's share of the total wall: {share:.0%}.", ""]
    lines += ["Variants without a verified repair:", ""]
    lines += ["| variant | flaw | status | why |", "| --- | --- | --- | --- |"]
    for r in mine:
        if r["repairs"] == 0:
            why = r.get("repair_note") or (
                r["reason"].splitlines()[0][:90] if r["status"] == "unexplained" else "no search"
            )
            lines.append(f"| {r['task']} | {r['flaw']} | {r['status']} | {why} |")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "benchmarks/repairs")))

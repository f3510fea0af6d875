"""The Markdown tables of RESULTS.md for a bench run on flawed tasks: per flaw type, how
often the explanation names the flaw, on its predicate and (a removed fact) its atom, the
statuses, the median wall and the precision of the causes listed.

    python3 benchmarks/flaws_table.py benchmarks/flaws
"""

from __future__ import annotations

import json
import statistics
import sys
from collections import Counter
from pathlib import Path

from va2pddl.bench.score import ATOM_FLAWS


def main(folder: Path) -> int:
    """A table per configuration of the run."""
    rows = json.loads((folder / "results.json").read_text(encoding="utf-8"))
    precision_file = folder / "precision.json"
    found = {}
    if precision_file.exists():
        found = json.loads(precision_file.read_text(encoding="utf-8"))
    configs = list(dict.fromkeys(r["config"] for r in rows))
    for config in configs:
        mine = [r for r in rows if r["config"] == config]
        by_config = found.get("by_config", {})
        precision = by_config.get(config, {}) if by_config else found.get("summary", {})
        if len(configs) > 1:
            print(f"\nconfiguration {config}:\n")
        print(_table(mine, precision))
    return 0


def _table(rows: list[dict], precision: dict) -> str:
    flaws = list(dict.fromkeys(r["flaw"] for r in rows if r["flaw"]))
    head = ["flaw", "tasks", "names the predicate", "names the atom", "median wall s"]
    head += ["statuses", "causes real / checked (open)", "as told: real / checked (open)"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for flaw in [*flaws, "all"]:
        mine = [r for r in rows if r["flaw"] and (flaw == "all" or r["flaw"] == flaw)]
        named = sum(r["names_flaw"] in ("exact", "predicate") for r in mine)
        atoms = [r for r in mine if r["flaw"] in ATOM_FLAWS]
        exact = sum(r["names_flaw"] == "exact" for r in atoms)
        statuses = Counter(r["status"] for r in mine)
        p = precision.get(flaw, {})
        told = precision.get("told_by_flaw", {}).get(flaw) or (
            precision.get("told", {}) if flaw == "all" else {}
        )
        cells = [
            flaw,
            len(mine),
            f"{named} ({named / len(mine):.0%})",
            f"{exact}/{len(atoms)} ({exact / len(atoms):.0%})" if atoms else "-",
            round(statistics.median(r["wall"] for r in mine), 2),
            ", ".join(f"{k} {v}" for k, v in statuses.most_common()),
            _share(p),
            _share(told),
        ]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return "\n".join(lines)


def _share(p: dict) -> str:
    """`143/246 (31)`: real of the decided, and the open ones; `-` where none was checked."""
    if not p:
        return "-"
    return f"{p.get('real', 0)}/{p.get('real', 0) + p.get('not_real', 0)} ({p.get('open', 0)})"


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "benchmarks/flaws")))

"""Merge the results of several `va2pddl bench` runs into one folder: results.csv,
results.json, the plots, summary.json and tables.md (used by benchmarks/run.sh). A later
folder's run of a task and configuration replaces an earlier one."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from va2pddl.bench.plots import plot
from va2pddl.bench.run import Row, summary, write_results


def table(head: list[str], lines: list[list]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    out += ["| " + " | ".join(str(c) for c in line) + " |" for line in lines]
    return "\n".join(out)


def tables(rows: list[Row]) -> str:
    configs = list(dict.fromkeys(r.config for r in rows))
    families = list(dict.fromkeys(r.family for r in rows))
    parts = ["## Summary", ""]
    summ = summary(rows, 300)
    parts += [table(list(summ[0]), [list(s.values()) for s in summ]), ""]
    parts += ["## Correct explanations per family", ""]
    acc = []
    for c in configs:
        line = [c]
        for f in families:
            mine = [r for r in rows if r.config == c and r.family == f]
            line.append(f"{sum(r.correct for r in mine)}/{len(mine)}" if mine else "-")
        acc.append(line)
    parts += [table(["config", *families], acc), ""]
    for family in ("corridor", "corridor-solvable"):
        sizes = sorted({r.size for r in rows if r.family == family})
        if not sizes:
            continue
        parts += [f"## {family}: wall time in s (status when not correct)", ""]
        lines = []
        for c in configs:
            line = [c]
            for n in sizes:
                r = next(
                    (r for r in rows if r.config == c and r.family == family and r.size == n), None
                )
                line.append(
                    "-" if r is None else f"{r.wall:.1f}" + ("" if r.correct else f" {r.status}")
                )
            lines.append(line)
        parts += [table(["config", *(str(n) for n in sizes)], lines), ""]
        default = [r for r in rows if r.config == "default" and r.family == family]
        if default:
            parts += [
                f"default on {family}: in the planner / own / start-up (s), calls, peak MB",
                "",
            ]
            parts += [
                table(
                    ["N", "wall", "in planner", "own", "own share", "start-up", "calls", "peak MB"],
                    [
                        [
                            r.size,
                            r.wall,
                            r.planner_seconds,
                            r.own_seconds,
                            f"{r.own_seconds / r.wall:.0%}" if r.wall else "-",
                            r.startup,
                            r.calls,
                            r.peak_mb,
                        ]
                        for r in sorted(default, key=lambda r: r.size)
                    ],
                ),
                "",
            ]
    return "\n".join(parts)


def main(out: Path, *folders: Path) -> None:
    # a later folder's run of the same task and configuration replaces an earlier one
    merged: dict[tuple[str, str], Row] = {}
    for f in folders:
        for r in json.loads((f / "results.json").read_text()):
            merged[(r["task"], r["config"])] = Row(**r)
    rows = list(merged.values())
    write_results(rows, out)
    plot(rows, out, timeout=300)
    (out / "summary.json").write_text(json.dumps(summary(rows, 300), indent=1))
    (out / "tables.md").write_text(tables(rows))
    print(tables(rows))


if __name__ == "__main__":
    main(Path(sys.argv[1]), *(Path(a) for a in sys.argv[2:]))

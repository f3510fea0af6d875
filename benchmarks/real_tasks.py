"""Explain every task of a folder of real PDDL tasks (default: ../shared/benchmarks/
unsolvable, the 2016 unsolvability competition tasks) and check what each report claims.

    python3 benchmarks/real_tasks.py [FOLDER] [--timeout S] [--mode fast|naive]
        [--goal-subset] [--out benchmarks/real/unsolvable.json] [--table]

Each task is `<domain>/<problem>/{domain.pddl,problem.pddl}`, explained by the CLI in its own
process (`va2pddl explain ... -f json`). Per task it records the status, the exit code, the
wall time, the re-check calls and their seconds, confirmed/optimal/minimal, and three checks
of the report's words (issue 9): no cause atom said twice, no variable shown as an object,
and no "robot".
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT.parent / "shared" / "benchmarks" / "unsolvable"


def words_ok(report: dict) -> dict:
    """The word checks of one JSON report."""
    text = report["text"]
    causes = [line.strip() for line in text.splitlines() if line.startswith("  no action makes")]
    atoms = [re.sub(r" \(.*\)$", "", c) for c in causes]
    # a variable is written ?x; an upper-case DSL name or a bare PDDL parameter is not
    # checked here: the static findings carry their variables marked
    unmarked = [a for a in report["static_unmet"] if re.search(r"[(,]\s*[A-Z][A-Za-z0-9_]*[,)]", a)]
    return {
        "repeats": len(atoms) - len(set(atoms)),
        "robot": "robot" in text.lower(),
        "unmarked_variables": unmarked,
    }


def explain(domain: Path, problem: Path, timeout: float, mode: str, extra=()) -> dict:
    cmd = [sys.executable, "-m", "va2pddl.cli", "explain", str(domain), str(problem)]
    cmd += ["-f", "json", "--timeout", str(timeout), "--mode", mode, *extra]
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout + 60)
    except subprocess.TimeoutExpired:
        return {"status": "killed", "wall": time.perf_counter() - start}
    wall = time.perf_counter() - start
    try:
        report = json.loads(proc.stdout)
    except json.JSONDecodeError:
        last = (proc.stderr.strip().splitlines() or [""])[0]  # error: file:line:col: ...
        return {"status": "refused", "exit": proc.returncode, "wall": wall, "error": last}
    checks = [c for c in report["calls"] if c["purpose"] in ("minimise", "recheck")]
    return {
        "status": report["status"],
        "exit": proc.returncode,
        "wall": round(wall, 2),
        "planner": report["planner"],
        "confirmed": report["confirmed"],
        "optimal": report["optimal"],
        "minimal": report["minimal"],
        "reason": report["reason"],
        "goal_subset": report["goal_subset"],
        "calls": len(report["calls"]),
        "checks": len(checks),
        "check_seconds": round(sum(c["seconds"] for c in checks), 2),
        **words_ok(report),
        "text": report["text"],
    }


def table(rows: dict) -> str:
    """The Markdown table of RESULTS.md."""
    cols = ["task", "status", "wall s", "confirmed", "optimal", "minimal", "re-checks"]
    cols += ["their s", "repeats", "robot", "unmarked variables", "reason"]
    lines = ["| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols)]
    for name, v in rows.items():
        reason = v.get("reason") or (
            f"refused: {v.get('error', '')}" if v["status"] == "refused" else ""
        )
        cells = [name, v["status"], v.get("wall")] + [
            v.get(k, "-")
            for k in (
                "confirmed",
                "optimal",
                "minimal",
                "checks",
                "check_seconds",
                "repeats",
                "robot",
            )
        ]
        cells += [len(v.get("unmarked_variables") or []), reason]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=DEFAULT)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--mode", default="fast")
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks/real/unsolvable.json")
    ap.add_argument("--table", action="store_true", help="print the table of --out and stop")
    ap.add_argument("--goal-subset", action="store_true", help="pass --goal-subset to explain")
    args = ap.parse_args()
    if args.table:
        print(table(json.loads(args.out.read_text(encoding="utf-8"))))
        return 0
    rows = {}
    for d in sorted(p for p in args.folder.glob("*/*") if (p / "domain.pddl").exists()):
        name = f"{d.parent.name}/{d.name}"
        extra = ["--goal-subset"] if args.goal_subset else []
        row = explain(d / "domain.pddl", d / "problem.pddl", args.timeout, args.mode, extra)
        rows[name] = row
        print(
            name,
            row["status"],
            row.get("wall"),
            row.get("confirmed"),
            row.get("minimal"),
            flush=True,
        )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Stage 0's proof of "no plan": each prover on every task of a folder (default:
../shared/benchmarks/unsolvable, the 2016 unsolvability competition tasks), one planner
call each, the provers of one task one after the other.

    python3 benchmarks/provers.py [FOLDER] [--planners fd-blind,lama+blind,...]
        [--timeout S] [--out benchmarks/real/provers.json] [--table]

Each call is `va2pddl plan D P --planner X --timeout S -f json` in its own process, so the
wall time includes reading the task (the same for every prover). A task counts as proved
when the status is `unsolvable` (a proof; `unknown` is an incomplete search).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

from va2pddl.bench.folders import discover
from va2pddl.bench.run import stop

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT.parent / "shared" / "benchmarks" / "unsolvable"
PLANNERS = "fd-blind,lama+blind,fast-downward,symk-opt"


def call(domain: Path, problem: Path, planner: str, timeout: float) -> dict:
    cmd = [sys.executable, "-m", "va2pddl.cli", "plan", str(domain), str(problem)]
    cmd += ["--planner", planner, "--timeout", str(timeout), "-f", "json"]
    start = time.perf_counter()
    # its own session: on a hang, the planners it started die with it
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
    )
    try:
        out, errors = proc.communicate(timeout=timeout + 60)
    except subprocess.TimeoutExpired:
        stop(proc)
        return {"status": "killed", "wall": round(time.perf_counter() - start, 2)}
    wall = round(time.perf_counter() - start, 2)
    try:
        report = json.loads(out)
    except json.JSONDecodeError:
        last = (errors.strip().splitlines() or [""])[-1]
        return {"status": "error", "wall": wall, "error": last}
    return {"status": report["status"], "wall": wall, "planner": report.get("planner")}


def table(rows: dict) -> str:
    if not rows:
        return "(no task)"
    planners = list(next(iter(rows.values())))
    head = ["task", *planners]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for name, by in rows.items():
        cells = [name]
        for p in planners:
            r = by[p]
            mark = "**proof**" if r["status"] == "unsolvable" else r["status"]
            who = f" ({r['planner']})" if r.get("planner") and r["planner"] != p else ""
            cells.append(f"{mark}{who} {r['wall']} s")
        lines.append("| " + " | ".join(cells) + " |")
    total = ["proved; total wall"]
    for p in planners:
        proved = sum(by[p]["status"] == "unsolvable" for by in rows.values())
        wall = sum(by[p]["wall"] for by in rows.values())
        total.append(f"{proved}/{len(rows)}; {wall:.1f} s")
    lines.append("| " + " | ".join(total) + " |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=DEFAULT)
    ap.add_argument("--planners", default=PLANNERS)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks/real/provers.json")
    ap.add_argument("--table", action="store_true", help="print the table of --out and stop")
    args = ap.parse_args()
    if args.table:
        print(table(json.loads(args.out.read_text(encoding="utf-8"))))
        return 0
    rows: dict[str, dict] = {}
    tasks, _ = discover(args.folder)
    for t in tasks:
        name = t.name.split("/", 1)[1]
        rows[name] = {}
        for planner in args.planners.split(","):
            r = call(Path(t.domain), Path(t.problem), planner, args.timeout)
            rows[name][planner] = r
            print(name, planner, r["status"], r["wall"], r.get("planner", ""), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())

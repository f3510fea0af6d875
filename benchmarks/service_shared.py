"""`va2pddl serve` on the competition tasks of ../shared/benchmarks (read from there, never
copied): every unsolvable task and every sixth solvable one, one `/solve` request at a time
to a server with `--time-limit 30`. Records each answer's HTTP status, verdict, whether it is
confirmed, its plan length and virtual steps, and the seconds the request took.

    python3 benchmarks/service_shared.py --out benchmarks/service/shared.json
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import httpx
from serving import start as start_server

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "benchmarks"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "service" / "shared.json")
    a = ap.parse_args()
    tasks = sorted(SHARED.glob("unsolvable/*/*/domain.pddl"))
    tasks += sorted(SHARED.glob("solvable/*/*/domain.pddl"))[::6]
    if not tasks:
        raise SystemExit(f"{SHARED}: no tasks (the shared benchmarks are beside the checkout)")
    server, url = start_server("--time-limit", str(a.time_limit))
    rows = []
    try:
        for domain in tasks:
            problem = domain.parent / "problem.pddl"
            start = time.monotonic()
            r = httpx.post(
                url + "/solve",
                json={"domain": domain.read_text(), "problem": problem.read_text()},
                timeout=a.time_limit + 120,
            )
            answer = r.json()
            e = answer.get("result", {}).get("va2pddl") or {}
            plan = answer.get("result", {}).get("plan") or []
            rows.append(
                {
                    "task": str(domain.parent.relative_to(SHARED)),
                    "http": r.status_code,
                    "status": e.get("status") or answer.get("error", ""),
                    "confirmed": e.get("confirmed"),
                    "steps": len(plan),
                    "virtual_steps": sum(s["kind"] != "normal" for s in plan),
                    "seconds": round(time.monotonic() - start, 1),
                }
            )
            print(json.dumps(rows[-1]), flush=True)
    finally:
        server.terminate()
        server.wait(60)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    result = {"command": " ".join(sys.argv), "server_exit": server.returncode, "rows": rows}
    a.out.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()

"""`va2pddl serve` under concurrent requests (issue 12): N requests at once to /solve, half
the paper's Case 2 (no plan: explained) and half the solvable rooms task, on a server on
127.0.0.1 with the default slots (the cores). Records the wall time of the batch, each
request's latency, and the peak memory of the server with all its workers and planners
(the sum of their resident sets, sampled every 0.1 s).

    python3 benchmarks/service.py --requests 20 --out benchmarks/service/results.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
from serving import start as start_server

ROOT = Path(__file__).resolve().parent.parent
ROOMS = ROOT / "templates" / "rooms"


def _tree_rss(root: int) -> int:
    """Resident bytes of `root` and of every process below it, workers and planners."""
    children: dict[int, list[int]] = {}
    rss: dict[int, int] = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text().rsplit(")", 1)[1].split()
            children.setdefault(int(stat[1]), []).append(int(d.name))
            rss[int(d.name)] = int(stat[21]) * os.sysconf("SC_PAGE_SIZE")
        except (OSError, IndexError, ValueError):
            continue
    total, todo = 0, [root]
    while todo:
        pid = todo.pop()
        total += rss.get(pid, 0)
        todo += children.get(pid, [])
    return total


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--requests", type=int, default=20)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "service" / "results.json")
    a = ap.parse_args()
    server, url = start_server()
    peak = 0
    stop = threading.Event()

    def sample() -> None:
        nonlocal peak
        while not stop.is_set():
            peak = max(peak, _tree_rss(server.pid))
            time.sleep(0.1)

    try:
        time.sleep(3)  # the spare workers warm
        idle = _tree_rss(server.pid)
        threading.Thread(target=sample, daemon=True).start()
        domain = (ROOMS / "domain.va").read_text()
        problems = [
            (ROOMS / ("case2.va" if i % 2 == 0 else "solvable.va")).read_text()
            for i in range(a.requests)
        ]

        def one(problem: str) -> tuple[float, int, str]:
            start = time.monotonic()
            r = httpx.post(url + "/solve", json={"domain": domain, "problem": problem}, timeout=600)
            status = r.json()["result"].get("va2pddl", {}).get("status", "error")
            return time.monotonic() - start, r.status_code, status

        start = time.monotonic()
        with ThreadPoolExecutor(a.requests) as pool:
            answers = list(pool.map(one, problems))
        wall = time.monotonic() - start
        stop.set()
        health = httpx.get(url + "/health").json()
    finally:
        server.terminate()
        server.wait(60)
    latencies = [s for s, _, _ in answers]
    result = {
        "command": " ".join(sys.argv),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}",
        "requests": a.requests,
        "answered_200": sum(code == 200 for _, code, _ in answers),
        "statuses": sorted({s for _, _, s in answers}),
        "wall_s": round(wall, 2),
        "latency_median_s": round(statistics.median(latencies), 2),
        "latency_max_s": round(max(latencies), 2),
        "idle_rss_mb": round(idle / 2**20),
        "peak_rss_mb": round(peak / 2**20),
        "workers_started": health["workers_started"],
        "slots": health["slots"],
        "exit_code": server.returncode,
    }
    print(json.dumps(result, indent=1))
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()

"""Where a large corridor's explanation spends its time (issue 13): `va2pddl explain` of
the bench's corridor (the last key behind its own door, `--no-virtual robAt`), once per
configuration, one after the other in this process, with the planner calls from the JSON
report: each call's wall time, the time inside the planner's processes, and the rest
(va2pddl's own work for the call: building and writing the problem, reading the plan), and
the run's peak memory twice: GNU time's maximum resident set (that of the largest single
process, va2pddl or a planner) and the largest sum over all its processes, sampled every
0.5 s.

    python3 benchmarks/profile_corridor.py --rooms 256 --timeout 600 \
        --configs default no-share --out benchmarks/corridor/profile-256-share.json

Configurations: `default` (the goal-list calls share one translation above
defaults.SHARE_ATOMS reachable atoms), `no-share` (`--no-share`: a translation per call,
the configuration before issue 13), `share` (`--share`), `disabled-guard` (the pruning
switches every semi schema off by `va_disabled_` facts, a fact per reachable atom, as
before `virtual.prune` chose the guard with fewer facts; patched into that one process).
`--solvable` takes the corridor's solvable twin (its door opened by a key within reach),
which stage 0 solves.
`--greedy-skip-reordering` gives the run's fd-greedy the translator option
`--skip-variable-reordering` on the per-call path (patched into the registry of that
one process only).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from va2pddl.bench.worlds import corridor_world

ROOT = Path(__file__).resolve().parent.parent

#: a patch of the process before the CLI runs: fd-greedy's translator told to skip the
#: variable reordering (`--greedy-skip-reordering`)
SKIP_PATCH = """
import dataclasses
from va2pddl.engines import registry
greedy = registry.PLANNERS["fd-greedy"]
registry.PLANNERS["fd-greedy"] = dataclasses.replace(
    greedy, translate_options=(registry.SKIP_REORDERING,))
"""

#: the CLI, run in the process after its patches
CLI = """
import sys
from va2pddl.cli import main
sys.argv = ["va2pddl", *sys.argv[1:]]
main()
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rooms", type=int, default=256)
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--greedy-skip-reordering", action="store_true")
    ap.add_argument("--configs", nargs="+", choices=sorted(FLAGS), default=["default"])
    ap.add_argument("--solvable", action="store_true")
    a = ap.parse_args()
    runs = [profile(a, config) for config in a.configs]
    a.out.parent.mkdir(parents=True, exist_ok=True)
    out = runs[0] if len(runs) == 1 else {"command": runs[0]["command"], "runs": runs}
    a.out.write_text(json.dumps(out, indent=1) + "\n")


def tree_rss_kb(root: int) -> int:
    """The resident memory of `root` and all its descendants now (planners run in sessions
    of their own, so the tree is found by parent ids in /proc)."""
    parent, rss = {}, {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            fields = dict(line.split(":", 1) for line in (d / "status").read_text().splitlines())
        except (OSError, ValueError):
            continue
        parent[int(d.name)] = int(fields.get("PPid", "0"))
        rss[int(d.name)] = int(fields.get("VmRSS", "0 kB").split()[0])
    tree, grown = {root}, True
    while grown:
        more = {pid for pid, pp in parent.items() if pp in tree} - tree
        tree |= more
        grown = bool(more)
    return sum(rss.get(pid, 0) for pid in tree)


#: the patch of the `disabled-guard` config: the pruning's guard always `va_disabled_`
GUARD_PATCH = """
from va2pddl.orchestrate import calls
from va2pddl.virtual import disable
calls.prune = lambda task, semi, reach: disable(task, semi, tuple(sorted(reach, key=str)))
"""
PATCHES = {"disabled-guard": GUARD_PATCH}

#: the `explain` options of each configuration
FLAGS = {
    "default": [],
    "no-share": ["--no-share"],
    "share": ["--share"],
    "disabled-guard": [],
}


def profile(a, config: str) -> dict:
    world = corridor_world(a.rooms, a.solvable)
    with tempfile.TemporaryDirectory() as tmp:
        problem = Path(tmp) / f"corridor{a.rooms}.va"
        problem.write_text(world.problem)
        report = Path(tmp) / "report.json"
        patch = SKIP_PATCH * a.greedy_skip_reordering + PATCHES.get(config, "")
        cli = ["-c", patch + CLI] if patch else ["-m", "va2pddl.cli"]
        command = [
            "/usr/bin/time", "-v", sys.executable, *cli, "explain",
            str(ROOT / "templates" / world.domain), str(problem), "--no-virtual", "robAt",
            "--timeout", str(a.timeout), "--format", "json", "-o", str(report),
            *FLAGS[config],
        ]  # fmt: skip
        start = time.monotonic()
        out, err = Path(tmp) / "stdout", Path(tmp) / "stderr"
        with open(out, "w") as o, open(err, "w") as e_:
            proc = subprocess.Popen(command, stdout=o, stderr=e_, text=True, cwd=tmp)
            total_peak = 0
            while proc.poll() is None:
                total_peak = max(total_peak, tree_rss_kb(proc.pid))
                time.sleep(0.5)
        r = subprocess.CompletedProcess(command, proc.returncode, out.read_text(), err.read_text())
        wall = time.monotonic() - start
        if not report.exists():
            raise SystemExit(f"no report ({r.returncode}): {r.stderr[-2000:]}")
        e = json.loads(report.read_text())
    peak = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
    calls = [
        {
            "stage": c["stage"],
            "purpose": c["purpose"],
            "goal": c["goal"],
            "planner": c["planner"],
            "status": c["status"],
            "wall_s": round(c["seconds"], 1),
            "in_planner_s": round(c["in_planner"], 1),
            "own_s": round(c["seconds"] - c["in_planner"], 1),
        }
        for c in e["calls"]
    ]
    result = {
        "command": "python3 benchmarks/profile_corridor.py " + " ".join(sys.argv[1:]),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        "rooms": a.rooms,
        "solvable": a.solvable,
        "config": config,
        "greedy_skip_reordering": a.greedy_skip_reordering,
        "status": e["status"],
        "reason": e["reason"],
        "goal_list": e["goal_list"],
        "ring": e["ring"],
        "confirmed": e["confirmed"],
        "wall_s": round(wall, 1),
        "in_calls_s": round(sum(c["seconds"] for c in e["calls"]), 1),
        "largest_process_rss_mb": round(int(peak.group(1)) / 1024) if peak else None,
        "all_processes_rss_mb": round(total_peak / 1024),
        "calls": calls,
    }
    print(json.dumps({k: v for k, v in result.items() if k != "calls"}, indent=1), flush=True)
    for c in calls:
        print(c, flush=True)
    return result


if __name__ == "__main__":
    main()

"""Repairs on the flawed templates (issue 11, section 3): for each unsolvable template, the
report with and without the repair search, one after the other in this process, whether a
verified repair was found, and, where the template removes one known element, whether one
of the best three repairs restores it (bench.score.restores).

    python3 benchmarks/repairs_templates.py [--out benchmarks/repairs/templates.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from va2pddl import api
from va2pddl.bench.score import restores
from va2pddl.repair import Bounds

ROOT = Path(__file__).resolve().parent.parent
T = ROOT / "templates"


def _action(name, *effects):
    return {"type": "action", "action": name, "effects": [list(e) for e in effects]}


def _fact(kind, atom):
    pred = atom.split("(")[0]
    return {"type": kind, "predicate": pred, "positive": True, "atom": atom}


#: (domain, problem, the element the flawed file removes, or None where no one element is
#: missing: an object placed where nothing can reach it, a one-way door, a ring of needs)
TASKS = {
    "gripper-no-drop": (
        "pddl/gripper/domain_no_drop.pddl",
        "pddl/gripper/problem.pddl",
        _action("drop", ("at", True), ("free", True), ("carry", False)),
    ),
    "blocksworld-no-stack": (
        "pddl/blocksworld/domain_no_stack.pddl",
        "pddl/blocksworld/problem.pddl",
        _action("stack", ("on", True), ("clear", True), ("handempty", True), ("holding", False)),
    ),
    "logistics-no-load-plane": (
        "pddl/logistics/domain_no_load_plane.pddl",
        "pddl/logistics/problem.pddl",
        _action("load-plane", ("in-plane", True), ("at", False)),
    ),
    "roads-no-load": (
        "pddl/roads/domain_no_load.pddl",
        "pddl/roads/problem.pddl",
        _action("load", ("loaded", True), ("at", False)),
    ),
    "roads-no-unload": (
        "pddl/roads/domain_no_unload.pddl",
        "pddl/roads/problem.pddl",
        _action("unload", ("at", True), ("loaded", False)),
    ),
    "rooms-case1": (
        "rooms/domain_no_open.va",
        "rooms/case1.va",
        _action("openDoor", ("doorStatus", True), ("doorStatus", False)),
    ),
    "greet-lack": ("greet/domain.va", "greet/lack.va", _action("move", ("inRoom", True))),
    "gripper-no-ball-fact": (
        "pddl/gripper/domain.pddl",
        "pddl/gripper/problem_no_ball_fact.pddl",
        _fact("static_fact", "ball(Ball3)"),
    ),
    "logistics-no-city": (
        "pddl/logistics/domain.pddl",
        "pddl/logistics/problem_no_city.pddl",
        _fact("static_fact", "in-city(office2,city2)"),
    ),
    "rooms-case3": (
        "rooms/domain_card.va",
        "rooms/case3.va",
        _fact("static_fact", "isCard(key14)"),
    ),
    "roads-no-way": ("pddl/roads/domain.pddl", "pddl/roads/problem_no_way.pddl", None),
    "logistics-no-truck": (
        "pddl/logistics/domain.pddl",
        "pddl/logistics/problem_no_truck.pddl",
        None,
    ),
    "gripper-nowhere": ("pddl/gripper/domain.pddl", "pddl/gripper/problem_nowhere.pddl", None),
    "blocksworld-cycle": (
        "pddl/blocksworld/domain.pddl",
        "pddl/blocksworld/problem_cycle.pddl",
        None,
    ),
    "rooms-case2": ("rooms/domain.va", "rooms/case2.va", None),
    "rooms-oneway": ("rooms/domain.va", "rooms/oneway.va", None),
    "rooms-one-hand": ("rooms/domain.va", "rooms/one_hand.va", None),
}


def measure(name: str, timeout: float) -> dict:
    d, p, flaw = TASKS[name]
    task = api.load(T / d, T / p)
    walls = {}
    for label, bounds in (("no_repairs", Bounds(max_calls=0)), ("repairs", Bounds())):
        start = time.perf_counter()
        e = api.explain(task, timeout=timeout, repair=bounds)
        walls[label] = round(time.perf_counter() - start, 3)
    report = e.to_dict()
    repair_calls = [c for c in e.calls if c.purpose == "repair"]
    return {
        "task": name,
        "status": e.status,
        "flaw": flaw["type"] if flaw else None,
        "repaired": bool(e.repairs),
        "restores": restores(flaw, report["repairs"]) if flaw else None,
        "best": [r.sentence() for r in e.repairs[:3]],
        "repair_calls": len(repair_calls),
        "repair_seconds": round(sum(c.seconds for c in repair_calls), 3),
        "cut": e.repair_search.cut,
        "wall_no_repairs": walls["no_repairs"],
        "wall": walls["repairs"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks/repairs/templates.json")
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    rows = []
    for name in TASKS:
        row = measure(name, args.timeout)
        print(json.dumps(row))
        rows.append(row)
    flawed = [r for r in rows if r["flaw"]]
    summary = {
        "tasks": len(rows),
        "repaired": sum(r["repaired"] for r in rows),
        "with_known_flaw": len(flawed),
        "restored_in_best_three": sum(bool(r["restores"]) for r in flawed),
        "median_wall_no_repairs": statistics.median(r["wall_no_repairs"] for r in rows),
        "median_wall": statistics.median(r["wall"] for r in rows),
        "median_repair_seconds": statistics.median(r["repair_seconds"] for r in rows),
        "max_repair_seconds": max(r["repair_seconds"] for r in rows),
    }
    print(json.dumps(summary))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"summary": summary, "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()

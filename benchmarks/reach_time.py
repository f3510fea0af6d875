"""Relaxed reachability two ways, on the same tasks in one run (issue 13): the Datalog model
alone (`reach.relaxed_reachable`, engines/fd_model.py), and Fast Downward's whole translator
with `--keep-unimportant-variables`, whose SAS file's atoms reach.py read before.

    python3 benchmarks/reach_time.py --rooms 64 128 256 512 \
        --real ../shared/benchmarks/unsolvable --out benchmarks/corridor/reach-time.json

Per task: each way's wall seconds (both with the writing of the PDDL files) and atom
count, and the atoms that only the model has (the SAS file leaves out the atoms that never
change, and values its domain transition graphs cannot reach). The model must have every
atom that the SAS file has; the exit code
is 1 where it does not.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from unified_planning.exceptions import UPException

from va2pddl import api
from va2pddl.bench.worlds import corridor_world
from va2pddl.engines import sas
from va2pddl.model import Task
from va2pddl.pddl.build import to_up
from va2pddl.reach import relaxed_reachable

ROOT = Path(__file__).resolve().parent.parent
_ATOM = re.compile(r"^Atom (.*)$")


def translator_atoms(task: Task) -> tuple[set[str], float]:
    """The dynamic atoms of the whole translator's SAS file (`engines/sas.py`, which keeps
    every variable), in the DSL's names."""
    assert task.problem is not None
    empty = Task(task.domain, replace(task.problem, goal=()))
    t = sas.translate(to_up(empty, task.domain.actions, name="reach"), (), None)
    assert isinstance(t, sas.Translated), t
    found = set()
    for m in filter(None, map(_ATOM.match, t.values)):
        pred, _, args = m.group(1).partition("(")
        try:
            names = [t.writer.get_item_named(pred).name]
            names += [
                t.writer.get_item_named(x.strip()).name for x in args.rstrip(")").split(",") if x
            ]
        except UPException:  # the translator's own atoms (new-axiom@0)
            continue
        found.add(f"{names[0]}({','.join(names[1:])})")
    return found, t.seconds


def measure(name: str, task: Task) -> dict:
    t_atoms, t_s = translator_atoms(task)
    start = time.perf_counter()
    m, _inside = relaxed_reachable(task)
    m_s = time.perf_counter() - start
    assert m is not None, name
    m_atoms = {str(a) for a in m}
    row = {
        "task": name,
        "model_s": round(m_s, 2),
        "model_atoms": len(m_atoms),
        "translator_s": round(t_s, 2),
        "translator_atoms": len(t_atoms),
        "only_in_model": len(m_atoms - t_atoms),
        "only_in_translator": sorted(t_atoms - m_atoms),
    }
    print(json.dumps(row), flush=True)
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rooms", type=int, nargs="*", default=[])
    ap.add_argument("--real", type=Path, help="a folder of <domain>/<problem>/ tasks")
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in a.rooms:
            world = corridor_world(n)
            problem = Path(tmp) / f"corridor{n}.va"
            problem.write_text(world.problem)
            task = api.load(ROOT / "templates" / world.domain, problem)
            rows.append(measure(f"corridor-{n}", task))
    if a.real is not None:
        for folder in sorted(p for p in a.real.glob("*/*") if (p / "domain.pddl").exists()):
            task = api.load(folder / "domain.pddl", folder / "problem.pddl")
            rows.append(measure(f"{folder.parent.name}/{folder.name}", task))
    out = {
        "command": "python3 benchmarks/reach_time.py " + " ".join(sys.argv[1:]),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        "rows": rows,
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(out, indent=1) + "\n")
    return 1 if any(r["only_in_translator"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())

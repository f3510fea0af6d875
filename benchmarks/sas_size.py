"""The size of the SAS task that a corridor's goal-list calls share (issue 13): reachable
atoms, variables, and operators by schema, with the translator's seconds.

    python3 benchmarks/sas_size.py 64 128

Each corridor (the bench's, `--no-virtual robAt`) is pruned as the fast mode prunes it,
and its stage-2 task is translated as `engines/sas.py` translates it, in this process.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from collections import Counter
from dataclasses import replace
from pathlib import Path

from va2pddl import api
from va2pddl.bench.worlds import corridor_world
from va2pddl.engines import PLANNERS, sas
from va2pddl.engines.solve import solve
from va2pddl.ground_kinds import ground_kinds
from va2pddl.model import Task
from va2pddl.orchestrate import Caller
from va2pddl.pddl.build import to_up
from va2pddl.virtual import asked_for, of_use

ROOT = Path(__file__).resolve().parent.parent


def size(rooms: int) -> dict:
    world = corridor_world(rooms)
    with tempfile.TemporaryDirectory() as tmp:
        problem = Path(tmp) / "corridor.va"
        problem.write_text(world.problem)
        task = api.load(ROOT / "templates" / world.domain, problem)
    vset = api.virtual(task, None, ("robAt",))
    task, vset = ground_kinds(task, vset)
    p = PLANNERS["fd-greedy"]
    c = Caller(task, vset, solve, p, prune=True, share=True)
    base, virtual = c._pruned_base(2)
    kept = of_use(virtual, asked_for(task))
    assert base.problem is not None and task.problem is not None
    whole = Task(base.domain, replace(base.problem, goal=task.problem.goal))
    t = sas.translate(to_up(whole, task.domain.actions + kept), p.shared_translate_options, None)
    assert isinstance(t, sas.Translated), t
    return {
        "rooms": rooms,
        "reachable_atoms": c._reachable,
        "variables": len({v for v, _ in t.values.values()}),
        "operators": len(t.operators),
        "by_schema": dict(Counter(name.split()[0] for name, _s, _e in t.operators)),
        "translate_s": round(t.seconds, 1),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rooms", type=int, nargs="+")
    for n in ap.parse_args().rooms:
        print(json.dumps(size(n)), flush=True)


if __name__ == "__main__":
    main()

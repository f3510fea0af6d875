"""How long va2pddl takes to write the PDDL of a generated rooms world.

Run:  python3 benchmarks/write_pddl.py  (writes benchmarks/write_pddl.json)

It times each stage (parse, model, UP problem, PDDL text) on corridors of the rooms world,
and the text written through UP's plain Problem, whose initial_values enumerates every
ground atom, for comparison at the sizes where that still ends in reasonable time.
"""

from __future__ import annotations

import json
import platform
import sys
import time
from pathlib import Path

from unified_planning.io import PDDLWriter
from unified_planning.model import Problem

from va2pddl.bench.worlds import corridor
from va2pddl.dsl.parser import parse, parse_file
from va2pddl.model import build
from va2pddl.pddl.build import to_up

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = ROOT / "templates" / "rooms" / "domain.va"
SIZES = (5, 10, 15, 30, 70, 200)
PLAIN_UP_SIZES = (5, 10, 15)  # it enumerates every ground atom: O(objects^3) here


def _timed(fn):
    start = time.perf_counter()
    value = fn()
    return value, time.perf_counter() - start


def measure(rooms: int) -> dict:
    domain_spec = parse_file(DOMAIN)
    spec, t_parse = _timed(lambda: domain_spec.merge(parse(corridor(rooms), "corridor.va")))
    task, t_model = _timed(lambda: build(spec))
    problem, t_up = _timed(lambda: to_up(task))
    writer = PDDLWriter(problem)
    (domain_text, problem_text), t_write = _timed(
        lambda: (writer.get_domain(), writer.get_problem())
    )
    row = {
        "rooms": rooms,
        "facts": len(task.problem.init),
        "objects": len(task.objects),
        "parse_s": round(t_parse, 4),
        "model_s": round(t_model, 4),
        "up_problem_s": round(t_up, 4),
        "write_s": round(t_write, 4),
        "total_s": round(t_parse + t_model + t_up + t_write, 4),
        "problem_bytes": len(problem_text),
    }
    if rooms in PLAIN_UP_SIZES:
        plain = Problem.clone(problem)  # a plain UP Problem with the same content
        assert type(plain) is Problem
        text, t_plain = _timed(lambda: PDDLWriter(plain).get_problem())
        row["plain_up_write_s"] = round(t_plain, 4)
        row["same_text"] = text == problem_text
    return row


def main() -> None:
    rows = [measure(n) for n in SIZES]
    result = {
        "command": "python3 benchmarks/write_pddl.py",
        "machine": f"{platform.machine()}, {platform.processor() or 'unknown cpu'}, "
        f"Python {platform.python_version()}",
        "rows": rows,
    }
    out = ROOT / "benchmarks" / "write_pddl.json"
    out.write_text(json.dumps(result, indent=2) + "\n")
    for r in rows:
        print(r, file=sys.stderr)
    print(out)


if __name__ == "__main__":
    main()

"""relaxed_reachable(task) -> atoms: what the normal actions reach when deletes are ignored.

Computed by the relaxed model of Fast Downward's translator (the Datalog model with which it
proves a goal unreachable before any search), in a process of its own
(`engines/fd_model.py`), on the task with an empty goal: every fluent atom of that model.
That is the delete relaxation exactly, and more than the SAS file of the whole translator
lists, which drops the atoms that never change (true at the start and never deleted) and
the values its domain transition graphs cannot reach. The whole translator also
instantiates, encodes and simplifies every operator: on a 512-room corridor it took 91 s,
the model alone 12 s and 0.5 GB (issue 13).

Why (issue 4, "fast at scale"): a semi virtual action `X_e_s` for an atom s that normal
actions reach anyway is a shortcut the heuristics love and the explanation rarely needs,
and with it a search explores the whole normal state space before it trusts a virtual
step. The orchestrator's `prune` switches such actions off, and calls again without the
pruning where a pruned call finds no plan, so that no explanation is lost to it.
"""

from __future__ import annotations

import re
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from unified_planning.exceptions import UPException
from unified_planning.io import PDDLWriter

from .dsl.syntax import Atom, Const
from .engines.sas import run
from .model import Task
from .pddl.build import to_up

_ATOM = re.compile(r"^([^(]+)\((.*)\)$")


def relaxed_reachable(
    task: Task, timeout: float | None = None
) -> tuple[frozenset[Atom] | None, float]:
    """The dynamic atoms reachable in the delete relaxation (None if the translator failed
    or ran out of time: then nothing is pruned), and the seconds the translator took."""
    assert task.problem is not None
    p = task.problem
    empty_goal = Task(task.domain, replace(p, goal=()))
    up_problem = to_up(empty_goal, task.domain.actions, name="reach")
    writer = PDDLWriter(up_problem)
    with tempfile.TemporaryDirectory(prefix="va2pddl-reach-") as tmp:
        d, pr, out = (Path(tmp) / n for n in ("domain.pddl", "problem.pddl", "output"))
        d.write_text(writer.get_domain())
        pr.write_text(writer.get_problem())
        cmd = [sys.executable, "-m", "va2pddl.engines.fd_model", str(d), str(pr), str(out)]
        start = time.perf_counter()
        ok = run(cmd, timeout) == 0
        seconds = time.perf_counter() - start
        if not ok or not out.exists():
            return None, seconds
        lines = out.read_text().splitlines()
    atoms = set()
    for line in lines:
        m = _ATOM.match(line)
        if m is None:
            continue
        try:
            fluent = writer.get_item_named(m.group(1))
            args = [writer.get_item_named(a.strip()) for a in m.group(2).split(",") if a.strip()]
        except UPException:
            continue  # the translator's own atoms (new-axiom@0)
        atoms.add(Atom(fluent.name, tuple(Const(a.name) for a in args)))
    return frozenset(atoms), seconds

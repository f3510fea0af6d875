"""relaxed_reachable(task) -> atoms: what the normal actions reach when deletes are ignored.

Computed by the relaxed model of Fast Downward's translator (the Datalog model with which it
proves a goal unreachable before any search), in a process of its own
(`engines/fd_model.py`): every fluent atom of that model, and whether it reaches the goal.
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

import json
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from unified_planning.exceptions import UPException
from unified_planning.io import PDDLWriter

from .dsl.syntax import Atom, Const
from .engines.sas import run
from .model import Action, Task
from .pddl.build import to_up


@dataclass(frozen=True)
class Relaxed:
    """What the delete relaxation reaches from the start with the normal actions."""

    atoms: frozenset[Atom]  # the dynamic atoms
    goal_reachable: bool  # the task's goal; False is a proof that no plan exists


def relaxed_model(
    task: Task, timeout: float | None = None, actions: tuple[Action, ...] | None = None
) -> tuple[Relaxed | None, float]:
    """The relaxed model of the task with `actions` (default: its domain's normal actions);
    None if it was not computed within `timeout`, or failed (then nothing is pruned), and
    the seconds it took."""
    assert task.problem is not None
    writer = PDDLWriter(to_up(task, actions or task.domain.actions, name="reach"))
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
        found = json.loads(out.read_text())
    atoms = set()
    for pred, *names in found["atoms"]:
        try:
            fluent = writer.get_item_named(pred)
            args = [writer.get_item_named(a) for a in names]
        except UPException:
            continue  # the translator's own atoms (new-axiom@0)
        atoms.add(Atom(fluent.name, tuple(Const(a.name) for a in args)))
    return Relaxed(frozenset(atoms), bool(found["goal_reachable"])), seconds


def relaxed_reachable(
    task: Task, timeout: float | None = None
) -> tuple[frozenset[Atom] | None, float]:
    """The dynamic atoms of `relaxed_model` (None where it found none)."""
    found, seconds = relaxed_model(task, timeout)
    return (None if found is None else found.atoms), seconds

"""reach.py: the dynamic atoms of the delete relaxation, from Fast Downward's relaxed model
(engines/fd_model.py)."""

from __future__ import annotations

import subprocess
import sys

from va2pddl.dsl.syntax import Atom, Const
from va2pddl.reach import relaxed_reachable

from .conftest import load


def _atoms(*texts: str) -> set[Atom]:
    found = set()
    for t in texts:
        pred, args = t.rstrip(")").split("(")
        found.add(Atom(pred, tuple(Const(a) for a in args.split(",") if a)))
    return found


def test_case2_reaches_its_start_and_the_rooms_behind_open_doors():
    # By hand: the start's dynamic facts hold; doors 01 and 13 are open, so the robot gets
    # to room1 and room3; door34's key lies behind door34 and no other door has a key, so
    # no door opens, no key is held, and nothing else is reached.
    task = load("rooms-case2")
    reach, seconds = relaxed_reachable(task)
    assert reach is not None and seconds > 0
    dynamic = {p.name for p in task.domain.dynamic}
    start = {a for a in task.problem.init if a.pred in dynamic}
    assert reach == start | _atoms("robAt(room1)", "robAt(room3)")


def test_an_atom_that_never_changes_is_reachable():
    # the whole translator's SAS file drops doorStatus(door12, closed): no action changes it
    reach, _ = relaxed_reachable(load("rooms-case2"))
    assert reach is not None and _atoms("doorStatus(door12,closed)") <= reach


def test_no_model_within_the_time_limit_prunes_nothing():
    reach, _ = relaxed_reachable(load("rooms-case2"), timeout=0.001)
    assert reach is None


def test_the_model_process_fails_loudly_on_a_missing_file(tmp_path):
    cmd = [sys.executable, "-m", "va2pddl.engines.fd_model"]
    cmd += [str(tmp_path / "none.pddl"), str(tmp_path / "none.pddl"), str(tmp_path / "out")]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode != 0 and not (tmp_path / "out").exists()

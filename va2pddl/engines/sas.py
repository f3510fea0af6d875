"""Translate once, search many times (issue 13): one Fast Downward SAS task whose goal and
switched-off operators change between the calls of a run.

The goal-list calls of stage 2 differ only in their goal and in which ground virtual
actions are off (Sec. 5.1 step 2), yet through UP each call runs Fast Downward's translator
again, and on a 256-room corridor the translator was most of every call. So the task with
all its virtual actions on is translated once, with `--keep-unimportant-variables` (the
translator's filtering would drop the variables that only a later goal reads), and each
call writes that SAS file with its own goal and without its switched-off operators, and
runs only Fast Downward's search on it. The plan is replayed by UP's validator on the
call's own UP problem, as on the UP path.

This is the one module that runs Fast Downward's driver on a SAS file; tests/test_sas.py
checks it against the UP path on the same tasks.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path

from unified_planning.engines import PlanGenerationResult
from unified_planning.engines import PlanGenerationResultStatus as S
from unified_planning.exceptions import UPException
from unified_planning.io import PDDLWriter
from unified_planning.model import Problem
from unified_planning.plans import ActionInstance, SequentialPlan

from . import deferred
from .outcome import Outcome
from .registry import Planner
from .up_inside import kill_group

deferred.settle()  # UP's engines are imported: ConfigSpace is the real one from here on

#: the translator option that keeps every variable, whatever the goal it is translated with
KEEP_VARIABLES = "--keep-unimportant-variables"

#: a ground literal: predicate, truth, arguments (the DSL's names)
Literal = tuple[str, bool, tuple[str, ...]]
#: a ground action: name and arguments (the DSL's names)
Ground = tuple[str, tuple[str, ...]]

_OPERATOR = re.compile(r"begin_operator\n([^\n]*)\n")

#: Fast Downward's exit codes (fast-downward.org/ExitCodes), as UP's engine reads them
_EXIT = {10: S.UNSOLVABLE_PROVEN, 11: S.UNSOLVABLE_PROVEN, 12: S.UNSOLVABLE_INCOMPLETELY}
_EXIT |= {13: S.UNSOLVABLE_INCOMPLETELY, 21: S.TIMEOUT, 23: S.TIMEOUT}
_EXIT |= {20: S.MEMOUT, 22: S.MEMOUT, 24: S.MEMOUT}


def driver() -> Path:
    """Fast Downward's driver, as up-fast-downward ships it."""
    return Path(str(files("up_fast_downward").joinpath("downward/fast-downward.py")))


def search_config(p: Planner) -> str | None:
    """The search of a Fast Downward configuration that can run on a SAS file (None: the
    planner is no such configuration, and takes the UP path)."""
    if p.engine != "fast-downward" or p.members:
        return None
    return dict(p.params).get("fast_downward_search_config")


@dataclass
class Translated:
    """A SAS task, cut into the parts a call rewrites."""

    writer: PDDLWriter  # PDDL names (the SAS file's) to the UP problem's items
    text: str
    goal_at: tuple[int, int]  # the goal section, and the operators' count after it
    operators: list[tuple[str, int, int]]  # each operator's name line and its span
    values: dict[str, tuple[int, int]]  # "Atom p(a, b)" -> variable, value
    seconds: float  # in the translator

    def literal(self, lit: Literal) -> tuple[int, int] | None:
        """The variable and value of a ground literal (None: not in this SAS task)."""
        pred, positive, args = lit
        try:
            name = self.writer.get_pddl_name(self.writer.problem.fluent(pred))
            names = [self.writer.get_pddl_name(self.writer.problem.object(a)) for a in args]
        except (UPException, KeyError, ValueError):
            return None
        return self.values.get(
            f"{'Atom' if positive else 'NegatedAtom'} {name}({', '.join(names)})"
        )

    def has(self, literals: tuple[Literal, ...]) -> bool:
        """Every literal is in this SAS task (else `search` answers None)."""
        return all(self.literal(lit) is not None for lit in literals)

    def operator(self, g: Ground) -> str:
        """The SAS name line of a ground action."""
        w = self.writer
        words = [w.get_pddl_name(w.problem.action(g[0]))]
        words += [w.get_pddl_name(w.problem.object(a)) for a in g[1]]
        return " ".join(words)

    def all_but(self, schemas: set[str], allowed: frozenset[Ground]) -> set[str] | None:
        """The SAS names of the operators of the named schemas other than the `allowed`
        ground actions; None where an allowed one is not in this task."""
        w = self.writer
        names = {w.get_pddl_name(a) for a in w.problem.actions if a.name in schemas}
        try:
            keep = {self.operator(g) for g in allowed}
        except UPException:  # an action or object the translated task does not have
            return None
        present = {name for name, _s, _e in self.operators}
        if len(keep) < len(allowed) or not keep <= present:
            return None
        return {n for n in present if n.split(" ", 1)[0] in names} - keep

    def write(self, path: Path, goal: list[tuple[int, int]], off: set[str]) -> None:
        """The task with `goal` and without the operators named in `off`."""
        start, end = self.goal_at
        kept = [(s, e) for name, s, e in self.operators if name not in off]
        with open(path, "w") as f:
            f.write(self.text[:start])
            f.write(f"begin_goal\n{len(goal)}\n")
            f.writelines(f"{var} {val}\n" for var, val in goal)
            f.write(f"end_goal\n{len(kept)}\n")
            for s, e in kept:
                f.write(self.text[s:e])
            f.write(self.text[self.operators[-1][2] if self.operators else end :])


def translate(
    problem: Problem, options: tuple[str, ...], timeout: float | None
) -> Translated | Outcome:
    """Run Fast Downward's translator once on `problem`, keeping every variable; an Outcome
    (timeout or error) where it did not end with a SAS file."""
    writer = PDDLWriter(problem)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="va2pddl-sas-") as tmp:
        d, pr, sas = (Path(tmp) / n for n in ("domain.pddl", "problem.pddl", "output.sas"))
        d.write_text(writer.get_domain())
        pr.write_text(writer.get_problem())
        cmd = [sys.executable, str(driver()), "--translate", "--sas-file", str(sas), str(d)]
        cmd += [str(pr), "--translate-options", KEEP_VARIABLES, *options]
        code = run(cmd, timeout, Path(tmp) / "log")
        seconds = time.perf_counter() - start
        if code is None:
            return Outcome("timeout", "", seconds=seconds, reason="the time limit was reached")
        if code != 0 or not sas.exists():
            return Outcome("error", "", seconds=seconds, reason=f"translator exit code {code}")
        text = sas.read_text()
    try:
        return _cut(text, writer, seconds)
    except ValueError as e:  # a SAS file of another format version: the UP path
        return Outcome("error", "", seconds=seconds, reason=f"the SAS file was not read: {e}")


def _cut(text: str, writer: PDDLWriter, seconds: float) -> Translated:
    values: dict[str, tuple[int, int]] = {}
    start = text.index("begin_goal\n")
    lines = text[:start].split("\n")  # the variables: a small part of the text
    var = -1
    i = 0
    while i < len(lines) - 1:
        if lines[i] == "begin_variable":
            var += 1
            count = int(lines[i + 3])
            for value in range(count):
                values[lines[i + 4 + value]] = (var, value)
            i += 4 + count
        else:
            i += 1
    end = text.index("end_goal\n", start) + len("end_goal\n")
    count_end = text.index("\n", end) + 1
    starts = [(m.group(1), m.start()) for m in _OPERATOR.finditer(text, count_end)]
    if starts and starts[0][1] != count_end:
        raise ValueError("unexpected text before the operators")
    ends = [s for _n, s in starts[1:]]
    if starts:
        ends.append(text.index("end_operator\n", starts[-1][1]) + len("end_operator\n"))
    operators = [(name, s, e) for (name, s), e in zip(starts, ends, strict=True)]
    expected = int(text[end:count_end])
    if len(operators) != expected:
        raise ValueError(f"read {len(operators)} operators of {expected}")
    return Translated(writer, text, (start, count_end), operators, values, seconds)


def search(
    t: Translated,
    problem: Problem,
    goal: tuple[Literal, ...],
    off: set[str],
    p: Planner,
    timeout: float | None,
) -> Outcome | None:
    """Search `t` with planner `p` for `goal`, without the operators named in `off` (their
    SAS names: `Translated.operator`); the plan is checked on `problem`, the call's own UP
    problem. None: the goal is not in the SAS task (the caller then takes the UP path)."""
    from .solve import outcome_of  # solve.py imports UP's engines: only when planning

    config = search_config(p)
    assert config is not None, f"{p.name} is no Fast Downward search"
    pairs = [t.literal(lit) for lit in goal]
    if any(x is None for x in pairs):
        return None
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="va2pddl-search-") as tmp:
        sas, plan = Path(tmp) / "task.sas", Path(tmp) / "sas_plan"
        t.write(sas, [x for x in pairs if x is not None], off)
        cmd = [sys.executable, str(driver()), "--plan-file", str(plan), str(sas)]
        cmd += ["--search", config]
        searching = time.perf_counter()
        code = run(cmd, timeout, Path(tmp) / "log")
        inside = time.perf_counter() - searching
        log = (Path(tmp) / "log").read_text(errors="replace")
        steps = _plan(problem, t.writer, plan) if code == 0 and plan.exists() else None
    if code is None:
        status = S.TIMEOUT
    elif code in (0, 1, 2, 3):
        status = S.SOLVED_SATISFICING if steps is not None else S.UNSOLVABLE_INCOMPLETELY
    else:
        status = _EXIT.get(code, S.INTERNAL_ERROR)
    result = PlanGenerationResult(status, steps, p.engine, log_messages=[])
    return outcome_of(problem, p, result, log, time.perf_counter() - start, inside)


def _plan(problem: Problem, writer: PDDLWriter, path: Path) -> SequentialPlan:
    """The plan file's steps as actions of `problem` (the call's own UP problem)."""
    steps = []
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line.startswith("("):
            continue
        words = line.strip("()").split()
        action = problem.action(writer.get_item_named(words[0]).name)
        args = [problem.object(writer.get_item_named(a).name) for a in words[1:]]
        steps.append(ActionInstance(action, args))
    return SequentialPlan(steps)


def run(cmd: list[str], timeout: float | None, log: Path | None = None) -> int | None:
    """Run Fast Downward in its own process group, its output to `log` (None: nowhere);
    its exit code, None on a timeout. On a timeout or an interrupt the whole group is
    killed, so no process is left behind."""
    with open(log if log is not None else os.devnull, "w") as out:
        proc = subprocess.Popen(
            cmd, stdout=out, stderr=subprocess.STDOUT, start_new_session=True, env=os.environ
        )
        try:
            return proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None
        finally:
            kill_group(proc)
            proc.wait()

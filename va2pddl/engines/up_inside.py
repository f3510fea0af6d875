"""The two places where va2pddl reaches inside a UP engine, kept here so that an upgrade of
unified-planning or up-fast-downward breaks one module loudly (tests/test_engines.py).

1. Fast Downward's driver writes its translated task `output.sas` into the working
   directory, so two calls in one directory overwrite each other's task (seen as plans
   that do not validate when two benchmark jobs ran at once). UP runs the driver in the
   caller's directory and has no option for it, and changing the directory of the whole
   process would break calls made side by side in threads. So the driver is given
   `--sas-file` beside UP's own plan file, in UP's private temporary folder.
2. UP starts a planner in its own session and keeps the process in `engine._process`; on an
   interrupt its whole process group must die with us.
3. The members of a race (engines.solve) take turns at UP's shared expressions: a call
   holds the turn while UP writes its PDDL files and while UP reads its plan, and gives it
   up while its planner runs. UP's PDDL planners do the first before they ask for the
   command (`_get_cmd`) and the second in `_plan_from_file`.
4. UP gives a PDDL planner's process the whole `timeout`, counted from the process's
   start, after UP wrote the PDDL files (and, in a race, after the call waited for its
   turn). On bag-gripper of the unsolvability competition that was 1.1 s past the limit
   of every call. `within_deadline` makes the process get what is left of the call's
   limit, counted from when the call began (`pddl_planner.run_command` reads it).
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable

from unified_planning.engines import pddl_planner

_DRIVER = "fast-downward.py"


def private_sas_file(engine) -> None:
    """Make a Fast Downward engine write `output.sas` beside its plan file."""
    get_cmd = getattr(engine, "_get_cmd", None)
    if get_cmd is None:
        return

    def cmd(domain: str, problem: str, plan: str) -> list[str]:
        words = list(get_cmd(domain, problem, plan))
        driver = next((i for i, w in enumerate(words) if str(w).endswith(_DRIVER)), None)
        if driver is None or "--sas-file" in words:
            return words
        sas = os.path.join(os.path.dirname(plan), "output.sas")
        return words[: driver + 1] + ["--sas-file", sas] + words[driver + 1 :]

    engine._get_cmd = cmd


def kill(engine) -> None:
    """Kill the planner's process group (UP starts it in its own session)."""
    proc = getattr(engine, "_process", None)
    if proc is not None:
        kill_group(proc)


def kill_group(proc: subprocess.Popen) -> None:
    """SIGKILL to a running process started with `start_new_session`, and its children."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def take_turns(engine, give: Callable[[], None], take: Callable[[], None]) -> bool:
    """`give` once the PDDL files are written, `take` before the plan is read. False for an
    engine that is no PDDL planner of UP (it then keeps its turn throughout)."""
    get_cmd = getattr(engine, "_get_cmd", None)
    read_plan = getattr(engine, "_plan_from_file", None)
    if get_cmd is None or read_plan is None:
        return False

    def cmd(*args):
        words = get_cmd(*args)
        give()
        return words

    def plan(*args):
        take()
        return read_plan(*args)

    engine._get_cmd, engine._plan_from_file = cmd, plan
    return True


_RUN_COMMAND = pddl_planner.run_command


def within_deadline(engine, deadline: float | None) -> None:
    """The planner process of `engine` gets what is left until `deadline` (a
    `time.perf_counter()` time), where UP would give it the whole timeout from its own
    start (point 4)."""
    if deadline is None:
        return
    engine._va2pddl_deadline = deadline
    pddl_planner.run_command = _run_command


def _run_command(engine, cmd, output_stream=None, timeout=None):
    deadline = getattr(engine, "_va2pddl_deadline", None)
    if deadline is not None and timeout is not None:
        timeout = max(min(timeout, deadline - time.perf_counter()), 0.01)
    return _RUN_COMMAND(engine, cmd, output_stream=output_stream, timeout=timeout)

"""When the `va2pddl` process began, so that `explain --timeout` counts Python's start and
the CLI's imports too (about 0.2 to 0.3 s), as a user's clock does.

The console entry point (`cli.main`) calls `mark()` first. The first command of that
process then counts its limit from the process's start (`take()`); a command run
in-process, as the tests run the app, or any later one, counts from its own start. The
age is read from /proc (Linux); elsewhere, or past MAX_AGE, it is 0, and the limit
counts from `mark()`. `explain` and `explain-plan` (whose --timeout bounds its --confirm
calls) take it.
"""

from __future__ import annotations

import os
import time

_began: float | None = None  # perf_counter() at the process's start, until taken


#: an age past this is no Python start: the process was forked long before it became
#: va2pddl (a wrapper that waits, then execs it), and the limit counts from `mark()`
MAX_AGE = 5.0


def process_age() -> float:
    """Seconds since this process was started, from /proc; 0.0 where that is not known or
    is past MAX_AGE."""
    try:
        with open("/proc/self/stat") as f:
            stat = f.read()
        with open("/proc/uptime") as f:
            uptime = float(f.read().split()[0])
        # the command name, field 2, is in parentheses and may hold spaces: field 22,
        # the start in clock ticks after boot, is the 20th after the last ')'
        ticks = int(stat.rsplit(")", 1)[1].split()[19])
        age = max(uptime - ticks / os.sysconf("SC_CLK_TCK"), 0.0)
    except (OSError, ValueError, IndexError):
        return 0.0
    return age if age <= MAX_AGE else 0.0


def mark() -> None:
    """Record the process's start (call once, first thing in the console entry point)."""
    global _began
    _began = time.perf_counter() - process_age()


def take() -> float:
    """The start a command's limit counts from: the process's start for the first command
    after `mark()`, else now (perf_counter's clock)."""
    global _began
    began, _began = _began, None
    return time.perf_counter() if began is None else began

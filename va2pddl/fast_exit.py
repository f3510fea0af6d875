"""finish(code): end the `va2pddl` process without Python's teardown of its modules (issue 12).

A planning command holds UP, its engine plugins, networkx, pyparsing and lark: freeing
them one object at a time when the interpreter ends took about 0.2 to 0.3 s of `explain`'s
wall on the paper's Case 1 (benchmarks/startup.py), after the report was printed. Where
no other thread runs, `finish` does what the end of the interpreter would do that matters
to a user, in the same order: the atexit callbacks (weakref finalizers such as those of
temporary folders, logging's flush), then the standard streams are flushed, and then
the process ends with `os._exit`. Anywhere else, and for an exit code that is not a number
(which Python prints), the interpreter ends as usual.
"""

from __future__ import annotations

import atexit
import os
import sys
import threading


def finish(code: object) -> None:
    """End the process with `code` (a SystemExit's code: None is 0)."""
    if code is None:
        code = 0
    if not isinstance(code, int) or threading.active_count() > 1:
        raise SystemExit(code)
    run_exitfuncs = getattr(atexit, "_run_exitfuncs", None)
    if run_exitfuncs is None:  # not CPython: the usual end
        raise SystemExit(code)
    run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe or stream: nothing more to write
            pass
    os._exit(code)

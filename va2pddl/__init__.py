"""va2pddl: explain why a classical planner finds no plan, with virtual actions.

The pipeline (one sub-package or module per stage, imports flow one way):
dsl -> model -> virtual -> pddl -> engines -> orchestrate -> explain -> report.
"""

import time as _time

__version__ = "0.1.0"

#: when the process began to import va2pddl: `explain --timeout` counts from here, so that
#: reading the files is inside the limit
STARTED = _time.perf_counter()

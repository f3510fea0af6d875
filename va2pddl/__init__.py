"""va2pddl: explain why a classical planner finds no plan, with virtual actions.

The pipeline (one sub-package or module per stage, imports flow one way):
dsl -> model -> virtual -> pddl -> engines -> orchestrate -> explain -> report.
"""

__version__ = "0.1.0"

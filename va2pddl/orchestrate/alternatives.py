"""alternatives(caller, run, k) -> further runs, each naming a cause the others did not.

After a run, the ground virtual actions its plan used are switched off and the virtual
stages run again (stage 0's "no plan" holds still), until a run names no literal that an
earlier one did not (as a virtual step, a ring atom, a subgoal reached alone, a literal no
action makes so, an unmet static fact or a missing one), reaches no verdict, or k runs are
made (issue 11, section 2).
"""

from __future__ import annotations

from dataclasses import replace

from ..dsl.syntax import Atom, Not
from ..model import FULL, SEMI
from ..virtual import VirtualSet, disable
from .calls import Caller
from .run import Run
from .stages import Found, orchestrate


def used_literals(c: Caller, run: Run) -> tuple[Atom | Not, ...]:
    """The literals the run's virtual steps make so, each once, in plan order."""
    return tuple(dict.fromkeys(c.virtual.literals(run.plan or ()).values()))


def cause_literals(c: Caller, run: Run) -> set[Atom | Not]:
    """Every literal the run names as part of its cause."""
    out: set[Atom | Not] = set(used_literals(c, run)) | set(run.no_action)
    out |= {lit for g in run.ring or () for lit in g}
    out |= set(run.reached_alone or ())
    out |= {a for f in run.findings for a in f.unmet}
    out |= {Not(a) for f in run.findings for a in f.holding}
    out |= {run.missing.fact, *run.missing.others} if run.missing else set()
    return out


def alternatives(c: Caller, first: Run, k: int) -> list[Run]:
    """Up to k - 1 runs after `first`, within the caller's time limits."""
    assert c.task.problem is not None
    goal = first.goal_subset or c.task.problem.goal
    runs: list[Run] = []
    off: set[Atom | Not] = set()
    named = cause_literals(c, first)
    run, caller = first, c
    while len(runs) < k - 1:
        new = tuple(lit for lit in used_literals(caller, run) if lit not in off)
        if not new:
            break
        off.update(new)
        task, actions = disable(caller.task, caller.virtual.all, new)
        vset = VirtualSet(
            tuple(a for a in actions if a.kind == FULL),
            tuple(a for a in actions if a.kind == SEMI),
            c.virtual.c,
            c.virtual.n,
        )
        caller = replace(
            caller,
            task=task,
            virtual=vset,
            calls=[],
            goal_subset=False,
            missing_fact=False,  # the same task's facts: the first run has asked already
            _pruned=None,
            _unblocked=None,
        )
        c.progress(f"alternative {len(runs) + 2}: without {', '.join(map(str, new))}")
        run = orchestrate(caller, Found(goal_list=(goal,), goal=goal))
        # the first run's proofs hold here too (the same normal actions and initial state):
        # each of these facts, added alone, gives no plan (Run.futile)
        run = replace(run, futile=run.futile | first.futile)
        cause = cause_literals(caller, run)
        if run.verdict in ("solved", "unexplained") or cause <= named:
            break
        named |= cause
        runs.append(run)
    return runs

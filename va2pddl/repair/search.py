"""search(...) -> Repairs: the candidates tried in rank order, each verified by a planner.

A candidate becomes a repair only when the stage-0 planner, on the task with the change
made, returns a plan that UP's validator accepts (engines.solve validates every plan). A
candidate whose fact the fact search found already (orchestrate/facts.py) is verified by
replaying that search's validated plan on the task with the fact added, without a call
of its own (a check is made where the replay fails). A candidate that holds a repair
already found is skipped, and a repair that a later one
holds a part of is dropped: each repair is minimal among those found. The fallback
candidates are tried after the main ones, while fewer than `want` repairs are found (a
repair among them ranks after the main ones), and two of the `max_calls` are kept for them
while no repair is found. The search stops at `want` repairs, or where a bound stops it:
`max_calls` planner calls, or `seconds` in all (each call at most `call_seconds`); `cut`
then says which bound left candidates untried. Up to `jobs` checks run side by side
(_Checks), their answers taken in the order they were started.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, field

from unified_planning.exceptions import UPException

from ..defaults import (
    MAX_REPAIR_CALLS,
    REPAIR_CALL_SECONDS,
    REPAIR_JOBS,
    REPAIR_SECONDS,
    WANTED,
)
from ..dsl.syntax import Atom, Not
from ..engines import Outcome, Planner
from ..engines.solve import kill_running, replays, up_turn
from ..errors import Va2pddlError
from ..model import Task
from ..orchestrate import Call, Run, Solver
from ..pddl.build import to_up
from ..virtual import VirtualSet
from .candidates import Candidate, one_fact, rank, tiers
from .changes import ADD_EFFECT, ADD_FACT, REMOVE_FACT, Change, apply, describe
from .schema import idle


@dataclass(frozen=True)
class Repair:
    changes: tuple[Change, ...]
    plan_length: int
    plan_cost: int
    task: Task = field(compare=False, repr=False)  # the repaired task, for --repair-out
    # its plan is the fact search's, replayed on the repaired task (no call of its own)
    replayed: bool = False

    @property
    def size(self) -> int:
        return sum(c.size for c in self.changes)

    def sentence(self) -> str:
        """`add isCard(key14) to the initial state: then a plan of 9 steps exists`."""
        what = describe(self.changes)
        n = self.plan_length
        then = (
            "then the goal holds in the initial state"
            if n == 0
            else f"then a plan of {n} step{'s' if n > 1 else ''} exists"
        )
        return f"{what[0].upper()}{what[1:]}: {then}{self.via}"

    @property
    def via(self) -> str:
        """How it was verified, where no check of its own was made."""
        return " (the fact search's plan)" if self.replayed else ""

    def to_dict(self) -> dict:
        first = self.changes[0].to_dict()
        return {
            **{k: first[k] for k in ("kind", "where", "literal", "params")},
            "verified": True,
            "plan_length": self.plan_length,
            "plan_cost": self.plan_cost,
            "size": self.size,
            "replayed": self.replayed,
            "changes": [c.to_dict() for c in self.changes],
        }


@dataclass(frozen=True)
class Repairs:
    found: tuple[Repair, ...] = ()
    tried: int = 0
    candidates: int = 0
    cut: str | None = None  # the bound that stopped the search with candidates untried
    calls: tuple[Call, ...] = ()
    searched: bool = False  # False: no search was made (solved, unexplained, or off)
    seconds: float = 0.0  # the search's wall time (its checks may run side by side)
    # the facts whose check, each added alone to the initial state, ended in a proof that
    # there is no plan (a candidate of one fact whose call ended `unsolvable`)
    no_plan: frozenset[Atom] = frozenset()


@dataclass(frozen=True)
class Bounds:
    max_calls: int = MAX_REPAIR_CALLS
    seconds: float = REPAIR_SECONDS
    want: int = WANTED
    call_seconds: float = REPAIR_CALL_SECONDS
    jobs: int = REPAIR_JOBS  # checks side by side (a planner of one process each)


DEFAULT_BOUNDS = Bounds()
NO_REPAIRS = Repairs()


def search(
    run: Run,
    task: Task,
    vset: VirtualSet,
    solver: Solver,
    planner: Planner,
    bounds: Bounds = DEFAULT_BOUNDS,
    progress: Callable[[str], None] = lambda _m: None,
    least: float = 0.0,
) -> Repairs:
    """Try the run's candidates (candidates.py) until `bounds` stop the search. `least`:
    about the seconds that a check's translator needs before it can plan, the relaxed
    model's on this task (the translator computes that model first, and a change of a fact
    or an effect barely changes it); where that leaves a check no time, none is made."""
    if run.verdict in ("solved", "unexplained") or bounds.max_calls == 0:
        return Repairs()
    main, fallbacks = tiers(run, task, vset)
    cands, first, lazy = main + fallbacks, set(main), idle(task)
    progress(f"repairs: {len(main)} candidate changes, {len(fallbacks)} fallbacks")
    limit = min(bounds.call_seconds, bounds.seconds)
    if cands and 0 < limit <= least:
        why = (
            f"no check made: a check runs Fast Downward's translator, whose relaxed model "
            f"alone took {least:.1f} s on this task, and a check may take {limit:.1f} s "
            "(--repair-call-time, --repair-time, or what --timeout left)"
        )
        progress(f"  {why}")
        return Repairs((), 0, len(cands), why, searched=True)
    goal = set(task.problem.goal) if task.problem else set()
    deadline = time.perf_counter() + bounds.seconds
    found: list[Repair] = []
    calls: list[Call] = []
    no_plan: set[Atom] = set()
    cut = None
    # calls kept for the fallbacks, should the main candidates give no repair that changes
    # more than the initial state (the facts of a lack put its literal in place, and the
    # missing action may still be a fallback: airport without a move gets make_at-segment)
    spare = min(2, len(fallbacks), max(bounds.max_calls - 1, 0))
    skipped = 0  # main candidates passed over to leave the fallbacks their calls
    checks = _Checks(max(1, bounds.jobs if not planner.members else 1), progress)
    known = _known_plans(run)

    def enough() -> bool:
        return len(found) >= bounds.want

    def made() -> int:
        """The checks answered with a call, and those running: a check answered without
        one (the goal holds at the start with it, or no time was left) is not counted."""
        return len(calls) + len(checks.running)

    def model_found() -> bool:
        """Whether a repair found changes the domain or the goal, not only the facts."""
        return any(c.kind not in (ADD_FACT, REMOVE_FACT) for r in found for c in r.changes)

    def covered(cand: Candidate) -> bool:
        """A repair with a part of these changes works already."""
        return any(set(r.changes) <= set(cand) for r in found)

    def settle() -> None:
        """The oldest running check's answer, taken as the search one at a time takes it:
        a check started beside one that then gave the last wanted repair counts as a call,
        and its repair is dropped."""
        cand, repair, call = checks.oldest()
        if call is not None:
            calls.append(call)
            if call.status == "unsolvable" and (fact := one_fact(cand)) is not None:
                no_plan.add(fact)
        if repair is not None and not (enough() or covered(cand)):
            # a repair that a later one (a fallback) holds a part of is not minimal
            found[:] = [r for r in found if not set(repair.changes) < set(r.changes)]
            found.append(repair)

    interrupted = True
    try:
        i = 0
        while i < len(cands):
            cand = cands[i]
            if enough():
                break
            if covered(cand):
                i += 1
                continue
            if cand in known and checks.running:
                settle()  # as one at a time: the running check's answer comes first
                continue
            if cand in known and (repair := _replayed(task, goal, cand, known[cand])):
                progress(f"  repair: {describe(cand)}")
                progress("  -> solved: the fact search's plan, replayed")
                found.append(repair)
                i += 1
                continue
            left = max(deadline - time.perf_counter(), 0.0)
            if made() >= bounds.max_calls or left <= 0:
                if checks.running:  # a running check may yet end the search: wait for it
                    settle()
                    continue
                cut = (
                    f"{made()} repair calls made (--repairs)"
                    if made() >= bounds.max_calls
                    else f"the repair time of {bounds.seconds:.1f} s ran out (--repair-time, or "
                    "what --timeout left)"
                )
                cut += f"; {len(cands) - i + skipped} candidates untried"
                break
            if spare and not model_found() and i < len(main) and made() >= bounds.max_calls - spare:
                if checks.running:  # only where no running check gives a repair
                    settle()
                    continue
                skipped += 1
                i += 1
                continue
            # a running check that holds a part of this one may make it needless: the
            # search one at a time would then skip it, and so spend no call on it
            if checks.full() or checks.holding_part_of(cand):
                settle()
                continue
            checks.start(cand, _verify, task, goal, cand, solver, planner, deadline, bounds)
            i += 1
        while checks.running:
            settle()
        interrupted = False
    finally:
        checks.close(interrupted)
    if cut is None and skipped:
        cut = f"{skipped} main candidates untried, their calls kept for the fallbacks (--repairs)"
    # the main candidates' repairs first; at equal rank, a fact that the fact search found
    # first (its calls were aimed at the cause), a goal fact put at the start last
    # (its plan is shorter for that alone), an effect given to an action that only
    # deletes first (schema.idle), then the cheaper plan
    found.sort(
        key=lambda r: (
            r.changes not in first,
            *rank(r.changes),
            r.changes not in known,
            any(_states(goal, c) for c in r.changes),
            not any(c.kind == ADD_EFFECT and c.where in lazy for c in r.changes),
            r.plan_cost,
        )
    )
    seconds = time.perf_counter() - (deadline - bounds.seconds)
    return Repairs(
        tuple(found), len(calls), len(cands), cut, tuple(calls), True, seconds, frozenset(no_plan)
    )


class _Checks:
    """The checks that run, at most `width` at once (the first in this thread where
    `width` is 1), answered in the order they were started."""

    def __init__(self, width: int, progress: Callable[[str], None]):
        self.width, self.progress = width, progress
        self.pool = ThreadPoolExecutor(width) if width > 1 else None
        self.running: deque[tuple[Candidate, Future]] = deque()
        self.threads: set[int] = set()  # the threads that ran checks, for kill_running
        self.stop = threading.Event()  # set on an interrupt: no planner is started then

    def full(self) -> bool:
        return len(self.running) >= self.width

    def holding_part_of(self, cand: Candidate) -> bool:
        return any(set(c) <= set(cand) for c, _f in self.running)

    def start(self, cand: Candidate, verify, *args) -> None:
        self.progress(f"  repair: {describe(cand)}")
        if self.pool is None:
            self.running.append((cand, _done(verify(*args, self.stop))))
        else:
            self.running.append((cand, self.pool.submit(self._in_thread, verify, *args)))

    def _in_thread(self, verify, *args):
        self.threads.add(threading.get_ident())
        return verify(*args, self.stop)

    def oldest(self) -> tuple[Candidate, Repair | None, Call | None]:
        """The oldest check's candidate, repair and call; its progress line said."""
        cand, future = self.running.popleft()
        repair, call, line = future.result()
        side = f" [{describe(cand)}]" if self.width > 1 else ""  # which one, side by side
        self.progress(line + side)
        return cand, repair, call

    def close(self, interrupted: bool) -> None:
        """On an interrupt, no planner is started any more, and those that run are killed
        until every check has ended (a check may be about to start one)."""
        if self.pool is None:
            return
        if interrupted:
            self.stop.set()
            futures = [f for _c, f in self.running]
            while not all(f.done() for f in futures):
                kill_running(self.threads)
                wait(futures, 0.05)
        self.pool.shutdown(wait=True, cancel_futures=True)


def _verify(
    task: Task,
    goal: set,
    cand: Candidate,
    solver: Solver,
    planner: Planner,
    deadline: float,
    bounds: Bounds,
    stop: threading.Event,
) -> tuple[Repair | None, Call | None, str]:
    """The repair, if the planner's plan shows one, the call (None: none was made, since
    the change makes the goal hold at the start, or no time or an interrupt left none),
    and the progress line of the answer. It may run beside another check: the UP problem
    is built in its turn at UP's shared expressions (engines.solve.up_turn), and the time
    the check may take is taken from `deadline` once it is built."""
    what = describe(cand)
    states = any(c.kind == "remove_goal" or _states(goal, c) for c in cand)
    try:
        with up_turn():
            fixed = apply(task, cand)
            if states and _holds_at_start(fixed):
                return None, None, "  -> not tried: with it the goal holds at the start"
            problem = to_up(fixed)
    except (Va2pddlError, UPException) as e:  # a change the PDDL cannot carry: no repair
        o = Outcome("error", planner.name, reason=str(e))
    else:
        limit = min(bounds.call_seconds, deadline - time.perf_counter())
        if limit <= 0 or stop.is_set():
            return None, None, "  -> not tried: the repair time ran out"
        o = solver(problem, planner, limit)
    call = Call(
        0,
        what,
        o.status,
        round(o.seconds, 3),
        round(o.in_planner, 3),
        o.planner or planner.name,
        "repair",
    )
    line = f"  -> {o.status} in {o.seconds:.2f} s"
    if o.status != "solved" or o.plan is None:
        return None, call, line
    if not o.plan and states:
        return None, call, line  # the goal holds at the start because of the change
    return Repair(cand, len(o.plan), fixed.plan_cost(o.plan), fixed), call, line


def _known_plans(run: Run) -> dict[Candidate, tuple]:
    """The fact search's validated plans (orchestrate/facts.py), each without its fact
    step, by the candidate that adds its fact to the initial state."""
    m = run.missing
    if m is None or len(m.plans) != 1 + len(m.others):
        return {}
    facts = (m.fact, *m.others)
    return {(Change(ADD_FACT, "init", x),): p for x, p in zip(facts, m.plans, strict=True)}


def _replayed(task: Task, goal: set, cand: Candidate, steps: tuple) -> Repair | None:
    """The repair that `steps` show, where UP's validator accepts them on the task with the
    change made; None where it does not, or where the change alone makes the goal hold (a
    check then decides, as for any candidate)."""
    if not steps and any(_states(goal, c) for c in cand):
        return None
    try:
        with up_turn():
            fixed = apply(task, cand)
            if not replays(to_up(fixed), steps):
                return None
    except (Va2pddlError, UPException):
        return None
    return Repair(cand, len(steps), fixed.plan_cost(steps), fixed, replayed=True)


def _done(value) -> Future:
    """A check made in this thread, as a finished future."""
    f: Future = Future()
    f.set_result(value)
    return f


def _holds_at_start(task: Task) -> bool:
    """Every goal literal holds in the initial state (a goal of other formulas: False)."""
    assert task.problem is not None
    init = set(task.problem.init)
    return all(
        g in init if isinstance(g, Atom) else isinstance(g, Not) and g.atom not in init
        for g in task.problem.goal
    )


def _states(goal: set, c: Change) -> bool:
    """The change adds or removes a fact that the goal states."""
    lit = c.literal
    return isinstance(lit, Atom) and bool({lit, Not(lit)} & goal)

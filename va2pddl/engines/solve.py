"""solve(problem, planner) -> Outcome: one planner call, with a status that can be trusted."""

from __future__ import annotations

import queue
import re
import threading
import time
from collections.abc import Callable
from dataclasses import replace

from unified_planning.engines import PlanGenerationResultStatus as S
from unified_planning.exceptions import UPException
from unified_planning.model import Problem
from unified_planning.plans import ActionInstance, SequentialPlan

from ..errors import PlannerChoiceError
from ..pddl.build import SparseProblem, environment
from . import deferred, up_inside
from .outcome import Outcome, Step
from .registry import AUTO_ORDER, DEFAULT_PLANNER, FEATURES, PLANNERS, Planner, engines_of
from .switch import in_turn, led_by

deferred.settle()  # UP's engines are imported: ConfigSpace is the real one from here on

_UP_KIND = {
    "action_costs": "has_actions_cost",
    "negative_preconditions": "has_negative_conditions",
    "disjunctive_preconditions": "has_disjunctive_conditions",
    "conditional_effects": "has_conditional_effects",
    "forall_effects": "has_forall_effects",
}


def oneshot_names() -> list[str]:
    """The installed UP engines that can be used as OneshotPlanners."""
    env = environment()
    names = []
    for name in env.factory.engines:
        cls = env.factory.engine(name)
        if getattr(cls, "is_oneshot_planner", lambda: False)() and "[" not in name:
            names.append(name)
    return names


def planner(name: str, needed: frozenset[str] = frozenset()) -> Planner:
    """Resolve a planner name (a registry entry, `auto`, or any UP OneshotPlanner).

    Raises PlannerChoiceError for an unknown name, or for a planner that lacks a feature
    the task needs, naming what it lacks.
    """
    if name == DEFAULT_PLANNER:
        installed = oneshot_names()
        for candidate in AUTO_ORDER:
            p = PLANNERS[candidate]
            if not p.lacks(needed) and p.engine in installed:
                return p
        raise PlannerChoiceError(f"no installed planner supports {', '.join(sorted(needed))}")
    p = PLANNERS.get(name) or _from_up(name)
    absent = [e for e in engines_of(p) if e not in oneshot_names()]
    if absent:
        raise PlannerChoiceError(
            f"planner {name} needs the UP engine {absent[0]}, which is not installed"
            + (": pip install up-symk" if "symk" in absent[0] else "")
        )
    missing = p.lacks(needed)
    if missing:
        raise PlannerChoiceError(
            f"planner {name} cannot handle this task: it lacks {', '.join(missing)}; "
            f"try --planner {DEFAULT_PLANNER}"
        )
    return p


def _from_up(name: str) -> Planner:
    installed = oneshot_names()
    if name not in installed:
        known = sorted(set(PLANNERS) | set(installed) | {DEFAULT_PLANNER})
        raise PlannerChoiceError(f"unknown planner {name!r}; expected one of: {', '.join(known)}")
    kind = environment().factory.engine(name).supported_kind()
    supports = frozenset(f for f in FEATURES if getattr(kind, _UP_KIND[f])())
    return Planner(
        name, name, supports=supports, note="capabilities as the engine claims them", verified=False
    )


def solve(problem: Problem, p: Planner, timeout: float | None = None) -> Outcome:
    """Call planner `p` once on `problem`, within `timeout` seconds (None: no limit).

    A proof of no plan by a planner with `confirm_with` is checked by that planner in the
    time left; if it disagrees, its answer is returned, with the reason. A planner with a
    `then` hands over to it after SWITCH_SECONDS (engines/switch.py).
    """
    if p.members:
        return race(problem, tuple(PLANNERS[m] for m in p.members), timeout)
    outcome = in_turn(p, timeout, lambda q, limit: _solve_once(problem, q, limit))
    if outcome.status != "unsolvable" or p.confirm_with is None:
        return outcome
    left = None if timeout is None else max(timeout - outcome.seconds, 0.1)
    check = _solve_once(problem, PLANNERS[p.confirm_with], left)
    seconds = outcome.seconds + check.seconds
    inside = outcome.in_planner + check.in_planner
    if check.status == "unsolvable":
        return replace(outcome, seconds=seconds, in_planner=inside)
    return replace(
        check,
        planner=p.name,
        optimal=False,
        seconds=seconds,
        in_planner=inside,
        reason=f"{p.name} answered unsolvable, but {p.confirm_with} answered "
        f"{check.status}" + (f" ({check.reason})" if check.reason else ""),
    )


#: held while a call writes its PDDL files or reads its result: UP's expressions are shared
#: by the whole process, so the calls of a race take turns there and run side by side only
#: inside their planner processes
_UP_LOCK = threading.Lock()

#: the engines whose planner runs now, each with the thread that runs it (kill_running)
_RUNNING: dict[object, int] = {}


def up_turn() -> threading.Lock:
    """The turn at UP's shared expressions, for code that builds UP objects while calls run
    in other threads (`with up_turn(): ...`; not reentrant: never held around a call)."""
    return _UP_LOCK


def kill_running(threads: set[int]) -> None:
    """Kill the planner of every call that runs now in one of `threads` (thread idents):
    an interrupt of the thread that waits for them."""
    for engine, thread in list(_RUNNING.items()):
        if thread in threads:
            up_inside.kill(engine)


def race(problem: Problem, members: tuple[Planner, ...], timeout: float | None) -> Outcome:
    """The members side by side, one thread and planner process each. The first member's
    plan, or any member's proof of no plan, wins, and the others are killed; without one,
    the first member's answer. The other members are provers: a plan of theirs is not
    taken, so the plan a run reports does not depend on which process was faster. The
    outcome names the member that gave it (calls[].planner)."""
    engines: dict[str, object] = {}
    done: queue.Queue[Outcome] = queue.Queue()
    over = threading.Event()

    def one(p: Planner) -> None:
        try:
            done.put(
                in_turn(
                    p,
                    timeout,
                    lambda q, limit: _solve_once(problem, q, limit, engines.__setitem__, over),
                )
            )
        except BaseException as e:  # a thread's error must reach the caller
            done.put(Outcome("error", p.name, reason=f"{type(e).__name__}: {e}"))

    start = time.perf_counter()
    threads = [threading.Thread(target=one, args=(m,), daemon=True) for m in members]
    for t in threads:
        t.start()
    answers: dict[str, Outcome] = {}
    try:
        while len(answers) < len(members):
            try:
                o = done.get(timeout=0.5)  # a wait that an interrupt can end
            except queue.Empty:
                continue
            answers[o.planner] = o
            if _decides(o, members[0]):
                break
    finally:
        over.set()
        _stop_all(threads, engines)
    decided = next((o for o in answers.values() if _decides(o, members[0])), None)
    led = next((o for o in answers.values() if led_by(o, members[0])), None)
    o = decided or led or next(iter(answers.values()))
    # the members ran at the same time: the planners' time is the longest of theirs
    inside = max(a.in_planner for a in answers.values())
    return replace(o, seconds=time.perf_counter() - start, in_planner=inside)


def _decides(o: Outcome, first: Planner) -> bool:
    return o.status == "unsolvable" or (o.status == "solved" and led_by(o, first))


def _stop_all(threads: list[threading.Thread], engines: dict[str, object]) -> None:
    """Kill every member's planner process until its thread has ended (a member may still
    be writing its files when the winner answers); a second interrupt does not stop it."""
    interrupted: BaseException | None = None
    while any(t.is_alive() for t in threads):
        try:
            for engine in list(engines.values()):
                up_inside.kill(engine)
            for t in threads:
                t.join(0.05)
        except BaseException as e:  # keep killing, then re-raise
            interrupted = e
    if interrupted is not None:
        raise interrupted


class _Cancelled(Exception):
    """The race was decided before this member's planner started."""


class _Turn:
    """A call's turn at UP's shared expressions (up_inside.take_turns): the calls of a race
    run side by side only inside their planner processes."""

    def __init__(self, over: threading.Event | None):
        self.over, self.held = over, False

    def take(self) -> None:
        _UP_LOCK.acquire()
        self.held = True

    def drop(self) -> None:
        if self.held:
            self.held = False
            _UP_LOCK.release()

    def give(self) -> None:
        self.drop()
        if self.over is not None and self.over.is_set():
            raise _Cancelled  # before the planner starts


def _solve_once(
    problem: Problem,
    p: Planner,
    timeout: float | None,
    started: Callable[[str, object], None] = lambda _n, _e: None,
    over: threading.Event | None = None,
) -> Outcome:
    env = environment()
    start = time.perf_counter()
    params: dict[str, object] = dict(p.params)
    if p.translate_options:
        params["fast_downward_translate_options"] = list(p.translate_options)
    turn = _Turn(over)
    try:
        turn.take()
        with env.factory.OneshotPlanner(name=p.engine, params=params) as engine:
            engine.skip_checks = True  # our registry, not the engine's claim, decides support
            up_inside.private_sas_file(engine)
            up_inside.take_turns(engine, turn.give, turn.take)
            up_inside.within_deadline(engine, None if timeout is None else start + timeout)
            started(p.name, engine)
            _RUNNING[engine] = threading.get_ident()
            try:
                result = engine.solve(problem, timeout=timeout)
            except BaseException:
                up_inside.kill(engine)  # an interrupt or SIGTERM: the planner must not outlive us
                raise
            finally:
                _RUNNING.pop(engine, None)
            seconds = time.perf_counter() - start
            in_planner = float((result.metrics or {}).get("engine_internal_time", seconds))
            log = "\n".join(m.message for m in result.log_messages or ())
            if not turn.held:
                turn.take()
            return outcome_of(problem, p, result, log, seconds, in_planner)
    except _Cancelled:
        return Outcome("error", p.name, reason="the race was decided before it started")
    finally:
        turn.drop()


def outcome_of(problem: Problem, p: Planner, result, log: str, seconds, in_planner) -> Outcome:
    status, reason = _status(result.status, result.plan is not None, log, p.proof_in_log)
    plan = None
    if status == "solved" and not _valid(problem, result.plan):
        status, reason = "error", "the planner returned a plan that does not validate"
    if status == "solved":
        plan = tuple(
            Step(ai.action.name, tuple(str(x) for x in ai.actual_parameters))
            for ai in result.plan.actions
        )
    return Outcome(
        status, p.name, plan, p.optimal and status == "solved", seconds, reason, in_planner
    )


def replays(problem: Problem, steps: tuple[Step, ...]) -> bool:
    """Whether `steps`, a plan found for another task (the fact search's, with a fact
    step), applies in order on `problem` and reaches its goal, by UP's validator."""
    env = environment()
    try:
        instances = [
            ActionInstance(problem.action(s.action), tuple(problem.object(x) for x in s.args))
            for s in steps
        ]
    except UPException:  # an action or object that this problem lacks
        return False
    return _valid(problem, SequentialPlan(instances, env))


def _valid(problem: Problem, plan) -> bool:
    """Replay the plan with UP's sequential plan validator, on the part of the problem the
    plan can read (see `_relevant_part`)."""
    with environment().factory.PlanValidator(name="sequential_plan_validator") as v:
        return bool(v.validate(_relevant_part(problem, plan), plan).status.name == "VALID")


def _relevant_part(problem: Problem, plan) -> Problem:
    """The problem with only the plan's own actions, and only the initial facts of the
    fluents those actions and the goals mention.

    A plan's validity depends on nothing else, and UP's validator copies the whole state at
    every step: the pruning facts of the other virtual actions (ten thousand at 100 corridor
    rooms) made it the largest part of va2pddl's own time.
    """
    env = environment()
    used = list(dict.fromkeys(ai.action for ai in plan.actions))
    exprs = list(problem.goals)
    for a in used:
        exprs += list(a.preconditions)
        for e in a.effects:
            exprs += [e.fluent, e.condition]
    names = {f.fluent().name for x in exprs for f in env.free_vars_extractor.get(x)}
    part = SparseProblem(problem.name, env)
    for f in problem.fluents:
        if f.type.is_bool_type():  # a cost function is read by no action's condition
            part.add_fluent(f, default_initial_value=False)
    part.add_objects(problem.all_objects)
    for a in used:
        part.add_action(a)
    for fluent, value in problem.explicit_initial_values.items():
        if fluent.fluent().name in names:
            part.set_initial_value(fluent, value)
    for g in problem.goals:
        part.add_goal(g)
    return part


def _status(
    up_status: S, has_plan: bool, log: str, proof_in_log: str | None = None
) -> tuple[str, str]:
    """Map a UP status to ours, believing a proof of unsolvability only when the log agrees;
    an incomplete no plan is a proof where the planner's log shows one (`proof_in_log`)."""
    if up_status == S.UNSOLVABLE_INCOMPLETELY and proof_in_log and re.search(proof_in_log, log):
        up_status = S.UNSOLVABLE_PROVEN
    if up_status in (S.SOLVED_SATISFICING, S.SOLVED_OPTIMALLY) and has_plan:
        return "solved", ""
    if up_status == S.UNSOLVABLE_PROVEN:
        # up_enhsp calls every exit 0 without a plan a proof, even when ENHSP failed on its
        # input and logged `SEVERE ... RuntimeException` before "Unsolvable Problem".
        failure = next((ln for ln in log.splitlines() if _is_failure(ln)), None)
        if failure is not None:
            return "error", f"the planner failed: {failure.strip()}"
        return "unsolvable", ""
    if up_status == S.UNSOLVABLE_INCOMPLETELY:
        return "unknown", "the search ended without a plan, but it was not complete"
    if up_status == S.TIMEOUT:
        return "timeout", "the time limit was reached"
    if up_status == S.MEMOUT:
        return "error", "the planner ran out of memory"
    if up_status == S.UNSUPPORTED_PROBLEM:
        return "error", "the planner does not support this problem"
    return "error", f"the planner stopped with {up_status.name}"


def _is_failure(line: str) -> bool:
    return "SEVERE" in line or "Exception" in line or line.lstrip().startswith("Error")

"""The library's verbs composed: what the CLI and the benchmarks call."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from .defaults import DEFAULT_MODE, FAST_PLANNER, FAST_PORTFOLIO, MODES, SATISFICING
from .engines import DEFAULT_PLANNER, PLANNERS, Outcome, lead
from .engines.plan_file import read_plan
from .engines.registry import installed
from .engines.solve import planner, solve
from .errors import Va2pddlError
from .explain import Explanation, explanation
from .ground_kinds import ground_kinds as split_kinds
from .model import Task, features
from .orchestrate import MAX_CHECKS, Caller, Solver, confirm, orchestrate, plan_verdict
from .orchestrate import alternatives as find_alternatives
from .pddl.build import to_up
from .pddl.write import write_pddl
from .repair import DEFAULT_BOUNDS as REPAIR_BOUNDS
from .repair import Bounds
from .repair import search as repair_search

# the verbs that do not plan, here too: api is the library's one entry point
from .tasks import compile_pddl, load, task_name, virtual, warnings
from .virtual import VirtualSet, split_virtual


def write_repair(e: Explanation, out_dir: str | Path, name: str = "task") -> list[Path]:
    """Write the task as the best verified repair of `e` leaves it: domain.pddl and
    problem.pddl, for any planner to check."""
    if not e.repairs:
        raise Va2pddlError(f"{out_dir}: not written: no repair was verified")
    return write_pddl(to_up(e.repairs[0].task, name=name), out_dir)


@dataclass(frozen=True)
class PlanResult:
    outcome: Outcome
    cost: int | None


def plan(
    task: Task,
    planner_name: str = DEFAULT_PLANNER,
    timeout: float | None = None,
    name: str = "task",
) -> PlanResult:
    """Solve the task with one planner call; the cost is the sum of the DSL's action costs."""
    if task.problem is None:
        raise Va2pddlError("no problem to plan: give a file with 'init' and 'goal' blocks")
    p = planner(planner_name, features(task.domain.actions, task.problem.goal))
    outcome = solve(to_up(task, name=name), p, timeout)
    cost = None
    if outcome.plan is not None:
        cost = task.plan_cost(outcome.plan)
    return PlanResult(outcome, cost)


def explain_plan(
    task: Task,
    plan_file: str | Path,
    max_steps: int | None = None,
    no_virtual: tuple[str, ...] = (),
    confirm_calls: bool = False,
    timeout: float | None = None,
    progress: Callable[[str], None] = lambda _m: None,
    solver: Solver = solve,
) -> Explanation:
    """Explain a plan another planner found on `compile --virtual all` output (Sec. 5.2).

    `task` is the original task, or the compiled one: virtual operators in its domain are
    recognised by their names and used as they are. The plan alone shows a candidate
    verdict; `confirm_calls` makes the stage calls it rests on with the default planners.
    """
    if task.problem is None:
        raise Va2pddlError("no problem to explain: give the problem file too")
    task, found = split_virtual(task)
    vset = found if found is not None else virtual(task, max_steps, no_virtual)
    problem = to_up(task, task.domain.actions + vset.all)
    steps = read_plan(plan_file, problem)
    run = plan_verdict(task, vset, steps, f"plan file {Path(plan_file).name}")
    if confirm_calls:
        first, p = _planners(task, vset, DEFAULT_PLANNER, DEFAULT_MODE)
        caller = Caller(task, vset, solver, p, first, timeout, progress=progress)
        run = confirm(caller, run)
    return explanation(run, task, vset)


def _planners(task: Task, vset: VirtualSet, planner_name: str, mode: str, prover: bool = True):
    """The planners of stage 0 and of the stages with virtual actions (README, "Modes").

    A planner named by the user is the one used at every stage. Under `auto`, the fast
    mode takes lama-first for stage 0 (any plan will do) and fd-greedy after it (with
    `prover`, beside SymK's prover where up-symk is installed), and the naive mode the
    first cost-optimal planner that handles the task, at every stage.
    """
    if mode not in MODES:
        raise Va2pddlError(f"unknown mode {mode!r}; expected one of: {', '.join(MODES)}")
    assert task.problem is not None
    normal = features(task.domain.actions, task.problem.goal)
    needed = features(task.domain.actions + vset.all, task.problem.goal)
    if planner_name != DEFAULT_PLANNER:
        p = planner(planner_name, needed)
        return p, p
    if mode == "naive":
        p = planner(DEFAULT_PLANNER, needed)
        return p, p
    sat = PLANNERS[SATISFICING]
    race = prover and installed(PLANNERS[FAST_PORTFOLIO])
    fast = FAST_PORTFOLIO if race else FAST_PLANNER
    return (None if sat.lacks(normal) else sat), planner(fast, needed)


def explain(
    task: Task,
    planner_name: str = DEFAULT_PLANNER,
    max_steps: int | None = None,
    no_virtual: tuple[str, ...] = (),
    timeout: float | None = None,
    call_timeout: float | None = None,
    progress: Callable[[str], None] = lambda _m: None,
    mode: str = DEFAULT_MODE,
    prune: bool | None = None,
    max_checks: int = MAX_CHECKS,
    solver: Solver = solve,
    goal_subset: bool = False,
    ground_kinds: bool | None = None,
    repair: Bounds = REPAIR_BOUNDS,
    alternatives: int = 1,
    share: bool | None = None,
    prover: bool = True,
    blocked_last: bool = False,
    missing_fact: bool | None = None,
) -> Explanation:
    """Run the progressive stages (Sec. 5.1) and explain the outcome (Sec. 5.2).

    `mode` "naive" runs the stages as the paper does; "fast" (the default) plans stage 0
    with a satisficing planner and the virtual stages with fd-greedy under `auto`, and
    re-checks what fd-greedy's plans claim (`max_checks` extra calls at most). `prune`
    switches off the semi virtual actions of relaxed-reachable atoms for a first try
    (reach.py); None: on in the fast mode only. `goal_subset`: before the virtual stages,
    find the goal atoms that fail together and explain those (orchestrate/subset.py; off
    by default: README, "Goal atoms that fail together"). `ground_kinds`: full or semi
    decided per ground atom (ground_kinds.py); None: on in the fast mode only.
    `repair`: the bounds of the repair search (repair/; `max_calls` 0: none).
    `alternatives`: up to this many distinct causes, the first the report itself
    (orchestrate/alternatives.py). `share`: the goal-list calls search one translation
    (engines/sas.py); None: where pruning found at least defaults.SHARE_ATOMS atoms.
    `prover`: under `auto` in the fast mode, SymK beside fd-greedy (`greedy+symk`) where
    up-symk is installed; False: fd-greedy alone. `blocked_last`: with pruning, a first
    goal-list try without the semi virtual actions of statically blocked atoms
    (ground_kinds.blocked_atoms); off by default (README, "Statically blocked atoms last").
    `missing_fact`: after the verdict, a static fact whose addition gives a plan
    (orchestrate/facts.py); None: on in the fast mode only.
    """
    began = time.perf_counter()  # `timeout` counts from here: making the virtual actions is in it
    if task.problem is None:
        raise Va2pddlError("no problem to explain: give a file with 'init' and 'goal' blocks")
    if max_checks < 0:
        raise Va2pddlError(f"--max-checks must be at least 0, got {max_checks}")
    if alternatives < 1:
        raise Va2pddlError(f"--max must be at least 1, got {alternatives}")
    pruning = (mode == "fast") if prune is None else prune
    if blocked_last and not pruning:
        raise Va2pddlError(
            "--blocked-last orders the goal-list calls' pruned tries, so it needs pruning: "
            "use the fast mode or --prune"
        )
    vset = virtual(task, max_steps, no_virtual)
    first, p = _planners(task, vset, planner_name, mode, prover)
    user = task
    if (mode == "fast") if ground_kinds is None else ground_kinds:
        task, vset = split_kinds(task, vset)
    caller = Caller(
        task,
        vset,
        solver,
        p,
        first,
        None if timeout is None else timeout - (time.perf_counter() - began),
        call_timeout,
        progress,
        prune=pruning,
        blocked_last=blocked_last,
        max_checks=max_checks,
        goal_subset=goal_subset,
        share=share if solver is solve else False,
        missing_fact=(mode == "fast") if missing_fact is None else missing_fact,
    )
    run = orchestrate(caller)
    # repairs are checked by stage 0's planner; of a portfolio, by the member whose plans
    # decide (lama-first): a plan is all a check needs, and one process leaves a core free
    verifier = lead(caller.first_planner())
    others = find_alternatives(caller, run, alternatives) if alternatives > 1 else []

    def explained(r):
        left = caller.total_left()
        bounds = (
            repair if left is None else replace(repair, seconds=max(min(repair.seconds, left), 0))
        )
        if solver is not solve:  # another solver is not known to be called from two threads
            bounds = replace(bounds, jobs=1)
        least = caller.model_seconds()
        found = repair_search(r, user, vset, solver, verifier, bounds, progress, least)
        return explanation(r, user, vset, found)

    main = explained(run)
    if others:
        main = replace(main, alternatives=tuple(explained(r) for r in others))
    return main


__all__ = [
    "MODES",
    "DEFAULT_MODE",
    "SATISFICING",
    "FAST_PLANNER",
    "load",
    "warnings",
    "task_name",
    "compile_pddl",
    "virtual",
    "write_repair",
    "plan",
    "explain_plan",
    "explain",
    "PlanResult",
]

"""The library's verbs composed: what the CLI and the benchmarks call."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .dsl import parse_file
from .engines import DEFAULT_PLANNER, Outcome, planner, solve
from .errors import Va2pddlError
from .explain import Explanation, explanation
from .model import Task, build, features
from .orchestrate import Orchestrator
from .pddl import to_up, write_pddl
from .virtual import VirtualSet, default_max_steps, virtual_actions


def load(domain: str | Path, problem: str | Path | None = None) -> Task:
    """Parse and check a DSL domain, and optionally a problem in a second file."""
    spec = parse_file(domain)
    if problem is not None:
        spec = spec.merge(parse_file(problem))
    return build(spec)


def task_name(domain: str | Path, problem: str | Path | None = None) -> str:
    """A PDDL name for the task: the file's folder and stem (`rooms_case1`)."""
    path = Path(problem if problem is not None else domain).resolve()
    return f"{path.parent.name}_{path.stem}"


def compile_pddl(
    task: Task,
    out_dir: str | Path,
    name: str = "task",
    vset: VirtualSet | None = None,
    kinds: tuple[str, ...] = (),
) -> list[Path]:
    """Write the task as PDDL with action costs: domain.pddl, and problem.pddl if any,
    with the virtual actions of `vset` of the given kinds added."""
    extra = tuple(a for a in vset.all if a.kind in kinds) if vset is not None else ()
    return write_pddl(
        to_up(task, task.domain.actions + extra, name=name),
        out_dir,
        with_problem=task.problem is not None,
    )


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
        costs = {a.name: a.cost for a in task.domain.actions}
        cost = sum(costs[s.action] for s in outcome.plan)
    return PlanResult(outcome, cost)


def virtual(
    task: Task, max_steps: int | None = None, no_virtual: tuple[str, ...] = ()
) -> VirtualSet:
    """The virtual actions of the task's domain (Algorithm 1) with the paper's costs."""
    n = max_steps if max_steps is not None else default_max_steps(len(task.objects))
    return virtual_actions(task.domain, n, no_virtual)


def explain(
    task: Task,
    planner_name: str = DEFAULT_PLANNER,
    max_steps: int | None = None,
    no_virtual: tuple[str, ...] = (),
    timeout: float | None = None,
    call_timeout: float | None = None,
    progress: Callable[[str], None] = lambda _m: None,
) -> Explanation:
    """Run the progressive stages (Sec. 5.1) and explain the outcome (Sec. 5.2)."""
    if task.problem is None:
        raise Va2pddlError("no problem to explain: give a file with 'init' and 'goal' blocks")
    vset = virtual(task, max_steps, no_virtual)
    needed = features(task.domain.actions + vset.all, task.problem.goal)
    p = planner(planner_name, needed)
    if not p.optimal:
        progress(
            f"warning: {p.name} does not minimise cost, so it may use more virtual "
            f"actions than needed"
        )
    run = Orchestrator(task, vset, p, timeout, call_timeout, progress).run()
    return explanation(run, task, vset)

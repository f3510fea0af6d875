"""The library's verbs composed: what the CLI and the benchmarks call."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .dsl import parse_file
from .engines import DEFAULT_PLANNER, Outcome, planner, solve
from .errors import Va2pddlError
from .model import Task, build, features
from .pddl import to_up, write_pddl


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


def compile_pddl(task: Task, out_dir: str | Path, name: str = "task") -> list[Path]:
    """Write the task as PDDL with action costs: domain.pddl, and problem.pddl if any."""
    return write_pddl(to_up(task, name=name), out_dir, with_problem=task.problem is not None)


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

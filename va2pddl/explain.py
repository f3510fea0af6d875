"""explanation(run) -> Explanation: the stages' findings in the paper's terms (Sec. 5.2).

Only mapped-back plans reach this module: steps carry the DSL's names.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from .dsl.syntax import Atom, Not
from .engines import Step
from .model import FULL, NORMAL, SEMI, Task
from .orchestrate import Call, Goal, Run, show_goal
from .virtual import VirtualSet, ground_effect

STATUSES = (
    "solved",
    "lack_of_action",
    "layout",
    "lack_of_action_and_layout",
    "static_unmet",
    "unexplained",
)


@dataclass(frozen=True)
class PlanStep(Step):
    """A plan step marked with the kind of its action: normal, semi or full."""

    kind: str = NORMAL


@dataclass(frozen=True)
class Explanation:
    status: str
    stage: int
    planner: str
    plan: tuple[PlanStep, ...] | None
    goal_list: tuple[str, ...]
    ring: tuple[str, ...] | None
    static_unmet: tuple[str, ...]
    calls: tuple[Call, ...]
    text: str
    limited: bool = False  # unexplained because of a time limit or an incomplete search
    failed: bool = False  # unexplained because the planner failed

    @property
    def virtual_steps(self) -> tuple[PlanStep, ...]:
        return tuple(s for s in self.plan or () if s.kind != NORMAL)

    def to_dict(self) -> dict:
        """The JSON report: exactly the documented keys."""

        def steps(ss):
            return [{"action": s.action, "args": list(s.args), "kind": s.kind} for s in ss]

        return {
            "status": self.status,
            "stage": self.stage,
            "planner": self.planner,
            "plan": None if self.plan is None else steps(self.plan),
            "virtual_steps": steps(self.virtual_steps),
            "goal_list": list(self.goal_list),
            "ring": None if self.ring is None else list(self.ring),
            "static_unmet": list(self.static_unmet),
            "calls": [asdict(c) for c in self.calls],
            "text": self.text,
        }


def explanation(run: Run, task: Task, vset: VirtualSet) -> Explanation:
    """Map a Run to the report, with a short text for a person."""
    virtual = vset.by_name
    plan = None
    if run.plan is not None:
        plan = tuple(
            PlanStep(s.action, s.args, virtual[s.action].kind if s.action in virtual else NORMAL)
            for s in run.plan
        )
    unmet = tuple(dict.fromkeys(str(a) for f in run.findings for a in f.unmet))
    costs = {a.name: a.cost for a in task.domain.actions + vset.all}
    lines = _text(run, plan or (), virtual, costs)
    return Explanation(
        run.verdict,
        run.stage,
        run.planner,
        plan,
        tuple(show_goal(g) for g in run.goal_list),
        None if run.ring is None else tuple(show_goal(g) for g in run.ring),
        unmet,
        run.calls,
        "\n".join(lines),
        run.limited,
        run.verdict == "unexplained" and not run.limited and "error" in run.reason,
    )


def spaced(lit: Atom | Not | str) -> str:
    """An atom as a person reads it: `doorStatus(door12, opened)`."""
    return str(lit).replace(",", ", ")


def _text(run: Run, plan, virtual, costs) -> list[str]:
    if run.verdict == "solved":
        cost = sum(costs[s.action] for s in plan) if plan else 0
        n = len(run.plan or ())
        return [f"solved at stage 0 with normal actions only: {n} steps, cost {cost}"]
    if run.verdict == "unexplained":
        return [f"no explanation: {run.reason}"]
    lines: list[str] = []
    full = [s for s in plan if s.kind == FULL]
    if full:
        lines.append(
            "lack of action:"
            if run.verdict == "lack_of_action"
            else "lack of action and a layout problem:"
        )
        for s in full:
            lit = ground_effect(virtual[s.action], s.args)
            truth = "false" if isinstance(lit, Not) else "true"
            atom = lit.atom if isinstance(lit, Not) else lit
            lines.append(
                f"  no action can make {spaced(atom)} {truth}: "
                f"the domain lacks it or the robot cannot do it"
            )
    if run.verdict in ("layout", "lack_of_action_and_layout"):
        lines += _layout(run)
    if run.verdict == "static_unmet":
        lines.append("static precondition unmet:")
        lines += [f"  {line}" for line in _static(run)]
    if run.goal_list and run.verdict != "lack_of_action":
        chain = " -> ".join(show_goal(g) for g in run.goal_list)
        lines.append(f"goal list: {spaced(chain)}")
    semi = [s for s in plan if s.kind == SEMI]
    if semi:
        lines.append(
            "semi virtual steps (an action exists, but the world stops it): "
            + ", ".join(str(s) for s in semi)
        )
    return lines


def _static(run: Run) -> list[str]:
    """Case 3's sentence: the robot cannot do A because S does not hold, but it needs L."""
    lines = []
    for f in run.findings:
        atoms = " and ".join(spaced(a) for a in f.unmet) or "its static preconditions"
        verb = "does" if len(f.unmet) == 1 else "do"
        if f.virtual:
            lines.append(
                f"(not even the virtual action {spaced(f.achiever)} can make "
                f"{spaced(f.needed)}: {atoms} {verb} not hold)"
            )
        elif f.needed_by is not None:
            lines.append(
                f"the robot cannot {spaced(f.achiever)} because {atoms} {verb} not "
                f"hold, but it needs {spaced(f.needed)} to {spaced(f.needed_by)}"
            )
        else:
            lines.append(
                f"the robot cannot {spaced(f.achiever)} to make {spaced(f.needed)} "
                f"because {atoms} {verb} not hold"
            )
    return lines


def _layout(run: Run) -> list[str]:
    if run.ring is not None:
        ring = [spaced(show_goal(g)) for g in run.ring]
        needs = ring[0] + "".join(f" needs {g}, which" for g in ring[1:])
        return ["layout problem, a ring of needs:", f"  {needs} needs {ring[0]} again"]
    if run.reached_alone is not None:
        g: Goal = run.reached_alone
        return [
            "layout problem:",
            f"  {spaced(show_goal(g))} can be reached on its own, but not where the "
            f"plan one level up needs it",
        ]
    return ["layout problem:", f"  {spaced(run.reason)}"] if run.reason else ["layout problem"]

"""The progressive stages of Sec. 5.1 as data, and one loop over them.

Stage 0 plans with the normal actions, stage 1 adds the full virtual actions, stage 2 adds
the semi ones and runs the goal-list loop, stage 3 checks static preconditions. Every
planner call is recorded (stage, goal, status, seconds).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from .dsl.syntax import Atom, Not
from .engines import Outcome, Planner, Step, solve
from .model import FULL, SEMI, Action, Problem, Task
from .pddl import to_up
from .reach import relaxed_reachable
from .static_check import Finding, check
from .virtual import VirtualSet, disable, ground_effect

Goal = tuple[Atom | Not, ...]

#: the goal recorded for the relaxed-reachability run of `prune` (no planner call)
REACHABILITY = "(relaxed reachability)"

#: the goal-list loop stops after this many subgoals without a verdict
MAX_GOALS = 50


def show_goal(goal: Goal) -> str:
    """`robAt(room5)`, `not robAt(room0)`, conjunctions joined by ` & `."""
    return " & ".join(str(g) for g in goal)


@dataclass(frozen=True)
class Stage:
    number: int
    title: str
    kinds: tuple[str, ...]  # virtual kinds in the action set
    run: str  # the method of Orchestrator that carries the stage out


STAGES = (
    Stage(0, "normal actions", (), "_plan_once"),
    Stage(1, "+ full virtual actions", (FULL,), "_plan_once"),
    Stage(2, "+ semi virtual actions, goal-list loop", (FULL, SEMI), "_goal_list"),
    Stage(3, "static preconditions", (FULL, SEMI), "_static"),
)


@dataclass(frozen=True)
class Call:
    stage: int
    goal: str
    status: str
    seconds: float  # the whole call: building the UP problem, writing PDDL, the planner
    in_planner: float = 0.0  # inside the planner's processes (UP's engine_internal_time)


@dataclass(frozen=True)
class Run:
    """What the stages found. `verdict` is one of the explanation statuses."""

    verdict: str
    stage: int
    planner: str
    plan: tuple[Step, ...] | None = None
    goal_list: tuple[Goal, ...] = ()
    ring: tuple[Goal, ...] | None = None
    findings: tuple[Finding, ...] = ()
    calls: tuple[Call, ...] = ()
    reason: str = ""  # why a run is unexplained
    limited: bool = False  # stopped by a time limit or an incomplete search
    reached_alone: Goal | None = None  # a subgoal planned with no virtual step


def plan_verdict(task: Task, virtual: VirtualSet, plan: tuple[Step, ...], source: str) -> Run:
    """What one plan over the normal and all virtual actions says (for `explain-plan`).

    The rules of the stages, read off a single plan: no virtual step, the task is solved;
    a full step, a lack of action (with a semi step too, and a layout problem); semi steps
    alone, a layout problem whose first subgoal is the first semi step's effect. Following
    the goal list to its ring takes more planner calls, which `explain` makes.
    """
    assert task.problem is not None
    kinds = [virtual.by_name[s.action].kind if s.action in virtual.by_name else None for s in plan]
    goals: tuple[Goal, ...] = (task.problem.goal,)
    if FULL in kinds:
        verdict = "lack_of_action" if SEMI not in kinds else "lack_of_action_and_layout"
        return Run(verdict, 1 if SEMI not in kinds else 2, source, plan, goals)
    if SEMI in kinds:
        step = plan[kinds.index(SEMI)]
        sub = (ground_effect(virtual.by_name[step.action], step.args),)
        note = f"{show_goal(sub)} is the first subgoal; `va2pddl explain` follows the goal list"
        return Run("layout", 2, source, plan, goals + (sub,), reason=note)
    return Run("solved", 0, source, plan, goals)


@dataclass
class Orchestrator:
    """Runs the stages for one task with one planner."""

    task: Task
    virtual: VirtualSet
    planner: Planner
    timeout: float | None = None  # in total
    call_timeout: float | None = None  # per planner call
    progress: Callable[[str], None] = lambda _msg: None
    # Stage 0 needs any plan, not a cheap one: a satisficing planner may take it.
    first: Planner | None = None
    # Switch off the semi X_e_s whose s the normal actions reach in the delete relaxation
    # (reach.py); a pruned call that finds no plan is made again without the pruning.
    prune: bool = False
    calls: list[Call] = field(default_factory=list)
    _start: float = field(default_factory=time.perf_counter)
    _last_plan: tuple[Step, ...] | None = None
    _goals: list[Goal] = field(default_factory=list)
    _last_actions: tuple[Action, ...] = ()
    _last_task: Task | None = None
    _pruned: tuple[Task, tuple[Action, ...]] | None = None

    def run(self) -> Run:
        for stage in STAGES:
            if self._skip(stage):
                self.progress(f"stage {stage.number} ({stage.title}): skipped, it cannot differ")
                continue
            self.progress(f"stage {stage.number} ({stage.title})")
            verdict = getattr(self, stage.run)(stage)
            if verdict is not None:
                return replace(verdict, calls=tuple(self.calls))
        return self._verdict("unexplained", 3, reason="no stage found a cause")

    def _skip(self, stage: Stage) -> bool:
        if stage.number == 1:
            return not self.virtual.full
        if stage.number == 2:
            return not self.virtual.semi
        return False

    # -- the stages --------------------------------------------------------------------

    def _plan_once(self, stage: Stage) -> Run | None:
        """Stages 0 and 1: one call for the goal G."""
        assert self.task.problem is not None
        goal = self.task.problem.goal
        outcome, _, _ = self._attempt(stage, goal, disable_goal=False)
        self._goals = [goal]
        if outcome.status == "unsolvable":
            return None
        if outcome.status != "solved":
            return self._stopped(stage, outcome)
        assert outcome.plan is not None
        if stage.number == 0:
            return self._verdict("solved", 0, plan=outcome.plan)
        return self._verdict("lack_of_action", stage.number, plan=outcome.plan)

    def _goal_list(self, stage: Stage) -> Run | None:
        """Stage 2: the goal-list loop with ring detection (Sec. 5.1, steps 1-7)."""
        assert self.task.problem is not None
        goals: list[Goal] = [self.task.problem.goal]
        self._goals = goals
        kinds = self.virtual.by_name
        while len(goals) <= MAX_GOALS:
            g = goals[-1]
            outcome, task, actions = self._attempt(stage, g, disable_goal=True)
            if outcome.status == "unsolvable":
                self._last_actions, self._last_task = actions, task
                return None  # on to stage 3 with g, the last goal of L
            if outcome.status != "solved":
                return self._stopped(stage, outcome)
            assert outcome.plan is not None
            steps = [(s, kinds.get(s.action)) for s in outcome.plan]
            if any(v is not None and v.kind == FULL for _, v in steps):
                return self._verdict("lack_of_action_and_layout", 2, plan=outcome.plan)
            semi = next(((s, v) for s, v in steps if v is not None and v.kind == SEMI), None)
            if semi is None:
                # g is reached with normal actions alone, yet the plan one level up needed a
                # virtual step for it: g cannot be had where that plan needs it (README).
                return self._verdict("layout", 2, plan=outcome.plan, reached_alone=g)
            step, action = semi
            new_goal: Goal = (ground_effect(action, step.args),)
            if new_goal in goals:
                ring = tuple(goals[goals.index(new_goal) :])
                return self._verdict("layout", 2, plan=outcome.plan, ring=ring)
            goals.append(new_goal)
        return self._verdict("unexplained", 2, reason=f"the goal list grew past {MAX_GOALS}")

    def _static(self, stage: Stage) -> Run | None:
        """Stage 3: the static preconditions of the last goal's achievers (Table 6)."""
        goal = self._goals[-1] if self._goals else ()
        task = self._last_task or self.task
        actions = self._last_actions or self._actions(stage)
        self.progress(f"  checking the static preconditions of the achievers of {show_goal(goal)}")
        findings = tuple(check(task, actions, goal))
        if findings:
            return self._verdict("static_unmet", 3, findings=findings)
        return self._verdict("unexplained", 3, reason="every static precondition can be met")

    # -- helpers -----------------------------------------------------------------------

    def _actions(self, stage: Stage) -> tuple[Action, ...]:
        virtual = tuple(a for a in self.virtual.all if a.kind in stage.kinds)
        return self.task.domain.actions + virtual

    def _attempt(
        self, stage: Stage, goal: Goal, disable_goal: bool
    ) -> tuple[Outcome, Task, tuple[Action, ...]]:
        """One call for goal g at this stage: pruned first where pruning is on, and again
        without it if the pruned call finds no plan."""
        bases = [(self.task, self.virtual.all)]
        if self.prune and SEMI in stage.kinds:  # a full X_e_s never has a reachable s
            bases.insert(0, self._pruned_base(stage))
        for i, (base, virtual) in enumerate(bases):
            task, actions = self._task_for(stage, goal, base, virtual, disable_goal)
            outcome = self._call(stage, goal, actions, task, pruned=i < len(bases) - 1)
            if outcome.status != "unsolvable":
                break
        return outcome, task, actions

    def _task_for(self, stage, goal, base: Task, virtual, disable_goal: bool):
        """The task for goal g with this stage's virtual actions; with `disable_goal`, those
        whose effect is in g switched off (Sec. 5.1 step 2)."""
        assert base.problem is not None
        p = base.problem
        task = Task(base.domain, Problem(p.objects, p.init, goal))
        kept = tuple(a for a in virtual if a.kind in stage.kinds)
        if disable_goal:
            task, kept = disable(task, kept, goal)
        return task, self.task.domain.actions + kept

    def _pruned_base(self, stage: Stage) -> tuple[Task, tuple[Action, ...]]:
        if self._pruned is None:
            start = time.perf_counter()
            reach, inside = relaxed_reachable(self.task, self._remaining())
            seconds = round(time.perf_counter() - start, 3)
            call = Call(stage.number, REACHABILITY, "done", seconds, round(inside, 3))
            self.calls.append(call)
            if reach is None:
                self._pruned = (self.task, self.virtual.all)
            else:
                self._pruned = disable(self.task, self.virtual.all, tuple(sorted(reach, key=str)))
                off = len(reach)
                self.progress(f"  pruning: {off} atoms are reachable without virtual actions")
        return self._pruned

    def _call(
        self, stage: Stage, goal: Goal, actions: tuple[Action, ...], task: Task, pruned=False
    ) -> Outcome:
        limit = self._remaining()
        shown = show_goal(goal) + (" [pruned]" if pruned else "")
        planner = self.first if stage.number == 0 and self.first is not None else self.planner
        if limit is not None and limit <= 0:
            outcome = Outcome("timeout", planner.name, reason="the total time limit was reached")
        else:
            self.progress(
                f"  planning for {shown} with {planner.name} ({len(actions)} action schemas)"
            )
            outcome = solve(to_up(task, actions), planner, limit)
        self.calls.append(
            Call(
                stage.number,
                shown,
                outcome.status,
                round(outcome.seconds, 3),
                round(outcome.in_planner, 3),
            )
        )
        self.progress(
            f"  -> {outcome.status} in {outcome.seconds:.2f} s"
            + (f" ({outcome.reason})" if outcome.reason else "")
        )
        if outcome.plan is not None:
            self._last_plan = outcome.plan
        return outcome

    def _remaining(self) -> float | None:
        limits = [t for t in (self.call_timeout,) if t is not None]
        if self.timeout is not None:
            limits.append(self.timeout - (time.perf_counter() - self._start))
        return min(limits) if limits else None

    def _stopped(self, stage: Stage, outcome: Outcome) -> Run:
        """A timeout, an incomplete search or an error: reported as such, never explained."""
        limited = outcome.status in ("timeout", "unknown")
        return self._verdict(
            "unexplained",
            stage.number,
            limited=limited,
            reason=f"stage {stage.number} stopped: {outcome.status}"
            + (f" ({outcome.reason})" if outcome.reason else ""),
        )

    def _verdict(self, verdict: str, stage: int, **kw) -> Run:
        kw.setdefault("plan", self._last_plan if verdict != "solved" else None)
        return Run(
            verdict,
            stage,
            self.planner.name,
            goal_list=tuple(self._goals),
            calls=tuple(self.calls),
            **kw,
        )

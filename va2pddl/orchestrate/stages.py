"""The progressive stages of Sec. 5.1 as data, and one loop over them.

Stage 0 plans with the normal actions, stage 1 adds the full virtual actions, stage 2 adds
the semi ones and runs the goal-list loop, stage 3 checks static preconditions. Each stage
is a function that takes what the stages before it found (`Found`) and returns either the
run's verdict or its own finding for the next stage. Plans from a planner that does not
minimise cost are re-checked (checks.py) before they decide anything.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from ..dsl.syntax import Atom, Not, Var, atoms_of
from ..engines import Outcome, Step
from ..model import FULL, SEMI
from ..static_check import Finding, check, without_achiever, without_types
from ..virtual import ground_effect
from .calls import Attempt, Caller
from .checks import minimise, without_full
from .facts import with_missing
from .run import Goal, Run, Why, show_goal
from .subset import Subset, goal_subset

#: the goal-list loop stops after this many subgoals without a verdict
MAX_GOALS = 50


@dataclass(frozen=True)
class Found:
    """What the stages so far established, for the next one to take."""

    goal_list: tuple[Goal, ...] = ()
    last: Attempt | None = None  # stage 2's call that proved its goal has no plan
    confirmed: bool = True
    notes: tuple[str, ...] = ()
    goal: Goal = ()  # the goal the virtual stages explain: G, or the subset that fails
    subset: Subset | None = None


StageFn = Callable[[Caller, Found], "Run | Found"]


@dataclass(frozen=True)
class Stage:
    number: int
    title: str
    run: StageFn
    skip: Callable[[Caller], bool] = lambda _c: False  # True: the stage cannot differ


def normal(c: Caller, found: Found) -> Run | Found:
    """Stage 0: one call for the goal G with the normal actions."""
    goal = _goal(c, found)
    o = c.relaxed_proof(goal) or c.attempt(0, (), goal, disable_goal=False).outcome
    if o.status == "unsolvable":
        return replace(found, goal_list=(goal,), goal=goal)
    if o.status != "solved":
        return _stopped(c, 0, o, found)
    return _decided(c, "solved", 0, o, found)


def failing_together(c: Caller, found: Found) -> Found:
    """Stage 0, continued: the goal atoms that fail together (subset.py), which the virtual
    stages then explain."""
    s = goal_subset(c, found.goal)
    if s.note:
        said = s.note + "; the whole goal is explained"
    elif len(s.goal) == 1:
        said = f"the goal atom {show_goal(s.goal)} alone has no plan"
    else:
        said = f"these goal atoms cannot hold together: {', '.join(map(str, s.goal))}"
        said += "; without any one of them a plan exists" if s.minimal else ""
        said += "; each goal atom alone can be reached" if s.singles_reached else ""
    said = said.replace(",", ", ").replace(",  ", ", ")
    c.progress(f"  {said}")
    return replace(found, goal=s.goal, goal_list=(s.goal,), subset=s, notes=found.notes + (said,))


def full(c: Caller, found: Found) -> Run | Found:
    """Stage 1: one call for G with the full virtual actions added; a plan is a lack of
    action, its virtual steps reduced where the planner does not minimise cost."""
    goal = _goal(c, found)
    o = c.relaxed_stage_proof(1, (FULL,), goal) or c.attempt(1, (FULL,), goal, False).outcome
    if o.status == "unsolvable":
        return found
    if o.status != "solved":
        return _stopped(c, 1, o, found)
    r = minimise(c, 1, goal, o, none_without_virtual=True)
    statics = _full_statics(c, r.outcome)
    return _decided(c, "lack_of_action", 1, r.outcome, found, minimal=r.minimal, findings=statics)


def goal_list(c: Caller, found: Found) -> Run | Found:
    """Stage 2: the goal-list loop with ring detection (Sec. 5.1, steps 1-7)."""
    goals: list[Goal] = [_goal(c, found)]
    links: list[Step | None] = []
    confirmed, minimal, notes = found.confirmed, True, list(found.notes)
    while len(goals) <= MAX_GOALS:
        g = goals[-1]
        attempt = c.attempt(2, (FULL, SEMI), g, disable_goal=True)
        o = attempt.outcome
        so_far = replace(found, goal_list=tuple(goals), confirmed=confirmed, notes=tuple(notes))
        if o.status == "unsolvable":
            return replace(so_far, last=attempt)  # on to stage 3 with g, the last goal of L
        if o.status != "solved":
            return _stopped(c, 2, o, so_far)
        if _has(c, o, FULL) and not o.optimal:
            o, sure, note = without_full(c, g, o)
            confirmed, notes = confirmed and sure, notes + [note]
        r = minimise(c, 2, g, o, none_without_virtual=len(goals) == 1)
        o, minimal = r.outcome, minimal and r.minimal
        so_far = replace(so_far, confirmed=confirmed, notes=tuple(notes))
        if _has(c, o, FULL):
            statics = _full_statics(c, o)
            verdict = "lack_of_action_and_layout"
            return _decided(c, verdict, 2, o, so_far, minimal=minimal, findings=statics)
        plan = o.plan or ()
        at = next((i for i, s in enumerate(plan) if _kind(c, s.action) == SEMI), None)
        if at is None:
            # g is reached with normal actions alone, yet the plan one level up needed a
            # virtual step for it: g cannot be had where that plan needs it (README).
            return _decided(c, "layout", 2, o, so_far, minimal=minimal, reached_alone=g)
        semi = plan[at]
        new_goal: Goal = (ground_effect(c.virtual.by_name[semi.action], semi.args),)
        links.append(_needing(c, plan[at + 1 :], new_goal[0]))
        if new_goal in goals:
            ring = tuple(goals[goals.index(new_goal) :])
            return _decided(
                c,
                "layout",
                2,
                o,
                so_far,
                minimal=minimal,
                ring=ring,
                needed_for=tuple(links),
                findings=_ring_statics(c, ring),
            )
        goals.append(new_goal)
    return _unexplained(
        c, 2, Why.GOAL_LIST_LIMIT, f"the goal list grew past {MAX_GOALS}", tuple(goals)
    )


def _full_statics(c: Caller, o: Outcome) -> tuple[Finding, ...]:
    """For each full step of the plan, the normal actions with its effect that static facts
    block, where none of those is a type: where the fast mode decides full per ground atom
    (ground_kinds.py), an atom that no ground action adds may have actions that would add
    it, given a static fact that the task lacks (no road into a place). An action that
    needs a type the object lacks (`part(b0)` of a board) is no way to it, whatever else
    it lacks."""
    plan = o.plan or ()
    found: dict[tuple, Finding] = {}
    for i, s in enumerate(plan):
        if _kind(c, s.action) != FULL:
            continue
        lit = ground_effect(c.virtual.by_name[s.action], s.args)
        step = _needing(c, plan[i + 1 :], lit)
        by = None if step is None else f"{step.action}({','.join(step.args)})"
        blocked = check(c.task, c.task.domain.actions, (lit,), depth=1).findings
        for f in without_types(blocked, c.task):
            found.setdefault((f.unmet, f.achiever, f.needed), replace(f, needed_by=by))
    return tuple(found.values())


def _ring_statics(c: Caller, ring: tuple[Goal, ...]) -> tuple[Finding, ...]:
    """The ring atoms whose normal achievers are all blocked by static preconditions that
    no fact meets: a missing static fact behind the ring, which the stages would not reach
    (issue 10, section 5). Only the achievers of the ring atoms themselves are checked."""
    found: list[Finding] = []
    for g in ring:
        c.progress(f"  checking the static preconditions of the achievers of {show_goal(g)}")
        found += check(c.task, c.task.domain.actions, g, depth=1).findings
    return tuple(found)


def static(c: Caller, found: Found) -> Run:
    """Stage 3: the static preconditions of the last goal's achievers (Table 6)."""
    goal = found.goal_list[-1] if found.goal_list else _goal(c, found)
    if found.last is not None:
        task, actions = found.last.task, found.last.actions
    else:
        task, actions = c.task, c.task.domain.actions + c.virtual.all
    c.progress(f"  checking the static preconditions of the achievers of {show_goal(goal)}")
    result = check(task, actions, goal)
    planner = c.calls[-1].planner if c.calls else c.planner.name
    if result.findings:
        return Run(
            "static_unmet",
            3,
            planner,
            goal_list=found.goal_list,
            findings=tuple(result.findings),
            confirmed=found.confirmed and not result.unknown,
            notes=found.notes,
            unknown=tuple(result.unknown),
        )
    missing = without_achiever(task, actions, goal) if not result.unknown else ()
    if missing:
        return Run(
            "lack_of_action",
            3,
            planner,
            goal_list=found.goal_list,
            confirmed=found.confirmed,
            notes=found.notes,
            no_action=missing,
        )
    if result.unknown:
        why, reason = (
            Why.UNKNOWN_STATIC,
            "the static check did not finish for " + ", ".join(result.unknown),
        )
    else:
        why, reason = Why.NO_STATIC_CAUSE, "every static precondition can be met"
    return _unexplained(
        c, 3, why, reason, found.goal_list, unknown=tuple(result.unknown), notes=found.notes
    )


STAGES = (
    Stage(0, "normal actions", normal),
    Stage(
        0,
        "goal atoms that fail together",
        failing_together,
        lambda c: not c.goal_subset or len(_goal(c, Found())) < 2,
    ),
    Stage(1, "+ full virtual actions", full, lambda c: not c.virtual.full),
    Stage(2, "+ semi virtual actions, goal-list loop", goal_list, lambda c: not c.virtual.semi),
    Stage(3, "static preconditions", static),
)


def orchestrate(c: Caller, start: Found | None = None) -> Run:
    """Run the stages in order until one gives a verdict; from stage 1 on, with what
    `start` holds, when it is given (stage 0's "no plan" known already)."""
    found = start or Found()
    after_0 = start
    for stage in STAGES:
        if start is not None and stage.number == 0:
            continue
        if stage.number > 0 and after_0 is None:
            after_0 = found
        if stage.skip(c):
            c.progress(f"stage {stage.number} ({stage.title}): skipped")
            continue
        c.progress(f"stage {stage.number} ({stage.title})")
        out = stage.run(c, found)
        if isinstance(out, Run):
            if out.why is Why.NO_STATIC_CAUSE and c.blocked_unused() and after_0 is not None:
                # the goal list without the statically blocked atoms found no cause: the
                # virtual stages again with them, as without `blocked_last` (README)
                said = "without the statically blocked atoms the goal list found no cause"
                c.progress(f"{said}: the virtual stages again with them")
                again = replace(after_0, notes=after_0.notes + (said,))
                return orchestrate(replace(c, blocked_last=False), again)
            if c.missing_fact and after_0 is not None and out.why is not Why.PLANNER_ERROR:
                out = with_missing(c, out)
            subset = found.subset.goal if found.subset is not None else None
            return replace(out, calls=tuple(c.calls), goal_subset=subset)
        found = out
    raise AssertionError("stage 3 always gives a verdict")


# -- helpers ---------------------------------------------------------------------------


def _goal(c: Caller, found: Found) -> Goal:
    """The goal the stages explain: the subset that fails together, once found."""
    assert c.task.problem is not None
    return found.goal or c.task.problem.goal


def _kind(c: Caller, action: str) -> str | None:
    v = c.virtual.by_name.get(action)
    return None if v is None else v.kind


def _has(c: Caller, o: Outcome, kind: str) -> bool:
    return any(_kind(c, s.action) == kind for s in o.plan or ())


def _needing(c: Caller, steps: tuple[Step, ...], lit: Atom | Not) -> Step | None:
    """The first normal step whose ground precondition has the literal `lit`."""
    actions = {a.name: a for a in c.task.domain.actions}
    atom, positive = (lit.atom, False) if isinstance(lit, Not) else (lit, True)
    for s in steps:
        a = actions.get(s.action)
        if a is None:
            continue
        binding = dict(zip(a.params, s.args, strict=True))
        for pre, pos in atoms_of(a.precondition):
            args = tuple(
                binding.get(str(t), str(t)) if isinstance(t, Var) else str(t) for t in pre.args
            )
            if pos == positive and pre.pred == atom.pred and args == tuple(map(str, atom.args)):
                return s
    return None


def _decided(
    c: Caller, verdict: str, stage: int, o: Outcome, found: Found, minimal=None, **kw
) -> Run:
    """A verdict that a plan decides."""
    return Run(
        verdict,
        stage,
        o.planner,
        plan=o.plan,
        goal_list=found.goal_list if stage == 2 else (_goal(c, found),),
        confirmed=found.confirmed,
        optimal=o.optimal,
        minimal=minimal,
        notes=found.notes,
        **kw,
    )


_WHY = {"timeout": Why.TIMEOUT, "unknown": Why.INCOMPLETE}


def _stopped(c: Caller, stage: int, o: Outcome, found: Found) -> Run:
    """A timeout, an incomplete search or an error: reported as such, never explained."""
    why = _WHY.get(o.status, Why.PLANNER_ERROR)
    reason = f"stage {stage} stopped: {o.status}" + (f" ({o.reason})" if o.reason else "")
    return _unexplained(
        c, stage, why, reason, found.goal_list, planner=o.planner, notes=found.notes
    )


def _unexplained(
    c: Caller, stage: int, why: Why, reason: str, goals, planner: str = "", **kw
) -> Run:
    return Run(
        "unexplained",
        stage,
        planner or (c.calls[-1].planner if c.calls else c.planner.name),
        goal_list=tuple(goals),
        why=why,
        reason=reason,
        confirmed=False,
        **kw,
    )

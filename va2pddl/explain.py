"""explanation(run) -> Explanation: the stages' findings in the paper's terms (Sec. 5.2),
in words that fit any domain.

Only mapped-back plans reach this module: steps carry the DSL's names. Each ground atom of
a cause is said once; variables are written `?x`, never like objects.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import asdict, dataclass

from .dsl.syntax import Atom, Not
from .engines import Step
from .lift import Lifted, atom_text, lifted, shown, values_text
from .model import FULL, NORMAL, SEMI, Task
from .orchestrate import LIMITS, Call, Goal, Missing, Run, Why, show_goal
from .repair import NO_REPAIRS, Repair, Repairs
from .static_check import Finding, show
from .virtual import VirtualSet, ground_effect

#: the keys of an alternative in the JSON report's `alternatives`
CAUSE_KEYS = (
    "status",
    "stage",
    "confirmed",
    "optimal",
    "minimal",
    "plan",
    "virtual_steps",
    "goal_list",
    "ring",
    "reached_alone",
    "needed_for",
    "goal_subset",
    "no_action_for",
    "lacks",
    "static_unmet",
    "static_findings",
    "missing_fact",
    "no_plan_alone",
    "repairs",
    "text",
)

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
    atom: str | None = None  # a virtual step's effect: the atom, and whether made true
    positive: bool | None = None


@dataclass(frozen=True)
class Explanation:
    status: str
    stage: int
    planner: str  # the planner of the deciding call
    plan: tuple[PlanStep, ...] | None
    goal_list: tuple[str, ...]
    ring: tuple[str, ...] | None
    static_unmet: tuple[str, ...]
    calls: tuple[Call, ...]
    text: str
    why: Why | None = None  # why it is unexplained
    confirmed: bool = True
    optimal: bool | None = None
    minimal: bool | None = None
    notes: tuple[str, ...] = ()
    unknown: tuple[str, ...] = ()  # achievers whose static check did not finish
    needed_for: tuple[str | None, ...] = ()  # the step that needs each later subgoal
    goal_subset: tuple[str, ...] | None = None  # the goal atoms that fail together
    no_action: tuple[str, ...] = ()  # stage 3: literals no normal action makes so
    repair_search: Repairs = NO_REPAIRS  # how the repair search went, and what it found
    alternatives: tuple[Explanation, ...] = ()  # --all: the other distinct causes
    reached_alone: str | None = None  # the layout's subgoal that normal actions reach alone
    missing: Missing | None = None  # a static fact whose addition gives a plan
    # the literals no action makes so (full steps, then no_action), grouped (lift.py)
    lacks: tuple[Lifted, ...] = ()
    findings: tuple[Finding, ...] = ()  # stage 3: each blocked achiever (static_check.py)
    # ring atoms and semi steps' atoms that a call proved, each added alone to the initial
    # state, to give no plan: parts of the layout problem, not a fix of it (_no_fix)
    no_fix: tuple[Atom, ...] = ()

    @property
    def repairs(self) -> tuple[Repair, ...]:
        """The repairs verified by a planner, best first."""
        return self.repair_search.found

    @property
    def limited(self) -> bool:
        """Unexplained because of a time limit or an incomplete search."""
        return self.why in LIMITS

    @property
    def failed(self) -> bool:
        """Unexplained because a planner failed."""
        return self.why is Why.PLANNER_ERROR

    @property
    def virtual_steps(self) -> tuple[PlanStep, ...]:
        return tuple(s for s in self.plan or () if s.kind != NORMAL)

    def to_dict(self) -> dict:
        """The JSON report: exactly the documented keys (README, "The JSON report")."""
        own = self._fields()
        cause = {k: own[k] for k in CAUSE_KEYS}
        others = [{k: o._fields()[k] for k in CAUSE_KEYS} for o in self.alternatives]
        return {**own, "alternatives": [cause, *others]}

    def _fields(self) -> dict:

        def steps(ss):
            return [{"action": s.action, "args": list(s.args), "kind": s.kind} for s in ss]

        def virtual(ss):
            pairs = zip(steps(ss), ss, strict=True)
            return [{**d, "atom": s.atom, "positive": s.positive} for d, s in pairs]

        return {
            "status": self.status,
            "stage": self.stage,
            "planner": self.planner,
            "confirmed": self.confirmed,
            "optimal": self.optimal,
            "minimal": self.minimal,
            "plan": None if self.plan is None else steps(self.plan),
            "virtual_steps": virtual(self.virtual_steps),
            "goal_list": list(self.goal_list),
            "ring": None if self.ring is None else list(self.ring),
            "reached_alone": self.reached_alone,
            "needed_for": list(self.needed_for),
            "goal_subset": None if self.goal_subset is None else list(self.goal_subset),
            "no_action_for": list(self.no_action),
            "lacks": [
                {"literal": shown(g), "ground": [str(m) for m in g.members]} for g in self.lacks
            ],
            "static_unmet": list(self.static_unmet),
            "static_findings": [_finding(f) for f in self.findings],
            "missing_fact": None
            if self.missing is None
            else {
                "fact": str(self.missing.fact),
                "planner": self.missing.planner,
                "static": self.missing.static,
                "not_alone": [show(a) for a in self.missing.not_alone],
                "others": [str(a) for a in self.missing.others],
                "others_ruled_out": self.missing.others_ruled_out,
            },
            "no_plan_alone": [str(a) for a in self.no_fix],
            "repairs": [r.to_dict() for r in self.repairs],
            "repair_search": None
            if not self.repair_search.searched
            else {
                "candidates": self.repair_search.candidates,
                "tried": self.repair_search.tried,
                "cut": self.repair_search.cut,
                "seconds": round(self.repair_search.seconds, 3),
            },
            "unknown_achievers": list(self.unknown),
            "reason": None if self.why is None else self.why.value,
            "notes": list(self.notes),
            "calls": [asdict(c) for c in self.calls],
            "text": self.text,
        }


def explanation(
    run: Run, task: Task, vset: VirtualSet, repairs: Repairs = NO_REPAIRS
) -> Explanation:
    """Map a Run to the report, with a short text for a person; the repairs searched for
    it (repair/) are listed best first, the best three in the text."""
    plan = None
    if run.plan is not None:
        plan = tuple(_marked(s, vset) for s in run.plan)
    unmet = tuple(
        dict.fromkeys(
            [show(a) for f in run.findings for a in f.unmet]
            + [f"not {show(a)}" for f in run.findings for a in f.holding]
        )
    )
    full = _full_lacks(plan or (), vset, task)
    lacks = tuple(g for g, _ in full) + tuple(lifted(list(run.no_action), task.domain))
    no_fix = _no_fix(run, plan or (), vset, repairs)
    lines = _text(run, plan or (), vset, task, no_fix)
    lines += _repairs(repairs)
    lines.append(trust(run))
    return Explanation(
        run.verdict,
        run.stage,
        run.planner,
        plan,
        tuple(show_goal(g) for g in run.goal_list),
        None if run.ring is None else tuple(show_goal(g) for g in run.ring),
        unmet,
        run.calls + repairs.calls,
        "\n".join(lines),
        run.why,
        run.confirmed,
        run.optimal,
        run.minimal,
        run.notes,
        run.unknown,
        tuple(None if s is None else str(s) for s in run.needed_for),
        None if run.goal_subset is None else tuple(str(g) for g in run.goal_subset),
        tuple(str(g) for g in run.no_action),
        repairs,
        reached_alone=None if run.reached_alone is None else show_goal(run.reached_alone),
        missing=run.missing,
        lacks=lacks,
        findings=run.findings,
        no_fix=no_fix,
    )


def _no_fix(run: Run, plan, vset: VirtualSet, repairs: Repairs) -> tuple[Atom, ...]:
    """The atoms of the ring and of the semi steps that a call proved, each added alone to
    the initial state, to give no plan: a call of the fact search (Run.futile) or a repair
    check (Repairs.no_plan). The layout problem needs them, but adding one of them is no
    way out of it."""
    proved = run.futile | repairs.no_plan
    parts = [lit for g in run.ring or () for lit in g]
    parts += vset.literals(s for s in plan if s.kind == SEMI).values()
    return tuple(dict.fromkeys(a for a in parts if isinstance(a, Atom) and a in proved))


def not_a_fix(atoms: tuple[Atom, ...]) -> str:
    """`adding in(p1, t2) to the initial state gives no plan (a call proved it)`."""
    if len(atoms) == 1:
        return f"adding {spaced(atoms[0])} to the initial state gives no plan (a call proved it)"
    each = " or ".join(map(spaced, atoms))
    said = "gives no plan (proved by the calls made)"
    return f"adding {each}, each alone, to the initial state {said}"


def _finding(f: Finding) -> dict:
    """A blocked achiever for the JSON report: what it would make true and for which step,
    the static atoms that no binding meets (together: each alone has a fact, not all at
    once) and the negated static atoms that hold where the others are met."""
    return {
        "achiever": f.achiever,
        "needed": f.needed,
        "needed_by": f.needed_by,
        "virtual": f.virtual,
        "unmet": [show(a) for a in f.unmet],
        "together": f.together,
        "holding": [show(a) for a in f.holding],
    }


def _repairs(r: Repairs) -> list[str]:
    """The best three verified repairs, and what bounded the search."""
    if not r.candidates:
        return ["no repair found: no change to try follows from this cause"] if r.searched else []
    if not r.found:
        lines = [f"no repair found: {r.tried} of {r.candidates} candidates tried"]
        lines[0] += ", none gave a plan" if r.tried else ""
    else:
        lines = ["repairs (each with a validated plan):"]
        lines += [f"  {i}. {x.sentence()}" for i, x in enumerate(r.found[:3], 1)]
    open_calls = sum(c.status not in ("solved", "unsolvable") for c in r.calls)
    if open_calls:
        lines.append(
            f"{open_calls} repair check{'s' if open_calls > 1 else ''} ended with neither a "
            "plan nor a proof: not counted as repairs"
        )
    if r.cut:
        lines.append(f"the repair search stopped early: {r.cut}")
    return lines


def _marked(step: Step, vset: VirtualSet) -> PlanStep:
    """A plan step with its kind, and a virtual step with the literal it makes true."""
    action = vset.by_name.get(step.action)
    if action is None:
        return PlanStep(step.action, step.args)
    lit = ground_effect(action, step.args)
    atom = lit.atom if isinstance(lit, Not) else lit
    return PlanStep(step.action, step.args, action.kind, str(atom), not isinstance(lit, Not))


def spaced(lit: Atom | Not | str) -> str:
    """An atom as a person reads it: `doorStatus(door12, opened)`."""
    return str(lit).replace(",", ", ")


def trust(run: Run) -> str:
    """One line: is the verdict confirmed, is its plan cost-optimal, are its virtual steps
    minimal."""
    parts = ["confirmed" if run.confirmed else "NOT confirmed"]
    if run.optimal is not None:
        parts.append(
            "plan cost-optimal"
            if run.optimal
            else f"plan not cost-optimal ({run.planner} does not minimise cost)"
        )
    if run.minimal is not None:
        parts.append("virtual steps minimal" if run.minimal else "virtual steps may not be minimal")
    return "trust: " + "; ".join(parts)


def _text(run: Run, plan, vset: VirtualSet, task: Task, no_fix: tuple[Atom, ...]) -> list[str]:
    if run.verdict == "solved":
        cost = task.plan_cost(plan, vset.all)
        n = len(run.plan or ())
        return [f"solved at stage 0 with normal actions only: {n} steps, cost {cost}"]
    if run.verdict == "unexplained":
        return [f"no explanation: {run.reason}"] + [f"note: {n}" for n in run.notes]
    lines: list[str] = []
    full = _full_lacks(plan, vset, task)
    if full:
        lines.append(
            "lack of action:"
            if run.verdict == "lack_of_action"
            else "lack of action and a layout problem:"
        )
        for g, times in full:
            need = "1 step of the plan needs it" if times == 1 else f"{times} steps need it"
            lines.append(_no_action(g, need if len(g.members) == 1 else f"{times} steps need them"))
        if run.findings:
            lines.append("the actions that have such an effect are blocked by static facts:")
            lines += [f"  {line}" for line in _static(run)]
    if run.no_action:
        lines.append("lack of action:")
        need = "the goal" if len(run.goal_list) < 2 else "a plan one level up"
        for g in lifted(list(run.no_action), task.domain):
            lines.append(_no_action(g, f"{need} needs {'it' if len(g.members) == 1 else 'them'}"))
        if run.findings and not full:  # its actions blocked (orchestrate/facts.blocked_lack)
            how = "need what static facts block" if _deeper(run) else "are blocked by static facts"
            lines.append(f"the actions that have such an effect {how}:")
            lines += [f"  {line}" for line in _static(run)]
    if run.verdict in ("layout", "lack_of_action_and_layout"):
        lines += _layout(run)
        if run.findings and not full:
            lines.append("and no action can make a ring atom true where it is needed:")
            lines += [f"  {line}" for line in _static(run)]
    if run.verdict == "static_unmet" and run.findings:
        lines.append("static precondition unmet:")
        lines += [f"  {line}" for line in _static(run)]
    if run.goal_list and (run.verdict != "lack_of_action" or run.no_action and run.findings):
        chain = " -> ".join(show_goal(g) for g in run.goal_list)
        lines.append(f"goal list: {spaced(chain)}")
    semi = _once(s for s in plan if s.kind == SEMI)
    if semi:
        lines.append(
            "semi virtual steps (an action has the effect, but the plan could not reach a "
            "state where it applies): "
            + ", ".join(str(s) + (f" (x{n})" if n > 1 else "") for s, n in semi)
        )
    if no_fix:  # what the layout needs, but no way out of it
        lines.append(f"not a fix alone: {not_a_fix(no_fix)}")
    lines += _missing(run.missing)
    lines += [f"note: {n}" for n in run.notes]
    if run.unknown:
        lines.append("the static check did not finish for: " + ", ".join(map(spaced, run.unknown)))
    return lines


def _deeper(run: Run) -> bool:
    """Stage 3 blocked the last subgoal's achievers one level down only."""
    return all(f.needed_by is not None for f in run.findings if not f.virtual)


def _missing(m: Missing | None) -> list[str]:
    """`static fact missing: adding next(n0, n1) to the initial state gives a plan (...)`."""
    if m is None:
        return []
    out = [
        f"{m.kind} missing: adding {spaced(m.fact)} to the initial state gives a plan "
        f"(found by {m.planner}; without it there is none)"
    ]
    if m.others:
        also = " or ".join(map(spaced, m.others))
        out.append(
            f"  so does adding {also}, each alone (a validated plan each): the task does not "
            "tell which one it lacks"
        )
    if m.others_ruled_out:
        out.append(f"  {ruled_out(m)}")
    if m.not_alone:
        unmet = ", ".join(map(spaced, m.not_alone))
        said = "atom {}, added alone," if len(m.not_alone) == 1 else "atoms {}: each, added alone,"
        out.append(f"  the unmet static {said.format(unmet)} gives no plan (a call proved it)")
    return out


def ruled_out(m: Missing) -> str:
    """`no one of the 34 other candidates, added alone, gives a plan (a call proved it)`
    (empty where no call proved it)."""
    n = m.others_ruled_out
    if not n:
        return ""
    said = "the other candidate" if n == 1 else f"no one of the {n} other candidates"
    verb = "gives no plan" if n == 1 else "gives a plan"
    return f"{said}, added alone, {verb} (a call proved it)"


def _full_lacks(plan, vset: VirtualSet, task: Task) -> list[tuple[Lifted, int]]:
    """The literals of the plan's full steps, grouped by predicate and polarity (lift.py:
    `in(?p, t0)` for in(p2, t0), in(p1, t0) and in(p0, t0)), each with how many steps of
    the plan take a member."""
    times: Counter = Counter()
    for s, n in _once(s for s in plan if s.kind == FULL):
        times[ground_effect(vset.by_name[s.action], s.args)] += n
    return [(g, sum(times[m] for m in g.members)) for g in lifted(list(times), task.domain)]


def _no_action(g: Lifted, need: str) -> str:
    """`  no action makes at(truck1, s1) true (the goal needs it)`; for a group, `  no
    action makes in(?p, t0) true, for ?p = p2, p1, p0 (3 steps need them)`."""
    truth = "false" if isinstance(g.literal, Not) else "true"
    values = values_text(g)
    some = f", for {values}" if values else ""
    return f"  no action makes {spaced(atom_text(g))} {truth}{some} ({need})"


def _for(step: Step | None) -> str:
    return "" if step is None else f" (for {step})"


def _once(steps) -> list[tuple[PlanStep, int]]:
    """Each ground step once, in plan order, with how often the plan takes it."""
    counts = Counter(steps)
    return list(counts.items())


def _static(run: Run) -> list[str]:
    """Case 3's sentence, for any domain: A cannot be done because S does not hold, yet
    the plan needs L for B."""
    lines = []
    # a subgoal of the goal list after the first is needed by the plan one level up
    goal = "the goal needs" if len(run.goal_list) < 2 else "a plan one level up needs"
    for f in run.findings:
        why = _why(f)
        free = ", ".join(f"?{v.lstrip('?')}" for v in f.open)
        some = f" for any {free}" if free else ""
        if f.virtual:
            lines.append(
                f"(not even the virtual action {spaced(f.achiever)} can make "
                f"{spaced(f.needed)}: {why})"
            )
        elif f.needed_by is not None:
            lines.append(
                f"{spaced(f.achiever)} cannot be done{some} because {why}, yet "
                f"{spaced(f.needed)} is needed for {spaced(f.needed_by)}"
            )
        else:
            lines.append(
                f"{spaced(f.achiever)} cannot be done{some} because {why}, yet {goal} "
                f"{spaced(f.needed)}"
            )
    return lines


def _why(f: Finding) -> str:
    """`next(n8, ?n1) does not hold`, or, for atoms that each have a match but no one
    binding of the open variables matches all, `... cannot hold at once`; a negated static
    precondition that blocks where the rest is met, `blocked(s2) holds`."""
    held = " and ".join(spaced(show(a)) for a in f.holding)
    held = f"{held} {'holds' if len(f.holding) == 1 else 'hold'}" if held else ""
    if not f.unmet and held:
        return held  # a negated static precondition: `not blocked(s2)`
    atoms = " and ".join(spaced(show(a)) for a in f.unmet) or "its static preconditions"
    if f.together:
        return f"{atoms} cannot hold at once" + (f", and {held}" if held else "")
    return f"{atoms} {'does' if len(f.unmet) == 1 else 'do'} not hold" + (
        f", and {held}" if held else ""
    )


def _layout(run: Run) -> list[str]:
    if run.ring is not None:
        ring = [spaced(show_goal(g)) for g in run.ring]
        # the steps that need each ring atom: those of the ring's edges, the closing one last
        fors = [_for(s) for s in run.needed_for[-len(ring) :]]
        fors += [""] * (len(ring) - len(fors))
        needs = ring[0] + "".join(
            f" needs {g}{f}, which" for g, f in zip(ring[1:], fors[:-1], strict=True)
        )
        return ["layout problem, a ring of needs:", f"  {needs} needs {ring[0]}{fors[-1]} again"]
    if run.reached_alone is not None:
        g: Goal = run.reached_alone
        parent = run.goal_list[-2] if len(run.goal_list) > 1 else None
        where = f"the plan for {spaced(show_goal(parent))}" if parent else "the plan"
        return [
            "layout problem:",
            f"  {spaced(show_goal(g))} can be reached with the normal actions alone, but "
            f"not in the state where {where} needs it",
        ]
    return ["layout problem"]

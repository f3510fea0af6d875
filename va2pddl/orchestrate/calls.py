"""Caller: makes and records the planner calls of one run, within its time limits.

The solver is passed in (engines.solve for real; tests pass a scripted one). No call
changes anything outside its own planner process.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from unified_planning.model import Problem as UPProblem

from ..defaults import MAX_CHECKS, ONE_STEP_SECONDS, RECHECK_SHARE, SHARE_ATOMS
from ..dsl.syntax import Atom, Not, atom_of
from ..engines import PLANNERS, Outcome, Planner, lead, sas
from ..engines.switch import in_turn
from ..errors import PlannerChoiceError
from ..ground_kinds import blocked_atoms
from ..model import FULL, SEMI, Action, Task
from ..pddl.build import to_up
from ..reach import Relaxed, relaxed_model
from ..virtual import (
    Ground,
    VirtualSet,
    allow_only,
    asked_for,
    at_most_one,
    disable,
    disabled_grounds,
    of_use,
    prune,
)
from .run import Call, Goal, show_goal

Solver = Callable[[UPProblem, Planner, "float | None"], Outcome]
#: a task and the virtual actions its calls may take
Base = tuple[Task, tuple[Action, ...]]

#: the goal recorded for the relaxed-reachability run of `prune` (no planner call)
REACHABILITY = "(relaxed reachability)"
#: the goal recorded for the translation that the goal-list calls share (engines/sas.py)
TRANSLATION = "(shared translation)"
#: the planner recorded for stage 0's answer from the relaxed model (no planner call)
RELAXATION = "relaxed-reachability"
RELAXED_WHY = "the goal is not reached even with every delete ignored (relaxed reachability)"


@dataclass(frozen=True)
class Attempt:
    """A call for one goal: what it gave, and the task and actions it was made on."""

    outcome: Outcome
    task: Task
    actions: tuple[Action, ...]


def _literal(g: Atom | Not) -> sas.Literal:
    atom = atom_of(g)
    return atom.pred, not isinstance(g, Not), tuple(str(a) for a in atom.args)


def cost_aware() -> list[str]:
    """The registry's planners that plan with action costs (the virtual stages need them)."""
    return [p.name for p in PLANNERS.values() if p.uses_costs]


@dataclass
class Caller:
    task: Task
    virtual: VirtualSet
    solver: Solver
    planner: Planner  # the planner of the stages with virtual actions
    first: Planner | None = None  # stage 0's planner; None: `planner`
    timeout: float | None = None  # in total
    call_timeout: float | None = None  # per planner call
    progress: Callable[[str], None] = lambda _msg: None
    # Switch off the semi X_e_s whose s the normal actions reach in the delete relaxation
    # (reach.py); a pruned call that finds no plan is made again without the pruning.
    prune: bool = False
    # With pruning, a first try before the pruned one without the semi virtual actions of
    # statically blocked atoms too (ground_kinds.blocked_atoms), where there are some.
    blocked_last: bool = False
    max_checks: int = MAX_CHECKS
    # After the verdict, which static fact added gives a plan (facts.py).
    missing_fact: bool = False
    # Before the virtual stages, find the goal atoms that fail together (subset.py).
    goal_subset: bool = False
    # Translate the task of the goal-list calls once and only search it per call, where
    # the planner is a Fast Downward search (engines/sas.py): True always, None where
    # pruning found at least SHARE_ATOMS reachable atoms, False never (tests' scripted
    # solvers). Other planners take `solver` for every call.
    share: bool | None = False
    calls: list[Call] = field(default_factory=list)
    _start: float = field(default_factory=time.perf_counter)
    _pruned: tuple[Task, tuple[Action, ...]] | None = None
    _unblocked: tuple[tuple[Base, Base] | None] | None = None
    _translated: dict = field(default_factory=dict)
    _reached: tuple[Relaxed | None] | None = None  # reach.py's answer, once known

    # -- what a stage asks for ---------------------------------------------------------

    def attempt(
        self, stage: int, kinds: tuple[str, ...], goal: Goal, disable_goal: bool, purpose="stage"
    ) -> Attempt:
        """One call for goal g with the virtual actions of `kinds`: pruned first where
        pruning is on, and again without it if the pruned call finds no plan; with
        `blocked_last`, pruned and then whole without the statically blocked atoms, and
        then the whole task, each where the one before found no plan. With
        `disable_goal`, the virtual actions whose effect is in g are off (Sec. 5.1 step 2)."""
        bases = self._bases(stage, kinds)
        for i, (base, virtual, shown) in enumerate(bases):
            task, actions = self._task_for(kinds, goal, base, virtual, disable_goal)
            pruned = i < len(bases) - 1
            tag = "unpruned" if i > 0 and purpose == "stage" else purpose
            via = self._shared(stage, kinds, goal, base, virtual) if disable_goal else None
            outcome = self.call(stage, goal, task, actions, tag, shown, via)
            if pruned and outcome.status == "solved":
                # optimal in the pruned task only: a switched-off semi step might be cheaper
                outcome = replace(outcome, optimal=False)
            if outcome.status != "unsolvable":
                break
        return Attempt(outcome, task, actions)

    def restricted(
        self, stage: int, goal: Goal, allowed: frozenset[Ground], purpose: str
    ) -> Outcome:
        """A call for goal g with the normal actions and only the `allowed` ground virtual
        actions; a re-check that only refines a plan found already, so within RECHECK_SHARE
        of the run's time left (where it has a total limit)."""
        assert self.task.problem is not None
        p = self.task.problem
        base = Task(self.task.domain, replace(p, goal=goal))
        task, kept = allow_only(base, self.virtual.all, allowed)
        via = self._shared_restricted(stage, goal, allowed)
        left = self.total_left()
        within = None if left is None else max(left, 0.0) * RECHECK_SHARE
        actions = self.task.domain.actions + kept
        o = self.call(stage, goal, task, actions, purpose, via=via, within=within)
        return replace(o, optimal=False)  # optimal among the allowed steps only

    def one_step(self, stage: int, goal: Goal, kind: str, disable_goal: bool) -> Outcome:
        """A re-check call for g with the normal actions and at most one virtual step, of
        `kind` (`virtual.at_most_one`), on the first task that a call of that kind tries
        (`_bases`: the pruned one, and with `blocked_last` without the statically blocked
        atoms): does one virtual step do what a plan did with several? Within
        ONE_STEP_SECONDS; only its plan is taken (a "no plan" of a pruned task proves
        nothing), so no later task is tried."""
        base, virtual, _shown = self._bases(stage, (kind,))[0]
        task, actions = self._task_for((kind,), goal, base, virtual, disable_goal)
        normal = len(self.task.domain.actions)
        task, one = at_most_one(task, actions[normal:])
        tag = " [one virtual step]"
        o = self.call(
            stage, goal, task, actions[:normal] + one, "minimise", tag, within=ONE_STEP_SECONDS
        )
        return replace(o, optimal=False)  # optimal among the one-step plans only

    def checks_left(self) -> int:
        return self.max_checks - sum(
            c.purpose in ("minimise", "recheck") and c.planner != RELAXATION for c in self.calls
        )

    def call(
        self,
        stage: int,
        goal: Goal,
        task: Task,
        actions: tuple[Action, ...],
        purpose: str = "stage",
        tag: str = "",
        via: Solver | None = None,
        within: float | None = None,
    ) -> Outcome:
        """One planner call (by `via`, if given, else by the solver), recorded, within
        `within` seconds if given; a spent time budget answers `timeout` unasked."""
        planner = self._planner(stage)
        shown = show_goal(goal) + tag
        limit = self._remaining()
        if limit is not None and limit <= 0:
            outcome = Outcome("timeout", planner.name, reason="the total time limit was reached")
        else:
            what = "" if purpose == "stage" else f"{purpose}: "
            self.progress(
                f"  {what}planning for {shown} with {planner.name} ({len(actions)} action schemas)"
            )
            problem = to_up(task, actions)
            limit = self._remaining()  # the UP problem's building is inside the limit
            if within is not None and (limit is None or within < limit):
                limit = within
            limit = None if limit is None else max(limit, 0.01)
            outcome = (via or self.solver)(problem, planner, limit)
        self.calls.append(
            Call(
                stage,
                shown,
                outcome.status,
                round(outcome.seconds, 3),
                round(outcome.in_planner, 3),
                outcome.planner or planner.name,
                purpose,
            )
        )
        self.progress(
            f"  -> {outcome.status} in {outcome.seconds:.2f} s"
            + (f" ({outcome.reason})" if outcome.reason else "")
        )
        return outcome

    def first_planner(self) -> Planner:
        """Stage 0's planner: `first` (else `planner`), or the registry's `large` one in its
        place where pruning is on and finds at least SHARE_ATOMS reachable atoms; the
        relaxed reachability is then computed before stage 0, once for the run."""
        first = self.first or self.planner
        found = self._stage0_model()
        if first.large is None or found is None or len(found.atoms) < SHARE_ATOMS:
            return first
        return PLANNERS[first.large]

    def _stage0_model(self) -> Relaxed | None:
        """The relaxed model where the fast mode computes it before stage 0, to choose its
        planner (pruning on, and a stage-0 planner with a `large` one): once for the run;
        None elsewhere, or where it was not found."""
        first = self.first or self.planner
        if first.large is None or not self.prune:
            return None
        self._reach(0)
        return self._relaxed

    # -- helpers -----------------------------------------------------------------------

    def _shared(self, stage: int, kinds, goal: Goal, base: Task, virtual) -> Solver | None:
        """A solver for a goal-list call that searches the SAS task of `base` with the
        virtual actions of `kinds` that are of use (`virtual.of_use`), translated once for
        all such calls (engines/sas.py):
        the call's goal is set and its switched-off ground actions are left out. Where the
        translator fails or the goal is not in the SAS task, the call takes `solver`."""
        wanted = self.large if self.share is None else self.share
        if not wanted or sas.search_config(lead(self._planner(stage))) is None:
            return None
        assert base.problem is not None
        # the virtual actions that no precondition or goal asks for are left out as well
        kept = of_use(tuple(a for a in virtual if a.kind in kinds), asked_for(self.task))
        off = disabled_grounds(kept, goal)
        literals = tuple(_literal(g) for g in goal)
        whole = Task(base.domain, replace(base.problem, goal=goal))  # every virtual action on

        def solve(problem: UPProblem, p: Planner, limit: float | None) -> Outcome:
            key = (id(base), kinds)
            t = self._translated.get(key)
            if t is None:
                t = self._translate(stage, whole, kept, lead(p), limit)
                if isinstance(t, Outcome) and t.status == "timeout":
                    return replace(t, planner=p.name)  # not kept: a later call may try again
                self._translated[key] = t
                limit = self._remaining()
            if isinstance(t, Outcome):
                return self.solver(problem, p, limit)
            return self._searching(t, literals, {t.operator(g) for g in off})(problem, p, limit)

        return solve

    def _planner(self, stage: int) -> Planner:
        """The planner of a stage's calls: stage 0's (`first_planner`), else `planner`, or
        the registry's `large` one in its place where the relaxed reachability found at
        least SHARE_ATOMS atoms (the fast mode's SymK beside fd-greedy is for small tasks
        only: on a large one its own translation takes memory and a core for the whole call)."""
        if stage == 0:
            return self.first_planner()
        if not self.planner.uses_costs:
            raise PlannerChoiceError(
                f"stage 0 found no plan, and planner {self.planner.name} ignores action "
                f"costs, so it would take virtual actions as freely as normal ones; plan the "
                f"stages with virtual actions with one of: {', '.join(cost_aware())}"
            )
        if self.planner.large is not None and self.large:
            return PLANNERS[self.planner.large]
        return self.planner

    def _task_for(self, kinds, goal: Goal, base: Task, virtual, disable_goal: bool):
        assert base.problem is not None
        p = base.problem
        task = Task(base.domain, replace(p, goal=goal))
        kept = tuple(a for a in virtual if a.kind in kinds)
        if disable_goal:
            task, kept = disable(task, kept, goal)
        return task, self.task.domain.actions + kept

    def _shared_restricted(
        self, stage: int, goal: Goal, allowed: frozenset[Ground]
    ) -> Solver | None:
        """A solver for a re-check with only the `allowed` ground virtual actions, on the
        stage-2 translation that the goal-list calls share, where one was made: its other
        virtual operators are left out. Where an allowed one is not in it, the UP path."""
        shared = [t for t in self._translated.values() if isinstance(t, sas.Translated)]
        if not shared or sas.search_config(lead(self._planner(stage))) is None:
            return None
        t = shared[0]
        off = t.all_but(set(self.virtual.by_name), allowed)
        if off is None:
            return None
        return self._searching(t, tuple(_literal(g) for g in goal), off)

    def _searching(self, t: sas.Translated, literals, off: set[str]) -> Solver:
        """A solver that searches `t` for `literals` without the operators `off`, and
        takes `solver` where the goal is not in `t`; the portfolio's lead searches, and
        hands over after SWITCH_SECONDS as a call of its own would (engines/switch.py)."""

        def solve(problem: UPProblem, p: Planner, limit: float | None) -> Outcome:
            if not t.has(literals):
                return self.solver(problem, p, limit)

            def once(q: Planner, within: float | None) -> Outcome:
                o = sas.search(t, problem, literals, off, q, within)
                assert o is not None  # t.has(literals)
                return o

            return in_turn(lead(p), limit, once)

        return solve

    def _translate(self, stage: int, whole: Task, kept, p: Planner, limit: float | None):
        """The shared translation (engines/sas.py), recorded as a call of its own."""
        start = time.perf_counter()
        up_problem = to_up(whole, self.task.domain.actions + kept)
        t = sas.translate(up_problem, p.shared_translate_options, limit)
        status = t.status if isinstance(t, Outcome) else "done"
        inside = t.seconds if isinstance(t, Outcome | sas.Translated) else 0.0
        seconds = round(time.perf_counter() - start, 3)
        self.calls.append(
            Call(stage, TRANSLATION, status, seconds, round(inside, 3), p.name, "translation")
        )
        self.progress(f"  shared translation: {status} in {seconds:.2f} s")
        return t

    def _pruned_base(self, stage: int) -> tuple[Task, tuple[Action, ...]]:
        """The task with the semi virtual actions of relaxed-reachable atoms off. Full ones
        stay: a full X_e_s may have a reachable s (true at the start, deleted by an action,
        added by none), and without it a stage-2 call could answer differently."""
        if self._pruned is None:
            reach = self._reach(stage)
            if reach is None:
                self._pruned = (self.task, self.virtual.all)
            else:
                task, semi = prune(self.task, self.virtual.semi, reach)
                full = tuple(a for a in self.virtual.all if a.kind == FULL)
                self._pruned = (task, full + semi)
        return self._pruned

    def _bases(
        self, stage: int, kinds: tuple[str, ...]
    ) -> list[tuple[Task, tuple[Action, ...], str]]:
        """The tasks a call with the virtual actions of `kinds` tries in order, each with
        its virtual actions and the tag of its goal: pruned first where pruning is on and
        semi ones are asked for (with `blocked_last`, pruned and then whole without the
        statically blocked atoms), the whole task last."""
        bases = [(self.task, self.virtual.all, "")]
        if self.prune and SEMI in kinds:
            unblocked = self._unblocked_bases(stage)
            if unblocked is None:
                bases.insert(0, (*self._pruned_base(stage), " [pruned]"))
            else:
                first, then = unblocked
                bases[:0] = [
                    (*first, " [pruned, blocked atoms off]"),
                    (*then, " [blocked atoms off]"),
                ]
        return bases

    def _unblocked_bases(self, stage: int) -> tuple[Base, Base] | None:
        """With `blocked_last`, the pruned task and the whole one, each with the semi virtual
        actions of statically blocked atoms off (ground_kinds.blocked_atoms), once for the
        run: a goal-list call tries them in this order before the whole task. None where
        no atom is blocked, or on a large task (at least SHARE_ATOMS relaxed atoms), whose
        calls share one translation of the pruned task (issue 13)."""
        if not self.blocked_last:
            return None
        if self._unblocked is None:
            self._unblocked = (None,)
            reach = self._reach(stage)
            if reach is not None and len(reach) < SHARE_ATOMS:
                blocked = blocked_atoms(self.task, self.virtual) - reach
                if blocked:
                    full = tuple(a for a in self.virtual.all if a.kind == FULL)
                    pruned, semi = prune(self.task, self.virtual.semi, reach | blocked)
                    whole, semi_all = prune(self.task, self.virtual.semi, blocked)
                    self._unblocked = (((pruned, full + semi), (whole, full + semi_all)),)
                    self.progress(f"  {len(blocked)} atoms are statically blocked")
        return self._unblocked[0]

    def blocked_unused(self) -> bool:
        """True when the goal-list calls went without some statically blocked atoms
        (`blocked_last`), which a run with them could take."""
        return self.blocked_last and self._unblocked is not None and self._unblocked[0] is not None

    def relaxed_proof(self, goal: Goal, purpose: str = "stage", stage: int = 0) -> Outcome | None:
        """A stage-0 answer without a planner where the relaxed model, computed before stage
        0 to choose its planner (`_stage0_model`), does not reach `goal`: the proof of no
        plan that Fast Downward's translator gives before any search. For the task's own
        goal the model's answer; for another (a goal subset), an atom of it that the model
        does not reach and that is not true at the start (the model reaches all the atoms
        it reaches together; a negated atom proves nothing here)."""
        found = self._stage0_model()
        p = self.task.problem
        assert p is not None
        if found is None:
            return None
        if goal == p.goal:
            if found.goal_reachable:
                return None
        else:
            init = set(p.init)
            if all(isinstance(g, Not) or g in found.atoms or g in init for g in goal):
                return None
        return self._relaxed_no_plan(stage, goal, purpose=purpose)

    def relaxed_stage_proof(self, stage: int, kinds: tuple[str, ...], goal: Goal) -> Outcome | None:
        """Where the relaxed model computed before stage 0 did not reach the task's goal
        (stage 0's proof, `relaxed_proof`), the same check with the virtual actions of
        `kinds` added: a stage whose goal the delete relaxation does not reach has no plan
        either, and no search need prove it. None where the model reaches the goal or was
        not computed; recorded as a call of its own."""
        if self._relaxed is None or self._relaxed.goal_reachable:
            return None
        task, actions = self._task_for(kinds, goal, self.task, self.virtual.all, False)
        start = time.perf_counter()
        found, inside = relaxed_model(task, self._remaining(), actions)
        if found is None or found.goal_reachable:
            return None
        seconds = round(time.perf_counter() - start, 3)
        said = f" ({len(actions)} action schemas)"
        return self._relaxed_no_plan(stage, goal, seconds, inside, said)

    def _relaxed_no_plan(
        self, stage: int, goal: Goal, seconds=0.0, inside=0.0, said="", purpose="stage"
    ) -> Outcome:
        """The relaxed model's proof that `goal` has no plan, recorded as a call."""
        o = Outcome("unsolvable", RELAXATION, seconds=seconds, reason=RELAXED_WHY)
        shown = show_goal(goal)
        self.calls.append(
            Call(stage, shown, o.status, seconds, round(inside, 3), RELAXATION, purpose)
        )
        what = "" if purpose == "stage" else f"{purpose}: "
        self.progress(f"  {what}planning for {shown}: no plan, {RELAXED_WHY}{said}")
        return o

    def _reach(self, stage: int) -> frozenset[Atom] | None:
        """The relaxed-reachable atoms (reach.py), computed once for the run and recorded as
        a call of its own; None where they were not found (then nothing is pruned)."""
        if self._reached is None:
            start = time.perf_counter()
            found, inside = relaxed_model(self.task, self._remaining())
            seconds = round(time.perf_counter() - start, 3)
            self.calls.append(
                Call(stage, REACHABILITY, "done", seconds, round(inside, 3), "", "reachability")
            )
            self._reached = (found,)
            if found is not None:
                reached = f"{len(found.atoms)} atoms are reachable without virtual actions"
                self.progress(f"  relaxed reachability: {reached}")
        return None if self._relaxed is None else self._relaxed.atoms

    @property
    def _relaxed(self) -> Relaxed | None:
        """reach.py's answer (None: not computed, or not found)."""
        return self._reached[0] if self._reached is not None else None

    @property
    def _reachable(self) -> int:
        """The atoms that the relaxed reachability found (0: not computed, or none)."""
        return 0 if self._relaxed is None else len(self._relaxed.atoms)

    @property
    def large(self) -> bool:
        """Whether pruning found at least SHARE_ATOMS reachable atoms (a large task)."""
        return self._reachable >= SHARE_ATOMS

    def model_seconds(self) -> float:
        """The seconds inside the relaxed model's process (reach.py), 0 where it was not
        computed."""
        return sum(c.in_planner for c in self.calls if c.purpose == "reachability")

    def total_left(self) -> float | None:
        """Seconds left of the run's total time limit (None: no limit)."""
        if self.timeout is None:
            return None
        return self.timeout - (time.perf_counter() - self._start)

    def _remaining(self) -> float | None:
        limits = [t for t in (self.call_timeout,) if t is not None]
        if self.timeout is not None:
            limits.append(self.timeout - (time.perf_counter() - self._start))
        return min(limits) if limits else None

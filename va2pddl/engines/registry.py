"""The planners va2pddl knows: a name, what each really supports, and how to call it.

What an entry supports is our own measured claim, checked by tests/test_engines.py on
templates that need each feature, because an engine's own claim is not to be trusted:
UP's fast-downward-opt claims conditional effects, but its lmcut heuristic rejects them
(Fast Downward exit code 34) and UP only warns.
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass

from ..defaults import SWITCH_SECONDS

#: what a task may need, as named by model.features()
FEATURES = (
    "action_costs",
    "negative_preconditions",
    "disjunctive_preconditions",
    "conditional_effects",
    "forall_effects",
)

_ALL = frozenset(FEATURES)

#: Fast Downward's translator option that skips "Reordering and filtering variables"
SKIP_REORDERING = "--skip-variable-reordering"


@dataclass(frozen=True)
class Planner:
    """A planner configuration: a UP OneshotPlanner name with parameters."""

    name: str
    engine: str
    params: tuple[tuple[str, str], ...] = ()
    optimal: bool = False  # returns cost-optimal plans, so a virtual action is a last resort
    supports: frozenset[str] = _ALL
    note: str = ""
    verified: bool = True  # False: capabilities are the engine's own claim
    # A planner whose "unsolvable" is checked by this one before it is believed: ENHSP's
    # heuristic overflows on long plans (seen on a 100-room corridor) and it then prints
    # "unsolvable", and up_enhsp takes every exit 0 without a plan for a proof, whatever
    # ENHSP's configuration (both ENHSP entries are confirmed).
    confirm_with: str | None = None
    # Options for Fast Downward's translator (UP's `fast-downward` engine takes them;
    # `fast-downward-opt` does not). Skipping the variable reordering is sound for every
    # heuristic that does not read the causal-graph order (Fast Downward warns only about
    # the causal-graph heuristic), but the order steers a greedy search's ties: with it
    # skipped, fd-greedy's explanations changed on three tasks of tests/ (one in kind), so
    # only lama-first, whose stage-0 answer is a plan or a proof, takes it (README).
    translate_options: tuple[str, ...] = ()
    # Options for the one translation that the goal-list calls of a large task share
    # (engines/sas.py): there the order steers the ties of every call of a run, which the
    # per-call path's explanations were never measured on, so the reordering may go.
    shared_translate_options: tuple[str, ...] = ()
    # A regular expression of the log that turns UP's UNSOLVABLE_INCOMPLETELY into a proof:
    # SymK exits 12 ("search unsolved, incomplete") also when it has searched everything.
    proof_in_log: str | None = None
    # A portfolio: these planners side by side, one process each; the first one's plan or
    # any one's proof wins, and the others are killed (engines.solve.race)
    members: tuple[str, ...] = ()
    # The planner that takes this one's place in the fast mode where pruning finds at
    # least defaults.SHARE_ATOMS relaxed-reachable atoms (orchestrate/calls.py)
    large: str | None = None
    # The planner that a call of this one which has not ended after defaults.SWITCH_SECONDS
    # hands the rest of its time to (engines/switch.py)
    then: str | None = None

    @property
    def uses_costs(self) -> bool:
        """Plans with action costs; a planner that ignores them takes a virtual action as
        freely as a normal one, so it explains nothing."""
        return "action_costs" in self.supports

    def lacks(self, needed: frozenset[str]) -> list[str]:
        """The needed features this planner cannot handle (costs it merely ignores are not)."""
        return sorted(needed - self.supports - {"action_costs"})


PLANNERS: dict[str, Planner] = {
    p.name: p
    for p in (
        Planner(
            "fast-downward-opt",
            "fast-downward-opt",
            optimal=True,
            supports=_ALL - {"conditional_effects"},
            note="A* with LM-cut; rejects conditional effects whose condition is a real "
            "condition (only `(-p <- p)` passes)",
        ),
        Planner(
            "fd-hmax",
            "fast-downward",
            (("fast_downward_search_config", "astar(hmax())"),),
            optimal=True,
            note="Fast Downward A* with h^max: optimal, and plans conditional effects",
        ),
        Planner(
            "enhsp-opt",
            "enhsp-opt",
            optimal=True,
            confirm_with="fd-hmax",
            note="ENHSP A* with h^rmax (Java); a proof of no plan is confirmed by fd-hmax",
        ),
        Planner(
            "fd-greedy",
            "fast-downward",
            (
                (
                    "fast_downward_search_config",
                    "let(hff,ff(),lazy_greedy([hff],preferred=[hff],reopen_closed=false))",
                ),
            ),
            note="Fast Downward greedy best-first with h^FF on the real costs: satisficing, "
            "but it steers clear of costly (virtual) actions; after "
            f"{SWITCH_SECONDS:g} s without an end, fd-greedy-2q takes the rest of the call's "
            "time",
            shared_translate_options=(SKIP_REORDERING,),
            then="fd-greedy-2q",
        ),
        Planner(
            "fd-greedy-2q",
            "fast-downward",
            (
                (
                    "fast_downward_search_config",
                    # two queues taken in turn: h^FF on the real costs, which shuns the
                    # costly virtual actions, and h^FF on unit costs, which does not search
                    # the whole normal state space before it takes a virtual step
                    "let(hff,ff(),let(hone,eval_modify_costs(ff(),cost_type=one),"
                    "lazy_greedy([hff,hone],preferred=[hff,hone],reopen_closed=false)))",
                ),
            ),
            note="fd-greedy with a second queue, h^FF on unit costs, taken in turn with the "
            "first: satisficing; where fd-greedy stalls on a plateau of the real costs",
            shared_translate_options=(SKIP_REORDERING,),
        ),
        Planner(
            "fast-downward",
            "fast-downward",
            supports=_ALL - {"action_costs"},
            note="lama-first; satisficing, ignores action costs",
            translate_options=(SKIP_REORDERING,),
        ),
        Planner(
            "fd-ff-first",
            "fast-downward",
            (
                (
                    "fast_downward_search_config",
                    "let(hff,eval_modify_costs(ff(),cost_type=one),"
                    "lazy_greedy([hff],preferred=[hff],cost_type=one,reopen_closed=false))",
                ),
            ),
            supports=_ALL - {"action_costs"},
            note="lama-first without its landmarks: greedy best-first with h^FF and preferred "
            "operators, ignoring action costs; the plan finder of stage 0 on a large task",
            translate_options=(SKIP_REORDERING,),
        ),
        Planner(
            "fd-blind",
            "fast-downward",
            (("fast_downward_search_config", "astar(blind())"),),
            optimal=True,
            note="Fast Downward A* blind: optimal, and a prover: its no plan is a proof by "
            "searching every reachable state, after the translator's relaxed check",
        ),
        Planner(
            "symk-opt",
            "symk-opt",
            optimal=True,
            note="SymK bidirectional symbolic search (optional: pip install up-symk); its "
            "no plan is a proof when the cost bound it proved has reached infinity",
            # SymK's lower bound on a plan's cost, proved by its search, reached infinity:
            # `BOUND: 2147483647 < 2147483647 [0/1 plans]` (the bound SymK calls infinite)
            proof_in_log=r"BOUND: 2147483647 < 2147483647 \[0/",
        ),
        Planner(
            "lama+blind",
            "",
            supports=_ALL - {"action_costs"},
            note="stage 0 of the fast mode: lama-first (finds the plan) beside fd-blind "
            "(proves no plan), one process each; lama-first's plan or the first proof wins",
            members=("fast-downward", "fd-blind"),
            large="fd-ff-first",
        ),
        Planner(
            "greedy+symk",
            "",
            note="the stages with virtual actions of the fast mode, where up-symk is "
            "installed: fd-greedy (finds the plan) beside SymK (proves no plan), one process "
            "each; fd-greedy's plan or the first proof wins; fd-greedy alone on a large task",
            members=("fd-greedy", "symk-opt"),
            large="fd-greedy",
        ),
        Planner(
            "enhsp",
            "enhsp",
            supports=_ALL - {"action_costs"},
            confirm_with="fd-hmax",
            note="ENHSP greedy best-first with h^add; satisficing, ignores action costs; a "
            "proof of no plan is confirmed by fd-hmax",
        ),
    )
}

#: `auto` takes the first of these that supports everything the task needs
AUTO_ORDER = ("fast-downward-opt", "fd-hmax", "enhsp-opt")
DEFAULT_PLANNER = "auto"


def lead(p: Planner) -> Planner:
    """The planner whose plans a portfolio reports (its first member); p itself otherwise.
    It alone searches a translation that calls share (engines/sas.py)."""
    return PLANNERS[p.members[0]] if p.members else p


def engines_of(p: Planner) -> list[str]:
    """The UP engines a planner runs: its own, or those of a portfolio's members."""
    return [PLANNERS[m].engine for m in p.members] if p.members else [p.engine]


#: the Python package of each UP engine the registry uses, as UP's engine factory names them
ENGINE_PACKAGES = {
    "fast-downward": "up_fast_downward",
    "fast-downward-opt": "up_fast_downward",
    "enhsp": "up_enhsp",
    "enhsp-opt": "up_enhsp",
    "symk-opt": "up_symk",
}


def installed(p: Planner) -> bool:
    """Whether the packages of the planner's UP engines are installed: found without
    importing them (UP's engine factory costs seconds of start-up); tests check that this
    agrees with the factory."""
    return all(
        e in ENGINE_PACKAGES and importlib.util.find_spec(ENGINE_PACKAGES[e]) is not None
        for e in engines_of(p)
    )


def describe(p: Planner, java: bool, found_by_up: bool = False) -> dict:
    """One row of `va2pddl engines` and of the service's `GET /planners`: whether the
    planner is usable here (`yes`, or why not), and each feature `yes`, `no` or `ignores`
    (action costs that it plans without)."""
    here = found_by_up or installed(p)
    usable = here and (java or not any("enhsp" in e for e in engines_of(p)))
    return {
        "name": p.name,
        "usable": "yes" if usable else ("no: java not found" if here else "no: not installed"),
        "optimal": p.optimal,
        "supports": {
            f: "yes" if f in p.supports else ("ignores" if f == "action_costs" else "no")
            for f in FEATURES
        },
        "note": p.note,
        "verified": p.verified,
        "translate_options": list(p.translate_options),
        "shared_translate_options": list(p.shared_translate_options),
        "large": p.large,
    }

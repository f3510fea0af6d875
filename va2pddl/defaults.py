"""The default bounds and modes of a run, for the library and the command line alike (kept
apart from the modules that plan, so that the CLI can read them without importing UP)."""

import os

#: how `explain` runs the stages (see api.explain's docstring)
MODES = ("fast", "naive")
DEFAULT_MODE = "fast"
#: the planners of the fast mode: stage 0, and the stages with virtual actions under `auto`
SATISFICING = "lama+blind"
FAST_PLANNER = "fd-greedy"
#: in FAST_PLANNER's place where up-symk is installed: fd-greedy beside SymK's prover
FAST_PORTFOLIO = "greedy+symk"

#: seconds after which a call of a planner with a `then` (fd-greedy) hands the rest of its
#: time to that one (engines/switch.py): greedy best-first on the real costs can search the
#: whole normal state space before it takes one costly virtual step (barman: past 60 s),
#: where a second queue on unit costs finds the plan in half a second
SWITCH_SECONDS = 10.0

#: the goal-list calls share one translation (engines/sas.py) when pruning found at least
#: this many atoms reachable: below it a translation per call costs little (a 100-room
#: corridor has about 10,000) and the calls keep the per-call path that every explanation
#: of the tests and the bench suite was measured on (README, "Sharing the translation")
SHARE_ATOMS = 50_000

#: seconds of `explain --timeout` kept for the end of a run (README, `--timeout`): on
#: bag-gripper prob03, whose stage-0 portfolio runs to the limit, the killed planners'
#: calls ended 0.03 s past their deadline at --timeout 20 and 120, 0.11 s past it at 300,
#: and the report and the exit took 0.01 to 0.02 s more
END_SECONDS = 0.5

#: extra calls a run may spend on the re-checks (minimising virtual steps, stage 2 without
#: the full virtual actions) when --max-checks is not given
MAX_CHECKS = 12
#: seconds the re-check that asks for one virtual step instead of several may take: it only
#: refines a plan that already decides (orchestrate/checks.py); on an elevators task fd-greedy
#: took 21 s to find such a plan, for a cause no better than the greedy plan's
ONE_STEP_SECONDS = 5.0
#: the share of a run's time left that a `minimise` re-check (a plan without one of the
#: virtual steps) may take, where the run has a total limit: it only refines a plan that
#: decides already, and on bag-barman prob01 one such call took 266 of 300 s, ending
#: without an answer, and left the goal-list loop no time
RECHECK_SHARE = 0.25
#: seconds each call of the search for missing static facts may take (orchestrate/facts.py):
#: it runs after a verdict, so it may add to every run's wall time
FACTS_SECONDS = 5.0
#: ... or this many times stage 0's proof of no plan, where that is longer, up to
#: FACTS_MAX_SECONDS: a fact call searches the task with at most one fact added, so about
#: the states that stage 0 searched, and a fixed bound alone is the machine's speed. On
#: bag-barman the call that names the fact took 0.9 to 1.6 times stage 0's proof (prob02:
#: 5.01 s after a 3.2 s proof, past the 5 s; prob01: 4.5 s, and at 5 s in another run)
FACTS_SCALE = 3.0
FACTS_MAX_SECONDS = 30.0

#: the defaults of `explain`'s --repairs, --repair-time, --repair-call-time, and how many
#: repairs are wanted
MAX_REPAIR_CALLS = 8
REPAIR_SECONDS = 60.0
REPAIR_CALL_SECONDS = 10.0
#: repair checks side by side: the verifier is one planner process, so one a core, two at most
REPAIR_JOBS = min(2, os.cpu_count() or 1)
WANTED = 3

"""The relaxed model of Fast Downward's translator, alone: `python -m va2pddl.engines.fd_model
DOMAIN PROBLEM OUT` writes to OUT, as JSON, the fluent atoms that the delete relaxation
reaches (`[pred, a, b]`, in the translator's PDDL names) and whether it reaches the goal.

It runs the translator's own steps (`fast_downward.translate`, the translator package that
up-fast-downward depends on) up to the Datalog model that decides relaxed reachability,
and stops there: on a 512-room corridor that is 12 s and 0.5 GB, where the whole
translator, which also instantiates, encodes and simplifies every operator, takes 91 s
(and 2.2 GB on the solvable twin). A goal that the model does not reach is the proof of no
plan that the translator gives before any search. reach.py runs it in a process of its
own, so that a time limit can kill it.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys


def relaxed(domain: str, problem: str) -> dict:
    """{"goal_reachable": bool, "atoms": [[pred, arg, ...], ...]}: the model's fluent
    atoms, sorted."""
    from fast_downward.translate import (  # the translator's modules, as its main() runs them
        build_model,
        instantiate,
        normalize,
        options,
        pddl_parser,
        pddl_to_prolog,
    )

    options.set_options([domain, problem])
    with contextlib.redirect_stdout(io.StringIO()):  # the translator prints its timers
        task = pddl_parser.open(domain_filename=domain, problem_filename=problem)
        normalize.normalize(task)
        model = build_model.compute_model(pddl_to_prolog.translate(task))
        facts = instantiate.get_fluent_facts(task, model)
    atoms = sorted([f.predicate, *f.args] for f in facts)
    # the translator's own test of the goal (instantiate.instantiate)
    goal = any(atom.predicate == "@goal-reachable" for atom in model)
    return {"goal_reachable": goal, "atoms": atoms}


def main(argv: list[str]) -> int:
    domain, problem, out = argv
    found = relaxed(domain, problem)
    with open(out, "w") as f:
        json.dump(found, f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

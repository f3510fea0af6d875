"""One benchmark run in its own process: `python -m va2pddl.bench.worker ...` explains one
task with one configuration and writes what it measured as JSON.

The process measures its own peak memory and that of its planner children. SIGTERM (sent
by the runner or by Lab on a time limit) ends it through the normal exception path, so the
planner call under way is killed with its whole process group (engines.solve).
"""

from __future__ import annotations

import argparse
import json
import re
import resource
import signal
import sys
import time
from pathlib import Path

from ..engines.deferred import defer
from . import configs
from .score import causes, groups, no_fix


def _stop(signum, _frame):
    raise KeyboardInterrupt(f"signal {signum}")


def run(domain: str, problem: str, config: str, timeout: float) -> dict:
    """Explain one task; every figure the runner records, as a dict."""
    before = time.perf_counter()
    from .. import api  # Python and UP start-up, recorded apart from the run
    from ..errors import Va2pddlError
    from ..orchestrate import REACHABILITY, TRANSLATION
    from ..repair import Bounds

    start = time.perf_counter()
    startup = start - before
    try:
        cfg = configs.get(config)
        task = api.load(domain, problem)
        bounds = Bounds() if cfg.repairs is None else Bounds(max_calls=cfg.repairs)
        e = api.explain(
            task,
            cfg.planner,
            timeout=timeout,
            mode=cfg.mode,
            prune=cfg.prune,
            repair=bounds,
            prover=cfg.prover,
            blocked_last=cfg.blocked_last,
            missing_fact=cfg.missing_fact,
        )
    except Va2pddlError as err:
        return {"status": "error", "reason": str(err), "wall": time.perf_counter() - start}
    wall = time.perf_counter() - start
    planner = sum(c.in_planner for c in e.calls)
    report = e.to_dict()
    return {
        "status": e.status,
        "stage": e.stage,
        "limited": e.limited,
        "reason": "" if e.status != "unexplained" else e.text,
        "text": e.text,
        "wall": wall,
        "startup": startup,
        "planner_seconds": planner,
        "calls": sum(1 for c in e.calls if c.goal not in (REACHABILITY, TRANSLATION)),
        "checks": sum(1 for c in e.calls if c.purpose in ("minimise", "recheck")),
        "check_seconds": sum(c.seconds for c in e.calls if c.purpose in ("minimise", "recheck")),
        "confirmed": e.confirmed,
        "optimal": e.optimal,
        "minimal": e.minimal,
        "mentions": mentions(report),
        "causes": causes(report),
        "groups": groups(report),
        "no_fix": no_fix(report),
        "repairs": report["repairs"],
        # the search's wall time: its checks may run side by side
        "repair_seconds": e.repair_search.seconds,
        "repair_search": report["repair_search"],
    }


def mentions(report: dict) -> list[str]:
    """The names an explanation gives as its cause: the arguments of its virtual steps, of
    its ring atoms and of the steps that need them, and of its unmet static atoms. The
    plan's normal steps and the goal list are no cause, so they do not count."""
    texts = [*(report["ring"] or []), *report["static_unmet"], *report.get("no_action_for", [])]
    texts += [s for s in report["needed_for"] if s]
    names = {n for s in report["virtual_steps"] for n in s["args"]}
    return sorted(names | {n for text in texts for n in _names(text)})


def _names(text: str) -> list[str]:
    """The arguments of the atoms in `robAt(room5) & not isHeld(key1,hand1)`."""
    return [a.strip() for part in re.findall(r"\(([^()]*)\)", text) for a in part.split(",")]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--domain", required=True)
    ap.add_argument("--problem", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--timeout", type=float, required=True)
    ap.add_argument("--out", help="write the JSON here (default: stdout)")
    args = ap.parse_args(argv)
    signal.signal(signal.SIGTERM, _stop)
    defer()  # as the CLI does: ConfigSpace only where used
    try:
        result = run(args.domain, args.problem, args.config, args.timeout)
    except KeyboardInterrupt:
        result = {"status": "killed", "reason": "stopped by a signal"}
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    result["peak_mb"] = round(max(own, children) / 1024, 1)  # Linux: kilobytes
    text = json.dumps(result)
    if args.out:
        Path(args.out).write_text(text, encoding="utf-8")
    else:
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

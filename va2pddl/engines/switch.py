"""in_turn: a planner call that has not ended after SWITCH_SECONDS hands the rest of its time
to the planner's `then` (fd-greedy to fd-greedy-2q), so one search that stalls does not take
a whole run's time. The outcome names the planner that gave it (calls[].planner)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from ..defaults import SWITCH_SECONDS
from .outcome import Outcome
from .registry import PLANNERS, Planner


def in_turn(
    p: Planner, timeout: float | None, run: Callable[[Planner, float | None], Outcome]
) -> Outcome:
    """`run(p, ...)` for at most SWITCH_SECONDS; where it timed out, `run(p.then, ...)` for
    the rest of `timeout` (None: no limit). A planner without `then`, or a call whose whole
    limit is within SWITCH_SECONDS, runs once."""
    if p.then is None or (timeout is not None and timeout <= SWITCH_SECONDS):
        return run(p, timeout)
    first = run(p, SWITCH_SECONDS)
    if first.status != "timeout":
        return first
    rest = None if timeout is None else timeout - first.seconds
    if rest is not None and rest <= 0:
        return first
    second = run(PLANNERS[p.then], rest)
    said = f"{p.name} had not ended after {SWITCH_SECONDS:g} s; {p.then} went on"
    return replace(
        second,
        seconds=first.seconds + second.seconds,
        in_planner=first.in_planner + second.in_planner,
        reason=f"{said}: {second.reason}" if second.reason else said,
    )


def led_by(o: Outcome, p: Planner) -> bool:
    """The outcome came from `p`, or from the planner that `p` hands over to."""
    return o.planner == p.name or (p.then is not None and o.planner == p.then)

"""An Explanation as text (rich markup, plain when piped), JSON or Markdown."""

from __future__ import annotations

import json

from rich.markup import escape

from ..explain import Explanation, PlanStep, not_a_fix, ruled_out
from ..model import NORMAL
from ..orchestrate.calls import RELAXATION
from ..repair.changes import describe
from .graph import needs_svg

TITLES = {
    "solved": "solved",
    "lack_of_action": "lack of action",
    "layout": "layout problem",
    "lack_of_action_and_layout": "lack of action and layout problem",
    "static_unmet": "static precondition unmet",
    "unexplained": "unexplained",
}


def as_json(e: Explanation) -> str:
    return json.dumps(e.to_dict(), indent=2)


def _mark(s: PlanStep) -> str:
    return "" if s.kind == NORMAL else f"   <- {s.kind} virtual"


def as_text(e: Explanation) -> str:
    """Rich markup: the CLI's console styles it in a terminal and prints it plain in a pipe."""
    lines = [f"[bold]{TITLES[e.status]}[/] (stage {e.stage}, planner {escape(e.planner)})"]
    lines += [escape(line) for line in e.text.splitlines()]
    if e.plan:
        lines.append("plan:")
        for i, s in enumerate(e.plan, 1):
            step = f"{i:4}. {escape(str(s))}"
            lines.append(step if s.kind == NORMAL else f"[yellow]{step}{_mark(s)}[/]")
    for i, alt in enumerate(e.alternatives, 2):
        lines.append(f"[bold]cause {i}: {TITLES[alt.status]}[/] (stage {alt.stage})")
        lines += [f"  {escape(line)}" for line in alt.text.splitlines()]
    # planner calls only: not the relaxed reachability, the shared translation, or stage
    # 0's answer from the relaxed model
    calls = [
        c
        for x in (e, *e.alternatives)
        for c in x.calls
        if c.purpose not in ("reachability", "translation") and c.planner != RELAXATION
    ]
    checks = sum(c.purpose in ("minimise", "recheck", "confirm") for c in calls)
    repairs = sum(c.purpose == "repair" for c in calls)
    lines.append(
        f"planner calls: {len(calls)} ({checks} of them re-checks, {repairs} repair checks), "
        f"{sum(c.seconds for c in calls):.2f} s summed over the calls"
    )
    return "\n".join(lines)


def as_markdown(e: Explanation) -> str:
    """A report a user can paste into an issue."""
    out = [
        f"## va2pddl: {TITLES[e.status]}",
        "",
        f"Stage {e.stage}, planner `{e.planner}`.",
        "",
        "```",
        e.text,
        "```",
    ]
    if e.plan:
        out += ["", "### Plan", "", "| # | step | kind |", "| ---: | --- | --- |"]
        out += [f"| {i} | `{s}` | {s.kind} |" for i, s in enumerate(e.plan, 1)]
    if e.goal_list:
        out += ["", "### Goal list", ""] + [f"{i}. `{g}`" for i, g in enumerate(e.goal_list, 1)]
    if e.ring:
        out += ["", "Ring: " + " → ".join(f"`{g}`" for g in (*e.ring, e.ring[0]))]
    if e.no_fix:
        out += ["", f"Not a fix alone: {not_a_fix(e.no_fix)}."]
    if e.goal_list:  # drawn where the viewer shows inline SVG
        out += ["", needs_svg(e)]
    if e.static_unmet:
        out += ["", "Unmet static preconditions: " + ", ".join(f"`{a}`" for a in e.static_unmet)]
    if e.missing is not None:
        out += [
            "",
            f"{e.missing.kind.capitalize()} whose addition gives a plan: `{e.missing.fact}`",
        ]
        if e.missing.others:
            also = " or ".join(f"`{a}`" for a in e.missing.others)
            out += ["", f"So does adding {also}, each alone: the task does not tell which."]
        if e.missing.others_ruled_out:
            said = ruled_out(e.missing)
            out += ["", f"{said[0].upper()}{said[1:]}."]
    if e.repairs:
        out += ["", "### Repairs", "", "| # | change | plan steps | plan cost |"]
        out += ["| ---: | --- | ---: | ---: |"]
        out += [
            f"| {i} | {describe(r.changes)}{r.via} | {r.plan_length} | {r.plan_cost} |"
            for i, r in enumerate(e.repairs, 1)
        ]
    for i, alt in enumerate(e.alternatives, 2):
        out += ["", f"### Cause {i}: {TITLES[alt.status]}", "", "```", alt.text, "```"]
    out += [
        "",
        "### Planner calls",
        "",
        "| stage | goal | purpose | planner | status | seconds |",
        "| ---: | --- | --- | --- | --- | ---: |",
    ]
    out += [
        f"| {c.stage} | `{c.goal}` | {c.purpose} | {c.planner or '-'} | {c.status} | "
        f"{c.seconds:.2f} |"
        for x in (e, *e.alternatives)
        for c in x.calls
    ]
    return "\n".join(out) + "\n"

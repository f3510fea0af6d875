"""One self-contained HTML page of an Explanation: no script, no network, the styles inline.
The verdict and the line that says how sure it is, the goal list drawn as a chain of needs
(graph.py) with the ring as a cycle, the plan with its virtual steps marked, the unmet static
facts, the repairs a planner verified, and the planner calls."""

from __future__ import annotations

from html import escape

from ..explain import Explanation, not_a_fix, ruled_out
from ..model import NORMAL
from ..repair.changes import describe
from .graph import needs_svg
from .text import TITLES

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 60em; color: #1c2833; }
h1 { font-size: 1.5em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
.trust { padding: .5em .8em; border-left: 4px solid #2874a6; background: #ebf5fb; }
.trust.unsure { border-color: #b9770e; background: #fef5e7; }
pre { background: #f4f6f6; padding: .8em; white-space: pre-wrap; }
table { border-collapse: collapse; }
td, th { padding: .25em .7em; border-bottom: 1px solid #d5dbdb; }
tr.virtual td { background: #fcf3cf; } code { font-family: monospace; }
.kind { font-size: .85em; color: #7d6608; }
"""


def _table(head: list[str], rows: list[list[str]], classes: list[str] | None = None) -> str:
    out = ["<table><tr>" + "".join(f"<th>{escape(h)}</th>" for h in head) + "</tr>"]
    for i, row in enumerate(rows):
        cls = f' class="{classes[i]}"' if classes and classes[i] else ""
        out.append(f"<tr{cls}>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>")
    return "".join(out) + "</table>"


def _without_trust(text: str) -> str:
    """The text report without its trust line, which the page shows in its own box."""
    return "\n".join(ln for ln in text.splitlines() if not ln.startswith("trust: "))


def as_html(e: Explanation, title: str = "va2pddl report") -> str:
    trust = next((ln for ln in e.text.splitlines() if ln.startswith("trust: ")), "")
    sure = e.confirmed and e.status != "unexplained"
    body = [
        f"<h1>{escape(TITLES[e.status])}</h1>",
        f"<p>Stage {e.stage}, planner <code>{escape(e.planner)}</code>.</p>",
        f'<p class="trust{"" if sure else " unsure"}">{escape(trust or "trust: unknown")}</p>',
        f"<pre>{escape(_without_trust(e.text))}</pre>",
    ]
    if e.goal_list:
        body += ["<h2>The goal list: what needs what</h2>", needs_svg(e)]
        if e.ring:
            ring = " → ".join(escape(g) for g in (*e.ring, e.ring[0]))
            body.append(f"<p>Ring: <code>{ring}</code></p>")
    if e.no_fix:  # the ring's or a semi step's atoms
        body.append(f"<p>Not a fix alone: {escape(not_a_fix(e.no_fix))}.</p>")
    if e.plan:
        rows = [
            [str(i), f"<code>{escape(str(s))}</code>", f'<span class="kind">{s.kind}</span>']
            for i, s in enumerate(e.plan, 1)
        ]
        classes = ["" if s.kind == NORMAL else "virtual" for s in e.plan]
        body += ["<h2>Plan</h2>", _table(["#", "step", "kind"], rows, classes)]
    if e.static_unmet:
        items = "".join(f"<li><code>{escape(a)}</code></li>" for a in e.static_unmet)
        body += ["<h2>Unmet static facts</h2>", f"<ul>{items}</ul>"]
    if e.missing is not None:
        fact = escape(str(e.missing.fact))
        head = f"<h2>{e.missing.kind.capitalize()} whose addition gives a plan</h2>"
        body += [head, f"<p><code>{fact}</code></p>"]
        if e.missing.others:
            also = " or ".join(f"<code>{escape(str(a))}</code>" for a in e.missing.others)
            body += [f"<p>So does adding {also}, each alone: the task does not tell which.</p>"]
        if e.missing.others_ruled_out:
            said = escape(ruled_out(e.missing))
            body += [f"<p>{said[0].upper()}{said[1:]}.</p>"]
    if e.repairs:
        rows = [
            [str(i), escape(describe(r.changes) + r.via), str(r.plan_length), str(r.plan_cost)]
            for i, r in enumerate(e.repairs, 1)
        ]
        body += [
            "<h2>Repairs, each with a validated plan</h2>",
            _table(["#", "change", "plan steps", "plan cost"], rows),
        ]
    calls = [
        [
            str(c.stage),
            f"<code>{escape(c.goal)}</code>",
            escape(c.purpose),
            escape(c.planner or "-"),
            escape(c.status),
            f"{c.seconds:.2f}",
        ]
        for c in e.calls
    ]
    body += [
        "<h2>Planner calls</h2>",
        _table(["stage", "goal", "purpose", "planner", "status", "seconds"], calls),
    ]
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{escape(title)}</title><style>{_STYLE}</style></head>"
        f"<body>{''.join(body)}</body></html>\n"
    )

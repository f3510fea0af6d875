"""The goal list as a chain of needs (Sec. 5.2): each subgoal needs the next one, for the
normal step named on the edge, and a ring closes back on the atom where it began. As DOT
for Graphviz users, and as an SVG drawn here (a column of boxes, the ring's closing edge
curved back up), with no network and no Graphviz needed.
"""

from __future__ import annotations

from dataclasses import dataclass
from html import escape

from ..explain import Explanation


@dataclass(frozen=True)
class Need:
    """`source` needs `target`, for `step` (the normal step one level up), or None."""

    source: str
    target: str
    step: str | None
    closes_ring: bool = False


def needs(e: Explanation) -> list[Need]:
    """The edges of the goal list: one a subgoal after the first, and the one that closes
    the ring (README, `needed_for`)."""
    goals = list(e.goal_list)
    steps = list(e.needed_for)
    out = [
        Need(a, b, steps[i] if i < len(steps) else None)
        for i, (a, b) in enumerate(zip(goals, goals[1:], strict=False))
    ]
    if e.ring and goals:
        i = len(goals) - 1
        out.append(Need(goals[-1], e.ring[0], steps[i] if i < len(steps) else None, True))
    return out


def as_dot(e: Explanation) -> str:
    """A Graphviz digraph: the goal list top down, the ring's atoms and edges in red."""
    ring = set(e.ring or ())

    def q(s: str) -> str:
        return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'

    lines = [
        "digraph needs {",
        "  rankdir=TB;",
        '  node [shape=box, style=rounded, fontname="monospace"];',
        '  edge [fontname="monospace", fontsize=10];',
    ]
    for g in e.goal_list:
        lines.append(f"  {q(g)}" + (" [color=red, fontcolor=red];" if g in ring else ";"))
    for n in needs(e):
        attrs = [f"label={q('needs, for ' + n.step if n.step else 'needs')}"]
        if n.closes_ring:
            attrs += ["color=red", "fontcolor=red", "constraint=false"]
        lines.append(f"  {q(n.source)} -> {q(n.target)} [{', '.join(attrs)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


#: the drawing's measures, in pixels: a character of the atoms (13 px monospace) and of the
#: edge labels (11 px), a box's height, the gap between boxes, the margins
_CHAR, _SMALL, _BOX_H, _GAP, _MARGIN = 7.9, 6.7, 30, 56, 20


def needs_svg(e: Explanation) -> str:
    """The goal list drawn as SVG: one `<g class="node">` a goal-list atom, one `<path
    class="edge">` a need (`data-from`, `data-to`), the ring's closing edge curved back
    beyond the labels of the others; empty when there is no goal list."""
    goals = list(e.goal_list)
    if not goals:
        return ""
    ring = set(e.ring or ())
    edges = needs(e)

    def label(n: Need) -> str:
        return (
            "needs" + (f", for {n.step}" if n.step else "") + (" (again)" if n.closes_ring else "")
        )

    width = max(len(g) for g in goals) * _CHAR + 24
    right = _MARGIN + width
    straight = max((len(label(n)) for n in edges if not n.closes_ring), default=0) * _SMALL
    bend = right + 12 + straight + 30
    ring_label = max((len(label(n)) for n in edges if n.closes_ring), default=0) * _SMALL
    total_w = bend + 8 + ring_label + _MARGIN
    total_h = _MARGIN * 2 + len(goals) * _BOX_H + (len(goals) - 1) * _GAP
    y = {g: _MARGIN + i * (_BOX_H + _GAP) for i, g in enumerate(goals)}
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="needs" width="{total_w:.0f}" '
        f'height="{total_h:.0f}" viewBox="0 0 {total_w:.0f} {total_h:.0f}" '
        'font-family="monospace" font-size="13">',
        "<title>the goal list: each atom needs the next one</title>",
        '<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" '
        'markerHeight="7" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" '
        'fill="context-stroke"/></marker></defs>',
    ]
    for g in goals:
        colour = "#c0392b" if g in ring else "#34495e"
        parts.append(
            f'<g class="node{" ring" if g in ring else ""}" data-atom="{escape(g)}">'
            f'<rect x="{_MARGIN}" y="{y[g]}" width="{width:.0f}" height="{_BOX_H}" rx="6" '
            f'fill="#fdfefe" stroke="{colour}" stroke-width="2"/>'
            f'<text x="{_MARGIN + 12}" y="{y[g] + 20}" fill="{colour}">{escape(g)}</text></g>'
        )
    mid = _MARGIN + width / 2
    for n in edges:
        data = f'data-from="{escape(n.source)}" data-to="{escape(n.target)}"'
        text = escape(label(n))
        if n.closes_ring:
            y0, y1 = y[n.source] + _BOX_H / 2, y[n.target] + _BOX_H / 2
            if n.source == n.target:  # a ring of one atom: a loop on the box's side
                y0, y1 = y0 + 8, y1 - 8
            # a cubic with both control points at x = c peaks at right + 3/4 (c - right)
            c = right + (bend - right) * 4 / 3
            d = f"M {right} {y0} C {c:.0f} {y0}, {c:.0f} {y1}, {right + 2} {y1}"
            parts.append(
                f'<path class="edge ring-edge" {data} d="{d}" fill="none" '
                'stroke="#c0392b" stroke-width="2" marker-end="url(#arrow)"/>'
                f'<text x="{bend + 8}" y="{(y0 + y1) / 2 + 4}" fill="#c0392b" '
                f'font-size="11">{text}</text>'
            )
        else:
            y0, y1 = y[n.source] + _BOX_H, y[n.target]
            parts.append(
                f'<path class="edge" {data} d="M {mid} {y0} L {mid} {y1 - 2}" '
                'stroke="#34495e" stroke-width="1.5" marker-end="url(#arrow)"/>'
                f'<text x="{right + 12}" y="{(y0 + y1) / 2 + 4}" fill="#566573" '
                f'font-size="11">{text}</text>'
            )
    parts.append("</svg>")
    return "".join(parts)

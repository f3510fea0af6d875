"""parse(text) -> the parenthesised lists of a PDDL text, each with its offsets, for the
rewrites that keep a file's lines (normalize) and the flaws that cut a part out of it."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

ATOM = re.compile(r";[^\n]*|[()]|[^\s();]+")


@dataclass
class Node:
    """A parenthesised list, or a name, with its offsets in the text."""

    start: int
    end: int  # one past the last character
    text: str = ""  # a name's text
    items: list[Node] = field(default_factory=list)

    @property
    def head(self) -> str:
        return self.items[0].text.lower() if self.items and not self.items[0].items else ""


class Unbalanced(Exception):
    """A parenthesis without its partner, at `offset` of the domain's or problem's text."""

    def __init__(self, which: str, offset: int, what: str):
        super().__init__(what)
        self.which, self.offset = which, offset


def parse(text: str, which: str = "domain") -> list[Node]:
    stack: list[Node] = [Node(0, len(text))]
    for m in ATOM.finditer(text):
        tok = m.group()
        if tok.startswith(";"):
            continue
        if tok == "(":
            stack.append(Node(m.start(), -1))
        elif tok == ")":
            if len(stack) == 1:
                raise Unbalanced(which, m.start(), "this `)` closes nothing")
            node = stack.pop()
            node.end = m.end()
            stack[-1].items.append(node)
        else:
            stack[-1].items.append(Node(m.start(), m.end(), tok))
    if len(stack) > 1:
        opened = text.count("\n", 0, stack[-1].start) + 1
        end = len(text.rstrip())
        raise Unbalanced(which, end, f"expected `)`: the `(` of line {opened} is never closed")
    return stack[0].items


def define_items(text: str, which: str = "domain") -> list[Node]:
    top = parse(text, which)
    define = next((n for n in top if n.head == "define"), None)
    return [] if define is None else define.items[1:]


def blank(text: str, start: int, end: int, piece: str = "") -> str:
    """The text with [start, end) turned to spaces, its line breaks kept, and `piece` (on
    one line, no longer than the span) written at its start."""
    body = re.sub(r"[^\n]", " ", text[start:end])
    room = len(piece) if body.startswith(" " * len(piece)) else 0  # line breaks stay
    return text[:start] + piece + body[room:] + text[end:]

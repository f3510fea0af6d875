"""One error family for user mistakes, each with a source position, and the exit codes."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum
from pathlib import Path


class ExitCode(IntEnum):
    """Exit codes of the `va2pddl` command (documented in the README)."""

    OK = 0
    BAD_INPUT = 2
    BAD_PLANNER = 3
    NO_PLAN = 4
    LIMIT = 5
    PLANNER_ERROR = 6


@dataclass(frozen=True)
class Source:
    """A named text, kept so that an error can show its offending line."""

    name: str
    text: str = field(repr=False)

    def line(self, number: int) -> str:
        # lines end at "\n" only, as lark, pyparsing and Span.at count them (splitlines
        # would also end one at a form feed or a lone "\r", and show another line)
        lines = self.text.split("\n")
        return lines[number - 1].rstrip("\r") if 0 < number <= len(lines) else ""


@dataclass(frozen=True)
class Span:
    """Where a syntax node starts: file, line and column (both 1-based)."""

    source: Source = field(compare=False, repr=False)
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.source.name}:{self.line}:{self.column}"

    @classmethod
    def at(cls, source: Source, offset: int) -> Span:
        """The line and column of a character offset of the source's text."""
        line = source.text.count("\n", 0, offset) + 1
        return cls(source, line, offset - (source.text.rfind("\n", 0, offset) + 1) + 1)


class Va2pddlError(Exception):
    """A user mistake: printed as `file:line:col: message` with the line shown."""

    exit_code = ExitCode.BAD_INPUT

    def __init__(self, message: str, span: Span | None = None):
        super().__init__(message)
        self.message = message
        self.span = span

    def __str__(self) -> str:
        if self.span is None:
            return self.message
        head = f"{self.span}: {self.message}"
        text = self.span.source.line(self.span.line)
        if not text:
            return head
        caret = " " * (self.span.column - 1) + "^"
        return f"{head}\n    {text}\n    {caret}"


class PlannerChoiceError(Va2pddlError):
    """An unknown planner, or one that lacks what the task needs."""

    exit_code = ExitCode.BAD_PLANNER


def read_source(path: str | Path) -> Source:
    """Read a DSL or PDDL file as UTF-8 text; anything else is an error at 1:1."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except IsADirectoryError:
        raise Va2pddlError(f"{p}: is a directory, expected a text file") from None
    except OSError as e:
        raise Va2pddlError(f"{p}: cannot read: {e.strerror}") from None
    span = Span(Source(str(p), ""), 1, 1)
    if b"\x00" in data:
        raise Va2pddlError("not a text file (it contains NUL bytes)", span)
    try:
        text = data.decode("utf-8-sig")  # a byte-order mark, as some editors write, goes
    except UnicodeDecodeError as e:
        raise Va2pddlError(f"not a UTF-8 text file (bad byte at offset {e.start})", span) from None
    return Source(str(p), text)

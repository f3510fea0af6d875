"""The progress of a long run on stderr: every message as a line, as when piped, and on a
terminal also a live line at the bottom (the stage, the planner calls so far, the current
call, the time since the start), redrawn as the seconds pass."""

from __future__ import annotations

import time

from rich.console import Console
from rich.markup import escape
from rich.status import Status
from rich.text import Text


class Progress:
    """Call it with each message of a run; use it as a context manager around the run."""

    def __init__(self, console: Console):
        self.console = console
        self.start = time.monotonic()
        self.stage = "starting"
        self.calls = 0
        self.current = ""
        self._status: Status | None = None

    def __call__(self, message: str) -> None:
        self.console.print(escape(message))
        line = message.strip()
        if message.startswith("stage ") and not line.endswith("skipped"):
            self.stage = message.split(" (")[0]
        elif message.startswith("repairs"):
            self.stage = "repairs"
        if "planning for " in line or line.startswith("repair: "):
            self.calls += 1
            self.current = line
        elif line.startswith("-> "):
            self.current = ""

    def __rich__(self) -> Text:
        """The live line, drawn anew at each refresh (so the seconds tick)."""
        elapsed = time.monotonic() - self.start
        calls = f"{self.calls} planner call{'s' if self.calls != 1 else ''}"
        now = f" · {self.current}" if self.current else ""
        return Text(f"{self.stage} · {calls} · {elapsed:.1f} s{now}", overflow="ellipsis")

    def __enter__(self) -> Progress:
        if self.console.is_terminal:
            status = self.console.status(self, spinner="dots")
            status.start()
            self._status = status
        return self

    def __exit__(self, *exc) -> None:
        if self._status is not None:
            self._status.stop()

"""The CLI's two consoles, made on first use: importing rich costs 0.06 s of start-up, which
`--help` and `compile` (that print plain text) need not pay."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rich.console import Console


class LazyConsole:
    """A rich Console, made when it is first used (`stderr`: on standard error). Piped,
    standard output is 120 columns wide, so that reports do not wrap at 80."""

    def __init__(self, stderr: bool = False):
        self._stderr = stderr
        self._console: Any = None

    @property
    def real(self) -> Console:
        """The Console itself, for what needs one (progress bars, the live line)."""
        if self._console is None:
            from rich.console import Console

            c = Console(stderr=self._stderr, highlight=False, soft_wrap=True)
            if not self._stderr and not c.is_terminal:
                c = Console(highlight=False, soft_wrap=True, width=120)
            self._console = c
        return self._console

    def __getattr__(self, name: str) -> Any:
        return getattr(self.real, name)


def escape(text: str) -> str:
    """rich's markup escape, imported when used."""
    from rich.markup import escape as rich_escape

    return rich_escape(text)

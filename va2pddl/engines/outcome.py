"""What one planner call gives, with the DSL's names: light, so that reports and the
orchestration logic need not import UP's engines."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Step:
    """One plan step with the DSL's names, in their own case."""

    action: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.action}({', '.join(self.args)})"


@dataclass(frozen=True)
class Outcome:
    """What one planner call gave: status is solved, unsolvable, unknown, timeout or error."""

    status: str
    planner: str
    plan: tuple[Step, ...] | None = None
    optimal: bool = False
    seconds: float = 0.0
    reason: str = ""
    in_planner: float = 0.0  # inside the planner's processes

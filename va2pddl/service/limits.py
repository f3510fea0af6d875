"""The bounds of `va2pddl serve`, apart from the server so that the CLI reads its defaults
without importing Starlette."""

from __future__ import annotations

import os
from dataclasses import dataclass


@dataclass(frozen=True)
class Limits:
    """The bounds of the service: worker slots, seconds a request, bytes a request, jobs
    waiting, and seconds a finished job is kept."""

    slots: int = max(1, os.cpu_count() or 1)
    seconds: float = 300.0
    max_bytes: int = 10_000_000
    max_queue: int = 100
    keep_seconds: float = 600.0

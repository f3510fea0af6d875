"""The service's work: each request runs in a worker process of its own (worker.py), at most
`slots` at once; the others wait in a queue, first come first served, whose position each
job knows. A worker past its time, whose request was cancelled or whose server stops is
killed with its planners: SIGTERM to its process group (its planner calls end through the
normal path), SIGKILL if it lingers.

Spare workers are started ahead, one a slot, so that a request does not wait for Python and
UP to start (about 2 s); each serves one request and exits, so that a kill is always clean.
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import json
import os
import signal
import sys
import time
from dataclasses import dataclass, field

#: how long a SIGTERMed worker may take to kill its planners before SIGKILL
GRACE_SECONDS = 5.0


class QueueFull(Exception):
    """More requests wait than the queue holds."""


@dataclass
class Job:
    """One request: `status` pending, running, done or error; `result` once finished."""

    id: str
    request: dict
    status: str = "pending"
    result: dict | None = None
    error: str | None = None
    finished: float | None = None
    task: asyncio.Task | None = field(default=None, repr=False)


class Pool:
    """Worker processes, `slots` at once, with a queue of at most `max_queue` waiting."""

    def __init__(self, slots: int, max_queue: int = 100, keep_seconds: float = 600.0):
        self.slots = slots
        self.max_queue = max_queue
        self.keep_seconds = keep_seconds
        self._free = asyncio.Semaphore(slots)
        self._waiting: list[str] = []
        self._spares: list[asyncio.subprocess.Process] = []
        self._live: set[asyncio.subprocess.Process] = set()
        self._ids = itertools.count(1)
        self.jobs: dict[str, Job] = {}
        self.started = 0  # workers started, spares included
        self.active = 0  # requests in a worker now
        self.closed = False

    def position(self, job_id: str) -> int:
        """1 for the first job in the queue, 0 for a job not waiting."""
        return self._waiting.index(job_id) + 1 if job_id in self._waiting else 0

    def waiting(self) -> int:
        return len(self._waiting)

    def submit(self, request: dict) -> Job:
        """A job that runs in the background; its result stays `keep_seconds` after it ends."""
        self.drop_old()
        if len(self._waiting) >= self.max_queue:
            raise QueueFull(f"{len(self._waiting)} requests wait already")
        job = Job(str(next(self._ids)), request)
        self.jobs[job.id] = job
        self._waiting.append(job.id)  # in the queue from now on, its position known
        job.task = asyncio.get_running_loop().create_task(self._background(job))
        return job

    async def _background(self, job: Job) -> None:
        try:
            job.result = await self.run(request=job.request, job_id=job.id, job=job)
            job.status = "done"
        except asyncio.CancelledError:
            job.status, job.error = "error", "cancelled"
            raise
        except Exception as e:  # a worker that failed: the job says so, the server goes on
            job.status, job.error = "error", str(e)
        finally:
            job.finished = time.monotonic()
            if job.id in self._waiting:  # cancelled before it ran
                self._waiting.remove(job.id)

    def drop_old(self) -> None:
        now = time.monotonic()
        for key in [
            k
            for k, j in self.jobs.items()
            if j.finished is not None and now - j.finished > self.keep_seconds
        ]:
            del self.jobs[key]

    async def run(self, request: dict, job_id: str | None = None, job: Job | None = None):
        """Run one request in a worker within its `limit` seconds; the worker's answer."""
        if self.closed:
            raise RuntimeError("the server is shutting down")
        if job_id is None:
            if len(self._waiting) >= self.max_queue:
                raise QueueFull(f"{len(self._waiting)} requests wait already")
            job_id = f"s{next(self._ids)}"
            self._waiting.append(job_id)
        try:
            await self._free.acquire()
        finally:
            self._waiting.remove(job_id)
        self.active += 1
        try:
            if job is not None:
                job.status = "running"
            proc = self._spares.pop() if self._spares else await self._start()
            self._refill()
            try:
                limit = request.get("limit")
                payload = json.dumps(request).encode()
                out, err = await asyncio.wait_for(proc.communicate(payload), limit)
            except (asyncio.TimeoutError, asyncio.CancelledError):
                await self._stop(proc)
                raise
            finally:
                self._live.discard(proc)
            if proc.returncode != 0 or not out:
                tail = err.decode(errors="replace").strip().splitlines()[-1:] or ["no output"]
                raise RuntimeError(f"the worker failed ({proc.returncode}): {tail[0]}")
            return json.loads(out)
        finally:
            self.active -= 1
            self._free.release()

    async def _start(self) -> asyncio.subprocess.Process:
        proc = await asyncio.create_subprocess_exec(
            sys.executable,
            "-m",
            "va2pddl.service.worker",
            stdin=asyncio.subprocess.PIPE,
            stdout=asyncio.subprocess.PIPE,
            stderr=asyncio.subprocess.PIPE,
            start_new_session=True,
        )
        self.started += 1
        self._live.add(proc)
        return proc

    def _refill(self) -> None:
        """Keep one spare worker a slot, started in the background."""
        if self.closed or len(self._spares) >= self.slots:
            return

        async def spare() -> None:
            proc = await self._start()
            if self.closed:
                await self._stop(proc)
            else:
                self._spares.append(proc)

        asyncio.get_running_loop().create_task(spare())

    async def _stop(self, proc: asyncio.subprocess.Process) -> None:
        """SIGTERM to the worker's group, then SIGKILL if it lingers."""
        for sig, wait in ((signal.SIGTERM, GRACE_SECONDS), (signal.SIGKILL, GRACE_SECONDS)):
            if proc.returncode is not None:
                break
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, sig)
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(proc.wait(), wait)
        self._live.discard(proc)

    async def close(self) -> None:
        """Stop taking work, cancel the jobs, and stop every worker, spares included."""
        self.closed = True
        for job in self.jobs.values():
            if job.task is not None and not job.task.done():
                job.task.cancel()
        procs = list(self._live) + self._spares
        self._spares.clear()
        await asyncio.gather(*(self._stop(p) for p in procs))

    async def warm(self) -> None:
        """Start the spare workers (at start-up)."""
        for _ in range(self.slots):
            self._refill()

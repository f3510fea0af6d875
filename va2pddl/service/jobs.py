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
#: finished jobs kept at most (the oldest go first), besides their time limit
MAX_KEPT = 1000


class QueueFull(Exception):
    """More requests wait than the queue holds."""


class Closed(Exception):
    """The server is shutting down."""


@dataclass
class Job:
    """One request: `status` pending, running, done or error; `result` once finished."""

    id: str
    request: dict | None  # dropped once the worker has it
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
        self._tasks: set[asyncio.Task] = set()  # every request's task
        self._spare_tasks: set[asyncio.Task] = set()  # spares being started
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

    def _enqueue(self, job_id: str) -> None:
        if self.closed:
            raise Closed("the server is shutting down")
        if len(self._waiting) >= self.max_queue:
            raise QueueFull(f"{len(self._waiting)} requests wait already")
        self._waiting.append(job_id)

    def _track(self, task: asyncio.Task, job_id: str | None = None) -> asyncio.Task:
        """Keep the task until it ends; a job still queued when it ends leaves the queue
        (also a task cancelled before it ran, whose own `finally` never runs)."""
        self._tasks.add(task)

        def done(t: asyncio.Task) -> None:
            self._tasks.discard(t)
            if job_id is not None and job_id in self._waiting:
                self._waiting.remove(job_id)

        task.add_done_callback(done)
        return task

    def submit(self, request: dict) -> Job:
        """A job that runs in the background; its result stays `keep_seconds` after it ends."""
        self.drop_old()
        job = Job(str(next(self._ids)), request)
        self._enqueue(job.id)
        self.jobs[job.id] = job
        task = asyncio.get_running_loop().create_task(self._background(job))
        job.task = self._track(task, job.id)
        task.add_done_callback(lambda _t: self._cancelled_unstarted(job))
        return job

    @staticmethod
    def _cancelled_unstarted(job: Job) -> None:
        """A job cancelled before its task ran: its own `finally` never ran either."""
        if job.finished is None:
            job.status, job.error, job.request = "error", "cancelled", None
            job.finished = time.monotonic()

    async def _background(self, job: Job) -> None:
        try:
            job.result = await self._run(job.request or {}, job.id, job)
            job.status = "done"
        except asyncio.CancelledError:
            job.status, job.error = "error", "cancelled"
            raise
        except asyncio.TimeoutError:
            job.status, job.error = "error", "no answer within the time limit"
        except Exception as e:  # a worker that failed: the job says so, the server goes on
            job.status, job.error = "error", str(e) or type(e).__name__
        finally:
            job.finished = time.monotonic()
            job.request = None

    def drop_old(self) -> None:
        now = time.monotonic()
        done = [j for j in self.jobs.values() if j.finished is not None]
        old = {j.id for j in done if now - (j.finished or now) > self.keep_seconds}
        done.sort(key=lambda j: j.finished or 0.0)
        old |= {j.id for j in done[: max(0, len(done) - MAX_KEPT)]}
        for key in old:
            del self.jobs[key]

    async def run(self, request: dict) -> dict:
        """Run one request now (for /solve): queued like a job, the worker's answer."""
        job_id = f"s{next(self._ids)}"
        self._enqueue(job_id)
        task = self._track(asyncio.ensure_future(self._run(request, job_id)), job_id)
        return await task

    async def _run(self, request: dict, job_id: str, job: Job | None = None) -> dict:
        """Wait for a slot, then run the request in a worker within its `limit` seconds."""
        try:
            await self._free.acquire()
        finally:
            if job_id in self._waiting:
                self._waiting.remove(job_id)
        self.active += 1
        try:
            if self.closed:
                raise Closed("the server is shutting down")
            if job is not None:
                job.status, job.request = "running", None
            proc = self._spares.pop() if self._spares else await self._start()
            self._refill()
            try:
                payload = json.dumps(request).encode()
                out, err = await asyncio.wait_for(proc.communicate(payload), request.get("limit"))
            except BaseException:  # timed out, cancelled, or the pipe broke
                await asyncio.shield(self._stop(proc))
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
            # not the server's folder: `-m` would import a va2pddl/ found there first
            cwd="/",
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

        task = asyncio.get_running_loop().create_task(spare())
        self._spare_tasks.add(task)
        task.add_done_callback(self._spare_tasks.discard)

    async def _stop(self, proc: asyncio.subprocess.Process) -> None:
        """SIGTERM to the worker's group, then SIGKILL if it lingers. The worker's planners
        run in sessions of their own: the worker kills them on SIGTERM, and only a worker
        that ignores SIGTERM for GRACE_SECONDS could leave one behind."""
        for sig in (signal.SIGTERM, signal.SIGKILL):
            if proc.returncode is not None:
                break
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, sig)
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(proc.wait(), GRACE_SECONDS)
        self._live.discard(proc)

    async def close(self) -> None:
        """Stop taking work, cancel every request, and stop every worker, spares included."""
        self.closed = True
        tasks = list(self._tasks)
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)
        # a spare being started is not cancelled (its process could be lost): it stops
        # the worker itself once started, seeing `closed`
        await asyncio.gather(*self._spare_tasks, return_exceptions=True)
        procs = list(self._live) + self._spares
        self._spares.clear()
        await asyncio.gather(*(self._stop(p) for p in procs))

    async def warm(self) -> None:
        """Start the spare workers (at start-up)."""
        for _ in range(self.slots):
            self._refill()

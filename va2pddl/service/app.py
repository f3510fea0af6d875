"""The HTTP side of `va2pddl serve` (Starlette): `/solve` in the shape of the planning
service the VS Code PDDL extension calls, `/explain` and `/jobs/{id}` for the explain JSON,
`/health` and `/planners`.

Every error is an answer, never a traceback: a bad request or a bad file is 400 with the
`file:line:col` message (the files are called `domain.pddl` and `problem.pddl`, or `.va`),
a body over the size limit 413, a full queue 503, a request past its time 504.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import shutil
from collections.abc import AsyncIterator

from starlette.applications import Starlette
from starlette.requests import ClientDisconnect, Request
from starlette.responses import JSONResponse
from starlette.routing import Route

from ..defaults import MODES
from ..engines import PLANNERS
from ..engines.registry import describe
from .jobs import Closed, Pool, QueueFull
from .limits import Limits

#: the options `/explain` takes, with their types
OPTIONS: dict[str, type | tuple[type, ...]] = {
    "planner": str,
    "mode": str,
    "timeout": (int, float),
    "call_timeout": (int, float),
    "repairs": int,
}


class BadRequest(Exception):
    def __init__(self, message: str, status: int = 400):
        super().__init__(message)
        self.status = status


def _failure(message: str, status: int) -> JSONResponse:
    """An error in the shape of the planning service: `status` "error", the message in
    `result.error` (and in `error`, for a client that reads only that)."""
    body = {"status": "error", "error": message, "result": {"error": message, "output": ""}}
    return JSONResponse(body, status_code=status)


async def _body(request: Request, limits: Limits) -> dict:
    """The JSON request: its `domain` and `problem` texts and its `options`."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limits.max_bytes:
        raise BadRequest(
            f"request: {declared} bytes, more than the limit of {limits.max_bytes}", 413
        )
    data = bytearray()
    try:
        async for chunk in request.stream():
            data += chunk
            if len(data) > limits.max_bytes:
                raise BadRequest(f"request: more than the limit of {limits.max_bytes} bytes", 413)
    except ClientDisconnect:
        raise BadRequest("request: the client disconnected", 499) from None
    try:
        body = json.loads(data, parse_constant=_no_constant)
    except (UnicodeDecodeError, ValueError, RecursionError) as e:
        raise BadRequest(f"request: not JSON: {str(e) or type(e).__name__}") from None
    if not isinstance(body, dict):
        raise BadRequest('request: expected an object {"domain": ..., "problem": ...}')
    for key in ("domain", "problem"):
        if not isinstance(body.get(key), str) or not body[key].strip():
            raise BadRequest(f"request: {key!r} must be the text of the {key} file")
        try:
            body[key].encode("utf-8")
        except UnicodeEncodeError:
            raise BadRequest(f"request: {key!r} is not valid Unicode text") from None
    options = body.get("options", {})
    if not isinstance(options, dict):
        raise BadRequest("request: 'options' must be an object")
    for key, value in options.items():
        kind = OPTIONS.get(key)
        if kind is None:
            raise BadRequest(f"request: unknown option {key!r}; expected: {', '.join(OPTIONS)}")
        if not isinstance(value, kind) or isinstance(value, bool):
            raise BadRequest(f"request: option {key!r} has the wrong type")
    if options.get("mode", "fast") not in MODES:
        raise BadRequest(f"request: option 'mode' must be one of {', '.join(MODES)}")
    for key in ("timeout", "call_timeout"):
        if key in options and options[key] <= 0:
            raise BadRequest(f"request: option {key!r} must be positive")
    if not 0 <= options.get("repairs", 0) <= 50:
        raise BadRequest("request: option 'repairs' must be between 0 and 50")
    return {"domain": body["domain"], "problem": body["problem"], "options": options}


def _no_constant(name: str):
    raise ValueError(f"{name} is no JSON number")


def _job(body: dict, limits: Limits, solve: bool) -> dict:
    """The worker's request: explain within the service's time (a `timeout` option may
    shorten it); the worker itself is killed 10 s after that, start-up included. /solve
    searches no repairs unless asked to."""
    options = dict(body["options"])
    if solve:
        options.setdefault("repairs", 0)
    options["timeout"] = min(options.get("timeout", limits.seconds), limits.seconds)
    return {**body, "options": options, "limit": options["timeout"] + 10.0}


def _plan_step(step: dict) -> dict:
    """A step as the editor shows it: `(action arg ...)` in the PDDL names that `compile
    --virtual` writes (lower case)."""
    name = "(" + " ".join([step["action"], *step["args"]]).lower() + ")"
    return {"name": name, "kind": step["kind"]}


def _editor_answer(answer: dict) -> dict:
    """The planning service's answer: the plan (with its virtual steps, when there is no
    plan) and the explanation text in `output`. A run that gives no steps without a plan
    (unexplained, an unmet static precondition) is `"status": "error"` with its verdict in
    `error`, so that no editor shows an empty plan as if one had been found."""
    e = answer["explain"]
    plan = [_plan_step(s) for s in e["plan"] or []]
    empty = e["status"] != "solved" and not plan
    first = answer["text"].splitlines()[0] if answer["text"] else e["status"]
    return {
        "status": "error" if empty else "ok",
        "result": {
            "output": answer["text"],
            "error": first if empty else "",
            "parse_status": "ok",
            "type": "full",
            "length": len(plan),
            "plan": plan,
            "va2pddl": e,
        },
    }


async def _unless_gone(request: Request, work: asyncio.Future) -> dict | None:
    """The work's result, or None once the client has gone (the work is then cancelled,
    which kills its worker)."""
    try:
        while True:
            done, _ = await asyncio.wait({work}, timeout=0.5)
            if done:
                return work.result()
            if await request.is_disconnected():
                break
    finally:  # gone, or this handler cancelled (a shutdown): the work goes too
        if not work.done():
            work.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await work
    return None


def build_app(limits: Limits | None = None) -> Starlette:
    limits = limits or Limits()
    pool_box: dict[str, Pool] = {}

    def pool() -> Pool:
        return pool_box["pool"]

    @contextlib.asynccontextmanager
    async def lifespan(_app) -> AsyncIterator[None]:
        pool_box["pool"] = Pool(limits.slots, limits.max_queue, limits.keep_seconds)
        await pool().warm()
        try:
            yield
        finally:
            await pool().close()

    async def health(_request: Request) -> JSONResponse:
        p = pool()
        return JSONResponse(
            {
                "status": "ok",
                "slots": p.slots,
                "running": p.active,
                "waiting": p.waiting(),
                "workers_started": p.started,
                "jobs": len(p.jobs),
            }
        )

    async def planners(_request: Request) -> JSONResponse:
        java = shutil.which("java") is not None
        return JSONResponse([describe(p, java) for p in PLANNERS.values()])

    async def solve(request: Request) -> JSONResponse:
        try:
            job = _job(await _body(request, limits), limits, solve=True)
        except BadRequest as e:
            return _failure(str(e), e.status)
        try:
            answer = await _unless_gone(request, asyncio.ensure_future(pool().run(job)))
        except QueueFull as e:
            return _failure(f"the queue is full: {e}", 503)
        except Closed as e:
            return _failure(str(e), 503)
        except asyncio.TimeoutError:
            return _failure(f"no answer within {job['limit']:.0f} s", 504)
        except RuntimeError as e:
            return _failure(str(e), 500)
        if answer is None:  # the client has gone: nobody reads this
            return _failure("the client disconnected", 499)
        if not answer["ok"]:
            return _failure(answer["error"], 500 if answer.get("internal") else 400)
        return JSONResponse(_editor_answer(answer))

    async def explain(request: Request) -> JSONResponse:
        try:
            job = pool().submit(_job(await _body(request, limits), limits, solve=False))
        except BadRequest as e:
            return _failure(str(e), e.status)
        except QueueFull as e:
            return _failure(f"the queue is full: {e}", 503)
        except Closed as e:
            return _failure(str(e), 503)
        body = {"id": job.id, "status": job.status, "position": pool().position(job.id)}
        return JSONResponse(body, status_code=202)

    async def job_status(request: Request) -> JSONResponse:
        p = pool()
        p.drop_old()
        job = p.jobs.get(request.path_params["id"])
        if job is None:
            return _failure(
                f"no job {request.path_params['id']} (finished jobs are kept "
                f"{limits.keep_seconds:.0f} s)",
                404,
            )
        if request.method == "DELETE":
            if job.task is not None and not job.task.done():
                job.task.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    await job.task
            return JSONResponse({"id": job.id, "status": job.status, "error": job.error})
        status, result, error = job.status, None, job.error
        if status == "running":
            status = "pending"
        if job.status == "done" and job.result is not None:
            if job.result["ok"]:
                result = job.result["explain"]
            else:
                status, error = "error", job.result["error"]
        return JSONResponse(
            {
                "id": job.id,
                "status": status,
                "position": p.position(job.id),
                "result": result,
                "error": error,
            }
        )

    return Starlette(
        routes=[
            Route("/health", health),
            Route("/planners", planners),
            Route("/solve", solve, methods=["POST"]),
            Route("/explain", explain, methods=["POST"]),
            Route("/jobs/{id}", job_status, methods=["GET", "DELETE"]),
        ],
        lifespan=lifespan,
    )

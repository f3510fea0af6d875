"""run_matrix(tasks, configs) -> rows: every configuration on every task, each run a worker
process in its own session, `jobs` at a time; a run past its time is killed with all its
processes. Then results.csv, results.json and the plots.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

from .score import names_flaw, restores
from .suite import BenchTask

#: seconds a worker gets beyond its own time limit (start-up, the last report) before it
#: is stopped from outside
GRACE = 30.0


@dataclass(frozen=True)
class Row:
    task: str
    family: str
    size: int
    config: str
    expected: str
    status: str
    correct: bool
    stage: int | None
    wall: float
    planner_seconds: float
    own_seconds: float
    startup: float  # Python and UP imports, before the run
    calls: int
    peak_mb: float
    reason: str
    checks: int = 0  # re-check calls (minimise, recheck)
    check_seconds: float = 0.0
    confirmed: bool | None = None
    minimal: bool | None = None
    flaw: str = ""  # the flaw type of a task of `va2pddl flaws`
    names_flaw: str = ""  # exact, predicate or no (bench.score)
    causes: tuple[str, ...] = ()  # the report's cause literals (bench.score.causes)
    repairs: int = 0  # verified repairs
    restores: bool | None = None  # a flawed task: one of the best three puts the flaw back
    repair_seconds: float = 0.0
    best_repair: str = ""  # the best repair's first change: kind where literal
    repair_note: str = ""  # where none was verified: why (no candidate; tried; the bound)
    text: str = ""  # the report as `explain` prints it: in OUT/reports/, not in the tables
    groups: tuple[tuple[str, ...], ...] = ()  # causes told as one lifted cause (score.groups)
    no_fix: tuple[str, ...] = ()  # causes the report says are no fix alone (score.no_fix)


#: statuses that are an answer, and those of them that explain a failure
ANSWERS = ("solved", "lack_of_action", "layout", "lack_of_action_and_layout", "static_unmet")
EXPLAINED = ANSWERS[1:]


def _flaw(task: BenchTask) -> dict:
    flaw = (task.truth or {}).get("flaw")
    return flaw if isinstance(flaw, dict) else {}


def flaw_score(task: BenchTask, result: dict) -> str:
    """For a task of `va2pddl flaws`: exact, predicate or no (bench.score); else ''."""
    flaw = _flaw(task)
    return names_flaw(flaw, [tuple(c) for c in result.get("causes", ())]) if flaw else ""


def correct(task: BenchTask, result: dict) -> bool:
    """The status is the expected one, and the explanation names the objects it must; a
    flawed task's explanation names its flaw (bench.score). A folder task without truth
    expects `any` answer, a task that truth.json calls unsolvable one that `explained`."""
    status = result.get("status")
    score = flaw_score(task, result)
    if score:
        return score != "no"
    expected = {"any": ANSWERS, "explained": EXPLAINED}.get(task.status, (task.status,))
    if status not in expected:
        return False
    mentions = set(result.get("mentions", ()))
    return all(name in mentions for name in task.names)


def run_one(folder: Path, task: BenchTask, config: str, timeout: float, live: set) -> Row:
    cmd = [sys.executable, "-m", "va2pddl.bench.worker", "--domain", str(folder / task.domain)]
    cmd += ["--problem", str(folder / task.problem), "--config", config]
    cmd += ["--timeout", str(timeout)]
    start = time.perf_counter()
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True, text=True
    )
    live.add(proc)
    errors = ""
    try:
        out, errors = proc.communicate(timeout=timeout + GRACE)
        result = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}
    except subprocess.TimeoutExpired:
        stop(proc)
        result = {"status": "timeout", "reason": "killed after the time limit"}
    finally:
        live.discard(proc)
    if not result:
        last = (errors or "").strip().splitlines()[-1:]
        why = f"the worker exited with {proc.returncode}" + (f": {last[0]}" if last else "")
        result = {"status": "error", "reason": why}
    wall = result.get("wall", time.perf_counter() - start)
    planner = result.get("planner_seconds", 0.0)
    return Row(
        task.name,
        task.family,
        task.size,
        config,
        task.status,
        result["status"],
        correct(task, result),
        result.get("stage"),
        round(wall, 3),
        round(planner, 3),
        round(max(wall - planner, 0.0), 3),
        round(result.get("startup", 0.0), 3),
        result.get("calls", 0),
        result.get("peak_mb", 0.0),
        result.get("reason", "")[:300],
        result.get("checks", 0),
        round(result.get("check_seconds", 0.0), 3),
        result.get("confirmed"),
        result.get("minimal"),
        str(_flaw(task).get("type", "")),
        flaw_score(task, result),
        tuple(
            atom if positive else f"not {atom}" for _p, positive, atom in result.get("causes", ())
        ),
        len(result.get("repairs", ())),
        restores(_flaw(task), result.get("repairs", [])) if _flaw(task) else None,
        round(result.get("repair_seconds", 0.0), 3),
        _best(result.get("repairs", [])),
        _repair_note(result),
        result.get("text") or result.get("reason", ""),
        tuple(tuple(g) for g in result.get("groups", ())),
        tuple(result.get("no_fix", ())),
    )


def _repair_note(result: dict) -> str:
    search = result.get("repair_search")
    if result.get("repairs") or not search:
        return ""
    if not search["candidates"]:
        return "no candidate"
    note = f"{search['tried']} of {search['candidates']} tried, none gave a plan"
    return note + (f"; {search['cut']}" if search["cut"] else "")


def _best(repairs: list[dict]) -> str:
    if not repairs:
        return ""
    c = repairs[0]
    return f"{c['kind']} {c['where']} {c['literal']}" + (
        f" (+{len(c['changes']) - 1})" if len(c["changes"]) > 1 else ""
    )


def stop(proc: subprocess.Popen) -> None:
    """SIGTERM to the worker's group (it kills its planner call), SIGKILL if it lingers."""
    for sig, wait in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def run_matrix(
    folder: Path,
    tasks: list[BenchTask],
    configs: list[str],
    timeout: float,
    jobs: int = 1,
    done: Callable[[Row], None] = lambda _r: None,
) -> list[Row]:
    """All (task, config) runs, `jobs` at a time; an interrupt stops every live worker."""
    live: set[subprocess.Popen] = set()
    lock = threading.Lock()
    rows: list[Row] = []
    pairs = [(t, c) for t in tasks for c in configs]
    pool = ThreadPoolExecutor(max_workers=jobs)
    try:
        futures = [pool.submit(run_one, folder, t, c, timeout, live) for t, c in pairs]
        for f in as_completed(futures):
            row = f.result()
            with lock:
                rows.append(row)
            done(row)
    except BaseException:
        for proc in list(live):
            stop(proc)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    order = {(t.name, c): i for i, (t, c) in enumerate(pairs)}
    return sorted(rows, key=lambda r: order[(r.task, r.config)])


def write_results(rows: list[Row], out: Path) -> list[Path]:
    """results.csv and results.json, one row a run; each run's report, as `explain`
    prints it, in reports/CONFIG/TASK.txt (what the scores rest on, to read)."""
    out.mkdir(parents=True, exist_ok=True)
    table = [{k: v for k, v in asdict(r).items() if k != "text"} for r in rows]
    with open(out / "results.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]) if table else [])
        w.writeheader()
        w.writerows(table)
    (out / "results.json").write_text(json.dumps(table, indent=1), encoding="utf-8")
    for r in (r for r in rows if r.text):  # merged from results.json (merge.py): kept as is
        path = out / "reports" / r.config / f"{r.task}.txt"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(r.text + "\n", encoding="utf-8")
    return [out / "results.csv", out / "results.json", out / "reports"]


def summary(rows: list[Row], timeout: float) -> list[dict]:
    """Per configuration: accuracy, time, memory, the largest corridor it explains, and the
    largest share of va2pddl's own time on a run over 1 s."""
    out = []
    for config in dict.fromkeys(r.config for r in rows):
        mine = [r for r in rows if r.config == config]
        good = [r for r in mine if r.correct]
        corridor = [r.size for r in good if r.family == "corridor" and r.wall <= timeout]
        long_runs = [r for r in mine if r.wall > 1.0 and r.status not in ("timeout", "error")]
        out.append(
            {
                "config": config,
                "tasks": len(mine),
                "correct": len(good),
                "accuracy": round(len(good) / len(mine), 3) if mine else 0.0,
                "total_wall": round(sum(r.wall for r in mine), 1),
                "peak_mb": max((r.peak_mb for r in mine), default=0.0),
                "largest_corridor": max(corridor, default=None),
                "max_own_share": round(
                    max((r.own_seconds / r.wall for r in long_runs), default=0), 3
                ),
            }
        )
    return out


def flaw_summary(rows: list[Row]) -> list[dict]:
    """Per configuration and flaw type: how often the explanation names the flaw, on its
    predicate and (a removed fact) its very atom, and the median wall time."""
    import statistics

    from .score import ATOM_FLAWS

    out = []
    for config in dict.fromkeys(r.config for r in rows):
        for flaw in dict.fromkeys(r.flaw for r in rows if r.flaw):
            mine = [r for r in rows if r.config == config and r.flaw == flaw]
            named = sum(r.names_flaw in ("exact", "predicate") for r in mine)
            exact = sum(r.names_flaw == "exact" for r in mine)
            out.append(
                {
                    "config": config,
                    "flaw": flaw,
                    "tasks": len(mine),
                    "names_predicate": named,
                    "names_atom": exact if flaw in ATOM_FLAWS else "-",
                    "repaired": sum(r.repairs > 0 for r in mine),
                    "restored": sum(bool(r.restores) for r in mine),
                    "median_wall": round(statistics.median(r.wall for r in mine), 2),
                    "median_repair": round(statistics.median(r.repair_seconds for r in mine), 2),
                }
            )
    return out

"""`va2pddl serve`, started on 127.0.0.1 and spoken to with a real HTTP client (httpx), with
the real planners: a solvable and an unsolvable template, a bad file, an oversized request,
a client that disconnects, 20 concurrent requests, and a shutdown during a run; after each,
no worker or planner process is left."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import pytest

from va2pddl.bench.worlds import corridor_world
from va2pddl.explain import CAUSE_KEYS

from .conftest import TEMPLATES

ROOMS = TEMPLATES / "rooms"
DOMAIN = (ROOMS / "domain.va").read_text()
SOLVABLE = (ROOMS / "solvable.va").read_text()
CASE2 = (ROOMS / "case2.va").read_text()
#: a corridor whose explanation takes several seconds: a run to interrupt
SLOW = corridor_world(40).problem
#: one whose explanation takes far longer than the 2 s limit of the time-limit test (a
#: 40-room one took 3 to 4 s, and once ended in time on a warm machine)
SLOWER = corridor_world(80).problem
MAX_BYTES = 200_000

#: what a process of a run looks like on its command line
RUN_PROCESS = re.compile(r"va2pddl\.service\.worker|downward|enhsp|symk")


def _run_processes() -> set[int]:
    found = set()
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            state = (d / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and RUN_PROCESS.search(cmd):
            found.add(int(d.name))
    return found


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    def __init__(self, *extra: str):
        self.before = _run_processes()
        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "va2pddl.cli", "serve", "--port", str(self.port), *extra],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                if httpx.get(self.url + "/health", timeout=2).status_code == 200:
                    return
            except httpx.HTTPError:
                time.sleep(0.2)
        self.stop()
        raise AssertionError(f"the server did not start: {self.proc.stderr.read()}")

    def new_processes(self) -> set[int]:
        return _run_processes() - self.before

    def idle(self, seconds: float = 20.0) -> dict:
        """Wait until no request runs; the last /health."""
        deadline = time.monotonic() + seconds
        while True:
            health = httpx.get(self.url + "/health").json()
            if health["running"] == 0 and health["waiting"] == 0:
                return health
            assert time.monotonic() < deadline, health
            time.sleep(0.2)

    def stop(self) -> int:
        if self.proc.poll() is not None:
            return self.proc.returncode
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(30)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()


def _no_orphans(server: Server, seconds: float = 15.0) -> None:
    """Every worker and planner the server started is gone (spares are workers too, so
    this holds only once the server has stopped)."""
    deadline = time.monotonic() + seconds
    while server.new_processes():
        assert time.monotonic() < deadline, f"left running: {server.new_processes()}"
        time.sleep(0.2)


@pytest.fixture(scope="module")
def server():
    s = Server("--slots", "2", "--max-bytes", str(MAX_BYTES), "--time-limit", "120")
    yield s
    assert s.stop() == 0
    _no_orphans(s)


def _solve(server: Server, problem: str, timeout: float = 120) -> httpx.Response:
    return httpx.post(
        server.url + "/solve", json={"domain": DOMAIN, "problem": problem}, timeout=timeout
    )


def test_a_solvable_template_gets_its_plan(server):
    r = _solve(server, SOLVABLE)
    assert r.status_code == 200
    body = r.json()
    assert body["status"] == "ok"
    plan = body["result"]["plan"]
    assert plan and all(s["kind"] == "normal" for s in plan)
    assert all(re.fullmatch(r"\([a-z0-9_]+( [a-z0-9_]+)*\)", s["name"]) for s in plan)
    assert body["result"]["va2pddl"]["status"] == "solved"
    assert body["result"]["length"] == len(plan)


def test_an_unsolvable_template_gets_virtual_steps_and_the_explanation(server, tmp_path):
    r = _solve(server, CASE2)
    assert r.status_code == 200
    result = r.json()["result"]
    assert "layout problem" in result["output"] and "robAt(room5)" in result["output"]
    assert result["va2pddl"]["repairs"] == []  # /solve searches none unless asked
    virtual = [s for s in result["plan"] if s["kind"] != "normal"]
    assert virtual
    # named as `compile --virtual all` names them
    subprocess.run(
        [
            sys.executable,
            "-m",
            "va2pddl.cli",
            "compile",
            str(ROOMS / "domain.va"),
            str(ROOMS / "case2.va"),
            "--virtual",
            "all",
            "-o",
            str(tmp_path),
        ],
        check=True,
        capture_output=True,
    )
    compiled = (tmp_path / "domain.pddl").read_text()
    for step in virtual:
        assert f"(:action {step['name'][1:].split()[0]}\n" in compiled


def test_a_bad_file_is_400_with_its_position(server):
    r = httpx.post(
        server.url + "/solve",
        json={"domain": DOMAIN + "\noops {", "problem": SOLVABLE},
        timeout=60,
    )
    assert r.status_code == 400
    assert re.match(r"domain\.va:\d+:\d+: syntax error", r.json()["result"]["error"])
    assert str(Path.cwd()) not in r.text and "/tmp" not in r.text
    pddl = httpx.post(
        server.url + "/solve",
        json={"domain": "(define (domain d)", "problem": "(define"},
        timeout=60,
    )
    assert pddl.status_code == 400
    assert re.match(r"domain\.pddl:\d+:\d+: ", pddl.json()["result"]["error"])
    # a PDDL domain whose "(" was lost is still named a PDDL file, at the stray word
    lost = httpx.post(
        server.url + "/solve",
        json={"domain": "define (domain d))", "problem": "(define (problem p) (:domain d))"},
        timeout=60,
    )
    assert re.match(r"domain\.pddl:1:1: PDDL syntax error", lost.json()["result"]["error"])


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (b"not json", "not JSON"),
        (b'{"domain": "x"}', "'problem' must be"),
        (b'{"domain": "x", "problem": "y", "options": {"mode": "slow"}}', "'mode' must"),
        (b'{"domain": "x", "problem": "y", "options": {"colour": 1}}', "unknown option"),
        (b'{"domain": "x", "problem": "y", "options": {"timeout": NaN}}', "not JSON"),
        (b"[" * 100_000, "not JSON"),
        (b'{"domain": "\\ud800", "problem": "y"}', "not valid Unicode"),
    ],
)
def test_a_bad_request_is_400(server, body, message):
    r = httpx.post(server.url + "/explain", content=body, timeout=30)
    assert r.status_code == 400 and message in r.json()["error"]


def test_an_oversized_request_is_413(server):
    big = CASE2 + "%" + "x" * MAX_BYTES
    r = _solve(server, big)
    assert r.status_code == 413 and "limit" in r.json()["error"]


def test_explain_answers_a_job_and_the_job_its_json(server):
    # no `repairs` option: /explain searches repairs as `va2pddl explain` does
    r = httpx.post(server.url + "/explain", json={"domain": DOMAIN, "problem": CASE2}, timeout=30)
    assert r.status_code == 202
    job = r.json()["id"]
    deadline = time.monotonic() + 120
    while (body := httpx.get(f"{server.url}/jobs/{job}").json())["status"] == "pending":
        assert time.monotonic() < deadline
        time.sleep(0.3)
    assert body["status"] == "done", body
    result = body["result"]
    assert result["status"] == "layout" and result["confirmed"]
    assert set(CAUSE_KEYS) <= set(result) and result["repairs"]
    assert httpx.get(f"{server.url}/jobs/nope").status_code == 404


def test_health_and_planners(server):
    health = httpx.get(server.url + "/health").json()
    assert health["status"] == "ok" and health["slots"] == 2
    names = [p["name"] for p in httpx.get(server.url + "/planners").json()]
    assert "fd-greedy" in names and "lama+blind" in names


def test_a_client_that_disconnects_has_its_run_killed(server):
    # the 80-room corridor takes 15 s here (the 40-room one ended within the client's 3 s
    # on a fast machine): idle within 5 s of the client leaving, the worker was killed
    server.idle()
    with pytest.raises(httpx.ReadTimeout):
        _solve(server, SLOWER, timeout=3.0)
    health = server.idle(5.0)
    assert health["running"] == 0


def test_twenty_concurrent_requests_are_all_answered(server):
    problems = [SOLVABLE if i % 2 else CASE2 for i in range(20)]
    start = time.monotonic()
    with ThreadPoolExecutor(20) as pool:
        answers = list(pool.map(lambda p: _solve(server, p, timeout=300), problems))
    seconds = time.monotonic() - start
    assert [a.status_code for a in answers] == [200] * 20
    statuses = [a.json()["result"]["va2pddl"]["status"] for a in answers]
    assert statuses == ["layout" if i % 2 == 0 else "solved" for i in range(20)]
    assert server.idle()["running"] == 0
    print(f"20 concurrent requests in {seconds:.1f} s")


def test_a_cancelled_job_is_killed(server):
    server.idle()
    job = httpx.post(
        server.url + "/explain", json={"domain": DOMAIN, "problem": SLOWER}, timeout=30
    ).json()["id"]
    time.sleep(2.0)
    r = httpx.delete(f"{server.url}/jobs/{job}", timeout=30)
    assert r.status_code == 200 and r.json()["status"] == "error"
    assert r.json()["error"] == "cancelled"
    assert server.idle(5.0)["running"] == 0


def test_a_shutdown_during_a_run_leaves_nothing_running():
    s = Server("--slots", "1")
    try:
        httpx.post(s.url + "/explain", json={"domain": DOMAIN, "problem": SLOW}, timeout=30)
        deadline = time.monotonic() + 30
        while not any("downward" in _cmd(p) for p in s.new_processes()):
            assert time.monotonic() < deadline, "no planner ran"
            time.sleep(0.1)
        start = time.monotonic()
        s.stop()
        assert time.monotonic() - start < 20
    finally:
        s.stop()
    _no_orphans(s)


def _cmd(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def test_serve_refuses_a_port_in_use():
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        r = subprocess.run(
            [sys.executable, "-m", "va2pddl.cli", "serve", "--port", str(port)],
            capture_output=True,
            text=True,
            timeout=60,
            env=dict(os.environ),
        )
    assert r.returncode != 0
    assert "Traceback" not in r.stderr


def test_the_time_limit_ends_a_run_with_an_honest_verdict():
    s = Server("--slots", "1", "--time-limit", "2")
    try:
        start = time.monotonic()
        r = _solve(s, SLOWER, timeout=60)
        seconds = time.monotonic() - start
    finally:
        s.stop()
    _no_orphans(s)
    assert r.status_code == 200
    e = r.json()["result"]["va2pddl"]
    assert e["status"] == "unexplained" and e["reason"] == "timeout" and not e["confirmed"]
    # no plan and no virtual steps: an error for the editor, never an empty plan
    assert r.json()["status"] == "error" and r.json()["result"]["plan"] == []
    assert r.json()["result"]["error"].startswith("unexplained")
    assert seconds < 12

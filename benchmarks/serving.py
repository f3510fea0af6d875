"""Start `va2pddl serve` on a free port of 127.0.0.1 for a benchmark, and wait until it
answers /health (the benchmarks of the service share it)."""

from __future__ import annotations

import socket
import subprocess
import sys
import time

import httpx


def start(*options: str) -> tuple[subprocess.Popen, str]:
    """The server's process and its URL, once /health answers (60 s at most)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    url = f"http://127.0.0.1:{port}"
    server = subprocess.Popen(
        [sys.executable, "-m", "va2pddl.cli", "serve", "--port", str(port), *options],
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            if httpx.get(url + "/health", timeout=1).status_code == 200:
                return server, url
        except httpx.HTTPError:
            time.sleep(0.2)
    server.kill()
    raise SystemExit("the server did not answer /health within 60 s")

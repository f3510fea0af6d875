"""fast_exit.finish ends the process as the interpreter would, less its teardown: the exit
code, the atexit callbacks (temporary folders' finalizers), the streams flushed; with
another thread running it leaves the end to the interpreter."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

FINISH = """
import sys, tempfile, threading, time
from va2pddl.fast_exit import finish
folder = tempfile.TemporaryDirectory()  # cleaned by its finalizer, an atexit callback
print(folder.name)
sys.stdout.write("no newline, still written")
if sys.argv[1] == "thread":
    threading.Thread(target=lambda: (time.sleep(0.3), print("THREAD DONE"))).start()
finish(int(sys.argv[2]) if sys.argv[2] != "none" else None)
print("NOT REACHED")
"""


def _finish(*args: str) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-c", FINISH, *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=ROOT)


def test_finish_keeps_the_code_the_output_and_the_finalizers():
    r = _finish("alone", "3")
    assert r.returncode == 3
    assert r.stdout.endswith("no newline, still written"), r.stdout
    assert "NOT REACHED" not in r.stdout
    folder = Path(r.stdout.splitlines()[0])
    assert folder.name and not folder.exists()  # the finalizer removed it
    assert _finish("alone", "none").returncode == 0


def test_finish_with_another_thread_running_ends_as_usual():
    r = _finish("thread", "4")
    assert r.returncode == 4
    assert "THREAD DONE" in r.stdout  # the interpreter waited for the thread
    assert not Path(r.stdout.splitlines()[0]).exists()


def test_the_console_script_still_ends_with_the_commands_code(tmp_path):
    bad = tmp_path / "bad.va"
    bad.write_text("static predicates {\n  door(\n")
    r = subprocess.run(
        [sys.executable, "-m", "va2pddl", "compile", str(bad), "-o", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode != 0
    assert f"{bad}:" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()

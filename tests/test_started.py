"""`explain --timeout` counts from the start of the process (started.py)."""

import subprocess
import sys
import time

import pytest

from va2pddl import cli, started
from va2pddl.defaults import END_SECONDS


def test_a_new_process_is_young_and_an_old_one_is_not_counted(monkeypatch):
    # a child python that reads its own age at once
    code = "from va2pddl import started; print(started.process_age())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert 0.0 <= float(out.stdout) < started.MAX_AGE
    # this process has run for a while; past MAX_AGE that is no Python start: 0
    monkeypatch.setattr(started, "MAX_AGE", 1e9)
    age = started.process_age()
    assert age > 0.1
    monkeypatch.setattr(started, "MAX_AGE", age / 2)
    assert started.process_age() == 0.0


def test_the_first_command_after_mark_counts_from_the_process_start(monkeypatch):
    monkeypatch.setattr(started, "process_age", lambda: 2.5)
    started.mark()
    first = started.take()
    assert time.perf_counter() - first == pytest.approx(2.5, abs=0.5)
    # a later command (the app run in-process again) counts from its own start
    later = started.take()
    assert time.perf_counter() - later < 0.5


def test_the_limit_left_keeps_the_end_of_the_run_and_the_time_spent():
    began = time.perf_counter() - 3.0
    left = cli._left(20.0, began)
    assert left is not None
    assert 20.0 - END_SECONDS - 3.5 < left <= 20.0 - END_SECONDS - 3.0
    assert cli._left(None, began) is None
    assert cli._left(1.0, began) == 0.01  # spent already: a last moment, not a negative limit

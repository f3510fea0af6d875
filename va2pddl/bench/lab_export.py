"""export_lab(folder, tasks, configs) -> experiment.py: the same matrix as a Downward Lab
experiment, for grids that outgrow one machine.

The experiment runs the same worker (`python -m va2pddl.bench.worker`) in each Lab run,
parses the JSON it writes, and collects the runner's properties: status, correct, wall,
planner_seconds, calls, peak_mb. Lab's LocalEnvironment runs it here; set
VA2PDDL_LAB_ENV=slurm (and VA2PDDL_LAB_PARTITION, VA2PDDL_LAB_EMAIL) for its
SlurmEnvironment. va2pddl must be installed where the runs execute.
"""

from __future__ import annotations

import json
import sys
from dataclasses import asdict
from pathlib import Path

from .run import GRACE
from .suite import BenchTask

_SCRIPT = '''#! /usr/bin/env python3
"""A Downward Lab experiment written by `va2pddl bench --export-lab`.

Run it with `python3 experiment.py --all` (or by step: build, start, parse, fetch, report).
VA2PDDL_LAB_ENV=slurm uses Lab's SlurmEnvironment (partition from VA2PDDL_LAB_PARTITION,
mail to VA2PDDL_LAB_EMAIL); otherwise LocalEnvironment runs here.
"""

import json
import os
import sys
from pathlib import Path

from lab.environments import LocalEnvironment, SlurmEnvironment
from lab.experiment import Experiment
from lab.parser import Parser
from lab.reports import Report

from va2pddl.bench.run import correct
from va2pddl.bench.suite import BenchTask

HERE = Path(__file__).resolve().parent
MATRIX = json.loads((HERE / "matrix.json").read_text())
PYTHON = os.environ.get("VA2PDDL_PYTHON", MATRIX["python"])


def environment():
    if os.environ.get("VA2PDDL_LAB_ENV") == "slurm":
        return SlurmEnvironment(
            partition=os.environ.get("VA2PDDL_LAB_PARTITION"),
            email=os.environ.get("VA2PDDL_LAB_EMAIL"),
            memory_per_cpu="3G",
        )
    return LocalEnvironment(processes=MATRIX["jobs"])


def parse_worker(content, props):
    """The worker's JSON, and whether the explanation meets the task's ground truth."""
    result = json.loads(content)
    for key in ("status", "stage", "wall", "planner_seconds", "calls", "peak_mb", "startup"):
        if key in result:
            props[key] = result[key]
    static = json.loads(Path("static-properties").read_text())  # the run's own properties
    task = BenchTask(
        static["problem"], static["domain"], static["size"], "", "",
        static["expected"], tuple(static["names"]), static.get("truth"),
    )
    props["correct"] = int(correct(task, result))  # the runner's own test of the truth


exp = Experiment(path=str(HERE / "data"), environment=environment())
parser = Parser()
parser.add_function(parse_worker, file="worker.json")
exp.add_parser(parser)
for task in MATRIX["tasks"]:
    for config in MATRIX["configs"]:
        run = exp.add_run()
        run.add_resource("domain", str(HERE / task["domain"]), symlink=True)
        run.add_resource("problem", str(HERE / task["problem"]), symlink=True)
        run.add_command(
            "explain",
            [PYTHON, "-m", "va2pddl.bench.worker", "--domain", "{domain}",
             "--problem", "{problem}", "--config", config,
             "--timeout", str(MATRIX["timeout"]), "--out", "worker.json"],
            time_limit=MATRIX["timeout"] + MATRIX["grace"],
            memory_limit=MATRIX["memory_mb"],
        )
        run.set_property("id", [config, task["name"]])
        run.set_property("algorithm", config)
        run.set_property("domain", task["family"])
        run.set_property("problem", task["name"])
        run.set_property("size", task["size"])
        run.set_property("expected", task["status"])
        run.set_property("names", list(task["names"]))
        run.set_property("truth", task.get("truth"))

exp.add_step("build", exp.build)
exp.add_step("start", exp.start_runs)
exp.add_step("parse", exp.parse)
exp.add_fetcher(name="fetch")
exp.add_report(
    Report(attributes=["status", "correct", "wall", "planner_seconds", "calls", "peak_mb"]),
    outfile="report.html",
)
exp.run_steps()
'''


def export_lab(
    folder: Path, tasks: list[BenchTask], configs: list[str], timeout: float, jobs: int
) -> Path:
    """Write folder/experiment.py and folder/matrix.json beside the suite's files."""
    matrix = {
        "python": sys.executable,
        "jobs": jobs,
        "timeout": timeout,
        "grace": GRACE,
        "memory_mb": 4096,
        "configs": configs,
        "tasks": [asdict(t) for t in tasks],
    }
    (folder / "matrix.json").write_text(json.dumps(matrix, indent=1), encoding="utf-8")
    script = folder / "experiment.py"
    script.write_text(_SCRIPT, encoding="utf-8")
    script.chmod(0o755)
    return script

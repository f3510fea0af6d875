"""Start-up of the CLI (issue 12): wall time of each command, the median of --runs runs, for
one or more source trees side by side in one run.

    python3 benchmarks/startup.py --tree after=. --tree before=/tmp/wt_before \
        --out benchmarks/startup/results.json

Each tree runs as `python -m va2pddl.cli` with PYTHONPATH set to it, so that two commits
compare under the same interpreter and packages; `--env NAME=VENV` adds the `va2pddl`
console script of a virtual environment (a wheel install, as users run it). `explain` of
the paper's Case 1 is timed too: it imports UP's engines and makes its planner calls, so its
figure is start-up plus work.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from importlib.metadata import version
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROOMS = ROOT / "templates" / "rooms"


def commands(out: Path) -> dict[str, list[str]]:
    d, c2 = str(ROOMS / "domain.va"), str(ROOMS / "case2.va")
    # the paper's Case 1: the domain without openDoor (lack of action)
    d1, c1 = str(ROOMS / "domain_no_open.va"), str(ROOMS / "case1.va")
    return {
        "--help": ["--help"],
        "compile": ["compile", d, c2, "-o", str(out / "c")],
        "compile --virtual all": ["compile", d, c2, "--virtual", "all", "-o", str(out / "v")],
        "virtual": ["virtual", d, c2],
        "engines": ["engines"],
        "explain case1": ["explain", d1, c1, "--format", "json"],
    }


def timed(tree: Path, args: list[str], cwd: Path, script: bool = False) -> float:
    """One run; from a folder outside every tree, since `-m` puts the working folder first
    on the path, before PYTHONPATH. `script`: `tree` is a virtual environment, run its
    console script."""
    env = dict(os.environ, PYTHONPATH=str(tree.resolve()))
    command = [sys.executable, "-m", "va2pddl.cli"]
    if script:
        env.pop("PYTHONPATH")
        command = [str(tree / "bin" / "va2pddl")]
    start = time.perf_counter()
    r = subprocess.run(
        [*command, *args],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )
    seconds = time.perf_counter() - start
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed ({r.returncode}): {r.stderr[-500:]}")
    return seconds


def check_tree(tree: Path, cwd: Path) -> None:
    """The tree's own va2pddl is the one imported (not an installed one)."""
    env = dict(os.environ, PYTHONPATH=str(tree.resolve()))
    probe = "import va2pddl; print(va2pddl.__file__)"
    where = subprocess.run(
        [sys.executable, "-c", probe], env=env, cwd=cwd, capture_output=True, text=True
    ).stdout.strip()
    if not Path(where).resolve().is_relative_to(tree.resolve()):
        raise SystemExit(f"{tree}: va2pddl comes from {where} instead")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tree", action="append", default=[], help="NAME=PATH (repeatable)")
    ap.add_argument("--env", action="append", default=[], help="NAME=VENV (repeatable)")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "startup" / "results.json")
    a = ap.parse_args()
    trees = dict(t.split("=", 1) for t in a.tree) or ({} if a.env else {"this": str(ROOT)})
    envs = dict(t.split("=", 1) for t in a.env)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in trees.values():
            check_tree(Path(path), Path(tmp))
        runners = [(t, Path(p), False) for t, p in trees.items()]
        runners += [(n, Path(v), True) for n, v in envs.items()]
        for name, args in commands(Path(tmp)).items():
            for label, where, script in runners:
                # interleaved runs, so that a load change hits every tree alike
                times = [timed(where, args, Path(tmp), script) for _ in range(a.runs)]
                row = {
                    "command": name,
                    "tree": label,
                    "median_s": round(statistics.median(times), 3),
                    "min_s": round(min(times), 3),
                    "max_s": round(max(times), 3),
                }
                rows.append(row)
                print(f"{name:24} {label:8} median {row['median_s']:.3f} s", flush=True)
    result = {
        "command": " ".join(sys.argv),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}",
        "python": platform.python_version(),
        "typer": version("typer"),
        "runs": a.runs,
        "rows": rows,
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()

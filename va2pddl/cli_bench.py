"""The benchmark commands of the CLI: `bench` runs configurations on suites and folders of
tasks, `flaws` makes flawed tasks with a known cause."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .bench.configs import CONFIGS as BENCH_CONFIGS
from .cli import _fail, app, err, out
from .console import escape
from .errors import Va2pddlError


@app.command("bench")
def bench_cmd(
    suites: Annotated[
        list[str] | None,
        typer.Argument(
            help="Suites (cases, corridor, corridor-solvable, grid; default: cases) or "
            "folders of PDDL tasks, with truth.json where known."
        ),
    ] = None,
    planners: Annotated[
        str,
        typer.Option(
            "--planners",
            help=f"Comma-separated configurations ({', '.join(BENCH_CONFIGS)}) "
            "or planner names of `va2pddl engines` (run in the naive mode).",
        ),
    ] = "default,naive",
    timeout: Annotated[float, typer.Option("--timeout", "-t", min=1, help="Seconds a run.")] = 300,
    jobs: Annotated[int, typer.Option("--jobs", "-j", min=1, help="Runs at a time.")] = 1,
    out_dir: Annotated[Path, typer.Option("--out", "-o", help="Directory for the results.")] = Path(
        "bench-out"
    ),
    max_size: Annotated[
        int | None,
        typer.Option(
            "--max-size", help="Leave out larger tasks (rooms, or a PDDL task's objects)."
        ),
    ] = None,
    task: Annotated[
        list[str] | None, typer.Option("--task", help="Only this task (repeatable).")
    ] = None,
    export_lab: Annotated[
        Path | None,
        typer.Option("--export-lab", help="Write a Downward Lab experiment here instead."),
    ] = None,
) -> None:
    """Run every configuration on every task of the suites; write results and plots."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn
    from rich.table import Table

    from .bench import configs as bench_configs
    from .bench import lab_export, plots, run, suite

    try:
        chosen = bench_configs.resolve([c.strip() for c in planners.split(",") if c.strip()])
        folder = export_lab if export_lab is not None else out_dir
        tasks = suite.write_suite(
            list(suites or ["cases"]), folder, max_size, list(task or []), warn=err.print
        )
    except Va2pddlError as e:
        _fail(e)
    if export_lab is not None:
        script = lab_export.export_lab(export_lab, tasks, chosen, timeout, jobs)
        out.print(f"{script}: {len(tasks)} tasks x {len(chosen)} configurations")
        return
    total = len(tasks) * len(chosen)
    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=err.real,
    ) as bar:
        job = bar.add_task("bench", total=total)

        def done(row: run.Row) -> None:
            mark = "ok" if row.correct else f"WRONG ({row.status})"
            bar.console.print(escape(f"{row.task} {row.config}: {mark} in {row.wall:.1f} s"))
            bar.advance(job)

        rows = run.run_matrix(folder, tasks, chosen, timeout, jobs, done)
    written = run.write_results(rows, folder) + plots.plot(rows, folder, timeout)
    table = Table(title=f"{len(tasks)} tasks, timeout {timeout:g} s")
    lines = run.summary(rows, timeout)
    for col in lines[0]:
        table.add_column(col)
    for line in lines:
        table.add_row(*(str(v) for v in line.values()))
    out.print(table)
    flawed = run.flaw_summary(rows)
    if flawed:
        table = Table(
            title="flawed tasks: is the flaw named, and does a verified repair put it back?"
        )
        for col in flawed[0]:
            table.add_column(col)
        for line in flawed:
            table.add_row(*(str(v) for v in line.values()))
        out.print(table)
    for path in written:
        out.print(str(path))


@app.command("flaws")
def flaws_cmd(
    sources: Annotated[
        list[Path], typer.Argument(help="Folders of solvable PDDL tasks (bench's layouts).")
    ],
    out_dir: Annotated[Path, typer.Option("--out", "-o", help="Folder for the variants.")],
    per_task: Annotated[
        int, typer.Option("--per-task", min=1, help="Variants kept per task and flaw type.")
    ] = 2,
    tries: Annotated[
        int, typer.Option("--tries", min=1, help="Variants tried per task and flaw type.")
    ] = 6,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the choice.")] = 0,
    timeout: Annotated[
        float, typer.Option("--timeout", "-t", min=1, help="Seconds for each proof.")
    ] = 30,
) -> None:
    """Make flawed variants of solvable tasks (an action, an add effect, a static or a
    dynamic initial fact removed); keep those a planner proves to have no plan, each in
    its own folder with truth.json for `va2pddl bench`."""
    import json

    from rich.progress import Progress
    from rich.table import Table

    from . import api
    from .bench import flaws
    from .bench.folders import discover

    def prove(domain: Path, problem: Path) -> str:
        try:
            return api.plan(api.load(domain, problem), api.SATISFICING, timeout).outcome.status
        except Va2pddlError:
            return "unreadable"

    tasks = []
    try:
        if out_dir.exists() and any(out_dir.iterdir()):
            raise Va2pddlError(f"{out_dir}: not empty; give a new folder for the variants")
        for folder in sources:
            found, lost = discover(folder)
            for path in lost:
                err.print(escape(f"warning: {path}: no domain file beside it fits; left out"))
            if not found:
                raise Va2pddlError(f"{folder}: no PDDL task found (a domain file and its problems)")
            tasks += found
    except Va2pddlError as e:
        _fail(e)
    with Progress(console=err.real) as bar:
        job = bar.add_task("flaws", total=len(tasks) * len(flaws.FLAW_TYPES))

        def done(line: str) -> None:
            bar.console.print(escape(line))
            if " kept" in line or "no flaws" in line:
                bar.advance(job, 1 if " kept" in line else len(flaws.FLAW_TYPES))

        tally = flaws.make_flaws(tasks, out_dir, prove, per_task, tries, seed, done)
    summary = {
        "command": {"per_task": per_task, "tries": tries, "seed": seed, "timeout": timeout},
        "kept": tally.kept,
        "still_solvable": tally.solvable,
        "undecided": tally.undecided,
        "unreadable": tally.unreadable,
        "sources_dropped": tally.sources_dropped,
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "flaws.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")
    table = Table(title=f"{out_dir}: variants proved unsolvable")
    for col in ("flaw", "kept", "still solvable", "undecided", "unreadable"):
        table.add_column(col)
    counts = (tally.kept, tally.solvable, tally.undecided, tally.unreadable)
    for kind in flaws.FLAW_TYPES:
        table.add_row(kind, *(str(d[kind]) for d in counts))
    out.print(table)

"""The `va2pddl` command: typed options, a docstring, and one call into the library each."""

from __future__ import annotations

import json
import shutil
import signal
import sys
import time
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from . import started
from .console import LazyConsole, escape
from .defaults import (
    END_SECONDS,
    FAST_PLANNER,
    FAST_PORTFOLIO,
    MAX_CHECKS,
    MAX_REPAIR_CALLS,
    REPAIR_CALL_SECONDS,
    REPAIR_JOBS,
    REPAIR_SECONDS,
    SATISFICING,
    SHARE_ATOMS,
)
from .engines import AUTO_ORDER, DEFAULT_PLANNER, FEATURES, PLANNERS
from .engines.deferred import defer
from .engines.registry import describe
from .errors import ExitCode, Va2pddlError
from .fast_exit import finish
from .model import FULL, SEMI, features
from .pddl.files import write_atomically
from .service.limits import Limits

if TYPE_CHECKING:
    from .explain import Explanation

# The commands import what they use when they run: `api` (and with it UP's engines, seconds
# of start-up) only where they plan, so that `--help`, `compile`, `virtual` and `engines`
# start at once (benchmarks/startup.py).

app = typer.Typer(
    add_completion=False,
    # plain help: typer's rich help imports rich's Markdown and Syntax, 0.18 s of start-up
    rich_markup_mode=None,
    no_args_is_help=True,
    help="Explain why a classical planner finds no plan, with virtual actions (Cui & Chen).",
)
out = LazyConsole()
err = LazyConsole(stderr=True)


class Format(str, Enum):
    text = "text"
    json = "json"


class ReportFormat(str, Enum):
    text = "text"
    json = "json"
    markdown = "markdown"
    html = "html"
    dot = "dot"


class Mode(str, Enum):
    fast = "fast"
    naive = "naive"


class VirtualKinds(str, Enum):
    none = "none"
    full = "full"
    semi = "semi"
    all = "all"


_KINDS = {"none": (), "full": (FULL,), "semi": (SEMI,), "all": (FULL, SEMI)}


DomainArg = Annotated[
    Path, typer.Argument(help="The domain: a DSL file (maybe with the task too) or a PDDL file.")
]
ProblemArg = Annotated[
    Path | None, typer.Argument(help="The problem: a DSL file with init and goal, or PDDL.")
]
PlannerOpt = Annotated[
    str, typer.Option("--planner", "-p", help="A planner of `va2pddl engines`, or auto.")
]
TimeoutOpt = Annotated[
    float | None, typer.Option("--timeout", "-t", min=0.1, help="Seconds for the planner.")
]
_SHORT = {
    "action_costs": "costs",
    "negative_preconditions": "neg",
    "disjunctive_preconditions": "or",
    "conditional_effects": "cond-eff",
    "forall_effects": "forall",
}
FormatOpt = Annotated[Format, typer.Option("--format", "-f", help="Output format.")]
NoVirtualOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--no-virtual",
        help="A dynamic predicate that gets no virtual actions "
        "(repeatable); `novirtual` in the domain file says the same.",
    ),
]
FormatReportOpt = Annotated[ReportFormat, typer.Option("--format", "-f", help="Report format.")]
ReportOutOpt = Annotated[
    Path | None, typer.Option("--output", "-o", help="Write the report to this file.")
]
MaxStepsOpt = Annotated[
    int | None,
    typer.Option(
        "--max-steps",
        "-n",
        min=1,
        help="N, the step bound of the costs "
        "(semi C*N, full C*N*N); default max(100, 4 x objects).",
    ),
]


def _load(domain: Path, problem: Path | None):
    """Read the task, and print what was inferred with too little to go on."""
    from . import tasks

    task = tasks.load(domain, problem)
    for w in tasks.warnings(task):
        err.print(escape(w))
    return task


def _fail(e: Va2pddlError) -> None:
    """Print a user mistake as one line (red in a terminal) and exit with its code."""
    if err.is_terminal:
        err.print(f"[bold red]error:[/] {escape(str(e))}")
    else:
        print(f"error: {e}", file=sys.stderr)
    raise typer.Exit(int(e.exit_code))


@app.command("compile")
def compile_cmd(
    domain: DomainArg,
    problem: ProblemArg = None,
    output: Annotated[Path, typer.Option("--output", "-o", help="Directory for the PDDL.")] = Path(
        "out"
    ),
    virtual: Annotated[
        VirtualKinds, typer.Option("--virtual", help="Virtual actions to add to the domain.")
    ] = VirtualKinds.none,
    no_virtual: NoVirtualOpt = None,
    max_steps: MaxStepsOpt = None,
) -> None:
    """Write the task as PDDL with action costs: OUTPUT/domain.pddl and OUTPUT/problem.pddl."""
    from . import tasks

    try:
        task = _load(domain, problem)
        name = tasks.task_name(domain, problem)
        vset = tasks.virtual(task, max_steps, tuple(no_virtual or ()))
        written = tasks.compile_pddl(task, output, name, vset, _KINDS[virtual.value])
    except Va2pddlError as e:
        _fail(e)
    for path in written:
        typer.echo(str(path))  # plain: rich is not imported for it


@app.command("plan")
def plan_cmd(
    domain: DomainArg,
    problem: ProblemArg = None,
    planner: PlannerOpt = DEFAULT_PLANNER,
    timeout: TimeoutOpt = None,
    fmt: FormatOpt = Format.text,
) -> None:
    """Solve the task with one planner call and print the plan in the DSL's names."""
    from . import api

    try:
        task = _load(domain, problem)
        result = api.plan(task, planner, timeout, api.task_name(domain, problem))
    except Va2pddlError as e:
        _fail(e)
    o = result.outcome
    if fmt is Format.json:
        steps = (
            None if o.plan is None else [{"action": s.action, "args": list(s.args)} for s in o.plan]
        )
        out.print_json(
            json.dumps(
                {"status": o.status, "planner": o.planner, "cost": result.cost, "plan": steps}
            )
        )
    elif o.plan is not None:
        quality = "optimal" if o.optimal else "not proven optimal"
        out.print(f"solved by {o.planner} ({quality}), cost {result.cost}, {len(o.plan)} steps")
        for i, s in enumerate(o.plan, 1):
            out.print(f"{i:4}. {s}")
    else:
        out.print(f"{o.status} ({o.planner}): {o.reason or 'the planner proved there is no plan'}")
    code = {
        "solved": ExitCode.OK,
        "unsolvable": ExitCode.NO_PLAN,
        "unknown": ExitCode.LIMIT,
        "timeout": ExitCode.LIMIT,
    }.get(o.status, ExitCode.PLANNER_ERROR)
    raise typer.Exit(int(code))


@app.command("virtual")
def virtual_cmd(
    domain: DomainArg,
    problem: ProblemArg = None,
    no_virtual: NoVirtualOpt = None,
    max_steps: MaxStepsOpt = None,
    fmt: FormatOpt = Format.text,
) -> None:
    """Print the virtual actions of the domain (Algorithm 1; the paper's Tables 4 and 5)."""
    from . import tasks

    try:
        task = _load(domain, problem)
        vset = tasks.virtual(task, max_steps, tuple(no_virtual or ()))
    except Va2pddlError as e:
        _fail(e)
    rows = [
        {
            "name": a.name,
            "kind": a.kind,
            "polarity": a.name.split("_")[1],
            "predicate": a.name.split("_", 2)[2],
            "parameters": list(a.params),
            "precondition": str(a.precondition),
            "effect": str(a.effects[0]),
            "cost": a.cost,
            "requirement_from": _inferred(task, a),
        }
        for a in vset.semi + vset.full
    ]
    if fmt is Format.json:
        out.print_json(json.dumps(rows))
        return
    from rich.table import Table

    table = Table(
        title=f"virtual actions: {len(vset.semi)} semi, {len(vset.full)} full "
        f"(C = {vset.c}, N = {vset.n})"
    )
    for col in ("action", "kind", "precondition", "effect", "cost"):
        table.add_column(col)
    for a, r in zip(vset.semi + vset.full, rows, strict=True):
        table.add_row(
            f"{a.name}({', '.join(a.params)})",
            str(r["kind"]),
            str(r["precondition"]),
            str(r["effect"]),
            str(r["cost"]),
        )
    out.print(table)
    inferred = [p for p in task.domain.dynamic if p.inferred]
    if inferred:
        out.print(
            "requirements inferred from the PDDL (type, static precondition, kind, or universe):"
        )
    for p in inferred:
        how = ", ".join(f"{v} by {h}" for v, h in zip(p.params, p.inferred, strict=True))
        shown = str(p.requirement) or "true"
        out.print(escape(f"  {p.name}({', '.join(p.params)}): {shown}  [{how}]"))


def _inferred(task, action) -> dict[str, str] | None:
    """How each parameter's requirement was found, for a task read from PDDL."""
    ((atom, _),) = action.literal_effects()  # a virtual action has one effect
    p = task.domain.by_name.get(atom.pred)
    return dict(zip(p.params, p.inferred, strict=True)) if p is not None and p.inferred else None


@app.command("explain")
def explain_cmd(
    domain: DomainArg,
    problem: ProblemArg = None,
    planner: PlannerOpt = DEFAULT_PLANNER,
    no_virtual: NoVirtualOpt = None,
    max_steps: MaxStepsOpt = None,
    timeout: Annotated[
        float | None, typer.Option("--timeout", "-t", min=0.1, help="Seconds in total.")
    ] = 600.0,
    call_timeout: Annotated[
        float | None, typer.Option("--call-timeout", min=0.1, help="Seconds a planner call.")
    ] = None,
    mode: Annotated[
        Mode,
        typer.Option(
            "--mode",
            help="fast: under auto, lama-first at stage 0 and fd-greedy after it, its plans "
            "re-checked, with pruning; naive: the paper's method, one cost-optimal planner "
            "at every stage. A --planner given is used at every stage in either mode.",
        ),
    ] = Mode.fast,
    prune: Annotated[
        bool | None,
        typer.Option(
            "--prune/--no-prune",
            help="First try stage 2 without the semi virtual actions of atoms that normal "
            "actions reach when deletes are ignored; default: on in the fast mode.",
            show_default=False,
        ),
    ] = None,
    blocked_last: Annotated[
        bool,
        typer.Option(
            "--blocked-last",
            help="With pruning, first try each goal-list call without the semi virtual "
            "actions of atoms that static facts block (no grounding of an action that adds "
            "one has its static preconditions); off by default.",
            show_default=False,
        ),
    ] = False,
    missing_fact: Annotated[
        bool | None,
        typer.Option(
            "--missing-fact/--no-missing-fact",
            help="After the verdict, look for a static fact that, added to the initial "
            "state, gives a plan (one that some grounding of an action lacks alone); "
            "default: on in the fast mode.",
            show_default=False,
        ),
    ] = None,
    share: Annotated[
        bool | None,
        typer.Option(
            "--share/--no-share",
            help="Translate the task of the goal-list calls once and search it for each "
            f"goal (Fast Downward planners); default: when pruning finds at least "
            f"{SHARE_ATOMS:,} reachable atoms.",
            show_default=False,
        ),
    ] = None,
    max_checks: Annotated[
        int,
        typer.Option(
            "--max-checks",
            min=0,
            help="Extra planner calls a run may spend re-checking plans of a planner that "
            "does not minimise cost (dropping needless virtual steps; stage 2 without full "
            "virtual actions).",
        ),
    ] = MAX_CHECKS,
    ground_kinds: Annotated[
        bool | None,
        typer.Option(
            "--ground-kinds/--schema-kinds",
            help="Decide full or semi per ground atom (no action adds at(crate1, market), "
            "though one adds at for vans), or per schema as the paper does; default: per "
            "ground atom in the fast mode.",
            show_default=False,
        ),
    ] = None,
    goal_subset: Annotated[
        bool,
        typer.Option(
            "--goal-subset",
            help="Before the virtual stages, find the goal atoms that fail together (with "
            "stage-0 calls) and explain those.",
        ),
    ] = False,
    repairs: Annotated[
        int,
        typer.Option(
            "--repairs",
            min=0,
            help="Planner calls the repair search may make to verify candidate changes "
            "(0: no repair search).",
        ),
    ] = MAX_REPAIR_CALLS,
    repair_time: Annotated[
        float,
        typer.Option("--repair-time", min=0.1, help="Seconds the repair search may take."),
    ] = REPAIR_SECONDS,
    repair_call_time: Annotated[
        float,
        typer.Option("--repair-call-time", min=0.1, help="Seconds one repair check may take."),
    ] = REPAIR_CALL_SECONDS,
    repair_jobs: Annotated[
        int,
        typer.Option(
            "--repair-jobs",
            min=1,
            help="Repair checks run side by side (one planner process each; the default "
            "is one a core, two at most).",
        ),
    ] = REPAIR_JOBS,
    repair_out: Annotated[
        Path | None,
        typer.Option(
            "--repair-out",
            help="Write the domain and problem of the best verified repair as PDDL here.",
        ),
    ] = None,
    all_causes: Annotated[
        bool,
        typer.Option(
            "--all",
            help="Report up to --max distinct causes: each further one with the virtual "
            "steps of the earlier ones switched off.",
        ),
    ] = False,
    max_causes: Annotated[
        int, typer.Option("--max", min=1, help="How many causes --all reports at most.")
    ] = 5,
    fmt: FormatReportOpt = ReportFormat.text,
    output: ReportOutOpt = None,
) -> None:
    """Plan; when planning fails, find out why with virtual actions (stages 0 to 3), and
    which changes, each with a validated plan, would make a plan exist."""
    began = started.take()  # --timeout counts from here: reading the files is in it
    from . import api
    from .progress import Progress
    from .repair import Bounds

    try:
        if repair_out is not None and repair_out.exists() and not repair_out.is_dir():
            raise Va2pddlError(f"{repair_out}: exists and is not a directory")
        task = _load(domain, problem)
        with Progress(err.real) as progress:
            e = api.explain(
                task,
                planner,
                max_steps,
                tuple(no_virtual or ()),
                _left(timeout, began),
                call_timeout,
                progress=progress,
                mode=mode.value,
                prune=prune,
                blocked_last=blocked_last,
                missing_fact=missing_fact,
                share=share,
                max_checks=max_checks,
                goal_subset=goal_subset,
                ground_kinds=ground_kinds,
                repair=Bounds(
                    repairs, repair_time, call_seconds=repair_call_time, jobs=repair_jobs
                ),
                alternatives=max_causes if all_causes else 1,
            )
        if repair_out is not None and e.repairs:
            for path in api.write_repair(e, repair_out, api.task_name(domain, problem)):
                err.print(f"repaired task: {escape(str(path))}")
        elif repair_out is not None:
            err.print(
                f"no repair was verified, so nothing was written to {escape(str(repair_out))}"
            )
    except Va2pddlError as exc:
        _fail(exc)
    _report(e, fmt, output)


def _left(timeout: float | None, began: float) -> float | None:
    """What is left of a command's `--timeout` once the files are read, counted from
    `began`: the process's start for the command the console entry point runs, else the
    command's own start (the app may run many commands, as the tests do; started.py),
    less END_SECONDS for the report and the exit."""
    if timeout is None:
        return None
    return max(timeout - END_SECONDS - (time.perf_counter() - began), 0.01)


def _report(e: Explanation, fmt: ReportFormat, output: Path | None) -> None:
    """Print or write the report, then exit: 0 when explained (or solved)."""
    from rich.text import Text

    from . import report

    renderers = {
        ReportFormat.json: report.as_json,
        ReportFormat.markdown: report.as_markdown,
        ReportFormat.html: report.as_html,
        ReportFormat.dot: report.as_dot,
        ReportFormat.text: report.as_text,
    }
    text = renderers[fmt](e)
    if output is not None:
        try:
            write_atomically(
                output, Text.from_markup(text).plain if fmt is ReportFormat.text else text
            )
        except Va2pddlError as exc:
            _fail(exc)
        out.print(str(output))
    elif fmt is ReportFormat.text:
        out.print(text)
    else:
        print(text)
    if e.status != "unexplained":
        raise typer.Exit(int(ExitCode.OK))
    code = ExitCode.LIMIT if e.limited else ExitCode.PLANNER_ERROR if e.failed else ExitCode.NO_PLAN
    raise typer.Exit(int(code))


@app.command("explain-plan")
def explain_plan_cmd(
    domain: DomainArg,
    problem: Annotated[Path, typer.Argument(help="The problem: DSL or PDDL.")],
    plan_file: Annotated[
        Path, typer.Argument(help="A plan over the virtual actions, e.g. Fast Downward's sas_plan.")
    ],
    no_virtual: NoVirtualOpt = None,
    max_steps: MaxStepsOpt = None,
    confirm: Annotated[
        bool,
        typer.Option(
            "--confirm",
            help="Make the stage calls the plan's verdict rests on (stage 0, and stage 1 "
            "for semi steps) with the default planners, and reduce its virtual steps.",
        ),
    ] = False,
    timeout: TimeoutOpt = None,
    fmt: FormatReportOpt = ReportFormat.text,
    output: ReportOutOpt = None,
) -> None:
    """Explain a plan that any planner found on `compile --virtual all` output.

    DOMAIN and PROBLEM are the original task or the compiled files; give the same
    --no-virtual and --max-steps as to `compile`. Without --confirm, the report says what
    the plan alone shows: a candidate verdict.
    """
    began = started.take()  # --timeout bounds the --confirm calls, counted as explain's
    from . import api
    from .progress import Progress

    try:
        task = _load(domain, problem)
        e = api.explain_plan(
            task,
            plan_file,
            max_steps,
            tuple(no_virtual or ()),
            confirm,
            _left(timeout, began),
            progress=Progress(err.real),
        )
    except Va2pddlError as exc:
        _fail(exc)
    _report(e, fmt, output)


@app.command("engines")
def engines_cmd(
    domain: DomainArg = None,  # type: ignore[assignment]
    problem: ProblemArg = None,
    up: Annotated[
        bool,
        typer.Option(
            "--up",
            help="Also list the other installed UP OneshotPlanners, with the capabilities "
            "each claims (imports UP's engines: seconds).",
        ),
    ] = False,
) -> None:
    """List the planners, what each supports, and whether each fits the given task."""
    try:
        needed = None
        if domain is not None:
            task = _load(domain, problem)
            needed = features(task.domain.actions, task.problem.goal if task.problem else ())
    except Va2pddlError as e:
        _fail(e)
    java = shutil.which("java") is not None
    from rich.table import Table

    table = Table(title="planners (yes = verified by va2pddl's tests, unless marked)")
    for col in ("name", "usable", "optimal", *_SHORT.values()):
        table.add_column(col, no_wrap=True)
    if needed is not None:
        table.add_column("fits the task", no_wrap=True)
    entries = list(PLANNERS.values())
    if up:
        from .engines.solve import oneshot_names
        from .engines.solve import planner as resolve_planner

        others = sorted(set(oneshot_names()) - {p.engine for p in PLANNERS.values()})
        entries += [resolve_planner(n) for n in others]
    for p in entries:
        d = describe(p, java, found_by_up=p.name not in PLANNERS)
        row = [p.name, d["usable"], "yes" if p.optimal else "no", *d["supports"].values()]
        if needed is not None:
            lacks = p.lacks(needed)
            row.append("yes" if not lacks else "no: lacks " + ", ".join(_SHORT[f] for f in lacks))
        table.add_row(*row)
    out.print(table)
    for p in entries:
        translate = f" [translator: {' '.join(p.translate_options)}]" if p.translate_options else ""
        if p.shared_translate_options:
            options = " ".join(p.shared_translate_options)
            translate += f" [shared translation: {options}]"
        if p.large:
            translate += f" [on a large task: {p.large}]"
        line = f"  {p.name}: {p.note}{translate}" + ("" if p.verified else " (unverified)")
        out.print(escape(line))
    out.print(
        f"  auto (the default): for `plan` and `explain --mode naive`, the first of "
        f"{', '.join(AUTO_ORDER)} that fits the task, at every stage; for `explain` "
        f"(--mode fast), {SATISFICING} at stage 0 and {FAST_PORTFOLIO} after it "
        f"({FAST_PLANNER} where up-symk is not installed)"
    )
    out.print(
        "  a planner that ignores costs may plan stage 0 only: explain refuses it at the "
        "stages with virtual actions"
    )
    if not up:
        out.print("  any other installed UP OneshotPlanner may be named too: `engines --up`")
    if needed is not None:
        shown = ", ".join(_SHORT[f] for f in FEATURES if f in needed)
        out.print(f"the task needs: {shown}")


_SERVE = Limits()


@app.command("serve")
def serve_cmd(
    host: Annotated[str, typer.Option("--host", help="Address to listen on.")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", min=0, max=65535, help="Port.")] = 8000,
    slots: Annotated[
        int | None,
        typer.Option("--slots", min=1, help="Requests run at once; default: the cores."),
    ] = None,
    time_limit: Annotated[
        float, typer.Option("--time-limit", min=1.0, help="Seconds a request may take.")
    ] = _SERVE.seconds,
    max_bytes: Annotated[
        int, typer.Option("--max-bytes", min=1000, help="Bytes a request may have (413).")
    ] = _SERVE.max_bytes,
    max_queue: Annotated[
        int, typer.Option("--max-queue", min=1, help="Requests that may wait (503 beyond).")
    ] = _SERVE.max_queue,
    keep: Annotated[
        float, typer.Option("--keep", min=1.0, help="Seconds a finished job is kept.")
    ] = _SERVE.keep_seconds,
) -> None:
    """Serve /solve (the planning service of the VS Code PDDL extension), /explain and
    /jobs/{id}, /health and /planners over HTTP; each request in a worker of its own."""
    import socket

    import uvicorn

    from .service.app import build_app

    limits = Limits(slots or _SERVE.slots, time_limit, max_bytes, max_queue, keep)
    listener = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        listener.bind((host, port))
    except OSError as e:
        listener.close()
        _fail(Va2pddlError(f"{host}:{port}: cannot listen: {e.strerror}"))
    err.print(
        f"va2pddl serve on http://{host}:{listener.getsockname()[1]} ({limits.slots} at once, "
        f"{limits.seconds:.0f} s a request); Ctrl-C stops it and its planners"
    )
    config = uvicorn.Config(build_app(limits), log_level="warning", timeout_graceful_shutdown=3)
    # uvicorn shuts down (its workers and their planners stopped) on SIGINT and SIGTERM,
    # then raises the signal again: a stop asked for, so exit 0
    try:
        uvicorn.Server(config).run(sockets=[listener])
    except KeyboardInterrupt:
        pass


@app.command("templates")
def templates_cmd(
    path: Annotated[
        bool, typer.Option("--path", help="Print only the folder (for scripts).")
    ] = False,
) -> None:
    """Show where the bundled templates are, and list them (DSL and PDDL)."""
    from .bundled import listing, templates

    root = templates()
    out.print(str(root))
    if not path:
        for f in listing():
            out.print(f"  {f.as_posix()}")


def _interrupt(signum, _frame):
    raise KeyboardInterrupt(f"signal {signum}")


def run() -> None:
    """The command line, ended by typer's SystemExit. SIGTERM is an interrupt, so that the
    planner processes (each in its own session) are killed on the way out, not left
    running. ConfigSpace, which UP's engines import and no command uses, is loaded only if
    used (engines/deferred.py)."""
    signal.signal(signal.SIGTERM, _interrupt)
    defer()
    app()


def main() -> None:
    """Console entry point: `run`, and the process ends without the interpreter's teardown
    of its modules (fast_exit.py). A command's limit counts from the process's start
    (started.py)."""
    started.mark()
    try:
        run()
    except SystemExit as stop:
        finish(stop.code)
    finish(0)


# the benchmark commands, on the same app (they import it from here)
from . import cli_bench  # noqa: E402, F401

if __name__ == "__main__":
    # `python -m va2pddl.cli`: this file runs as __main__, and the benchmark commands are
    # on the app of the module va2pddl.cli, so that is the one to run
    from va2pddl.cli import main as main_of_the_module

    main_of_the_module()

"""The failure benchmark suites: generated families with their ground truth, written as
DSL files with a manifest (suite.json) that the runner and the Lab export read.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass
from pathlib import Path

from ..bundled import templates
from ..errors import Va2pddlError
from .worlds import GRID_FLAWS, World, corridor_world, grid

#: where the bundled templates are (the rooms domains and the case studies)
TEMPLATES = templates()

CORRIDOR_SIZES = (5, 10, 15, 20, 30, 50, 100, 200, 256, 300, 500, 512)
GRID_SIZES = (3, 4, 5)
GRID_SEEDS = (0, 1)


@dataclass(frozen=True)
class BenchTask:
    """One task of a suite: files relative to the suite folder, and its ground truth."""

    name: str
    family: str
    size: int
    domain: str
    problem: str
    status: str  # the expected explanation status
    names: tuple[str, ...]  # objects the explanation must name
    truth: dict | None = None  # a folder task's truth.json (bench.folders)


Entry = tuple[str, int, World]  # name, size, world


def _corridor(solvable: bool) -> Callable[[], Iterator[Entry]]:
    def gen() -> Iterator[Entry]:
        for n in CORRIDOR_SIZES:
            yield f"corridor{'-solvable' if solvable else ''}-{n}", n, corridor_world(n, solvable)

    return gen


def _grid() -> Iterator[Entry]:
    for size in GRID_SIZES:
        for flaw in GRID_FLAWS:
            for seed in GRID_SEEDS:
                yield f"grid-{size}-{flaw}-{seed}", size * size, grid(size, flaw, seed)


#: the paper's case studies (Sec. 6) and the solvable task, with what each must give
_CASES = (
    ("case0-solvable", "rooms/domain.va", "rooms/solvable.va", "solved", ()),
    ("case1", "rooms/domain_no_open.va", "rooms/case1.va", "lack_of_action", ("door12",)),
    ("case2", "rooms/domain.va", "rooms/case2.va", "layout", ("room5", "room4")),
    ("case3", "rooms/domain_card.va", "rooms/case3.va", "static_unmet", ("key14",)),
)


def _cases() -> Iterator[Entry]:
    for name, domain, problem, status, names in _CASES:
        text = (TEMPLATES / problem).read_text(encoding="utf-8")
        yield name, 6, World(text, domain, status, names)


SUITES: dict[str, Callable[[], Iterator[Entry]]] = {
    "cases": _cases,
    "corridor": _corridor(False),
    "corridor-solvable": _corridor(True),
    "grid": _grid,
}


def write_suite(
    names: list[str],
    out: Path,
    max_size: int | None = None,
    only: list[str] | None = None,
    warn: Callable[[str], None] = lambda _m: None,
) -> list[BenchTask]:
    """Write the tasks of the named suites under out/tasks and out/domains, and the
    manifest out/suite.json. A name that is a folder gives the PDDL tasks in it, read where
    they are (bench.folders). `max_size` drops larger tasks; `only` keeps the named ones."""
    from .folders import discover

    folders = [Path(n) for n in names if n not in SUITES and Path(n).is_dir()]
    unknown = [n for n in names if n not in SUITES and not Path(n).is_dir()]
    if unknown:
        raise Va2pddlError(
            f"unknown suite {unknown[0]!r}; expected a folder of PDDL tasks or one of: "
            f"{', '.join(SUITES)}"
        )
    if not (TEMPLATES / "rooms").is_dir():
        raise Va2pddlError(f"{TEMPLATES}: the templates folder is missing; run from a checkout")
    tasks: list[BenchTask] = []
    for folder in folders:
        found, lost = discover(folder)
        for path in lost:
            warn(f"warning: {path}: a problem that no domain file beside it fits; left out")
        if not found:
            raise Va2pddlError(f"{folder}: no PDDL task found (a domain file and its problems)")
        tasks += [t for t in found if (max_size is None or t.size <= max_size)]
    tasks = [t for t in tasks if not only or t.name in only]
    for suite in (n for n in names if n in SUITES):
        for name, size, world in SUITES[suite]():
            if (max_size is not None and size > max_size) or (only and name not in only):
                continue
            problem = Path("tasks") / suite / f"{name}.va"
            domain = Path("domains") / world.domain.replace("/", "_")
            (out / problem).parent.mkdir(parents=True, exist_ok=True)
            (out / problem).write_text(world.problem, encoding="utf-8")
            (out / domain).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(TEMPLATES / world.domain, out / domain)
            tasks.append(
                BenchTask(name, suite, size, str(domain), str(problem), world.status, world.names)
            )
    if not tasks:
        raise Va2pddlError("no task left: check the suite names, --max-size and --task")
    manifest = [asdict(t) for t in tasks]
    out.mkdir(parents=True, exist_ok=True)
    (out / "suite.json").write_text(json.dumps(manifest, indent=1), encoding="utf-8")
    return tasks


def read_suite(folder: Path) -> list[BenchTask]:
    data = json.loads((folder / "suite.json").read_text(encoding="utf-8"))
    return [BenchTask(**{**d, "names": tuple(d["names"])}) for d in data]

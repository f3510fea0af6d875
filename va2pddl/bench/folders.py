"""discover(folder) -> the PDDL tasks of a folder, in the layouts the competitions use, each
with its ground truth when a `truth.json` lies beside it.

Layouts, looked for in every folder under the given one:
 - a folder per task: `domain.pddl` and one problem file;
 - one domain file and many problem files (`domain.pddl`, `p01.pddl`, `p02.pddl`, ...);
 - a domain per problem: `p01-domain.pddl` (or `domain-p01`, `domain_p01`) beside
   `p01.pddl`, and `domain01.pddl` or `dom01.pddl` beside `prob01.pddl` or `p01.pddl`.
A file is a domain or a problem by its text (`(define (domain ...`), not by its name.

`truth.json` beside a task: an object for the one task of its folder, or an object whose
keys are problem file names. Its keys: `solvable` (true or false), `status` (the expected
explanation status), `flaw` (what `va2pddl flaws` removed), `names` (objects the
explanation must name).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..errors import Va2pddlError
from .suite import BenchTask

_DEFINE = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\b", re.IGNORECASE)
_DOMAIN_WORD = re.compile(r"[-_]?(domain|dom)[-_]?", re.IGNORECASE)
_NUMBER = re.compile(r"\d+")
_OBJECTS = re.compile(r"\(\s*:objects\b([^()]*)\)", re.IGNORECASE)


def _kind(text: str) -> str | None:
    """domain, problem, or None for a file that is neither."""
    text = re.sub(r";[^\n]*", "", text)  # a comment before the define
    m = _DEFINE.search(text)
    return m.group(1).lower() if m else None


def _number(stem: str) -> str | None:
    found = _NUMBER.findall(stem)
    return found[-1].lstrip("0") or "0" if found else None


def _count_objects(tokens: list[str]) -> int:
    """The objects of `a b - truck c`: the names, not the dashes and types."""
    return sum(1 for i, t in enumerate(tokens) if t != "-" and (i == 0 or tokens[i - 1] != "-"))


def _pair(domains: list[Path], problems: list[Path]) -> tuple[list[tuple[Path, Path]], list[Path]]:
    """Each problem with its domain; the problems no domain fits."""
    if len(domains) == 1:
        return [(domains[0], p) for p in problems], []
    by_stem = {_DOMAIN_WORD.sub("", d.stem).lower(): d for d in domains}
    by_number: dict[str, list[Path]] = {}
    for d in domains:
        by_number.setdefault(_number(d.stem) or "", []).append(d)
    pairs: list[tuple[Path, Path]] = []
    lost: list[Path] = []
    for p in problems:
        found = by_stem.get(p.stem.lower())
        if found is None:
            same = by_number.get(_number(p.stem) or "-", [])
            found = same[0] if len(same) == 1 else None
        if found is None:
            lost.append(p)
        else:
            pairs.append((found, p))
    return pairs, lost


def _truth(folder: Path, problem: Path, alone: bool) -> dict | None:
    path = folder / "truth.json"
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise Va2pddlError(f"{path}:{e.lineno}:{e.colno}: not JSON: {e.msg}") from None
    if not isinstance(data, dict):
        raise Va2pddlError(f"{path}:1:1: expected an object")
    if problem.name in data:
        data = data[problem.name]
    elif not alone or not ({"solvable", "status", "flaw", "names"} & data.keys()):
        return None
    if not isinstance(data, dict):
        raise Va2pddlError(f"{path}:1:1: the entry of {problem.name} is no object")
    _check_truth(path, data)
    return data


def _check_truth(path: Path, data: dict) -> None:
    """The keys that bench reads, with the types it reads them as."""
    from .score import FLAW_TYPES

    def bad(what: str) -> Va2pddlError:
        return Va2pddlError(f"{path}:1:1: {what}")

    if "solvable" in data and not isinstance(data["solvable"], bool):
        raise bad("`solvable` must be true or false")
    if "status" in data and not isinstance(data["status"], str):
        raise bad("`status` must be a string")
    names = data.get("names", [])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise bad("`names` must be a list of strings")
    flaw = data.get("flaw")
    if flaw is not None:
        if not isinstance(flaw, dict) or flaw.get("type") not in FLAW_TYPES:
            raise bad(f"`flaw` must be an object whose `type` is one of {', '.join(FLAW_TYPES)}")
        if flaw["type"] == "action" and not isinstance(flaw.get("effects"), list):
            raise bad("a removed action's `flaw` needs `effects`, a list of [predicate, positive]")
        if flaw["type"] != "action" and not isinstance(flaw.get("predicate"), str):
            raise bad("`flaw` needs `predicate`, a string")


def expected(truth: dict | None) -> str:
    """The expected status a row shows: an explanation status, or what truth.json says."""
    if truth is None:
        return "any"
    if "status" in truth:
        return str(truth["status"])
    if truth.get("solvable") is True:
        return "solved"
    return "explained" if truth.get("solvable") is False else "any"


def discover(root: Path) -> tuple[list[BenchTask], list[Path]]:
    """The tasks under `root` (paths absolute), sorted; and the problem files no domain
    file fits, for the caller to report."""
    if not root.is_dir():
        raise Va2pddlError(f"{root}: no such folder")
    tasks: list[BenchTask] = []
    lost: list[Path] = []
    # a `.part` folder is a variant that `va2pddl flaws` did not finish writing
    found = {p.parent for p in root.rglob("*.pddl") if not p.parent.name.endswith(".part")}
    for folder in sorted(found):
        files = sorted(folder.glob("*.pddl"))
        texts = {f: f.read_text(encoding="utf-8", errors="replace") for f in files}
        kinds = {f: _kind(t) for f, t in texts.items()}
        domains = [f for f in files if kinds[f] == "domain"]
        problems = [f for f in files if kinds[f] == "problem"]
        if not domains:
            lost += problems
            continue
        pairs, unpaired = _pair(domains, problems)
        lost += unpaired
        for domain, problem in pairs:
            truth = _truth(folder, problem, alone=len(problems) == 1)
            alone = len(problems) == 1 and folder != root
            rel = (folder if alone else problem.with_suffix("")).relative_to(root)
            name = f"{root.name}/{rel}"
            # the domain's name: the folder above a task folder, else the folder itself
            family = (folder.parent if alone else folder).name
            if truth and isinstance(truth.get("flaw"), dict):
                family = str(truth["flaw"].get("type", family))
            m = _OBJECTS.search(texts[problem])
            size = _count_objects(m.group(1).split() if m else [])
            names = tuple(truth.get("names", ())) if truth else ()
            tasks.append(
                BenchTask(
                    name,
                    family,
                    size,
                    str(domain.resolve()),
                    str(problem.resolve()),
                    expected(truth),
                    names,
                    truth,
                )
            )
    return tasks, lost

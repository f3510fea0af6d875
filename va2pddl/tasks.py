"""Reading a task, naming it, its virtual actions and its PDDL text: the verbs that do not
plan, so that `compile` and `virtual` import neither UP's engines nor, for a DSL task, UP
itself (the CLI's start-up, benchmarks/startup.py)."""

from __future__ import annotations

from pathlib import Path

from .errors import Va2pddlError, read_source
from .model import SEMI, Task, build
from .pddl.files import broken_pddl, first_word, is_pddl, write_texts
from .pddl.text import pddl_texts
from .virtual import VirtualSet, default_max_steps, disable, virtual_actions


def load(domain: str | Path, problem: str | Path | None = None) -> Task:
    """Read a domain, and optionally a problem in a second file: DSL or PDDL, told apart by
    their text (a PDDL file starts with `(`)."""
    sources = [read_source(domain)] + ([] if problem is None else [read_source(problem)])
    for src in sources:
        if (broken := broken_pddl(src)) is not None:
            raise broken
    pddl = is_pddl(sources[0])
    if problem is not None and is_pddl(sources[1]) != pddl:
        odd = sources[1] if pddl else sources[0]  # the one that is not PDDL
        span, word = first_word(odd)
        if not word:
            raise Va2pddlError(
                "the file is empty (blanks and comments only): expected (define ...), as "
                "the other file is PDDL",
                span,
            )
        kind, other = ("PDDL", "DSL") if pddl else ("DSL", "PDDL")
        raise Va2pddlError(
            f"the domain is {kind} but this file is {other}; give both in one language",
            first_word(sources[1])[0],
        )
    if pddl:
        from .pddl.read import read_pddl  # UP's reader

        return read_pddl(domain, problem)
    from .dsl.parser import parse_file  # lark: a tenth of a second, for DSL files only

    spec = parse_file(domain)
    if problem is not None:
        spec = spec.merge(parse_file(problem))
    return build(spec)


def warnings(task: Task) -> list[str]:
    """What the user should know about a task read from PDDL: requirements left open."""
    return [
        f"warning: no type or unary static precondition narrows {', '.join(p.universal)} of "
        f"{p.name}; its virtual actions range over every object"
        for p in task.domain.dynamic
        if p.universal
    ]


def task_name(domain: str | Path, problem: str | Path | None = None) -> str:
    """A PDDL name for the task: the file's folder and stem (`rooms_case1`)."""
    path = Path(problem if problem is not None else domain).resolve()
    return f"{path.parent.name}_{path.stem}"


def compile_pddl(
    task: Task,
    out_dir: str | Path,
    name: str = "task",
    vset: VirtualSet | None = None,
    kinds: tuple[str, ...] = (),
) -> list[Path]:
    """Write the task as PDDL with action costs: domain.pddl, and problem.pddl if any,
    with the virtual actions of `vset` of the given kinds added.

    With the semi ones, the file is the first call of stage 2 (Sec. 5.1, step 2): the
    virtual actions whose effect is a goal literal are switched off, as the goal-list loop
    does, or a planner would reach the goal by a virtual step and say nothing.
    """
    extra = tuple(a for a in vset.all if a.kind in kinds) if vset is not None else ()
    if SEMI in kinds and task.problem is not None:
        task, extra = disable(task, extra, task.problem.goal)
    actions = task.domain.actions + extra
    texts = pddl_texts(task, actions, name)
    if texts is None:  # a name that UP's writer renames: write with UP
        from .pddl.build import to_up
        from .pddl.write import pddl_texts as up_texts

        texts = up_texts(to_up(task, actions, name=name), task.problem is not None)
    return write_texts(out_dir, *texts)


def virtual(
    task: Task, max_steps: int | None = None, no_virtual: tuple[str, ...] = ()
) -> VirtualSet:
    """The virtual actions of the task's domain (Algorithm 1) with the paper's costs."""
    n = max_steps if max_steps is not None else default_max_steps(len(task.objects))
    return virtual_actions(task.domain, n, no_virtual)

"""pddl/text.py writes, without UP, the PDDL that UP's PDDLWriter writes for the same task:
checked here on every DSL task of the project, with and without virtual actions, up to the
names of variables, the order of the objects and `(and x)` for `x`."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from va2pddl.bench.worlds import corridor_world, grid
from va2pddl.dsl.parser import parse, parse_file
from va2pddl.model import FULL, SEMI, build
from va2pddl.pddl.build import to_up
from va2pddl.pddl.text import KEYWORDS, pddl_texts, plain_names
from va2pddl.pddl.write import pddl_texts as up_texts
from va2pddl.tasks import virtual
from va2pddl.virtual import disable

ROOT = Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "templates"


def _sexp(text: str):
    stack: list[list] = [[]]
    for tok in re.findall(r"\(|\)|[^\s()]+", re.sub(r";[^\n]*", "", text.lower())):
        if tok == "(":
            stack.append([])
        elif tok == ")":
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok)
    (tree,) = stack[0]
    return tree


def _flat(x):
    """`(and x)` is x, and an `and` in an `and` is spliced."""
    if not isinstance(x, list):
        return x
    items = [_flat(i) for i in x]
    if items and items[0] == "and":
        parts = []
        for i in items[1:]:
            parts += i[1:] if isinstance(i, list) and i and i[0] == "and" else [i]
        return parts[0] if len(parts) == 1 else ["and", *parts]
    return items


def _rename(x, names):
    if isinstance(x, list):
        return [_rename(i, names) for i in x]
    if x.startswith("?"):
        return names.setdefault(x, f"?v{len(names)}")
    return x


def canonical(text: str):
    out = []
    for item in _sexp(text):
        if not isinstance(item, list):
            out.append(item)
        elif item[0] in (":constants", ":objects"):
            out.append([item[0], *sorted(item[1:])])
        elif item[0] == ":requirements":
            out.append([item[0], *sorted(item[1:])])
        elif item[0] == ":predicates":
            out.append([item[0], *(_rename(p, {}) for p in item[1:])])
        else:
            out.append(_flat(_rename(item, {})))
    return out


def _dsl_tasks():
    for path in sorted(TEMPLATES.glob("*/*.va")):
        if path.name.startswith("domain"):
            continue
        domain = path.parent / "domain.va"
        yield f"{path.parent.name}/{path.name}", build(parse_file(domain).merge(parse_file(path)))
    for name, world in (
        ("corridor-6", corridor_world(6)),
        ("corridor-6-solvable", corridor_world(6, solvable=True)),
        ("grid-3", grid(3)),
    ):
        spec = parse_file(TEMPLATES / world.domain).merge(parse(world.problem, name))
        yield name, build(spec)


TASKS = list(_dsl_tasks())
KINDS = {"none": (), "full": (FULL,), "semi": (SEMI,), "all": (FULL, SEMI)}


@pytest.mark.parametrize("kinds", KINDS)
@pytest.mark.parametrize(("name", "task"), TASKS, ids=[n for n, _ in TASKS])
def test_the_text_is_the_one_up_writes(name, task, kinds):
    vset = virtual(task)
    extra = tuple(a for a in vset.all if a.kind in KINDS[kinds])
    if SEMI in KINDS[kinds]:
        task, extra = disable(task, extra, task.problem.goal)
    actions = task.domain.actions + extra
    ours = pddl_texts(task, actions, "t")
    assert ours is not None, f"{name}: the names of a template need UP's renaming"
    theirs = up_texts(to_up(task, actions, name="t"))
    assert canonical(ours[0]) == canonical(theirs[0])
    assert ours[1] is not None and theirs[1] is not None
    assert canonical(ours[1]) == canonical(theirs[1])


def test_a_name_that_up_renames_is_left_to_up():
    spec = parse(
        "static { room(A). } dynamic { at(A) : room(A). } "
        "action { name: go(A). precondition: room(A). effect: at(A). } "
        "init { room(rOne). room(r2). } goal { at(rOne). }",
        "plain.va",
    )
    task = build(spec)
    assert plain_names(task, task.domain.actions, "t")
    for bad in ("and", "goal"):
        clash = build(
            parse(f"static {{ room(A). }} init {{ room({bad}). }} goal {{ room({bad}). }}", "kw.va")
        )
        assert not plain_names(clash, clash.domain.actions, "t")
    digits = build(parse("static { room(A). } init { room(1). } goal { room(1). }", "digit.va"))
    assert not plain_names(digits, digits.domain.actions, "t")
    assert pddl_texts(digits, digits.domain.actions, "t") is None


def test_the_keywords_are_those_up_renames():
    from unified_planning.io.pddl_writer import GENERAL_PDDL_KEYWORDS

    assert set(GENERAL_PDDL_KEYWORDS) <= KEYWORDS


def test_a_pddl_task_is_left_to_up():
    """PDDL input has what the DSL has not (types, inferred requirements, cost functions):
    UP reads it anyway, so UP writes it."""
    from va2pddl.tasks import load

    task = load(
        TEMPLATES / "pddl" / "gripper" / "domain.pddl",
        TEMPLATES / "pddl" / "gripper" / "problem.pddl",
    )
    assert pddl_texts(task, task.domain.actions, "t") is None


def test_a_pddl_task_without_types_or_parameters_is_left_to_up(tmp_path):
    """Nothing in it looks like PDDL (no type, no inferred requirement): it is still PDDL,
    and UP writes it (without `:typing`, as UP does for an untyped task)."""
    from va2pddl.tasks import load

    (tmp_path / "d.pddl").write_text(
        "(define (domain lamp) (:requirements :strips)"
        " (:predicates (on) (off))"
        " (:action switch :parameters () :precondition (off) :effect (and (on) (not (off)))))"
    )
    (tmp_path / "p.pddl").write_text(
        "(define (problem p) (:domain lamp) (:init (off)) (:goal (on)))"
    )
    task = load(tmp_path / "d.pddl", tmp_path / "p.pddl")
    assert task.domain.from_pddl
    assert pddl_texts(task, task.domain.actions, "t") is None

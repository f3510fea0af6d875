"""Bad input never produces a traceback: files cut short, a token dropped, doubled, swapped
or replaced, each read as a task or refused with `file:line:col: what is wrong`.

The mutations are seeded, of the bundled templates (DSL and PDDL) and, where it is beside
the checkout, of the competition tasks of ../shared/benchmarks (written by others)."""

import random
import re
from pathlib import Path

import pytest

from va2pddl import tasks
from va2pddl.errors import Va2pddlError

from .conftest import TEMPLATES

SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmarks"
POSITION = re.compile(r"^\S+:\d+:\d+: \S")
TOKEN = re.compile(r"[()]|[^\s()]+")
GARBAGE = ["?", "-", ":foo", "(", ")", "?x", "- object", "42", "(and)", "(not", "é", "define"]


def _pairs(root: Path, domain_glob: str, suffix: str, max_bytes: int = 20_000):
    """(domain, problem) pairs under root: a problem beside each domain file."""
    out = []
    for dom in sorted(root.rglob(domain_glob)):
        probs = [p for p in sorted(dom.parent.glob("*" + suffix)) if "domain" not in p.name]
        if probs and dom.stat().st_size < max_bytes and probs[0].stat().st_size < max_bytes:
            out.append((dom, probs[0]))
    return out


def _mutate(text: str, rng: random.Random) -> str:
    toks = list(TOKEN.finditer(text))
    a, b = rng.choice(toks).span()
    kind = rng.choice(["cut", "drop", "double", "garbage", "swap"])
    if kind == "cut":
        return text[:a]
    if kind == "drop":
        return text[:a] + text[b:]
    if kind == "double":
        return text[:b] + " " + text[a:b] + text[b:]
    new = rng.choice(GARBAGE) if kind == "garbage" else rng.choice(toks).group()
    return text[:a] + new + text[b:]


def _sources():
    yield pytest.param("templates-dsl", _pairs(TEMPLATES, "domain.va", ".va"), 300, id="dsl")
    pddl = _pairs(TEMPLATES / "pddl", "domain*.pddl", ".pddl")
    yield pytest.param("templates-pddl", pddl, 100, id="pddl")
    shared = _pairs(SHARED, "domain.pddl", ".pddl") if SHARED.is_dir() else []
    yield pytest.param(
        "competition",
        shared,
        100,
        id="competition",
        marks=pytest.mark.skipif(not SHARED.is_dir(), reason="needs ../shared/benchmarks"),
    )


@pytest.mark.parametrize(("name", "pairs", "n"), list(_sources()))
def test_every_mutated_file_is_read_or_refused_at_a_position(name, pairs, n, tmp_path):
    assert pairs, name
    rng = random.Random(name)
    refused = read = fallback = 0
    for i in range(n):
        dom, prob = rng.choice(pairs)
        which = rng.randrange(2)
        src = (dom, prob)[which]
        bad = tmp_path / f"{i}_{src.name}"
        bad.write_text(_mutate(src.read_text(encoding="utf-8"), rng), encoding="utf-8")
        files = (bad, prob) if which == 0 else (dom, bad)
        try:
            tasks.load(*files)  # any other exception fails the test, with its traceback
            read += 1
        except Va2pddlError as e:
            first = str(e).splitlines()[0]
            assert POSITION.match(first), (files, first)
            fallback += ":1:1: cannot read this PDDL" in first
            refused += 1
    assert refused > n // 2 and read > 0  # both ways were taken
    # UP's reader names a place for most: 3 of 89 competition variants are at 1:1
    assert fallback * 10 <= refused


def _case(tmp_path, text: str, name: str = "problem.pddl") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


ROADS = TEMPLATES / "pddl" / "roads"


def test_a_word_before_the_define_is_a_pddl_error_at_that_word(tmp_path):
    text = "; a comment\n  oops " + (ROADS / "problem.pddl").read_text(encoding="utf-8")
    bad = _case(tmp_path, text)
    with pytest.raises(Va2pddlError) as e:
        tasks.load(ROADS / "domain.pddl", bad)
    assert str(e.value).startswith(f"{bad}:2:3: PDDL syntax error: expected '('")
    assert "found 'oops'" in str(e.value)


def test_a_lost_opening_parenthesis_is_a_pddl_error_even_in_the_domain(tmp_path):
    text = (ROADS / "domain.pddl").read_text(encoding="utf-8").replace("(define", "define", 1)
    bad = _case(tmp_path, text, "domain.pddl")
    with pytest.raises(Va2pddlError) as e:
        tasks.load(bad, ROADS / "problem.pddl")  # not "the domain is DSL"
    assert "found 'define'" in str(e.value) and str(e.value).startswith(f"{bad}:")


def test_a_file_of_comments_only_beside_pddl_is_empty(tmp_path):
    bad = _case(tmp_path, ";; nothing here yet\n\n")
    with pytest.raises(Va2pddlError) as e:
        tasks.load(ROADS / "domain.pddl", bad)
    assert str(e.value).startswith(f"{bad}:1:1: the file is empty")


def test_a_dsl_file_beside_pddl_is_still_told_apart(tmp_path):
    dsl = TEMPLATES / "rooms" / "case2.va"
    with pytest.raises(Va2pddlError) as e:
        tasks.load(ROADS / "domain.pddl", dsl)
    assert str(e.value).startswith(f"{dsl}:") and "the domain is PDDL but this file is DSL" in str(
        e.value
    )


def test_a_dsl_domain_beside_a_pddl_problem_is_told_at_the_problem(tmp_path):
    dom = TEMPLATES / "rooms" / "domain.va"
    with pytest.raises(Va2pddlError) as e:
        tasks.load(dom, ROADS / "problem.pddl")
    first = str(e.value).splitlines()[0]
    assert re.match(rf"{re.escape(str(ROADS / 'problem.pddl'))}:\d+:1: the domain is DSL", first)


def test_an_empty_domain_beside_a_pddl_problem_is_empty(tmp_path):
    bad = _case(tmp_path, "\n\n", "domain.pddl")
    with pytest.raises(Va2pddlError) as e:
        tasks.load(bad, ROADS / "problem.pddl")
    assert str(e.value).startswith(f"{bad}:1:1: the file is empty")


def test_dsl_that_mentions_a_pddl_define_is_still_dsl(tmp_path):
    """A DSL comment (`%`) that quotes PDDL is no PDDL."""
    text = (TEMPLATES / "rooms" / "case2.va").read_text(encoding="utf-8")
    text = "% converted from (define (problem rooms-2))\n" + text
    case = _case(tmp_path, text, "case2.va")
    task = tasks.load(TEMPLATES / "rooms" / "domain.va", case)
    assert task.problem is not None


def test_a_byte_order_mark_is_no_part_of_the_text(tmp_path):
    raw = (ROADS / "problem.pddl").read_bytes()
    bad = tmp_path / "problem.pddl"
    bad.write_bytes(b"\xef\xbb\xbf" + raw)
    assert tasks.load(ROADS / "domain.pddl", bad).problem is not None


def test_an_expression_up_cannot_take_is_refused_at_its_line(tmp_path):
    """UP's reader says where ("Error from line: 4, col 6 ..."); the message says it in
    the file's position, without UP's wrapping."""
    text = (ROADS / "problem.pddl").read_text(encoding="utf-8")
    lines = text.splitlines()
    i = next(k for k, line in enumerate(lines) if "(:init" in line)
    lines.insert(i + 1, "    (nonsense-pair a b c d)")
    bad = _case(tmp_path, "\n".join(lines) + "\n")
    with pytest.raises(Va2pddlError) as e:
        tasks.load(ROADS / "domain.pddl", bad)
    first = str(e.value).splitlines()[0]
    assert first.startswith(f"{bad}:{i + 2}:5: ") and "Error from line" not in first


def test_the_line_shown_is_the_line_counted_past_a_form_feed(tmp_path):
    text = (ROADS / "problem.pddl").read_text(encoding="utf-8")
    bad = _case(tmp_path, "; page one\f still the first line\n  oops " + text)
    with pytest.raises(Va2pddlError) as e:
        tasks.load(ROADS / "domain.pddl", bad)
    head, shown = str(e.value).splitlines()[:2]
    assert head.startswith(f"{bad}:2:3: ") and shown.strip().startswith("oops")


def test_a_name_declared_twice_is_refused_at_its_second_declaration(tmp_path):
    """UP's "Name farm already defined!" names no place: it is the second `farm`."""
    text = (ROADS / "problem.pddl").read_text(encoding="utf-8")
    bad = _case(tmp_path, text.replace("crate1 - parcel)", "crate1 farm - parcel)", 1))
    with pytest.raises(Va2pddlError) as e:
        tasks.load(ROADS / "domain.pddl", bad)
    head, shown, caret = str(e.value).splitlines()[:3]
    assert head.startswith(f"{bad}:4:") and "farm already defined" in head
    assert shown[caret.index("^") :].startswith("farm - parcel")

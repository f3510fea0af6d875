"""The DSL: what parses into what, and every bad input with its position and exit code."""

from __future__ import annotations

from pathlib import Path

import pytest

from va2pddl.cli import app
from va2pddl.dsl.parser import parse
from va2pddl.dsl.syntax import Add, Del, Not, Or, When
from va2pddl.model import build

GOOD = """
static { room(R). human(H). location(L). isLocated(L, R). locInRoom(L, R). }
dynamic {
  inRoom(R) : room(R).
  isNear(B) : human(B) | location(B).
}
action {
  name: moveTo(L, R).
  precondition: inRoom(R) & (isLocated(L, R) | locInRoom(L, R)) & not isNear(L).
  effect: isNear(L) & (¬isNear(L1) ← isNear(L1)).
}
"""


def test_paper_symbols_and_ascii_parse_to_the_same_model():
    ascii_text = GOOD.replace("¬", "-").replace("←", "<-")
    assert build(parse(GOOD)).domain == build(parse(ascii_text)).domain


def test_move_to_reads_as_the_paper_writes_it():
    (move,) = build(parse(GOOD)).domain.actions
    assert move.params == ("L", "R") and move.cost == 1
    assert isinstance(move.effects[0], Add)
    when = move.effects[1]
    assert isinstance(when, When) and isinstance(when.effects[0], Del)
    assert [v.name for v in when.forall] == ["L1"]  # not a parameter: universally quantified
    pred = build(parse(GOOD)).domain.predicate("isNear")
    assert isinstance(pred.requirement, Or) and pred.params == ("B",)


def test_cost_and_minus_in_precondition_and_comments():
    text = GOOD.replace("name: moveTo(L, R).", "name: moveTo(L, R). cost: 7. % seven").replace(
        "not isNear(L)", "-isNear(L)"
    )
    (move,) = build(parse(text)).domain.actions
    assert move.cost == 7
    assert any(isinstance(c, Not) for c in move.precondition.items)  # -atom == not atom


def test_domain_and_problem_in_one_file_collect_objects_from_everywhere():
    text = (
        GOOD
        + "action { name: open(D). effect: st(D, opened). }".replace(
            "action", "dynamic { st(D, V) : room(D) & room(V). } action"
        )
        + "init { room(k). inRoom(k). } goal { st(k, opened). }"
    )
    task = build(parse(text))
    assert set(task.objects) == {"k", "opened"}


def _write(tmp_path: Path, text: str | bytes, name: str = "bad.va") -> Path:
    p = tmp_path / name
    p.write_bytes(text if isinstance(text, bytes) else text.encode())
    return p


DOMAIN_HEAD = "static { room(R). door(D). }\ndynamic { robAt(R) : room(R). }\n"

BAD = {
    # name: (text, line, column, words the message must contain)
    "syntax": ("static { room(R) }", 1, 18, ["syntax error", "expected '.'"]),
    "undeclared": (
        DOMAIN_HEAD + "action { name: go(R). effect: at(R). }",
        3,
        31,
        ["undeclared predicate at"],
    ),
    "arity": (
        DOMAIN_HEAD + "action { name: go(R). effect: robAt(R, R). }",
        3,
        31,
        ["robAt takes 1 argument, got 2"],
    ),
    "declared twice": ("static { room(R). room(A). }", 1, 19, ["already declared as static"]),
    "static and dynamic": (
        "static { room(R). }\ndynamic { room(R) : room(R). }",
        2,
        11,
        ["already declared as static"],
    ),
    "static in effect": (
        DOMAIN_HEAD + "action { name: go(R). effect: room(R). }",
        3,
        31,
        ["room is static", "expected a dynamic predicate"],
    ),
    "not in effect": (
        DOMAIN_HEAD + "action { name: go(R). effect: not robAt(R). }",
        3,
        31,
        ["'not' is default negation"],
    ),
    "unbound effect variable": (
        DOMAIN_HEAD + "action { name: go(R). effect: robAt(X). }",
        3,
        37,
        ["variable X", "bound nowhere"],
    ),
    "unbound in conditional effect": (
        DOMAIN_HEAD + "action { name: go(R). effect: (robAt(X) <- room(R)). }",
        3,
        38,
        ["variable X", "bound nowhere"],
    ),
    "variable in init": (
        DOMAIN_HEAD + "init { room(X). } goal { robAt(r). }",
        3,
        13,
        ["variable X in a fact of init"],
    ),
    "variable in goal": (
        DOMAIN_HEAD + "init { room(r). } goal { robAt(Y). }",
        3,
        32,
        ["variable Y in the goal"],
    ),
    "case clash": ("static { room(R). Room(R). }", 1, 19, ["syntax error"]),
    "case clash predicates": (
        "static { isCard(R). iscard(R). }",
        1,
        21,
        ["predicate iscard and isCard", "does not tell case apart"],
    ),
    "case clash constants": (
        DOMAIN_HEAD + "init { room(room1). room(rooM1). } goal { robAt(room1). }",
        3,
        26,
        ["constant rooM1 and room1"],
    ),
    "unrestricted parameter": (
        "static { room(R). door(D). }\ndynamic { at(R, D) : room(R) | door(D). }",
        2,
        17,
        ["parameter D of at is not restricted", "room(R)"],
    ),
    "empty": ("   \n% nothing here\n", 1, 1, ["the file is empty"]),
    "not text": (b"\x00\x01\x02binary", 1, 1, ["not a text file"]),
    "not utf-8": (b"static { r\xff(R). }", 1, 1, ["not a UTF-8 text file"]),
    "goal with or": (
        DOMAIN_HEAD + "init { room(r). } goal { robAt(r) | robAt(s). }",
        3,
        26,
        ["'|' is not allowed"],
    ),
    "fractional cost": (
        DOMAIN_HEAD + "action { name: go(R). cost: 1.5. effect: robAt(R). }",
        3,
        29,
        ["whole number"],
    ),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_names_its_position_and_exits_2(name, tmp_path, runner):
    text, line, column, words = BAD[name]
    path = _write(tmp_path, text)
    outdir = tmp_path / "out"
    result = runner.invoke(app, ["compile", str(path), "-o", str(outdir)])
    assert result.exit_code == 2, result.output
    message = result.stderr
    assert f"{path}:{line}:{column}: " in message, message
    for w in words:
        assert w in message, message
    assert "Traceback" not in result.output + message
    assert not outdir.exists()  # no half-written output


def test_error_shows_the_offending_line_with_a_caret(tmp_path, runner):
    path = _write(tmp_path, "static {\n  room(R)\n}\n")
    result = runner.invoke(app, ["compile", str(path), "-o", str(tmp_path / "o")])
    lines = result.stderr.splitlines()
    assert lines[0].startswith(f"error: {path}:3:1: syntax error")
    assert lines[1].strip() == "}" and lines[2].strip() == "^"


def test_missing_file_is_a_clear_error(tmp_path, runner):
    result = runner.invoke(app, ["compile", str(tmp_path / "nope.va")])
    assert result.exit_code == 2 and "cannot read" in result.stderr

"""parse(text, source) -> Spec: the lark grammar, its transformer, and readable syntax errors."""

from __future__ import annotations

import hashlib
import os
import sys
from functools import lru_cache
from importlib.resources import files
from pathlib import Path

import lark
from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from ..errors import Source, Span, Va2pddlError, read_source
from .syntax import (
    ActionDecl,
    Add,
    And,
    Atom,
    Const,
    DefaultNegatedEffect,
    Del,
    DynamicDecl,
    Formula,
    Not,
    Or,
    Spec,
    StaticDecl,
    Var,
    When,
)

# How the terminals of the grammar read in an "expected ..." message.
_READABLE = {
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "LPAR": "'('",
    "RPAR": "')'",
    "COMMA": "','",
    "DOT": "'.'",
    "COLON": "':'",
    "AMPERSAND": "'&'",
    "VBAR": "'|'",
    "VAR": "a variable",
    "NAME": "a name",
    "DIGITNAME": "a constant",
    "NUMBER": "a number",
    "NEG": "'-'",
    "NOT": "'not'",
    "ARROW": "'<-'",
    "STATIC": "'static'",
    "DYNAMIC": "'dynamic'",
    "ACTION": "'action'",
    "INIT": "'init'",
    "GOAL": "'goal'",
    "NOVIRTUAL": "'novirtual'",
    "$END": "end of file",
}


@lru_cache(maxsize=1)
def _parser() -> Lark:
    grammar = files("va2pddl.dsl").joinpath("grammar.lark").read_text(encoding="utf-8")
    # lark keeps the built LALR tables in a cache file (building them costs 0.1 s of every
    # start); the file is unpickled, so it lives in a folder of the user's own (mode 0700),
    # not in the shared temporary folder
    return Lark(
        grammar,
        parser="lalr",
        lexer="contextual",
        propagate_positions=True,
        cache=_cache_file(grammar),
    )


def _cache_file(grammar: str) -> str | bool:
    """A private cache file for the grammar's tables, or False (no cache) where the user's
    cache folder cannot be made private."""
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "va2pddl"
    try:
        base.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = base.stat()
        if st.st_uid != os.getuid() or st.st_mode & 0o077:
            return False
    except OSError:
        return False
    key = hashlib.sha256(f"{lark.__version__}|{sys.version}|{grammar}".encode()).hexdigest()
    return str(base / f"grammar-{key[:16]}.lark")


def parse(text: str, source: str = "<string>") -> Spec:
    """Parse DSL text into a Spec. Raises Va2pddlError at the offending position."""
    src = Source(source, text)
    if not "".join(line.split("%", 1)[0] for line in text.splitlines()).strip():
        raise Va2pddlError(
            "the file is empty: expected 'static', 'dynamic', 'action', 'init' or 'goal' blocks",
            Span(src, 1, 1),
        )
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as e:
        raise _syntax_error(e, src) from None
    return _ToSpec(src).transform(tree)


def parse_file(path: str | Path) -> Spec:
    src = read_source(path)
    return parse(src.text, src.name)


def _syntax_error(e: UnexpectedInput, src: Source) -> Va2pddlError:
    line, column = max(e.line, 1), max(e.column, 1)
    if isinstance(e, UnexpectedCharacters):
        what = f"unexpected character {_text_char(src, line, column)!r}"
        expected = set(e.allowed)
    elif isinstance(e, UnexpectedEOF):
        what, expected = "unexpected end of file", set(e.expected)
        lines = src.text.splitlines() or [""]
        line, column = len(lines), len(lines[-1]) + 1
    elif isinstance(e, UnexpectedToken):
        what = (
            "unexpected end of file" if e.token.type == "$END" else f"unexpected {e.token.value!r}"
        )
        expected = set(e.accepts or e.expected)
        if e.token.type == "$END":
            lines = src.text.splitlines() or [""]
            line, column = len(lines), len(lines[-1]) + 1
    else:  # pragma: no cover - lark has no other kinds today
        what, expected = "syntax error", set()
    names = sorted({_READABLE.get(t, _literal(t)) for t in expected})
    tail = f"; expected {', '.join(names)}" if names else ""
    return Va2pddlError(f"syntax error: {what}{tail}", Span(src, line, column))


def _text_char(src: Source, line: int, column: int) -> str:
    text = src.line(line)
    return text[column - 1] if 0 < column <= len(text) else "?"


def _literal(terminal: str) -> str:
    try:
        pattern = _parser().get_terminal(terminal).pattern
    except KeyError:
        return terminal
    return f"'{pattern.value}'" if pattern.type == "str" else terminal.lower()


def _span(src: Source, tok: Token) -> Span:
    return Span(src, tok.line or 1, tok.column or 1)


@v_args(inline=True)
class _ToSpec(Transformer):
    """One method a grammar rule: builds the syntax tree of syntax.py."""

    def __init__(self, src: Source):
        super().__init__()
        self.src = src

    # terms and atoms
    def var(self, tok: Token) -> Var:
        return Var(str(tok), _span(self.src, tok))

    def const(self, tok: Token) -> Const:
        return Const(str(tok), _span(self.src, tok))

    def atom(self, name: Token, *args: Var | Const | None) -> Atom:
        return Atom(str(name), tuple(a for a in args if a is not None), _span(self.src, name))

    # formulas
    def not_literal(self, tok: Token, atom: Atom) -> Not:
        return Not(atom, _span(self.src, tok))

    neg_literal = not_literal  # under the closed world, `-atom` in a formula is `not atom`

    def conj(self, *items: Formula) -> And:
        return And(tuple(items))

    def disj(self, *items: Formula) -> Or:
        return Or(tuple(items))

    # effects
    def add_effect(self, atom: Atom) -> Add:
        return Add(atom)

    def del_effect(self, _tok: Token, atom: Atom) -> Del:
        return Del(atom)

    def not_effect(self, tok: Token, atom: Atom) -> DefaultNegatedEffect:
        return DefaultNegatedEffect(atom, _span(self.src, tok))

    def effects(self, *items):
        return tuple(items)

    def when_effect(self, effects, arrow: Token, condition: Formula) -> When:
        return When(tuple(effects), condition, (), _span(self.src, arrow))

    # blocks
    def static_block(self, _kw, *heads: Atom) -> Spec:
        return Spec(statics=tuple(StaticDecl(h) for h in heads))

    def dynamic_decl(self, novirtual, head: Atom, requirement: Formula) -> DynamicDecl:
        return DynamicDecl(head, requirement, virtual=novirtual is None)

    def dynamic_block(self, _kw, *decls: DynamicDecl) -> Spec:
        return Spec(dynamics=tuple(decls))

    def cost(self, tok: Token):
        return (float(tok), _span(self.src, tok))

    def precondition(self, formula: Formula) -> Formula:
        return formula

    def effect(self, effects):
        return effects

    def action_decl(self, head: Atom, cost, precondition, effects) -> ActionDecl:
        value, span = cost if cost is not None else (None, None)
        pre = precondition if precondition is not None else And(())
        return ActionDecl(head, value, span, pre, tuple(effects))

    def action_block(self, _kw, *decls: ActionDecl) -> Spec:
        return Spec(actions=tuple(decls))

    def init_block(self, _kw, *facts: Atom) -> Spec:
        return Spec(init=tuple(facts))

    def goal_block(self, kw: Token, formula: Formula) -> Spec:
        return Spec(goals=((formula, _span(self.src, kw)),))

    def start(self, *blocks: Spec) -> Spec:
        spec = Spec()
        for b in blocks:
            spec = spec.merge(b)
        return spec

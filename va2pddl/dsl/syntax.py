"""Syntax tree of the DSL (paper Section 3). Every node carries its span."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import Span


@dataclass(frozen=True)
class Var:
    """A variable: starts with an upper-case letter or `_`."""

    name: str
    span: Span | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class Const:
    """A constant (an object): starts with a lower-case letter or a digit."""

    name: str
    span: Span | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return self.name


Term = Var | Const


@dataclass(frozen=True)
class Atom:
    """`pred(t1, ..., tn)`."""

    pred: str
    args: tuple[Term, ...] = ()
    span: Span | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return f"{self.pred}({','.join(str(a) for a in self.args)})"

    def variables(self) -> tuple[Var, ...]:
        return tuple(a for a in self.args if isinstance(a, Var))

    @property
    def is_ground(self) -> bool:
        return not self.variables()


@dataclass(frozen=True)
class Not:
    """`not atom`: default negation, false in the closed-world state (also `-atom` in a formula)."""

    atom: Atom
    span: Span | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return f"not {self.atom}"


@dataclass(frozen=True)
class And:
    items: tuple[Formula, ...]

    def __str__(self) -> str:
        return " & ".join(_paren(i) for i in self.items)


@dataclass(frozen=True)
class Or:
    items: tuple[Formula, ...]

    def __str__(self) -> str:
        return " | ".join(_paren(i) for i in self.items)


Formula = Atom | Not | And | Or


def _paren(f: Formula) -> str:
    return f"({f})" if isinstance(f, (And, Or)) else str(f)


@dataclass(frozen=True)
class Add:
    """Effect `atom`: the atom becomes true."""

    atom: Atom

    def __str__(self) -> str:
        return str(self.atom)


@dataclass(frozen=True)
class Del:
    """Effect `-atom` or `¬atom`: classical negation, the atom becomes false."""

    atom: Atom

    def __str__(self) -> str:
        return f"-{self.atom}"


@dataclass(frozen=True)
class When:
    """Conditional effect `(effects <- condition)`; `forall` holds its own variables."""

    effects: tuple[Add | Del, ...]
    condition: Formula
    forall: tuple[Var, ...] = ()
    span: Span | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return f"({' & '.join(str(e) for e in self.effects)} <- {self.condition})"


Effect = Add | Del | When


@dataclass(frozen=True)
class DefaultNegatedEffect:
    """`not atom` written in an effect: parsed so that it can be reported, never modelled."""

    atom: Atom
    span: Span | None = field(default=None, compare=False, repr=False)


# Declarations and blocks, as written.


@dataclass(frozen=True)
class StaticDecl:
    head: Atom


@dataclass(frozen=True)
class DynamicDecl:
    head: Atom
    requirement: Formula
    virtual: bool = True  # False when written `novirtual head : requirement.`


@dataclass(frozen=True)
class ActionDecl:
    head: Atom
    cost: float | None
    cost_span: Span | None
    precondition: Formula
    effects: tuple[Effect | DefaultNegatedEffect, ...]


@dataclass(frozen=True)
class Spec:
    """Everything that one or more DSL files declare, in file order."""

    statics: tuple[StaticDecl, ...] = ()
    dynamics: tuple[DynamicDecl, ...] = ()
    actions: tuple[ActionDecl, ...] = ()
    init: tuple[Atom, ...] = ()
    goals: tuple[tuple[Formula, Span], ...] = ()

    def merge(self, other: Spec) -> Spec:
        return Spec(
            self.statics + other.statics,
            self.dynamics + other.dynamics,
            self.actions + other.actions,
            self.init + other.init,
            self.goals + other.goals,
        )


TRUE = And(())


def atom_of(lit: Atom | Not) -> Atom:
    """The atom of a literal: `at(b,r)` of both `at(b,r)` and `not at(b,r)`."""
    return lit.atom if isinstance(lit, Not) else lit


def atoms_of(f: Formula) -> tuple[tuple[Atom, bool], ...]:
    """All atoms of a formula with their polarity (True = positive)."""
    if isinstance(f, Atom):
        return ((f, True),)
    if isinstance(f, Not):
        return ((f.atom, False),)
    return tuple(x for item in f.items for x in atoms_of(item))


def conjuncts(f: Formula) -> tuple[Formula, ...]:
    """The top-level conjuncts of a formula."""
    if isinstance(f, And):
        return tuple(c for item in f.items for c in conjuncts(item))
    return (f,)


def dnf(f: Formula) -> tuple[tuple[Atom | Not, ...], ...]:
    """Disjunctive normal form: a tuple of conjunctions of literals."""
    if isinstance(f, (Atom, Not)):
        return ((f,),)
    if isinstance(f, Or):
        return tuple(c for item in f.items for c in dnf(item))
    result: tuple[tuple[Atom | Not, ...], ...] = ((),)
    for item in f.items:
        result = tuple(a + b for a in result for b in dnf(item))
    return result

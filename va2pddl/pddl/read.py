"""read_pddl(domain, problem) -> Task: a PDDL task, read with UP's PDDLReader, as a model.

PDDL does not declare what the DSL declares by hand (paper Sec. 3), so it is found:
static predicates are those in no action's effects and not in the goal, the rest are
dynamic, and a dynamic
predicate's requirement R comes from its parameters' types, or where a parameter is untyped
from the unary static predicates that every action using that argument requires
(`infer.requirement`).

The model has one type and no equality or quantifiers, so the task is rewritten, in order:
 1. A type T that does not hold every object becomes a static unary predicate T, true of
    T's objects (subtypes' included). A parameter or variable `?x - T` gets `T(?x)` as a
    precondition (or condition). The universal type gets no predicate.
 2. `(= a b)` becomes the static predicate `va_equal`, true of `(o, o)` for every object.
 3. `forall` and `exists` in a precondition or goal become the conjunction or disjunction
    over the objects of the variable's type; `forall` in an effect stays.
 4. `a -> b` becomes `not a | b`, and negation is pushed down to the atoms.
 5. Inside an expanded quantifier, a ground static atom becomes its truth in the initial
    state, and `and`/`or` drop the constants (ADL miconic stays small).
UP lower-cases every name; names are given back in the case the file writes them.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from unified_planning.io import PDDLReader
from unified_planning.model import FNode
from unified_planning.model import Problem as UPProblem
from unified_planning.model.metrics import MinimizeActionCosts

from ..dsl.syntax import (
    Add,
    And,
    Atom,
    Const,
    Del,
    Effect,
    Formula,
    Not,
    Or,
    Term,
    Var,
    When,
    conjuncts,
)
from ..errors import Source, Span, Va2pddlError, read_source
from ..model import Action, Domain, Predicate, Problem, Task
from .build import environment
from .files import uncommented
from .infer import EQUAL, Kinds, relations, requirement
from .normalize import normalize, up_name
from .sexp import ATOM, Unbalanced

#: the numeric fluent of PDDL's action costs, the one number va2pddl reads
TOTAL_COST = "total-cost"

#: PDDL features outside classical planning, refused at their keyword
UNSUPPORTED = {
    ":durative-action": "durative actions are not supported",
    ":derived": "derived predicates are not supported",
    ":process": "processes are not supported",
    ":event": "events are not supported",
    ":constraints": "constraints are not supported",
    ":method": "HTN methods are not supported",
    ":task": "HTN tasks are not supported",
}
_TOKEN = re.compile(r";[^\n]*|[?:]?[A-Za-z][^\s();]*")
_TITLES = ("domain", "problem", ":domain")


@dataclass
class _Names:
    """The spelling and first position of each name in the files (UP lower-cases them)."""

    written: dict[str, str]
    spans: dict[str, Span]

    @classmethod
    def of(cls, *sources: Source) -> _Names:
        names = cls({}, {})
        for src in sources:
            previous = ""
            for token, span in _tokens(src):
                key = up_name(token).lower()
                # The domain's and problem's own names are no names of the task.
                if key not in names.written and previous not in _TITLES:
                    names.written[key] = token.lstrip("?")
                    names.spans[key] = span
                previous = key
        return names

    def __call__(self, up_name: str) -> str:
        return self.written.get(up_name, up_name)

    def var(self, up_name: str) -> str:
        """A parameter or variable, written `?name`."""
        return self.written.get("?" + up_name, up_name)

    def span(self, up_name: str) -> Span | None:
        return self.spans.get(up_name)


def read_pddl(domain: str | Path, problem: str | Path | None = None) -> Task:
    """Read a PDDL domain (and problem) into a Task. Raises Va2pddlError at a position."""
    dsrc = read_source(domain)
    psrc = read_source(problem) if problem is not None else None
    sources = (dsrc,) if psrc is None else (dsrc, psrc)
    for src in sources:
        _refuse_unsupported(src)
    try:
        dtext, ptext = normalize(dsrc.text, psrc.text if psrc is not None else None)
    except Unbalanced as e:
        src = dsrc if e.which == "domain" or psrc is None else psrc
        raise Va2pddlError(f"PDDL syntax error: {e}", Span.at(src, e.offset)) from None
    up_domain = _parse(dsrc, dtext)
    up_task = _parse(dsrc, dtext, psrc, ptext) if psrc is not None else up_domain
    names = _Names.of(*sources)
    return _Converter(up_task, names, dsrc, psrc).task(
        constants=tuple(o.name for o in up_domain.all_objects)
    )


def _tokens(src: Source) -> Iterator[tuple[str, Span]]:
    """The names and keywords of a PDDL text with their positions, comments skipped."""
    for line_no, line in enumerate(src.text.splitlines(), 1):
        for m in _TOKEN.finditer(line):
            if m.group().startswith(";"):
                break
            yield m.group(), Span(src, line_no, m.start() + 1)


def _refuse_unsupported(src: Source) -> None:
    for token, span in _tokens(src):
        why = UNSUPPORTED.get(token.lower())
        if why is not None:
            raise Va2pddlError(
                f"{why}: va2pddl explains classical tasks (STRIPS with typing, negative "
                f"and disjunctive preconditions, conditional effects, forall, equality, "
                f"constants and action costs)",
                span,
            )


def _parse(
    domain: Source, dtext: str, problem: Source | None = None, ptext: str | None = None
) -> UPProblem:
    """UP's PDDLReader on the normalized texts; a parse error is reported in the file it
    belongs to (normalize keeps the lines)."""
    reader = PDDLReader(environment())
    try:
        if problem is None or ptext is None:
            return reader.parse_problem_string(dtext)
        return reader.parse_problem_string(dtext, ptext)
    except Exception as e:  # the reader raises pyparsing, UP and plain Python errors alike
        src = domain if problem is None else problem
        line, column = getattr(e, "lineno", None), getattr(e, "col", None)
        message = getattr(e, "msg", None) or str(e) or type(e).__name__
        where = re.search(r"From line: (\d+), col (\d+)", message)
        if (line is None or column is None) and where is not None:
            line, column = int(where.group(1)), int(where.group(2))
            src = domain  # UP reports a name it does not know in the domain
        elif (line is None or column is None) and (at := _AT.search(message)) is not None:
            line, column = int(at.group(1)), int(at.group(2))  # in the text it parsed
            message = _readable(message[: at.start()])
            span = Span(src, line, column)  # an expression UP cannot take, not the syntax
            raise Va2pddlError(f"cannot read this PDDL: {message}", span) from None
        if line is None or column is None:
            span = _twice(message, domain, src) or Span(src, 1, 1)
            raise Va2pddlError(f"cannot read this PDDL: {message}", span) from None
        raise Va2pddlError(f"PDDL syntax error: {message}", Span(src, line, column)) from None


#: where UP's reader says an expression it cannot take is: "Error from line: 4, col 6 to
#: ...", "... found at line: 4, col 6 to ...", "..., from line: 4, col: 6 to ..."
_AT = re.compile(r"[\s.,]*(?:Error from|found at|from) line: (\d+), col:? (\d+)")


def _twice(message: str, domain: Source, src: Source) -> Span | None:
    """For UP's "Name X already defined!", where no place is given: the second declaration
    of X in the file parsed, or its first where the domain (another file) has X already."""
    named = re.match(r"Name (\S+) already defined", message)
    if named is None:
        return None
    name = named.group(1).lower()

    def places(of: Source) -> list[int]:
        text = uncommented(of.text)
        return [m.start() for m in ATOM.finditer(text) if up_name(m.group()).lower() == name]

    here = places(src)
    k = 0 if src is not domain and places(domain) else 1
    return Span.at(src, here[k]) if len(here) > k else None


def _readable(message: str) -> str:
    """UP's message without the exception's repr around it: `UPTypeError("The expression
    'at(r1, b)' is not well-formed")` is `The expression 'at(r1, b)' is not well-formed`."""
    inner = re.fullmatch(r"\w+(?:Error|Exception)\((['\"])(.*)\1\)", message.strip(), re.S)
    return inner.group(2) if inner else message.strip()


class _Converter:
    """One UP problem to one model Task, applying the rewrites of the module docstring."""

    def __init__(self, up: UPProblem, names: _Names, dsrc: Source, psrc: Source | None):
        self.up, self.names, self.dsrc, self.psrc = up, names, dsrc, psrc
        self.objects = [o.name for o in up.all_objects]
        self.type_preds: dict[str, str] = {}  # UP type name -> predicate name
        self.used_equality = False
        # Rewrite 5: inside an expanded quantifier, a ground static atom is replaced by its
        # truth in the initial state, so that `forall` over many objects stays small.
        extract = environment().free_vars_extractor
        self.statics = {f.name for f in up.fluents} - {
            e.fluent.fluent().name for a in up.actions for e in getattr(a, "effects", ())
        }
        # a goal predicate is dynamic (see `task`): never folded to its initial truth
        self.statics -= {x.fluent().name for g in up.goals for x in extract.get(g)}
        self._expanding = 0
        self.init_facts: set[Atom] = set()
        if psrc is not None:
            self.init_facts = {
                self._atom(f, {}) for f, v in up.explicit_initial_values.items() if v.is_true()
            }
        self.cost_functions = self._cost_functions()
        self.values = self._values()
        self._check_numeric()
        self._type_predicates()

    # -- the task ---------------------------------------------------------------------

    def task(self, constants: tuple[str, ...]) -> Task:
        actions = tuple(self._action(a) for a in self.up.actions)
        changed = {atom.pred for a in actions for atom, _ in a.literal_effects()}
        # A goal predicate is never static for the method: when no action changes it (its
        # only add effect removed), a false goal atom is itself the cause, a lack of action.
        goal = self._goal() if self.psrc is not None else ()
        changed |= {(g.atom if isinstance(g, Not) else g).pred for g in goal}
        fluents = [f for f in self.up.fluents if f.type.is_bool_type()]
        statics = [
            Predicate(self.names(f.name), f.arity, True, span=self.names.span(f.name))
            for f in fluents
            if self.names(f.name) not in changed
        ]
        unary = {p.name for p in statics if p.arity == 1} | set(self.type_preds.values())
        static_names = {p.name for p in statics}
        init = self._init() if self.psrc is not None else None
        every = [self.names(o) for o in self.objects]
        seen = [*(init or ()), *(g.atom if isinstance(g, Not) else g for g in goal)]
        taken = {self.names(f.name) for f in fluents} | set(self.type_preds.values())
        kind = Kinds(actions, seen, every, taken) if init is not None else None
        dynamics = []
        for f in fluents:
            name = self.names(f.name)
            if name not in changed:
                continue
            params = tuple(self.names.var(p.name) for p in f.signature)
            declared = tuple(
                self._type_atom(p.type, Var(v)) or _is_typed(p.type)
                for p, v in zip(f.signature, params, strict=True)
            )
            req, inferred = requirement(name, params, declared, actions, unary)
            if kind is not None and init is not None:
                req, inferred = kind.narrow(name, params, req, inferred)
                related = relations(name, params, actions, static_names, init)
                req = And((*conjuncts(req), *related)) if related else req
            dynamics.append(
                Predicate(
                    name,
                    f.arity,
                    False,
                    params,
                    req,
                    span=self.names.span(f.name),
                    inferred=inferred,
                )
            )
        extra = [Predicate(t, 1, True, ("x",), is_type=True) for t in self.type_preds.values()]
        if self.used_equality:
            extra.append(Predicate(EQUAL, 2, True, ("x", "y")))
        extra += kind.predicates() if kind is not None else []
        domain = Domain(
            tuple(statics + dynamics + extra),
            actions,
            tuple(self.names(c) for c in constants),
            from_pddl=True,
        )
        if self.psrc is None:
            return Task(domain)
        constant_set = set(constants)
        objects = tuple(self.names(o) for o in self.objects if o not in constant_set)
        values = tuple(self.values.items())
        assert init is not None and kind is not None
        return Task(domain, Problem(objects, (*init, *kind.facts()), goal, values))

    def _init(self) -> tuple[Atom, ...]:
        facts: dict[Atom, None] = {}
        for fluent, value in self.up.explicit_initial_values.items():
            if value.is_true():
                facts[self._atom(fluent, {})] = None
        for o in self.up.all_objects:
            t = o.type
            while t is not None:
                if t.name in self.type_preds:
                    facts[Atom(self.type_preds[t.name], (Const(self.names(o.name)),))] = None
                t = t.father
        if self.used_equality:
            for o in self.objects:
                c = Const(self.names(o))
                facts[Atom(EQUAL, (c, c))] = None
        return tuple(facts)

    def _goal(self) -> tuple[Atom | Not, ...]:
        goal = And(tuple(self._formula(g, {}) for g in self.up.goals))
        literals = []
        for item in _flatten(goal):
            if not isinstance(item, (Atom, Not)):
                raise Va2pddlError(
                    "the goal must be a conjunction of literals; a disjunction is not supported",
                    self._span(self.psrc, ":goal"),
                )
            literals.append(item)
        return tuple(dict.fromkeys(literals))

    # -- actions ----------------------------------------------------------------------

    def _action(self, a) -> Action:
        span = self.names.span(a.name)
        if not hasattr(a, "preconditions"):
            raise Va2pddlError(f"action {self.names(a.name)} is not instantaneous", span)
        params = tuple(self.names.var(p.name) for p in a.parameters)
        scope: dict[str, Term] = {p.name: Var(v) for p, v in zip(a.parameters, params, strict=True)}
        typed = [self._type_atom(p.type, scope[p.name]) for p in a.parameters]
        pre = [self._formula(c, scope) for c in a.preconditions]
        cost, cost_term = self._cost(a, scope)
        effects: list[Effect] = [
            self._effect(e, scope, a.name)
            for e in a.effects
            if e.fluent.fluent().name != TOTAL_COST  # a cost, read by _cost
        ]
        return Action(
            self.names(a.name),
            params,
            And(tuple(c for f in [*typed, *pre] if f is not None for c in conjuncts(f))),
            tuple(effects),
            cost,
            span=span,
            cost_term=cost_term,
        )

    def _effect(self, e, scope: dict[str, Term], action: str) -> Effect:
        if not e.is_assignment() or not e.value.is_bool_constant():
            raise Va2pddlError(
                f"action {self.names(action)}: only Boolean effects are supported, not {e}",
                self.names.span(action),
            )
        inner = dict(scope)
        forall = tuple(Var(self.names.var(v.name)) for v in e.forall)
        inner.update({v.name: fv for v, fv in zip(e.forall, forall, strict=True)})
        atom = self._atom(e.fluent, inner)
        simple: Add | Del = Add(atom) if e.value.is_true() else Del(atom)
        typed = tuple(self._type_atom(v.type, inner[v.name]) for v in e.forall)
        guards = tuple(t for t in typed if t is not None)
        if e.condition.is_true() and not forall:
            return simple
        condition = self._formula(e.condition, inner)
        return When((simple,), And(guards + (condition,)) if guards else condition, forall)

    def _cost_expression(self, a) -> FNode | None:
        """The cost of action `a` as UP read it, or None when the task has no costs."""
        metrics = [m for m in self.up.quality_metrics if isinstance(m, MinimizeActionCosts)]
        if metrics:
            return metrics[0].get_action_cost(a)
        if any(f.name == TOTAL_COST for f in self.up.fluents):
            # Costs without `(:metric minimize (total-cost))`: UP keeps the fluent, so the
            # cost is read off the action's `(increase (total-cost) n)`.
            increase = (e.value for e in a.effects if e.fluent.fluent().name == TOTAL_COST)
            return next(increase, None) or environment().expression_manager.Int(0)
        return None

    def _cost_functions(self) -> set[str]:
        """The numeric functions that action costs read: `(increase (total-cost) (f ?a))`,
        as the action-costs requirement of the competitions since 2008 writes them."""
        found = set()
        for a in self.up.actions:
            cost = self._cost_expression(a) if hasattr(a, "preconditions") else None
            if cost is not None and cost.is_fluent_exp():
                found.add(cost.fluent().name)
        changed = {e.fluent.fluent().name for a in self.up.actions for e in a.effects}
        return found - changed

    def _values(self) -> dict[Atom, int]:
        """The values of the cost functions in the initial state: whole numbers of at least 0."""
        values = {}
        for fluent, value in self.up.explicit_initial_values.items():
            if fluent.fluent().name not in self.cost_functions:
                continue
            number = value.constant_value() if value.is_constant() else None
            if number is None or number < 0 or int(number) != number:
                raise Va2pddlError(
                    f"{fluent}: an action cost must be a whole number of at least 0, not {value}",
                    self._span(self.psrc, self.names(fluent.fluent().name)),
                )
            values[self._atom(fluent, {})] = int(number)
        return values

    def _cost(self, a, scope: dict[str, Term]) -> tuple[int, Atom | None]:
        """The action's cost and cost term: a constant, or the cost function's term with
        the largest value it takes as the cost (C of the virtual actions is the largest
        ground cost)."""
        cost = self._cost_expression(a)
        if cost is None:
            return 1, None  # no action costs: every step counts one, as plan length
        if cost.is_fluent_exp() and cost.fluent().name in self.cost_functions:
            term = self._atom(cost, scope)
            mine = [v for f, v in self.values.items() if f.pred == term.pred]
            return max(mine, default=1), term
        if not cost.is_int_constant() or cost.constant_value() < 0:
            raise Va2pddlError(
                f"action {self.names(a.name)}: its cost must be a whole number of at least "
                f"0 or a static numeric function, not {cost}",
                self.names.span(a.name),
            )
        return int(cost.constant_value()), None

    # -- formulas ---------------------------------------------------------------------

    def _formula(self, node: FNode, scope: dict[str, Term], positive: bool = True) -> Formula:
        """A condition as a model formula in negation normal form (rewrites 2 to 4)."""
        if node.is_fluent_exp():
            atom = self._atom(node, scope)
            if self._expanding and atom.is_ground and node.fluent().name in self.statics:
                return TRUE if (atom in self.init_facts) == positive else FALSE
            return atom if positive else Not(atom)
        if node.is_equals():
            self.used_equality = True
            left, right = (self._term(x, scope) for x in node.args)
            eq = Atom(EQUAL, (left, right))
            return eq if positive else Not(eq)
        if node.is_not():
            return self._formula(node.arg(0), scope, not positive)
        if node.is_bool_constant():
            return TRUE if node.is_true() == positive else FALSE
        if node.is_implies():
            a, b = node.args
            return self._junction(False, [(a, not positive), (b, positive)], scope, positive)
        if node.is_and() or node.is_or():
            return self._junction(
                node.is_and(), [(x, positive) for x in node.args], scope, positive
            )
        if node.is_forall() or node.is_exists():
            return self._quantifier(node, scope, positive)
        raise Va2pddlError(f"this condition is not supported: {node}", self._span(self.dsrc, ""))

    def _junction(self, conj: bool, items, scope, positive: bool) -> Formula:
        """`and`/`or` of (node, polarity) items; negated, `and` and `or` swap (De Morgan)."""
        parts = tuple(self._formula(n, scope, pol) for n, pol in items)
        return _and(parts) if conj == positive else _or(parts)

    def _quantifier(self, node: FNode, scope: dict[str, Term], positive: bool) -> Formula:
        """Rewrite 3: the quantifier expanded over the objects of each variable's type."""
        if self.psrc is None:
            raise Va2pddlError(
                "a forall or exists in a condition needs the problem's objects: give the "
                "problem file too",
                self._span(self.dsrc, "forall" if node.is_forall() else "exists"),
            )
        bindings: list[dict[str, Term]] = [dict(scope)]
        for v in node.variables():
            objs = [Const(self.names(o.name)) for o in self.up.objects(v.type)]
            bindings = [{**b, v.name: o} for b in bindings for o in objs]
        self._expanding += 1
        parts = tuple(self._formula(node.arg(0), b, positive) for b in bindings)
        self._expanding -= 1
        return _and(parts) if node.is_forall() == positive else _or(parts)

    def _atom(self, node: FNode, scope: dict[str, Term]) -> Atom:
        name = self.names(node.fluent().name)
        return Atom(name, tuple(self._term(x, scope) for x in node.args))

    def _term(self, node: FNode, scope: dict[str, Term]) -> Term:
        if node.is_parameter_exp():
            return scope[node.parameter().name]
        if node.is_variable_exp():
            return scope[node.variable().name]
        if node.is_object_exp():
            return Const(self.names(node.object().name))
        raise Va2pddlError(f"this term is not supported: {node}", self._span(self.dsrc, ""))

    # -- types and numbers ------------------------------------------------------------

    def _type_predicates(self) -> None:
        """Rewrite 1: a predicate for each type that does not hold every object."""
        everything = len(self.objects)
        taken = {f.name for f in self.up.fluents}
        for t in self.up.user_types:
            if len(list(self.up.objects(t))) == everything and self.psrc is not None:
                continue
            if t.father is None and self.psrc is None:
                continue  # `object`, or the one type of a domain read on its own
            name = self.names(t.name)
            self.type_preds[t.name] = name if t.name not in taken else f"is-{name}"

    def _type_atom(self, t, term: Term) -> Atom | None:
        pred = self.type_preds.get(t.name) if t is not None and t.is_user_type() else None
        return Atom(pred, (term,)) if pred is not None else None

    def _read_fluents(self) -> set[str]:
        """The fluents that a precondition, an effect or the goal reads or writes."""
        from unified_planning.model.walkers import FreeVarsExtractor

        get = FreeVarsExtractor().get
        exprs = list(self.up.goals)
        for a in self.up.actions:
            exprs += getattr(a, "preconditions", [])
            for e in getattr(a, "effects", []):
                exprs += [e.fluent, e.value, e.condition]
        return {f.fluent().name for x in exprs for f in get(x)}

    def _check_numeric(self) -> None:
        """A numeric function is read only as a static action cost; one that nothing reads
        (the cost of an action a flaw removed) is left out."""
        used = self._read_fluents()
        for f in self.up.fluents:
            if f.type.is_bool_type() or f.name not in used:
                continue
            if f.name not in (TOTAL_COST, *self.cost_functions):
                raise Va2pddlError(
                    f"numeric fluent {self.names(f.name)} is not supported; only (total-cost) "
                    f"for action costs is",
                    self.names.span(f.name),
                )

    def _span(self, src: Source | None, keyword: str) -> Span | None:
        if src is None:
            return None
        key = keyword.lower()
        for line_no, line in enumerate(src.text.splitlines(), 1):
            col = line.lower().find(key)
            if col >= 0:
                return Span(src, line_no, col + 1)
        return Span(src, 1, 1)


TRUE, FALSE = And(()), Or(())


def _is_typed(t) -> bool:
    """A declared type other than `object`: it narrows nothing only when it holds everything."""
    return t is not None and t.is_user_type() and t.name != "object"


def _and(parts: tuple[Formula, ...]) -> Formula:
    """A conjunction without `true` items; `false` if any item is `false`."""
    if FALSE in parts:
        return FALSE
    kept = tuple(p for p in parts if p != TRUE)
    return kept[0] if len(kept) == 1 else And(kept)


def _or(parts: tuple[Formula, ...]) -> Formula:
    """A disjunction without `false` items; `true` if any item is `true`."""
    if TRUE in parts:
        return TRUE
    kept = tuple(p for p in parts if p != FALSE)
    return kept[0] if len(kept) == 1 else Or(kept)


def _flatten(f: Formula) -> tuple[Formula, ...]:
    """The conjuncts of a formula, with `or` of one item opened."""
    if isinstance(f, And):
        return tuple(x for item in f.items for x in _flatten(item))
    if isinstance(f, Or) and len(f.items) == 1:
        return _flatten(f.items[0])
    return (f,)

"""normalize(domain, problem) -> the texts for UP's PDDLReader, for PDDL that Fast
Downward reads and UP's reader does not.

Each rewrite keeps every line where it was, so that a position in a message is still the
file's (a column can move on a line that a rewrite touched):
 1. A name with a character UP's reader does not take (`task-c0.5-s7`: Fast Downward takes
    any character but blanks, parentheses and `;`) gets `_` for it; `up_name` is the
    mapping, which the reader also uses to give back the name as written.
 2. `(:constants ...)` after `(:predicates ...)` (legal PDDL, as in bag-gripper) moves in
    front of it, joined onto that line.
 3. `(either t1 t2 ...)` as a type in a predicate's declaration becomes `object`: a wider
    signature changes nothing, since each action's parameters keep their own types.
 4. A name that the domain's actions use as a constant but that only the problem declares
    (tyreworld's `wrench`) becomes a domain constant of its type, and leaves the
    problem's objects.
 5. A type declared twice, once under `object` and once under another type (storage's
    `area`), keeps the narrower declaration.
 6. A parameter name given twice in a predicate's or function's declaration (a classic
    logistics domain's `(in ?obj ?obj)`, which UP's reader takes for one parameter)
    gets a suffix at its second place: `(in ?obj ?obj_2)`. A declaration's names bind
    nothing, so no other text changes.
 7. A problem's objects of type `object` or with no type, where the domain is typed and
    none of its arguments, constants or parameters is `object` (so UP's reader has no
    such type and fails with a bare `'object'`): the domain's `(:types ...)` declares
    `object` last, before its `)`.
"""

from __future__ import annotations

import re

from .sexp import ATOM, Node, blank, define_items, parse

_NAME_CHARS = re.compile(r"[^A-Za-z0-9_\-?:]")
_KEYWORDS = {
    "and", "or", "not", "imply", "forall", "exists", "when", "increase", "decrease",
    "assign", "scale-up", "scale-down", "either", "-", "=", "<", ">", "<=", ">=", "+", "*", "/",
}  # fmt: skip


def up_name(token: str) -> str:
    """The name UP's reader gets for a name of the file."""
    return _NAME_CHARS.sub("_", token)


def _insert_before(text: str, at: int, piece: str) -> str:
    """`piece` (on one line) inserted at offset `at`."""
    return text[:at] + " ".join(piece.split()) + " " + text[at:]


def _names(text: str) -> str:
    """Rewrite 1, name by name, keeping the length of each."""

    def one(m: re.Match) -> str:
        tok = m.group()
        name = tok.lstrip("?:")
        return up_name(tok) if name[:1].isalpha() else tok  # not numbers, `<=`, comments

    return ATOM.sub(one, text)


def _constants_first(domain: str) -> str:
    """Rewrite 2."""
    sections = define_items(domain)
    heads = [s.head for s in sections]
    if ":constants" not in heads or ":predicates" not in heads:
        return domain
    consts, preds = sections[heads.index(":constants")], sections[heads.index(":predicates")]
    if consts.start < preds.start:
        return domain
    piece = re.sub(r";[^\n]*", "", domain[consts.start : consts.end])  # it joins one line
    return _insert_before(blank(domain, consts.start, consts.end), preds.start, piece)


def _no_either_in_predicates(domain: str) -> str:
    """Rewrite 3, from the end of the text so that earlier offsets stay true."""
    sections = define_items(domain)
    preds = next((s for s in sections if s.head == ":predicates"), None)
    if preds is None:
        return domain
    eithers = [n for p in preds.items for n in p.items if n.head == "either"]
    for n in sorted(eithers, key=lambda n: -n.start):
        domain = domain[: n.start] + "object".ljust(n.end - n.start) + domain[n.end :]
    return domain


def _typed(items: list[Node]) -> list[tuple[Node, str]]:
    """A typed list `a b - t c` as (name node, type); `object` where none is given."""
    out = []
    for names, end in _groups(items):
        last = next((n for n in items if n.end == end), None)
        kind = last.text if last is not None and last not in names and last.text else "object"
        out += [(n, kind) for n in names]
    return out


def _blank_names(text: str, items: list[Node], drop: set[int]) -> str:
    """Blank the names of a typed list whose ids are in `drop`, and a group's type where
    all of its names go (from the end, so that earlier offsets stay true)."""
    for names, end in reversed(_groups(items)):
        gone = [n for n in names if id(n) in drop]
        if gone and len(gone) == len(names):
            text = blank(text, names[0].start, end)
        else:
            for n in reversed(gone):
                text = blank(text, n.start, n.end)
    return text


def _one_declaration_a_type(domain: str) -> str:
    """Rewrite 5: a type declared twice (storage: `area - object` and `area - surface`)
    keeps the declaration under a type other than `object`, the narrower one."""
    types = next((s for s in define_items(domain) if s.head == ":types"), None)
    if types is None:
        return domain
    typed = _typed(types.items[1:])
    parents: dict[str, list[tuple[Node, str]]] = {}
    for n, t in typed:
        parents.setdefault(n.text.lower(), []).append((n, t))
    drop = set()
    for decls in parents.values():
        narrower = [d for d in decls if d[1].lower() != "object"]
        if len(decls) > 1 and len(narrower) == 1:
            drop |= {id(n) for n, t in decls if t.lower() == "object"}
    return _blank_names(domain, types.items[1:], drop) if drop else domain


def _distinct_parameters(domain: str) -> str:
    """Rewrite 6, from the end of the text so that earlier offsets stay true."""
    renames: list[tuple[Node, str]] = []
    for s in define_items(domain):
        if s.head not in (":predicates", ":functions"):
            continue
        for decl in s.items[1:]:
            names = [n for n in decl.items[1:] if n.text.startswith("?")]
            taken = {n.text.lower() for n in names}
            seen: set[str] = set()
            for n in names:
                if n.text.lower() in seen:
                    k = 2
                    while f"{n.text}_{k}".lower() in taken:
                        k += 1
                    renames.append((n, f"{n.text}_{k}"))
                    taken.add(f"{n.text}_{k}".lower())
                seen.add(n.text.lower())
    for n, name in sorted(renames, key=lambda r: -r[0].start):
        domain = domain[: n.start] + name + domain[n.end :]
    return domain


def _constants_the_problem_declares(domain: str, problem: str) -> tuple[str, str]:
    """Rewrite 4."""
    sections = define_items(domain)
    psections = define_items(problem, "problem")
    objects = next((s for s in psections if s.head == ":objects"), None)
    if objects is None:
        return domain, problem
    declared = {n.text.lower() for s in sections if s.head == ":constants" for n in s.items[1:]}
    heads = {
        p.items[0].text.lower()
        for s in sections
        if s.head in (":predicates", ":functions")
        for p in s.items[1:]
        if p.items
    }
    used: set[str] = set()

    def walk(n: Node) -> None:
        if n.items and n.head in heads:
            used.update(a.text.lower() for a in n.items[1:] if a.text and a.text[0] != "?")
        for child in n.items:
            walk(child)

    for s in sections:
        if s.head == ":action":
            walk(s)
    typed = _typed(objects.items[1:])
    move = [(n, t) for n, t in typed if n.text.lower() in used - declared - _KEYWORDS]
    if not move:
        return domain, problem
    piece = "(:constants " + " ".join(f"{n.text} - {t}" for n, t in move) + ")"
    existing = next((s for s in sections if s.head == ":constants"), None)
    preds = next((s for s in sections if s.head == ":predicates"), None)
    if existing is not None:
        # first in the section, so that no untyped name of it takes their type
        at = existing.items[0].end
        inside = " " + " ".join(f"{n.text} - {t}" for n, t in move)
        domain = domain[:at] + inside + domain[at:]
    elif preds is not None:
        domain = _insert_before(domain, preds.start, piece)
    else:
        return domain, problem
    # take them out of the problem's objects, and a type whose names all left with them
    return domain, _blank_names(problem, objects.items[1:], {id(n) for n, _ in move})


def _needs_object(sections: list[Node]) -> bool:
    """UP's reader's own test of whether a domain has the type `object`: an argument of a
    predicate or function, a constant or an action's parameter that is `object` or has no
    type."""
    lists = [
        d.items[1:]
        for s in sections
        if s.head in (":predicates", ":functions")
        for d in s.items[1:]
    ]
    lists += [s.items[1:] for s in sections if s.head == ":constants"]
    for s in sections:
        if s.head == ":action":
            at = next((i for i, n in enumerate(s.items) if n.text.lower() == ":parameters"), None)
            if at is not None and at + 1 < len(s.items):
                lists.append(s.items[at + 1].items)
    return any(t.lower() == "object" for items in lists for _n, t in _typed(items))


def _object_type_declared(domain: str, problem: str) -> tuple[str, str]:
    """Rewrite 7: a problem's object of type `object`, or with no type, in a typed domain
    where UP's reader then knows no type `object` (a KeyError, where Fast Downward takes
    it): the domain's `(:types ...)` declares `object` last."""
    sections = define_items(domain)
    types = next((s for s in sections if s.head == ":types"), None)
    objects = next((s for s in define_items(problem, "problem") if s.head == ":objects"), None)
    if types is None or objects is None or _needs_object(sections):
        return domain, problem
    if any(n.text.lower() == "object" for n, _t in _typed(types.items[1:])):
        return domain, problem
    if not any(t.lower() == "object" for _n, t in _typed(objects.items[1:])):
        return domain, problem
    # last, as a group of its own or in the untyped last group: first, it would take the
    # first group's parent (`object truck - vehicle`), and UP's reader would drop it
    at = types.end - 1
    return domain[:at] + " object" + domain[at:], problem


def _groups(items: list[Node]) -> list[tuple[list[Node], int]]:
    """A typed list as its groups: the names of one type, and where the group ends."""
    out: list[tuple[list[Node], int]] = []
    names: list[Node] = []
    i = 0
    while i < len(items):
        if items[i].text == "-" and i + 1 < len(items):
            out.append((names, items[i + 1].end))
            names, i = [], i + 2
            continue
        names.append(items[i])
        i += 1
    if names:
        out.append((names, names[-1].end))
    return out


def normalize(domain: str, problem: str | None) -> tuple[str, str | None]:
    """The domain and problem texts with rewrites 1 to 7 applied. Raises Unbalanced."""
    parse(domain, "domain")
    if problem is not None:
        parse(problem, "problem")
    domain = _one_declaration_a_type(_no_either_in_predicates(_constants_first(_names(domain))))
    domain = _distinct_parameters(domain)
    if problem is None:
        return domain, None
    return _object_type_declared(*_constants_the_problem_declares(domain, _names(problem)))

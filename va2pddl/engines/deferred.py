"""ConfigSpace and networkx loaded when first used, not when UP is imported (issue 12).

UP's `unified_planning/engines/engine.py` imports `ConfigurationSpace` from ConfigSpace for
one default method, `Engine.get_configuration_space`, which returns an empty space for
engine tuning. ConfigSpace imports scipy.stats: about 1 s of each planning command's
start-up (`python -X importtime -m va2pddl explain ...`), for a class va2pddl never uses.
UP's model and plans import networkx (0.17 s) for the causal graph of a problem and for
partial-order plans, which va2pddl never asks for either; their only use of it at import
is the name `networkx.DiGraph` in two annotations.

`defer()` enters each of them in `sys.modules` as a module whose names that UP reads at
import (`ConfigurationSpace`, `DiGraph`) are stand-ins: calling one, checking an instance
against it, or reading any other name of the module loads the real package and answers
from it. Once UP's modules have bound a stand-in, `settle()` takes it out of `sys.modules`
again (engines/solve.py and sas.py call it after their UP imports, before any engine
plugin is loaded), so that every later import of the package or of one of its submodules
is the real package's own; only UP's own binding stays the stand-in. UP is not changed.
The CLI and its worker processes (`bench`'s, `serve`'s) call `defer()` first thing; the
Python API does not, so a program that imports va2pddl keeps the packages it would have had.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import threading
import types
from typing import Any

NAME = "ConfigSpace"
ENGINE = "unified_planning.engines.engine"  # the UP module that imports it
NETWORKX = "networkx"
#: each deferred package: the UP modules that bind it at import (one of them loaded
#: already: not deferred), and the names they read from it then
DEFERRED: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    NAME: ((ENGINE,), ("ConfigurationSpace",)),
    NETWORKX: (
        (
            "unified_planning.model.problem",
            "unified_planning.plans.sequential_plan",
            "unified_planning.plans.partial_order_plan",
        ),
        ("DiGraph",),
    ),
}
_lock = threading.Lock()


def defer() -> bool:
    """Enter the deferred packages, each unless it is loaded (or a UP module that binds it
    is), or is not installed. True where one was entered."""
    return any([_defer(name) for name in DEFERRED])


def _defer(name: str) -> bool:
    binders, names = DEFERRED[name]
    if name in sys.modules or any(b in sys.modules for b in binders):
        return False
    spec = importlib.util.find_spec(name)
    if spec is None or spec.submodule_search_locations is None:
        return False
    module = _Deferred(name)
    # a package's path, so that `from ConfigSpace import ConfigurationSpace` finds the
    # name without asking __getattr__ (which would load the package) whether it is one
    module.__path__ = list(spec.submodule_search_locations)
    module.__file__ = spec.origin
    for attribute in names:
        setattr(module, attribute, _standin(name, attribute))
    sys.modules[name] = module
    return True


def settle() -> None:
    """Take each stand-in out of sys.modules once UP's engines are in, and with them the
    modules that bind it (one that binds it later gets the real package): from here on
    `import ConfigSpace` (or `import ConfigSpace.api`) is the real import. A submodule
    imported through the stand-in would run without the package's __init__."""
    with _lock:
        if ENGINE not in sys.modules:
            return
        for name in DEFERRED:
            if _standing(name):
                del sys.modules[name]


def loaded(name: str = NAME) -> bool:
    """Whether the real package `name` is loaded."""
    module = sys.modules.get(name)
    return module is not None and not isinstance(module, _Deferred)


def real(name: str = NAME) -> types.ModuleType:
    """The real package `name`, loaded now where it is not yet (by one thread; the others
    wait on the import's own lock)."""
    with _lock:
        if _standing(name):
            del sys.modules[name]
    return importlib.import_module(name)


def _standing(name: str) -> bool:
    return isinstance(sys.modules.get(name), _Deferred)


class _Deferred(types.ModuleType):
    """A package before its first use: any name but the stand-ins (`__version__` too) is
    read from the real one. `__file__` and `__path__` are its own (see defer), so
    `inspect`, which asks every module in sys.modules for `__file__` (UP's engine factory
    calls `inspect.stack()` when it starts), does not load it."""

    def __getattr__(self, name: str) -> Any:
        return getattr(real(self.__name__), name)


class _Standin(type):
    """The metaclass of a stand-in class: checks are the real class's."""

    _package: str
    _attribute: str

    def _real(cls) -> type:
        return getattr(real(cls._package), cls._attribute)

    def __instancecheck__(cls, obj: object) -> bool:
        return isinstance(obj, cls._real())

    def __subclasscheck__(cls, sub: type) -> bool:
        return issubclass(sub, cls._real())


def _standin(package: str, attribute: str) -> type:
    """A stand-in for the class `attribute` of `package`: made, it is the real one's."""

    def __new__(cls: Any, *args: Any, **kwargs: Any) -> Any:
        return cls._real()(*args, **kwargs)

    doc = f"{package}'s {attribute}, loaded when first made."
    fields = {"_package": package, "_attribute": attribute, "__new__": __new__, "__doc__": doc}
    return _Standin(attribute, (), fields)

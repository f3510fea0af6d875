"""ConfigSpace loaded when first used, not when UP's engines are imported (issue 12).

UP's `unified_planning/engines/engine.py` imports `ConfigurationSpace` from ConfigSpace for
one default method, `Engine.get_configuration_space`, which returns an empty space for
engine tuning. ConfigSpace imports scipy.stats: about 1 s of each planning command's
start-up (`python -X importtime -m va2pddl explain ...`), for a class va2pddl never uses.

`defer()` enters `ConfigSpace` in `sys.modules` as a module whose `ConfigurationSpace` is
a stand-in: calling it, checking an instance against it, or reading any other name of the
module loads the real package and answers from it. Once UP's engine module has bound the
stand-in, `settle()` takes it out of `sys.modules` again (engines/solve.py and sas.py call
it after their UP imports, before any engine plugin is loaded), so that every later import
of ConfigSpace or of one of its submodules is the real package's own; only UP's
`engine.ConfigurationSpace` stays the stand-in. UP is not changed. The CLI and its worker
processes (`bench`'s, `serve`'s) call `defer()` first thing; the Python API does not, so a
program that imports va2pddl keeps the ConfigSpace it would have had.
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
_lock = threading.Lock()


def defer() -> bool:
    """Enter the deferred ConfigSpace, unless it is loaded (or UP's engines are), or is
    not installed. True where it was entered."""
    if NAME in sys.modules or ENGINE in sys.modules:
        return False
    spec = importlib.util.find_spec(NAME)
    if spec is None or spec.submodule_search_locations is None:
        return False
    module = _Deferred(NAME)
    # a package's path, so that `from ConfigSpace import ConfigurationSpace` finds the
    # name without asking __getattr__ (which would load the package) whether it is one
    module.__path__ = list(spec.submodule_search_locations)
    module.__file__ = spec.origin
    setattr(module, "ConfigurationSpace", ConfigurationSpace)  # noqa: B010 (no such field)
    sys.modules[NAME] = module
    return True


def settle() -> None:
    """Take the stand-in out of sys.modules once UP's engine module has bound it: from
    here on `import ConfigSpace` (or `import ConfigSpace.api`) is the real import. A
    submodule imported through the stand-in would run without the package's __init__."""
    with _lock:
        if ENGINE in sys.modules and isinstance(sys.modules.get(NAME), _Deferred):
            del sys.modules[NAME]


def loaded() -> bool:
    """Whether the real ConfigSpace is loaded."""
    module = sys.modules.get(NAME)
    return module is not None and not isinstance(module, _Deferred)


def real() -> types.ModuleType:
    """The real ConfigSpace, loaded now where it is not yet (by one thread; the others
    wait on the import's own lock)."""
    with _lock:
        if isinstance(sys.modules.get(NAME), _Deferred):
            del sys.modules[NAME]
    return importlib.import_module(NAME)


class _Deferred(types.ModuleType):
    """ConfigSpace before its first use: any name of the package but ConfigurationSpace
    (`__version__` too) is read from the real one. `__file__` and `__path__` are its own
    (see defer), so `inspect`, which asks every module in sys.modules for `__file__` (UP's
    engine factory calls `inspect.stack()` when it starts), does not load it."""

    def __getattr__(self, name: str) -> Any:
        return getattr(real(), name)


class _Standin(type):
    def __instancecheck__(cls, obj: object) -> bool:
        return isinstance(obj, real().ConfigurationSpace)

    def __subclasscheck__(cls, sub: type) -> bool:
        return issubclass(sub, real().ConfigurationSpace)


class ConfigurationSpace(metaclass=_Standin):
    """ConfigSpace's ConfigurationSpace, loaded when first made."""

    def __new__(cls, *args: Any, **kwargs: Any) -> Any:
        return real().ConfigurationSpace(*args, **kwargs)

"""ConfigSpace loaded when first used, not when UP's engines are imported (issue 12).

UP's `unified_planning/engines/engine.py` imports `ConfigurationSpace` from ConfigSpace for
one default method, `Engine.get_configuration_space`, which returns an empty space for
engine tuning. ConfigSpace imports scipy.stats: about 1 s of each planning command's
start-up (`python -X importtime -m va2pddl explain ...`), for a class va2pddl never uses.

`defer()` enters `ConfigSpace` in `sys.modules` as a module whose `ConfigurationSpace` is
a stand-in: calling it, checking an instance against it, or reading any other name of the
module loads the real package and answers from it. UP is not changed; it finds the name
it imports. The CLI and its worker processes (`bench`'s, `serve`'s) call `defer()` first
thing; the Python API does not, so a program that imports va2pddl keeps the ConfigSpace it
would have had.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import types
from typing import Any

NAME = "ConfigSpace"


def defer() -> bool:
    """Enter the deferred ConfigSpace, unless it is loaded (or UP's engines are), or is
    not installed. True where it was entered."""
    if NAME in sys.modules or "unified_planning.engines.engine" in sys.modules:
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


def loaded() -> bool:
    """Whether the real ConfigSpace is loaded."""
    return NAME in sys.modules and not isinstance(sys.modules[NAME], _Deferred)


def real() -> types.ModuleType:
    """The real ConfigSpace, loaded now where it is not yet."""
    module = sys.modules.get(NAME)
    if isinstance(module, _Deferred):
        del sys.modules[NAME]
        module = importlib.import_module(NAME)
    return module if module is not None else importlib.import_module(NAME)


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

"""Lazy re-exports for package ``__init__``s: a name is imported from its module on first use.

A package re-exports its main names without importing its heavy modules (MuJoCo, Pinocchio,
viser) up front, so importing a light module of the package (``motion.world.actuation``, numpy
only) stays light. Usage, at the end of a package ``__init__``::

    __getattr__, __dir__ = lazy_exports(globals(), {"KickWorld": ".kick_world", ...})

with the same names imported under ``if TYPE_CHECKING:`` for type checkers.

One trap is closed here: when an exported name equals a submodule's name (``robot.pinocchio_model``
the function, in ``robot/pinocchio_model.py``), Python's import system binds the submodule onto
the package once anyone imports it, hiding the function. The package's module class therefore
keeps the exported object when the import system binds a submodule of the same name.
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Mapping
from typing import Any


class _LazyPackage(types.ModuleType):
    _k2p_exports: Mapping[str, str] = {}

    def __setattr__(self, name: str, value: Any) -> None:
        if (
            isinstance(value, types.ModuleType)
            and name in self._k2p_exports
            and value.__name__ == f"{self.__name__}.{name}"
        ):
            value = getattr(value, name)  # the export, not the submodule of the same name
        super().__setattr__(name, value)


def lazy_exports(
    namespace: dict[str, Any], exports: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """Module ``__getattr__`` and ``__dir__`` resolving ``exports`` (name -> relative module)."""
    package = namespace["__name__"]
    module = sys.modules[package]
    module.__class__ = _LazyPackage
    assert isinstance(module, _LazyPackage)  # for the type checker: the class was just set
    module._k2p_exports = dict(exports)

    def __getattr__(name: str) -> Any:
        source = exports.get(name)
        if source is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(source, package), name)
        namespace[name] = value  # later lookups find it without this function
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__

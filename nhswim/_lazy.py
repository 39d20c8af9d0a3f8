"""Lazy re-exports of a package's names (PEP 562).

A package lists where each of its public names lives and gets the
module-level ``__getattr__`` and ``__dir__`` that import a name's module on
first access only, so that importing the package stays light.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, MutableMapping
from typing import Any


def lazy_exports(
    package: str,
    exports: Mapping[str, str],
    namespace: MutableMapping[str, Any],
    *,
    dir_globals: bool = False,
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of a package with lazily imported names.

    Parameters
    ----------
    package : str
        The package's ``__name__`` (named in the ``AttributeError``).
    exports : mapping of str to str
        ``name -> module`` that defines it.
    namespace : mutable mapping
        The package's ``globals()``: an imported name is kept there, so that
        it is imported once, and ``__dir__`` reads ``__all__`` from it.
    dir_globals : bool
        ``__dir__`` lists the names in ``namespace`` besides ``__all__``.

    Returns
    -------
    __getattr__, __dir__
        The package's module-level functions.
    """

    def __getattr__(name: str) -> Any:
        """Import a re-exported name on first access."""
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name]), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        names = set(namespace["__all__"])
        if dir_globals:
            names |= set(namespace)
        return sorted(names)

    for f in (__getattr__, __dir__):
        f.__module__ = package
        f.__qualname__ = f.__name__
    return __getattr__, __dir__

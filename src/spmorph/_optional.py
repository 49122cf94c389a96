"""Lazy imports of optional dependencies with an actionable message."""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType

from .errors import MissingDependencyError

__all__ = ["require", "check_available", "available"]


def _missing(module: str, extra: str, purpose: str) -> MissingDependencyError:
    why = f" for {purpose}" if purpose else ""
    return MissingDependencyError(
        f"{module} is needed{why} but is not installed; install it with: pip install \"spmorph[{extra}]\""
    )


def require(module: str, extra: str, *, purpose: str = "") -> ModuleType:
    """Import ``module`` or raise :class:`MissingDependencyError` naming the extra.

    Examples
    --------
    >>> np = require("numpy", "core")
    >>> np.__name__
    'numpy'
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise _missing(module, extra, purpose) from exc


def available(module: str) -> bool:
    """Whether ``module`` can be imported, without importing it (only its parent packages).

    Examples
    --------
    >>> available("numpy"), available("no_such_module_here")
    (True, False)
    """
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def check_available(module: str, extra: str, *, purpose: str = "") -> None:
    """Raise :func:`require`'s error now if ``module`` is not installed, without importing it.

    For checking every extra a command needs before it starts any work.
    """
    if not available(module):
        raise _missing(module, extra, purpose)

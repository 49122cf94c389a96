"""Tests of what needs an optional extra skip, with the install line, where the extra is not installed.

The core install (``pip install -e .``: numpy, scipy and the few core dependencies) runs the whole suite
with these skips; the full install (``.[test]``) runs everything.
"""

from __future__ import annotations

import contextlib
import importlib.util
from collections.abc import Iterator

import pytest

from spmorph.errors import MissingDependencyError

#: what a method of spmorph.laplacian needs beyond the core install: (module, extra)
METHOD_EXTRAS = {"tufted": ("robust_laplacian", "pointcloud")}
#: what a command needs beyond the core install, by its first word: (module, extra) pairs; the commands
#: check these before any work (spmorph.cli)
COMMAND_EXTRAS = {
    "render": (("pyvista", "viz"),),
    "batch": (("distributed", "batch"), ("pyarrow", "batch")),
    "study": (("matplotlib", "viz"), ("pyvista", "viz")),
}


def require(module: str, extra: str) -> None:
    """Skip the calling test unless ``module`` (of the extra ``extra``) is installed."""
    if importlib.util.find_spec(module) is None:
        pytest.skip(f"{module} is not installed (pip install -e '.[{extra}]')")


def require_method(method: str) -> None:
    """Skip the calling test unless the extra of ``spmorph.laplacian``'s ``method`` is installed."""
    if method in METHOD_EXTRAS:
        require(*METHOD_EXTRAS[method])


def require_command(command: str) -> None:
    """Skip the calling test unless the extra of ``spmorph COMMAND`` is installed."""
    for module, extra in COMMAND_EXTRAS.get(command.split()[0].split("-")[0], ()):
        require(module, extra)


@contextlib.contextmanager
def missing_extra_skips() -> Iterator[None]:
    """A :class:`MissingDependencyError` raised in the block skips the test with its install line."""
    try:
        yield
    except MissingDependencyError as exc:
        pytest.skip(str(exc))

"""The public namespace says what it offers: ``__all__`` is the truth, nothing else leaks.

A package's ``dir()`` holds what its ``__init__`` binds: the names it
re-exports, its imported submodules, and whatever helpers it imports for
itself.  The last kind is what a user should never see (``spmorph.np``,
``spmorph.operators.TriMesh``), so every public name of a public package
must be in its ``__all__`` or be one of its own submodules.
"""

from __future__ import annotations

import importlib
import pkgutil
import types

import pytest

import spmorph

#: ``from __future__ import annotations`` binds the name ``annotations`` (a ``__future__._Feature``) in
#: the module that writes it; it cannot be imported under another name, so it is the one exemption.
EXEMPT = {"annotations"}


def _public_modules() -> list[str]:
    names = ["spmorph"]
    for info in pkgutil.walk_packages(spmorph.__path__, prefix="spmorph."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return sorted(names)


MODULES = _public_modules()
PACKAGES = [name for name in MODULES if hasattr(importlib.import_module(name), "__path__")]


def test_the_walk_finds_the_subpackages():
    assert {"spmorph", "spmorph.geometry", "spmorph.io", "spmorph.operators", "spmorph.operators.fem",
            "spmorph.spectral", "spmorph.descriptors", "spmorph.viz", "spmorph.cli"} <= set(PACKAGES)


@pytest.mark.parametrize("name", PACKAGES)
def test_every_public_name_of_a_package_is_exported_or_a_submodule(name):
    package = importlib.import_module(name)
    exported = set(package.__all__)
    leaked = []
    for attr in dir(package):
        if attr.startswith("_") or attr in exported or attr in EXEMPT:
            continue
        value = getattr(package, attr)
        if isinstance(value, types.ModuleType) and value.__name__ == f"{name}.{attr}":
            continue  # a submodule, bound by importing it
        leaked.append(attr)
    assert not leaked, (
        f"{name} shows {leaked} in dir() but not in __all__; import them as _name or export them"
    )


def _command_module(name: str) -> bool:
    """Whether ``name`` is the module of a ``spmorph COMMAND``.

    Its interface is the protocol of ``spmorph.cli.COMMANDS`` (``HELP``,
    ``register``, ``run``), not names for import, so it needs no ``__all__``.
    """
    from spmorph.cli import COMMANDS

    return name in {command.__name__ for command in COMMANDS}


@pytest.mark.parametrize("name", MODULES)
def test_all_names_only_what_exists(name):
    module = importlib.import_module(name)
    if _command_module(name) and not hasattr(module, "__all__"):
        return
    assert hasattr(module, "__all__"), f"{name} has no __all__"
    missing = [n for n in module.__all__ if not hasattr(module, n)]
    assert not missing, f"{name}.__all__ lists {missing}, which it does not define"
    assert len(set(module.__all__)) == len(module.__all__), f"{name}.__all__ repeats a name"


def test_version_is_a_string_not_the_metadata_function():
    assert isinstance(spmorph.__version__, str) and spmorph.__version__
    assert not hasattr(spmorph, "version")  # importlib.metadata.version used to leak here


#: the plain modules that ``spmorph`` itself exports as namespaces (``spmorph.errors.X``,
#: ``spmorph.datasets.X``, ``spmorph.shapes.X``): tab completion there should show what they offer,
#: not their imports
TOP_LEVEL_MODULES = [
    "errors",
    "datasets",
    "shapes",
]


@pytest.mark.parametrize("attr", TOP_LEVEL_MODULES)
def test_a_module_exported_by_spmorph_shows_only_its_all(attr):
    module = getattr(spmorph, attr)
    assert isinstance(module, types.ModuleType) and not hasattr(module, "__path__")
    leaked = [name for name in dir(module)
              if not name.startswith("_") and name not in module.__all__ and name not in EXEMPT]
    assert not leaked, f"spmorph.{attr} shows {leaked} in dir() but not in __all__"


def test_every_plain_module_spmorph_exports_is_checked():
    exported = {name for name in spmorph.__all__
                if isinstance(getattr(spmorph, name), types.ModuleType)
                and not hasattr(getattr(spmorph, name), "__path__")}
    assert exported == set(TOP_LEVEL_MODULES)

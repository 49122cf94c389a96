"""Every public callable documents its parameters and what it returns (numpydoc sections).

The public callables are the functions, classes and their public methods that a public module lists in
``__all__`` and defines itself.  numpydoc's validator checks that each parameter of the signature is in
the Parameters section (PR01) and that a callable returning something has a Returns section (RT01);
array shapes are part of the types written there.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pkgutil

import pytest

import spmorph

validate = pytest.importorskip(
    "numpydoc.validate", reason="numpydoc is not installed (pip install -e '.[test]')"
)

def _modules() -> list[str]:
    names = []
    for info in pkgutil.walk_packages(spmorph.__path__, prefix="spmorph."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue
        names.append(info.name)
    return names


def _callables() -> list[str]:
    found = []
    for name in _modules():
        module = importlib.import_module(name)
        for attr in getattr(module, "__all__", ()):
            obj = getattr(module, attr)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)) or obj.__module__ != name:
                continue
            found.append(f"{name}.{attr}")
            if inspect.isclass(obj):
                for member, value in vars(obj).items():
                    if not member.startswith("_") and (inspect.isfunction(value)
                                                        or isinstance(value, classmethod | staticmethod)):
                        found.append(f"{name}.{attr}.{member}")
    return found


CALLABLES = _callables()


def test_the_walk_finds_the_api():
    assert "spmorph.geometry.measures.face_areas" in CALLABLES and "spmorph.errors.check_integer" in CALLABLES
    assert len(CALLABLES) > 150


def _object(qualname: str) -> object:
    module, _, rest = qualname.partition(".")
    parts = qualname.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for part in parts[i:]:
            obj = getattr(obj, part)
        return obj
    raise ImportError(qualname)


@pytest.mark.parametrize("qualname", CALLABLES)
def test_parameters_and_returns_are_documented(qualname):
    obj = _object(qualname)
    errors = validate.validate(qualname)["errors"]
    missing = []
    # a dataclass is a record: its fields are documented as attributes, not as constructor parameters;
    # a class that inherits its constructor (an error subclass) or is a Protocol has none of its own
    own_constructor = not inspect.isclass(obj) or (
        "__init__" in vars(obj)
        and not dataclasses.is_dataclass(obj)
        and not getattr(obj, "_is_protocol", False)
    )
    if any(code == "PR01" for code, _ in errors) and own_constructor:
        missing.append(next(message for code, message in errors if code == "PR01"))
    if any(code == "RT01" for code, _ in errors) and not inspect.isclass(obj):
        missing.append("no Returns section")
    assert not missing, f"{qualname}: " + "; ".join(missing)

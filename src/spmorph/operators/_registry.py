"""The table of discretizations behind :func:`spmorph.laplacian`.

Each family module registers its builders with :func:`register_operator`; the
registry checks the method name, the geometry type and the option names, so
every builder receives only keywords it declared.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._typing import IntArray
from ..errors import OptionError, check_choice
from ..geometry import PointCloud, TriMesh

__all__ = ["OperatorInfo", "register_operator", "build", "registered", "option_names", "dirichlet_vertices"]


@dataclass(frozen=True)
class OperatorInfo:
    """One discretization: its method name, options, and the paper behind it.

    ``solvable`` is False for a method that only ever gives an apply-only
    operator (no symmetric stiffness and mass pair, so no spectrum).
    """

    method: str
    summary: str
    options: str
    reference: str
    solvable: bool = True


@dataclass(frozen=True)
class _Entry:
    info: OperatorInfo
    build: Callable[..., Any]
    geometry: tuple[type, ...]
    option_names: tuple[str, ...]


_REGISTRY: dict[str, _Entry] = {}


def register_operator(
    method: str,
    *,
    summary: str,
    reference: str,
    options: Mapping[str, str],
    geometry: tuple[type, ...] = (TriMesh,),
    solvable: bool = True,
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Register ``build(geometry, **options)`` as :func:`spmorph.laplacian`'s ``method``.

    ``options`` maps each keyword the builder accepts to a short description
    (``spmorph operators`` prints them); ``geometry`` lists the accepted types;
    ``solvable=False`` marks a method whose operators have ``apply`` only.
    """

    def decorate(fn: Callable[..., Any]) -> Callable[..., Any]:
        if method in _REGISTRY:
            raise ValueError(f"operator {method!r} is registered twice")
        listed = "; ".join(f"{k}: {v}" for k, v in options.items()) or "none"
        info = OperatorInfo(method, summary, listed, reference, solvable)
        _REGISTRY[method] = _Entry(info, fn, geometry, tuple(options))
        return fn

    return decorate


def registered() -> tuple[OperatorInfo, ...]:
    return tuple(e.info for e in _REGISTRY.values())


def option_names(method: str) -> tuple[str, ...]:
    """The keyword options ``method`` takes."""
    return _REGISTRY[check_choice("method", method, tuple(_REGISTRY))].option_names


def build(geometry: object, method: str, options: Mapping[str, object]) -> Any:
    entry = _REGISTRY[check_choice("method", method, tuple(_REGISTRY))]
    if not isinstance(geometry, entry.geometry):
        kinds = " or ".join(t.__name__ for t in entry.geometry)
        raise OptionError(f"method {method!r} needs a {kinds}; got {type(geometry).__name__}")
    unknown = sorted(set(options) - set(entry.option_names))
    if unknown:
        valid = ", ".join(repr(o) for o in entry.option_names) or "none"
        raise OptionError(f"method {method!r} does not take option(s) {', '.join(map(repr, unknown))}; its options are {valid}")
    return entry.build(geometry, **options)


def dirichlet_vertices(mesh: TriMesh | PointCloud, boundary: str) -> IntArray | None:
    """The boundary vertices to hold at zero for ``boundary="dirichlet"``; ``None`` for Neumann."""
    check_choice("boundary", boundary, ("neumann", "dirichlet"))
    if boundary == "neumann":
        return None
    if not isinstance(mesh, TriMesh) or mesh.n_faces == 0:
        raise OptionError("boundary='dirichlet' needs a triangle mesh with a boundary")
    d = np.unique(np.asarray(mesh.boundary_edges))
    if d.size == 0:
        raise OptionError("boundary='dirichlet' needs a mesh with a boundary; this one is closed")
    return d

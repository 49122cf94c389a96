"""Discrete Laplace–Beltrami operators: geometry in, :class:`LaplaceOperator` out.

``spmorph.laplacian(mesh, method=..., mass=..., ...)`` is the one entry point;
:func:`operators` lists every method with its reference.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .._typing import DegeneratePolicy
from ..errors import OptionError, check_choice
from ..geometry import TriMesh
from ._assembly import diagonal
from .base import LaplaceOperator
from .cotan import MASS_KINDS, cotan_operator_matrices
from .graph import kirchhoff_stiffness, tutte_mass

__all__ = ["LaplaceOperator", "OperatorInfo", "laplacian", "operators", "METHODS", "MASS_KINDS"]

Method = Literal["cotan", "kirchhoff", "tutte"]
Boundary = Literal["neumann", "dirichlet"]


@dataclass(frozen=True)
class OperatorInfo:
    """One discretization: its method name, options, and the paper behind it."""

    method: str
    summary: str
    options: str
    reference: str


_INFO: tuple[OperatorInfo, ...] = (
    OperatorInfo(
        "cotan",
        "cotangent stiffness with a choice of mass matrix",
        "mass=identity|barycentric|voronoi|mixed|fem|lumped, boundary, degenerate",
        "Pinkall & Polthier 1993 (stiffness); Meyer, Desbrun, Schröder & Barr 2002 (mixed area); "
        "Dyer, Zhang & Möller 2007 (sym-cot = identity, bary-cot = barycentric)",
    ),
    OperatorInfo(
        "kirchhoff",
        "combinatorial graph Laplacian D - A of the edge graph, M = I",
        "boundary",
        "Kirchhoff 1847; Dyer, Zhang & Möller 2007",
    ),
    OperatorInfo(
        "tutte",
        "graph Laplacian D - A with M = D, i.e. the Tutte Laplacian D^-1 (D - A)",
        "boundary",
        "Tutte 1963; Dyer, Zhang & Möller 2007",
    ),
)
METHODS: tuple[str, ...] = tuple(i.method for i in _INFO)


def operators() -> tuple[OperatorInfo, ...]:
    """Every operator spmorph builds, with its options and reference."""
    return _INFO


def laplacian(
    geometry: TriMesh,
    method: str = "cotan",
    *,
    mass: str | None = None,
    boundary: str = "neumann",
    degenerate: DegeneratePolicy = "raise",
) -> LaplaceOperator:
    """Build a discrete Laplace–Beltrami operator.

    Parameters
    ----------
    geometry : TriMesh
    method : str
        One of :data:`METHODS` (``spmorph operators`` lists them).
    mass : str, optional
        For ``cotan``: one of :data:`MASS_KINDS` (default ``"mixed"``).  The
        graph Laplacians fix their own mass (``I`` or ``D``), so giving one is an error.
    boundary : {"neumann", "dirichlet"}
        Neumann (natural) boundary, or zero Dirichlet values on the boundary
        vertices (the eigenproblem is then solved on the interior).
    degenerate : {"raise", "clamp", "mollify"}
        What to do with zero-area faces (see
        :func:`spmorph.operators.cotan.prepare_lengths` and
        :func:`spmorph.operators.cotan.face_terms`).

    Returns
    -------
    LaplaceOperator
        ``L, M = op``; ``op.apply(f)`` is ``Δf = −M⁻¹ L f``.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(3), "cotan", mass="mixed")
    >>> L, M = op
    >>> bool(abs(L.sum()) < 1e-9), round(op.total_mass, 2)   # rows sum to 0; area ≈ 4π (inscribed)
    (True, 12.51)
    """
    check_choice("method", method, METHODS)
    check_choice("boundary", boundary, ("neumann", "dirichlet"))
    if not isinstance(geometry, TriMesh):
        raise OptionError(f"method {method!r} needs a TriMesh; got {type(geometry).__name__}")
    mesh = geometry
    n, F = mesh.n_vertices, np.asarray(mesh.faces)
    if method == "cotan":
        mass = "mixed" if mass is None else mass
        check_choice("mass", mass, MASS_KINDS)
        L, M = cotan_operator_matrices(F, np.asarray(mesh.edge_lengths), n, mass, mesh.edge_topology, degenerate)  # type: ignore[arg-type]
        params: dict[str, object] = {"mass": mass, "boundary": boundary, "degenerate": degenerate}
    else:
        if mass is not None:
            raise OptionError(f"method {method!r} has a fixed mass matrix; mass= applies to 'cotan' only")
        edges = np.asarray(mesh.edges)
        L = kirchhoff_stiffness(edges, n, pattern=mesh.edge_topology.laplacian_pattern)
        M = tutte_mass(edges, n) if method == "tutte" else diagonal(np.ones(n))
        params = {"boundary": boundary}
    dirichlet = None
    if boundary == "dirichlet":
        dirichlet = np.unique(np.asarray(mesh.boundary_edges)) if mesh.n_faces else np.zeros(0, np.int64)
        if dirichlet.size == 0:
            raise OptionError("boundary='dirichlet' needs a mesh with a boundary; this one is closed")
    return LaplaceOperator(L, M, method, params, dirichlet=dirichlet)

"""Discrete Laplace–Beltrami operators: geometry in, :class:`LaplaceOperator` out.

``spmorph.laplacian(geometry, method=..., **options)`` is the one entry point;
:func:`operators` lists every method with its options and reference.  Each
family module registers its methods (see :mod:`spmorph.operators._registry`).
"""

from __future__ import annotations

from typing import Any

from ..geometry import PointCloud, TriMesh
from . import cotan, fem, graph, heat, pointcloud, robust, sharpening  # noqa: F401  (each registers its methods)
from ._registry import OperatorInfo, build, option_names, registered
from .base import LaplaceOperator
from .cotan import MASS_KINDS

__all__ = ["LaplaceOperator", "OperatorInfo", "laplacian", "operators", "option_names", "METHODS", "SOLVABLE_METHODS", "MASS_KINDS"]

#: Every method name :func:`laplacian` accepts, in the order ``spmorph operators`` lists them.
METHODS: tuple[str, ...] = tuple(i.method for i in registered())
#: The methods whose operators have a spectrum (a stiffness and a mass matrix), for commands that solve.
SOLVABLE_METHODS: tuple[str, ...] = tuple(i.method for i in registered() if i.solvable)


def operators() -> tuple[OperatorInfo, ...]:
    """Every operator spmorph builds, with its options and reference."""
    return registered()


def laplacian(geometry: TriMesh | PointCloud, /, method: str = "cotan", **options: Any) -> Any:
    """Build a discrete Laplace–Beltrami operator.

    Parameters
    ----------
    geometry : TriMesh or PointCloud
        What the method accepts (``spmorph operators`` says); positional, so
        that ``geometry=`` stays free for an option (``fem`` has one).
    method : str
        One of :data:`METHODS`.
    **options
        Keyword options of the method; an option it does not take is an
        :class:`~spmorph.errors.OptionError` listing those it does.  For
        ``cotan``: ``mass`` (one of :data:`MASS_KINDS`, default ``"mixed"``),
        ``boundary`` (``"neumann"`` or ``"dirichlet"``: zero values on the
        boundary vertices, the eigenproblem then solved on the interior) and
        ``degenerate`` (``"raise"``, ``"clamp"`` or ``"mollify"``, see
        :func:`spmorph.operators.cotan.prepare_lengths`).  The graph
        Laplacians ``kirchhoff`` and ``tutte`` fix their own mass (``I`` or
        ``D``) and take ``boundary`` only.  ``heat`` and ``heat-voronoi``
        take ``h``, ``cutoff`` and ``distance`` (:mod:`spmorph.operators.heat`);
        ``burago`` and ``belkin-niyogi`` take ``rho`` or ``t``, ``dimension``
        and ``measure`` (:mod:`spmorph.operators.pointcloud`); the
        sharpening variants are in :mod:`spmorph.operators.sharpening`;
        ``fem`` takes ``order`` (1, 2, 3), ``geometry`` (``"curved"`` or
        ``"flat"``), ``project`` and ``boundary`` (:mod:`spmorph.operators.fem`).

    Returns
    -------
    LaplaceOperator
        ``L, M = op``; ``op.apply(f)`` is ``Δf = −M⁻¹ L f``.  Methods whose
        operator is not symmetric return an object with ``apply`` only.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(3), "cotan", mass="mixed")
    >>> L, M = op
    >>> bool(abs(L.sum()) < 1e-9), round(op.total_mass, 2)   # rows sum to 0; area ≈ 4π (inscribed)
    (True, 12.51)
    """
    return build(geometry, method, options)

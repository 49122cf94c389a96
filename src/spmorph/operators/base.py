"""The :class:`LaplaceOperator` every symmetric discretization returns, and the protocol all operators follow."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray, IntArray
from ..errors import ArrayShapeError

__all__ = ["LaplaceOperator", "DiscreteLaplacian"]


def _csr(name: str, A: sp.sparray | sp.spmatrix, n: int | None = None) -> sp.csr_array:
    # a CSR input already known to be canonical (as the assemblies mark theirs) skips another pass over its indices
    canonical = isinstance(A, sp.csr_array | sp.csr_matrix) and A.dtype == np.float64 and A.has_canonical_format
    A = sp.csr_array(A, dtype=np.float64)
    if A.shape[0] != A.shape[1] or (n is not None and A.shape[0] != n):
        raise ArrayShapeError(f"{name} must be square ({n} x {n}); got {A.shape}")
    if canonical:  # the same index arrays
        A.has_canonical_format = True
    A.sum_duplicates()
    A.sort_indices()
    return A


@runtime_checkable
class DiscreteLaplacian(Protocol):
    """What every operator :func:`spmorph.laplacian` returns offers, with or without a spectrum.

    :class:`LaplaceOperator` (a stiffness and a mass matrix) and
    :class:`~spmorph.operators.sharpening.ApplyOnlyOperator` (``apply``
    only) both follow it; code that only applies an operator (colour
    sharpening, smoothing) takes a ``DiscreteLaplacian``.
    """

    @property
    def name(self) -> str:
        """The method name it was built with."""
        ...

    @property
    def parameters(self) -> Mapping[str, object]:
        """The options it was built with."""
        ...

    @property
    def n(self) -> int:
        """Number of vertices or points."""
        ...

    def apply(self, f: FloatArray) -> FloatArray:
        """``Δf`` for ``f`` of shape ``(n,)`` or ``(n, k)`` (analytic sign: negative at a maximum)."""
        ...


@dataclass(frozen=True, eq=False)
class LaplaceOperator:
    """A discrete Laplace–Beltrami operator as a stiffness and a mass matrix.

    Parameters
    ----------
    stiffness : (n, n) sparse, float64
        ``L``: symmetric positive semi-definite, ``L @ 1 = 0`` for the
        Neumann (natural boundary) problem.  Stored as CSR.
    mass : (n, n) sparse, float64
        ``M``: symmetric positive definite (diagonal when lumped).
    name : str
        The method name it was built with (e.g. ``"cotan"``).
    parameters : mapping
        The options it was built with (e.g. ``{"mass": "mixed"}``).
    dirichlet : (b,) ndarray of int64, optional
        Vertices held at zero (homogeneous Dirichlet condition): the
        eigenproblem is solved on the other vertices and eigenvectors are
        zero here.
    n_vertices : int, optional
        How many of the leading unknowns are the mesh's vertices, for
        operators with more unknowns than vertices (higher-order finite
        elements add edge and face nodes after them); ``None``: every
        unknown is a vertex (or point).

    Notes
    -----
    The Laplace–Beltrami operator of a vertex function ``f`` is
    ``Δf = −M⁻¹ L f`` (so on the unit sphere ``Δ x² ≈ 2 − 6x²``), and the
    eigenproblem is ``L φ = λ M φ`` with ``λ ≥ 0``.  libigl's ``cotmatrix``
    is ``−L``; :meth:`to_libigl_sign` returns it.  ``L, M = op`` unpacks.

    ``L`` and ``M`` are :class:`scipy.sparse.csr_array`: use ``L @ f`` for
    the product (``L * f`` is element-wise, broadcasting, unlike the
    ``csr_matrix`` of igl, lapy and robust-laplacian);
    :meth:`matrices` with ``kind="matrix"`` gives ``csr_matrix`` for code
    written for them.
    """

    stiffness: sp.csr_array
    mass: sp.csr_array
    name: str
    parameters: Mapping[str, object] = field(default_factory=dict)
    dirichlet: IntArray | None = None
    n_vertices: int | None = None

    def __post_init__(self) -> None:
        L = _csr("stiffness", self.stiffness)
        object.__setattr__(self, "stiffness", L)
        object.__setattr__(self, "mass", _csr("mass", self.mass, L.shape[0]))
        object.__setattr__(self, "parameters", MappingProxyType(dict(self.parameters)))
        if self.dirichlet is not None:
            d = np.unique(np.asarray(self.dirichlet, dtype=np.int64))
            if d.size and (d[0] < 0 or d[-1] >= L.shape[0]):
                raise ArrayShapeError(f"dirichlet vertices must lie in 0..{L.shape[0] - 1}")
            d.flags.writeable = False
            object.__setattr__(self, "dirichlet", d)
        if self.n_vertices is not None and not 0 < int(self.n_vertices) <= L.shape[0]:
            raise ArrayShapeError(f"n_vertices must lie in 1..{L.shape[0]}; got {self.n_vertices}")

    def __iter__(self) -> Iterator[sp.csr_array]:
        yield self.stiffness
        yield self.mass

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v!r}" for k, v in self.parameters.items())
        bc = f", dirichlet={self.dirichlet.size} vertices" if self.dirichlet is not None else ""
        return f"LaplaceOperator({self.name!r}, n={self.n}{', ' + params if params else ''}{bc})"

    @property
    def n(self) -> int:
        """Number of unknowns (vertices or points)."""
        return int(self.stiffness.shape[0])

    @property
    def interior(self) -> IntArray:
        """Vertices not held by a Dirichlet condition (all of them for Neumann)."""
        if self.dirichlet is None:
            return np.arange(self.n, dtype=np.int64)
        keep = np.ones(self.n, dtype=bool)
        keep[self.dirichlet] = False
        return np.flatnonzero(keep)

    @property
    def total_mass(self) -> float:
        """``1ᵀ M 1``: the surface area for geometric operators, ``n`` for ``M = I``."""
        return float(self.mass.sum())

    def apply(self, f: FloatArray) -> FloatArray:
        """``Δf = −M⁻¹ L f`` for ``f`` of shape ``(n,)`` or ``(n, k)``.

        With a non-diagonal mass matrix this solves a sparse linear system.
        """
        f = np.asarray(f, dtype=np.float64)
        if f.shape[0] != self.n:
            raise ArrayShapeError(f"f must have {self.n} rows (one per vertex); got shape {f.shape}")
        Lf = self.stiffness @ f
        M = self.mass
        if M.nnz == self.n and np.all(M.indices == np.arange(self.n)):
            d = M.diagonal()
            return -(Lf / (d if Lf.ndim == 1 else d[:, None]))
        from scipy.sparse.linalg import splu

        return -splu(M.tocsc()).solve(Lf)

    def matrices(self, kind: str = "array") -> tuple[sp.csr_array, sp.csr_array] | tuple[sp.csr_matrix, sp.csr_matrix]:
        """``(L, M)`` as :class:`scipy.sparse.csr_array` (``kind="array"``) or ``csr_matrix`` (``"matrix"``).

        With sparse *arrays* ``*`` is element-wise: use ``L @ f``.  The
        ``"matrix"`` kind is for code written for igl, lapy or
        robust-laplacian, whose ``L * f`` is a matrix product.

        Examples
        --------
        >>> import spmorph
        >>> L, M = spmorph.laplacian(spmorph.shapes.icosphere(1)).matrices(kind="matrix")
        >>> type(L).__name__, bool(abs((L * np.ones(L.shape[0])).sum()) < 1e-9)
        ('csr_matrix', True)
        """
        from ..errors import check_choice

        check_choice("kind", kind, ("array", "matrix"))
        if kind == "matrix":
            return sp.csr_matrix(self.stiffness), sp.csr_matrix(self.mass)
        return self.stiffness, self.mass

    def to_libigl_sign(self) -> sp.csr_array:
        """libigl's ``cotmatrix`` convention: ``−L`` (negative semi-definite)."""
        return -self.stiffness

    def restricted(self) -> tuple[sp.csr_array, sp.csr_array, IntArray]:
        """``(L_II, M_II, interior)``: the matrices on the non-Dirichlet vertices."""
        idx = self.interior
        if idx.size == self.n:
            return self.stiffness, self.mass, idx
        L = self.stiffness[idx][:, idx]
        M = self.mass[idx][:, idx]
        return sp.csr_array(L), sp.csr_array(M), idx

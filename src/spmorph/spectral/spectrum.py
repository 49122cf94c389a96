"""The :class:`Spectrum`: eigenpairs of ``L φ = λ M φ`` with what produced them."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from types import MappingProxyType

import numpy as np
import scipy.sparse as sp

from .._files import atomic_output
from .._typing import FloatArray, IntArray
from ..errors import ArrayShapeError, FormatError, OptionError, check_choice

__all__ = ["Spectrum", "group_eigenvalues", "fix_signs"]

FORMAT_VERSION = 1


def group_eigenvalues(eigenvalues: FloatArray, *, rtol: float = 1e-3, atol: float | None = None) -> list[IntArray]:
    """Cluster ascending eigenvalues into (near-)degenerate groups.

    Consecutive eigenvalues ``a < b`` belong to one group when
    ``b − a <= max(rtol · max(|a|, |b|), atol)``; ``atol`` (by default
    ``1e-6 · rtol · max |λ|``) keeps eigenvalues near zero together.

    Examples
    --------
    >>> [g.tolist() for g in group_eigenvalues(np.array([0.0, 2.0, 2.0005, 2.001, 6.0]))]
    [[0], [1, 2, 3], [4]]
    """
    lam = np.asarray(eigenvalues, dtype=np.float64)
    if lam.size == 0:
        return []
    if atol is None:
        atol = rtol * 1e-6 * float(np.max(np.abs(lam)))
    gaps = np.diff(lam)
    breaks = gaps > np.maximum(rtol * np.maximum(np.abs(lam[1:]), np.abs(lam[:-1])), atol)
    labels = np.concatenate([[0], np.cumsum(breaks)])
    return [np.flatnonzero(labels == g) for g in range(labels[-1] + 1)]


def fix_signs(vectors: FloatArray) -> FloatArray:
    """Flip each column so that its entry of largest magnitude is positive (first one on ties)."""
    V = np.array(vectors, dtype=np.float64, copy=True)
    if V.size == 0:
        return V
    idx = np.argmax(np.abs(V), axis=0)
    signs = np.sign(V[idx, np.arange(V.shape[1])])
    signs[signs == 0] = 1.0
    return V * signs


@dataclass(frozen=True, eq=False)
class Spectrum:
    """The ``k`` smallest eigenpairs of ``L φ = λ M φ``.

    Parameters
    ----------
    eigenvalues : (k,) ndarray of float64
        Ascending; non-negative up to round-off.
    eigenvectors : (n, k) ndarray of float64
        **M-orthonormal**: ``Φᵀ M Φ = I`` (not Euclidean-orthonormal unless
        ``M = I``); each column has a deterministic sign (its largest-magnitude
        entry is positive).
    mass : (n, n) sparse, optional
        The mass matrix ``M``, needed for transforms and saved with the spectrum.
    operator : str
        The method that built the operator (e.g. ``"cotan"``).
    parameters : mapping
        The operator's options.
    solver : mapping
        How the eigenpairs were computed (solver, factorization, shift, tolerance, residual).
    n_vertices : int, optional
        How many leading rows of the eigenvectors are mesh vertices when the
        operator has more unknowns (higher-order finite elements); ``None``:
        all of them.  :meth:`vertex_values` uses it.

    Examples
    --------
    >>> import spmorph
    >>> spec = spmorph.eigs(spmorph.laplacian(spmorph.shapes.icosphere(3)), k=4)
    >>> np.round(spec.eigenvalues, 1) + 0.0
    array([0., 2., 2., 2.])
    >>> [g.tolist() for g in spec.eigenspaces()]
    [[0], [1, 2, 3]]
    """

    eigenvalues: FloatArray
    eigenvectors: FloatArray
    mass: sp.csr_array | None = None
    operator: str = ""
    parameters: Mapping[str, object] = field(default_factory=dict)
    solver: Mapping[str, object] = field(default_factory=dict)
    n_vertices: int | None = None

    def __post_init__(self) -> None:
        lam = np.array(self.eigenvalues, dtype=np.float64).ravel()
        phi = np.array(self.eigenvectors, dtype=np.float64, order="C")
        if phi.ndim != 2 or phi.shape[1] != lam.size:
            raise ArrayShapeError(f"eigenvectors must have shape (n, {lam.size}); got {phi.shape}")
        if np.any(np.diff(lam) < 0):
            raise ArrayShapeError("eigenvalues must be sorted ascending")
        for a in (lam, phi):
            a.flags.writeable = False
        object.__setattr__(self, "eigenvalues", lam)
        object.__setattr__(self, "eigenvectors", phi)
        if self.mass is not None:
            M = sp.csr_array(self.mass, dtype=np.float64)
            if M.shape != (phi.shape[0], phi.shape[0]):
                raise ArrayShapeError(f"mass must be ({phi.shape[0]}, {phi.shape[0]}); got {M.shape}")
            object.__setattr__(self, "mass", M)
        object.__setattr__(self, "parameters", MappingProxyType(dict(self.parameters)))
        object.__setattr__(self, "solver", MappingProxyType(dict(self.solver)))
        if self.n_vertices is not None:
            nv = int(self.n_vertices)
            if not 0 < nv <= phi.shape[0]:
                raise ArrayShapeError(f"n_vertices must lie in 1..{phi.shape[0]}; got {self.n_vertices}")
            object.__setattr__(self, "n_vertices", nv)

    def __len__(self) -> int:
        return int(self.eigenvalues.size)

    def __repr__(self) -> str:
        return f"Spectrum(k={len(self)}, n={self.n}, operator={self.operator!r})"

    @property
    def n(self) -> int:
        return int(self.eigenvectors.shape[0])

    @property
    def k(self) -> int:
        return len(self)

    def vertex_values(self) -> FloatArray:
        """``(n_vertices, k)``: the eigenvectors at the mesh vertices (read-only).

        For operators with one unknown per vertex this is :attr:`eigenvectors`;
        for higher-order finite elements it drops the edge and face nodes
        (their values interpolate between the vertices).  Renders,
        viewers and per-vertex descriptors use it.
        """
        return self.eigenvectors if self.n_vertices is None else self.eigenvectors[: self.n_vertices]

    @cached_property
    def nonzero(self) -> np.ndarray:
        """(k,) bool: eigenvalues above ``1e-8 · max |λ|`` (zero ones: one per component, Neumann)."""
        lam = self.eigenvalues
        mask = lam > 1e-8 * max(float(np.max(np.abs(lam), initial=0.0)), 1e-300)
        mask.flags.writeable = False
        return mask

    @cached_property
    def total_mass(self) -> float:
        """``1ᵀ M 1``: the area for geometric operators, ``n`` for ``M = I``."""
        if self.mass is None:
            raise OptionError("this Spectrum has no mass matrix; pass mass= when building it")
        return float(self.mass.sum())

    def eigenspaces(self, *, rtol: float = 1e-3) -> list[IntArray]:
        """Index groups of (near-)degenerate eigenvalues (see :func:`group_eigenvalues`)."""
        return group_eigenvalues(self.eigenvalues, rtol=rtol)

    def normalized(self, how: str = "mass") -> FloatArray:
        """Eigenvalues scaled for comparing shapes of different size or resolution.

        ``"mass"`` (also ``"area"``): ``λ · 1ᵀM1`` (Dyer et al. 2007; the area for
        geometric operators — Reuter's Shape-DNA normalization — and the
        vertex count for Kirchhoff); ``"first"``: ``λ / λ_1`` with the first
        non-zero eigenvalue; ``"none"``: unchanged.
        """
        check_choice("normalization", how, ("mass", "area", "first", "none"))
        if how in ("mass", "area"):
            return self.eigenvalues * self.total_mass
        if how == "first":
            nz = self.eigenvalues[self.nonzero]
            if nz.size == 0:
                raise OptionError("no non-zero eigenvalue to normalize by")
            return self.eigenvalues / nz[0]
        return self.eigenvalues.copy()

    # -- manifold harmonics ---------------------------------------------------
    def coefficients(self, signal: FloatArray) -> FloatArray:
        """Spectral coefficients ``X̂ = Φᵀ M X`` of a vertex signal ``(n,)`` or ``(n, d)``.

        References
        ----------
        G. Taubin, "A signal processing approach to fair surface design", 1995;
        B. Vallet and B. Lévy, "Spectral geometry processing with manifold
        harmonics", Computer Graphics Forum, 2008.
        """
        X = np.asarray(signal, dtype=np.float64)
        if X.shape[0] != self.n:
            raise ArrayShapeError(f"signal must have {self.n} rows; got shape {X.shape}")
        if self.mass is None:
            raise OptionError("this Spectrum has no mass matrix; coefficients need M")
        return self.eigenvectors.T @ (self.mass @ X)

    def reconstruct(self, coefficients: FloatArray, k: int | None = None) -> FloatArray:
        """``Σ_{i<k} X̂_i φ_i``: the signal from its first ``k`` modes (all by default)."""
        C = np.asarray(coefficients, dtype=np.float64)
        k = self.k if k is None else int(k)
        if not 0 <= k <= self.k or C.shape[0] < k:
            raise OptionError(f"k must lie in 0..{min(self.k, C.shape[0])}; got {k}")
        return self.eigenvectors[:, :k] @ C[:k]

    def filter(self, signal: FloatArray, k: int) -> FloatArray:
        """Low-pass: project a signal onto the first ``k`` modes."""
        return self.reconstruct(self.coefficients(signal), k)

    # -- files ----------------------------------------------------------------
    def save(self, path: str | os.PathLike[str], *, overwrite: bool = True) -> Path:
        """Write to ``.npz`` (atomically; metadata as JSON, no pickles); returns the path written."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(path.suffix + ".npz") if path.suffix else path.with_suffix(".npz")
        meta = {
            "format_version": FORMAT_VERSION,
            "operator": self.operator,
            "parameters": dict(self.parameters),
            "solver": dict(self.solver),
            "n_vertices": self.n_vertices,
        }
        arrays: dict[str, np.ndarray] = {
            "eigenvalues": self.eigenvalues,
            "eigenvectors": self.eigenvectors,
            "meta": np.array(json.dumps(meta, default=str)),
        }
        if self.mass is not None:
            arrays.update(mass_data=self.mass.data, mass_indices=self.mass.indices, mass_indptr=self.mass.indptr)
        with atomic_output(path, overwrite=overwrite) as tmp, open(tmp, "wb") as f:
            np.savez(f, **arrays)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Spectrum:
        """Read a spectrum written by :meth:`save` (never unpickles)."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                lam, phi = z["eigenvalues"], z["eigenvectors"]
                meta = json.loads(str(z["meta"]))
                mass = None
                if "mass_data" in z:
                    n = phi.shape[0]
                    mass = sp.csr_array((z["mass_data"], z["mass_indices"], z["mass_indptr"]), shape=(n, n))
        except FileNotFoundError:
            raise FormatError(str(path), "no such file") from None
        except (OSError, ValueError, KeyError, json.JSONDecodeError) as exc:
            raise FormatError(str(path), f"not a spmorph spectrum file ({exc})") from None
        if meta.get("format_version") != FORMAT_VERSION:
            raise FormatError(str(path), f"unsupported spectrum format version {meta.get('format_version')!r}")
        try:
            return cls(lam, phi, mass, meta.get("operator", ""), meta.get("parameters", {}), meta.get("solver", {}),
                       meta.get("n_vertices"))
        except ArrayShapeError as exc:
            raise FormatError(str(path), str(exc)) from None

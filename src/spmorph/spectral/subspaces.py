"""Comparing eigenspaces: principal angles between subspaces in the mass inner product."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .._typing import FloatArray
from ..errors import ArrayShapeError

__all__ = ["principal_angles"]


def _orthonormal(name: str, X: FloatArray, mass: sp.sparray | None) -> FloatArray:
    """An M-orthonormal basis of the span of the columns (M-QR by Cholesky of the Gram matrix)."""
    G = X.T @ (X if mass is None else mass @ X)
    G = 0.5 * (G + G.T)
    w, U = np.linalg.eigh(G)
    if w[0] <= 1e-12 * max(float(w[-1]), np.finfo(float).tiny):
        raise ArrayShapeError(f"{name}: its columns are linearly dependent (rank below {X.shape[1]})")
    return X @ (U / np.sqrt(w))


def principal_angles(A: FloatArray, B: FloatArray, *, mass: sp.sparray | None = None) -> FloatArray:
    """Principal angles (radians, ascending) between ``span(A)`` and ``span(B)``.

    Parameters
    ----------
    A : (n, p) ndarray
        A basis of the first subspace (any basis: it is orthonormalized); a
        1-d array is one column.
    B : (n, q) ndarray
        A basis of the second subspace, likewise.
    mass : (n, n) sparse, optional
        The inner product ``⟨u, v⟩ = uᵀ M v`` (the mass matrix, for functions
        on a mesh); Euclidean if omitted.

    Returns
    -------
    (min(p, q),) ndarray
        ``θ_i = arccos σ_i`` with ``σ_i`` the singular values of ``QAᵀ M QB``;
        identical spaces give zeros.  Small angles are computed from the sine
        (Björck & Golub 1973; Knyazev & Argentati 2002) so that they are
        accurate to round-off rather than to its square root.

    Raises
    ------
    ArrayShapeError
        When ``A`` and ``B`` do not have the same rows, or either has linearly
        dependent columns.

    Examples
    --------
    >>> e = np.eye(3)
    >>> np.round(np.degrees(principal_angles(e[:, :2], e[:, [1, 2]])), 6)
    array([ 0., 90.])
    """
    A = np.asarray(A, dtype=np.float64)
    B = np.asarray(B, dtype=np.float64)
    A = A[:, None] if A.ndim == 1 else A
    B = B[:, None] if B.ndim == 1 else B
    if A.ndim != 2 or B.ndim != 2 or A.shape[0] != B.shape[0]:
        raise ArrayShapeError(f"A and B must be (n, p) and (n, q) with the same n; got {A.shape} "
                              f"and {B.shape}")
    QA, QB = _orthonormal("A", A, mass), _orthonormal("B", B, mass)
    if QA.shape[1] < QB.shape[1]:
        QA, QB = QB, QA
    C = QA.T @ (QB if mass is None else mass @ QB)
    cos = np.clip(sla.svdvals(C), 0.0, 1.0)  # descending: the smallest angle first
    R = QB - QA @ C  # the part of span(QB) outside span(QA); its singular values are the sines
    G = R.T @ (R if mass is None else mass @ R)
    sin = np.sqrt(np.clip(np.linalg.eigvalsh(0.5 * (G + G.T)), 0.0, 1.0))  # ascending
    return np.sort(np.where(cos > np.sqrt(0.5), np.arcsin(sin), np.arccos(cos)))

"""Canonical bases of degenerate eigenspaces, for pictures that can be compared with textbooks.

An eigensolver returns some orthonormal basis of each degenerate eigenspace
(the sphere's ``2l + 1`` eigenfunctions of ``l(l+1)``), chosen by round-off:
two runs, or two meshes, draw different mixtures of the same functions.  On a
sphere-like surface the eigenspace has a canonical basis, the real spherical
harmonics ``Y_lm`` (``x``, ``y``, ``z`` for ``l = 1``; ``xy``, ``yz``,
``3z² − r²``, ``xz``, ``x² − y²`` for ``l = 2``, ...), and the orthogonal
rotation of the computed basis that comes closest to it is the solution of
an orthogonal Procrustes problem (Schönemann, "A generalized solution of the
orthogonal Procrustes problem", Psychometrika 31, 1966), here in the mass
inner product.  The rotation stays inside the eigenspace, so the rotated
functions are eigenfunctions of the same eigenvalue (exactly so where the
eigenvalue is exactly degenerate).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.linalg import orthogonal_procrustes

from .._typing import FloatArray
from ..errors import ArrayShapeError, check_integer
from ..geometry.shapes import real_spherical_harmonic

__all__ = ["harmonic_basis"]


def harmonic_basis(vectors: FloatArray, points: FloatArray, l: int, *,  # noqa: E741 - the degree's usual name
                   mass: sp.sparray | FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
    """Rotate a basis of a degree-``l`` eigenspace to best match the real spherical harmonics ``Y_l,−l..l``.

    Parameters
    ----------
    vectors : (n, 2l + 1) ndarray
        A basis of the eigenspace (mass-orthonormal, as :func:`spmorph.eigs` returns it).
    points : (n, 3) ndarray
        The vertices, on a surface around the origin (only their directions matter).
    l : int
        The degree, >= 0.
    mass : (n, n) sparse matrix or (n,) ndarray, optional
        The mass matrix of the inner product (default the identity).

    Returns
    -------
    rotated : (n, 2l + 1) ndarray
        ``vectors @ R`` with ``R`` orthogonal; column ``j`` is closest to ``Y_l,j−l``
        (:func:`spmorph.geometry.shapes.real_spherical_harmonic`), sign included.
    match : (2l + 1,) ndarray
        The mass inner product of each rotated column with its harmonic scaled
        to unit mass norm: 1 for a perfect match, less where the mesh's
        eigenspace is not the sphere's.

    Examples
    --------
    >>> from spmorph import eigs, laplacian, shapes
    >>> sphere = shapes.icosphere(3)
    >>> spec = eigs(laplacian(sphere), k=4)
    >>> rotated, match = harmonic_basis(spec.eigenvectors[:, 1:4], sphere.vertices, 1, mass=spec.mass)
    >>> bool(match.min() > 0.999)   # the l = 1 eigenspace is spanned by x, y and z
    True
    """
    l = check_integer("l", l, minimum=0)  # noqa: E741
    U = np.asarray(vectors, dtype=np.float64)
    P = np.asarray(points, dtype=np.float64)
    m = 2 * l + 1
    if U.ndim != 2 or U.shape[1] != m:
        raise ArrayShapeError(f"vectors must have shape (n, {m}) for degree {l}; got {U.shape}")
    if P.shape != (U.shape[0], 3):
        raise ArrayShapeError(
            f"points must have shape ({U.shape[0]}, 3), one per row of vectors; got {P.shape}"
        )
    T = np.column_stack([real_spherical_harmonic(l, order, P) for order in range(-l, l + 1)])
    if mass is None:
        MT = T
    elif sp.issparse(mass):
        MT = np.asarray(mass @ T)
    else:
        M = np.asarray(mass, dtype=np.float64)
        MT = M[:, None] * T if M.ndim == 1 else M @ T
    MT = MT / np.sqrt(np.maximum(np.einsum("ij,ij->j", T, MT), 1e-300))  # each harmonic of unit mass norm
    C = U.T @ MT
    R, _ = orthogonal_procrustes(np.eye(m), C)  # the orthogonal R that maximizes trace(Rᵀ C)
    return U @ R, np.diag(R.T @ C)

"""Nodal sets and nodal domains of eigenfunctions on triangle meshes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse.csgraph import connected_components

from .._typing import FloatArray, IntArray
from ..errors import ArrayShapeError
from ..geometry import TriMesh
from ..geometry.topology import vertex_adjacency

__all__ = ["NodalDomains", "nodal_domains", "nodal_set", "courant_violations"]


@dataclass(frozen=True)
class NodalDomains:
    """Connected regions where an eigenfunction keeps one sign.

    Attributes
    ----------
    count : int
        Number of nodal domains.
    labels : (n,) ndarray of int64
        Domain of each vertex; ``-1`` for vertices where the function is zero
        (within the tolerance), which belong to the nodal set.
    signs : (count,) ndarray of int8
        +1 or -1 per domain.
    """

    count: int
    labels: IntArray
    signs: np.ndarray


def _values(mesh: TriMesh, f: FloatArray) -> FloatArray:
    f = np.asarray(f, dtype=np.float64)
    if f.shape != (mesh.n_vertices,):
        raise ArrayShapeError(f"function must have shape ({mesh.n_vertices},); got {f.shape}")
    return f


def nodal_domains(mesh: TriMesh, f: FloatArray, *, rtol: float = 1e-10) -> NodalDomains:
    """Nodal domains of a vertex function: components of the edges whose ends share a sign.

    Values with ``|f| <= rtol · max|f|`` count as zero.  Two vertices of the
    same sign joined by an edge are in one domain (the piecewise-linear
    function keeps its sign along that edge).

    Parameters
    ----------
    mesh : TriMesh
        The mesh the function lives on.
    f : (n_vertices,) array of float
        The function's value at each vertex.
    rtol : float, default 1e-10
        Values up to ``rtol · max|f|`` in magnitude are zero (on the nodal set).

    Returns
    -------
    NodalDomains
        The domain count, each vertex's domain (``-1`` on the nodal set;
        domains numbered in order of their first vertex) and each domain's sign.

    Raises
    ------
    ArrayShapeError
        When ``f`` does not have one value per vertex.

    Examples
    --------
    >>> from spmorph import shapes
    >>> sphere = shapes.icosphere(3)
    >>> nodal_domains(sphere, sphere.vertices[:, 2] + 1e-3).count   # z: two hemispheres
    2
    """
    f = _values(mesh, f)
    tol = rtol * float(np.max(np.abs(f), initial=0.0))
    s = np.where(f > tol, 1, np.where(f < -tol, -1, 0)).astype(np.int8)
    E = np.asarray(mesh.edges)
    keep = (s[E[:, 0]] == s[E[:, 1]]) & (s[E[:, 0]] != 0)
    count, labels = connected_components(vertex_adjacency(E[keep], mesh.n_vertices), directed=False)
    labels = labels.astype(np.int64)
    nonzero = s != 0
    # relabel so that zero vertices get -1 and domains are 0..count-1 in order of first vertex
    uniq, first = np.unique(labels[nonzero], return_index=True)
    order = np.argsort(first)
    remap = np.full(count, -1, dtype=np.int64)
    remap[uniq[order]] = np.arange(uniq.size)
    out = np.where(nonzero, remap[labels], -1)
    signs = np.zeros(uniq.size, dtype=np.int8)
    signs[out[nonzero]] = s[nonzero]
    return NodalDomains(int(uniq.size), out, signs)


def nodal_set(mesh: TriMesh, f: FloatArray) -> FloatArray:
    """The zero-level curve of the piecewise-linear interpolant, as segments ``(s, 2, 3)``.

    Each face whose vertex values change sign contributes one segment
    joining the two points on its edges where the linear interpolant is zero.

    Parameters
    ----------
    mesh : TriMesh
        The mesh the function lives on.
    f : (n_vertices,) array of float
        The function's value at each vertex; a face crosses zero when some of
        its values are positive and some are not.

    Returns
    -------
    (s, 2, 3) ndarray of float64
        The two end points of each segment, one segment per crossing face.

    Raises
    ------
    ArrayShapeError
        When ``f`` does not have one value per vertex.
    """
    f = _values(mesh, f)
    F = np.asarray(mesh.faces)
    V = np.asarray(mesh.vertices)
    vals = f[F]
    pos = vals > 0
    crossing = pos.any(axis=1) & ~pos.all(axis=1)
    F, vals, pos = F[crossing], vals[crossing], pos[crossing]
    # the lone vertex (sign differs from the other two) and its two opposite edges
    lone = np.where(pos.sum(axis=1) == 1, np.argmax(pos, axis=1), np.argmin(pos, axis=1))
    rows = np.arange(F.shape[0])
    a = lone
    points = []
    for step in (1, 2):
        b = (a + step) % 3
        fa, fb = vals[rows, a], vals[rows, b]
        t = fa / (fa - fb)
        pa, pb = V[F[rows, a]], V[F[rows, b]]
        points.append(pa + t[:, None] * (pb - pa))
    return np.stack(points, axis=1)


def courant_violations(mesh: TriMesh, eigenvectors: FloatArray, eigenvalues: FloatArray) -> IntArray:
    """Indices ``i`` (0-based) whose eigenfunction has more nodal domains than Courant allows.

    Courant's nodal domain theorem: the ``i``-th eigenfunction (1-based, in
    ascending order) has at most ``i`` nodal domains; with a degenerate
    eigenvalue the bound uses the first index of its eigenspace.  Discrete
    eigenfunctions obey it approximately; this returns the exceptions.

    Parameters
    ----------
    mesh : TriMesh
        The mesh the eigenfunctions live on.
    eigenvectors : (n_vertices, k) array of float
        The eigenfunctions, one per column, in ascending eigenvalue order.
    eigenvalues : (k,) array of float
        Their eigenvalues, ascending (to find the first index of each
        eigenspace).

    Returns
    -------
    (v,) ndarray of int64
        The 0-based indices of the eigenfunctions with too many nodal domains
        (counted by :func:`nodal_domains`), ascending.

    References
    ----------
    R. Courant and D. Hilbert, Methods of Mathematical Physics I, 1953, §VI.6.
    """
    lam = np.asarray(eigenvalues, dtype=np.float64)
    bad = []
    for i in range(lam.size):
        first = int(np.searchsorted(lam, lam[i] - 1e-8 * max(abs(lam[i]), 1.0)))
        if nodal_domains(mesh, eigenvectors[:, i]).count > first + 1:
            bad.append(i)
    return np.asarray(bad, dtype=np.int64)

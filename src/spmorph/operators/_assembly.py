"""Sparse assembly shared by the operator families (vectorized, no sort of all triplets)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray, IntArray

__all__ = ["symmetric_from_edges", "edge_sums", "diagonal"]


def edge_sums(face_edges: IntArray, corner_values: FloatArray, n_edges: int) -> FloatArray:
    """Sum per-corner values onto the edge opposite each corner, ``(e,)``."""
    return np.bincount(face_edges.ravel(), weights=np.asarray(corner_values).ravel(), minlength=n_edges)


def symmetric_from_edges(
    edges: IntArray, off_diagonal: FloatArray, diag: FloatArray, n: int
) -> sp.csr_array:
    """A symmetric CSR matrix with ``A_ij = A_ji = off_diagonal[e]`` on each edge and ``diag``.

    ``edges`` must be unique ``(i, j)`` pairs with ``i < j`` sorted
    lexicographically (as :attr:`spmorph.geometry.TriMesh.edges` are); the
    CSR arrays are then written directly in canonical order, which avoids
    sorting ``6m`` COO triplets.
    """
    i, j = edges[:, 0], edges[:, 1]
    e = i.size
    upper = np.bincount(i, minlength=n)
    lower = np.bincount(j, minlength=n)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(upper + lower + 1, out=indptr[1:])
    indices = np.empty(indptr[-1], dtype=np.int64)
    data = np.empty(indptr[-1], dtype=np.float64)
    w = np.asarray(off_diagonal, dtype=np.float64)
    rank = np.arange(e, dtype=np.int64)
    # row j, column i < j: group edges by j (stable keeps i ascending)
    order = np.argsort(j, kind="stable")
    lj = j[order]
    pos = indptr[lj] + rank - (np.cumsum(lower) - lower)[lj]
    indices[pos] = i[order]
    data[pos] = w[order]
    pos = indptr[:-1] + lower
    indices[pos] = np.arange(n)
    data[pos] = diag
    # row i, column j > i: edges are already grouped by i with j ascending
    pos = indptr[i] + lower[i] + 1 + rank - (np.cumsum(upper) - upper)[i]
    indices[pos] = j
    data[pos] = w
    return sp.csr_array((data, indices, indptr), shape=(n, n))


def diagonal(values: FloatArray) -> sp.csr_array:
    """A diagonal CSR matrix."""
    n = values.shape[0]
    return sp.csr_array((np.asarray(values, dtype=np.float64), np.arange(n), np.arange(n + 1)), shape=(n, n))

"""Sparse assembly shared by the operator families (vectorized, no sort of all triplets)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray, IntArray
from ..geometry.arrays import scatter_sum
from ..geometry.topology import LaplacianPattern

__all__ = ["symmetric_from_edges", "edge_sums", "diagonal"]


def edge_sums(face_edges: IntArray, corner_values: FloatArray, n_edges: int) -> FloatArray:
    """Sum per-corner values onto the edge opposite each corner, ``(e,)``."""
    return scatter_sum(face_edges, corner_values, n_edges)


def symmetric_from_edges(p: LaplacianPattern, off_diagonal: FloatArray, diag: FloatArray) -> sp.csr_array:
    """A symmetric CSR matrix with ``A_ij = A_ji = off_diagonal[e]`` on each edge and ``diag``.

    The CSR structure comes from a :class:`~spmorph.geometry.topology.LaplacianPattern`
    (``TriMesh.edge_topology.laplacian_pattern``, computed once per mesh), so
    assembly is three scatters, with no sort of ``6m`` COO triplets.  A loop
    edge ``(i, i)`` (a face repeating a vertex) adds ``2 off_diagonal[e]``
    to ``A_ii``, as its two entries would: a Laplacian whose ``diag`` counts
    the loop in the vertex's weight sum keeps its zero row sums.
    """
    data = np.empty(p.indices.size, dtype=np.float64)
    data[p.upper] = off_diagonal
    data[p.lower] = off_diagonal
    if p.loops.size:
        off = np.asarray(off_diagonal, dtype=np.float64)
        diag = diag + scatter_sum(p.loop_vertices, 2.0 * off[p.loops], diag.shape[0])
    data[p.diagonal] = diag
    n = p.indptr.size - 1
    A = sp.csr_array((data, p.indices, p.indptr), shape=(n, n))
    A.has_sorted_indices = True
    A.has_canonical_format = True
    return A


def diagonal(values: FloatArray) -> sp.csr_array:
    """A diagonal CSR matrix."""
    n = values.shape[0]
    return sp.csr_array((np.asarray(values, dtype=np.float64), np.arange(n), np.arange(n + 1)), shape=(n, n))

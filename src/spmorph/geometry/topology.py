"""Combinatorics of triangle meshes: edges, adjacency, boundaries, components.

All functions are vectorized over faces (no Python loop that scales with the
mesh), except :func:`boundary_loops`, whose walk is linear in the number of
boundary edges only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from .._typing import Faces, IntArray

__all__ = [
    "EdgeTopology",
    "LaplacianPattern",
    "laplacian_pattern",
    "edge_topology",
    "half_edges",
    "vertex_face_adjacency",
    "vertex_adjacency",
    "connected_component_labels",
    "boundary_loops",
    "repeats_vertex",
]


def repeats_vertex(faces: Faces) -> npt.NDArray[np.bool_]:
    """Which faces use one vertex twice or three times.

    Parameters
    ----------
    faces : (m, 3) array of int
        Vertex indices per face.

    Returns
    -------
    (m,) ndarray of bool
        True where two corners of the face are the same vertex.

    Examples
    --------
    >>> repeats_vertex(np.array([[0, 1, 2], [3, 3, 4]])).tolist()
    [False, True]
    """
    F = np.asarray(faces)
    return (F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 2] == F[:, 0])


def half_edges(faces: Faces) -> tuple[IntArray, IntArray]:
    """Tails and heads of the half-edge opposite each corner, each ``(m, 3)``.

    The half-edge opposite corner ``i`` runs from ``faces[:, i+1]`` to ``faces[:, i+2]``.

    Parameters
    ----------
    faces : (m, 3) array of int

    Returns
    -------
    tails, heads : (m, 3) ndarray of int64
    """
    return faces[:, [1, 2, 0]], faces[:, [2, 0, 1]]


@dataclass(frozen=True)
class LaplacianPattern:
    """CSR structure of a symmetric matrix with one entry per edge (both ways) and the diagonal.

    ``data[upper] = w``, ``data[lower] = w`` and ``data[diagonal] = d`` fill
    a matrix with ``A_ij = A_ji = w[e]`` for edge ``e = (i, j)`` and
    ``A_ii = d[i]``, in canonical CSR order, without sorting.

    A loop edge ``(i, i)`` (from a face that repeats a vertex) has no slot
    of its own: its ``upper`` and ``lower`` point at the diagonal slot of
    ``i``, so the pattern stays canonical (one slot per row and column);
    ``loops`` lists those edges, ``loop_vertices`` their vertex, for
    assemblers that fold a loop's value onto the diagonal.
    """

    indptr: IntArray
    indices: IntArray
    upper: IntArray
    lower: IntArray
    diagonal: IntArray
    loops: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    loop_vertices: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))


@dataclass(frozen=True)
class EdgeTopology:
    """Unique undirected edges and how faces use them.

    Attributes
    ----------
    edges : (e, 2) ndarray of int64
        Unique edges, each as ``(i, j)`` with ``i < j``, sorted lexicographically.
    face_edges : (m, 3) ndarray of int64
        ``face_edges[f, c]`` is the edge opposite corner ``c`` of face ``f``.
    edge_face_counts : (e,) ndarray of int64
        Number of faces using each edge: 1 on the boundary, 2 inside a
        manifold, more at a non-manifold edge.
    n_vertices : int
        Number of vertices (some may be on no edge).
    """

    edges: IntArray
    face_edges: IntArray
    edge_face_counts: IntArray
    n_vertices: int

    @cached_property
    def laplacian_pattern(self) -> LaplacianPattern:
        """The CSR pattern of every edge-based operator on this mesh, computed once."""
        return laplacian_pattern(self.edges, self.n_vertices)



def _sort_with_order(keys: IntArray) -> tuple[IntArray, IntArray]:
    """``(sorted keys, argsort)`` of non-negative int64 keys.

    When key and position fit together in 63 bits they are packed into one
    integer and sorted with ``np.sort`` (SIMD-accelerated, several times
    faster than ``np.argsort``); otherwise ``np.argsort`` is used.
    """
    n = keys.size
    pos_bits = max(int(n - 1).bit_length(), 1)
    key_bits = int(keys.max(initial=0)).bit_length()
    if key_bits + pos_bits <= 63:
        packed = np.sort((keys << pos_bits) | np.arange(n, dtype=np.int64))
        return packed >> pos_bits, packed & ((1 << pos_bits) - 1)
    order = np.argsort(keys)
    return keys[order], order


def edge_topology(faces: Faces, n_vertices: int) -> EdgeTopology:
    """Unique edges of a triangle list, the per-corner edge index and the face counts.

    Parameters
    ----------
    faces : (m, 3) array of int
    n_vertices : int

    Returns
    -------
    EdgeTopology
        ``edges`` (e, 2) sorted with ``i < j``, ``face_edges`` (m, 3) (the edge
        opposite each corner) and ``edge_face_counts`` (e,).
    """
    tails, heads = half_edges(faces)
    n = np.int64(max(n_vertices, 1))
    keys = (np.minimum(tails, heads) * n + np.maximum(tails, heads)).ravel()
    # one sort gives unique, inverse and counts (np.unique(return_inverse) sorts twice)
    sorted_keys, order = _sort_with_order(keys)
    first = np.empty(sorted_keys.size, dtype=bool)
    first[:1] = True
    np.not_equal(sorted_keys[1:], sorted_keys[:-1], out=first[1:])
    unique = sorted_keys[first]
    inverse = np.empty(keys.size, dtype=np.int64)
    inverse[order] = np.cumsum(first) - 1
    starts = np.flatnonzero(first)
    counts = np.diff(np.append(starts, sorted_keys.size))
    edges = np.stack([unique // n, unique % n], axis=1)
    return EdgeTopology(edges, inverse.reshape(faces.shape), counts.astype(np.int64), int(n_vertices))


def laplacian_pattern(edges: IntArray, n: int) -> LaplacianPattern:
    """The CSR pattern of unique sorted edges ``(i, j)``, ``i <= j`` (see :class:`LaplacianPattern`).

    Loops ``i = j`` share the diagonal slot.

    Parameters
    ----------
    edges : (e, 2) array of int
        Unique sorted edges, ``i <= j``.
    n : int
        Number of vertices.

    Returns
    -------
    LaplacianPattern
    """
    loop_mask = edges[:, 0] == edges[:, 1]
    loops = np.flatnonzero(loop_mask)
    proper = np.flatnonzero(~loop_mask)
    i, j = edges[proper, 0], edges[proper, 1]
    e = i.size
    n_upper = np.bincount(i, minlength=n)
    n_lower = np.bincount(j, minlength=n)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(n_upper + n_lower + 1, out=indptr[1:])
    indices = np.empty(indptr[-1], dtype=np.int64)
    rank = np.arange(e, dtype=np.int64)
    # row j holds columns i < j: group the edges by j (stable keeps i ascending)
    order = np.argsort(j, kind="stable")
    lj = j[order]
    lower_proper = np.empty(e, dtype=np.int64)
    lower_proper[order] = indptr[lj] + rank - (np.cumsum(n_lower) - n_lower)[lj]
    diagonal = indptr[:-1] + n_lower
    # row i holds columns j > i after its diagonal; edges are already grouped by i, j ascending
    upper_proper = indptr[i] + n_lower[i] + 1 + rank - (np.cumsum(n_upper) - n_upper)[i]
    indices[lower_proper] = i
    indices[diagonal] = np.arange(n)
    indices[upper_proper] = j
    loop_vertices = edges[loops, 0].astype(np.int64)
    upper = np.empty(edges.shape[0], dtype=np.int64)
    lower = np.empty(edges.shape[0], dtype=np.int64)
    upper[proper], lower[proper] = upper_proper, lower_proper
    upper[loops] = lower[loops] = diagonal[loop_vertices]
    for a in (indptr, indices, upper, lower, diagonal, loops, loop_vertices):
        a.flags.writeable = False
    return LaplacianPattern(indptr, indices, upper, lower, diagonal, loops, loop_vertices)


def vertex_face_adjacency(faces: Faces, n_vertices: int) -> sp.csr_array:
    """Sparse ``(n, m)`` incidence: entry ``(v, f)`` is 1 when face ``f`` uses vertex ``v``.

    Parameters
    ----------
    faces : (m, 3) array of int
    n_vertices : int

    Returns
    -------
    (n, m) scipy.sparse.csr_array
    """
    m = faces.shape[0]
    rows = faces.ravel()
    cols = np.repeat(np.arange(m, dtype=np.int64), 3)
    data = np.ones(rows.size, dtype=np.int8)
    A = sp.csr_array((data, (rows, cols)), shape=(n_vertices, m))
    A.sum_duplicates()
    return A


def vertex_adjacency(edges: IntArray, n_vertices: int) -> sp.csr_array:
    """Symmetric ``(n, n)`` 0/1 adjacency of the edge graph.

    Parameters
    ----------
    edges : (e, 2) array of int
    n_vertices : int

    Returns
    -------
    (n, n) scipy.sparse.csr_array
    """
    i, j = edges[:, 0], edges[:, 1]
    data = np.ones(2 * i.size, dtype=np.int8)
    return sp.csr_array(
        (data, (np.concatenate([i, j]), np.concatenate([j, i]))), shape=(n_vertices, n_vertices)
    )


def connected_component_labels(edges: IntArray, n_vertices: int) -> tuple[int, IntArray]:
    """Number of connected components of the edge graph and a label per vertex.

    A vertex used by no face is a component of its own.

    Parameters
    ----------
    edges : (e, 2) array of int
    n_vertices : int

    Returns
    -------
    count : int
    labels : (n,) ndarray of int64
        ``0 .. count − 1``.
    """
    count, labels = connected_components(vertex_adjacency(edges, n_vertices), directed=False)
    return int(count), labels.astype(np.int64)


def boundary_loops(faces: Faces, topo: EdgeTopology) -> list[IntArray]:
    """Boundary loops as vertex sequences that follow the face orientation.

    Where a boundary is not a simple cycle (a boundary vertex with several
    outgoing boundary half-edges, or a mesh with inconsistent orientation) the
    walk still visits every boundary edge once; such loops are split where the
    walk cannot continue.

    Parameters
    ----------
    faces : (m, 3) array of int
    topo : EdgeTopology
        The mesh's edges (:func:`edge_topology`).

    Returns
    -------
    list of (k,) ndarray of int64
        One vertex sequence per loop (the last vertex joins the first).
    """
    tails, heads = half_edges(faces)
    on_boundary = topo.edge_face_counts[topo.face_edges] == 1
    t = tails[on_boundary]
    h = heads[on_boundary]
    if t.size == 0:
        return []
    order = np.argsort(t, kind="stable")
    t, h = t[order], h[order]
    used = np.zeros(t.size, dtype=bool)
    loops: list[IntArray] = []
    first_unused = 0
    while True:
        while first_unused < t.size and used[first_unused]:
            first_unused += 1
        if first_unused == t.size:
            return loops
        k = first_unused
        loop = []
        while True:
            used[k] = True
            loop.append(t[k])
            nxt = h[k]
            lo = np.searchsorted(t, nxt)
            hi = np.searchsorted(t, nxt, side="right")
            candidates = [c for c in range(lo, hi) if not used[c]]
            if not candidates:
                break
            k = candidates[0]
        loops.append(np.asarray(loop, dtype=np.int64))

"""The CSR pattern of a Lagrange space's matrices, and where each face's element matrix goes in it.

Two constructions give the same pattern (a test checks it):

* :func:`sorted_pattern`, for any mesh: the unique pairs of degrees of
  freedom of the face-local pairs by one sort, then the symmetric CSR
  structure of that pair graph
  (:func:`spmorph.geometry.topology.laplacian_pattern`);
* :func:`structured_pattern`, from the mesh's own structure, without a
  global sort: every row's columns are laid out in blocks whose sizes and
  order follow from the mesh (a vertex row: its vertex neighbours, the
  nodes of its incident edges, of its opposite edges, of its faces; an edge
  row: its end and opposite vertices, the nodes of its own and its faces'
  other edges, of its faces), so each face-local pair's position is
  arithmetic; the rows are then sorted in place (SciPy's per-row sort).
  It assumes no two faces share all three vertices; where they do (the
  check is the sorted rows' repeated columns) :func:`pattern` falls back to
  :func:`sorted_pattern`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..._typing import IntArray
from ...geometry.topology import _sort_with_order, laplacian_pattern
from .space import LagrangeSpace, per_mesh

__all__ = ["Pattern", "pattern", "build_pattern", "sorted_pattern", "structured_pattern"]


@dataclass(frozen=True)
class Pattern:
    """A canonical CSR structure and, per face, the data position of each local pair ``(a, b)``."""

    indptr: IntArray
    indices: IntArray
    positions: IntArray
    """(m, n²): position in ``data`` of local pair ``(a, b)`` at ``a·n + b``."""


def pattern(space: LagrangeSpace) -> Pattern:
    """The pattern of ``space``'s order on its mesh, built once per mesh and kept while the mesh lives."""
    return per_mesh(space.mesh, ("pattern", space.order), lambda: build_pattern(space))


def build_pattern(space: LagrangeSpace) -> Pattern:
    """The pattern of ``space``'s order on its mesh, built afresh: from the mesh's structure, or by a sort."""
    return structured_pattern(space) or sorted_pattern(space)


def sorted_pattern(space: LagrangeSpace) -> Pattern:
    """The pattern by a sort of all face-local pairs (any mesh)."""
    fd = space.face_dofs
    m, n = fd.shape
    a, b = np.triu_indices(n, 1)
    if space.order == 1:
        topo = space.mesh.edge_topology
        csr = topo.laplacian_pattern
        # corners (0, 1), (0, 2), (1, 2) are the edges opposite corners 2, 1, 0
        ids = topo.face_edges[:, [2, 1, 0]]
    else:
        lo, hi = np.minimum(fd[:, a], fd[:, b]), np.maximum(fd[:, a], fd[:, b])
        N = np.int64(space.n_dofs)
        # the fallback for unusual meshes, so clarity over speed: numpy's unique
        unique, ids = np.unique((lo * N + hi).ravel(), return_inverse=True)
        ids = ids.reshape(m, -1)
        csr = laplacian_pattern(np.stack([unique // N, unique % N], axis=1), space.n_dofs)
    positions = np.empty((m, n, n), dtype=np.int64)
    forward = fd[:, a] < fd[:, b]  # the pair (a, b) is in the upper triangle
    up, low = csr.upper[ids], csr.lower[ids]
    positions[:, a, b] = np.where(forward, up, low)
    positions[:, b, a] = np.where(forward, low, up)
    positions[:, np.arange(n), np.arange(n)] = csr.diagonal[fd]
    return Pattern(csr.indptr, csr.indices, positions.reshape(m, n * n))


def _ranks(keys: IntArray, n_groups: int) -> tuple[IntArray, IntArray]:
    """A distinct slot ``0 .. size−1`` for each entry within its group (the stable rank), and the group sizes."""
    _, order = _sort_with_order(keys)
    counts = np.bincount(keys, minlength=n_groups)
    starts = np.cumsum(counts) - counts
    rank = np.empty(keys.size, dtype=np.int64)
    rank[order] = np.arange(keys.size, dtype=np.int64) - starts[keys[order]]
    return rank, counts


def structured_pattern(space: LagrangeSpace) -> Pattern | None:
    """The pattern from the mesh's structure (see the module docstring); ``None`` when faces repeat."""
    if space.order == 1:
        return None  # sorted_pattern reuses the mesh's own pattern: nothing to gain
    mesh = space.mesh
    F = np.asarray(mesh.faces)
    topo = mesh.edge_topology
    vv = topo.laplacian_pattern
    edges, fe = topo.edges, topo.face_edges
    m, V, E = F.shape[0], mesh.n_vertices, edges.shape[0]
    p = space.order
    k, t = p - 1, (p - 1) * (p - 2) // 2
    fd = space.face_dofs
    n = fd.shape[1]
    # per-vertex and per-edge counts, and each face's rank around its vertices and edges
    n_nbr = np.diff(vv.indptr) - 1
    vf_rank, n_vf = _ranks(F.ravel(), V)
    ef_rank, n_ef = _ranks(fe.ravel(), E)
    vf_rank, ef_rank = vf_rank.reshape(m, 3), ef_rank.reshape(m, 3)
    n_vv = 1 + n_nbr
    len_v = n_vv + k * (n_nbr + n_vf) + t * n_vf
    n_ev = 2 + n_ef
    len_e = n_ev + k * (1 + 2 * n_ef) + t * n_ef
    len_f = 3 + 3 * k + t
    lengths = np.concatenate([len_v, np.repeat(len_e, k), np.full(t * m, len_f, dtype=np.int64)])
    indptr = np.zeros(space.n_dofs + 1, dtype=np.int64)
    np.cumsum(lengths, out=indptr[1:])
    start = indptr[:-1]

    # per face and corner / local edge, gathered once: the vertex and edge rows' block sizes and offsets
    v_nbr, v_vv, v_vf = n_nbr[F], n_vv[F], n_vf[F]  # (m, 3)
    e_ev, e_ef, e_first = n_ev[fe], n_ef[fe], edges[fe, 0]
    vv_off = np.empty((m, 3, 3), dtype=np.int64)  # offset of corner c2's vertex in corner c's vertex row
    for c in range(3):
        vv_off[:, c, c] = vv.diagonal[F[:, c]] - vv.indptr[F[:, c]]
        for c2 in range(3):
            if c2 != c:
                e = fe[:, 3 - c - c2]
                vv_off[:, c, c2] = np.where(edges[e, 0] == F[:, c], vv.upper[e], vv.lower[e]) - vv.indptr[F[:, c]]
    # the local nodes: ("v", corner), ("e", local edge) with the node's index within its global edge, ("f", i)
    kind: list[tuple[str, int]] = [("v", c) for c in range(3)]
    kind += [("e", c) for c in range(3) for _ in range(k)]
    kind += [("f", i) for i in range(t)]
    within = [fd[:, b] - V - k * fe[:, c] if kb == "e" else None for b, (kb, c) in enumerate(kind)]
    positions = np.empty((n, n, m), dtype=np.int64)  # pair-major while built: contiguous writes
    for a, (ka, ca) in enumerate(kind):
        row = start[fd[:, a]]
        for b, (kb, cb) in enumerate(kind):
            node = within[b]
            if ka == "v":
                if kb == "v":
                    off = vv_off[:, ca, cb]
                elif kb == "e" and cb != ca:  # an edge at the vertex: its rank among the vertex's edges
                    w = 3 - ca - cb
                    off = v_vv[:, ca] + k * (vv_off[:, ca, w] - (F[:, w] > F[:, ca])) + node
                elif kb == "e":  # the edge opposite the vertex in this face
                    off = v_vv[:, ca] + k * (v_nbr[:, ca] + vf_rank[:, ca]) + node
                else:
                    off = v_vv[:, ca] + k * (v_nbr[:, ca] + v_vf[:, ca]) + t * vf_rank[:, ca] + cb
            elif ka == "e":
                if kb == "v" and cb == ca:  # the opposite vertex
                    off = 2 + ef_rank[:, ca]
                elif kb == "v":
                    off = (e_first[:, ca] != F[:, cb]).astype(np.int64)
                elif kb == "e" and cb == ca:
                    off = e_ev[:, ca] + node
                elif kb == "e":
                    off = e_ev[:, ca] + k * (1 + 2 * ef_rank[:, ca] + (cb != (ca + 1) % 3)) + node
                else:
                    off = e_ev[:, ca] + k * (1 + 2 * e_ef[:, ca]) + t * ef_rank[:, ca] + cb
            else:
                off = cb if kb == "v" else 3 + k * cb + node if kb == "e" else 3 + 3 * k + cb  # type: ignore[operator]
            np.add(row, off, out=positions[a, b])
    indices = np.empty(indptr[-1], dtype=np.int64)
    indices[positions] = np.broadcast_to(fd.T[None, :, :], (n, n, m))
    indices[start[:V] + vv.diagonal - vv.indptr[:-1]] = np.arange(V)  # vertices in no face keep their diagonal
    # sort each row in place, keeping track of where each entry went
    A = sp.csr_array((np.arange(indices.size, dtype=np.float64), indices, indptr), shape=(space.n_dofs,) * 2)
    A.has_sorted_indices = False
    A.sort_indices()
    moved = np.empty(indices.size, dtype=np.int64)
    moved[A.data.astype(np.int64)] = np.arange(indices.size, dtype=np.int64)
    sorted_indices = A.indices.astype(np.int64, copy=False)  # SciPy may have narrowed them to int32
    repeated = sorted_indices[1:] == sorted_indices[:-1]
    repeated[indptr[1:-1] - 1] = False  # the last entry of a row and the first of the next
    if repeated.any():
        return None
    # face-major for the assembly: each face's entries together
    return Pattern(indptr, sorted_indices, moved[positions.transpose(2, 0, 1)].reshape(m, n * n))

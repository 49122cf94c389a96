"""Intrinsic triangulations: edge lengths on a fixed surface, changed by intrinsic edge flips.

An intrinsic triangulation keeps the vertices and the piecewise-flat metric of
a mesh but connects the vertices by other geodesic edges.  It is stored only
as combinatorics and lengths: the faces (vertex indices, which may repeat
after flips: an edge can become a loop, two edges can join the same pair of
vertices), the intrinsic edge of each corner, the twin half-edge across it
and one length per intrinsic edge.  Nothing here uses positions, so the
surface never moves.

:func:`intrinsic_delaunay` flips edges until every interior edge is locally
Delaunay (the two angles opposite it sum to at most π), which makes every
interior cotangent weight ``(cot α + cot β) / 2`` non-negative (boundary
edges are never flipped); the operator built on it is
``spmorph.laplacian(mesh, "idt-cotan")``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._typing import Faces, FloatArray, IntArray
from ..errors import (
    ArrayShapeError,
    ConvergenceError,
    MeshError,
    NonManifoldEdgeError,
    OptionError,
    OrientationError,
    describe_indices,
)
from .arrays import scatter_sum
from .measures import DEGENERATE_RTOL, areas_and_longest
from .topology import EdgeTopology, edge_topology

__all__ = ["IntrinsicTriangulation", "intrinsic_delaunay", "DELAUNAY_TOL"]

log = logging.getLogger(__name__)

#: An edge is flipped while ``cot α + cot β < −DELAUNAY_TOL`` (a dimensionless margin against round-off).
DELAUNAY_TOL = 1e-10
_TINY = np.finfo(np.float64).tiny


def _next(h: IntArray) -> IntArray:
    """The half-edge after ``h`` in its face (``h = 3 f + c`` is opposite corner ``c``)."""
    return h - h % 3 + (h + 1) % 3


def _prev(h: IntArray) -> IntArray:
    return h - h % 3 + (h + 2) % 3


def _area(a: FloatArray, b: FloatArray, c: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Kahan's Heron area of triangles with sides a, b, c, floored as for a degenerate face."""
    area, longest = areas_and_longest(np.stack([a, b, c], axis=1))
    return np.maximum(np.maximum(area, DEGENERATE_RTOL * longest * longest), _TINY), longest


def _corner_cot(h: IntArray, he_edge: IntArray, elen: FloatArray) -> FloatArray:
    """Cotangent of the angle at the corner opposite half-edge ``h`` (zero-area faces floored)."""
    lo, la, lb = elen[he_edge[h]], elen[he_edge[_next(h)]], elen[he_edge[_prev(h)]]
    area, _ = _area(lo, la, lb)
    return (la * la + lb * lb - lo * lo) / (4.0 * area)


@dataclass(frozen=True, eq=False)
class IntrinsicTriangulation:
    """A triangulation of a fixed piecewise-flat surface given by combinatorics and edge lengths.

    Half-edge ``h = 3 f + c`` is the side of face ``f`` opposite corner ``c``;
    it runs from ``faces[f, (c+1) % 3]`` to ``faces[f, (c+2) % 3]``.

    Attributes
    ----------
    faces : (m, 3) ndarray of int64
        Vertex of each corner; after flips a face may repeat a vertex.
    face_edges : (m, 3) ndarray of int64
        Intrinsic edge opposite each corner (several intrinsic edges may
        join the same two vertices; an edge may be a loop).
    twins : (m, 3) ndarray of int64
        The half-edge across the side opposite each corner, ``-1`` on the boundary.
    edge_lengths : (e,) ndarray of float64
        Length of each intrinsic edge (a geodesic on the input surface).
    flipped : (e,) ndarray of bool
        Edges created by a flip (the others are edges of the input).
    n_vertices : int
    n_flips : int
        Number of flips done.
    """

    faces: Faces
    face_edges: IntArray
    twins: IntArray
    edge_lengths: FloatArray
    flipped: np.ndarray
    n_vertices: int
    n_flips: int

    @property
    def n_faces(self) -> int:
        """Number of faces."""
        return int(self.faces.shape[0])

    @property
    def n_edges(self) -> int:
        """Number of edges."""
        return int(self.edge_lengths.shape[0])

    @cached_property
    def lengths(self) -> FloatArray:
        """(m, 3) length of the side opposite each corner (the corner convention of :mod:`.measures`)."""
        return self.edge_lengths[self.face_edges]

    @cached_property
    def edge_vertices(self) -> IntArray:
        """(e, 2) the two end vertices of each intrinsic edge (equal for a loop)."""
        F = self.faces.ravel()
        h = np.arange(F.size, dtype=np.int64)
        out = np.empty((self.n_edges, 2), dtype=np.int64)
        out[self.face_edges.ravel(), 0] = F[_next(h)]
        out[self.face_edges.ravel(), 1] = F[_prev(h)]
        return out

    @cached_property
    def is_boundary(self) -> np.ndarray:
        """(e,) whether each edge has one face only."""
        b = np.zeros(self.n_edges, dtype=bool)
        b[self.face_edges.ravel()[self.twins.ravel() < 0]] = True
        return b

    def face_areas(self) -> FloatArray:
        """(m,) areas by Kahan's Heron formula (zero-area faces floored at ``1e-12 · l_max²``).

        Returns
        -------
        (m,) ndarray of float64
        """
        L = self.lengths
        return _area(L[:, 0], L[:, 1], L[:, 2])[0]

    def cotan_weights(self) -> FloatArray:
        """(e,) ``(cot α + cot β) / 2`` per edge, one term on a boundary edge.

        Non-negative up to ``DELAUNAY_TOL / 2`` on interior edges after
        :func:`intrinsic_delaunay`.

        Returns
        -------
        (e,) ndarray of float64
        """
        h = np.arange(3 * self.n_faces, dtype=np.int64)
        cot = _corner_cot(h, self.face_edges.ravel(), self.edge_lengths)
        return scatter_sum(self.face_edges, 0.5 * cot, self.n_edges)

    def is_delaunay(self, tol: float = DELAUNAY_TOL) -> np.ndarray:
        """(e,) whether each edge is locally Delaunay, ``cot α + cot β >= −tol`` (boundary edges: True).

        Parameters
        ----------
        tol : float, optional
            The margin against round-off.

        Returns
        -------
        (e,) ndarray of bool
        """
        return self.is_boundary | (self.cotan_weights() >= -0.5 * tol)


def _twins(faces: Faces, topo: EdgeTopology) -> IntArray:
    """Twin of each half-edge (``-1`` on the boundary); raises on non-manifold or mis-oriented edges."""
    counts = topo.edge_face_counts
    nm = np.flatnonzero(counts > 2)
    if nm.size:
        bad_faces = np.flatnonzero(np.isin(topo.face_edges, nm).any(axis=1))
        raise NonManifoldEdgeError(
            f"{describe_indices(nm)} edges are shared by more than two faces, so the mesh has no intrinsic "
            "edge flips; use method='tufted' (Sharp & Crane's non-manifold Laplacian) for such meshes",
            faces=bad_faces, vertices=np.unique(topo.edges[nm]))
    fe = topo.face_edges.ravel()
    order = np.argsort(fe, kind="stable")
    starts = np.cumsum(counts) - counts
    interior = np.flatnonzero(counts == 2)
    h1, h2 = order[starts[interior]], order[starts[interior] + 1]
    twin = np.full(fe.size, -1, dtype=np.int64)
    twin[h1], twin[h2] = h2, h1
    F = faces.ravel()
    tail1, tail2, head1 = F[_next(h1)], F[_next(h2)], F[_prev(h1)]
    wrong = (tail1 == tail2) & (tail1 != head1)
    if wrong.any():
        bad_faces = np.unique(np.concatenate([h1[wrong], h2[wrong]]) // 3)
        raise OrientationError(
            f"{describe_indices(bad_faces)} faces disagree in orientation with a neighbour across a shared "
            "edge; intrinsic flips need consistently oriented faces (reorient them, or use method='tufted')",
            faces=bad_faces, vertices=np.unique(topo.edges[fe[h1[wrong]]]))
    return twin


def intrinsic_delaunay(
    faces: Faces,
    lengths: FloatArray,
    n_vertices: int,
    *,
    topology: EdgeTopology | None = None,
    tol: float = DELAUNAY_TOL,
    max_flips: int | None = None,
    rng: int = 0,
) -> IntrinsicTriangulation:
    """The intrinsic Delaunay triangulation of a mesh given by faces and edge lengths.

    Starting from the input triangulation, every interior edge whose
    opposite angles sum to more than π (``cot α + cot β < −tol``) is replaced
    by the other diagonal of its two triangles, measured by laying them out
    in the plane; the metric, and so the surface, does not change.  Boundary
    edges are never flipped.  The result is unique up to co-circular
    configurations (Bobenko & Springborn 2007), whatever the flip order.

    Parameters
    ----------
    faces : (m, 3) ndarray of int64
        Consistently oriented, each edge shared by at most two faces (checked:
        :class:`~spmorph.errors.NonManifoldEdgeError`,
        :class:`~spmorph.errors.OrientationError`); non-manifold vertices are fine.
    lengths : (m, 3) ndarray of float64
        Length of the edge opposite each corner (``TriMesh.edge_lengths``,
        possibly mollified), equal on both sides of each edge.
    n_vertices : int
    topology : EdgeTopology, optional
        ``TriMesh.edge_topology`` of the input, computed if not given.
    tol : float, default :data:`DELAUNAY_TOL`
        Flip margin on ``cot α + cot β``; the result's interior weights are
        ``>= −tol / 2``.
    max_flips : int, optional
        Raise :class:`~spmorph.errors.ConvergenceError` past this many flips
        (default ``100 · edges + 1000``; the algorithm terminates in exact
        arithmetic, this guards against round-off cycles).
    rng : int
        Seeds the order in which independent flips are batched (the result
        does not depend on it except at co-circular ties).

    Returns
    -------
    IntrinsicTriangulation

    Notes
    -----
    The flip algorithm of Fisher et al. (2007) on half-edge arrays, run in
    rounds: each round tests the candidate edges (at first all interior
    edges, then the four edges around each flip and the edges not flipped
    yet), picks a random subset of non-Delaunay edges no two of which share a
    face (Luby-style: an edge wins when its random priority is the smallest
    at both of its faces) and flips them all at once with array operations.
    A flip rewrites one corner of each of its two faces, relabels two
    half-edges and updates the twins of the four outer half-edges: O(1) work
    per flip, and each round costs time proportional to its candidates.
    The new diagonal of a quad ``c p d q`` (faces ``c p q`` and ``d q p``)
    is ``|c − d|`` with ``p = (0, 0)``, ``q = (l_pq, 0)``, ``c`` above the
    axis and ``d`` below.  Faces may come to repeat a vertex (an edge from a
    vertex to itself around a cone point) and two intrinsic edges may join
    the same vertices; the arrays represent both.

    References
    ----------
    A. I. Bobenko and B. A. Springborn, "A discrete Laplace–Beltrami operator
    for simplicial surfaces", Discrete & Computational Geometry 38(4), 2007.
    M. Fisher, B. Springborn, A. I. Bobenko and P. Schröder, "An algorithm
    for the construction of intrinsic Delaunay triangulations with
    applications to digital geometry processing", Computing 81(2–3), 2007.

    Examples
    --------
    >>> import numpy as np
    >>> # a unit square split along the short way round: two right triangles, already Delaunay
    >>> F = np.array([[0, 1, 2], [0, 2, 3]])
    >>> s = np.sqrt(2.0)
    >>> intrinsic_delaunay(F, np.array([[1, s, 1], [1, 1, s]]), 4).n_flips
    0
    >>> # a rhombus split along its long diagonal (opposite angles 120°) gets the short one
    >>> l3 = np.sqrt(3.0)
    >>> tri = intrinsic_delaunay(F, np.array([[1, l3, 1], [1, 1, l3]]), 4)
    >>> tri.n_flips, round(float(tri.edge_lengths[tri.flipped][0]), 12)
    (1, 1.0)
    """
    F0 = np.asarray(faces, dtype=np.int64)
    L0 = np.asarray(lengths, dtype=np.float64)
    if F0.ndim != 2 or F0.shape[1] != 3 or L0.shape != F0.shape:
        raise ArrayShapeError(f"faces and lengths must both be (m, 3); got {F0.shape} and {L0.shape}")
    if not np.all(np.isfinite(L0)) or (L0.size and L0.min() < 0):
        bad = np.flatnonzero(~(np.isfinite(L0) & (L0 >= 0)).all(axis=1))
        raise MeshError(f"{describe_indices(bad)} faces have negative or non-finite edge lengths", faces=bad)
    if not tol >= 0:
        raise OptionError(f"tol must be >= 0; got {tol}")
    m = F0.shape[0]
    topo = topology if topology is not None else edge_topology(F0, n_vertices)
    n_edges = topo.edges.shape[0]
    he_edge = np.array(topo.face_edges, dtype=np.int64).ravel()
    elen = np.zeros(n_edges)
    elen[he_edge] = L0.ravel()
    mismatch = np.abs(elen[he_edge] - L0.ravel()) > 1e-12 * np.maximum(elen[he_edge], 1.0)
    if mismatch.any():
        bad_e = np.unique(he_edge[mismatch])
        raise MeshError(f"{describe_indices(bad_e)} edges have different lengths in their two faces",
                        faces=np.unique(np.flatnonzero(mismatch) // 3), vertices=np.unique(topo.edges[bad_e]))
    twin = _twins(F0, topo)
    F3 = F0.ravel().copy()
    edge_he = np.empty(n_edges, dtype=np.int64)
    edge_he[he_edge] = np.arange(3 * m, dtype=np.int64)
    flipped = np.zeros(n_edges, dtype=bool)
    limit = 100 * n_edges + 1000 if max_flips is None else int(max_flips)

    gen = np.random.default_rng(rng)
    big = np.iinfo(np.int64).max
    face_best = np.full(m, big, dtype=np.int64)
    relabel = np.arange(3 * m, dtype=np.int64)
    cand = np.flatnonzero(twin[edge_he] >= 0)
    n_flips = 0
    rounds = 0
    while cand.size:
        h = edge_he[cand]
        t = twin[h]
        s = _corner_cot(h, he_edge, elen) + _corner_cot(t, he_edge, elen)
        bad = (s < -tol) & (h // 3 != t // 3)
        cand, h, t = cand[bad], h[bad], t[bad]
        if not cand.size:
            break
        rounds += 1
        # a random set of the non-Delaunay edges, no two sharing a face
        prio = gen.permutation(cand.size).astype(np.int64)
        f, g = h // 3, t // 3
        np.minimum.at(face_best, f, prio)
        np.minimum.at(face_best, g, prio)
        sel = (face_best[f] == prio) & (face_best[g] == prio)
        face_best[f] = big
        face_best[g] = big
        rest = cand[~sel]
        hf0, hg0 = h[sel], t[sel]
        hf1, hf2, hg1, hg2 = _next(hf0), _prev(hf0), _next(hg0), _prev(hg0)
        # face f = (c, p, q) and face g = (d, q, p) around the edge pq
        c, d = F3[hf0], F3[hg0]
        e0, e_qc, e_cp, e_pd, e_dq = he_edge[hf0], he_edge[hf1], he_edge[hf2], he_edge[hg1], he_edge[hg2]
        l_pq, l_qc, l_cp, l_pd, l_dq = elen[e0], elen[e_qc], elen[e_cp], elen[e_pd], elen[e_dq]
        area_f, _ = _area(l_pq, l_qc, l_cp)
        area_g, _ = _area(l_pq, l_dq, l_pd)
        base = np.maximum(l_pq, _TINY)
        sq = l_pq * l_pq
        dx = ((sq + l_cp * l_cp - l_qc * l_qc) - (sq + l_pd * l_pd - l_dq * l_dq)) / (2.0 * base)
        l_cd = np.hypot(dx, 2.0 * (area_f + area_g) / base)
        # new faces: f = (c, p, d), g = (d, q, c); the outer half-edge p->d moves to hf0, q->c to hg0
        outer_old = np.concatenate([hg1, hf1, hf2, hg2])
        outer_new = np.concatenate([hf0, hg0, hf2, hg2])
        outer_twin = twin[outer_old]
        relabel[hg1] = hf0
        relabel[hf1] = hg0
        new_twin = np.where(outer_twin >= 0, relabel[np.maximum(outer_twin, 0)], -1)
        relabel[hg1] = hg1
        relabel[hf1] = hf1
        F3[hf2] = d
        F3[hg2] = c
        twin[outer_new] = new_twin
        has = new_twin >= 0
        twin[new_twin[has]] = outer_new[has]
        twin[hf1] = hg1
        twin[hg1] = hf1
        he_edge[hf0], he_edge[hg0] = e_pd, e_qc
        he_edge[hf1] = e0
        he_edge[hg1] = e0
        edge_he[e_pd], edge_he[e_qc], edge_he[e0] = hf0, hg0, hf1
        elen[e0] = l_cd
        flipped[e0] = True
        n_flips += int(hf0.size)
        if n_flips > limit:
            raise ConvergenceError(
                f"intrinsic Delaunay flips did not finish within {limit} flips ({rounds} rounds); "
                "the lengths may be degenerate: try degenerate='mollify'", converged=n_flips)
        cand = np.unique(np.concatenate([e_pd, e_qc, e_cp, e_dq, rest]))
        cand = cand[twin[edge_he[cand]] >= 0]
    log.debug("intrinsic Delaunay: %d flips in %d rounds on %d edges", n_flips, rounds, n_edges)
    for a in (F3, he_edge, twin, elen, flipped):
        a.flags.writeable = False
    return IntrinsicTriangulation(F3.reshape(m, 3), he_edge.reshape(m, 3), twin.reshape(m, 3), elen, flipped,
                                  int(n_vertices), n_flips)

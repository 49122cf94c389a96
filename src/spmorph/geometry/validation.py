"""Mesh validation and cleaning.

:func:`inspect` runs every check and returns the findings;
:func:`validate` raises the first failing check as its :class:`MeshError`
subclass; :func:`clean` repairs what can be repaired under explicit policies
and reports what it changed.  Every check is vectorized over faces.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Literal, get_args

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from .._typing import IntArray
from ..errors import (
    DegenerateFaceError,
    DuplicateFaceError,
    MeshError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
    OrientationError,
    RepeatedVertexFaceError,
    UnreferencedVertexError,
    check_choice,
    describe_indices,
)
from . import topology
from .measures import DEGENERATE_RTOL, degenerate_mask
from .mesh import TriMesh

__all__ = [
    "Check",
    "CHECKS",
    "Finding",
    "CleanReport",
    "inspect",
    "validate",
    "clean",
    "repeated_vertex_faces",
    "degenerate_faces",
    "duplicate_faces",
    "non_manifold_edges",
    "non_manifold_vertices",
    "inconsistent_orientation_faces",
    "unreferenced_vertices",
]

Check = Literal[
    "repeated_vertex",
    "degenerate",
    "duplicate_faces",
    "non_manifold_edges",
    "non_manifold_vertices",
    "orientation",
    "unreferenced",
]
CHECKS: tuple[Check, ...] = get_args(Check)


def repeated_vertex_faces(mesh: TriMesh) -> IntArray:
    """Faces that use one vertex twice or three times.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (k,) ndarray of int64
        Face indices, ascending.
    """
    return np.flatnonzero(topology.repeats_vertex(mesh.faces))


def degenerate_faces(mesh: TriMesh, *, rtol: float = DEGENERATE_RTOL) -> IntArray:
    """Faces of (numerically) zero area: ``A <= rtol * l_max²`` (faces repeating a vertex included).

    Parameters
    ----------
    mesh : TriMesh
    rtol : float, optional
        The relative threshold (:data:`~spmorph.geometry.measures.DEGENERATE_RTOL`).

    Returns
    -------
    (k,) ndarray of int64
        Face indices, ascending.
    """
    lmax = mesh.edge_lengths.max(axis=1) if mesh.n_faces else np.zeros(0)
    return np.flatnonzero(degenerate_mask(mesh.face_areas, lmax, rtol=rtol))


def _first_occurrences(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """Index of the first face with each distinct vertex set (order-independent), ascending.

    The sorted triple becomes one int64 key when ``n³`` fits (any mesh up to
    two million vertices), so that ``np.unique`` sorts integers rather than
    rows (for 1.3 million faces ``np.unique(axis=0)`` took 0.9 s, this 0.12 s).
    """
    key3 = np.sort(faces, axis=1)
    if n_vertices and n_vertices ** 3 < 2**63:
        n = np.int64(n_vertices)
        key = (key3[:, 0] * n + key3[:, 1]) * n + key3[:, 2]
        _, first = np.unique(key, return_index=True)
    else:
        _, first = np.unique(key3, axis=0, return_index=True)
    return first


def duplicate_faces(mesh: TriMesh) -> IntArray:
    """Faces whose vertex set equals that of an earlier face (the first copy is not listed).

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (k,) ndarray of int64
        Face indices, ascending.
    """
    if mesh.n_faces == 0:
        return np.zeros(0, dtype=np.int64)
    first = _first_occurrences(mesh.faces, mesh.n_vertices)
    dup = np.ones(mesh.n_faces, dtype=bool)
    dup[first] = False
    return np.flatnonzero(dup)


def non_manifold_edges(mesh: TriMesh) -> IntArray:
    """Indices into ``mesh.edges`` of edges with more than two faces.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (k,) ndarray of int64
        Edge indices, ascending.
    """
    return np.flatnonzero(mesh.edge_face_counts > 2)


def vertex_fan_counts(mesh: TriMesh) -> IntArray:
    """Number of face fans around each vertex (1 for a manifold vertex, 0 if unused).

    Each corner is linked to the corner of the neighbouring face across each
    of its two edges that is used by exactly two faces, so every corner has at
    most two links, stored in two slots (a missing link points to the corner
    itself).  That gives the corner graph directly in CSR form (no COO
    conversion), and since a fan lies at one vertex the fans per vertex are a
    ``bincount`` of the component representatives, without a sort.
    """
    F = mesh.faces
    m, n = F.shape[0], mesh.n_vertices
    if m == 0:
        return np.zeros(n, dtype=np.int64)
    topo = mesh.edge_topology
    fe = topo.face_edges.ravel()  # the edge opposite each corner (3 f + j)
    uses = np.flatnonzero(topo.edge_face_counts[fe] == 2)  # face-uses of manifold edges
    # pair the two uses of each manifold edge: sort uses by edge, packed with their position
    bits = max(int(3 * m - 1).bit_length(), 1)
    if int(topo.edge_face_counts.size).bit_length() + bits <= 63:
        packed = np.sort((fe[uses] << bits) | uses)
        ordered = packed & ((1 << bits) - 1)
    else:  # pragma: no cover - more than ~2**31 corners
        ordered = uses[np.argsort(fe[uses], kind="stable")]
    u1, u2 = ordered[0::2], ordered[1::2]
    f1, j1 = np.divmod(u1, 3)
    f2, j2 = np.divmod(u2, 3)
    # corners at the two ends of the half-edge opposite corner j: (j + 1) % 3 and (j + 2) % 3
    a1, b1 = 3 * f1 + (j1 + 1) % 3, 3 * f1 + (j1 + 2) % 3
    a2, b2 = 3 * f2 + (j2 + 1) % 3, 3 * f2 + (j2 + 2) % 3
    V = F.ravel()
    same = V[a1] == V[a2]
    p2 = np.where(same, a2, b2)  # the corner of face 2 at the vertex of a1
    q2 = np.where(same, b2, a2)  # ... at the vertex of b1
    # slot of a corner k for the edge opposite j: 0 when j == (k + 1) % 3, 1 when j == (k + 2) % 3;
    # a1 = j1 + 1 uses slot 1, b1 = j1 + 2 slot 0, and the same for the corners of face 2
    nb = np.repeat(np.arange(3 * m, dtype=np.int64), 2).reshape(3 * m, 2)
    nb[a1, 1], nb[b1, 0] = p2, q2
    slot_p2 = np.where(same, 1, 0)
    nb[p2, slot_p2], nb[q2, 1 - slot_p2] = a1, b1
    G = sp.csr_array(
        (np.ones(6 * m), nb.ravel(), np.arange(0, 6 * m + 1, 2, dtype=np.int64)), shape=(3 * m, 3 * m)
    )
    k, labels = connected_components(G, directed=False)
    component_vertex = np.empty(k, dtype=np.int64)
    component_vertex[labels] = V
    return np.bincount(component_vertex, minlength=n).astype(np.int64)


def non_manifold_vertices(mesh: TriMesh) -> IntArray:
    """Vertices whose incident faces form more than one fan (bow-ties).

    Vertices on non-manifold edges are reported by :func:`non_manifold_edges`
    and are excluded here.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (k,) ndarray of int64
        Vertex indices, ascending.
    """
    fans = vertex_fan_counts(mesh)
    bad = fans > 1
    nm = non_manifold_edges(mesh)
    if nm.size:
        bad[mesh.edges[nm].ravel()] = False
    return np.flatnonzero(bad)


def inconsistent_orientation_faces(mesh: TriMesh) -> IntArray:
    """Faces on an interior edge that both faces traverse in the same direction.

    Both faces of each such edge are reported.  A non-orientable surface
    (a Möbius strip) always has at least one such edge.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (k,) ndarray of int64
        Face indices, ascending.
    """
    tails, heads = topology.half_edges(mesh.faces)
    fe = mesh.face_edges.ravel()
    manifold = mesh.edge_face_counts[fe] == 2
    forward = (tails < heads).ravel()  # direction relative to the sorted edge
    faces = np.repeat(np.arange(mesh.n_faces, dtype=np.int64), 3)
    e, fwd, f = fe[manifold], forward[manifold], faces[manifold]
    # per manifold edge: number of uses that run forward must be exactly 1
    n_forward = np.bincount(e, weights=fwd, minlength=mesh.n_edges)
    bad_edge = n_forward[e] != 1
    return np.unique(f[bad_edge])


def unreferenced_vertices(mesh: TriMesh) -> IntArray:
    """Vertices used by no face.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (k,) ndarray of int64
        Vertex indices, ascending.
    """
    used = np.zeros(mesh.n_vertices, dtype=bool)
    used[mesh.faces.ravel()] = True
    return np.flatnonzero(~used)


@dataclass(frozen=True)
class Finding:
    """One failed check: what, which elements, and the error it raises."""

    check: Check
    error: type[MeshError]
    message: str
    faces: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    vertices: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def exception(self) -> MeshError:
        """The finding as the :class:`~spmorph.errors.MeshError` subclass that :func:`validate` raises.

        Returns
        -------
        MeshError
        """
        return self.error(self.message, faces=self.faces, vertices=self.vertices)


#: check -> (finder, error, what the found elements do, how to fix it); finders return face
#: indices, except for the vertex checks named in _VERTEX_CHECKS.
_CHECK_TABLE: dict[str, tuple] = {
    "repeated_vertex": (repeated_vertex_faces, RepeatedVertexFaceError, "faces repeat a vertex",
                        "drop them with clean(mesh, degenerate='drop')"),
    "degenerate": (degenerate_faces, DegenerateFaceError, "faces have zero area",
                   "drop them with clean(mesh, degenerate='drop')"),
    "duplicate_faces": (duplicate_faces, DuplicateFaceError, "faces repeat the vertices of an earlier face",
                        "drop them with clean(mesh, duplicate_faces='drop')"),
    "non_manifold_vertices": (non_manifold_vertices, NonManifoldVertexError,
                              "vertices join separate fans of faces (bow-ties)", ""),
    "orientation": (inconsistent_orientation_faces, OrientationError,
                    "faces disagree in orientation with a neighbour across a shared edge", ""),
    "unreferenced": (unreferenced_vertices, UnreferencedVertexError, "vertices are used by no face",
                     "drop them with clean(mesh, unreferenced='drop')"),
}
_VERTEX_CHECKS = ("non_manifold_vertices", "unreferenced")


def _run_check(mesh: TriMesh, check: Check) -> Finding | None:
    if check == "non_manifold_edges":
        e = non_manifold_edges(mesh)
        if not e.size:
            return None
        verts = mesh.edges[e]
        f = np.flatnonzero(np.isin(mesh.face_edges, e).any(axis=1))
        return Finding(check, NonManifoldEdgeError,
                       f"{describe_indices(e)} edges have more than two faces (first: edge "
                       f"{verts[0].tolist()} with {int(mesh.edge_face_counts[e[0]])} faces; "
                       f"faces involved: {describe_indices(f)})",
                       faces=f, vertices=np.unique(verts))
    finder, error, what, fix = _CHECK_TABLE[check]
    idx = finder(mesh)
    if not idx.size:
        return None
    fix = f"; {fix}" if fix else ""
    if check in _VERTEX_CHECKS:
        return Finding(check, error, f"{describe_indices(idx)} {what}{fix}", vertices=idx)
    first = f" (first: face {idx[0]} = {mesh.faces[idx[0]].tolist()})"
    return Finding(check, error, f"{describe_indices(idx)} {what}{first}{fix}",
                   faces=idx, vertices=np.unique(mesh.faces[idx]))


def _checks(checks: Iterable[str] | None) -> tuple[Check, ...]:
    if checks is None:
        return CHECKS
    return tuple(check_choice("check", c, CHECKS) for c in checks)  # type: ignore[misc]


def inspect(mesh: TriMesh, *, checks: Iterable[str] | None = None) -> list[Finding]:
    """Run the checks (all by default) and return the failing ones, in :data:`CHECKS` order.

    Parameters
    ----------
    mesh : TriMesh
    checks : iterable of str, optional
        Names from :data:`CHECKS`; all by default.

    Returns
    -------
    list of Finding
        Empty for a mesh that passes.

    Raises
    ------
    OptionError
        An unknown check name.

    Examples
    --------
    >>> from spmorph.geometry import TriMesh
    >>> mesh = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], [[0, 1, 2]])
    >>> [f.check for f in inspect(mesh)]
    ['unreferenced']
    """
    found = (_run_check(mesh, c) for c in _checks(checks))
    return [f for f in found if f is not None]


def validate(mesh: TriMesh, *, checks: Iterable[str] | None = None) -> TriMesh:
    """Return ``mesh`` unchanged if it passes the checks, else raise the first failure.

    Parameters
    ----------
    mesh : TriMesh
    checks : iterable of str, optional
        Names from :data:`CHECKS`; all by default.

    Returns
    -------
    TriMesh
        ``mesh`` itself.

    Raises
    ------
    MeshError
        The subclass for the failed check (e.g. :class:`~spmorph.errors.NonManifoldEdgeError`),
        with ``faces`` and ``vertices`` naming the offending elements.
    """
    for c in _checks(checks):
        finding = _run_check(mesh, c)
        if finding is not None:
            raise finding.exception()
    return mesh


@dataclass(frozen=True)
class CleanReport:
    """What :func:`clean` changed.

    Attributes
    ----------
    vertex_map : (n_old,) ndarray of int64
        New index of each old vertex, ``-1`` where the vertex was dropped.
    kept_faces : (m_new,) ndarray of int64
        Old index of each kept face.
    merged_vertices, dropped_vertices, dropped_degenerate, dropped_duplicates : int
        Counts of each change.
    """

    vertex_map: IntArray
    kept_faces: IntArray
    merged_vertices: int
    dropped_vertices: int
    dropped_degenerate: int
    dropped_duplicates: int

    @property
    def changed(self) -> bool:
        """True when cleaning changed anything."""
        return bool(self.merged_vertices or self.dropped_vertices or self.dropped_degenerate
                    or self.dropped_duplicates)

    def summary(self) -> str:
        """One line saying what cleaning changed (the counts of each repair).

        Returns
        -------
        str
        """
        return (f"merged {self.merged_vertices} vertices, dropped {self.dropped_vertices} "
                f"unreferenced vertices, {self.dropped_degenerate} degenerate and "
                f"{self.dropped_duplicates} duplicate faces")


def clean(
    mesh: TriMesh,
    *,
    merge_tolerance: float | None = None,
    degenerate: Literal["keep", "drop"] = "keep",
    duplicate_faces: Literal["keep", "drop"] = "keep",
    unreferenced: Literal["keep", "drop"] = "drop",
) -> tuple[TriMesh, CleanReport]:
    """Repair a mesh under explicit policies; return the new mesh and what changed.

    Steps, in order: merge vertices closer than ``merge_tolerance`` (each
    cluster takes the position, colour and UV of its lowest-index vertex);
    drop degenerate faces (those repeating a vertex, which merging can
    create, and those of zero area); drop duplicate faces (keeping the first);
    drop unreferenced vertices.  Vertex and face order is otherwise kept.

    Parameters
    ----------
    mesh : TriMesh
    merge_tolerance : float, optional
        Merge vertices within this Euclidean distance (``0`` merges exact
        duplicates only; ``None`` merges nothing).
    degenerate, duplicate_faces, unreferenced : {"keep", "drop"}

    Returns
    -------
    mesh : TriMesh
        The repaired mesh (``mesh`` itself when nothing changed).
    report : CleanReport
        The counts of each repair and the vertex map.

    Examples
    --------
    >>> from spmorph.geometry import TriMesh
    >>> mesh = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [9, 9, 9]], [[0, 1, 2]])
    >>> fixed, report = clean(mesh)
    >>> fixed.n_vertices, report.dropped_vertices
    (3, 1)
    """
    check_choice("degenerate policy", degenerate, ("keep", "drop"))
    check_choice("duplicate_faces policy", duplicate_faces, ("keep", "drop"))
    check_choice("unreferenced policy", unreferenced, ("keep", "drop"))
    n = mesh.n_vertices
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    # 1. merge: representative = smallest index in each cluster of close points
    rep = np.arange(n, dtype=np.int64)
    if merge_tolerance is not None:
        if not merge_tolerance >= 0:
            from ..errors import OptionError

            raise OptionError(f"merge_tolerance must be >= 0; got {merge_tolerance}")
        pairs = cKDTree(V).query_pairs(r=merge_tolerance, output_type="ndarray")
        if pairs.size:
            import scipy.sparse as sp

            G = sp.coo_array((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
            _, labels = connected_components(G, directed=False)
            first = np.full(labels.max() + 1, n, dtype=np.int64)
            np.minimum.at(first, labels, np.arange(n))
            rep = first[labels]
    merged = int(np.count_nonzero(rep != np.arange(n)))
    F = rep[F]
    keep = np.ones(F.shape[0], dtype=bool)
    dropped_degenerate = dropped_duplicates = 0
    if degenerate == "drop":
        probe = TriMesh(V, F)
        keep[degenerate_faces(probe)] = False
        keep[repeated_vertex_faces(probe)] = False
        dropped_degenerate = int(np.count_nonzero(~keep))
    if duplicate_faces == "drop":
        idx = np.flatnonzero(keep)
        first = _first_occurrences(F[idx], n)
        dup = np.ones(idx.size, dtype=bool)
        dup[first] = False
        keep[idx[dup]] = False
        dropped_duplicates = int(np.count_nonzero(dup))
    kept_faces = np.flatnonzero(keep)
    F = F[kept_faces]
    # 2. which vertices survive: representatives (always) that are used (if dropping)
    alive = rep == np.arange(n)
    if unreferenced == "drop":
        used = np.zeros(n, dtype=bool)
        used[F.ravel()] = True
        alive &= used
    vertex_map = np.full(n, -1, dtype=np.int64)
    vertex_map[alive] = np.arange(np.count_nonzero(alive))
    vertex_map = np.where(vertex_map[rep] >= 0, vertex_map[rep], -1)
    new = TriMesh(
        V[alive],
        vertex_map[F] if F.size else np.zeros((0, 3), dtype=np.int64),
        colors=None if mesh.colors is None else mesh.colors[alive],
        uvs=None if mesh.uvs is None else mesh.uvs[alive],
    )
    report = CleanReport(
        vertex_map=vertex_map,
        kept_faces=kept_faces,
        merged_vertices=merged,
        dropped_vertices=int(n - merged - np.count_nonzero(alive)),
        dropped_degenerate=dropped_degenerate,
        dropped_duplicates=dropped_duplicates,
    )
    return new, report

"""Laplacians that stay well behaved on poor triangulations.

``idt-cotan``
    The cotangent Laplacian of the intrinsic Delaunay triangulation
    (Bobenko & Springborn 2007; Fisher, Springborn, Bobenko & Schröder
    2007): the mesh's edges are flipped intrinsically, on edge lengths only
    (:func:`spmorph.geometry.intrinsic.intrinsic_delaunay`), until every
    interior edge is locally Delaunay; the surface is unchanged and every
    interior cotangent weight is non-negative, so on a closed mesh ``L`` is
    an M-matrix whatever the triangle shapes (a boundary edge is never
    flipped: its weight ``cot α / 2`` stays negative when its one opposite
    angle is obtuse).  Masses as for ``cotan``, on the intrinsic triangles.
``tufted``
    Sharp & Crane's (2020) Laplacian of the tufted cover, for non-manifold
    meshes and point clouds, through the ``robust-laplacian`` library
    (optional: ``pip install "spmorph[pointcloud]"``).

Both follow spmorph's sign convention: ``L`` symmetric positive
semi-definite, ``Δf = −M⁻¹ L f``; libigl's ``cotmatrix`` and
``intrinsic_delaunay_cotmatrix`` are ``−L``.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from .._optional import require
from .._typing import DegeneratePolicy
from ..errors import (
    MeshError,
    OptionError,
    RepeatedVertexFaceError,
    UnreferencedVertexError,
    check_choice,
    describe_indices,
)
from ..geometry import PointCloud, TriMesh
from ..geometry.intrinsic import IntrinsicTriangulation, intrinsic_delaunay
from ..geometry.validation import repeated_vertex_faces
from ._assembly import diagonal
from ._registry import BOUNDARY, DEGENERATE, Option, dirichlet_vertices, register_operator
from .base import LaplaceOperator
from .cotan import MASS, MASS_KINDS, MassKind, _mass, cotan_operator_matrices, face_terms, prepare_lengths

__all__ = ["intrinsic_operator_matrices", "TUFTED_MOLLIFY_FACTOR"]

log = logging.getLogger(__name__)

#: robust-laplacian's default: lengths are mollified by this fraction of the mean edge length.
TUFTED_MOLLIFY_FACTOR = 1e-5
#: robust-laplacian's default number of neighbours of each point's local triangulation.
_TUFTED_NEIGHBORS = 30


def _stiffness(tri: IntrinsicTriangulation, cot: np.ndarray) -> sp.csr_array:
    """``L`` from an intrinsic triangulation: edge weights summed per vertex pair, loops dropped."""
    n = tri.n_vertices
    w = np.bincount(tri.face_edges.ravel(), weights=0.5 * cot.ravel(), minlength=tri.n_edges)
    i, j = tri.edge_vertices[:, 0], tri.edge_vertices[:, 1]
    keep = i != j  # a loop contributes w (f_i - f_i)² = 0
    i, j, w = i[keep], j[keep], w[keep]
    diag = np.bincount(i, weights=w, minlength=n) + np.bincount(j, weights=w, minlength=n)
    rows = np.concatenate([i, j, np.arange(n)])
    cols = np.concatenate([j, i, np.arange(n)])
    data = np.concatenate([-w, -w, diag])
    return sp.csr_array(sp.coo_array((data, (rows, cols)), shape=(n, n)))


def _fem_mass(faces: np.ndarray, areas: np.ndarray, n: int) -> sp.csr_array:
    """Consistent linear-FEM mass, ``A/6`` per corner on the diagonal and ``A/12`` per corner pair."""
    r = np.repeat(faces, 3, axis=1).ravel()
    c = np.tile(faces, (1, 3)).ravel()
    block = (np.ones((3, 3)) + np.eye(3)).ravel() / 12.0
    data = (areas[:, None] * block[None, :]).ravel()
    return sp.csr_array(sp.coo_array((data, (r, c)), shape=(n, n)))


def intrinsic_operator_matrices(
    tri: IntrinsicTriangulation, mass: str = "mixed"
) -> tuple[sp.csr_array, sp.csr_array]:
    """Cotangent stiffness and a mass matrix on an intrinsic triangulation.

    Parameters
    ----------
    tri : IntrinsicTriangulation
        From :func:`spmorph.geometry.intrinsic.intrinsic_delaunay`; faces may
        repeat vertices and several edges may join two vertices.
    mass : {"identity", "barycentric", "voronoi", "mixed", "fem", "lumped"}
        As in :func:`spmorph.operators.cotan.mass_matrix_from_lengths`, from
        the intrinsic triangles.

    Returns
    -------
    L, M : (n, n) csr_array
        ``L_ij = −Σ_e (cot α_e + cot β_e) / 2`` over the intrinsic edges ``e``
        joining ``i ≠ j`` (loops drop out), rows summing to zero.

    Examples
    --------
    >>> from spmorph.geometry.intrinsic import intrinsic_delaunay
    >>> l3 = np.sqrt(3.0)   # a rhombus split along its long diagonal: flipped to the short one
    >>> tri = intrinsic_delaunay(np.array([[0, 1, 2], [0, 2, 3]]), np.array([[1, l3, 1], [1, 1, l3]]), 4)
    >>> L, M = intrinsic_operator_matrices(tri, "barycentric")
    >>> bool(L[1, 3] < 0), float(L[0, 2]), round(float(M.sum()), 6)   # two equilateral triangles
    (True, 0.0, 0.866025)
    """
    check_choice("mass", mass, MASS_KINDS)
    terms = face_terms(tri.lengths, degenerate="clamp")
    L = _stiffness(tri, terms.cot)
    if mass == "fem":
        return L, _fem_mass(np.asarray(tri.faces), terms.areas, tri.n_vertices)
    return L, _mass(np.asarray(tri.faces), terms, tri.n_vertices, mass, None)


@register_operator(
    "idt-cotan",
    summary="cotangent Laplacian of the intrinsic Delaunay triangulation (non-negative weights)",
    reference="Bobenko & Springborn 2007; Fisher, Springborn, Bobenko & Schröder 2007 (flip algorithm); "
    "Sharp & Crane 2020 (intrinsic mollification)",
    options=(
        replace(MASS, doc=MASS.doc + ", on the intrinsic triangles"),
        replace(BOUNDARY, doc=BOUNDARY.doc + "; boundary edges are never flipped"),
        replace(DEGENERATE, doc=DEGENERATE.doc + " (before flipping)"),
    ),
    manifold=True,
)
def _idt_cotan(
    mesh: TriMesh, *, mass: MassKind, boundary: str, degenerate: DegeneratePolicy
) -> LaplaceOperator:
    """The intrinsic Delaunay cotangent Laplacian (see the module docstring).

    Zero-area faces follow ``degenerate``: ``"raise"`` names them, ``"clamp"``
    bounds their area below (the flips then usually remove them),
    ``"mollify"`` adds the smallest constant to every length that makes each
    triangle inequality hold with margin (Sharp & Crane 2020, §4.5) before
    flipping.  When no edge needs a flip the result is the ``cotan``
    operator with the same options, bit for bit.  ``op.parameters["flips"]``
    is the number of intrinsic flips done.

    References
    ----------
    A. I. Bobenko and B. A. Springborn, "A discrete Laplace–Beltrami operator
    for simplicial surfaces", Discrete & Computational Geometry 38(4), 2007.
    M. Fisher, B. Springborn, A. I. Bobenko and P. Schröder, "An algorithm
    for the construction of intrinsic Delaunay triangulations with
    applications to digital geometry processing", Computing 81(2–3), 2007.
    N. Sharp and K. Crane, "A Laplacian for nonmanifold triangle meshes",
    Computer Graphics Forum 39(5), 2020.

    Examples
    --------
    >>> import spmorph
    >>> flipped = spmorph.geometry.random_edge_flips(spmorph.shapes.icosphere(3), 200, rng=0)
    >>> def largest_off_diagonal(L):
    ...     C = L.tocoo()
    ...     return float(C.data[C.row != C.col].max())
    >>> largest_off_diagonal(spmorph.laplacian(flipped, "idt-cotan").stiffness) <= 1e-9   # weights >= 0
    True
    >>> largest_off_diagonal(spmorph.laplacian(flipped, "cotan").stiffness) > 0           # some negative
    True
    """
    dirichlet = dirichlet_vertices(mesh, boundary)
    F = np.asarray(mesh.faces)
    n = mesh.n_vertices
    params: dict[str, object] = {"mass": mass, "boundary": boundary, "degenerate": degenerate}
    lengths = prepare_lengths(np.asarray(mesh.edge_lengths), degenerate)
    if degenerate == "raise":
        face_terms(lengths, degenerate="raise", faces=F)
    repeated = repeated_vertex_faces(mesh)
    if repeated.size:  # such a face uses one of its edges twice: no intrinsic flip is defined across it
        raise RepeatedVertexFaceError(
            f"{describe_indices(repeated)} faces repeat a vertex (first: face {repeated[0]} = "
            f"{F[repeated[0]].tolist()}), "
            "which intrinsic edge flips cannot handle; drop them with spmorph.geometry.clean(mesh, "
            "degenerate='drop'), or use method='cotan' or 'tufted'",
            faces=repeated,
            vertices=np.unique(F[repeated]),
        )
    tri = intrinsic_delaunay(F, lengths, n, topology=mesh.edge_topology)
    log.debug("idt-cotan: %d intrinsic flips on %d edges", tri.n_flips, tri.n_edges)
    params["flips"] = tri.n_flips
    if tri.n_flips == 0:
        L, M = cotan_operator_matrices(
            F, np.asarray(mesh.edge_lengths), n, mass, mesh.edge_topology, degenerate
        )
    else:
        L, M = intrinsic_operator_matrices(tri, mass)
    return LaplaceOperator(L, M, "idt-cotan", params, dirichlet=dirichlet)


@register_operator(
    "tufted",
    summary="tufted-cover Laplacian for non-manifold meshes and point clouds (robust-laplacian library)",
    reference="Sharp & Crane 2020, 'A Laplacian for nonmanifold triangle meshes'",
    options=(
        Option.number(
            "mollify_factor",
            TUFTED_MOLLIFY_FACTOR,
            "intrinsic mollification: every edge is lengthened "
            "by up to this fraction of the mean edge length",
            minimum=0.0,
            maximum=1.0,
            examples=(0.0, 1e-3),
        ),
        Option.integer(
            "n_neighbors",
            None,
            "neighbours of each point's local triangulation",
            minimum=3,
            geometry=(PointCloud,),
            examples=(8, 20),
            default_doc=f"{_TUFTED_NEIGHBORS}",
        ),
    ),
    geometry=(TriMesh, PointCloud),
)
def _tufted(
    geometry: TriMesh | PointCloud, *, mollify_factor: float, n_neighbors: int | None
) -> LaplaceOperator:
    """Sharp & Crane's tufted-cover Laplacian, built by the ``robust-laplacian`` library.

    For a mesh, the intrinsic Delaunay cotangent Laplacian of its tufted
    cover (every face doubled into a front and a back, glued along edges,
    which makes any triangle soup an edge-manifold), after intrinsic
    mollification of the lengths by ``mollify_factor`` times the mean edge
    length; for a point cloud, the same on the union of local Delaunay
    triangulations of each point's ``n_neighbors`` nearest neighbours.  The
    mass is lumped (diagonal).  robust-laplacian already returns ``L``
    positive semi-definite (the opposite of libigl's sign) and its total
    mass is the surface area; spmorph passes both through unchanged.  A
    point cloud is centred on its mean first, because robust-laplacian's
    point-cloud operator changes when the cloud is translated.  It also
    depends on the order of the points (its union of local triangulations
    does: three random reorderings of 2,000 points changed ``Δf`` by 14–18 %
    of its largest value) and, with few neighbours (``n_neighbors`` of 8),
    on the cloud's orientation; no canonical order of the points is both
    rotation-invariant and stable, so those remain.

    References
    ----------
    N. Sharp and K. Crane, "A Laplacian for nonmanifold triangle meshes",
    Computer Graphics Forum 39(5), 2020.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(2), "tufted")
    >>> bool(abs(op.stiffness.sum()) < 1e-9), round(op.total_mass, 2)
    (True, 12.33)
    """
    rl = require("robust_laplacian", "pointcloud", purpose="the tufted-cover Laplacian (method='tufted')")
    factor = mollify_factor
    if isinstance(geometry, PointCloud):
        k = _TUFTED_NEIGHBORS if n_neighbors is None else n_neighbors
        if not k < geometry.n_points:
            given = "" if n_neighbors is not None else " (the default)"
            raise OptionError(
                f"n_neighbors must be fewer than the {geometry.n_points} points; got {k}{given}: "
                f"pass n_neighbors between 3 and {geometry.n_points - 1}"
            )
        if geometry.dimension != 3:
            raise OptionError(
                f"the tufted Laplacian needs points in R^3; these are in R^{geometry.dimension}"
            )
        with _library_errors("the points' local triangulations", "points (coincident, collinear or coplanar "
                             "neighbourhoods); drop duplicate points, or use method='burago'"):
            # centred: robust-laplacian's local triangulations depend on where the cloud sits (1.1.0: a shift
            # by (3, -1, 2) changed Δf by up to 69 % of its largest value on 2,000 random points of the unit
            # sphere)
            P = np.array(geometry.points, dtype=np.float64)
            L, M = rl.point_cloud_laplacian(P - P.mean(axis=0), factor, int(k))
        params: dict[str, object] = {"mollify_factor": factor, "n_neighbors": int(k)}
    else:
        if geometry.n_faces == 0:
            raise MeshError("the mesh has no faces, so the tufted Laplacian has nothing to integrate over")
        unused = np.flatnonzero(
            np.bincount(np.asarray(geometry.faces).ravel(), minlength=geometry.n_vertices) == 0
        )
        if unused.size:  # robust-laplacian would give them L_ii = 1 and a tiny mass: a spurious eigenvalue
            raise UnreferencedVertexError(
                f"{describe_indices(unused)} vertices are used by no face, so they get no area in the tufted "
                "Laplacian; drop them with spmorph.geometry.clean(mesh)", vertices=unused)
        with _library_errors("the mesh's tufted cover", "mesh; repair it with spmorph.geometry.clean(mesh, "
                             "degenerate='drop')"):
            L, M = rl.mesh_laplacian(np.array(geometry.vertices, dtype=np.float64),
                                     np.array(geometry.faces, dtype=np.int64), factor)
        params = {"mollify_factor": factor}
    mass = np.asarray(sp.csr_array(M).diagonal())
    bad = np.flatnonzero(~(mass > 0))
    if bad.size:
        raise MeshError(
            f"{describe_indices(bad)} vertices get no positive area in the tufted Laplacian, so its "
            "mass matrix is singular (degenerate input): raise mollify_factor",
            vertices=bad,
        )
    stiffness = sp.csr_array(L)
    if not np.all(np.isfinite(stiffness.data)):
        raise MeshError(
            "the tufted Laplacian has non-finite entries (degenerate input): raise mollify_factor"
        )
    return LaplaceOperator(stiffness, diagonal(mass), "tufted", params)


@contextmanager
def _library_errors(what: str, advice: str) -> Iterator[None]:
    """robust-laplacian's assertion failures (C++ RuntimeError) as a one-line :class:`MeshError`."""
    try:
        yield
    except RuntimeError as exc:
        detail = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        detail = detail.split(" - ")[-1]  # "GC_SAFETY_ASSERT FAILURE from <file>:<line> - <what failed>"
        raise MeshError(f"robust-laplacian could not build {what} ({detail}): degenerate {advice}") from None

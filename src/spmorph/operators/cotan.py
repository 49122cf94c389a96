"""Cotangent stiffness and the mass matrices that go with it.

Every function here is written on edge lengths (intrinsic geometry), with a
thin wrapper from positions, so that intrinsic operators (intrinsic Delaunay,
mollified meshes) reuse them.  Corner convention as in
:mod:`spmorph.geometry.measures`: ``lengths[f, c]`` is the edge opposite corner ``c``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
import scipy.sparse as sp

from .._typing import DEGENERATE_POLICIES, DegeneratePolicy, Faces, FloatArray
from ..errors import DegenerateFaceError, MeshError, check_choice, describe_indices
from ..geometry import TriMesh
from ..geometry.arrays import scatter_sum
from ..geometry.measures import (
    DEGENERATE_RTOL,
    areas_and_longest,
    corner_areas,
    degenerate_mask,
    edge_lengths,
)
from ..geometry.topology import EdgeTopology, edge_topology
from ._assembly import diagonal, edge_sums, symmetric_from_edges
from ._registry import BOUNDARY, DEGENERATE, Option, dirichlet_vertices, register_operator
from .base import LaplaceOperator

__all__ = [
    "MassKind",
    "MASS_KINDS",
    "FaceTerms",
    "face_terms",
    "prepare_lengths",
    "cotan_stiffness",
    "cotan_stiffness_from_lengths",
    "mass_matrix",
    "mass_matrix_from_lengths",
    "MASS",
]

MassKind = Literal["identity", "barycentric", "voronoi", "mixed", "fem", "lumped"]
MASS_KINDS: tuple[str, ...] = get_args(MassKind)

#: ``mass``: the mass matrix of the cotangent operators (see :func:`mass_matrix_from_lengths`).
MASS = Option.choice(
    "mass",
    MASS_KINDS,
    "mixed",
    "the mass matrix: M = I, a third of each face's area, circumcentric cells, Meyer's mixed area, "
    "the consistent linear-FEM mass, or its row sums",
)



def prepare_lengths(
    lengths: FloatArray, degenerate: DegeneratePolicy = "raise", *, delta: float = 1e-4
) -> FloatArray:
    """Edge lengths for a degenerate-face policy: mollified for ``"mollify"``, unchanged otherwise.

    ``"mollify"`` adds the smallest constant ``ε`` to every length such that
    each triangle inequality holds with margin ``δ = delta · mean length``
    (intrinsic mollification, Sharp & Crane 2020); ``"raise"`` and
    ``"clamp"`` act in :func:`face_terms`.

    Parameters
    ----------
    lengths : (m, 3) array of float
    degenerate : {"raise", "clamp", "mollify"}, optional
    delta : float, optional
        The margin as a fraction of the mean edge length.

    Returns
    -------
    (m, 3) ndarray of float64

    Raises
    ------
    OptionError
        An unknown policy.

    References
    ----------
    N. Sharp and K. Crane, "A Laplacian for nonmanifold triangle meshes",
    Computer Graphics Forum 39(5), 2020 (§4.5, intrinsic mollification).
    """
    check_choice("degenerate policy", degenerate, DEGENERATE_POLICIES)
    L = np.asarray(lengths, dtype=np.float64)
    if L.shape[0] == 0 or degenerate != "mollify":
        return L
    d = delta * float(L.mean())
    slack = L.sum(axis=1, keepdims=True) - 2.0 * L  # l_j + l_k - l_i
    return L + max(0.0, float(np.max(d - slack)))


@dataclass(frozen=True)
class FaceTerms:
    """Per-face quantities every cotangent-type operator needs, computed once from lengths."""

    lengths: FloatArray
    """(m, 3) length of the edge opposite each corner."""
    squared: FloatArray
    """(m, 3) squared lengths."""
    areas: FloatArray
    """(m,) areas (Kahan's Heron), bounded below by ``DEGENERATE_RTOL · l_max²``."""
    cot: FloatArray
    """(m, 3) cotangent of each corner angle."""


def face_terms(
    lengths: FloatArray, *, degenerate: DegeneratePolicy = "clamp", faces: Faces | None = None
) -> FaceTerms:
    """Areas and cotangents from edge lengths: ``cot αᵢ = (lⱼ² + lₖ² − lᵢ²) / (4A)``.

    A face with ``A <= DEGENERATE_RTOL · l_max²`` is degenerate: ``"raise"``
    raises :class:`~spmorph.errors.DegenerateFaceError` naming it (and its
    vertices when ``faces`` is given); otherwise its area is bounded below
    by that value, which keeps the cotangents finite.

    Parameters
    ----------
    lengths : (m, 3) array of float
        The length of the edge opposite each corner.
    degenerate : {"raise", "clamp", "mollify"}, optional
        ``"mollify"`` acts in :func:`prepare_lengths`; here it floors like ``"clamp"``.
    faces : (m, 3) array of int, optional
        For the vertices named in the error.

    Returns
    -------
    FaceTerms

    Raises
    ------
    DegenerateFaceError
        With ``degenerate="raise"``, naming the zero-area faces.
    """
    L = np.asarray(lengths, dtype=np.float64)
    area, longest = areas_and_longest(L)
    floor = DEGENERATE_RTOL * longest * longest
    if degenerate == "raise":
        bad = np.flatnonzero(degenerate_mask(area, longest))
        if bad.size:
            raise DegenerateFaceError(
                f"{describe_indices(bad)} faces have zero area, so their cotangents are infinite; "
                "pass degenerate='mollify' (or 'clamp'), or drop them with "
                "spmorph.geometry.clean(mesh, degenerate='drop')",
                faces=bad,
                vertices=np.unique(faces[bad]) if faces is not None else (),
            )
    area = np.maximum(area, floor)
    sq = L * L
    total = sq[:, 0] + sq[:, 1] + sq[:, 2]
    cot = (total[:, None] - 2.0 * sq) / (4.0 * area[:, None])
    return FaceTerms(L, sq, area, cot)


def cotan_stiffness_from_lengths(
    faces: Faces, lengths: FloatArray, n: int, *, topology: EdgeTopology | None = None
) -> sp.csr_array:
    """Cotangent stiffness from edge lengths: ``L_ij = −(cot α_ij + cot β_ij) / 2``.

    Parameters
    ----------
    faces : (m, 3) ndarray of int64
    lengths : (m, 3) ndarray of float64
        Length of the edge opposite each corner; zero-area faces are clamped
        (see :func:`face_terms`).
    n : int
        Number of vertices.
    topology : EdgeTopology, optional
        The mesh's edges (``TriMesh.edge_topology``), computed if not given.

    Returns
    -------
    (n, n) csr_array
        Symmetric, rows summing to zero, diagonal ``Σ_j (cot α_ij + cot β_ij) / 2``;
        positive semi-definite (positive definite off constants) whenever
        the cotangent weights are non-negative, e.g. on a Delaunay mesh.
        libigl's ``cotmatrix`` is ``−L``.

    References
    ----------
    U. Pinkall and K. Polthier, "Computing discrete minimal surfaces and
    their conjugates", Experimental Mathematics 2(1), 1993.
    """
    topo = topology if topology is not None else edge_topology(faces, n)
    return _stiffness(faces, face_terms(lengths), n, topo)


def _stiffness(faces: Faces, terms: FaceTerms, n: int, topo: EdgeTopology) -> sp.csr_array:
    w = edge_sums(topo.face_edges, 0.5 * terms.cot, topo.edges.shape[0])
    w[topo.laplacian_pattern.loops] = (
        0.0  # a loop (i, i) adds w (f_i - f_i)² = 0 to the energy, whatever w is
    )
    diag = scatter_sum(topo.edges, np.repeat(w, 2), n)
    return symmetric_from_edges(topo.laplacian_pattern, -w, diag)


def cotan_stiffness(
    vertices: FloatArray, faces: Faces, *, degenerate: DegeneratePolicy = "raise"
) -> sp.csr_array:
    """Cotangent stiffness from positions (see :func:`cotan_stiffness_from_lengths`).

    Parameters
    ----------
    vertices : (n, 3) array of float
    faces : (m, 3) array of int
    degenerate : {"raise", "clamp", "mollify"}, optional
        What to do with zero-area faces (see :func:`face_terms`).

    Returns
    -------
    (n, n) scipy.sparse.csr_array
        ``L``, symmetric positive semi-definite.

    Examples
    --------
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> cotan_stiffness(V, np.array([[0, 1, 2]])).toarray().round(12) + 0.0
    array([[ 1. , -0.5, -0.5],
           [-0.5,  0.5,  0. ],
           [-0.5,  0. ,  0.5]])
    """
    n = vertices.shape[0]
    terms = face_terms(
        prepare_lengths(edge_lengths(vertices, faces), degenerate), degenerate=degenerate, faces=faces
    )
    return _stiffness(faces, terms, n, edge_topology(faces, n))


def _corner_areas(terms: FaceTerms, kind: str) -> FloatArray:
    """Each corner's share of its face's area, ``(m, 3)``, for the lumped masses."""
    return corner_areas(terms.areas, terms.squared, terms.cot, "barycentric" if kind == "lumped" else kind)


def _mass(faces: Faces, terms: FaceTerms, n: int, kind: str, topo: EdgeTopology | None) -> sp.csr_array:
    check_choice("mass", kind, MASS_KINDS)
    if kind == "identity":
        return diagonal(np.ones(n))
    if kind == "fem":
        topo = topo if topo is not None else edge_topology(faces, n)
        off = edge_sums(
            topo.face_edges, np.repeat(terms.areas[:, None] / 12.0, 3, axis=1), topo.edges.shape[0]
        )
        diag = scatter_sum(faces, np.repeat(terms.areas / 6.0, 3), n)
        _refuse_arealess(diag, kind)  # a vertex in no face has a zero row: M would be singular
        return symmetric_from_edges(topo.laplacian_pattern, off, diag)
    vertex_area = scatter_sum(faces, _corner_areas(terms, kind), n)
    _refuse_arealess(vertex_area, kind)
    return diagonal(vertex_area)


def _refuse_arealess(vertex_area: FloatArray, kind: str) -> None:
    bad = np.flatnonzero(vertex_area <= 0)
    if bad.size:
        hint = " (use mass='mixed', which stays positive on obtuse triangles)" if kind == "voronoi" else ""
        raise MeshError(
            f"{describe_indices(bad)} vertices get no positive {kind} area, so the mass matrix is "
            f"singular{hint}; unreferenced vertices can be dropped with spmorph.geometry.clean(mesh)",
            vertices=bad,
        )


def mass_matrix_from_lengths(
    faces: Faces,
    lengths: FloatArray,
    n: int,
    kind: MassKind = "mixed",
    *,
    topology: EdgeTopology | None = None,
) -> sp.csr_array:
    """A mass matrix from edge lengths.

    Parameters
    ----------
    faces : (m, 3) array of int
    lengths : (m, 3) array of float
        The length of the edge opposite each corner.
    n : int
        Number of vertices.
    kind : {"identity", "barycentric", "voronoi", "mixed", "fem", "lumped"}
        ``identity``: ``M = I`` (the "sym-cot" operator of Dyer et al.).
        ``barycentric``: a third of each incident triangle's area ("bary-cot").
        ``voronoi``: circumcentric cells, ``(1/8) Σ (cot α + cot β) |e|²``;
        obtuse triangles give negative shares and can make a cell negative
        (an error is raised then).
        ``mixed``: Meyer et al. (2002): Voronoi for non-obtuse triangles; for
        an obtuse one, half its area to the obtuse vertex and a quarter to
        each other one; always positive.
        ``fem``: the consistent linear-FEM mass, ``A/6`` on the diagonal and
        ``A/12`` off it per triangle (not diagonal).
        ``lumped``: the row sums of ``fem``, which equal ``barycentric``.
    topology : EdgeTopology, optional
        The mesh's edges (needed by ``fem``; built when not given).

    Returns
    -------
    (n, n) scipy.sparse.csr_array

    Raises
    ------
    MeshError
        A vertex without area (``voronoi`` on obtuse triangles, a vertex in no face).

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete
    differential-geometry operators for triangulated 2-manifolds",
    Visualization and Mathematics III, 2003 (2002 preprint).
    R. Dyer, H. Zhang and T. Möller, "An investigation of the spectral
    robustness of mesh Laplacians", Computers & Graphics, 2007.
    """
    return _mass(faces, face_terms(lengths), n, kind, topology)


def mass_matrix(vertices: FloatArray, faces: Faces, kind: MassKind = "mixed") -> sp.csr_array:
    """A mass matrix from positions (see :func:`mass_matrix_from_lengths`).

    Parameters
    ----------
    vertices : (n, 3) array of float
    faces : (m, 3) array of int
    kind : {"identity", "barycentric", "voronoi", "mixed", "fem", "lumped"}, optional

    Returns
    -------
    (n, n) scipy.sparse.csr_array

    Examples
    --------
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> mass_matrix(V, np.array([[0, 1, 2]]), "mixed").diagonal()
    array([0.25 , 0.125, 0.125])
    """
    return mass_matrix_from_lengths(faces, edge_lengths(vertices, faces), vertices.shape[0], kind)


def cotan_operator_matrices(
    faces: Faces, lengths: FloatArray, n: int, kind: MassKind, topology: EdgeTopology,
    degenerate: DegeneratePolicy = "raise",
) -> tuple[sp.csr_array, sp.csr_array]:
    """Stiffness and mass sharing one computation of the per-face terms."""
    terms = face_terms(prepare_lengths(lengths, degenerate), degenerate=degenerate, faces=faces)
    return _stiffness(faces, terms, n, topology), _mass(faces, terms, n, kind, topology)


@register_operator(
    "cotan",
    summary="cotangent stiffness with a choice of mass matrix",
    reference="Pinkall & Polthier 1993 (stiffness); Meyer, Desbrun, Schröder & Barr 2002 (mixed area); "
    "Dyer, Zhang & Möller 2007 (sym-cot = identity, bary-cot = barycentric)",
    options=(MASS, BOUNDARY, DEGENERATE),
    manifold=True,
)
def _cotan(mesh: TriMesh, *, mass: MassKind, boundary: str, degenerate: DegeneratePolicy) -> LaplaceOperator:
    dirichlet = dirichlet_vertices(mesh, boundary)
    L, M = cotan_operator_matrices(np.asarray(mesh.faces), np.asarray(mesh.edge_lengths), mesh.n_vertices,
                                   mass, mesh.edge_topology, degenerate)
    params = {"mass": mass, "boundary": boundary, "degenerate": degenerate}
    return LaplaceOperator(L, M, "cotan", params, dirichlet=dirichlet)

"""Graph Laplacians of a mesh's edge graph (Kirchhoff and Tutte)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .._typing import IntArray
from ..errors import ArrayShapeError, MeshError, RepeatedVertexFaceError, describe_indices
from ..geometry import TriMesh
from ..geometry.topology import LaplacianPattern, laplacian_pattern
from ..geometry.validation import repeated_vertex_faces
from ._assembly import diagonal, symmetric_from_edges
from ._registry import BOUNDARY, dirichlet_vertices, register_operator
from .base import LaplaceOperator

__all__ = ["kirchhoff_stiffness", "tutte_mass", "degrees"]


def degrees(edges: IntArray, n: int) -> np.ndarray:
    """Vertex degrees of an undirected edge list, float64.

    Parameters
    ----------
    edges : (e, 2) array of int
    n : int

    Returns
    -------
    (n,) ndarray of float64
    """
    return np.bincount(edges.ravel(), minlength=n).astype(np.float64)


def kirchhoff_stiffness(edges: IntArray, n: int, *, pattern: LaplacianPattern | None = None) -> sp.csr_array:
    """The combinatorial (Kirchhoff) Laplacian ``D − A`` of the edge graph.

    Parameters
    ----------
    edges : (e, 2) ndarray of int64
        Unique undirected edges ``(i, j)``, ``i < j``, sorted (as ``TriMesh.edges``).
    n : int
        Number of vertices.
    pattern : LaplacianPattern, optional
        The CSR pattern of ``edges`` (``TriMesh.edge_topology.laplacian_pattern``), built if not given.

    Returns
    -------
    (n, n) scipy.sparse.csr_array

    References
    ----------
    G. Kirchhoff, 1847; as compared in R. Dyer, H. Zhang and T. Möller, "An
    investigation of the spectral robustness of mesh Laplacians", 2007.

    Examples
    --------
    >>> kirchhoff_stiffness(np.array([[0, 1], [1, 2]]), 3).toarray()
    array([[ 1., -1.,  0.],
           [-1.,  2., -1.],
           [ 0., -1.,  1.]])
    """
    if pattern is None:
        edges = _checked_edges(edges, n)
        pattern = laplacian_pattern(edges, n)
    return symmetric_from_edges(pattern, -np.ones(edges.shape[0]), degrees(edges, n))


def _checked_edges(edges: IntArray, n: int) -> IntArray:
    """``edges`` as ``TriMesh.edges`` has them (``i <= j``, unique, sorted, in ``0..n-1``), or an error."""
    E = np.asarray(edges)
    if E.ndim != 2 or E.shape[1] != 2 or not (E.size == 0 or np.issubdtype(E.dtype, np.integer)):
        raise ArrayShapeError(
            f"edges must be an (e, 2) array of vertex indices; got shape {E.shape}, dtype {E.dtype}"
        )
    E = E.astype(np.int64, copy=False)
    if E.size == 0:
        return E.reshape(0, 2)
    outside = np.flatnonzero(((E < 0) | (E >= n)).any(axis=1))
    if outside.size:
        raise ArrayShapeError(f"edges {describe_indices(outside)} refer to vertices outside 0..{n - 1}")
    keys = E[:, 0] * np.int64(n) + E[:, 1]
    if np.any(E[:, 0] > E[:, 1]) or np.any(np.diff(keys) <= 0):
        raise ArrayShapeError(
            "edges must be unique pairs (i, j) with i <= j, sorted (as TriMesh.edges gives them)"
        )
    return E


def tutte_mass(edges: IntArray, n: int) -> sp.csr_array:
    """``M = D`` (vertex degrees), which makes ``L φ = λ M φ`` the Tutte Laplacian ``D⁻¹(D − A)``.

    Parameters
    ----------
    edges : (e, 2) array of int
    n : int

    Returns
    -------
    (n, n) scipy.sparse.csr_array
        Diagonal.

    References
    ----------
    W. T. Tutte, "How to draw a graph", 1963; Dyer, Zhang & Möller 2007.
    """
    deg = degrees(edges, n)
    bad = np.flatnonzero(deg == 0)
    if bad.size:
        raise MeshError(
            f"{describe_indices(bad)} vertices have no edges, so the Tutte mass D is singular; "
            "drop them with spmorph.geometry.clean(mesh)",
            vertices=bad,
        )
    return diagonal(deg)


def _graph_operator(mesh: TriMesh, method: str, boundary: str) -> LaplaceOperator:
    F = mesh.faces
    repeated = repeated_vertex_faces(mesh)
    if repeated.size:  # their "edges" would be self-loops of the graph
        raise RepeatedVertexFaceError(
            f"{describe_indices(repeated)} faces repeat a vertex (first: face {repeated[0]} = "
            f"{F[repeated[0]].tolist()}), which makes self-loops in the edge graph; drop them with "
            "spmorph.geometry.clean(mesh, degenerate='drop')",
            faces=repeated, vertices=np.unique(F[repeated]),
        )
    n, edges = mesh.n_vertices, np.asarray(mesh.edges)
    L = kirchhoff_stiffness(edges, n, pattern=mesh.edge_topology.laplacian_pattern)
    M = tutte_mass(edges, n) if method == "tutte" else diagonal(np.ones(n))
    return LaplaceOperator(L, M, method, {"boundary": boundary}, dirichlet=dirichlet_vertices(mesh, boundary))


@register_operator(
    "kirchhoff",
    summary="combinatorial graph Laplacian D - A of the edge graph, M = I",
    reference="Kirchhoff 1847; Dyer, Zhang & Möller 2007",
    options=(BOUNDARY,),
)
def _kirchhoff(mesh: TriMesh, *, boundary: str) -> LaplaceOperator:
    return _graph_operator(mesh, "kirchhoff", boundary)


@register_operator(
    "tutte",
    summary="graph Laplacian D - A with M = D, i.e. the Tutte Laplacian D^-1 (D - A)",
    reference="Tutte 1963; Dyer, Zhang & Möller 2007",
    options=(BOUNDARY,),
)
def _tutte(mesh: TriMesh, *, boundary: str) -> LaplaceOperator:
    return _graph_operator(mesh, "tutte", boundary)

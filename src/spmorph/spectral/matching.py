"""Eigenfunctions across meshes: transfer, eigenspace comparison and matching.

To compare the eigenfunctions of two meshes of one shape, bring them onto
one mesh first (:func:`transfer_matrix`: the identity for meshes that share
their vertices, closest points on the source surface otherwise), then

* compare eigenspaces, not single vectors (:func:`compare_eigenspaces`):
  near-degenerate eigenvalues are grouped and the principal angles between
  the grouped spaces are basis-independent;
* match eigenfunctions one to one (:func:`match_eigenvectors`): a Hungarian
  assignment on the overlaps ``|⟨φ_i, ψ_j⟩_M|`` that reports order swaps
  (a match outside the eigenspace) and sign flips.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree

from .._typing import FloatArray, IntArray
from ..errors import ArrayShapeError
from ..geometry import TriMesh
from .spectrum import group_eigenvalues
from .subspaces import principal_angles

__all__ = [
    "ClosestPoints",
    "closest_points",
    "transfer_matrix",
    "EigenspaceComparison",
    "compare_eigenspaces",
    "EigenMatching",
    "match_eigenvectors",
]


# -- transfer --------------------------------------------------------------------


@dataclass(frozen=True)
class ClosestPoints:
    """Closest points on a triangle mesh: face, barycentric coordinates, distance, position."""

    faces: IntArray
    barycentric: FloatArray
    distances: FloatArray
    points: FloatArray


def _closest_on_triangles(p: FloatArray, a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
    """Barycentric coordinates ``(u, v, w)`` of the point of triangle abc closest to p (row-wise).

    The Voronoi-region case analysis of Ericson, "Real-Time Collision
    Detection" (2005), §5.1.5, vectorized; degenerate triangles fall back to
    their closest edge point.
    """
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    out = np.zeros((p.shape[0], 3))
    done = np.zeros(p.shape[0], dtype=bool)

    def put(mask: np.ndarray, bary: np.ndarray) -> None:
        sel = mask & ~done
        out[sel] = bary[sel]
        done[sel] = True

    with np.errstate(divide="ignore", invalid="ignore"):
        one, zero = np.ones_like(d1), np.zeros_like(d1)
        put((d1 <= 0) & (d2 <= 0), np.stack([one, zero, zero], 1))
        put((d3 >= 0) & (d4 <= d3), np.stack([zero, one, zero], 1))
        put((d6 >= 0) & (d5 <= d6), np.stack([zero, zero, one], 1))
        t = d1 / (d1 - d3)
        put((vc <= 0) & (d1 >= 0) & (d3 <= 0), np.stack([1 - t, t, zero], 1))
        t = d2 / (d2 - d6)
        put((vb <= 0) & (d2 >= 0) & (d6 <= 0), np.stack([1 - t, zero, t], 1))
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        put((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), np.stack([zero, 1 - t, t], 1))
        s = va + vb + vc
        inside = np.stack([va / s, vb / s, vc / s], 1)
    inside = np.where(np.isfinite(inside), inside, 1.0 / 3.0)
    put(np.ones_like(done), inside)
    return out


def closest_points(source: TriMesh, points: FloatArray) -> ClosestPoints:
    """The closest point on the surface of ``source`` to each of ``points``.

    Candidates come from a KD-tree on the face centroids (SciPy's
    ``cKDTree``): the 8 nearest centroids give an upper bound ``d`` on each
    point's distance, and every face whose centroid lies within ``d + R``
    (``R`` the largest centroid-to-corner distance) is then tested with an
    exact point-triangle projection, so the result is the exact closest
    point, not an approximation.

    Parameters
    ----------
    source : TriMesh
        The surface projected onto (it needs at least one face).
    points : (p, 3) array_like
        The query points, in the mesh's coordinates.

    Returns
    -------
    ClosestPoints
        ``faces`` (p,), ``barycentric`` (p, 3) (weights of the face's corners,
        in its vertex order), ``distances`` (p,) and ``points`` (p, 3).

    Raises
    ------
    ArrayShapeError
        When ``points`` is not ``(p, 3)`` or ``source`` has no faces.

    Examples
    --------
    >>> mesh = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> cp = closest_points(mesh, [[0.25, 0.25, 2.0]])
    >>> cp.barycentric.round(3).tolist(), float(cp.distances[0])
    ([[0.5, 0.25, 0.25]], 2.0)
    """
    P = np.asarray(points, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] != 3:
        raise ArrayShapeError(f"points must have shape (p, 3); got {P.shape}")
    V, F = np.asarray(source.vertices), np.asarray(source.faces)
    if F.shape[0] == 0:
        raise ArrayShapeError("the source mesh has no faces to project onto")
    A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    centroids = (A + B + C) / 3.0
    radius = float(np.sqrt(np.max(np.sum((np.stack([A, B, C]) - centroids) ** 2, axis=2))))
    tree = cKDTree(centroids)

    def evaluate(pi: IntArray, fi: IntArray) -> tuple[FloatArray, FloatArray]:
        bary = _closest_on_triangles(P[pi], A[fi], B[fi], C[fi])
        q = bary[:, :1] * A[fi] + bary[:, 1:2] * B[fi] + bary[:, 2:] * C[fi]
        return bary, np.linalg.norm(q - P[pi], axis=1)

    kk = min(8, F.shape[0])
    _, near = tree.query(P, k=kk)
    near = np.asarray(near).reshape(P.shape[0], kk)
    pi = np.repeat(np.arange(P.shape[0]), kk)
    _, dist = evaluate(pi, near.ravel())
    bound = dist.reshape(-1, kk).min(axis=1)
    lists = tree.query_ball_point(P, r=bound + radius + 1e-12 * (1.0 + bound))
    counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=P.shape[0])
    fi = np.fromiter((f for x in lists for f in x), dtype=np.int64, count=int(counts.sum()))
    pi = np.repeat(np.arange(P.shape[0]), counts)
    bary, dist = evaluate(pi, fi)
    order = np.lexsort((dist, pi))
    first = order[np.r_[True, pi[order][1:] != pi[order][:-1]]]
    faces, bary, dist = fi[first], bary[first], dist[first]
    q = np.einsum("ij,ijk->ik", bary, np.stack([A[faces], B[faces], C[faces]], axis=1))
    return ClosestPoints(faces, bary, dist, q)


def transfer_matrix(source: TriMesh, target: TriMesh | FloatArray) -> sp.csr_array:
    """The sparse ``(p, n_source)`` matrix that carries vertex functions of ``source`` to ``target``.

    ``W @ f`` evaluates the piecewise-linear function ``f`` of the source at
    the closest point on the source surface of each target vertex (or
    point), by barycentric interpolation (:func:`closest_points`).  When the
    target has the very vertices of the source (edge flips), ``W`` is the
    identity.

    Parameters
    ----------
    source : TriMesh
        The mesh whose vertex functions are carried over.
    target : TriMesh or (p, 3) array_like
        The mesh (its vertices) or the points the functions are evaluated at.

    Returns
    -------
    (p, n_source) scipy.sparse.csr_array
        Row ``i`` holds the barycentric weights (summing to 1) of the source
        vertices of the face closest to target point ``i``.

    Raises
    ------
    ArrayShapeError
        As :func:`closest_points`.

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> fine = shapes.icosphere(3)
    >>> W = transfer_matrix(fine, fine)
    >>> bool(abs(W - sp.eye_array(fine.n_vertices)).max() == 0)
    True
    """
    points = target.vertices if isinstance(target, TriMesh) else np.asarray(target, dtype=np.float64)
    n = source.n_vertices
    if (isinstance(target, TriMesh) and target.n_vertices == n
            and np.array_equal(target.vertices, source.vertices)):
        return sp.eye_array(n, format="csr")
    cp = closest_points(source, points)
    F = np.asarray(source.faces)[cp.faces]
    rows = np.repeat(np.arange(cp.faces.size), 3)
    W = sp.csr_array((cp.barycentric.ravel(), (rows, F.ravel())), shape=(cp.faces.size, n))
    W.sum_duplicates()
    return W


# -- eigenspaces -------------------------------------------------------------------


@dataclass(frozen=True)
class EigenspaceComparison:
    """Principal angles between grouped eigenspaces of two sets of eigenfunctions on one mesh.

    Attributes
    ----------
    groups : list of (g,) ndarray of int64
        The eigenspaces: index groups of near-degenerate reference eigenvalues.
    angles : list of (g,) ndarray
        Principal angles (radians, ascending) between ``span(reference[:, g])``
        and ``span(target[:, g])`` for each group.
    complete : (len(groups),) ndarray of bool
        False for a last group that reaches the end of the computed range
        (its eigenspace may continue past ``k``; its angles are then not
        meaningful).
    """

    groups: list[IntArray]
    angles: list[FloatArray]
    complete: np.ndarray

    @property
    def max_angles(self) -> FloatArray:
        """(len(groups),) the largest principal angle of each group (radians)."""
        return np.array([float(a.max()) if a.size else 0.0 for a in self.angles])


def _check_pair(reference: FloatArray, target: FloatArray) -> tuple[FloatArray, FloatArray]:
    A = np.asarray(reference, dtype=np.float64)
    B = np.asarray(target, dtype=np.float64)
    if A.ndim != 2 or B.ndim != 2 or A.shape[0] != B.shape[0]:
        raise ArrayShapeError(f"reference and target must be (n, k) arrays on one mesh; got {A.shape} "
                              f"and {B.shape}")
    return A, B


def compare_eigenspaces(
    reference: FloatArray,
    target: FloatArray,
    eigenvalues: FloatArray,
    *,
    mass: sp.sparray | None = None,
    rtol: float = 1e-2,
) -> EigenspaceComparison:
    """Principal angles between the eigenspaces of ``reference`` and the same index ranges of ``target``.

    Parameters
    ----------
    reference : (n, k) ndarray
        Reference eigenfunctions (e.g. of the finest mesh, transferred here).
    target : (n, k') ndarray, k' >= k
        Eigenfunctions of this mesh, in ascending eigenvalue order.
    eigenvalues : (k,) ndarray
        The reference eigenvalues, grouped by :func:`group_eigenvalues` with
        ``rtol``.
    mass : (n, n) sparse, optional
        The inner product (this mesh's mass matrix); Euclidean if omitted.
    rtol : float, default 1e-2
        The relative eigenvalue gap that still joins one eigenspace (1 %: a
        mesh splits an exact degeneracy by about its discretization error).

    Returns
    -------
    EigenspaceComparison
        The groups, each group's principal angles and whether it is complete.

    Raises
    ------
    ArrayShapeError
        When the arrays are not on one mesh, ``eigenvalues`` does not have one
        entry per reference column, or ``target`` has fewer columns.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> Q, _ = np.linalg.qr(rng.normal(size=(20, 4)))
    >>> R = Q.copy()
    >>> R[:, 1:] = Q[:, 1:] @ np.linalg.qr(rng.normal(size=(3, 3)))[0]   # another basis of the 3-d space
    >>> cmp = compare_eigenspaces(Q, R, np.array([1.0, 2.0, 2.0, 2.0]))
    >>> [g.tolist() for g in cmp.groups], bool(cmp.max_angles.max() < 1e-7)
    ([[0], [1, 2, 3]], True)
    """
    A, B = _check_pair(reference, target)
    lam = np.asarray(eigenvalues, dtype=np.float64).ravel()
    if lam.size != A.shape[1] or B.shape[1] < A.shape[1]:
        raise ArrayShapeError(
            f"need one eigenvalue per reference column ({A.shape[1]}) and at least as many target columns; "
            f"got {lam.size} eigenvalues and {B.shape[1]} target columns")
    groups = group_eigenvalues(lam, rtol=rtol)
    angles = [principal_angles(A[:, g], B[:, g], mass=mass) for g in groups]
    complete = np.array([g[-1] < lam.size - 1 for g in groups])
    if complete.size:
        complete[:-1] = True
    return EigenspaceComparison(groups, angles, complete)


# -- matching ---------------------------------------------------------------------


@dataclass(frozen=True)
class EigenMatching:
    """A one-to-one matching of reference eigenfunctions to target eigenfunctions.

    Attributes
    ----------
    permutation : (k,) ndarray of int64
        ``permutation[i]``: the target index matched to reference ``i``.
    signs : (k,) ndarray of float64
        ±1: ``signs[i] * target[:, permutation[i]]`` points like ``reference[:, i]``.
    overlaps : (k,) ndarray
        ``|⟨φ_i, ψ_permutation[i]⟩_M|`` of the M-normalized functions (1: identical up to sign).
    groups : list of ndarray of int64
        Eigenspaces of the reference (index groups); a match inside the own
        group is a change of basis, not a swap.
    swapped : (k,) ndarray of bool
        ``permutation[i]`` outside the eigenspace of ``i``: an order swap.
    sign_flipped : (k,) ndarray of bool
        ``signs[i] < 0`` for ``i`` in a one-dimensional eigenspace, swapped
        or not (in a degenerate space a sign is not defined).
    """

    permutation: IntArray
    signs: FloatArray
    overlaps: FloatArray
    groups: list[IntArray]
    swapped: np.ndarray
    sign_flipped: np.ndarray

    @property
    def n_swaps(self) -> int:
        """Reference eigenfunctions matched outside their eigenspace."""
        return int(np.count_nonzero(self.swapped))

    @property
    def n_sign_flips(self) -> int:
        """Eigenfunctions of one-dimensional eigenspaces matched with a negative sign."""
        return int(np.count_nonzero(self.sign_flipped))

    def swaps(self) -> list[tuple[int, int]]:
        """The swapped pairs ``(reference index, target index)``.

        Returns
        -------
        list of (int, int)
            One pair per swapped reference index, ascending.
        """
        return [(int(i), int(self.permutation[i])) for i in np.flatnonzero(self.swapped)]

    def apply(self, target: FloatArray) -> FloatArray:
        """Target columns reordered and re-signed to line up with the reference.

        Parameters
        ----------
        target : (n, k') array of float
            The target eigenfunctions that were matched (or values in their
            column order).

        Returns
        -------
        (n, k) ndarray
            Column ``i`` is ``signs[i] * target[:, permutation[i]]``.
        """
        return np.asarray(target)[:, self.permutation] * self.signs


def _m_normalized(X: FloatArray, mass: sp.sparray | None) -> FloatArray:
    MX = X if mass is None else mass @ X
    norms = np.sqrt(np.maximum(np.einsum("ij,ij->j", X, MX), 1e-300))
    return X / norms


def match_eigenvectors(
    reference: FloatArray,
    target: FloatArray,
    *,
    mass: sp.sparray | None = None,
    eigenvalues: FloatArray | None = None,
    rtol: float = 1e-2,
) -> EigenMatching:
    """Match each reference eigenfunction to a distinct target eigenfunction.

    The assignment maximizes ``Σ_i |⟨φ_i, ψ_π(i)⟩_M|`` (the columns
    normalized in the M-norm) with the Hungarian algorithm
    (:func:`scipy.optimize.linear_sum_assignment`); the sign of each matched
    inner product is the sign flip.

    Parameters
    ----------
    reference : (n, k) ndarray
        The reference eigenfunctions, one per column.
    target : (n, k') ndarray, k' >= k
        The eigenfunctions matched to them, on the same mesh (transfer one
        first with :func:`transfer_matrix`).
    mass : (n, n) sparse, optional
        The inner product; Euclidean if omitted.
    eigenvalues : (k,) ndarray, optional
        Reference eigenvalues, to tell order swaps from changes of basis in a
        degenerate eigenspace (grouped with ``rtol``); without them every
        eigenvalue is its own group.
    rtol : float, default 1e-2
        The relative eigenvalue gap that still joins one eigenspace.

    Returns
    -------
    EigenMatching
        The permutation, signs, overlaps and the swaps and sign flips found.

    Raises
    ------
    ArrayShapeError
        When the arrays are not on one mesh, ``target`` has fewer than ``k``
        columns or ``eigenvalues`` does not have ``k`` entries.

    References
    ----------
    H. W. Kuhn, "The Hungarian method for the assignment problem", 1955;
    eigenvector matching across meshes as in V. Jain and H. Zhang,
    "Robust 3D shape correspondence in the spectral domain", SMI 2006.

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> Q, _ = np.linalg.qr(rng.normal(size=(30, 5)))
    >>> m = match_eigenvectors(Q, -Q[:, [0, 2, 1, 3, 4]])
    >>> m.permutation.tolist(), m.swaps(), m.n_sign_flips
    ([0, 2, 1, 3, 4], [(1, 2), (2, 1)], 5)
    """
    A, B = _check_pair(reference, target)
    k = A.shape[1]
    if B.shape[1] < k:
        raise ArrayShapeError(f"target needs at least {k} columns to match {k} reference ones; "
                              f"got {B.shape[1]}")
    An, Bn = _m_normalized(A, mass), _m_normalized(B, mass)
    C = An.T @ (Bn if mass is None else mass @ Bn)
    rows, cols = linear_sum_assignment(-np.abs(C))
    perm = np.empty(k, dtype=np.int64)
    perm[rows] = cols
    inner = C[np.arange(k), perm]
    signs = np.where(inner < 0, -1.0, 1.0)
    if eigenvalues is not None:
        lam = np.asarray(eigenvalues, dtype=np.float64).ravel()
        if lam.size != k:
            raise ArrayShapeError(f"eigenvalues must have one entry per reference column ({k}); "
                                  f"got {lam.size}")
        groups = group_eigenvalues(lam, rtol=rtol)
    else:
        groups = [np.array([i]) for i in range(k)]
    label = np.empty(max(k, int(perm.max(initial=0)) + 1), dtype=np.int64)
    label[:] = -1
    for g, idx in enumerate(groups):
        label[idx] = g
    swapped = label[perm] != label[:k]
    size = np.array([len(groups[label[i]]) for i in range(k)])
    sign_flipped = (signs < 0) & (size == 1)
    return EigenMatching(perm, signs, np.abs(inner), groups, swapped, sign_flipped)

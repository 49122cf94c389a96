"""Bilateral symmetry of surfaces: mid-sagittal planes, left–right correspondence, LSCM, templates.

Geometry only (no operators, no spectra): :mod:`spmorph.applications.symmetry`
builds the spectral measures on top of these.

* :func:`midsagittal_plane` estimates the plane of bilateral symmetry of a
  face (PCA initialisation refined by mirrored ICP against itself, or from
  landmarks), as a :class:`Plane` with a residual.
* :func:`mirror_correspondence` pairs each vertex with its mirror image, as a
  :class:`MirrorMap` (a given dense correspondence, mirrored closest points, or
  barycentric resampling through a least-squares conformal map).
* :func:`lscm` flattens a disk-like mesh conformally (Lévy et al. 2002).
* :func:`symmetric_template` averages a face (or a set in correspondence) with
  its mirror image; :func:`controlled_asymmetry` enlarges one side by ``p`` %;
  :func:`face_variants` makes a family of individual faces in correspondence.
* :func:`synthetic_face` is a generated, exactly symmetric face-like surface
  for tests and for studies without the sample data.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray, IntArray, RngLike
from ..errors import (
    ArrayShapeError,
    ConvergenceError,
    MeshError,
    OptionError,
    check_choice,
    check_integer,
    check_number,
    check_rng,
    describe_indices,
)
from .arrays import as_points
from .mesh import PointCloud, TriMesh

__all__ = [
    "Plane",
    "MirrorMap",
    "Parameterization",
    "CORRESPONDENCES",
    "fit_reflection",
    "midsagittal_plane",
    "mirror_correspondence",
    "symmetric_resample",
    "lscm",
    "symmetric_template",
    "symmetrize_faces",
    "controlled_asymmetry",
    "face_variants",
    "asymmetry_profile",
    "synthetic_face",
]

log = logging.getLogger(__name__)

Correspondence = Literal["dense", "closest", "lscm"]
CORRESPONDENCES: tuple[str, ...] = ("dense", "closest", "lscm")


# -- planes -----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Plane:
    """A plane ``{x : n · x = offset}`` with a unit normal, and how well it fits.

    Parameters
    ----------
    normal : (3,) ndarray of float64
        Unit normal (normalized on construction).
    offset : float
        Signed distance of the plane from the origin along ``normal``.
    residual : float
        RMS distance between the mirrored points and their matches (closest
        points, or the landmark partners) at the estimate, in mesh units;
        ``nan`` when the plane was not fitted.
    iterations : int
        ICP iterations used (0 for a closed-form or given plane).

    Examples
    --------
    >>> p = Plane([2.0, 0, 0], 1.0)          # the plane x = 0.5
    >>> p.reflect(np.array([[1.0, 2, 3]]))
    array([[0., 2., 3.]])
    """

    normal: FloatArray
    offset: float
    residual: float = float("nan")
    iterations: int = 0

    def __post_init__(self) -> None:
        n = np.asarray(self.normal, dtype=np.float64).reshape(-1)
        norm = float(np.linalg.norm(n)) if n.shape == (3,) else 0.0
        if n.shape != (3,) or not np.isfinite(norm) or norm == 0.0:
            raise ArrayShapeError(f"a plane normal must be a finite non-zero 3-vector; got {self.normal!r}")
        n = n / norm
        n.flags.writeable = False
        object.__setattr__(self, "normal", n)
        object.__setattr__(self, "offset", float(self.offset) / norm)

    @classmethod
    def from_point_normal(cls, point: FloatArray, normal: FloatArray, **kwargs: float) -> Plane:
        """The plane through ``point`` with ``normal``."""
        n = np.asarray(normal, dtype=np.float64)
        n = n / np.linalg.norm(n)
        return cls(n, float(n @ np.asarray(point, dtype=np.float64)), **kwargs)

    @property
    def point(self) -> FloatArray:
        """The point of the plane closest to the origin."""
        return self.offset * self.normal

    def signed_distance(self, points: FloatArray) -> FloatArray:
        """``n · x − offset`` for each row of ``(k, 3)`` points (positive on the normal's side)."""
        return as_points(points) @ self.normal - self.offset

    def reflect(self, points: FloatArray) -> FloatArray:
        """Mirror images ``x − 2 (n · x − offset) n`` of ``(k, 3)`` points."""
        P = as_points(points)
        return P - 2.0 * np.outer(P @ self.normal - self.offset, self.normal)

    def reflect_vectors(self, vectors: FloatArray) -> FloatArray:
        """Mirror images of direction vectors (the linear part of :meth:`reflect`)."""
        X = as_points(vectors, "vectors")
        return X - 2.0 * np.outer(X @ self.normal, self.normal)

    def angle_to(self, other: Plane) -> float:
        """Angle between the two normals in radians, ignoring their orientation (0 … π/2)."""
        return float(np.arccos(min(1.0, abs(float(self.normal @ other.normal)))))


def _coords(geometry: TriMesh | PointCloud | FloatArray) -> FloatArray:
    if isinstance(geometry, TriMesh):
        return np.asarray(geometry.vertices)
    if isinstance(geometry, PointCloud):
        return np.asarray(geometry.points)
    return as_points(geometry)


def fit_reflection(a: FloatArray, b: FloatArray, weights: FloatArray | None = None) -> tuple[FloatArray, float]:
    """The reflection plane that best maps points ``a`` onto their partners ``b`` (least squares).

    Minimizes ``Σ w_i |S(a_i) − b_i|²`` over reflections ``S`` (in any
    dimension ``d``; rows are points).  With midpoints ``m_i = (a_i + b_i)/2``,
    their weighted mean ``m̄`` and differences ``u_i = a_i − b_i``, the normal
    is the eigenvector of the smallest eigenvalue of
    ``Σ w_i [(m_i − m̄)(m_i − m̄)ᵀ − u_i u_iᵀ / 4]`` and the offset is ``n · m̄``
    (Combès et al. 2008).

    Returns
    -------
    normal : (d,) ndarray
        Unit normal, oriented so that the ``a`` points lie on average on its
        positive side where that is defined.
    offset : float

    References
    ----------
    B. Combès, R. Hennessy, J. Waddington, N. Roberts and S. Prima,
    "Automatic symmetry plane estimation of bilateral objects in point
    clouds", IEEE CVPR, 2008.

    Examples
    --------
    >>> a = np.array([[1.0, 0, 0], [2, 1, 0], [3, 0, 1]])
    >>> n, d = fit_reflection(a, a * [-1, 1, 1])
    >>> np.round(np.abs(n), 12) + 0.0, round(d, 12) + 0.0
    (array([1., 0., 0.]), 0.0)
    """
    A = np.asarray(a, dtype=np.float64)
    B = np.asarray(b, dtype=np.float64)
    if A.shape != B.shape or A.ndim != 2 or A.shape[0] == 0:
        raise ArrayShapeError(f"a and b must be (k, d) arrays of one shape; got {A.shape} and {B.shape}")
    w = np.ones(A.shape[0]) if weights is None else np.asarray(weights, dtype=np.float64)
    if w.shape != (A.shape[0],) or np.any(w < 0) or w.sum() <= 0:
        raise ArrayShapeError("weights must be (k,) non-negative with a positive sum")
    w = w / w.sum()
    mid, u = 0.5 * (A + B), A - B
    mbar = w @ mid
    C = mid - mbar
    K = (C * w[:, None]).T @ C - 0.25 * (u * w[:, None]).T @ u
    _, vecs = np.linalg.eigh(0.5 * (K + K.T))
    n = vecs[:, 0]
    if float(w @ u @ n) < 0:
        n = -n
    return n, float(n @ mbar)


def _pca_candidates(X: FloatArray) -> list[Plane]:
    c = X.mean(axis=0)
    _, _, axes = np.linalg.svd(X - c, full_matrices=False)
    return [Plane.from_point_normal(c, axes[i]) for i in range(3)]


def _mirror_rms(X: FloatArray, tree, plane: Plane, trim: float) -> tuple[float, FloatArray, IntArray]:  # noqa: ANN001
    d, idx = tree.query(plane.reflect(X))
    keep = _trimmed(d, trim)
    return float(np.sqrt(np.mean(d[keep] ** 2))), d, idx


def _trimmed(d: FloatArray, trim: float) -> np.ndarray:
    if trim <= 0:
        return np.ones(d.shape, dtype=bool)
    return d <= np.quantile(d, 1.0 - trim)


def midsagittal_plane(
    geometry: TriMesh | PointCloud | FloatArray,
    *,
    landmarks: FloatArray | IntArray | None = None,
    midline: FloatArray | IntArray | None = None,
    initial: Plane | None = None,
    refine: bool | None = None,
    trim: float = 0.1,
    max_iterations: int = 100,
    tol: float = 1e-10,
) -> Plane:
    """The plane of bilateral (mirror) symmetry of a face or another bilateral shape.

    Parameters
    ----------
    geometry : TriMesh, PointCloud or (n, 3) ndarray
        The points (a mesh's vertices).
    landmarks : (k, 2) int ndarray or (k, 2, 3) float ndarray, optional
        Bilateral landmark pairs (left, right), as vertex indices or
        coordinates (e.g. the outer eye corners, the mouth corners).
    midline : (j,) int ndarray or (j, 3) float ndarray, optional
        Landmarks on the midline (nasion, nose tip, chin), as indices or
        coordinates; each counts as a pair with itself.
    initial : Plane, optional
        Start ICP here instead of at the PCA planes.
    refine : bool, optional
        Refine by mirrored ICP; default: only when no landmarks are given
        (landmarks alone give the closed-form plane of :func:`fit_reflection`).
    trim : float
        Fraction of the worst mirrored closest-point matches left out of each
        ICP step and of the residual (the parts of a scan whose mirror image
        falls outside it), 0 … 0.5.
    max_iterations, tol : int, float
        ICP stops when the plane moves less than ``tol`` (relative to the
        size of the shape) or after ``max_iterations``.

    Returns
    -------
    Plane
        With ``residual`` the RMS distance between the mirrored points and
        their closest points (trimmed), or between the mirrored landmarks and
        their partners.

    Notes
    -----
    Without landmarks, the three planes through the centroid normal to the
    principal axes are tried and the one whose mirror image lies closest to
    the points is kept (a face is widest across and deepest front to back, so
    the symmetry plane is normal to one of them).  Each ICP step mirrors the
    points, matches each mirrored point to its closest point
    (``scipy.spatial.cKDTree``) and refits the reflection to the matched pairs
    in closed form (:func:`fit_reflection`), i.e. mirrored ICP of the shape
    against itself (Combès et al. 2008).

    Raises
    ------
    OptionError
        For a bad ``trim`` or too few landmarks.
    ConvergenceError
        When ICP has not settled after ``max_iterations``.

    References
    ----------
    B. Combès, R. Hennessy, J. Waddington, N. Roberts and S. Prima,
    "Automatic symmetry plane estimation of bilateral objects in point
    clouds", IEEE CVPR, 2008.
    P. J. Besl and N. D. McKay, "A method for registration of 3-D shapes",
    IEEE TPAMI 14(2), 1992.

    Examples
    --------
    >>> face = synthetic_face(16)
    >>> plane = midsagittal_plane(face)
    >>> np.round(np.abs(plane.normal), 6) + 0.0, round(plane.residual, 9) + 0.0
    (array([1., 0., 0.]), 0.0)
    """
    from scipy.spatial import cKDTree

    X = _coords(geometry)
    if X.shape[0] < 3:
        raise OptionError(f"a symmetry plane needs at least 3 points; got {X.shape[0]}")
    if not 0.0 <= trim <= 0.5:
        raise OptionError(f"trim must lie in [0, 0.5]; got {trim}")
    scale = float(np.linalg.norm(X.max(axis=0) - X.min(axis=0))) or 1.0
    plane: Plane | None = initial
    if landmarks is not None or midline is not None:
        a, b = _landmark_pairs(X, landmarks, midline)
        n, d = fit_reflection(a, b)
        plane = Plane(n, d, residual=float(np.sqrt(np.mean(np.sum((Plane(n, d).reflect(a) - b) ** 2, axis=1)))))
        if not refine:
            return plane
    tree = cKDTree(X)
    if plane is None:
        plane = min(_pca_candidates(X), key=lambda p: _mirror_rms(X, tree, p, trim)[0])
    for it in range(1, max_iterations + 1):
        _, dist, idx = _mirror_rms(X, tree, plane, trim)
        keep = _trimmed(dist, trim)
        # the pairs (x_i, closest point to its mirror image): S(x_i) ≈ x_idx
        n, d = fit_reflection(X[keep], X[idx[keep]])
        if n @ plane.normal < 0:
            n, d = -n, -d
        new = Plane(n, d)
        moved = float(np.linalg.norm(new.normal - plane.normal)) + abs(new.offset - plane.offset) / scale
        plane = new
        if moved <= tol:
            rms = _mirror_rms(X, tree, plane, trim)[0]
            return Plane(plane.normal, plane.offset, residual=rms, iterations=it)
    raise ConvergenceError(
        f"mirrored ICP did not settle in {max_iterations} iterations (last step {moved:.2e}); "
        "pass landmarks=, a better initial= plane, or a larger max_iterations",
        converged=0,
    )


def _landmark_pairs(X: FloatArray, landmarks: object, midline: object) -> tuple[FloatArray, FloatArray]:
    def landmark_coordinates(values: object, what: str) -> FloatArray:
        a = np.asarray(values)
        if np.issubdtype(a.dtype, np.integer):
            if a.size and (a.min() < 0 or a.max() >= X.shape[0]):
                raise OptionError(f"{what} refer to vertices outside 0..{X.shape[0] - 1}")
            return X[a]
        return np.asarray(a, dtype=np.float64)

    a_list, b_list = [], []
    if landmarks is not None:
        P = landmark_coordinates(landmarks, "landmarks")
        if P.ndim != 3 or P.shape[1:] != (2, 3):
            raise ArrayShapeError(f"landmarks must be (k, 2) indices or (k, 2, 3) coordinates; got shape {np.shape(landmarks)}")
        # each pair both ways, so that the fit does not depend on which is called left
        a_list += [P[:, 0], P[:, 1]]
        b_list += [P[:, 1], P[:, 0]]
    if midline is not None:
        Q = landmark_coordinates(midline, "midline landmarks").reshape(-1, 3)
        a_list.append(Q)
        b_list.append(Q)
    a, b = np.concatenate(a_list), np.concatenate(b_list)
    if landmarks is None or len(a) < 3:
        raise OptionError("landmark-based planes need at least one bilateral pair (landmarks=) and three points in all")
    return a, b


# -- correspondence ----------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class MirrorMap:
    """The left–right correspondence of a mesh's vertices: ``f ∘ mirror ≈ matrix @ f``.

    Attributes
    ----------
    matrix : (n, n) scipy.sparse.csr_array
        Row ``i`` holds the interpolation weights (summing to 1) of the point
        homologous to vertex ``i`` on the other side; a permutation matrix for
        a vertex-to-vertex correspondence.
    partner : (n,) ndarray of int64
        The vertex nearest to that point (the largest weight of the row).
    method : {"dense", "closest", "lscm"}
    distance : (n,) ndarray of float64
        Distance between the mirrored vertex and the point it was matched to
        (0 for an exact dense correspondence of a symmetric mesh).

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> m = mirror_correspondence(face, Plane([1.0, 0, 0], 0.0))
    >>> m.is_involution, bool(np.allclose(m.apply(face.vertices[:, 0]), -face.vertices[:, 0]))
    (True, True)
    """

    matrix: sp.csr_array
    partner: IntArray
    method: str
    distance: FloatArray

    @property
    def n(self) -> int:
        return int(self.partner.shape[0])

    @property
    def is_permutation(self) -> bool:
        """Every vertex is matched to one vertex (weights 0 or 1)."""
        return bool(self.matrix.nnz == self.n and np.allclose(self.matrix.data, 1.0))

    @property
    def is_involution(self) -> bool:
        """A permutation that is its own inverse (the mirror of the mirror is the vertex itself)."""
        return self.is_permutation and bool(np.all(self.partner[self.partner] == np.arange(self.n)))

    def apply(self, values: FloatArray) -> FloatArray:
        """``f ∘ mirror``: values ``(n,)`` or ``(n, d)`` at the mirror images of the vertices."""
        f = np.asarray(values, dtype=np.float64)
        if f.shape[0] != self.n:
            raise ArrayShapeError(f"values must have {self.n} rows (one per vertex); got shape {f.shape}")
        return self.matrix @ f


def _permutation_map(partner: IntArray, method: str, distance: FloatArray) -> MirrorMap:
    n = partner.shape[0]
    P = sp.csr_array((np.ones(n), (np.arange(n), partner)), shape=(n, n))
    for a in (partner, distance):
        a.flags.writeable = False
    return MirrorMap(P, partner, method, distance)


def mirror_correspondence(
    mesh: TriMesh,
    plane: Plane | None = None,
    *,
    method: Correspondence = "closest",
    partner: IntArray | None = None,
    parameterization: Parameterization | None = None,
) -> MirrorMap:
    """Pair each vertex of a face with its mirror image across the mid-sagittal plane.

    Parameters
    ----------
    mesh : TriMesh
    plane : Plane, optional
        The mid-sagittal plane; estimated by :func:`midsagittal_plane` if omitted.
    method : {"dense", "closest", "lscm"}
        ``"dense"``: the mesh comes in dense correspondence and ``partner``
        gives the mirror vertex of each vertex (e.g. the labelling of a
        template that all scans share).  ``"closest"``: the vertex closest
        to each mirrored vertex.  ``"lscm"``: flatten the face with
        :func:`lscm` (pinned on the midline), fit the reflection of the
        parameter domain that best matches the closest-point pairs
        (:func:`fit_reflection` in 2-D), and interpolate barycentrically at
        each vertex's reflected parameter point (smooth, sub-vertex
        correspondence, as in the resampling of homologous symmetric samples).
    partner : (n,) int ndarray, optional
        For ``"dense"``.
    parameterization : Parameterization, optional
        For ``"lscm"``: reuse a flattening.

    Returns
    -------
    MirrorMap

    Raises
    ------
    OptionError
        For ``"dense"`` without ``partner``, or ``partner`` out of range.

    Notes
    -----
    LSCM is not guaranteed to be bijective: around vertices with a large
    angle excess (the MediaPipe face's mouth corners: 415°) a few triangles
    can flip; ``"lscm"`` then logs a warning and the correspondence is
    unreliable next to them only.

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> bool(mirror_correspondence(face, method="lscm").distance.max() < 1e-6)
    True
    """
    check_choice("correspondence", method, CORRESPONDENCES)
    V = np.asarray(mesh.vertices)
    n = V.shape[0]
    if method == "dense":
        if partner is None:
            raise OptionError("correspondence 'dense' needs partner= (the mirror vertex of each vertex)")
        p = np.asarray(partner)
        if p.shape != (n,) or not np.issubdtype(p.dtype, np.integer) or p.min() < 0 or p.max() >= n:
            raise OptionError(f"partner must be ({n},) vertex indices in 0..{n - 1}; got shape {p.shape}")
        plane = plane if plane is not None else Plane(*fit_reflection(V, V[p]))
        dist = np.linalg.norm(plane.reflect(V) - V[p], axis=1)
        return _permutation_map(np.array(p, dtype=np.int64), "dense", dist)
    from scipy.spatial import cKDTree

    plane = plane if plane is not None else midsagittal_plane(mesh)
    mirrored = plane.reflect(V)
    dist, idx = cKDTree(V).query(mirrored)
    if method == "closest":
        return _permutation_map(np.asarray(idx, dtype=np.int64), "closest", np.asarray(dist))
    param = parameterization if parameterization is not None else lscm(mesh, pins=_midline_pins(mesh, plane))
    if param.flipped.size:
        log.warning("the LSCM flattening has %s flipped triangles; the correspondence is unreliable near them",
                    describe_indices(param.flipped))
    uv = param.uv
    n2, d2 = fit_reflection(uv, uv[idx])
    target = uv - 2.0 * np.outer(uv @ n2 - d2, n2)
    faces, bary = _locate(uv, np.asarray(mesh.faces), target)
    F = np.asarray(mesh.faces)[faces]
    rows = np.repeat(np.arange(n), 3)
    P = sp.csr_array((bary.ravel(), (rows, F.ravel())), shape=(n, n))
    P.sum_duplicates()
    P.eliminate_zeros()
    best = F[np.arange(n), np.argmax(bary, axis=1)]
    distance = np.linalg.norm(P @ V - mirrored, axis=1)
    for a in (best, distance):
        a.flags.writeable = False
    return MirrorMap(P, best, "lscm", distance)


def symmetric_resample(
    mesh: TriMesh,
    plane: Plane | None = None,
    *,
    spacing: float | None = None,
    parameterization: Parameterization | None = None,
) -> tuple[TriMesh, MirrorMap]:
    """Resample a face on a grid that is symmetric in the LSCM parameter domain (homologous samples).

    The face is flattened by :func:`lscm` pinned at the two points where the
    midline crosses its outer boundary; the reflection of the parameter
    domain that best maps the mirrored closest-point pairs onto each other
    is fitted (:func:`fit_reflection` in 2-D); a square grid with one column
    on that axis and the others in mirrored pairs is laid over the domain,
    and a grid point is kept when it and its mirror image both fall inside
    the flattened face.  Each kept point is placed on the face by barycentric
    interpolation, and grid cells whose four corners are kept become two
    triangles, split along mirrored diagonals on the two sides.  The
    result's triangulation is exactly symmetric under the returned
    involution ``(row, column) ↔ (row, −column)``, so that
    :func:`symmetric_template` gives a mesh symmetric in geometry *and*
    connectivity, whatever the scan's own triangulation.

    Parameters
    ----------
    mesh : TriMesh
        A disk-like face (holes allowed).
    plane : Plane, optional
        Default :func:`midsagittal_plane`.
    spacing : float, optional
        Grid spacing in the parameter domain (which LSCM keeps at about the
        mesh's scale); default the mean edge length of the flattened mesh.
    parameterization : Parameterization, optional
        Reuse a flattening.

    Returns
    -------
    mesh : TriMesh
        The resampled face, with ``uvs`` the grid coordinates (distance to the
        mirror axis, position along it).
    mirror : MirrorMap
        The grid involution (method ``"dense"``); its ``distance`` is the
        scan's own asymmetry at each sample plus the asymmetry of the
        flattening itself, which an asymmetric triangulation introduces (13 %
        of the mean edge length at most on a symmetric shape whose
        triangulation was scrambled by 200 random edge flips).

    Examples
    --------
    >>> face = synthetic_face(12)
    >>> grid_face, mirror = symmetric_resample(face)
    >>> mirror.is_involution, bool(mirror.distance.max() < 1e-6)
    (True, True)
    """
    from scipy.spatial import cKDTree

    plane = plane if plane is not None else midsagittal_plane(mesh)
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    param = parameterization if parameterization is not None else lscm(mesh, pins=_midline_pins(mesh, plane))
    if param.flipped.size:
        log.warning("the LSCM flattening has %s flipped triangles; samples near them may be misplaced",
                    describe_indices(param.flipped))
    uv = param.uv
    _, idx = cKDTree(V).query(plane.reflect(V))
    n2, d2 = fit_reflection(uv, uv[idx])
    t2 = np.array([-n2[1], n2[0]])
    a, b = uv @ n2 - d2, uv @ t2
    h = float(spacing) if spacing is not None else float(np.mean(np.linalg.norm(uv[mesh.edges[:, 0]] - uv[mesh.edges[:, 1]], axis=1)))
    if not h > 0:
        raise OptionError(f"spacing must be positive; got {spacing}")
    J = int(np.ceil(np.abs(a).max() / h))
    cols = np.arange(-J, J + 1)
    rows = np.arange(int(np.floor(b.min() / h)), int(np.ceil(b.max() / h)) + 1)
    A_, B_ = np.meshgrid(cols * h, rows * h, indexing="ij")  # (columns, rows)
    queries = (d2 + A_.ravel())[:, None] * n2 + B_.ravel()[:, None] * t2
    faces, bary, inside = _locate(uv, F, queries, return_inside=True)
    inside = inside.reshape(A_.shape)
    keep = inside & inside[::-1]  # the point and its mirror image (column −j) both on the face
    positions = np.einsum("qk,qkd->qd", bary, V[F[faces]]).reshape(*A_.shape, 3)
    index = -np.ones(A_.shape, dtype=np.int64)
    index[keep] = np.arange(int(keep.sum()))
    c00, c10, c11, c01 = index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]
    cells = (c00 >= 0) & (c10 >= 0) & (c11 >= 0) & (c01 >= 0)
    right = (cols[:-1] >= 0)[:, None] * np.ones((1, rows.size - 1), dtype=bool)
    # diagonal c00–c11 on the right, c10–c01 on the left: the mirror of one is the other
    t1 = np.where(right[..., None], np.stack([c00, c10, c11], -1), np.stack([c00, c10, c01], -1))[cells]
    t2_ = np.where(right[..., None], np.stack([c00, c11, c01], -1), np.stack([c10, c11, c01], -1))[cells]
    G = np.concatenate([t1, t2_])
    if G.shape[0] == 0:
        raise OptionError(f"spacing {h:.3g} leaves no whole grid cell on the face; choose a smaller one")
    partner = index[::-1][keep]  # column j ↔ column −j, same row
    P = positions[keep]
    grid_uv = np.column_stack([A_[keep], B_[keep]])
    used = np.zeros(P.shape[0], dtype=bool)
    used[G.ravel()] = True
    remap = -np.ones(P.shape[0], dtype=np.int64)
    remap[used] = np.arange(int(used.sum()))  # the mirror of a used point is used, by symmetry of the cells
    out = TriMesh(P[used], remap[G], uvs=grid_uv[used])
    partner = remap[partner[used]]
    dist = np.linalg.norm(plane.reflect(out.vertices) - out.vertices[partner], axis=1)
    return out, _permutation_map(np.ascontiguousarray(partner), "dense", dist)


def _locate(uv: FloatArray, faces: IntArray, queries: FloatArray, k: int = 12, *, return_inside: bool = False):  # noqa: ANN202
    """The triangle containing each query point in the plane and its barycentric coordinates.

    Candidates are the ``k`` triangles with the nearest centroids; a point
    outside every candidate (beyond the boundary or in a hole) takes the
    candidate where it is least outside, with its barycentric coordinates
    clipped to the triangle (the nearest point of the domain, roughly).
    """
    from scipy.spatial import cKDTree

    T = uv[faces]  # (m, 3, 2)
    k = min(k, faces.shape[0])
    _, cand = cKDTree(T.mean(axis=1)).query(queries, k=k)
    cand = cand.reshape(queries.shape[0], k)
    a, b, c = T[cand, 0], T[cand, 1], T[cand, 2]  # (q, k, 2)
    v0, v1, v2 = b - a, c - a, queries[:, None, :] - a
    den = v0[..., 0] * v1[..., 1] - v1[..., 0] * v0[..., 1]
    den = np.where(np.abs(den) > 0, den, np.finfo(float).tiny)
    beta = (v2[..., 0] * v1[..., 1] - v1[..., 0] * v2[..., 1]) / den
    gamma = (v0[..., 0] * v2[..., 1] - v2[..., 0] * v0[..., 1]) / den
    bary = np.stack([1.0 - beta - gamma, beta, gamma], axis=-1)  # (q, k, 3)
    best = np.argmax(bary.min(axis=-1), axis=1)
    rows = np.arange(queries.shape[0])
    inside = bary[rows, best].min(axis=1) >= -1e-9
    w = np.clip(bary[rows, best], 0.0, None)
    w /= w.sum(axis=1, keepdims=True)
    if return_inside:
        return cand[rows, best], w, inside
    return cand[rows, best], w


def _midline_pins(mesh: TriMesh, plane: Plane) -> tuple[int, int]:
    """Two vertices of the longest boundary loop on the midline, far apart (the top and bottom of a face)."""
    loops = mesh.boundary_loops
    if not loops:
        raise MeshError("LSCM needs a mesh with a boundary (a disk-like face); this one is closed")
    loop = max(loops, key=len)
    s = plane.signed_distance(np.asarray(mesh.vertices)[loop])
    change = np.flatnonzero(np.sign(s) != np.sign(np.roll(s, -1)))
    cands = [int(loop[i if abs(s[i]) <= abs(s[(i + 1) % len(loop)]) else (i + 1) % len(loop)]) for i in change]
    if len(cands) < 2:  # the midline does not cross this loop: pin its two farthest vertices
        cands = [int(v) for v in loop]
    P = np.asarray(mesh.vertices)[cands]
    D = np.linalg.norm(P[:, None] - P[None], axis=-1)
    i, j = np.unravel_index(np.argmax(D), D.shape)
    return cands[i], cands[j]


# -- LSCM ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Parameterization:
    """A flattening of a mesh: per-vertex ``uv`` and how good it is.

    Attributes
    ----------
    uv : (n, 2) ndarray of float64
    pins : (2,) ndarray of int64
        The pinned vertices.
    flipped : (f,) ndarray of int64
        Faces whose image has non-positive signed area (empty for a locally
        bijective map).
    conformal_energy : float
        ``E_LSCM / area(uv)``: 0 for an exactly conformal (similarity on a
        plane) map.
    angle_distortion : float
        Largest ``|angle in uv − angle on the mesh|`` over all corners, radians.
    """

    uv: FloatArray
    pins: IntArray
    flipped: IntArray
    conformal_energy: float
    angle_distortion: float

    @property
    def is_bijective(self) -> bool:
        """No flipped triangles (local injectivity; overlaps of distant parts are not checked)."""
        return self.flipped.size == 0


def _local_frames(lengths: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Each triangle laid out in its plane, corner 0 at the origin, corner 1 on +x: (m, 3, 2) and areas."""
    l0, l1, l2 = lengths[:, 0], lengths[:, 1], lengths[:, 2]  # opposite corners 0, 1, 2
    # corner 1 at (l2, 0); corner 2 at distance l1 from corner 0 and l0 from corner 1
    x2 = (l1**2 + l2**2 - l0**2) / (2.0 * l2)
    y2 = np.sqrt(np.clip(l1**2 - x2**2, 0.0, None))
    P = np.zeros((lengths.shape[0], 3, 2))
    P[:, 1, 0] = l2
    P[:, 2, 0], P[:, 2, 1] = x2, y2
    return P, 0.5 * l2 * y2


def _signed_areas(uv: FloatArray, faces: IntArray) -> FloatArray:
    a, b, c = uv[faces[:, 0]], uv[faces[:, 1]], uv[faces[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1]))


def _angles_2d(uv: FloatArray, faces: IntArray) -> FloatArray:
    T = uv[faces]
    out = np.empty(faces.shape)
    for c in range(3):
        e1, e2 = T[:, (c + 1) % 3] - T[:, c], T[:, (c + 2) % 3] - T[:, c]
        cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        out[:, c] = np.arctan2(np.abs(cross), np.einsum("ij,ij->i", e1, e2))
    return out


def lscm(
    mesh: TriMesh,
    *,
    variant: Literal["pinned", "spectral"] = "pinned",
    pins: tuple[int, int] | None = None,
    pin_uv: FloatArray | None = None,
) -> Parameterization:
    """Least-squares conformal map of a disk-like mesh (holes allowed) to the plane.

    Parameters
    ----------
    mesh : TriMesh
        Connected, with at least one boundary loop; degenerate triangles are
        an error.
    variant : {"pinned", "spectral"}
        ``"pinned"``: Lévy et al.'s LSCM with two pinned vertices.
        ``"spectral"``: the free-boundary variant without pins (Mullen et al.
        2008): the minimizer of the same energy subject to ``Σ_boundary |U|² = 1``
        and ``U`` orthogonal on the boundary to the translations, i.e. the
        first non-trivial solution of ``AᵀA x = λ B x`` with ``B`` the
        boundary indicator (shift-invert Lanczos); rescaled to the mesh's area
        and centred at the origin.  It does not depend on a choice of pins.
    pins : (int, int), optional
        Two vertices whose images are fixed (they fix the similarity the
        energy is blind to); default the two farthest-apart vertices of the
        longest boundary loop.  The rest of the boundary is free (natural
        boundary conditions), so the map is the conformal one with the least
        distortion, not one onto a prescribed disk.
    pin_uv : (2, 2) ndarray, optional
        Their images; default ``(0, 0)`` and ``(d, 0)`` with ``d`` their
        distance on the mesh, so that ``uv`` has about the mesh's scale.

    Returns
    -------
    Parameterization
        With the flipped triangles (check ``is_bijective``) and the angle distortion.

    Notes
    -----
    With each triangle laid out isometrically in its own plane (corners
    ``p_j``, edges ``e_j = p_{j+2} − p_{j+1}`` as complex numbers) and the
    unknowns ``U_j = u_j + i v_j``, the Cauchy–Riemann residual of the linear
    map on the triangle is ``Σ_j e_j U_j / (2 A)``, and the energy
    ``E = Σ_T |Σ_j e_j U_j|² / (4 A_T)`` (Lévy et al. 2002, eq. 6; it equals the
    Dirichlet energy minus the image area, Hormann, Lévy & Sheffer 2007).
    Its real form is a sparse ``(2m, 2n)`` least-squares system; the two pins
    move to the right-hand side and the normal equations are solved with
    SciPy's sparse LU (COLAMD ordering).

    Raises
    ------
    MeshError
        For a closed mesh, degenerate triangles, or more than one component.

    References
    ----------
    B. Lévy, S. Petitjean, N. Ray and J. Maillot, "Least squares conformal
    maps for automatic texture atlas generation", ACM SIGGRAPH 2002 (ACM TOG
    21(3)).
    P. Mullen, Y. Tong, P. Alliez and M. Desbrun, "Spectral conformal
    parameterization", Computer Graphics Forum 27(5) (SGP), 2008.
    K. Hormann, B. Lévy and A. Sheffer, "Mesh parameterization: theory and
    practice", SIGGRAPH 2007 course notes.

    Examples
    --------
    >>> from spmorph.geometry.shapes import grid
    >>> flat = grid(4, 4)                      # a flat square: the map is a similarity
    >>> p = lscm(flat)
    >>> p.is_bijective, p.angle_distortion < 1e-8
    (True, True)
    """
    from scipy.sparse.linalg import spsolve

    F = np.asarray(mesh.faces)
    n, m = mesh.n_vertices, mesh.n_faces
    if m == 0 or not mesh.boundary_loops:
        raise MeshError("LSCM needs a disk-like mesh with a boundary; this one is closed or empty")
    if mesh.n_components != 1:
        raise MeshError(f"LSCM needs a connected mesh; this one has {mesh.n_components} components "
                        "(unreferenced vertices count; spmorph.geometry.clean drops them)")
    P, area = _local_frames(np.asarray(mesh.edge_lengths))
    bad = np.flatnonzero(~(area > 1e-14 * max(float(area.max()), 1e-300)))
    if bad.size:
        raise MeshError(f"LSCM needs non-degenerate triangles; {describe_indices(bad)} faces have no area", faces=bad)
    E = np.empty_like(P)  # (m, 3, 2): the edge opposite each corner, counter-clockwise
    for j in range(3):
        E[:, j] = P[:, (j + 2) % 3] - P[:, (j + 1) % 3]
    scale = 1.0 / np.sqrt(4.0 * area)
    er, ei = E[..., 0] * scale[:, None], E[..., 1] * scale[:, None]  # (m, 3)
    rows_re = np.repeat(np.arange(m), 3)
    rows_im = rows_re + m
    cols_u, cols_v = F.ravel(), F.ravel() + n
    # real row: Σ er u − ei v; imaginary row: Σ ei u + er v
    A = sp.csr_array(
        (np.concatenate([er.ravel(), -ei.ravel(), ei.ravel(), er.ravel()]),
         (np.concatenate([rows_re, rows_re, rows_im, rows_im]), np.concatenate([cols_u, cols_v, cols_u, cols_v]))),
        shape=(2 * m, 2 * n),
    )
    check_choice("variant", variant, ("pinned", "spectral"))
    if variant == "spectral":
        return _finish_parameterization(mesh, _spectral_uv(mesh, A), np.zeros(0, dtype=np.int64), A)
    if pins is None:
        pins = _farthest_boundary_pair(mesh)
    pins_arr = np.asarray(pins, dtype=np.int64)
    if pins_arr.shape != (2,) or pins_arr[0] == pins_arr[1] or pins_arr.min() < 0 or pins_arr.max() >= n:
        raise OptionError(f"pins must be two distinct vertex indices in 0..{n - 1}; got {pins!r}")
    if pin_uv is None:
        d = float(np.linalg.norm(mesh.vertices[pins_arr[1]] - mesh.vertices[pins_arr[0]]))
        pin_uv = np.array([[0.0, 0.0], [d, 0.0]])
    pin_uv = np.asarray(pin_uv, dtype=np.float64)
    if pin_uv.shape != (2, 2) or np.allclose(pin_uv[0], pin_uv[1]):
        raise OptionError("pin_uv must be two distinct points, shape (2, 2)")
    fixed = np.concatenate([pins_arr, pins_arr + n])
    fixed_values = np.concatenate([pin_uv[:, 0], pin_uv[:, 1]])
    free = np.setdiff1d(np.arange(2 * n), fixed)
    A = sp.csc_array(A)
    Af, Ap = A[:, free], A[:, fixed]
    rhs = -(Af.T @ (Ap @ fixed_values))
    x = np.empty(2 * n)
    x[fixed] = fixed_values
    x[free] = spsolve(sp.csc_matrix(Af.T @ Af), rhs, permc_spec="COLAMD")
    return _finish_parameterization(mesh, np.column_stack([x[:n], x[n:]]), pins_arr, A)


def _finish_parameterization(mesh: TriMesh, uv: FloatArray, pins: IntArray, A: sp.sparray) -> Parameterization:
    F = np.asarray(mesh.faces)
    uv = np.ascontiguousarray(uv, dtype=np.float64)
    energy = float(np.sum((A @ np.concatenate([uv[:, 0], uv[:, 1]])) ** 2))
    signed = _signed_areas(uv, F)
    flipped = np.flatnonzero(signed <= 0)
    distortion = float(np.max(np.abs(_angles_2d(uv, F) - np.asarray(mesh.corner_angles))))
    for a in (uv, pins, flipped):
        a.flags.writeable = False
    return Parameterization(uv, pins, flipped, energy / max(float(np.abs(signed).sum()), 1e-300), distortion)


def _spectral_uv(mesh: TriMesh, A: sp.sparray) -> FloatArray:
    """Mullen et al.'s free-boundary conformal map: the Fiedler pair of ``(AᵀA, B)``."""
    from scipy.sparse.linalg import ArpackNoConvergence, eigsh

    n = mesh.n_vertices
    boundary = np.zeros(n)
    boundary[np.concatenate(mesh.boundary_loops)] = 1.0
    B = sp.diags_array(np.concatenate([boundary, boundary])).tocsc()
    K = sp.csc_matrix(A.T @ A)
    scale = float(K.diagonal().mean())
    # eigenvalues: 0 twice (translations), then pairs (U and iU, a quarter turn); take the first after the zeros
    rng = np.random.default_rng(0)
    try:
        lam, X = eigsh(K, k=4, M=sp.csc_matrix(B), sigma=-1e-6 * scale, which="LM", v0=rng.uniform(-1, 1, 2 * n),
                       tol=1e-10)
    except ArpackNoConvergence as exc:
        raise ConvergenceError("the spectral conformal map did not converge; use variant='pinned'",
                               converged=len(exc.eigenvalues)) from None
    order = np.argsort(lam)
    lam, X = lam[order], X[:, order]
    x = X[:, int(np.flatnonzero(lam > 1e-8 * max(abs(lam[-1]), 1e-300))[0])]
    uv = np.column_stack([x[:n], x[n:]])
    uv -= uv.mean(axis=0)
    area = float(_signed_areas(uv, np.asarray(mesh.faces)).sum())
    if area < 0:  # pragma: no cover - the energy penalizes orientation reversal, so this does not happen
        uv[:, 1] = -uv[:, 1]
        area = -area
    return uv * np.sqrt(mesh.area / area)


def _farthest_boundary_pair(mesh: TriMesh) -> tuple[int, int]:
    loop = max(mesh.boundary_loops, key=len)
    V = np.asarray(mesh.vertices)
    a = int(loop[np.argmax(np.linalg.norm(V[loop] - V[loop[0]], axis=1))])
    b = int(loop[np.argmax(np.linalg.norm(V[loop] - V[a], axis=1))])
    return a, b


# -- template and controlled asymmetry ------------------------------------------------------------------
def symmetrize_faces(faces: IntArray, partner: IntArray, side: FloatArray) -> IntArray:
    """A triangulation that the vertex involution ``partner`` maps onto itself.

    Keeps the faces with no vertex on the negative side (``side < 0``), adds
    their mirror images (orientation reversed, since a reflection reverses
    it), and keeps the faces straddling the midline whose mirror image is
    also a face.  Midline vertices (``partner[i] == i``) have ``side == 0``.

    Raises
    ------
    MeshError
        When the result has a different number of faces (the midline runs
        through triangles rather than along edges, so no symmetric
        triangulation on these vertices is this simple).
    """
    F = np.asarray(faces, dtype=np.int64)
    s = np.sign(np.where(np.asarray(partner) == np.arange(len(partner)), 0.0, side))[F]
    keep = F[(s >= 0).all(axis=1) & (s > 0).any(axis=1)]
    mirrored = np.asarray(partner)[keep][:, ::-1]
    straddle = F[(s > 0).any(axis=1) & (s < 0).any(axis=1)]
    on_line = F[(s == 0).all(axis=1)]
    key = {tuple(sorted(f)) for f in F.tolist()}
    straddle = straddle[[tuple(sorted(f)) in key for f in np.asarray(partner)[straddle].tolist()]] if straddle.size else straddle
    out = np.concatenate([keep, mirrored, straddle, on_line])
    if out.shape[0] != F.shape[0]:
        raise MeshError(f"could not make the triangulation symmetric ({out.shape[0]} faces from {F.shape[0]}): "
                        "the midline does not run along edges; keep the faces with connectivity='keep'")
    return out


def symmetric_template(
    meshes: TriMesh | Sequence[TriMesh],
    mirror: MirrorMap,
    plane: Plane,
    *,
    connectivity: Literal["mirror", "keep"] = "mirror",
) -> TriMesh:
    """The average of a face (or of faces in correspondence) and its mirror image.

    ``V_sym = (V̄ + S(P V̄)) / 2`` with ``V̄`` the mean shape, ``S`` the
    reflection in ``plane`` and ``P`` the mirror correspondence.  For a
    vertex involution the result is exactly symmetric: ``S(V_sym) = P V_sym``,
    and midline vertices lie on the plane.

    Parameters
    ----------
    meshes : TriMesh or sequence of TriMesh
        One face, or several in dense correspondence (same vertex count and
        faces; the first one's faces are used).
    mirror : MirrorMap
    plane : Plane
    connectivity : {"mirror", "keep"}
        ``"mirror"`` (for an involution): replace the faces by a triangulation
        the mirror maps onto itself (:func:`symmetrize_faces`), so that the
        template is symmetric as a mesh, not only as a point set; ``"keep"``:
        the faces of the first mesh.

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> bent = controlled_asymmetry(face, Plane([1.0, 0, 0], 0.0), 20)
    >>> m = mirror_correspondence(face, Plane([1.0, 0, 0], 0.0))
    >>> t = symmetric_template(bent, m, Plane([1.0, 0, 0], 0.0))
    >>> bool(np.allclose(t.vertices[m.partner] * [-1, 1, 1], t.vertices))
    True
    """
    check_choice("connectivity", connectivity, ("mirror", "keep"))
    group = [meshes] if isinstance(meshes, TriMesh) else list(meshes)
    if not group:
        raise OptionError("give at least one mesh")
    n = group[0].n_vertices
    bad = [i for i, g in enumerate(group) if g.n_vertices != n]
    if bad or mirror.n != n:
        raise ArrayShapeError(f"the meshes and the mirror map must share one vertex count {n} (dense correspondence)")
    mean = np.mean([np.asarray(g.vertices) for g in group], axis=0)
    V = 0.5 * (mean + plane.reflect(mirror.apply(mean)))
    faces = np.asarray(group[0].faces)
    if connectivity == "mirror":
        if not mirror.is_involution:
            raise OptionError("connectivity='mirror' needs a vertex involution as the mirror map "
                              "(a dense or closest-point map of a symmetric vertex set); use connectivity='keep'")
        faces = symmetrize_faces(faces, mirror.partner, plane.signed_distance(V))
    return TriMesh(V, faces)


def asymmetry_profile(s: FloatArray, width: float) -> FloatArray:
    """The transition ``h(s / width)`` of :func:`controlled_asymmetry`: 0 for s ≤ 0, 1 for s ≥ width.

    ``h(t) = 6t⁵ − 15t⁴ + 10t³`` on ``[0, 1]`` (Perlin's smootherstep; C²).

    Examples
    --------
    >>> asymmetry_profile(np.array([-1.0, 0.0, 0.5, 1.0, 2.0]), 1.0)
    array([0. , 0. , 0.5, 1. , 1. ])
    """
    t = np.clip(np.asarray(s, dtype=np.float64) / width, 0.0, 1.0)
    return t**3 * (t * (6.0 * t - 15.0) + 10.0)


def controlled_asymmetry(
    mesh: TriMesh,
    plane: Plane,
    percent: float,
    *,
    side: Literal[1, -1] = 1,
    transition: float | None = None,
) -> TriMesh:
    """Enlarge one side of a face: scale the distance to the mid-sagittal plane by ``1 + p/100``.

    With ``s = side · (n · x − offset)`` the signed distance on the chosen
    side, each vertex with ``s > 0`` moves along the normal to distance
    ``s (1 + p/100)`` and every other vertex stays where it is: the plain
    scaling of the SP-MORPH report (its Fig. 8: the left side's distances to
    the mid-sagittal plane grow by ``p`` %).  The displacement is continuous
    across the plane, with a kink there (its derivative jumps from 0 to
    ``p/100``).

    With ``transition = w`` the kink is smoothed over a band: each vertex
    moves to ``x + side · (p/100) · s · h(s / w) · n`` where ``h`` is
    :func:`asymmetry_profile` (0 on the other side, rising smoothly to 1 at
    distance ``w``), so distances beyond ``w`` still grow by exactly ``p`` %,
    the new distance ``s (1 + p/100 · h(s/w))`` grows monotonically with
    ``s`` (no fold-over) and the displacement is C² across the midline.

    Parameters
    ----------
    mesh : TriMesh
    plane : Plane
    percent : float
        ``p``, e.g. 2, 6, 12, 20 (negative shrinks; above −100).
    side : {1, -1}
        Which half-space grows: ``1`` where ``n · x > offset``.
    transition : float, optional
        ``w`` in mesh units, ``> 0``; default none (plain scaling).

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> wide = controlled_asymmetry(face, Plane([1.0, 0, 0], 0.0), 20)
    >>> round(float(wide.vertices[:, 0].max() / face.vertices[:, 0].max()), 6)
    1.2
    >>> bool(np.array_equal(wide.vertices[face.vertices[:, 0] <= 0], face.vertices[face.vertices[:, 0] <= 0]))
    True
    """
    if side not in (1, -1):
        raise OptionError(f"side must be 1 or -1; got {side!r}")
    if not np.isfinite(percent) or percent <= -100:
        raise OptionError(f"percent must be finite and above -100; got {percent}")
    V = np.asarray(mesh.vertices)
    s = side * plane.signed_distance(V)
    if transition is None:
        profile = (s > 0).astype(np.float64)
    elif not (np.isfinite(transition) and transition > 0):
        raise OptionError(f"transition must be a positive width in mesh units (or None for plain scaling); "
                          f"got {transition}")
    else:
        profile = asymmetry_profile(s, transition)
    shift = (percent / 100.0) * s * profile
    return mesh.replace(vertices=V + side * np.outer(shift, plane.normal))


def face_variants(
    face: TriMesh,
    n: int,
    *,
    amplitude: float = 0.02,
    bumps: int = 12,
    width: float = 0.2,
    rng: RngLike = 0,
) -> tuple[TriMesh, ...]:
    """``n`` individual faces in dense correspondence with ``face``: smooth random, asymmetric deformations of it.

    Each variant moves every vertex by ``Σ_j a_j exp(−|x − c_j|² / (2σ²))``:
    ``bumps`` Gaussian displacement fields centred at random vertices
    ``c_j``, with random directions ``a_j`` of length up to ``amplitude · D``
    and ``σ = width · D``, where ``D`` is the diagonal of the face's bounding
    box, then stretches the face by random factors ``1 ± amplitude`` along
    its principal axes.  The centres are drawn independently on both sides,
    so each variant is asymmetric as a real face is, while the family shares
    ``face``'s vertices and triangles (a stand-in for a cohort of scans put in
    dense correspondence, for :func:`symmetric_template`).

    Parameters
    ----------
    face : TriMesh
    n : int
        Number of variants, ``>= 1``.
    amplitude : float
        Largest displacement of one bump as a fraction of ``D``, in (0, 0.2].
    bumps : int
        Displacement fields per variant, ``>= 1``.
    width : float
        ``σ / D``, in (0, 1].
    rng : int, Generator or None

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> faces = face_variants(face, 3, rng=1)
    >>> len(faces), faces[0].n_vertices == face.n_vertices, bool(np.array_equal(faces[0].faces, face.faces))
    (3, True, True)
    """
    n = check_integer("n", n, minimum=1)
    bumps = check_integer("bumps", bumps, minimum=1)
    amplitude = check_number("amplitude", amplitude, minimum=0.0, maximum=0.2)
    width = check_number("width", width, minimum=0.0, maximum=1.0)
    if amplitude <= 0.0 or width <= 0.0:
        raise OptionError(f"amplitude and width must be positive; got {amplitude} and {width}")
    gen = check_rng("rng", rng)
    V = np.asarray(face.vertices)
    centre = V.mean(axis=0)
    _, _, axes = np.linalg.svd(V - centre, full_matrices=False)
    D = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    sigma = width * D
    out = []
    for _ in range(n):
        centres = V[gen.integers(0, V.shape[0], bumps)]
        directions = gen.normal(size=(bumps, 3))
        directions *= (amplitude * D * gen.uniform(0.0, 1.0, bumps)
                       / np.linalg.norm(directions, axis=1))[:, None]
        d2 = ((V[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
        moved = V + np.exp(-d2 / (2.0 * sigma * sigma)) @ directions
        stretch = 1.0 + amplitude * gen.uniform(-1.0, 1.0, 3)
        moved = centre + ((moved - centre) @ axes.T * stretch) @ axes
        out.append(face.replace(vertices=moved))
    return tuple(out)


# -- a generated symmetric face ------------------------------------------------------------------------
def synthetic_face(resolution: int = 48, *, holes: bool = False) -> TriMesh:
    """A face-like, exactly mirror-symmetric disk surface (mirror plane ``x = 0``).

    A height field over the ellipse ``x²/0.8² + y² ≤ 1`` sampled on a square
    grid of ``2·resolution + 1`` columns: a dome ``0.6 √(1 − r²)`` with a nose
    ridge, two brow bumps, two cheek bumps and an upper lip.  The grid's
    diagonals are mirrored across the middle column, so the triangulation
    (not only the point set) is symmetric: vertex ``(i, j)`` mirrors to
    ``(2·resolution − i, j)``.  ``holes=True`` leaves out two eye openings.

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> face.n_boundary_loops, face.euler_characteristic
    (1, 1)
    """
    if int(resolution) < 2:
        raise OptionError(f"resolution must be at least 2; got {resolution}")
    r = int(resolution)
    steps = np.arange(-r, r + 1) / r  # exactly antisymmetric, unlike linspace
    xs, ys = 0.8 * steps, steps
    X, Y = np.meshgrid(xs, ys, indexing="ij")  # (2r+1, 2r+1), mirror i -> 2r - i
    inside = (X / 0.8) ** 2 + Y**2 <= 1.0 + 1e-12
    if holes:
        inside &= ((np.abs(X) - 0.32) / 0.16) ** 2 + ((Y - 0.3) / 0.08) ** 2 > 1.0  # |x|: mirror-exact
    R2 = np.clip((X / 0.8) ** 2 + Y**2, 0.0, 1.0)

    def bump(cx: float, cy: float, sx: float, sy: float, h: float) -> np.ndarray:
        """Gaussian bumps at (±cx, cy) (one bump for cx = 0), written in |x| so they mirror exactly."""
        return h * np.exp(-(((np.abs(X) - cx) / sx) ** 2) - ((Y - cy) / sy) ** 2)

    Z = (0.6 * np.sqrt(1.0 - 0.85 * R2) + bump(0, 0.0, 0.09, 0.35, 0.25) + bump(0, -0.2, 0.12, 0.1, 0.08)
         + bump(0.3, 0.45, 0.2, 0.08, 0.06)
         + bump(0.4, -0.15, 0.18, 0.18, 0.05)
         + bump(0, -0.5, 0.2, 0.05, 0.05))
    index = -np.ones(X.shape, dtype=np.int64)
    index[inside] = np.arange(int(inside.sum()))
    V = np.column_stack([X[inside], Y[inside], Z[inside]])
    a, b = index[:-1, :-1], index[1:, :-1]
    c, d = index[1:, 1:], index[:-1, 1:]
    left = (np.arange(2 * r)[:, None] < r) * np.ones((1, 2 * r), dtype=bool)
    cells = (a >= 0) & (b >= 0) & (c >= 0) & (d >= 0)
    # diagonal a–c on the left half, b–d on the right half: the mirror of one is the other
    t1 = np.where(left[..., None], np.stack([a, b, c], -1), np.stack([a, b, d], -1))[cells]
    t2 = np.where(left[..., None], np.stack([a, c, d], -1), np.stack([b, c, d], -1))[cells]
    F = np.concatenate([t1, t2])
    used = np.zeros(V.shape[0], dtype=bool)
    used[F.ravel()] = True
    if not used.all():  # grid points of the rim that no whole cell reaches
        remap = -np.ones(V.shape[0], dtype=np.int64)
        remap[used] = np.arange(int(used.sum()))
        V, F = V[used], remap[F]
    return TriMesh(V, F)

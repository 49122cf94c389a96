"""Planes of bilateral symmetry: the :class:`Plane` record, least-squares reflections, mid-sagittal planes.

* :class:`Plane` is a plane with a unit normal that reflects points and
  vectors, with the residual of the fit that produced it.
* :func:`fit_reflection` is the closed-form reflection that best maps points
  onto their partners (Combès et al. 2008).
* :func:`midsagittal_plane` estimates the plane of bilateral symmetry of a
  face: PCA initialisation refined by mirrored ICP of the shape against
  itself, or the closed form from landmark pairs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ..._typing import FloatArray, IntArray
from ...errors import ArrayShapeError, ConvergenceError, OptionError
from ..arrays import as_points
from ..mesh import PointCloud, TriMesh

if TYPE_CHECKING:
    from scipy.spatial import cKDTree

__all__ = ["Plane", "fit_reflection", "midsagittal_plane"]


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
    def from_point_normal(
        cls, point: FloatArray, normal: FloatArray, *, residual: float = float("nan"), iterations: int = 0
    ) -> Plane:
        """The plane through ``point`` with ``normal``.

        Parameters
        ----------
        point : (3,) array_like of float
            A point of the plane.
        normal : (3,) array_like of float
            Its normal, of any non-zero length.
        residual : float
            As the field of that name; ``nan`` for a plane that was not fitted.
        iterations : int
            As the field of that name.

        Returns
        -------
        Plane
        """
        n = np.asarray(normal, dtype=np.float64)
        n = n / np.linalg.norm(n)
        offset = float(n @ np.asarray(point, dtype=np.float64))
        return cls(n, offset, residual=residual, iterations=iterations)

    @property
    def point(self) -> FloatArray:
        """The point of the plane closest to the origin."""
        return self.offset * self.normal

    def signed_distance(self, points: FloatArray) -> FloatArray:
        """``n · x − offset`` for each point: positive on the side the normal points to.

        Parameters
        ----------
        points : (k, 3) array_like of float

        Returns
        -------
        (k,) ndarray of float64
        """
        return as_points(points) @ self.normal - self.offset

    def reflect(self, points: FloatArray) -> FloatArray:
        """Mirror images ``x − 2 (n · x − offset) n`` of points.

        Parameters
        ----------
        points : (k, 3) array_like of float

        Returns
        -------
        (k, 3) ndarray of float64
        """
        P = as_points(points)
        return P - 2.0 * np.outer(P @ self.normal - self.offset, self.normal)

    def reflect_vectors(self, vectors: FloatArray) -> FloatArray:
        """Mirror images of direction vectors (the linear part of :meth:`reflect`).

        Parameters
        ----------
        vectors : (k, 3) array_like of float

        Returns
        -------
        (k, 3) ndarray of float64
        """
        X = as_points(vectors, "vectors")
        return X - 2.0 * np.outer(X @ self.normal, self.normal)

    def angle_to(self, other: Plane) -> float:
        """Angle between the two normals, ignoring their orientation.

        Parameters
        ----------
        other : Plane

        Returns
        -------
        float
            In radians, 0 … π/2.
        """
        return float(np.arccos(min(1.0, abs(float(self.normal @ other.normal)))))


def _coords(geometry: TriMesh | PointCloud | FloatArray) -> FloatArray:
    if isinstance(geometry, TriMesh):
        return np.asarray(geometry.vertices)
    if isinstance(geometry, PointCloud):
        return np.asarray(geometry.points)
    return as_points(geometry)


def fit_reflection(
    a: FloatArray, b: FloatArray, weights: FloatArray | None = None
) -> tuple[FloatArray, float]:
    """The reflection plane that best maps points ``a`` onto their partners ``b`` (least squares).

    Minimizes ``Σ w_i |S(a_i) − b_i|²`` over reflections ``S`` (in any
    dimension ``d``; rows are points).  With midpoints ``m_i = (a_i + b_i)/2``,
    their weighted mean ``m̄`` and differences ``u_i = a_i − b_i``, the normal
    is the eigenvector of the smallest eigenvalue of
    ``Σ w_i [(m_i − m̄)(m_i − m̄)ᵀ − u_i u_iᵀ / 4]`` and the offset is ``n · m̄``
    (Combès et al. 2008).

    Parameters
    ----------
    a, b : (k, d) array_like of float
        The points and their partners, row by row.
    weights : (k,) array_like of float, optional
        Non-negative weights with a positive sum; default all equal.

    Returns
    -------
    normal : (d,) ndarray of float64
        Unit normal, oriented so that the ``a`` points lie on average on its
        positive side where that is defined.
    offset : float
        ``n · m̄``: the plane is ``{x : n · x = offset}``.

    Raises
    ------
    ArrayShapeError
        For ``a`` and ``b`` of different shapes, empty, or bad weights.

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


def _mirror_rms(
    X: FloatArray, tree: cKDTree, plane: Plane, trim: float
) -> tuple[float, FloatArray, IntArray]:
    d, idx = tree.query(plane.reflect(X))
    keep = _trimmed(d, trim)
    return float(np.sqrt(np.mean(d[keep] ** 2))), d, idx


def _trimmed(d: FloatArray, trim: float) -> npt.NDArray[np.bool_]:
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
    max_iterations : int
        ICP gives up (a :class:`~spmorph.errors.ConvergenceError`) after this
        many steps.
    tol : float
        ICP stops when the plane moves less than ``tol`` (the change of the
        unit normal plus that of the offset relative to the size of the
        shape).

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
    >>> from spmorph.geometry.symmetry import synthetic_face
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
        misfit = np.sum((Plane(n, d).reflect(a) - b) ** 2, axis=1)
        plane = Plane(n, d, residual=float(np.sqrt(np.mean(misfit))))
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


def _landmark_pairs(
    X: FloatArray, landmarks: FloatArray | IntArray | None, midline: FloatArray | IntArray | None
) -> tuple[FloatArray, FloatArray]:
    def landmark_coordinates(values: FloatArray | IntArray, what: str) -> FloatArray:
        a = np.asarray(values)
        if np.issubdtype(a.dtype, np.integer):
            if a.size and (a.min() < 0 or a.max() >= X.shape[0]):
                raise OptionError(f"{what} refer to vertices outside 0..{X.shape[0] - 1}")
            return X[a]
        return np.asarray(a, dtype=np.float64)

    a_list: list[FloatArray] = []
    b_list: list[FloatArray] = []
    if landmarks is not None:
        P = landmark_coordinates(landmarks, "landmarks")
        if P.ndim != 3 or P.shape[1:] != (2, 3):
            raise ArrayShapeError("landmarks must be (k, 2) indices or (k, 2, 3) coordinates; "
                                  f"got shape {np.shape(landmarks)}")
        # each pair both ways, so that the fit does not depend on which is called left
        a_list += [P[:, 0], P[:, 1]]
        b_list += [P[:, 1], P[:, 0]]
    if midline is not None:
        Q = landmark_coordinates(midline, "midline landmarks").reshape(-1, 3)
        a_list.append(Q)
        b_list.append(Q)
    a, b = np.concatenate(a_list), np.concatenate(b_list)
    if landmarks is None or len(a) < 3:
        raise OptionError("landmark-based planes need at least one bilateral pair (landmarks=) "
                          "and three points in all")
    return a, b



"""Point measures: weights ``μ_i`` approximating the surface area carried by each point of a sample.

:func:`point_measure` (Burago, Ivanov & Kurylev 2014): ``area/N``, the
tangent-plane Voronoi cells of :func:`local_voronoi_areas`, Voronoi cells of
the spherical triangulation, the cells of a triangulation of the directions'
convex hull, or a local (tufted Delaunay) triangulation.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from .._typing import FloatArray, IntArray
from ..errors import OptionError, check_choice, check_integer, check_positive
from .arrays import unit_directions
from .curvature import mixed_areas
from .measures import orient_faces_along
from .mesh import TriMesh
from .sampling import _points_array
from .spheres import DeformedSphere

__all__ = [
    "point_measure",
    "local_voronoi_areas",
    "MEASURES",
]

Measure = Literal["uniform", "local", "spherical-voronoi", "hull", "tufted"]

#: Measures of :func:`point_measure`.
MEASURES: tuple[str, ...] = ("uniform", "local", "spherical-voronoi", "hull", "tufted")
#: Rows × neighbours of :func:`_voronoi_cells` computed at once (about 50 MB of temporaries in R³).
_CELL_BLOCK = 1 << 19


def point_measure(
    points: object,
    kind: Measure = "local",
    *,
    area: float | None = None,
    surface: DeformedSphere | None = None,
) -> FloatArray:
    """Weights ``μ_i`` that approximate the surface area carried by each point.

    Parameters
    ----------
    points : (n, d) array_like of float
    kind : {"uniform", "local", "spherical-voronoi", "hull", "tufted"}
        ``"uniform"``: ``area / n`` (needs ``area``; right in expectation for
        uniform samples, but blind to the local density fluctuations of a
        random sample).  ``"local"`` (default): the Voronoi cell of each point
        among its nearest neighbours in its PCA tangent plane
        (:func:`local_voronoi_areas`); needs no global structure, any ambient
        dimension, intrinsic dimension 2.  ``"spherical-voronoi"``: the areas
        of the Voronoi cells of the directions ``x/|x|`` on the unit sphere
        (:class:`scipy.spatial.SphericalVoronoi`), multiplied by the area
        element of ``surface`` if given (3-D only).  ``"hull"``: the mixed
        Voronoi areas (:func:`~spmorph.geometry.mixed_areas`) of the triangulation that the
        convex hull of the directions induces on the points themselves — a
        valid triangulation of a star-shaped surface sampled densely enough
        (3-D only).  ``"tufted"``: the lumped (barycentric) mass of
        robust-laplacian's tufted intrinsic Delaunay triangulation of each
        point's neighbourhood (Sharp & Crane 2020; 3-D only, needs
        robust-laplacian).
    area : float, optional
        Total area, for ``"uniform"``.
    surface : DeformedSphere, optional
        For ``"spherical-voronoi"`` on a deformed sphere.

    Returns
    -------
    (n,) ndarray of float64
        Positive weights.

    References
    ----------
    .. [1] D. Burago, S. Ivanov and Y. Kurylev, "A graph discretization of the
       Laplace–Beltrami operator", Journal of Spectral Theory 4 (2014) 675–714.
    .. [2] N. Sharp and K. Crane, "A Laplacian for nonmanifold triangle
       meshes", Computer Graphics Forum 39(5) (2020) (SGP).

    Examples
    --------
    >>> from spmorph.geometry import sphere_points
    >>> X = sphere_points(500, rng=0)
    >>> mu = point_measure(X, "spherical-voronoi")
    >>> round(float(mu.sum() / np.pi), 6)
    4.0
    """
    X = _points_array(points)
    check_choice("kind", kind, MEASURES)
    n, d = X.shape
    if kind == "uniform":
        if area is None:
            raise OptionError("measure 'uniform' needs the total area (area=...)")
        return np.full(n, check_positive("area", area) / n)
    if kind == "local":
        return local_voronoi_areas(X)
    if d != 3:
        raise OptionError(f"measure {kind!r} needs points in R³; these are in R^{d} "
                          "(use 'uniform' or 'local')")
    if kind == "tufted":
        from .._optional import require

        rl = require("robust_laplacian", "pointcloud", purpose="the 'tufted' point measure")
        _, M = rl.point_cloud_laplacian(X)
        return np.asarray(M.diagonal(), dtype=np.float64)
    U = unit_directions(X)
    if kind == "spherical-voronoi":
        from scipy.spatial import SphericalVoronoi

        try:
            mu = SphericalVoronoi(U).calculate_areas()
        except ValueError as exc:  # duplicate directions, typically
            raise OptionError(f"spherical Voronoi cells of these directions failed: {exc}") from None
        if surface is not None:
            mu = mu * surface.area_element(U)
        return np.asarray(mu, dtype=np.float64)
    from scipy.spatial import ConvexHull

    hull = ConvexHull(U)
    F = orient_faces_along(U, hull.simplices.astype(np.int64), hull.equations[:, :3])
    mu = mixed_areas(TriMesh(X, F))
    if (mu <= 0).any():
        raise OptionError("some points are not vertices of the directions' hull (duplicates?); "
                          "cannot use 'hull'")
    return mu


def local_voronoi_areas(points: object, *, neighbors: int = 16) -> FloatArray:
    """The area of each point's Voronoi cell among its neighbours, in its tangent plane, (n,).

    For each point ``x_i``: its ``neighbors`` nearest points (KD-tree), the
    plane of the two leading principal directions of their offsets
    ``x_j − x_i`` (the tangent plane of a surface, in any ambient dimension),
    the offsets projected to it as ``q_j``, and the area of the cell
    ``{p : p·q_j <= |q_j|²/2 for all j}`` — the Voronoi cell of ``x_i`` in
    the plane.  The cell is the polar polygon of the convex hull of the points
    ``a_j = 2 q_j / |q_j|²``: its vertices are the intersections of the
    bisectors of consecutive hull points.  The hulls come from Graham's scan
    about the point itself, run for a block of points at once (array
    operations over the block, one step per neighbour).  A neighbour that
    coincides with the point has no bisector and cuts nothing.

    Parameters
    ----------
    points : (n, d) array_like of float
        The sample, ``d >= 2``.
    neighbors : int, default 16
        How many nearest points bound each cell, >= 3.

    Returns
    -------
    (n,) ndarray of float64
        Positive areas; ``Σ μ_i`` approximates the surface area (error
        ``O(h²)`` from projecting a curved surface onto tangent planes, ``h`` the
        spacing).  Where the neighbours do not surround a point (a boundary,
        a hole), the cell is unbounded and the point gets the mean area of
        its certified neighbours; so does a point whose cell is not certified by
        its neighbours (a cell vertex farther than half the distance to the
        farthest neighbour, where a point outside the neighbourhood could
        still cut the cell).

    Notes
    -----
    For a uniform random sample this measure tracks the sample's local
    density, which ``area/n`` does not: on the unit sphere with 20,000
    random points the Burago eigenvalues ``l(l+1)``, ``l <= 3``, are within
    2 % with it and 15 % low with ``area/n``.

    References
    ----------
    .. [1] F. Aurenhammer, "Voronoi diagrams — a survey of a fundamental
       geometric data structure", ACM Computing Surveys 23 (1991) 345–405.
    .. [2] R. L. Graham, "An efficient algorithm for determining the convex
       hull of a finite planar set", Information Processing Letters 1 (1972)
       132–133.

    Examples
    --------
    >>> g = np.stack(np.meshgrid(np.arange(8.0), np.arange(8.0)), -1).reshape(-1, 2)
    >>> mu = local_voronoi_areas(g + 1e-9 * np.arange(64)[:, None])   # a unit grid in the plane
    >>> bool(np.allclose(mu[(g[:, 0] % 7 > 0) & (g[:, 1] % 7 > 0)], 1.0))
    True
    """
    from scipy.spatial import cKDTree

    X = _points_array(points)
    n, d = X.shape
    if d < 2:
        raise OptionError("local Voronoi areas need points in at least two dimensions")
    k = check_integer("neighbors", neighbors, minimum=3)
    if n < 4:
        raise OptionError(f"local Voronoi areas need at least 4 points; got {n}")
    tree = cKDTree(X)
    area = np.full(n, np.nan)
    todo = np.arange(n)
    while todo.size:
        kk = min(k, n - 1)
        a, ok = _voronoi_cells(X, tree, todo, kk)
        area[todo[ok]] = a[ok]
        todo = todo[~ok]
        if kk == n - 1 or k >= 4 * neighbors * 4:
            break
        k *= 3  # the few uncertified cells again, with more neighbours
    if todo.size:
        bounded = np.isfinite(area)
        _, nb = tree.query(X[todo], k=min(neighbors, n - 1) + 1)
        good = bounded[nb]
        fallback = np.where(good, np.nan_to_num(area[nb]), 0.0).sum(axis=1) / np.maximum(good.sum(axis=1), 1)
        fallback[good.sum(axis=1) == 0] = np.nan
        area[todo] = fallback
        if not (np.isfinite(area).all() and (area > 0).all()):
            raise OptionError("local Voronoi areas: some points have no bounded cell "
                              "and no neighbour with one")
    return area


def _voronoi_cells(X: FloatArray, tree: object, which: IntArray, k: int) -> tuple[FloatArray, np.ndarray]:
    """Tangent-plane Voronoi areas of the points ``which`` among ``k`` neighbours, and which are certified."""
    areas, certified = np.empty(which.size), np.empty(which.size, dtype=bool)
    rows = max(_CELL_BLOCK // k, 1)
    for block in range(0, which.size, rows):  # rows are independent: bound the (rows, k, d) temporaries
        part = slice(block, block + rows)
        areas[part], certified[part] = _voronoi_block(X, tree, which[part], k)
    return areas, certified


def _voronoi_block(X: FloatArray, tree: object, which: IntArray, k: int) -> tuple[FloatArray, np.ndarray]:
    """:func:`_voronoi_cells` for one block of rows."""
    n = which.size
    _, nb = tree.query(X[which], k=k + 1)  # type: ignore[attr-defined]
    Q = X[nb[:, 1:]] - X[which][:, None, :]  # (n, k, d)
    if X.shape[1] == 2:
        q = Q
    else:  # the two leading principal directions of the offsets span the tangent plane
        _, vecs = np.linalg.eigh(np.matmul(Q.transpose(0, 2, 1), Q))
        q = np.matmul(Q, vecs[:, :, [-1, -2]])
    r2 = (q * q).sum(axis=2)
    a = 2.0 * q / np.maximum(r2, np.finfo(float).tiny)[:, :, None]
    ang = np.arctan2(a[:, :, 1], a[:, :, 0])
    order = np.argsort(ang, axis=1)
    a = np.take_along_axis(a, order[:, :, None], axis=1)
    ang = np.take_along_axis(ang, order, axis=1)
    rows = np.arange(n)[:, None]
    alive, nxt = _polar_hull(a)
    gap = np.where(alive, (ang[rows, nxt] - ang) % (2 * np.pi), 0.0)
    ok = (alive.sum(axis=1) >= 3) & (gap.max(axis=1) < np.pi)
    # the cell vertex between slot j and its next alive slot: p·a_j = 1 = p·a_next
    aj, an = a, a[rows, nxt]
    det = _cross(aj, an)
    safe = np.where(np.abs(det) > 0, det, 1.0)
    v = np.stack([(an[..., 1] - aj[..., 1]) / safe, (aj[..., 0] - an[..., 0]) / safe], axis=-1)
    area = 0.5 * np.where(alive, _cross(v, v[rows, nxt]), 0.0).sum(axis=1)
    # certified: every cell vertex v within half the distance R to the farthest neighbour, so that no
    # point beyond the neighbours (|y| >= R) can lie closer to v than the point itself
    # (|y − v| >= R − |v| >= |v|)
    reach = np.sqrt(np.where(alive, (v * v).sum(axis=2), 0.0).max(axis=1))
    ok &= np.isfinite(area) & (area > 0) & (reach <= 0.5 * np.sqrt(r2.max(axis=1)))
    return area, ok


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def _polar_hull(a: FloatArray) -> tuple[np.ndarray, IntArray]:
    """The convex hull of each row's points ``a`` (``(n, k, 2)``, in ascending angle about the origin).

    Graham's scan about an interior point, for all rows at once: each row
    starts from its point farthest from the origin (a hull vertex) and keeps a
    stack of the points that turn strictly left.  Returns ``alive`` ``(n, k)``
    (the hull's vertices) and ``nxt`` ``(n, k)``, the slot of the next hull
    vertex counter-clockwise (a slot's own index where it is not a vertex).
    Where the origin is not inside the hull (an unbounded cell) the result is
    a star-shaped polygon, which the caller refuses by its angular gap.

    References
    ----------
    R. L. Graham, "An efficient algorithm for determining the convex hull of
    a finite planar set", Information Processing Letters 1 (1972) 132–133.
    """
    n, k = a.shape[:2]
    rows = np.arange(n)
    start = np.argmax((a * a).sum(axis=2), axis=1)
    slot = (start[:, None] + np.arange(k)) % k  # the row's points from its start, in angular order
    b = np.take_along_axis(a, slot[:, :, None], axis=1)
    bx, by = b[:, :, 0].ravel(), b[:, :, 1].ravel()  # flat: row r's point i at r k + i
    base = rows * k
    stack = np.zeros(n * k, dtype=np.int64)  # row r's stack at r k, r k + 1, ...: points of b
    stack[base + 1] = 1
    top = np.ones(n, dtype=np.int64)
    for j in range(2, k + 1):  # j = k closes the polygon at the start
        jj = j % k
        live = rows
        while live.size:  # pop the stack's top while it does not turn strictly left towards point j
            live = live[top[live] >= 1]
            at = base[live] + top[live]
            cur, prev, new = base[live] + stack[at], base[live] + stack[at - 1], base[live] + jj
            cx, cy = bx[cur], by[cur]
            turn = (cx - bx[prev]) * (by[new] - cy) - (cy - by[prev]) * (bx[new] - cx)
            live = live[turn <= 0.0]
            top[live] -= 1
        if jj:
            top += 1
            stack[base + top] = jj
    stack = stack.reshape(n, k)
    size = top + 1
    position = np.arange(k)
    on_hull = position[None, :] < size[:, None]
    hull = np.take_along_axis(slot, stack, axis=1)  # the hull's vertices as sorted slots, in order
    following = np.take_along_axis(hull, np.where(position + 1 < size[:, None], position + 1, 0), axis=1)
    alive = np.zeros((n, k), dtype=bool)
    nxt = np.broadcast_to(np.arange(k), (n, k)).copy()
    r, c = np.nonzero(on_hull)
    alive[r, hull[r, c]] = True
    nxt[r, hull[r, c]] = following[r, c]
    return alive, nxt

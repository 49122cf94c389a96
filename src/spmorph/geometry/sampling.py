"""Surface sampling and ε-nets.

* :func:`sample_surface` — points uniform with respect to surface area on a
  :class:`~spmorph.geometry.spheres.DeformedSphere` (rejection from the
  enclosing sphere, Arvo 2001, or stratified) and :func:`sample_mesh` on any
  :class:`~spmorph.geometry.TriMesh` (area-weighted triangles, uniform
  barycentric coordinates).
* :func:`epsilon_net` — ε-separated, ε-covering subsets (greedy farthest
  point, or greedy in random order through a KD-tree), achieved ε reported;
  :func:`epsilon_net_of_size` — the net of a given number of points, its ε
  measured.

All randomness goes through an ``rng`` argument (``numpy.random.default_rng``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .._typing import FloatArray, IntArray, RngLike
from ..errors import ArrayShapeError, OptionError, check_choice, check_integer, check_positive
from . import shapes
from .mesh import TriMesh
from .spheres import DeformedSphere, sphere_points

__all__ = [
    "sample_surface",
    "sample_mesh",
    "EpsilonNet",
    "epsilon_net",
    "epsilon_net_of_size",
    "SURFACE_SAMPLERS",
    "NET_METHODS",
]

SurfaceSampler = Literal["rejection", "stratified"]
NetMethod = Literal["farthest", "greedy"]

#: Samplers of :func:`sample_surface`.
SURFACE_SAMPLERS: tuple[str, ...] = ("rejection", "stratified")
#: Methods of :func:`epsilon_net`.
NET_METHODS: tuple[str, ...] = ("farthest", "greedy")

def _as_generator(rng: RngLike) -> np.random.Generator:
    return rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)


def _rejection(surface: DeformedSphere, n: int, gen: np.random.Generator) -> FloatArray:
    U0 = np.asarray(shapes.icosphere(5).vertices)
    bound = 1.25 * float(surface.area_element(U0).max())
    while True:
        out: list[FloatArray] = []
        have = 0
        exceeded = False
        while have < n:
            k = int(1.2 * (n - have) * bound / max(surface.area / (4 * np.pi), 1e-300)) + 16
            U = sphere_points(k, 3, rng=gen)
            g = surface.area_element(U)
            if g.max() > bound:
                exceeded = True
                break
            keep = gen.random(k) * bound < g
            out.append(U[keep])
            have += int(keep.sum())
        if not exceeded:
            return surface.point(np.concatenate(out)[:n])
        bound = 2.0 * float(g.max())  # the bound was not one: start again with a true one


def _stratified(surface: DeformedSphere, n: int, gen: np.random.Generator) -> FloatArray:
    nz = max(1, int(math.sqrt(n / 2)))
    nphi = 2 * nz
    # cells of equal solid angle: z in [z_k, z_k+1], phi in [p_j, p_j+1]
    zb = np.linspace(-1.0, 1.0, nz + 1)
    pb = np.linspace(0.0, 2 * np.pi, nphi + 1)
    sub = 4  # sub-grid per cell side, for the cell areas and area-element bounds
    zs = zb[:-1, None] + (np.arange(sub) + 0.5)[None, :] / sub * (zb[1] - zb[0])
    ps = pb[:-1, None] + (np.arange(sub) + 0.5)[None, :] / sub * (pb[1] - pb[0])
    Z = np.broadcast_to(zs[:, None, :, None], (nz, nphi, sub, sub))
    P = np.broadcast_to(ps[None, :, None, :], (nz, nphi, sub, sub))
    S = np.sqrt(1 - Z * Z)
    U = np.stack([S * np.cos(P), S * np.sin(P), Z], -1).reshape(-1, 3)
    g = surface.area_element(U).reshape(nz * nphi, sub * sub)
    cell_area = g.mean(axis=1)
    cell_bound = 1.25 * g.max(axis=1)
    # systematic allocation: point k goes to the cell holding (k + U)/n of the cumulative area
    cdf = np.cumsum(cell_area)
    cdf /= cdf[-1]
    cells = np.minimum(np.searchsorted(cdf, (np.arange(n) + gen.random()) / n, side="right"), nz * nphi - 1)
    result = np.empty((n, 3))
    todo = np.arange(n)
    for _ in range(200):
        c = cells[todo]
        iz, ip = c // nphi, c % nphi
        z = zb[iz] + gen.random(todo.size) * (zb[1] - zb[0])
        p = pb[ip] + gen.random(todo.size) * (pb[1] - pb[0])
        s = np.sqrt(np.maximum(1 - z * z, 0.0))
        Ut = np.stack([s * np.cos(p), s * np.sin(p), z], -1)
        gt = surface.area_element(Ut)
        if (gt > cell_bound[c]).any():
            return _stratified_restart(surface, n, gen)
        keep = gen.random(todo.size) * cell_bound[c] < gt
        result[todo[keep]] = surface.point(Ut[keep])
        todo = todo[~keep]
        if todo.size == 0:
            return result
    raise RuntimeError("stratified sampling did not finish in 200 rejection rounds")  # pragma: no cover


def _stratified_restart(surface: DeformedSphere, n: int, gen: np.random.Generator) -> FloatArray:
    # An area-element bound from the cell sub-grid failed; fall back to global rejection (still exact).
    return _rejection(surface, n, gen)


def sample_surface(
    surface: DeformedSphere, n: int, *, method: SurfaceSampler = "rejection", rng: RngLike = None
) -> FloatArray:
    """``n`` points on a deformed sphere, uniform with respect to its surface area.

    Parameters
    ----------
    surface : DeformedSphere
    n : int
        Number of points, >= 1.
    method : {"rejection", "stratified"}
        ``"rejection"``: directions uniform on the unit sphere (the enclosing
        parametrization), accepted with probability ``(dA/dΩ)/B`` for a bound
        ``B >= max dA/dΩ`` (Arvo 2001); independent samples.  ``"stratified"``:
        the ``(cos θ, φ)`` rectangle cut into about ``n`` cells of equal solid
        angle; points assigned to cells by systematic sampling of the
        cumulative cell areas (so counts are proportional to area within one
        point), then placed in their cell by rejection; lower variance of
        area fractions, samples not independent.
    rng : int, Generator or None

    Returns
    -------
    (n, 3) ndarray of float64
        Points on the surface.

    Notes
    -----
    The bound ``B`` is 1.25 × the largest area element seen on a level-5
    icosphere (per cell on a 4 × 4 sub-grid for ``"stratified"``); if a
    proposal ever exceeds it, rejection restarts with a larger bound and the
    stratified sampler falls back to plain rejection, so the density stays
    exactly uniform.

    References
    ----------
    .. [1] J. Arvo, "Stratified sampling of 2-manifolds", SIGGRAPH 2001
       course notes "State of the art in Monte Carlo ray tracing for
       realistic image synthesis".

    Examples
    --------
    >>> X = sample_surface(DeformedSphere({(2, 0): 0.2}), 100, rng=0)
    >>> X.shape
    (100, 3)
    """
    if not isinstance(surface, DeformedSphere):
        raise OptionError(f"surface must be a DeformedSphere; got {type(surface).__name__} "
                          "(use sample_mesh for a TriMesh)")
    n = check_integer("n", n, minimum=1)
    check_choice("method", method, SURFACE_SAMPLERS)
    gen = _as_generator(rng)
    return _rejection(surface, n, gen) if method == "rejection" else _stratified(surface, n, gen)


def sample_mesh(
    mesh: TriMesh, n: int, *, rng: RngLike = None, barycentric: bool = False
) -> tuple[FloatArray, IntArray] | tuple[FloatArray, IntArray, FloatArray]:
    """``n`` points uniform with respect to area on a triangle mesh.

    Triangles are drawn with probability proportional to their area, and a
    point in the triangle by uniform barycentric coordinates
    ``(1 − √s, √s (1 − t), √s t)`` with ``s, t`` uniform on ``[0, 1]``.

    Parameters
    ----------
    mesh : TriMesh
        The surface.
    n : int
        How many points, >= 1.
    rng : int, numpy.random.Generator or None, optional
        The random source.
    barycentric : bool, default False
        Also return each point's barycentric coordinates.

    Returns
    -------
    points : (n, 3) ndarray of float64
    faces : (n,) ndarray of int64
        The triangle each point lies in.
    weights : (n, 3) ndarray of float64
        Only with ``barycentric=True``: the point's barycentric coordinates
        in its triangle (corner order of ``mesh.faces``), to interpolate
        per-vertex or per-corner data (colours, texture coordinates) there.

    References
    ----------
    .. [1] G. Turk, "Generating random points in triangles", Graphics Gems
       (1990) 24–28.

    Examples
    --------
    >>> X, f = sample_mesh(shapes.icosphere(1), 10, rng=0)
    >>> X.shape, f.shape
    ((10, 3), (10,))
    """
    if not isinstance(mesh, TriMesh):
        raise OptionError(f"mesh must be a TriMesh; got {type(mesh).__name__}")
    n = check_integer("n", n, minimum=1)
    areas = np.asarray(mesh.face_areas)
    if mesh.n_faces == 0 or not areas.sum() > 0:
        raise OptionError("the mesh has no area to sample from")
    gen = _as_generator(rng)
    cdf = np.cumsum(areas)
    f = np.minimum(np.searchsorted(cdf, gen.random(n) * cdf[-1], side="right"), mesh.n_faces - 1)
    f = f.astype(np.int64)
    s = np.sqrt(gen.random(n))
    t = gen.random(n)
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    W = np.stack([1 - s, s * (1 - t), s * t], axis=1)
    P = np.einsum("nc,ncd->nd", W, V[F[f]])
    return (P, f, W) if barycentric else (P, f)


@dataclass(frozen=True)
class EpsilonNet:
    """An ε-net: indices into the input points and the ε it achieves."""

    indices: IntArray
    """(k,) int64 indices of the chosen points, in the order chosen."""
    epsilon: float
    """The requested ε."""
    separation: float
    """The smallest distance between two chosen points (>= ε for an ε-separated net)."""
    covering: float
    """The largest distance from an input point to its nearest chosen point (<= ε: ε-covering)."""


def _points_array(points: object) -> FloatArray:
    X = np.asarray(points, dtype=np.float64)
    if X.ndim != 2 or X.shape[0] == 0:
        raise ArrayShapeError(f"points must be a non-empty (n, d) array; got shape {X.shape}")
    if not np.isfinite(X).all():
        raise ArrayShapeError("points have NaN or infinite coordinates")
    return np.ascontiguousarray(X)


def epsilon_net(
    points: object, epsilon: float, *, method: NetMethod = "farthest", rng: RngLike = None
) -> EpsilonNet:
    """An ε-separated subset of ``points`` that covers them within ε.

    Parameters
    ----------
    points : (n, d) array_like of float
    epsilon : float
        The target ε > 0.
    method : {"farthest", "greedy"}
        ``"farthest"``: greedy farthest-point sampling (Gonzalez 1985) from
        point 0 (or a random one with ``rng``), stopping when the farthest
        remaining point is closer than ε; ``O(n k)`` for ``k`` chosen points.
        ``"greedy"``: points visited in random order, each kept unless a kept
        point lies within ε — computed by rounds over the KD-tree graph of
        pairs closer than ε (a point is kept when it precedes all its
        undecided neighbours), ``O(n log n + pairs)``.
    rng : int, Generator or None

    Returns
    -------
    EpsilonNet
        With ``separation >= ε`` and ``covering < ε`` (both measured).

    References
    ----------
    .. [1] T. F. Gonzalez, "Clustering to minimize the maximum intercluster
       distance", Theoretical Computer Science 38 (1985) 293–306.
    .. [2] G. E. Blelloch, J. T. Fineman and J. Shun, "Greedy sequential
       maximal independent set and matching are parallel on average", SPAA 2012.

    Examples
    --------
    >>> X = sphere_points(2000, rng=0)
    >>> net = epsilon_net(X, 0.3)
    >>> bool(net.separation >= 0.3 and net.covering < 0.3)
    True
    """
    from scipy.spatial import cKDTree

    from .neighbors import radius_pairs

    X = _points_array(points)
    eps = check_positive("epsilon", epsilon)
    check_choice("method", method, NET_METHODS)
    n = X.shape[0]
    gen = _as_generator(rng)
    if method == "farthest":
        start = 0 if rng is None else int(gen.integers(n))
        chosen = [start]
        dist = np.linalg.norm(X - X[start], axis=1)
        while True:
            far = int(np.argmax(dist))
            if dist[far] < eps:
                break
            chosen.append(far)
            np.minimum(dist, np.linalg.norm(X - X[far], axis=1), out=dist)
        idx = np.asarray(chosen, dtype=np.int64)
    else:
        i, j, _ = radius_pairs(X, eps)
        priority = gen.permutation(n)
        state = np.zeros(n, dtype=np.int8)  # 0 undecided, 1 kept, 2 dropped
        while True:
            undecided = state == 0
            if not undecided.any():
                break
            live = undecided[i] & undecided[j]
            # a point is kept when no undecided neighbour has a smaller priority
            beaten = np.zeros(n, dtype=bool)
            a, b = i[live], j[live]
            beaten[np.where(priority[a] < priority[b], b, a)] = True
            new = undecided & ~beaten
            state[new] = 1
            kept_i, kept_j = state[i] == 1, state[j] == 1
            drop = np.zeros(n, dtype=bool)
            drop[j[kept_i]] = True
            drop[i[kept_j]] = True
            state[drop & (state == 0)] = 2
        idx = np.flatnonzero(state == 1).astype(np.int64)
        idx = idx[np.argsort(priority[idx])]
    tree = cKDTree(X[idx])
    covering = float(tree.query(X)[0].max())
    separation = float(tree.query(X[idx], k=2)[0][:, 1].min()) if idx.size > 1 else math.inf
    return EpsilonNet(idx, eps, separation, covering)


def epsilon_net_of_size(points: object, size: int, *, rng: RngLike = None) -> EpsilonNet:
    """The first ``size`` points of greedy farthest-point sampling: an ε-net of ``size`` points, ε measured.

    Farthest-point sampling (Gonzalez 1985) adds, one at a time, the input
    point farthest from those chosen.  After ``size`` points the largest
    distance from an input point to the chosen ones is the covering radius
    ``ε``, and every two chosen points are at least as far apart as the
    distance at which the last one was added, which is ``>= ε``: the subset
    is an ε-separated ε-net of the input with ``ε`` as reported.  Distances
    are updated through a KD-tree, only within the current covering radius
    of the newly chosen point (no other distance can shrink), so the cost is
    about ``O(n log n · log size)`` rather than the ``O(n · size)`` of
    :func:`epsilon_net`'s ``"farthest"``.

    Parameters
    ----------
    points : (n, d) array_like of float
    size : int
        Points of the net, ``1 <= size <= n``.
    rng : int, Generator or None
        Picks the first point (point 0 when None).

    Returns
    -------
    EpsilonNet
        ``epsilon`` = ``covering`` (the measured covering radius of the
        input) and ``separation >= epsilon``.

    Examples
    --------
    >>> X = sphere_points(5000, rng=0)
    >>> net = epsilon_net_of_size(X, 300)
    >>> net.indices.size, bool(net.separation >= net.epsilon == net.covering)
    (300, True)
    """
    from scipy.spatial import cKDTree

    X = _points_array(points)
    n = X.shape[0]
    size = check_integer("size", size, minimum=1, maximum=n)
    gen = _as_generator(rng)
    start = 0 if rng is None else int(gen.integers(n))
    tree = cKDTree(X)
    dist = np.linalg.norm(X - X[start], axis=1)
    chosen = np.empty(size, dtype=np.int64)
    chosen[0] = start
    for k in range(1, size):
        far = int(np.argmax(dist))
        chosen[k] = far
        near = np.asarray(tree.query_ball_point(X[far], float(dist[far])), dtype=np.int64)
        if near.size:
            np.minimum.at(dist, near, np.linalg.norm(X[near] - X[far], axis=1))
        dist[far] = 0.0
    covering = float(dist.max())
    separation = float(cKDTree(X[chosen]).query(X[chosen], k=2)[0][:, 1].min()) if size > 1 else math.inf
    return EpsilonNet(chosen, covering, separation, covering)

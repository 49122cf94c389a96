"""Analytic surfaces, and (re-exported from :mod:`spmorph.geometry.exact`) their exact reference values.

Surfaces (each a :class:`~spmorph.geometry.TriMesh`, consistently oriented
with outward normals, i.e. positive signed volume for closed ones):
:func:`icosphere`, :func:`geodesic_sphere`, :func:`latlon_sphere`,
:func:`random_sphere`, :func:`fibonacci_sphere`, :func:`ellipsoid`, :func:`torus`,
:func:`harmonic_sphere`, :func:`grid` and :func:`unit_square`.

The exact fields, spectra, areas, curvatures and closest-point maps of these
surfaces are defined in :mod:`spmorph.geometry.exact` (its conventions: ``Δ =
div grad``, ``H = (κ₁ + κ₂) / 2`` positive on a sphere with outward normals,
polar angle ``θ`` from +z) and re-exported here, so that
``shapes.icosphere(3)`` and ``shapes.sphere_spectrum(16)`` read side by side.
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math as _math
from collections.abc import Mapping as _Mapping

import numpy as _np

from .._typing import Faces as _Faces
from .._typing import RngLike as _RngLike
from .._typing import Vertices as _Vertices
from ..errors import MeshError as _MeshError
from ..errors import OptionError as _OptionError
from ..errors import check_choice as _check_choice
from ..errors import check_integer as _check_integer
from ..errors import check_positive as _check_positive
from ..errors import describe_indices as _describe_indices
from .arrays import as_points as _as_points
from .exact import (
    DistinctEigenvalues,
    ellipsoid_area,
    ellipsoid_curvature,
    ellipsoid_projection,
    real_spherical_harmonic,
    sphere_curvature,
    sphere_distinct_eigenvalues,
    sphere_laplacian_of_x_squared,
    sphere_projection,
    sphere_spectrum,
    square_dirichlet_spectrum,
    square_neumann_spectrum,
    torus_curvature,
    torus_projection,
)
from .exact import check_degree_order as _check_degree_order
from .measures import orient_faces_along as _orient_faces_along
from .mesh import TriMesh as _TriMesh

__all__ = [
    "MAX_ICOSPHERE_LEVEL",
    "MAX_GEODESIC_FREQUENCY",
    "icosphere",
    "geodesic_sphere",
    "latlon_sphere",
    "LATLON_TRIANGULATIONS",
    "spherical_delaunay_violation",
    "random_sphere",
    "star_triangulation",
    "fibonacci_sphere",
    "ellipsoid",
    "torus",
    "harmonic_sphere",
    "grid",
    "unit_square",
    "real_spherical_harmonic",
    "sphere_laplacian_of_x_squared",
    "DistinctEigenvalues",
    "sphere_spectrum",
    "sphere_distinct_eigenvalues",
    "square_neumann_spectrum",
    "square_dirichlet_spectrum",
    "ellipsoid_area",
    "sphere_curvature",
    "ellipsoid_curvature",
    "torus_curvature",
    "sphere_projection",
    "torus_projection",
    "ellipsoid_projection",
]

#: Highest icosphere subdivision level accepted (level 10 has 10,485,762 vertices).
MAX_ICOSPHERE_LEVEL = 10

#: Icosphere level whose vertices :func:`harmonic_sphere` uses to check ``r > 0``.
_HARMONIC_CHECK_LEVEL = 6


# -- spheres ------------------------------------------------------------------

_GOLDEN = (1.0 + _math.sqrt(5.0)) / 2.0

# The regular icosahedron: vertices at the cyclic permutations of (0, ±1, ±t),
# t the golden ratio; faces counter-clockwise seen from outside.
_ICOSAHEDRON_VERTICES = _np.array(
    [
        [-1, _GOLDEN, 0], [1, _GOLDEN, 0], [-1, -_GOLDEN, 0], [1, -_GOLDEN, 0],
        [0, -1, _GOLDEN], [0, 1, _GOLDEN], [0, -1, -_GOLDEN], [0, 1, -_GOLDEN],
        [_GOLDEN, 0, -1], [_GOLDEN, 0, 1], [-_GOLDEN, 0, -1], [-_GOLDEN, 0, 1],
    ],
    dtype=_np.float64,
)  # fmt: skip
_ICOSAHEDRON_FACES = _np.array(
    [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ],
    dtype=_np.int64,
)  # fmt: skip


def _icosphere_arrays(level: int) -> tuple[_Vertices, _Faces]:
    """Unit icosphere vertices and faces after ``level`` subdivisions.

    Each step adds one vertex per edge (its midpoint pushed to the sphere)
    after the existing ones, so the vertices of level ``k`` are the first
    ``10·4ᵏ + 2`` vertices of every finer level; the four children of face
    ``f`` are faces ``4f .. 4f + 3``.  The edges are tracked through the
    subdivision (each edge splits in two, each face adds three), so no step
    has to sort or search for shared edges.
    """
    V = _ICOSAHEDRON_VERTICES / _np.linalg.norm(_ICOSAHEDRON_VERTICES, axis=1, keepdims=True)
    F = _ICOSAHEDRON_FACES
    # side k of a face runs from corner k to corner k+1: (a, b), (b, c), (c, a)
    sides = _np.sort(_np.stack([F, _np.roll(F, -1, axis=1)], axis=-1), axis=-1).reshape(-1, 2)
    E, FE = _np.unique(sides, axis=0, return_inverse=True)  # (30, 2) edges, side -> edge
    FE = FE.reshape(-1, 3).astype(_np.int64)
    for _ in range(level):
        n, m, e = V.shape[0], F.shape[0], E.shape[0]
        mid = V[E[:, 0]] + V[E[:, 1]]
        mid /= _np.linalg.norm(mid, axis=1, keepdims=True)
        V = _np.concatenate([V, mid])
        a, b, c = F[:, 0], F[:, 1], F[:, 2]
        e_ab, e_bc, e_ca = FE[:, 0], FE[:, 1], FE[:, 2]
        ab, bc, ca = n + e_ab, n + e_bc, n + e_ca

        def half(edge: _np.ndarray, vertex: _np.ndarray, E: _np.ndarray = E) -> _np.ndarray:
            # edge k splits into 2k (first end .. midpoint) and 2k+1 (midpoint .. second end)
            return 2 * edge + (E[edge, 0] != vertex)

        inner = 2 * e + 3 * _np.arange(m, dtype=_np.int64)  # edges ab-bc, bc-ca, ca-ab
        F = _np.stack(
            [
                _np.stack([a, ab, ca], axis=1),
                _np.stack([b, bc, ab], axis=1),
                _np.stack([c, ca, bc], axis=1),
                _np.stack([ab, bc, ca], axis=1),
            ],
            axis=1,
        ).reshape(4 * m, 3)
        FE = _np.stack(
            [
                _np.stack([half(e_ab, a), inner + 2, half(e_ca, a)], axis=1),
                _np.stack([half(e_bc, b), inner, half(e_ab, b)], axis=1),
                _np.stack([half(e_ca, c), inner + 1, half(e_bc, c)], axis=1),
                _np.stack([inner, inner + 1, inner + 2], axis=1),
            ],
            axis=1,
        ).reshape(4 * m, 3)
        k = _np.arange(e, dtype=_np.int64)
        split = _np.stack([_np.stack([E[:, 0], n + k], axis=1), _np.stack([n + k, E[:, 1]], axis=1)], axis=1)
        E = _np.concatenate(
            [split.reshape(2 * e, 2), _np.stack([ab, bc, bc, ca, ca, ab], axis=1).reshape(3 * m, 2)]
        )
    return V, F


def icosphere(level: int = 3, *, radius: float = 1.0) -> _TriMesh:
    """A sphere from a regular icosahedron subdivided ``level`` times.

    Every subdivision splits each triangle into four at its edge midpoints,
    which are then pushed radially onto the sphere.

    Parameters
    ----------
    level : int, default 3
        Number of subdivisions, 0 (the icosahedron) to 10.
    radius : float, default 1.0
        Sphere radius, > 0.

    Returns
    -------
    TriMesh
        ``10·4^level + 2`` vertices and ``20·4^level`` faces (level 5: 10,242
        vertices; level 7: 163,842; level 8: 655,362), outward oriented,
        vertices exactly on the sphere up to rounding.

    Raises
    ------
    OptionError
        If ``level`` is not an integer in 0..10 or ``radius`` is not > 0.

    Notes
    -----
    Deterministic: the vertices of level k are the first ``10·4ᵏ + 2``
    vertices of every finer level, and the four children of face f are
    faces ``4f .. 4f+3``.  Edge lengths vary by about 20 % across the mesh
    (the 12 original vertices have valence 5, all others 6); the area error
    ``4πR² − A`` falls by a factor of about 4 per level.

    Examples
    --------
    >>> mesh = icosphere(2)
    >>> mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic
    (162, 320, 2)
    >>> round(mesh.area, 3)
    12.33
    """
    level = _check_integer("level", level, minimum=0, maximum=MAX_ICOSPHERE_LEVEL)
    radius = _check_positive("radius", radius)
    V, F = _icosphere_arrays(level)
    if radius != 1.0:
        V = V * radius
    return _TriMesh(V, F)


#: Highest frequency :func:`geodesic_sphere` accepts (10,240,002 vertices, as icosphere level 10).
MAX_GEODESIC_FREQUENCY = 1024


def geodesic_sphere(frequency: int, *, radius: float = 1.0) -> _TriMesh:
    """A class-I icosahedral geodesic sphere of any frequency: ``10ν² + 2`` vertices.

    Each face of the regular icosahedron is cut into ``ν²`` triangles by the
    grid of points ``(i·B + j·C + (ν − i − j)·A) / ν`` (``A, B, C`` its corners),
    and the grid points are pushed radially onto the sphere.  Unlike
    :func:`icosphere`, which only reaches ``ν = 2^level``, any point count
    ``10ν² + 2`` can be had (``ν = 28``: 7,842 vertices).

    Parameters
    ----------
    frequency : int
        ``ν``, the number of segments each icosahedron edge is cut into, 1 to 1024.
    radius : float, default 1.0

    Returns
    -------
    TriMesh
        ``10ν² + 2`` vertices and ``20ν²`` faces, outward oriented; the 12
        icosahedron vertices have valence 5, every other vertex 6.

    Notes
    -----
    A point shared by two faces (on an icosahedron edge or corner) is
    computed once, from its integer weights on the icosahedron's vertices in
    a fixed order, so the mesh has no duplicate vertices.  The projection is
    the plain radial one of each flat grid point (not the recursive midpoint
    projection of :func:`icosphere`), so ``geodesic_sphere(2**L)`` has the
    same connectivity as ``icosphere(L)`` but slightly different vertex
    positions away from the icosahedron's edges.

    Examples
    --------
    >>> mesh = geodesic_sphere(28)
    >>> mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic
    (7842, 15680, 2)
    """
    nu = _check_integer("frequency", frequency, minimum=1, maximum=MAX_GEODESIC_FREQUENCY)
    radius = _check_positive("radius", radius)
    corners = _ICOSAHEDRON_VERTICES / _np.linalg.norm(_ICOSAHEDRON_VERTICES, axis=1, keepdims=True)
    i, j = (g.ravel() for g in _np.meshgrid(_np.arange(nu + 1), _np.arange(nu + 1), indexing="ij"))
    keep = i + j <= nu
    i, j = i[keep], j[keep]
    local = -_np.ones((nu + 1, nu + 1), dtype=_np.int64)
    local[i, j] = _np.arange(i.size)
    F0 = _ICOSAHEDRON_FACES
    m = F0.shape[0]
    # a point is its (vertex, weight) pairs on the icosahedron's corners, weights (ν − i − j, i, j) on the
    # corners (a, b, c) of a face; as one sorted key per point, a point shared by faces has one key, and its
    # coordinates are computed from the key alone (so in one floating-point order)
    verts = _np.repeat(F0[:, None, :], i.size, axis=1)                        # (m, p, 3)
    weights = _np.broadcast_to(_np.stack([nu - i - j, i, j], axis=1), (m, i.size, 3))
    keys = -_np.sort(-_np.where(weights > 0, verts * (nu + 1) + weights, -1).reshape(-1, 3), axis=1)
    unique, inverse = _np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.reshape(m, i.size)
    used = unique >= 0
    Vi, W = _np.where(used, unique // (nu + 1), 0), _np.where(used, unique % (nu + 1), 0).astype(_np.float64)
    P = (W[:, 0, None] * corners[Vi[:, 0]] + W[:, 1, None] * corners[Vi[:, 1]]
         + W[:, 2, None] * corners[Vi[:, 2]])
    P /= _np.linalg.norm(P, axis=1, keepdims=True)
    up_i, up_j = _np.nonzero(_np.add.outer(_np.arange(nu), _np.arange(nu)) <= nu - 1)
    dn_i, dn_j = _np.nonzero(_np.add.outer(_np.arange(nu), _np.arange(nu)) <= nu - 2)
    up = _np.stack([local[up_i, up_j], local[up_i + 1, up_j], local[up_i, up_j + 1]], axis=1)
    down = _np.stack([local[dn_i + 1, dn_j], local[dn_i + 1, dn_j + 1], local[dn_i, dn_j + 1]], axis=1)
    small = _np.concatenate([up, down])                                       # (ν², 3) local indices
    F = inverse[:, small].reshape(-1, 3)
    centroids = P[F].mean(axis=1)
    return _TriMesh(radius * P, _orient_faces_along(P, F, centroids))


#: How :func:`latlon_sphere` triangulates its points.
LATLON_TRIANGULATIONS: tuple[str, ...] = ("grid", "delaunay")


def latlon_sphere(
    n_lat: int = 32, n_lon: int = 64, *, radius: float = 1.0, triangulation: str = "grid"
) -> _TriMesh:
    """A latitude–longitude ("UV") sphere with one vertex at each pole.

    Parameters
    ----------
    n_lat : int, default 32
        Number of latitude bands between the poles, >= 2 (so ``n_lat − 1``
        rings of vertices at polar angles ``θ_i = π i / n_lat``).
    n_lon : int, default 64
        Number of vertices per ring, >= 3, at azimuths ``φ_j = 2π j / n_lon``.
    radius : float, default 1.0
        Sphere radius, > 0.
    triangulation : {"grid", "delaunay"}, default "grid"
        ``"grid"`` splits every quad between two rings along the same
        diagonal (from its north-west to its south-east corner);
        ``"delaunay"`` triangulates the same points by their convex hull
        (Qhull through :class:`scipy.spatial.ConvexHull`), which is the
        spherical Delaunay triangulation, as a program that triangulates a
        point set would.

    Returns
    -------
    TriMesh
        ``2 + (n_lat − 1)·n_lon`` vertices (north pole first, south pole
        last, rings from north to south) and ``2·n_lon·(n_lat − 1)`` faces:
        one fan of ``n_lon`` triangles at each pole and two triangles per
        quad between rings, all outward oriented.

    Raises
    ------
    OptionError
        For counts out of range or a radius that is not > 0.

    Notes
    -----
    Vertices crowd at the poles (ring circumference ``∝ sin θ``), so
    triangles there are thin slivers: a deliberately anisotropic, irregular
    test mesh, unlike :func:`icosphere`.

    The four corners of a quad between two rings are cocircular (an
    isosceles trapezoid on the sphere), so both of its diagonals are
    Delaunay and both triangulations are spherical Delaunay triangulations
    (:func:`spherical_delaunay_violation` is zero to round-off for either).
    They differ only in which diagonal splits each quad: the grid uses the
    same one everywhere, Qhull's choice varies from quad to quad.  The
    cotangent stiffness matrices are equal (the weight of a cocircular
    diagonal is zero), but vertex areas that depend on the triangles (the
    barycentric and the mixed Voronoi areas) differ, most near the poles.

    Examples
    --------
    >>> mesh = latlon_sphere(8, 16)
    >>> mesh.n_vertices, mesh.n_faces, mesh.is_closed
    (114, 224, True)
    >>> hull = latlon_sphere(8, 16, triangulation="delaunay")
    >>> bool((hull.vertices == mesh.vertices).all()), hull.n_faces
    (True, 224)
    """
    n_lat = _check_integer("n_lat", n_lat, minimum=2)
    n_lon = _check_integer("n_lon", n_lon, minimum=3)
    radius = _check_positive("radius", radius)
    _check_choice("triangulation", triangulation, LATLON_TRIANGULATIONS)
    theta = _np.pi * _np.arange(1, n_lat) / n_lat
    phi = 2.0 * _np.pi * _np.arange(n_lon) / n_lon
    st, ct = _np.sin(theta)[:, None], _np.cos(theta)[:, None]
    ring = _np.stack(
        [st * _np.cos(phi), st * _np.sin(phi), _np.broadcast_to(ct, (n_lat - 1, n_lon))], axis=-1
    ).reshape(-1, 3)
    V = radius * _np.concatenate([[[0.0, 0.0, 1.0]], ring, [[0.0, 0.0, -1.0]]])
    north, south = 0, V.shape[0] - 1
    idx = 1 + _np.arange((n_lat - 1) * n_lon, dtype=_np.int64).reshape(n_lat - 1, n_lon)
    nxt = _np.roll(idx, -1, axis=1)  # next vertex east on the same ring
    # quad (i, j), (i+1, j), (i+1, j+1), (i, j+1): θ grows south, φ east; e_θ × e_φ = e_r
    p00, p10, p11, p01 = idx[:-1], idx[1:], nxt[1:], nxt[:-1]
    quads = _np.stack(
        [_np.stack([p00, p10, p11], axis=-1), _np.stack([p00, p11, p01], axis=-1)], axis=-2
    ).reshape(-1, 3)
    top = _np.stack([_np.full(n_lon, north), idx[0], nxt[0]], axis=1)
    bottom = _np.stack([idx[-1], _np.full(n_lon, south), nxt[-1]], axis=1)
    if triangulation == "delaunay":
        hull = star_triangulation(V)
        missing = _np.setdiff1d(_np.arange(V.shape[0]), _np.asarray(hull.faces).ravel())
        if missing.size:  # pragma: no cover - Qhull kept every point of these lattices up to 300 x 600
            raise _MeshError(f"the convex hull left out {_describe_indices(missing)} lat-long points")
        return hull
    F = _np.concatenate([top, quads, bottom]).astype(_np.int64)
    return _TriMesh(V, F)


def spherical_delaunay_violation(mesh: _TriMesh) -> float:
    """How far a triangulation of points on a sphere is from being Delaunay (0 or less: it is).

    On a sphere the circumcircle of a triangle is the sphere's intersection
    with the plane through its corners, and the triangle is Delaunay when no
    vertex lies strictly beyond that plane (inside the cap the circle
    bounds).  Returned: the largest ``n_t · (x − p_t)`` over faces ``t`` and
    vertices ``x``, with ``n_t`` the unit outward normal of face ``t`` and
    ``p_t`` one of its corners, in units of the sphere's radius; round-off
    makes it ``~1e-16`` for a Delaunay triangulation with cocircular
    vertices.  Brute force, ``O(faces · vertices)``: for small meshes (tests).

    Parameters
    ----------
    mesh : TriMesh
        A closed triangulation of points on a sphere about the origin, faces
        outward.

    Returns
    -------
    float
        The largest distance of a vertex beyond a face's circumcircle plane,
        over the sphere's radius.

    Examples
    --------
    >>> spherical_delaunay_violation(icosphere(1)) < 1e-12
    True
    """
    V = _np.asarray(mesh.vertices)
    P = V[_np.asarray(mesh.faces)]
    n = _np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    n /= _np.linalg.norm(n, axis=1, keepdims=True)
    radius = float(_np.linalg.norm(V, axis=1).max())
    offsets = _np.einsum("ij,ij->i", n, P[:, 0])
    return float((V @ n.T - offsets[None, :]).max()) / radius


def star_triangulation(points: object) -> _TriMesh:
    """Triangulate points of a surface star-shaped about the origin by the convex hull of their directions.

    The hull of the unit directions ``x / |x|`` is a triangulation of the
    sphere; carried back to the points it triangulates any star-shaped
    surface (a deformed sphere, an ellipsoid), faces outward.  Every point is
    kept, in order, so fields on the points are fields on the mesh.

    Parameters
    ----------
    points : (n, 3) array_like of float
        Points of the surface, none at the origin.

    Returns
    -------
    TriMesh
        The points, in order, with the hull's faces oriented outward.

    Examples
    --------
    >>> import numpy as np
    >>> X = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 2, 0], [0, -2, 0], [0, 0, 3], [0, 0, -3]])
    >>> star_triangulation(X).n_faces
    8
    """
    from scipy.spatial import ConvexHull

    X = _as_points(points)
    U = X / _np.linalg.norm(X, axis=1, keepdims=True)
    hull = ConvexHull(U)
    return _TriMesh(X, _orient_faces_along(U, hull.simplices.astype(_np.int64), hull.equations[:, :3]))


def _hull_mesh(points: _np.ndarray) -> _TriMesh:
    """The convex hull of points on the unit sphere, faces outward, unused points dropped."""
    mesh = star_triangulation(points)
    used = _np.zeros(mesh.n_vertices, dtype=bool)
    used[_np.asarray(mesh.faces).ravel()] = True
    if used.all():
        return mesh
    remap = _np.cumsum(used) - 1  # points Qhull judged coplanar within its round-off
    return _TriMesh(_np.asarray(mesh.vertices)[used], remap[_np.asarray(mesh.faces)])


def random_sphere(n: int, *, rng: _RngLike = None) -> _TriMesh:
    """The convex hull of ``n`` independent uniform random points on the unit sphere.

    Parameters
    ----------
    n : int
        Number of points, >= 4.
    rng : int, numpy.random.Generator or None
        Seed or generator, passed to :func:`numpy.random.default_rng`.

    Returns
    -------
    TriMesh
        The points (normalized Gaussian vectors) as vertices, in the order
        drawn, and the hull's ``2n − 4`` triangles, outward oriented.

    Notes
    -----
    The triangulation is the Delaunay triangulation of the sphere (the
    convex hull of points on a sphere), computed by Qhull through
    :class:`scipy.spatial.ConvexHull`; uniform random points give very
    irregular triangles of widely varying size.  A point Qhull judged
    coplanar with a hull facet within its round-off would be dropped; this
    did not happen in checks with up to 10⁶ points (seed 0).

    Examples
    --------
    >>> mesh = random_sphere(100, rng=0)
    >>> mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic
    (100, 196, 2)
    """
    n = _check_integer("n", n, minimum=4)
    X = _np.random.default_rng(rng).standard_normal((n, 3))
    norm = _np.linalg.norm(X, axis=1, keepdims=True)
    return _hull_mesh(X / norm)


def fibonacci_sphere(n: int) -> _TriMesh:
    """The convex hull of ``n`` near-uniform points on a Fibonacci (golden-angle) spiral.

    Parameters
    ----------
    n : int
        Number of points, >= 4.

    Returns
    -------
    TriMesh
        ``n`` vertices with ``z_i = 1 − (2i + 1)/n`` and azimuth
        ``φ_i = i · π (3 − √5)``, ``i = 0 … n−1``, and the hull's ``2n − 4``
        triangles, outward oriented.

    Notes
    -----
    Each point stands for an equal area ``4π/n`` (the spiral samples ``z``
    uniformly), and the golden angle spreads the azimuths evenly, giving a
    nearly uniform, unstructured point set (González 2010).

    References
    ----------
    .. [1] Á. González, "Measurement of areas on a sphere using Fibonacci and
       latitude–longitude lattices", Mathematical Geosciences 42 (2010) 49–64.

    Examples
    --------
    >>> mesh = fibonacci_sphere(200)
    >>> mesh.n_vertices, mesh.n_faces, mesh.is_closed
    (200, 396, True)
    """
    n = _check_integer("n", n, minimum=4)
    i = _np.arange(n, dtype=_np.float64)
    z = 1.0 - (2.0 * i + 1.0) / n
    rho = _np.sqrt(_np.maximum(1.0 - z * z, 0.0))
    phi = i * (_np.pi * (3.0 - _math.sqrt(5.0)))
    X = _np.stack([rho * _np.cos(phi), rho * _np.sin(phi), z], axis=1)
    return _hull_mesh(X)


def ellipsoid(a: float, b: float, c: float, *, level: int = 4) -> _TriMesh:
    """The ellipsoid ``x²/a² + y²/b² + z²/c² = 1``: an :func:`icosphere` scaled per axis.

    Parameters
    ----------
    a, b, c : float
        Semi-axes along x, y and z, each > 0.
    level : int, default 4
        Icosphere subdivision level (0..10).

    Returns
    -------
    TriMesh
        ``10·4^level + 2`` vertices, exactly on the ellipsoid up to rounding,
        outward oriented.

    Examples
    --------
    >>> mesh = ellipsoid(2.0, 1.0, 0.5, level=3)
    >>> mesh.n_vertices, mesh.bounding_box[1].tolist()
    (642, [2.0, 1.0, 0.5])
    """
    scale = _np.array([_check_positive("a", a), _check_positive("b", b), _check_positive("c", c)])
    level = _check_integer("level", level, minimum=0, maximum=MAX_ICOSPHERE_LEVEL)
    V, F = _icosphere_arrays(level)
    return _TriMesh(V * scale, F)


def torus(R: float = 1.0, r: float = 0.4, *, n_major: int = 64, n_minor: int = 32) -> _TriMesh:
    """A closed ring torus about the z axis, triangulated on its (u, v) grid.

    The surface is ``((R + r cos v) cos u, (R + r cos v) sin u, r sin v)``
    with ``u`` around the z axis and ``v`` around the tube.

    Parameters
    ----------
    R : float, default 1.0
        Distance from the z axis to the centre of the tube, > r.
    r : float, default 0.4
        Tube radius, > 0.
    n_major : int, default 64
        Number of vertices around the z axis (``u_i = 2π i / n_major``), >= 3.
    n_minor : int, default 32
        Number of vertices around the tube (``v_j = 2π j / n_minor``), >= 3.

    Returns
    -------
    TriMesh
        ``n_major·n_minor`` vertices (vertex ``i·n_minor + j`` at
        ``(u_i, v_j)``) and ``2·n_major·n_minor`` faces, outward oriented
        (the normal points away from the tube's core circle); genus 1,
        Euler characteristic 0.  Exact area ``4π² R r``.

    Raises
    ------
    OptionError
        Unless ``R > r > 0`` and both counts are >= 3.

    Examples
    --------
    >>> mesh = torus(2.0, 0.5, n_major=24, n_minor=12)
    >>> mesh.n_vertices, mesh.euler_characteristic, mesh.genus
    (288, 0, 1)
    """
    R = _check_positive("R", R)
    r = _check_positive("r", r)
    if not R > r:
        raise _OptionError(f"a ring torus needs R > r; got R={R}, r={r}")
    n_major = _check_integer("n_major", n_major, minimum=3)
    n_minor = _check_integer("n_minor", n_minor, minimum=3)
    u = 2.0 * _np.pi * _np.arange(n_major) / n_major
    v = 2.0 * _np.pi * _np.arange(n_minor) / n_minor
    w = R + r * _np.cos(v)
    V = _np.stack(
        [
            _np.cos(u)[:, None] * w,
            _np.sin(u)[:, None] * w,
            _np.broadcast_to(r * _np.sin(v), (n_major, n_minor)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    idx = _np.arange(n_major * n_minor, dtype=_np.int64).reshape(n_major, n_minor)
    iu = _np.roll(idx, -1, axis=0)  # next in u
    iv = _np.roll(idx, -1, axis=1)  # next in v
    iuv = _np.roll(iu, -1, axis=1)
    # ∂u × ∂v is the outward normal, so (i,j), (i+1,j), (i+1,j+1) is outward
    F = _np.stack([_np.stack([idx, iu, iuv], axis=-1), _np.stack([idx, iuv, iv], axis=-1)], axis=-2).reshape(
        -1, 3
    )
    return _TriMesh(V, F)


def harmonic_sphere(coefficients: _Mapping[tuple[int, int], float], *, level: int = 4) -> _TriMesh:
    """A star-shaped surface: the unit icosphere displaced radially by spherical harmonics.

    Each vertex direction ``u`` becomes ``r(u) u`` with
    ``r = 1 + Σ c_lm Y_lm(u)`` (``Y_lm`` from :func:`real_spherical_harmonic`).

    Parameters
    ----------
    coefficients : mapping of (int, int) to float
        ``{(l, m): c_lm}`` with ``l >= 0`` and ``|m| <= l``; an empty mapping
        gives the unit icosphere.
    level : int, default 4
        Icosphere subdivision level (0..10).

    Returns
    -------
    TriMesh
        Same connectivity as ``icosphere(level)``, outward oriented (a
        radial graph over the sphere: every face keeps its orientation about
        the origin).

    Raises
    ------
    OptionError
        For malformed keys or values, ``|m| > l``, or ``r <= 0``.

    Notes
    -----
    Positivity of ``r`` is guaranteed a priori when
    ``Σ |c_lm| √((2l+1)/4π) < 1`` (by Unsöld's theorem ``|Y_lm|`` never
    exceeds ``√((2l+1)/4π)``).  Otherwise ``r`` is checked on the mesh
    vertices and on the 40,962 vertices of a level-6 icosphere, and a
    minimum ``r <= 0`` raises; a dip narrower than that sampling could go
    unnoticed.

    Examples
    --------
    >>> mesh = harmonic_sphere({(2, 0): 0.3, (3, 2): -0.1}, level=3)
    >>> mesh.n_vertices, mesh.euler_characteristic
    (642, 2)
    """
    if not isinstance(coefficients, _Mapping):
        raise _OptionError(f"coefficients must be a mapping {{(l, m): c}}; got {type(coefficients).__name__}")
    level = _check_integer("level", level, minimum=0, maximum=MAX_ICOSPHERE_LEVEL)
    terms: list[tuple[int, int, float]] = []
    for key, value in coefficients.items():
        if not (isinstance(key, tuple) and len(key) == 2):
            raise _OptionError(f"coefficient keys must be (l, m) pairs; got {key!r}")
        l, m = _check_degree_order(*key)
        try:
            c = float(value)
        except (TypeError, ValueError):
            raise _OptionError(f"coefficient {key} must be a real number; got {value!r}") from None
        if not _math.isfinite(c):
            raise _OptionError(f"coefficient {key} must be finite; got {value!r}")
        terms.append((l, m, c))
    V, F = _icosphere_arrays(level)
    bound = sum(abs(c) * _math.sqrt((2 * l + 1) / (4.0 * _math.pi)) for l, _, c in terms)
    checked = V
    if bound >= 1.0 and level < _HARMONIC_CHECK_LEVEL:
        checked, _ = _icosphere_arrays(_HARMONIC_CHECK_LEVEL)  # V is a prefix of it
    r = _np.ones(checked.shape[0])
    for l, m, c in terms:
        r += c * real_spherical_harmonic(l, m, checked)
    if r.min() <= 0.0:
        worst = int(_np.argmin(r))
        raise _OptionError(
            f"the radius 1 + Σ c_lm Y_lm is {r[worst]:.3g} <= 0 at direction "
            f"{_np.round(checked[worst], 4).tolist()}; use smaller coefficients"
        )
    return _TriMesh(V * r[: V.shape[0], None], F)


def grid(nx: int, ny: int, *, width: float = 1.0, height: float = 1.0) -> _TriMesh:
    """A flat triangulated rectangle ``[0, width] × [0, height]`` in the plane z = 0.

    Parameters
    ----------
    nx, ny : int
        Number of cells along x and y, each >= 1.
    width, height : float, default 1.0
        Side lengths, > 0.

    Returns
    -------
    TriMesh
        ``(nx + 1)(ny + 1)`` vertices (vertex ``j (nx + 1) + i`` at
        ``(i·width/nx, j·height/ny, 0)``), ``2·nx·ny`` faces (each cell cut
        along its diagonal from lower left to upper right), normals +z, one
        boundary loop, Euler characteristic 1.  ``uvs`` hold
        ``(x/width, y/height)``.

    Examples
    --------
    >>> mesh = grid(4, 2, width=2.0)
    >>> mesh.n_vertices, mesh.n_faces, mesh.area, mesh.n_boundary_loops
    (15, 16, 2.0, 1)
    """
    nx = _check_integer("nx", nx, minimum=1)
    ny = _check_integer("ny", ny, minimum=1)
    width = _check_positive("width", width)
    height = _check_positive("height", height)
    s = _np.arange(nx + 1) / nx
    t = _np.arange(ny + 1) / ny
    S, T = _np.meshgrid(s, t)  # (ny+1, nx+1), row j is y = t_j
    uv = _np.stack([S.ravel(), T.ravel()], axis=1)
    V = _np.column_stack([uv[:, 0] * width, uv[:, 1] * height, _np.zeros(uv.shape[0])])
    idx = _np.arange((nx + 1) * (ny + 1), dtype=_np.int64).reshape(ny + 1, nx + 1)
    p00, p10, p11, p01 = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
    lower, upper = _np.stack([p00, p10, p11], axis=-1), _np.stack([p00, p11, p01], axis=-1)
    F = _np.stack([lower, upper], axis=-2).reshape(-1, 3)
    return _TriMesh(V, F, uvs=uv)


def unit_square(n: int = 16) -> _TriMesh:
    """The unit square ``[0, 1]²`` as an ``n × n`` :func:`grid`.

    Parameters
    ----------
    n : int, default 16
        Cells per side, >= 1.

    Returns
    -------
    TriMesh
        ``(n + 1)²`` vertices and ``2n²`` faces, normals +z.

    Examples
    --------
    >>> mesh = unit_square(4)
    >>> mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic
    (25, 32, 1)
    """
    return grid(n, n)

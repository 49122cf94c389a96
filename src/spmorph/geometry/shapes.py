"""Analytic surfaces and exact reference values.

Surfaces (each a :class:`~spmorph.geometry.TriMesh`, consistently oriented
with outward normals, i.e. positive signed volume for closed ones):
:func:`icosphere`, :func:`geodesic_sphere`, :func:`latlon_sphere`,
:func:`random_sphere`, :func:`fibonacci_sphere`, :func:`ellipsoid`, :func:`torus`,
:func:`harmonic_sphere`, :func:`grid` and :func:`unit_square`.

Exact fields and values, for tests and accuracy studies:
:func:`real_spherical_harmonic`, :func:`sphere_laplacian_of_x_squared`,
:func:`sphere_spectrum`, :func:`sphere_distinct_eigenvalues`,
:func:`square_neumann_spectrum`, :func:`square_dirichlet_spectrum`,
:func:`ellipsoid_area`, :func:`sphere_curvature`,
:func:`ellipsoid_curvature` and :func:`torus_curvature`.

Closest-point maps onto the surfaces (for curved finite elements):
:func:`sphere_projection`, :func:`torus_projection` and
:func:`ellipsoid_projection`.

Conventions
-----------
* The Laplace–Beltrami operator is ``Δ = div grad`` (negative
  semi-definite), matching spmorph's ``Δf = −M⁻¹ L f``; spectra are those of
  ``−Δ`` (non-negative, ascending, repeated by multiplicity).
* Mean curvature is ``H = (κ₁ + κ₂) / 2`` with the principal curvatures
  taken positive where the surface bends away from its outward normal, so
  ``H = 1/R`` on a sphere of radius R; Gaussian curvature is ``K = κ₁ κ₂``.
* Spherical coordinates: polar angle ``θ`` from +z, azimuth ``φ`` from +x
  towards +y.
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np

from .._typing import Faces, FloatArray, IntArray, RngLike, Vertices
from ..errors import ArrayShapeError, MeshError, OptionError, check_choice, check_positive, describe_indices
from .mesh import TriMesh

__all__ = [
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


# -- parameter checks ---------------------------------------------------------


def _integer(name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise OptionError(f"{name} must be an integer; got {value!r}")
    return int(value)


def _int_option(name: str, value: object, minimum: int, maximum: int | None = None) -> int:
    v = _integer(name, value)
    if v < minimum or (maximum is not None and v > maximum):
        bound = f">= {minimum}" if maximum is None else f"in {minimum}..{maximum}"
        raise OptionError(f"{name} must be {bound}; got {v}")
    return v




def _degree_order(l: object, m: object) -> tuple[int, int]:
    li = _int_option("degree l", l, 0)
    mi = _integer("order m", m)
    if abs(mi) > li:
        raise OptionError(f"order m must satisfy |m| <= l; got l={li}, m={mi}")
    return li, mi


def _points(points: object) -> FloatArray:
    """``(k, 3)`` float64 copy of ``points``, or raise."""
    P = np.asarray(points)
    if P.ndim != 2 or P.shape[1] != 3:
        raise ArrayShapeError(
            f"points must have shape (k, 3); got {P.shape}"
            + (" (transposed?)" if P.ndim == 2 and P.shape[0] == 3 else "")
        )
    if not (np.issubdtype(P.dtype, np.floating) or np.issubdtype(P.dtype, np.integer)):
        raise ArrayShapeError(f"points must be numeric; got dtype {P.dtype}")
    P = np.array(P, dtype=np.float64, order="C")
    bad = np.flatnonzero(~np.isfinite(P).all(axis=1))
    if bad.size:
        raise OptionError(f"points: {describe_indices(bad)} rows have NaN or infinite coordinates")
    return P


def _directions(points: object) -> FloatArray:
    """Unit vectors ``points / |points|``, ``(k, 3)``; a zero point is an error."""
    P = _points(points)
    norm = np.linalg.norm(P, axis=1)
    bad = np.flatnonzero(norm == 0.0)
    if bad.size:
        raise OptionError(f"points: {describe_indices(bad)} rows are the origin, which has no direction")
    return P / norm[:, None]


def _outward(vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Faces with columns 1 and 2 swapped where ``(p1 − p0) × (p2 − p0)`` opposes ``normals``."""
    p0 = vertices[faces[:, 0]]
    cross = np.cross(vertices[faces[:, 1]] - p0, vertices[faces[:, 2]] - p0)
    flip = np.einsum("ij,ij->i", cross, normals) < 0.0
    out = faces.copy()
    out[flip, 1], out[flip, 2] = faces[flip, 2], faces[flip, 1]
    return out


# -- spheres ------------------------------------------------------------------

_GOLDEN = (1.0 + math.sqrt(5.0)) / 2.0

# The regular icosahedron: vertices at the cyclic permutations of (0, ±1, ±t),
# t the golden ratio; faces counter-clockwise seen from outside.
_ICOSAHEDRON_VERTICES = np.array(
    [
        [-1, _GOLDEN, 0], [1, _GOLDEN, 0], [-1, -_GOLDEN, 0], [1, -_GOLDEN, 0],
        [0, -1, _GOLDEN], [0, 1, _GOLDEN], [0, -1, -_GOLDEN], [0, 1, -_GOLDEN],
        [_GOLDEN, 0, -1], [_GOLDEN, 0, 1], [-_GOLDEN, 0, -1], [-_GOLDEN, 0, 1],
    ],
    dtype=np.float64,
)  # fmt: skip
_ICOSAHEDRON_FACES = np.array(
    [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ],
    dtype=np.int64,
)  # fmt: skip


def _icosphere_arrays(level: int) -> tuple[Vertices, Faces]:
    """Unit icosphere vertices and faces after ``level`` subdivisions.

    Each step adds one vertex per edge (its midpoint pushed to the sphere)
    after the existing ones, so the vertices of level ``k`` are the first
    ``10·4ᵏ + 2`` vertices of every finer level; the four children of face
    ``f`` are faces ``4f .. 4f + 3``.  The edges are tracked through the
    subdivision (each edge splits in two, each face adds three), so no step
    has to sort or search for shared edges.
    """
    V = _ICOSAHEDRON_VERTICES / np.linalg.norm(_ICOSAHEDRON_VERTICES, axis=1, keepdims=True)
    F = _ICOSAHEDRON_FACES
    # side k of a face runs from corner k to corner k+1: (a, b), (b, c), (c, a)
    sides = np.sort(np.stack([F, np.roll(F, -1, axis=1)], axis=-1), axis=-1).reshape(-1, 2)
    E, FE = np.unique(sides, axis=0, return_inverse=True)  # (30, 2) edges, side -> edge
    FE = FE.reshape(-1, 3).astype(np.int64)
    for _ in range(level):
        n, m, e = V.shape[0], F.shape[0], E.shape[0]
        mid = V[E[:, 0]] + V[E[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        V = np.concatenate([V, mid])
        a, b, c = F[:, 0], F[:, 1], F[:, 2]
        e_ab, e_bc, e_ca = FE[:, 0], FE[:, 1], FE[:, 2]
        ab, bc, ca = n + e_ab, n + e_bc, n + e_ca

        def half(edge: np.ndarray, vertex: np.ndarray, E: np.ndarray = E) -> np.ndarray:
            # edge k splits into 2k (first end .. midpoint) and 2k+1 (midpoint .. second end)
            return 2 * edge + (E[edge, 0] != vertex)

        inner = 2 * e + 3 * np.arange(m, dtype=np.int64)  # edges ab-bc, bc-ca, ca-ab
        F = np.stack(
            [
                np.stack([a, ab, ca], axis=1),
                np.stack([b, bc, ab], axis=1),
                np.stack([c, ca, bc], axis=1),
                np.stack([ab, bc, ca], axis=1),
            ],
            axis=1,
        ).reshape(4 * m, 3)
        FE = np.stack(
            [
                np.stack([half(e_ab, a), inner + 2, half(e_ca, a)], axis=1),
                np.stack([half(e_bc, b), inner, half(e_ab, b)], axis=1),
                np.stack([half(e_ca, c), inner + 1, half(e_bc, c)], axis=1),
                np.stack([inner, inner + 1, inner + 2], axis=1),
            ],
            axis=1,
        ).reshape(4 * m, 3)
        k = np.arange(e, dtype=np.int64)
        split = np.stack([np.stack([E[:, 0], n + k], axis=1), np.stack([n + k, E[:, 1]], axis=1)], axis=1)
        E = np.concatenate(
            [split.reshape(2 * e, 2), np.stack([ab, bc, bc, ca, ca, ab], axis=1).reshape(3 * m, 2)]
        )
    return V, F


def icosphere(level: int = 3, *, radius: float = 1.0) -> TriMesh:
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
    level = _int_option("level", level, 0, MAX_ICOSPHERE_LEVEL)
    radius = check_positive("radius", radius)
    V, F = _icosphere_arrays(level)
    if radius != 1.0:
        V = V * radius
    return TriMesh(V, F)


#: Highest frequency :func:`geodesic_sphere` accepts (10,240,002 vertices, as icosphere level 10).
MAX_GEODESIC_FREQUENCY = 1024


def geodesic_sphere(frequency: int, *, radius: float = 1.0) -> TriMesh:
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
    nu = _int_option("frequency", frequency, 1, MAX_GEODESIC_FREQUENCY)
    radius = check_positive("radius", radius)
    corners = _ICOSAHEDRON_VERTICES / np.linalg.norm(_ICOSAHEDRON_VERTICES, axis=1, keepdims=True)
    i, j = (g.ravel() for g in np.meshgrid(np.arange(nu + 1), np.arange(nu + 1), indexing="ij"))
    keep = i + j <= nu
    i, j = i[keep], j[keep]
    local = -np.ones((nu + 1, nu + 1), dtype=np.int64)
    local[i, j] = np.arange(i.size)
    F0 = _ICOSAHEDRON_FACES
    m = F0.shape[0]
    # a point is its (vertex, weight) pairs on the icosahedron's corners, weights (ν − i − j, i, j) on the
    # corners (a, b, c) of a face; as one sorted key per point, a point shared by faces has one key, and its
    # coordinates are computed from the key alone (so in one floating-point order)
    verts = np.repeat(F0[:, None, :], i.size, axis=1)                        # (m, p, 3)
    weights = np.broadcast_to(np.stack([nu - i - j, i, j], axis=1), (m, i.size, 3))
    keys = -np.sort(-np.where(weights > 0, verts * (nu + 1) + weights, -1).reshape(-1, 3), axis=1)
    unique, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.reshape(m, i.size)
    used = unique >= 0
    Vi, W = np.where(used, unique // (nu + 1), 0), np.where(used, unique % (nu + 1), 0).astype(np.float64)
    P = (W[:, 0, None] * corners[Vi[:, 0]] + W[:, 1, None] * corners[Vi[:, 1]]
         + W[:, 2, None] * corners[Vi[:, 2]])
    P /= np.linalg.norm(P, axis=1, keepdims=True)
    up_i, up_j = np.nonzero(np.add.outer(np.arange(nu), np.arange(nu)) <= nu - 1)
    dn_i, dn_j = np.nonzero(np.add.outer(np.arange(nu), np.arange(nu)) <= nu - 2)
    up = np.stack([local[up_i, up_j], local[up_i + 1, up_j], local[up_i, up_j + 1]], axis=1)
    down = np.stack([local[dn_i + 1, dn_j], local[dn_i + 1, dn_j + 1], local[dn_i, dn_j + 1]], axis=1)
    small = np.concatenate([up, down])                                       # (ν², 3) local indices
    F = inverse[:, small].reshape(-1, 3)
    centroids = P[F].mean(axis=1)
    return TriMesh(radius * P, _outward(P, F, centroids))


#: How :func:`latlon_sphere` triangulates its points.
LATLON_TRIANGULATIONS: tuple[str, ...] = ("grid", "delaunay")


def latlon_sphere(n_lat: int = 32, n_lon: int = 64, *, radius: float = 1.0, triangulation: str = "grid") -> TriMesh:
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
    n_lat = _int_option("n_lat", n_lat, 2)
    n_lon = _int_option("n_lon", n_lon, 3)
    radius = check_positive("radius", radius)
    check_choice("triangulation", triangulation, LATLON_TRIANGULATIONS)
    theta = np.pi * np.arange(1, n_lat) / n_lat
    phi = 2.0 * np.pi * np.arange(n_lon) / n_lon
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    ring = np.stack(
        [st * np.cos(phi), st * np.sin(phi), np.broadcast_to(ct, (n_lat - 1, n_lon))], axis=-1
    ).reshape(-1, 3)
    V = radius * np.concatenate([[[0.0, 0.0, 1.0]], ring, [[0.0, 0.0, -1.0]]])
    north, south = 0, V.shape[0] - 1
    idx = 1 + np.arange((n_lat - 1) * n_lon, dtype=np.int64).reshape(n_lat - 1, n_lon)
    nxt = np.roll(idx, -1, axis=1)  # next vertex east on the same ring
    # quad (i, j), (i+1, j), (i+1, j+1), (i, j+1): θ grows south, φ east; e_θ × e_φ = e_r
    p00, p10, p11, p01 = idx[:-1], idx[1:], nxt[1:], nxt[:-1]
    quads = np.stack(
        [np.stack([p00, p10, p11], axis=-1), np.stack([p00, p11, p01], axis=-1)], axis=-2
    ).reshape(-1, 3)
    top = np.stack([np.full(n_lon, north), idx[0], nxt[0]], axis=1)
    bottom = np.stack([idx[-1], np.full(n_lon, south), nxt[-1]], axis=1)
    if triangulation == "delaunay":
        hull = star_triangulation(V)
        missing = np.setdiff1d(np.arange(V.shape[0]), np.asarray(hull.faces).ravel())
        if missing.size:  # pragma: no cover - Qhull kept every point of these lattices up to 300 x 600
            raise MeshError(f"the convex hull left out {describe_indices(missing)} lat-long points")
        return hull
    F = np.concatenate([top, quads, bottom]).astype(np.int64)
    return TriMesh(V, F)


def spherical_delaunay_violation(mesh: TriMesh) -> float:
    """How far a triangulation of points on a sphere is from being Delaunay (0 or less: it is).

    On a sphere the circumcircle of a triangle is the sphere's intersection
    with the plane through its corners, and the triangle is Delaunay when no
    vertex lies strictly beyond that plane (inside the cap the circle
    bounds).  Returned: the largest ``n_t · (x − p_t)`` over faces ``t`` and
    vertices ``x``, with ``n_t`` the unit outward normal of face ``t`` and
    ``p_t`` one of its corners, in units of the sphere's radius; round-off
    makes it ``~1e-16`` for a Delaunay triangulation with cocircular
    vertices.  Brute force, ``O(faces · vertices)``: for small meshes (tests).

    Examples
    --------
    >>> spherical_delaunay_violation(icosphere(1)) < 1e-12
    True
    """
    V = np.asarray(mesh.vertices)
    P = V[np.asarray(mesh.faces)]
    n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    radius = float(np.linalg.norm(V, axis=1).max())
    offsets = np.einsum("ij,ij->i", n, P[:, 0])
    return float((V @ n.T - offsets[None, :]).max()) / radius


def star_triangulation(points: object) -> TriMesh:
    """Triangulate points of a surface star-shaped about the origin by the convex hull of their directions.

    The hull of the unit directions ``x / |x|`` is a triangulation of the
    sphere; carried back to the points it triangulates any star-shaped
    surface (a deformed sphere, an ellipsoid), faces outward.  Every point is
    kept, in order, so fields on the points are fields on the mesh.

    Examples
    --------
    >>> X = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 2, 0], [0, -2, 0], [0, 0, 3], [0, 0, -3]])
    >>> star_triangulation(X).n_faces
    8
    """
    from scipy.spatial import ConvexHull

    X = _points(points)
    U = X / np.linalg.norm(X, axis=1, keepdims=True)
    hull = ConvexHull(U)
    return TriMesh(X, _outward(U, hull.simplices.astype(np.int64), hull.equations[:, :3]))


def _hull_mesh(points: np.ndarray) -> TriMesh:
    """The convex hull of points on the unit sphere, faces outward, unused points dropped."""
    mesh = star_triangulation(points)
    used = np.zeros(mesh.n_vertices, dtype=bool)
    used[np.asarray(mesh.faces).ravel()] = True
    if used.all():
        return mesh
    remap = np.cumsum(used) - 1  # points Qhull judged coplanar within its round-off
    return TriMesh(np.asarray(mesh.vertices)[used], remap[np.asarray(mesh.faces)])


def random_sphere(n: int, *, rng: RngLike = None) -> TriMesh:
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
    n = _int_option("n", n, 4)
    X = np.random.default_rng(rng).standard_normal((n, 3))
    norm = np.linalg.norm(X, axis=1, keepdims=True)
    return _hull_mesh(X / norm)


def fibonacci_sphere(n: int) -> TriMesh:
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
    n = _int_option("n", n, 4)
    i = np.arange(n, dtype=np.float64)
    z = 1.0 - (2.0 * i + 1.0) / n
    rho = np.sqrt(np.maximum(1.0 - z * z, 0.0))
    phi = i * (np.pi * (3.0 - math.sqrt(5.0)))
    X = np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)
    return _hull_mesh(X)


def ellipsoid(a: float, b: float, c: float, *, level: int = 4) -> TriMesh:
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
    scale = np.array([check_positive("a", a), check_positive("b", b), check_positive("c", c)])
    level = _int_option("level", level, 0, MAX_ICOSPHERE_LEVEL)
    V, F = _icosphere_arrays(level)
    return TriMesh(V * scale, F)


def torus(R: float = 1.0, r: float = 0.4, *, n_major: int = 64, n_minor: int = 32) -> TriMesh:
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
    R = check_positive("R", R)
    r = check_positive("r", r)
    if not R > r:
        raise OptionError(f"a ring torus needs R > r; got R={R}, r={r}")
    n_major = _int_option("n_major", n_major, 3)
    n_minor = _int_option("n_minor", n_minor, 3)
    u = 2.0 * np.pi * np.arange(n_major) / n_major
    v = 2.0 * np.pi * np.arange(n_minor) / n_minor
    w = R + r * np.cos(v)
    V = np.stack(
        [
            np.cos(u)[:, None] * w,
            np.sin(u)[:, None] * w,
            np.broadcast_to(r * np.sin(v), (n_major, n_minor)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    idx = np.arange(n_major * n_minor, dtype=np.int64).reshape(n_major, n_minor)
    iu = np.roll(idx, -1, axis=0)  # next in u
    iv = np.roll(idx, -1, axis=1)  # next in v
    iuv = np.roll(iu, -1, axis=1)
    # ∂u × ∂v is the outward normal, so (i,j), (i+1,j), (i+1,j+1) is outward
    F = np.stack([np.stack([idx, iu, iuv], axis=-1), np.stack([idx, iuv, iv], axis=-1)], axis=-2).reshape(
        -1, 3
    )
    return TriMesh(V, F)


def harmonic_sphere(coefficients: Mapping[tuple[int, int], float], *, level: int = 4) -> TriMesh:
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
    if not isinstance(coefficients, Mapping):
        raise OptionError(f"coefficients must be a mapping {{(l, m): c}}; got {type(coefficients).__name__}")
    level = _int_option("level", level, 0, MAX_ICOSPHERE_LEVEL)
    terms: list[tuple[int, int, float]] = []
    for key, value in coefficients.items():
        if not (isinstance(key, tuple) and len(key) == 2):
            raise OptionError(f"coefficient keys must be (l, m) pairs; got {key!r}")
        l, m = _degree_order(*key)
        try:
            c = float(value)
        except (TypeError, ValueError):
            raise OptionError(f"coefficient {key} must be a real number; got {value!r}") from None
        if not math.isfinite(c):
            raise OptionError(f"coefficient {key} must be finite; got {value!r}")
        terms.append((l, m, c))
    V, F = _icosphere_arrays(level)
    bound = sum(abs(c) * math.sqrt((2 * l + 1) / (4.0 * math.pi)) for l, _, c in terms)
    checked = V
    if bound >= 1.0 and level < _HARMONIC_CHECK_LEVEL:
        checked, _ = _icosphere_arrays(_HARMONIC_CHECK_LEVEL)  # V is a prefix of it
    r = np.ones(checked.shape[0])
    for l, m, c in terms:
        r += c * _real_sh_unit(l, m, checked)
    if r.min() <= 0.0:
        worst = int(np.argmin(r))
        raise OptionError(
            f"the radius 1 + Σ c_lm Y_lm is {r[worst]:.3g} <= 0 at direction "
            f"{np.round(checked[worst], 4).tolist()}; use smaller coefficients"
        )
    return TriMesh(V * r[: V.shape[0], None], F)


def grid(nx: int, ny: int, *, width: float = 1.0, height: float = 1.0) -> TriMesh:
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
    nx = _int_option("nx", nx, 1)
    ny = _int_option("ny", ny, 1)
    width = check_positive("width", width)
    height = check_positive("height", height)
    s = np.arange(nx + 1) / nx
    t = np.arange(ny + 1) / ny
    S, T = np.meshgrid(s, t)  # (ny+1, nx+1), row j is y = t_j
    uv = np.stack([S.ravel(), T.ravel()], axis=1)
    V = np.column_stack([uv[:, 0] * width, uv[:, 1] * height, np.zeros(uv.shape[0])])
    idx = np.arange((nx + 1) * (ny + 1), dtype=np.int64).reshape(ny + 1, nx + 1)
    p00, p10, p11, p01 = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
    F = np.stack([np.stack([p00, p10, p11], axis=-1), np.stack([p00, p11, p01], axis=-1)], axis=-2).reshape(
        -1, 3
    )
    return TriMesh(V, F, uvs=uv)


def unit_square(n: int = 16) -> TriMesh:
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


# -- spherical harmonics --------------------------------------------------------


def _normalized_legendre(l: int, m: int, x: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``N_lm P_l^m(x)`` for ``0 <= m <= l``, ``s = √(1 − x²)``, without the Condon–Shortley phase.

    ``N_lm = √((2l+1)/(4π) · (l−m)!/(l+m)!)``.  Computed by the standard
    stable three-term recurrences for the normalized functions (no
    factorials, so no overflow for large l).
    """
    p = np.full_like(x, 1.0 / math.sqrt(4.0 * math.pi))
    for k in range(1, m + 1):
        p = p * (s * math.sqrt((2 * k + 1) / (2 * k)))
    if l == m:
        return p
    p_prev, p = p, math.sqrt(2 * m + 3) * x * p
    for k in range(m + 2, l + 1):
        a = math.sqrt((4 * k * k - 1) / (k * k - m * m))
        b = math.sqrt(((k - 1) ** 2 - m * m) / (4 * (k - 1) ** 2 - 1))
        p_prev, p = p, a * (x * p - b * p_prev)
    return p


def _real_sh_unit(l: int, m: int, U: np.ndarray) -> np.ndarray:
    """Real ``Y_lm`` at unit vectors ``U`` (no checks)."""
    x, y, z = U[:, 0], U[:, 1], U[:, 2]
    s = np.hypot(x, y)
    P = _normalized_legendre(l, abs(m), np.clip(z, -1.0, 1.0), s)
    if m == 0:
        return P
    phi = np.arctan2(y, x)
    trig = np.cos(m * phi) if m > 0 else np.sin(-m * phi)
    return math.sqrt(2.0) * P * trig


def real_spherical_harmonic(l: int, m: int, points: object) -> FloatArray:
    """The real spherical harmonic ``Y_lm`` at the directions of ``points``.

    Parameters
    ----------
    l : int
        Degree, >= 0.
    m : int
        Order, ``−l <= m <= l``.
    points : (k, 3) array_like of float
        Points; only their directions ``p/|p|`` matter (the origin is an error).

    Returns
    -------
    (k,) ndarray of float64
        ``Y_lm(θ, φ)`` at each direction.

    Raises
    ------
    OptionError
        If ``l < 0``, ``|m| > l``, or a point is the origin or not finite.
    ArrayShapeError
        If ``points`` is not ``(k, 3)``.

    Notes
    -----
    With ``N_lm = √((2l+1)/(4π) · (l−|m|)!/(l+|m|)!)`` and ``P_l^m`` the
    associated Legendre function **without** the Condon–Shortley phase
    ``(−1)^m``,

    * ``Y_l0 = N_l0 P_l(cos θ)``,
    * ``Y_lm = √2 N_lm P_l^m(cos θ) cos(m φ)`` for ``m > 0``,
    * ``Y_lm = √2 N_l|m| P_l^|m|(cos θ) sin(|m| φ)`` for ``m < 0``.

    So ``Y_1,1 = √(3/4π) x``, ``Y_1,−1 = √(3/4π) y``, ``Y_1,0 = √(3/4π) z``
    (all positive coefficients).  They are orthonormal in ``L²`` of the
    unit sphere (``∫ Y_lm Y_l'm' dA = δ_ll' δ_mm'``) and eigenfunctions of
    the Laplace–Beltrami operator: ``Δ Y_lm = −l(l+1) Y_lm``.  In terms of
    scipy's complex harmonics (which include the Condon–Shortley phase),
    ``Y_lm = √2 (−1)^m Re Y_l^m`` for ``m > 0`` and
    ``√2 (−1)^m Im Y_l^|m|`` for ``m < 0``.  Evaluated by stable recurrences
    for the normalized Legendre functions, so no scipy.special routine (and
    none of its deprecations) is involved.

    References
    ----------
    .. [1] Wikipedia, "Spherical harmonics", section "Real form".
    .. [2] S. A. Holmes and W. E. Featherstone, "A unified approach to the
       Clenshaw summation and the recursive computation of very high degree
       and order normalised associated Legendre functions", Journal of
       Geodesy 76 (2002) 279–299.

    Examples
    --------
    >>> pts = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 2.0]])
    >>> np.round(real_spherical_harmonic(1, 1, pts) / np.sqrt(3 / (4 * np.pi)), 12).tolist()
    [1.0, 0.0]
    """
    l, m = _degree_order(l, m)
    return _real_sh_unit(l, m, _directions(points))


def sphere_laplacian_of_x_squared(points: object) -> FloatArray:
    """The exact Laplace–Beltrami operator of ``x²`` on the unit sphere: ``2 − 6x²``.

    Parameters
    ----------
    points : (k, 3) array_like of float
        Points; ``x`` is the first coordinate of the direction ``p/|p|``.

    Returns
    -------
    (k,) ndarray of float64
        ``Δ(x²) = 2 − 6x²`` at each direction.

    Notes
    -----
    ``Δ = div grad`` (negative semi-definite), the sign of spmorph's
    ``Δf = −M⁻¹ L f``, so ``op.apply(mesh.vertices[:, 0] ** 2)`` on a unit
    sphere mesh approximates this.  Derivation: ``x² = 1/3 + (x² − 1/3)``
    where ``x² − 1/3`` is a degree-2 harmonic, an eigenfunction with
    eigenvalue ``−6``; hence ``Δ(x²) = −6 (x² − 1/3) = 2 − 6x²``.

    Examples
    --------
    >>> sphere_laplacian_of_x_squared([[1.0, 0.0, 0.0], [0.0, 3.0, 0.0]]).tolist()
    [-4.0, 2.0]
    """
    U = _directions(points)
    return 2.0 - 6.0 * U[:, 0] ** 2


# -- spectra -----------------------------------------------------------------


class DistinctEigenvalues(NamedTuple):
    """Distinct eigenvalues (ascending) and their multiplicities."""

    eigenvalues: FloatArray
    """(d,) float64 distinct eigenvalues, ascending."""
    multiplicities: IntArray
    """(d,) int64 multiplicity of each."""


def sphere_spectrum(k: int, *, radius: float = 1.0) -> FloatArray:
    """The first ``k`` eigenvalues of ``−Δ`` on a sphere, with multiplicity.

    Parameters
    ----------
    k : int
        How many, >= 0.
    radius : float, default 1.0
        Sphere radius, > 0.

    Returns
    -------
    (k,) ndarray of float64
        ``l(l+1)/radius²`` repeated ``2l + 1`` times, ascending:
        ``0, 2, 2, 2, 6, 6, 6, 6, 6, 12, …`` on the unit sphere.

    See Also
    --------
    sphere_distinct_eigenvalues : the same values once each, with multiplicities.

    Examples
    --------
    >>> sphere_spectrum(10).tolist()
    [0.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 6.0, 6.0, 12.0]
    """
    k = _int_option("k", k, 0)
    radius = check_positive("radius", radius)
    i = np.arange(k, dtype=np.int64)
    l = np.floor(np.sqrt(i)).astype(np.int64)
    l += (l + 1) ** 2 <= i  # guard against rounding in sqrt
    l -= l * l > i
    return (l * (l + 1)).astype(np.float64) / radius**2


def sphere_distinct_eigenvalues(lmax: int, *, radius: float = 1.0) -> DistinctEigenvalues:
    """The distinct eigenvalues of ``−Δ`` on a sphere for degrees ``0..lmax``, with multiplicities.

    Parameters
    ----------
    lmax : int
        Highest degree, >= 0.
    radius : float, default 1.0
        Sphere radius, > 0.

    Returns
    -------
    DistinctEigenvalues
        ``eigenvalues`` ``(lmax + 1,)`` float64, ``l(l+1)/radius²``;
        ``multiplicities`` ``(lmax + 1,)`` int64, ``2l + 1`` (the dimension
        of the degree-l spherical harmonics).

    Examples
    --------
    >>> values, mult = sphere_distinct_eigenvalues(3)
    >>> values.tolist(), mult.tolist()
    ([0.0, 2.0, 6.0, 12.0], [1, 3, 5, 7])
    """
    lmax = _int_option("lmax", lmax, 0)
    radius = check_positive("radius", radius)
    l = np.arange(lmax + 1, dtype=np.int64)
    return DistinctEigenvalues((l * (l + 1)).astype(np.float64) / radius**2, 2 * l + 1)


def _square_spectrum(k: int, side: float, start: int) -> FloatArray:
    k = _int_option("k", k, 0)
    side = check_positive("side", side)
    if k == 0:
        return np.zeros(0)
    # Every (m, n) with m² + n² <= N² lies in the grid 0..N; the pairs with
    # m, n <= N/√2 (at least k of them) all do, and pairs outside the grid
    # have m² + n² > N², so the k smallest grid values are the k smallest.
    N = 2 * math.isqrt(k) + 4
    q = np.arange(start, N + 1, dtype=np.int64) ** 2
    s = np.sort((q[:, None] + q[None, :]).ravel())[:k]
    return (np.pi / side) ** 2 * s.astype(np.float64)


def square_neumann_spectrum(k: int, *, side: float = 1.0) -> FloatArray:
    """The first ``k`` eigenvalues of ``−Δ`` on a square with Neumann boundary conditions.

    Parameters
    ----------
    k : int
        How many, >= 0.
    side : float, default 1.0
        Side length, > 0.

    Returns
    -------
    (k,) ndarray of float64
        ``π² (m² + n²) / side²`` over ``m, n >= 0``, ascending, repeated by
        multiplicity (``(m, n)`` and ``(n, m)`` count separately):
        ``0, π², π², 2π², 4π², 4π², 5π², …`` on the unit square.

    Notes
    -----
    Eigenfunctions ``cos(mπx/s) cos(nπy/s)``.  Beyond the ``(m, n) ↔ (n, m)``
    symmetry there are accidental degeneracies (``0² + 5² = 3² + 4²``).

    Examples
    --------
    >>> np.round(square_neumann_spectrum(7) / np.pi**2, 12).tolist()
    [0.0, 1.0, 1.0, 2.0, 4.0, 4.0, 5.0]
    """
    return _square_spectrum(k, side, 0)


def square_dirichlet_spectrum(k: int, *, side: float = 1.0) -> FloatArray:
    """The first ``k`` eigenvalues of ``−Δ`` on a square with Dirichlet boundary conditions.

    Parameters
    ----------
    k : int
        How many, >= 0.
    side : float, default 1.0
        Side length, > 0.

    Returns
    -------
    (k,) ndarray of float64
        ``π² (m² + n²) / side²`` over ``m, n >= 1``, ascending, repeated by
        multiplicity: ``2π², 5π², 5π², 8π², 10π², 10π², …`` on the unit square.

    Notes
    -----
    Eigenfunctions ``sin(mπx/s) sin(nπy/s)``.

    Examples
    --------
    >>> np.round(square_dirichlet_spectrum(6) / np.pi**2, 12).tolist()
    [2.0, 5.0, 5.0, 8.0, 10.0, 10.0]
    """
    return _square_spectrum(k, side, 1)


# -- areas and curvatures ---------------------------------------------------------


def ellipsoid_area(a: float, b: float, c: float) -> float:
    """The exact surface area of the ellipsoid with semi-axes ``a, b, c``.

    Parameters
    ----------
    a, b, c : float
        Semi-axes, each > 0 (any order).

    Returns
    -------
    float
        The area.

    Notes
    -----
    Legendre's formula: with the semi-axes sorted ``a >= b >= c`` (not all
    equal), ``cos φ = c/a`` and ``k² = a²(b² − c²) / (b²(a² − c²))``,

    ``S = 2πc² + 2πab / sin φ · (E(φ, k) sin² φ + F(φ, k) cos² φ)``,

    with ``F`` and ``E`` the incomplete elliptic integrals of the first and
    second kind (:func:`scipy.special.ellipkinc`,
    :func:`scipy.special.ellipeinc`, parameter ``k²``).  A sphere gives
    ``4πa²``.

    References
    ----------
    .. [1] NIST Digital Library of Mathematical Functions, §19.33.2.
    .. [2] Wikipedia, "Ellipsoid", section "Surface area".

    Examples
    --------
    >>> round(ellipsoid_area(1.0, 1.0, 1.0) / np.pi, 12)
    4.0
    >>> round(ellipsoid_area(3.0, 2.0, 1.0), 6)
    48.882146
    """
    from scipy.special import ellipeinc, ellipkinc

    a, b, c = sorted((check_positive("a", a), check_positive("b", b), check_positive("c", c)), reverse=True)
    if a == c:
        return 4.0 * math.pi * a * a
    phi = math.acos(c / a)
    sin_phi = math.sqrt(1.0 - (c / a) ** 2)
    m = (a * a * (b * b - c * c)) / (b * b * (a * a - c * c))
    m = min(max(m, 0.0), 1.0)
    inner = float(ellipeinc(phi, m)) * sin_phi**2 + float(ellipkinc(phi, m)) * (1.0 - sin_phi**2)
    return 2.0 * math.pi * c * c + 2.0 * math.pi * a * b / sin_phi * inner


def sphere_curvature(radius: float = 1.0) -> tuple[float, float]:
    """Mean and Gaussian curvature of a sphere.

    Parameters
    ----------
    radius : float, default 1.0
        Radius, > 0.

    Returns
    -------
    H, K : float
        ``H = 1/radius`` (positive with the outward normal; ``H = (κ₁ + κ₂)/2``)
        and ``K = 1/radius²``.

    Examples
    --------
    >>> sphere_curvature(2.0)
    (0.5, 0.25)
    """
    radius = check_positive("radius", radius)
    return 1.0 / radius, 1.0 / radius**2


def ellipsoid_curvature(a: float, b: float, c: float, points: object) -> tuple[FloatArray, FloatArray]:
    """Mean and Gaussian curvature of the ellipsoid ``x²/a² + y²/b² + z²/c² = 1``.

    Parameters
    ----------
    a, b, c : float
        Semi-axes along x, y, z, each > 0.
    points : (k, 3) array_like of float
        Points; each is first moved along the ray from the centre onto the
        ellipsoid (mesh vertices, face centroids, …); the origin is an error.

    Returns
    -------
    H, K : (k,) ndarray of float64
        Mean curvature ``(κ₁ + κ₂)/2`` (positive everywhere, the outward
        normal convention) and Gaussian curvature ``κ₁ κ₂`` at each point.

    Notes
    -----
    With ``q = x²/a⁴ + y²/b⁴ + z²/c⁴`` (``|∇F|²/4`` for the implicit
    function ``F = x²/a² + y²/b² + z²/c² − 1``),

    * ``K = 1 / (a² b² c² q²)``,
    * ``H = (a² + b² + c² − x² − y² − z²) / (2 a² b² c² q^{3/2})``,

    the implicit-surface curvature formulas of Goldman (2005) evaluated for
    ``F``; on a sphere of radius R they give ``1/R`` and ``1/R²``.
    ``∫ K dA = 4π`` (Gauss–Bonnet).

    References
    ----------
    .. [1] R. Goldman, "Curvature formulas for implicit curves and
       surfaces", Computer Aided Geometric Design 22 (2005) 632–658.
    .. [2] E. W. Weisstein, "Ellipsoid", MathWorld.

    Examples
    --------
    >>> H, K = ellipsoid_curvature(2.0, 1.0, 1.0, [[2.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    >>> H.tolist(), K.tolist()
    ([2.0, 0.625], [4.0, 0.25])
    """
    axes = np.array([check_positive("a", a), check_positive("b", b), check_positive("c", c)])
    P = _points(points)
    s = np.sqrt(((P / axes) ** 2).sum(axis=1))
    bad = np.flatnonzero(s == 0.0)
    if bad.size:
        raise OptionError(f"points: {describe_indices(bad)} rows are the centre, which has no ray")
    P = P / s[:, None]
    q = ((P / axes**2) ** 2).sum(axis=1)
    abc2 = float(np.prod(axes**2))
    K = 1.0 / (abc2 * q * q)
    H = (float(np.sum(axes**2)) - (P * P).sum(axis=1)) / (2.0 * abc2 * q**1.5)
    return H, K


def torus_curvature(R: float, r: float, points: object) -> tuple[FloatArray, FloatArray]:
    """Mean and Gaussian curvature of the ring torus of :func:`torus`.

    Parameters
    ----------
    R : float
        Distance from the z axis to the tube centre, > r.
    r : float
        Tube radius, > 0.
    points : (k, 3) array_like of float
        Points; only their tube angle ``v`` matters, taken from the nearest
        point of the core circle (a point on the core circle is an error).

    Returns
    -------
    H, K : (k,) ndarray of float64
        ``H = (R + 2r cos v) / (2r (R + r cos v))`` and
        ``K = cos v / (r (R + r cos v))``, with the outward normal.

    Notes
    -----
    The principal curvatures are ``1/r`` around the tube and
    ``cos v / (R + r cos v)`` around the z axis, with ``cos v = (ρ − R)/d``,
    ``ρ = √(x² + y²)`` and ``d`` the distance to the core circle.  ``K``
    is positive on the outer half (``cos v > 0``), negative on the inner
    half; ``∫ K dA = 0`` and ``∫ H dA = 2π² R``.

    References
    ----------
    .. [1] M. P. do Carmo, "Differential Geometry of Curves and Surfaces",
       Prentice-Hall (1976), §3-3.

    Examples
    --------
    >>> H, K = torus_curvature(2.0, 1.0, [[3.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    >>> np.round(H, 12).tolist(), np.round(K, 12).tolist()
    ([0.666666666667, 0.0], [0.333333333333, -1.0])
    """
    R = check_positive("R", R)
    r = check_positive("r", r)
    if not R > r:
        raise OptionError(f"a ring torus needs R > r; got R={R}, r={r}")
    P = _points(points)
    w = np.hypot(P[:, 0], P[:, 1]) - R
    d = np.hypot(w, P[:, 2])
    bad = np.flatnonzero(d == 0.0)
    if bad.size:
        raise OptionError(
            f"points: {describe_indices(bad)} rows lie on the core circle, where v is undefined"
        )
    cos_v = w / d
    denom = R + r * cos_v
    return (R + 2.0 * r * cos_v) / (2.0 * r * denom), cos_v / (r * denom)


# -- projections onto the analytic surfaces ------------------------------------------


def sphere_projection(radius: float = 1.0) -> Callable[[object], FloatArray]:
    """The closest-point map onto the sphere of ``radius`` about the origin: ``x ↦ radius · x / |x|``.

    For :func:`icosphere`, :func:`latlon_sphere`, :func:`random_sphere` and
    :func:`fibonacci_sphere`; pass it as ``project=`` to the curved finite
    elements of ``spmorph.laplacian(mesh, "fem", ...)``.  The returned map
    raises :class:`~spmorph.errors.OptionError` for the origin.

    Examples
    --------
    >>> project = sphere_projection(2.0)
    >>> project([[3.0, 0.0, 4.0]]).tolist()
    [[1.2, 0.0, 1.6]]
    """
    radius = check_positive("radius", radius)

    def project_to_sphere(points: object) -> FloatArray:
        return radius * _directions(points)

    return project_to_sphere


def torus_projection(R: float = 1.0, r: float = 0.4) -> Callable[[object], FloatArray]:
    """The closest-point map onto the ring torus of :func:`torus` (tube radius ``r`` about a circle of radius ``R``).

    A point goes to ``c + r (x − c) / |x − c|`` with ``c`` the nearest point
    of the core circle ``R (x, y, 0) / ρ``; the map raises
    :class:`~spmorph.errors.OptionError` for points on the z axis or on the
    core circle, where it is undefined.

    Examples
    --------
    >>> project = torus_projection(2.0, 0.5)
    >>> np.round(project([[3.0, 0.0, 0.0], [0.0, 2.0, 1.0]]), 12).tolist()
    [[2.5, 0.0, 0.0], [0.0, 2.0, 0.5]]
    """
    R = check_positive("R", R)
    r = check_positive("r", r)
    if not R > r:
        raise OptionError(f"a ring torus needs R > r; got R={R}, r={r}")

    def project_to_torus(points: object) -> FloatArray:
        P = _points(points)
        rho = np.hypot(P[:, 0], P[:, 1])
        bad = np.flatnonzero(rho == 0.0)
        if bad.size:
            raise OptionError(f"points: {describe_indices(bad)} rows lie on the z axis, where the torus projection is undefined")
        core = np.column_stack([R * P[:, 0] / rho, R * P[:, 1] / rho, np.zeros(P.shape[0])])
        d = P - core
        dist = np.linalg.norm(d, axis=1)
        bad = np.flatnonzero(dist == 0.0)
        if bad.size:
            raise OptionError(f"points: {describe_indices(bad)} rows lie on the core circle, where the torus projection is undefined")
        return core + (r / dist)[:, None] * d

    return project_to_torus


def ellipsoid_projection(a: float, b: float, c: float) -> Callable[[object], FloatArray]:
    """The closest-point map onto the ellipsoid ``x²/a² + y²/b² + z²/c² = 1`` of :func:`ellipsoid`.

    The closest point of ``p`` is ``x_i = a_i² p_i / (a_i² + t)`` with ``t``
    the root above ``−min a_i²`` of ``Σ a_i² p_i² / (a_i² + t)² = 1``
    (found by Newton's method, safeguarded by bisection).  When ``p`` has a
    zero coordinate along the smallest axis and lies deep enough inside, that
    root is not the closest point: it is then on ``t = −min a_i²``, with the
    coordinate along the smallest axis positive (of the two mirror images).
    The map raises :class:`~spmorph.errors.OptionError` for the centre.

    References
    ----------
    D. Eberly, "Distance from a point to an ellipse, an ellipsoid, or a
    hyperellipsoid", Geometric Tools, 2013.

    Examples
    --------
    >>> project = ellipsoid_projection(2.0, 1.0, 0.5)
    >>> np.round(project([[3.0, 0.0, 0.0], [0.0, 0.0, 0.1]]), 12).tolist()
    [[2.0, 0.0, 0.0], [0.0, 0.0, 0.5]]
    """
    axes2 = np.array([check_positive("a", a), check_positive("b", b), check_positive("c", c)]) ** 2
    j = int(np.argmin(axes2))

    def project_to_ellipsoid(points: object) -> FloatArray:
        P = _points(points)
        bad = np.flatnonzero(~P.any(axis=1))
        if bad.size:
            raise OptionError(f"points: {describe_indices(bad)} rows are the centre, which has no closest point")
        s2 = P * P * axes2
        lo = np.full(P.shape[0], -axes2[j])
        hi = math.sqrt(float(axes2.max())) * np.linalg.norm(P, axis=1)  # F(hi) <= 0 there
        t = np.zeros(P.shape[0])
        for _ in range(200):
            q = axes2 + t[:, None]
            f = np.sum(s2 / (q * q), axis=1) - 1.0
            lo = np.where(f > 0, t, lo)
            hi = np.where(f > 0, hi, t)
            newton = t + f / (2.0 * np.sum(s2 / (q * q * q), axis=1))
            inside = (newton > lo) & (newton < hi)
            t_new = np.where(inside, newton, 0.5 * (lo + hi))
            if np.all(np.abs(t_new - t) <= 1e-15 * np.maximum(np.abs(t_new), float(axes2.max()))):
                t = t_new
                break
            t = t_new
        x = P * axes2 / (axes2 + t[:, None])
        # a zero coordinate along the smallest axis: the root above −min a_i² may be a stationary
        # point in the coordinate plane only; the closest point is then off the plane, at t = −min a_i²
        others = axes2 > axes2[j]
        flat = (P[:, j] == 0.0) & np.all(P[:, ~others & (np.arange(3) != j)] == 0.0, axis=1)
        if np.any(flat):
            y = np.zeros_like(P)
            y[:, others] = P[:, others] * axes2[others] / (axes2[others] - axes2[j])
            rest = 1.0 - np.sum(y[:, others] ** 2 / axes2[others], axis=1)
            use = flat & (rest > 0.0)
            y[:, j] = np.sqrt(axes2[j] * np.maximum(rest, 0.0))
            x[use] = y[use]
        return x

    return project_to_ellipsoid

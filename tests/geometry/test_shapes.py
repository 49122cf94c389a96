"""Tests for spmorph.geometry.shapes: analytic surfaces and exact reference values.

Every tolerance below is stated with where the expected value comes from.
Observed convergence rates are asserted as error ratios under refinement
(halving the mesh size h should divide an O(h²) error by about 4).
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
import time

import numpy as np
import pytest
import scipy.special
from hypothesis import given, settings
from hypothesis import strategies as st

from spmorph.errors import ArrayShapeError, NonFiniteVertexError, OptionError, SpmorphError
from spmorph.geometry import TriMesh, shapes
from spmorph.geometry.validation import validate

# -- helpers --------------------------------------------------------------------


def signed_volume(mesh: TriMesh) -> float:
    """Σ p0 · (p1 × p2) / 6: the enclosed volume, positive for outward faces."""
    P = mesh.vertices[mesh.faces]
    return float(np.einsum("ij,ij->i", P[:, 0], np.cross(P[:, 1], P[:, 2])).sum() / 6.0)


def vertex_areas(mesh: TriMesh) -> np.ndarray:
    """Barycentric lumped areas: a third of each incident face."""
    return np.asarray(mesh.vertex_faces @ mesh.face_areas) / 3.0


def centroids(mesh: TriMesh) -> np.ndarray:
    return mesh.vertices[mesh.faces].mean(axis=1)


def ratios(errors: list[float]) -> np.ndarray:
    e = np.asarray(errors)
    return e[:-1] / e[1:]


def product_quadrature(n_theta: int, n_phi: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre in cos θ × trapezoid in φ on the unit sphere: points (k, 3), weights (k,).

    Exact for Y_lm · Y_l'm' when l + l' <= 2 n_theta − 1 and |m| + |m'| < n_phi.
    """
    x, w = np.polynomial.legendre.leggauss(n_theta)
    phi = 2.0 * np.pi * np.arange(n_phi) / n_phi
    s = np.sqrt(1.0 - x * x)
    P = np.stack(
        [s[:, None] * np.cos(phi), s[:, None] * np.sin(phi), np.broadcast_to(x[:, None], (n_theta, n_phi))],
        axis=-1,
    ).reshape(-1, 3)
    W = np.repeat(w * (2.0 * np.pi / n_phi), n_phi)
    return P, W


def spherical(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    return np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], axis=-1)


def lbo_finite_difference(f, theta: np.ndarray, phi: np.ndarray, h: float = 1e-4) -> np.ndarray:
    """Δf = (1/sin θ) ∂θ(sin θ ∂θ f) + (1/sin² θ) ∂φφ f on the unit sphere, central differences.

    Truncation error O(h²) ≈ 1e-8 · |f''''|, round-off ≈ 1e-16 / h² ≈ 1e-8.
    """

    def g(t, p):
        return f(spherical(t, p))

    s = np.sin(theta)
    f0 = g(theta, phi)
    d_theta = (
        np.sin(theta + h / 2) * (g(theta + h, phi) - f0) - np.sin(theta - h / 2) * (f0 - g(theta - h, phi))
    ) / (h * h * s)
    d_phi = (g(theta, phi + h) - 2.0 * f0 + g(theta, phi - h)) / (h * h * s * s)
    return d_theta + d_phi


def curvature_from_parametrization(X, u: np.ndarray, v: np.ndarray, h: float = 1e-4):
    """(H, K) from the first and second fundamental forms, derivatives by central differences.

    H uses the outward normal ``N = X_u × X_v / |X_u × X_v|`` (the parametrizations
    below are chosen so that this is outward) and the sign that makes H > 0 on
    a sphere: H = −(e G − 2 f F + g E) / (2 (E G − F²)), K = (e g − f²) / (E G − F²).
    """
    Xu = (X(u + h, v) - X(u - h, v)) / (2 * h)
    Xv = (X(u, v + h) - X(u, v - h)) / (2 * h)
    Xuu = (X(u + h, v) - 2 * X(u, v) + X(u - h, v)) / (h * h)
    Xvv = (X(u, v + h) - 2 * X(u, v) + X(u, v - h)) / (h * h)
    Xuv = (X(u + h, v + h) - X(u + h, v - h) - X(u - h, v + h) + X(u - h, v - h)) / (4 * h * h)
    N = np.cross(Xu, Xv)
    N /= np.linalg.norm(N, axis=-1, keepdims=True)

    def dot(p, q):
        return np.einsum("...i,...i->...", p, q)

    E, F, G = dot(Xu, Xu), dot(Xu, Xv), dot(Xv, Xv)
    e, f, g = dot(Xuu, N), dot(Xuv, N), dot(Xvv, N)
    det = E * G - F * F
    return -(e * G - 2 * f * F + g * E) / (2 * det), (e * g - f * f) / det


# -- icosphere -------------------------------------------------------------------


@pytest.mark.parametrize("level", range(7))
def test_icosphere_counts(level):
    # V = 10·4^k + 2, F = 20·4^k, E = 30·4^k (Euler: V − E + F = 2)
    mesh = shapes.icosphere(level)
    assert mesh.n_vertices == 10 * 4**level + 2
    assert mesh.n_faces == 20 * 4**level
    assert mesh.n_edges == 30 * 4**level
    assert mesh.euler_characteristic == 2
    assert mesh.genus == 0


@pytest.mark.slow
def test_icosphere_levels_7_and_8_counts_and_speed():
    # Counts as above; the time bound is a generous guard against a Python loop
    # over vertices or faces creeping in (a vectorized build takes ~0.3 s).
    assert shapes.icosphere(7).n_vertices == 163_842
    t0 = time.perf_counter()
    mesh = shapes.icosphere(8)
    elapsed = time.perf_counter() - t0
    assert (mesh.n_vertices, mesh.n_faces) == (655_362, 1_310_720)
    assert elapsed < 5.0


def test_icosphere_is_deterministic_and_nested():
    a, b = shapes.icosphere(4), shapes.icosphere(4)
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.faces, b.faces)
    # the vertices of level 3 are the first vertices of level 4
    coarse = shapes.icosphere(3)
    np.testing.assert_array_equal(a.vertices[: coarse.n_vertices], coarse.vertices)


def test_icosphere_vertices_on_sphere_and_radius():
    mesh = shapes.icosphere(4, radius=2.5)
    np.testing.assert_allclose(np.linalg.norm(mesh.vertices, axis=1), 2.5, rtol=1e-15)
    # areas scale by radius²
    assert mesh.area == pytest.approx(2.5**2 * shapes.icosphere(4).area, rel=1e-13)


def test_icosphere_level0_is_regular_icosahedron():
    # all 30 edges of the regular icosahedron inscribed in the unit sphere have
    # length 1/sin(2π/5) (circumradius R = a sin(2π/5))
    mesh = shapes.icosphere(0)
    np.testing.assert_allclose(mesh.edge_lengths, 1.0 / math.sin(2 * math.pi / 5), rtol=1e-14)


def test_icosphere_area_converges_at_second_order():
    # exact 4π; observed errors 0.0599, 0.0150, 0.00376, 0.00094 (levels 3..6)
    errors = [4 * math.pi - shapes.icosphere(k).area for k in range(3, 7)]
    assert min(errors) > 0  # inscribed flat triangles under-estimate the area
    assert np.all((ratios(errors) > 3.8) & (ratios(errors) < 4.2))
    assert errors[-1] < 1e-3


# -- all closed surfaces ------------------------------------------------------------

CLOSED = {
    "icosphere": (lambda: shapes.icosphere(3), 2),
    "icosphere-r2": (lambda: shapes.icosphere(1, radius=2.0), 2),
    "latlon": (lambda: shapes.latlon_sphere(8, 16), 2),
    "latlon-delaunay": (lambda: shapes.latlon_sphere(8, 16, triangulation="delaunay"), 2),
    "geodesic": (lambda: shapes.geodesic_sphere(5), 2),
    "geodesic-min": (lambda: shapes.geodesic_sphere(1), 2),
    "latlon-min": (lambda: shapes.latlon_sphere(2, 3), 2),
    "random": (lambda: shapes.random_sphere(300, rng=1), 2),
    "random-min": (lambda: shapes.random_sphere(4, rng=5), 2),
    "fibonacci": (lambda: shapes.fibonacci_sphere(300), 2),
    "ellipsoid": (lambda: shapes.ellipsoid(3.0, 2.0, 0.5, level=3), 2),
    "harmonic": (lambda: shapes.harmonic_sphere({(2, 0): 0.4, (3, -2): 0.3, (1, 1): 0.2}, level=3), 2),
    "torus": (lambda: shapes.torus(1.0, 0.4, n_major=24, n_minor=12), 0),
    "torus-min": (lambda: shapes.torus(2.0, 1.0, n_major=3, n_minor=3), 0),
}


@pytest.mark.parametrize("name", CLOSED)
def test_closed_surfaces_are_valid_closed_and_outward(name):
    make, chi = CLOSED[name]
    mesh = make()
    # manifold, consistently oriented, no degenerate/duplicate faces, no unused vertices
    validate(mesh)
    assert mesh.is_closed
    assert mesh.n_components == 1
    assert mesh.euler_characteristic == chi
    assert mesh.genus == (2 - chi) // 2
    assert signed_volume(mesh) > 0
    if name == "torus-min":
        return  # 3 × 3 triangular prisms: too coarse for the per-face criterion below
    C = centroids(mesh)
    if name == "torus":
        R = 1.0  # the core circle's radius
        rho = np.hypot(C[:, 0], C[:, 1])
        core = np.stack([C[:, 0] / rho * R, C[:, 1] / rho * R, np.zeros_like(rho)], axis=1)
        outward = C - core  # away from the core circle
    else:
        outward = C  # star-shaped about the origin
    # every face normal points outward, not just the total
    assert np.all(np.einsum("ij,ij->i", mesh.face_normals, outward) > 0)


def test_convex_hull_spheres():
    for mesh in (shapes.random_sphere(500, rng=2), shapes.fibonacci_sphere(500)):
        assert (mesh.n_vertices, mesh.n_faces) == (500, 996)  # F = 2V − 4 for a triangulated sphere
        np.testing.assert_allclose(np.linalg.norm(mesh.vertices, axis=1), 1.0, rtol=1e-15)
        # inscribed polyhedron: area below 4π; observed 1.2 % (random) and 0.6 % (Fibonacci) short
        assert 0.98 * 4 * math.pi < mesh.area < 4 * math.pi


def test_random_sphere_rng():
    a = shapes.random_sphere(50, rng=7)
    b = shapes.random_sphere(50, rng=np.random.default_rng(7))
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.faces, b.faces)
    assert not np.array_equal(a.vertices, shapes.random_sphere(50, rng=8).vertices)


def test_fibonacci_sphere_points():
    # z_i = 1 − (2i+1)/n: uniform in z, i.e. equal-area bands (Archimedes)
    n = 101
    mesh = shapes.fibonacci_sphere(n)
    np.testing.assert_allclose(np.sort(mesh.vertices[:, 2])[::-1], 1 - (2 * np.arange(n) + 1) / n, atol=1e-15)


def test_latlon_sphere_layout_and_convergence():
    mesh = shapes.latlon_sphere(6, 10, radius=3.0)
    assert mesh.n_vertices == 2 + 5 * 10
    assert mesh.n_faces == 2 * 10 * 5
    np.testing.assert_array_equal(mesh.vertices[0], [0, 0, 3])
    np.testing.assert_array_equal(mesh.vertices[-1], [0, 0, -3])
    np.testing.assert_allclose(np.linalg.norm(mesh.vertices, axis=1), 3.0, rtol=1e-15)
    # area → 4π at O(h²); observed errors 0.400, 0.101, 0.0252, 0.0063 for (n, 2n), n = 8..64
    errors = [4 * math.pi - shapes.latlon_sphere(n, 2 * n).area for n in (8, 16, 32, 64)]
    assert np.all((ratios(errors) > 3.8) & (ratios(errors) < 4.2))


def test_delaunay_latlon_sphere_is_a_spherical_delaunay_triangulation_of_the_latlon_points():
    grid = shapes.latlon_sphere(8, 16)
    hull = shapes.latlon_sphere(8, 16, triangulation="delaunay")
    np.testing.assert_array_equal(hull.vertices, grid.vertices)  # exactly the lat-long points, in order
    assert hull.n_faces == grid.n_faces and hull.is_closed
    # empty circumcircles: no vertex beyond the plane of any face (cocircular quads sit on it, up to
    # round-off)
    assert shapes.spherical_delaunay_violation(hull) < 1e-12
    # the check can fail: an icosphere with flipped edges is not Delaunay
    from spmorph.geometry.edits import random_edge_flips

    flipped = random_edge_flips(shapes.icosphere(2), 20, rng=0, min_angle=1.0)
    assert shapes.spherical_delaunay_violation(flipped) > 1e-3
    # the two triangulations differ only in the diagonals of the quads between rings (none at the pole fans)
    grid_faces = {tuple(sorted(f)) for f in grid.faces.tolist()}
    hull_faces = {tuple(sorted(f)) for f in hull.faces.tolist()}
    differ = grid_faces ^ hull_faces
    assert differ and not any(0 in f or grid.n_vertices - 1 in f for f in differ)
    with pytest.raises(OptionError, match="triangulation"):
        shapes.latlon_sphere(8, 16, triangulation="quads")


def test_geodesic_sphere_counts_valences_and_nesting():
    for nu in (1, 2, 7, 28):
        mesh = shapes.geodesic_sphere(nu)
        assert (mesh.n_vertices, mesh.n_faces) == (10 * nu * nu + 2, 20 * nu * nu)
        valence = np.bincount(mesh.faces.ravel())
        assert np.sum(valence == 5) == 12 and np.all((valence == 5) | (valence == 6))  # 12 pentagons, else 6
        np.testing.assert_allclose(np.linalg.norm(mesh.vertices, axis=1), 1.0, rtol=1e-15)
    # frequency 2^L has icosphere(L)'s vertex count; the icosahedron's corners are vertices of both
    coarse, fine = shapes.geodesic_sphere(1), shapes.geodesic_sphere(4)
    d = np.linalg.norm(fine.vertices[None] - coarse.vertices[:, None], axis=2).min(axis=1)
    assert d.max() < 1e-15 and fine.n_vertices == shapes.icosphere(2).n_vertices
    with pytest.raises(OptionError, match="frequency"):
        shapes.geodesic_sphere(0)


def test_torus_area_and_volume_converge():
    # exact area 4π² R r and volume 2π² R r² (Pappus); O(h²) under halving h
    R, r = 1.0, 0.4
    meshes = [shapes.torus(R, r, n_major=2 * n, n_minor=n) for n in (16, 32, 64, 128)]
    errors = [4 * math.pi**2 * R * r - m.area for m in meshes]
    assert np.all((ratios(errors) > 3.8) & (ratios(errors) < 4.2))
    assert signed_volume(meshes[-1]) == pytest.approx(2 * math.pi**2 * R * r * r, rel=1e-3)


def test_torus_vertices_on_surface():
    R, r = 2.0, 0.7
    V = shapes.torus(R, r, n_major=20, n_minor=10).vertices
    np.testing.assert_allclose(np.hypot(np.hypot(V[:, 0], V[:, 1]) - R, V[:, 2]), r, rtol=1e-14)


# -- ellipsoid ---------------------------------------------------------------------


def test_ellipsoid_vertices_on_surface_and_area_convergence():
    a, b, c = 3.0, 2.0, 1.0
    mesh = shapes.ellipsoid(a, b, c, level=3)
    np.testing.assert_allclose(((mesh.vertices / [a, b, c]) ** 2).sum(axis=1), 1.0, rtol=1e-14)
    # area → ellipsoid_area (checked independently below) at O(h²);
    # observed errors 0.233, 0.0585, 0.0146, 0.00366 (levels 3..6)
    exact = shapes.ellipsoid_area(a, b, c)
    errors = [exact - shapes.ellipsoid(a, b, c, level=k).area for k in range(3, 7)]
    assert np.all((ratios(errors) > 3.8) & (ratios(errors) < 4.2))
    # volume of the inscribed polyhedron → 4π abc / 3 within 0.1 % at level 5
    assert signed_volume(shapes.ellipsoid(a, b, c, level=5)) == pytest.approx(
        4 * math.pi * a * b * c / 3, rel=1e-3
    )


def _ellipsoid_area_by_quadrature(a, b, c, n=200):
    # ∫∫ |X_θ × X_φ| dθ dφ: Gauss–Legendre in θ, trapezoid (spectral for periodic) in φ
    x, w = np.polynomial.legendre.leggauss(n)
    theta = (x + 1) * np.pi / 2
    wt = w * np.pi / 2
    phi = 2 * np.pi * np.arange(2 * n) / (2 * n)
    T, P = np.meshgrid(theta, phi, indexing="ij")
    Xt = np.stack([a * np.cos(T) * np.cos(P), b * np.cos(T) * np.sin(P), -c * np.sin(T)], axis=-1)
    Xp = np.stack([-a * np.sin(T) * np.sin(P), b * np.sin(T) * np.cos(P), np.zeros_like(T)], axis=-1)
    J = np.linalg.norm(np.cross(Xt, Xp), axis=-1)
    return float((wt[:, None] * J).sum() * (2 * np.pi / (2 * n)))


@pytest.mark.parametrize(
    "axes", [(3.0, 2.0, 1.0), (1.0, 1.0, 0.3), (0.5, 2.0, 0.5), (1.0, 1.2, 1.1), (5.0, 0.2, 1.0)]
)
def test_ellipsoid_area_formula_against_quadrature(axes):
    # product quadrature of the exact area element converges to ~1e-12 at n = 200
    assert shapes.ellipsoid_area(*axes) == pytest.approx(_ellipsoid_area_by_quadrature(*axes), rel=1e-10)


def test_ellipsoid_area_special_cases():
    # sphere 4πa²; oblate spheroid a = b > c: 2πa² (1 + (1 − e²)/e · artanh e), e² = 1 − c²/a²;
    # prolate spheroid a = b < c: 2πa² (1 + c/(a e) · arcsin e), e² = 1 − a²/c²
    assert shapes.ellipsoid_area(2.0, 2.0, 2.0) == pytest.approx(16 * math.pi, rel=1e-15)
    a, c = 2.0, 1.0
    e = math.sqrt(1 - c * c / (a * a))
    oblate = 2 * math.pi * a * a * (1 + (1 - e * e) / e * math.atanh(e))
    assert shapes.ellipsoid_area(a, a, c) == pytest.approx(oblate, rel=1e-13)
    a, c = 1.0, 2.0
    e = math.sqrt(1 - a * a / (c * c))
    prolate = 2 * math.pi * a * a * (1 + c / (a * e) * math.asin(e))
    assert shapes.ellipsoid_area(a, a, c) == pytest.approx(prolate, rel=1e-13)
    # any order of the semi-axes; near-sphere continuity
    assert shapes.ellipsoid_area(1.0, 3.0, 2.0) == pytest.approx(
        shapes.ellipsoid_area(3.0, 2.0, 1.0), rel=1e-14
    )
    assert shapes.ellipsoid_area(1.0, 1.0, 1.0 + 1e-9) == pytest.approx(4 * math.pi, rel=1e-8)


# -- harmonic sphere -------------------------------------------------------------------


def test_harmonic_sphere_radius_and_connectivity():
    coefficients = {(2, 0): 0.4, (3, -2): 0.3, (1, 1): 0.2}
    mesh = shapes.harmonic_sphere(coefficients, level=3)
    base = shapes.icosphere(3)
    np.testing.assert_array_equal(mesh.faces, base.faces)
    expected = 1 + sum(
        c * shapes.real_spherical_harmonic(l, m, base.vertices) for (l, m), c in coefficients.items()
    )
    np.testing.assert_allclose(np.linalg.norm(mesh.vertices, axis=1), expected, rtol=1e-14)
    # same directions as the icosphere
    np.testing.assert_allclose(mesh.vertices / expected[:, None], base.vertices, atol=1e-15)
    # no coefficients: the unit icosphere
    np.testing.assert_array_equal(shapes.harmonic_sphere({}, level=2).vertices, shapes.icosphere(2).vertices)


def test_harmonic_sphere_rejects_non_positive_radius():
    # r = 1 − 4/√(4π) < 0 everywhere
    with pytest.raises(OptionError, match="<= 0"):
        shapes.harmonic_sphere({(0, 0): -4.0})
    # Y_20 >= −¼√(5/π) ≈ −0.315: c = 2 keeps r >= 0.37 > 0 (bound of the check not met, still valid)
    assert shapes.harmonic_sphere({(2, 0): 2.0}, level=2).is_closed
    with pytest.raises(OptionError):
        shapes.harmonic_sphere({(2, 0): 3.5}, level=2)
    # r = 1 + 2.2 √(3/4π) z is negative only within ~21° of the south pole, which no
    # icosahedron vertex reaches (|z| <= 0.851 there): caught by the finer check
    with pytest.raises(OptionError):
        shapes.harmonic_sphere({(1, 0): 2.2}, level=0)


@pytest.mark.parametrize(
    "coefficients",
    [{(2, 3): 0.1}, {(2, -3): 0.1}, {(-1, 0): 0.1}, {(2,): 0.1}, {"a": 0.1}, {(2, 0): float("nan")},
     {(2, 0): "x"}, {(2.0, 0): 0.1}, [((2, 0), 0.1)]],
)  # fmt: skip
def test_harmonic_sphere_bad_coefficients(coefficients):
    with pytest.raises(OptionError):
        shapes.harmonic_sphere(coefficients, level=1)


# -- grid ---------------------------------------------------------------------------


def test_grid_layout():
    mesh = shapes.grid(4, 3, width=2.0, height=1.5)
    validate(mesh)
    assert (mesh.n_vertices, mesh.n_faces) == (20, 24)
    assert mesh.euler_characteristic == 1
    assert mesh.n_boundary_loops == 1
    assert not mesh.is_closed
    np.testing.assert_array_equal(mesh.face_normals, np.tile([0.0, 0.0, 1.0], (24, 1)))
    np.testing.assert_array_equal(mesh.bounding_box, [[0, 0, 0], [2.0, 1.5, 0]])
    assert mesh.area == pytest.approx(3.0, rel=1e-15)  # exact: a flat rectangle
    np.testing.assert_allclose(mesh.uvs * [2.0, 1.5], mesh.vertices[:, :2], rtol=1e-15)
    # boundary loop: 2 (nx + ny) edges
    assert len(mesh.boundary_loops[0]) == 14


def test_unit_square():
    mesh = shapes.unit_square(8)
    assert (mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic) == (81, 128, 1)
    assert mesh.area == pytest.approx(1.0, rel=1e-15)
    np.testing.assert_allclose(mesh.face_areas, 1.0 / 128, rtol=1e-13)
    assert shapes.unit_square().n_vertices == 17 * 17


# -- spherical harmonics -------------------------------------------------------------

LM = [(l, m) for l in range(7) for m in range(-l, l + 1)]


def test_real_spherical_harmonics_orthonormal_exact_quadrature():
    # 16 Gauss–Legendre nodes × 32 azimuths integrate all products with l, l' <= 6 exactly
    P, W = product_quadrature(16, 32)
    Y = np.stack([shapes.real_spherical_harmonic(l, m, P) for l, m in LM], axis=1)
    np.testing.assert_allclose(Y.T @ (W[:, None] * Y), np.eye(len(LM)), atol=1e-13)


def test_real_spherical_harmonics_orthonormal_on_icosphere():
    # barycentric vertex quadrature on icosphere level 6 (h ≈ 0.03): O(h²) error,
    # observed 1.2e-3, 3.0e-4, 7.6e-5 at levels 4, 5, 6 for l <= 4
    mesh = shapes.icosphere(6)
    A = vertex_areas(mesh)
    lm = [(l, m) for l in range(5) for m in range(-l, l + 1)]
    Y = np.stack([shapes.real_spherical_harmonic(l, m, mesh.vertices) for l, m in lm], axis=1)
    np.testing.assert_allclose(Y.T @ (A[:, None] * Y), np.eye(len(lm)), atol=2e-4)


def test_real_spherical_harmonics_closed_forms():
    # the real harmonics without Condon–Shortley phase (Wikipedia, "Table of spherical harmonics")
    rng = np.random.default_rng(0)
    P = rng.standard_normal((50, 3))
    U = P / np.linalg.norm(P, axis=1, keepdims=True)
    x, y, z = U.T
    c1 = math.sqrt(3 / (4 * math.pi))
    c2 = 0.5 * math.sqrt(15 / math.pi)
    expected = {
        (0, 0): np.full(50, 0.5 / math.sqrt(math.pi)),
        (1, -1): c1 * y, (1, 0): c1 * z, (1, 1): c1 * x,
        (2, -2): c2 * x * y, (2, -1): c2 * y * z, (2, 1): c2 * x * z,
        (2, 0): 0.25 * math.sqrt(5 / math.pi) * (3 * z * z - 1),
        (2, 2): 0.25 * math.sqrt(15 / math.pi) * (x * x - y * y),
        (3, 0): 0.25 * math.sqrt(7 / math.pi) * z * (5 * z * z - 3),
        (3, 3): 0.25 * math.sqrt(35 / (2 * math.pi)) * x * (x * x - 3 * y * y),
        (3, -3): 0.25 * math.sqrt(35 / (2 * math.pi)) * y * (3 * x * x - y * y),
    }  # fmt: skip
    for (l, m), value in expected.items():
        # P is not normalized: only the direction counts
        np.testing.assert_allclose(shapes.real_spherical_harmonic(l, m, P), value, rtol=1e-13, atol=1e-15)


@pytest.mark.skipif(
    not hasattr(scipy.special, "sph_harm_y"), reason="scipy.special.sph_harm_y needs scipy >= 1.15"
)
def test_real_spherical_harmonics_match_scipy():
    # scipy's complex Y_l^m includes the Condon–Shortley phase:
    # Y_lm = √2 (−1)^m Re Y_l^m (m > 0), √2 (−1)^m Im Y_l^|m| (m < 0)
    rng = np.random.default_rng(1)
    theta, phi = np.arccos(rng.uniform(-1, 1, 200)), rng.uniform(0, 2 * np.pi, 200)
    P = spherical(theta, phi)
    for l in range(13):
        for m in range(-l, l + 1):
            Yc = scipy.special.sph_harm_y(l, abs(m), theta, phi)
            if m == 0:
                ref = Yc.real
            elif m > 0:
                ref = math.sqrt(2) * (-1) ** m * Yc.real
            else:
                ref = math.sqrt(2) * (-1) ** m * Yc.imag
            np.testing.assert_allclose(shapes.real_spherical_harmonic(l, m, P), ref, rtol=1e-10, atol=1e-12)


def test_real_spherical_harmonics_high_degree_stays_normalized():
    # the recurrences avoid factorials: l = 150 (where (l+m)! overflows) is still orthonormal
    P, W = product_quadrature(160, 320)
    for m in (0, 1, 75, 150):
        Y = shapes.real_spherical_harmonic(150, m, P)
        assert np.all(np.isfinite(Y))
        assert float(W @ (Y * Y)) == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize(("l", "m"), [(0, 0), (1, -1), (2, 1), (3, -2), (4, 4), (5, 0), (6, -3)])
def test_real_spherical_harmonics_are_lbo_eigenfunctions(l, m):
    # Δ Y_lm = −l(l+1) Y_lm, Δ by second-order central differences in (θ, φ),
    # h = 1e-4: truncation + round-off below 1e-6 · (1 + λ) for l <= 6
    rng = np.random.default_rng(2)
    theta, phi = rng.uniform(0.3, np.pi - 0.3, 40), rng.uniform(0, 2 * np.pi, 40)

    def f(P):
        return shapes.real_spherical_harmonic(l, m, P)

    lam = l * (l + 1)
    np.testing.assert_allclose(
        lbo_finite_difference(f, theta, phi), -lam * f(spherical(theta, phi)), atol=1e-6 * (1 + lam)
    )


def test_laplacian_of_x_squared_by_finite_differences():
    rng = np.random.default_rng(3)
    theta, phi = rng.uniform(0.3, np.pi - 0.3, 40), rng.uniform(0, 2 * np.pi, 40)
    fd = lbo_finite_difference(lambda P: P[:, 0] ** 2, theta, phi)
    np.testing.assert_allclose(fd, shapes.sphere_laplacian_of_x_squared(spherical(theta, phi)), atol=1e-6)
    # only the direction matters: (2, 0, 0) has x = 1 on the unit sphere
    np.testing.assert_array_equal(shapes.sphere_laplacian_of_x_squared([[2.0, 0.0, 0.0]]), [-4.0])


def test_laplacian_of_x_squared_by_harmonic_decomposition():
    # x² = 1/3 − (2/3)√(π/5) Y_20 + 2√(π/15) Y_22 (from x² = (x² − y²)/2 + (1 − z²)/2),
    # so Δx² = −6 (x² − 1/3): project x² on all Y_lm, l <= 4, with the exact quadrature
    P, W = product_quadrature(8, 16)
    lm = [(l, m) for l in range(5) for m in range(-l, l + 1)]
    Y = np.stack([shapes.real_spherical_harmonic(l, m, P) for l, m in lm], axis=1)
    coeff = dict(zip(lm, Y.T @ (W * P[:, 0] ** 2), strict=True))
    expected = {
        (0, 0): math.sqrt(4 * math.pi) / 3,
        (2, 0): -2 / 3 * math.sqrt(math.pi / 5),
        (2, 2): 2 * math.sqrt(math.pi / 15),
    }
    for key, value in coeff.items():
        assert value == pytest.approx(expected.get(key, 0.0), abs=1e-14)
    rng = np.random.default_rng(4)
    Q = rng.standard_normal((30, 3))
    lap = sum(-l * (l + 1) * coeff[(l, m)] * shapes.real_spherical_harmonic(l, m, Q) for l, m in lm)
    np.testing.assert_allclose(lap, shapes.sphere_laplacian_of_x_squared(Q), atol=1e-13)


# -- spectra ---------------------------------------------------------------------------


def test_sphere_spectrum_values():
    assert shapes.sphere_spectrum(0).shape == (0,)
    assert shapes.sphere_spectrum(1).tolist() == [0.0]
    assert shapes.sphere_spectrum(16).tolist() == [0.0] + [2.0] * 3 + [6.0] * 5 + [12.0] * 7
    spec = shapes.sphere_spectrum(10_000)
    assert spec.dtype == np.float64
    assert np.all(np.diff(spec) >= 0)
    values, counts = np.unique(spec, return_counts=True)
    l = np.arange(100)
    np.testing.assert_array_equal(values, l * (l + 1))
    np.testing.assert_array_equal(counts, 2 * l + 1)
    np.testing.assert_allclose(
        shapes.sphere_spectrum(9, radius=2.0), shapes.sphere_spectrum(9) / 4, rtol=1e-15
    )


def test_sphere_distinct_eigenvalues():
    values, mult = shapes.sphere_distinct_eigenvalues(5)
    assert values.tolist() == [0.0, 2.0, 6.0, 12.0, 20.0, 30.0]
    assert mult.tolist() == [1, 3, 5, 7, 9, 11]
    assert mult.dtype == np.int64
    np.testing.assert_array_equal(np.repeat(values, mult), shapes.sphere_spectrum(36))
    result = shapes.sphere_distinct_eigenvalues(2, radius=0.5)
    assert result.eigenvalues.tolist() == [0.0, 8.0, 24.0]


def _brute_force_square(k, start, n=120):
    q = np.arange(start, n) ** 2
    return np.sort((q[:, None] + q[None, :]).ravel())[:k] * np.pi**2


def test_square_spectra_first_values():
    # Neumann: m, n >= 0; Dirichlet: m, n >= 1 (values / π²)
    neumann = [0, 1, 1, 2, 4, 4, 5, 5, 8, 9, 9, 10, 10, 13, 13, 16, 16, 17, 17, 18, 20, 20, 25, 25, 25]
    np.testing.assert_allclose(shapes.square_neumann_spectrum(25) / np.pi**2, neumann, atol=1e-12)
    dirichlet = [2, 5, 5, 8, 10, 10, 13, 13, 17, 17, 18, 20, 20, 25, 25, 26, 26]
    np.testing.assert_allclose(shapes.square_dirichlet_spectrum(17) / np.pi**2, dirichlet, atol=1e-12)
    np.testing.assert_allclose(
        shapes.square_neumann_spectrum(30, side=2.0), shapes.square_neumann_spectrum(30) / 4, rtol=1e-15
    )
    assert shapes.square_dirichlet_spectrum(0).shape == (0,)


@settings(max_examples=40, deadline=None)
@given(k=st.integers(0, 4000))
def test_square_spectra_match_brute_force(k):
    # a 120 × 120 index grid holds every value below 120² ≫ the k-th value for k <= 4000
    np.testing.assert_array_equal(shapes.square_neumann_spectrum(k), _brute_force_square(k, 0))
    np.testing.assert_array_equal(shapes.square_dirichlet_spectrum(k), _brute_force_square(k, 1))


# -- curvature --------------------------------------------------------------------------


def test_sphere_curvature():
    assert shapes.sphere_curvature() == (1.0, 1.0)
    H, K = shapes.sphere_curvature(4.0)
    assert (H, K) == (0.25, 0.0625)


def test_ellipsoid_curvature_reduces_to_sphere():
    P = shapes.icosphere(2, radius=1.7).vertices
    H, K = shapes.ellipsoid_curvature(1.7, 1.7, 1.7, P)
    np.testing.assert_allclose(H, 1 / 1.7, rtol=1e-14)
    np.testing.assert_allclose(K, 1 / 1.7**2, rtol=1e-14)


@pytest.mark.parametrize("axes", [(3.0, 2.0, 1.0), (1.0, 0.5, 2.0), (1.0, 1.0, 0.4)])
def test_ellipsoid_curvature_matches_fundamental_forms(axes):
    # independent route: fundamental forms of X(θ, φ) = (a sin θ cos φ, b sin θ sin φ, c cos θ),
    # for which X_θ × X_φ is outward; finite differences h = 1e-4 → relative error ~1e-7
    a, b, c = axes

    def X(t, p):
        return np.stack([a * np.sin(t) * np.cos(p), b * np.sin(t) * np.sin(p), c * np.cos(t)], axis=-1)

    rng = np.random.default_rng(5)
    theta, phi = rng.uniform(0.2, np.pi - 0.2, 50), rng.uniform(0, 2 * np.pi, 50)
    H_ref, K_ref = curvature_from_parametrization(X, theta, phi)
    H, K = shapes.ellipsoid_curvature(a, b, c, X(theta, phi))
    np.testing.assert_allclose(H, H_ref, rtol=1e-6)
    np.testing.assert_allclose(K, K_ref, rtol=1e-6)
    assert np.all(H * H >= K * (1 - 1e-12))  # real principal curvatures
    # points off the surface are moved radially onto it
    H2, K2 = shapes.ellipsoid_curvature(a, b, c, 3.0 * X(theta, phi))
    np.testing.assert_allclose(H2, H, rtol=1e-13)
    np.testing.assert_allclose(K2, K, rtol=1e-13)


def test_torus_curvature_matches_fundamental_forms():
    # X(u, v) = ((R + r cos v) cos u, (R + r cos v) sin u, r sin v); X_u × X_v is outward
    R, r = 1.5, 0.6

    def X(u, v):
        w = R + r * np.cos(v)
        return np.stack([w * np.cos(u), w * np.sin(u), r * np.sin(v)], axis=-1)

    rng = np.random.default_rng(6)
    u, v = rng.uniform(0, 2 * np.pi, 60), rng.uniform(0, 2 * np.pi, 60)
    H_ref, K_ref = curvature_from_parametrization(X, u, v)
    H, K = shapes.torus_curvature(R, r, X(u, v))
    np.testing.assert_allclose(H, H_ref, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(K, K_ref, rtol=1e-6, atol=1e-7)
    # principal curvatures 1/r and cos v/(R + r cos v) (do Carmo §3-3)
    k2 = np.cos(v) / (R + r * np.cos(v))
    np.testing.assert_allclose(H, (1 / r + k2) / 2, rtol=1e-13)
    np.testing.assert_allclose(K, k2 / r, rtol=1e-12, atol=1e-14)


def test_gauss_bonnet_ellipsoid():
    # ∫ K dA = 2π χ = 4π by face-centroid quadrature (K at the centroid moved onto the
    # surface); O(h²): observed errors 1.5e-2, 3.7e-3, 9.3e-4 at levels 4, 5, 6
    errors = []
    for level in (4, 5, 6):
        mesh = shapes.ellipsoid(3.0, 2.0, 1.0, level=level)
        _, K = shapes.ellipsoid_curvature(3.0, 2.0, 1.0, centroids(mesh))
        errors.append(abs(float(K @ mesh.face_areas) - 4 * math.pi))
    assert errors[-1] < 2e-3
    assert np.all((ratios(errors) > 3.8) & (ratios(errors) < 4.2))


def test_gauss_bonnet_torus_and_total_mean_curvature():
    # ∫ K dA = 2π χ = 0 and ∫ H dA = 2π² R (exact integrals of the closed forms);
    # face quadrature O(h²): observed |∫K| 7.2e-2, 1.8e-2, 4.5e-3 for n_minor = 32, 64, 128
    R, r = 1.0, 0.4
    gk, gh = [], []
    for n in (32, 64, 128):
        mesh = shapes.torus(R, r, n_major=2 * n, n_minor=n)
        H, K = shapes.torus_curvature(R, r, centroids(mesh))
        gk.append(abs(float(K @ mesh.face_areas)))
        gh.append(abs(float(H @ mesh.face_areas) - 2 * math.pi**2 * R))
    assert gk[-1] < 1e-2 and gh[-1] < 1e-2
    assert np.all((ratios(gk) > 3.8) & (ratios(gk) < 4.2))
    assert np.all((ratios(gh) > 3.8) & (ratios(gh) < 4.2))


# -- bad parameters -----------------------------------------------------------------------

P3 = np.eye(3)

BAD = {
    "icosphere-negative": lambda: shapes.icosphere(-1),
    "icosphere-too-fine": lambda: shapes.icosphere(11),
    "icosphere-float": lambda: shapes.icosphere(2.0),
    "icosphere-bool": lambda: shapes.icosphere(True),
    "icosphere-radius": lambda: shapes.icosphere(2, radius=0.0),
    "icosphere-radius-nan": lambda: shapes.icosphere(2, radius=float("nan")),
    "icosphere-radius-str": lambda: shapes.icosphere(2, radius="big"),
    "latlon-n_lat": lambda: shapes.latlon_sphere(1, 8),
    "latlon-n_lon": lambda: shapes.latlon_sphere(4, 2),
    "random-n": lambda: shapes.random_sphere(3),
    "fibonacci-n": lambda: shapes.fibonacci_sphere(3),
    "ellipsoid-axis": lambda: shapes.ellipsoid(1.0, 0.0, 1.0),
    "ellipsoid-level": lambda: shapes.ellipsoid(1.0, 1.0, 1.0, level=-1),
    "torus-R<=r": lambda: shapes.torus(0.4, 0.4),
    "torus-r": lambda: shapes.torus(1.0, -0.1),
    "torus-n": lambda: shapes.torus(n_major=2),
    "grid-n": lambda: shapes.grid(0, 3),
    "grid-width": lambda: shapes.grid(2, 2, width=-1.0),
    "square-n": lambda: shapes.unit_square(0),
    "sh-m>l": lambda: shapes.real_spherical_harmonic(2, 3, P3),
    "sh-m<-l": lambda: shapes.real_spherical_harmonic(2, -3, P3),
    "sh-l<0": lambda: shapes.real_spherical_harmonic(-1, 0, P3),
    "sh-origin": lambda: shapes.real_spherical_harmonic(1, 0, [[0.0, 0.0, 0.0]]),
    "x2-origin": lambda: shapes.sphere_laplacian_of_x_squared([[0.0, 0.0, 0.0]]),
    "sphere-k": lambda: shapes.sphere_spectrum(-1),
    "sphere-radius": lambda: shapes.sphere_spectrum(3, radius=0.0),
    "sphere-lmax": lambda: shapes.sphere_distinct_eigenvalues(-1),
    "neumann-k": lambda: shapes.square_neumann_spectrum(-2),
    "dirichlet-side": lambda: shapes.square_dirichlet_spectrum(3, side=0.0),
    "ellipsoid-area": lambda: shapes.ellipsoid_area(1.0, 1.0, -1.0),
    "sphere-curvature": lambda: shapes.sphere_curvature(0.0),
    "ellipsoid-curvature-axis": lambda: shapes.ellipsoid_curvature(0.0, 1.0, 1.0, P3),
    "ellipsoid-curvature-centre": lambda: shapes.ellipsoid_curvature(1.0, 1.0, 1.0, [[0.0, 0.0, 0.0]]),
    "torus-curvature-R<=r": lambda: shapes.torus_curvature(1.0, 1.0, P3),
    "torus-curvature-core": lambda: shapes.torus_curvature(1.0, 0.5, [[0.0, 1.0, 0.0]]),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_parameters_raise_option_error(name):
    with pytest.raises(OptionError) as info:
        BAD[name]()
    assert isinstance(info.value, SpmorphError) and isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "points", [np.zeros(3), np.zeros((3, 4)), np.zeros((2, 2)), np.array([["a", "b", "c"]])]
)
def test_points_of_wrong_shape_raise(points):
    with pytest.raises(ArrayShapeError):
        shapes.real_spherical_harmonic(1, 0, points)
    with pytest.raises(ArrayShapeError):
        shapes.ellipsoid_curvature(1.0, 1.0, 1.0, points)


def test_points_with_nan_raise_the_one_non_finite_error():
    # every function that takes points coerces them with geometry.arrays.as_points
    for fn in (lambda P: shapes.real_spherical_harmonic(1, 0, P), shapes.sphere_laplacian_of_x_squared,
               lambda P: shapes.ellipsoid_curvature(1.0, 1.0, 1.0, P), shapes.sphere_projection(1.0)):
        with pytest.raises(NonFiniteVertexError, match=r"points: 1 \(0\) rows have NaN"):
            fn([[np.nan, 0.0, 1.0]])


def test_public_names():
    for name in shapes.__all__:
        assert hasattr(shapes, name)
    assert shapes.__all__.count("icosphere") == 1

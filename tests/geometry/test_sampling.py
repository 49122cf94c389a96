"""Surface sampling: deformed spheres, area-uniform samples (goodness of fit), ε-nets, point measures."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from spmorph import errors, shapes
from spmorph.geometry import (
    DeformedSphere,
    PointCloud,
    epsilon_net,
    local_voronoi_areas,
    point_measure,
    sample_mesh,
    sample_surface,
    sphere_points,
)
from spmorph.geometry.spheres import parse_coefficients, sphere_volume

#: Significance of the goodness-of-fit tests (fixed seeds, so a pass or fail is deterministic).
ALPHA = 1e-3


def _cell_fractions(surface: DeformedSphere, nz: int = 6, nphi: int = 8) -> np.ndarray:
    """Exact area fraction of each (cos θ, φ) cell, by Gauss–Legendre × trapezoid quadrature per cell."""
    zq, wq = np.polynomial.legendre.leggauss(24)
    edges_z = np.linspace(-1, 1, nz + 1)
    edges_p = np.linspace(0, 2 * np.pi, nphi + 1)
    out = np.empty((nz, nphi))
    for a in range(nz):
        z = edges_z[a] + (zq + 1) / 2 * (edges_z[a + 1] - edges_z[a])
        for b in range(nphi):
            p = edges_p[b] + (zq + 1) / 2 * (edges_p[b + 1] - edges_p[b])
            Z, P = np.meshgrid(z, p, indexing="ij")
            S = np.sqrt(1 - Z**2)
            U = np.stack([S * np.cos(P), S * np.sin(P), Z], -1).reshape(-1, 3)
            g = surface.area_element(U).reshape(Z.shape)
            w = np.outer(wq, wq) * (edges_z[a + 1] - edges_z[a]) * (edges_p[b + 1] - edges_p[b]) / 4
            out[a, b] = (w * g).sum()
    return (out / out.sum()).ravel()


def _cell_counts(X: np.ndarray, nz: int = 6, nphi: int = 8) -> np.ndarray:
    U = X / np.linalg.norm(X, axis=1, keepdims=True)
    iz = np.minimum(((U[:, 2] + 1) / 2 * nz).astype(int), nz - 1)
    phi = np.mod(np.arctan2(U[:, 1], U[:, 0]), 2 * np.pi)
    ip = np.minimum((phi / (2 * np.pi) * nphi).astype(int), nphi - 1)
    return np.bincount(iz * nphi + ip, minlength=nz * nphi)


SURFACE = DeformedSphere({(2, 0): 1.0, (3, 2): 0.6}, epsilon=0.3)


def test_deformed_sphere_geometry():
    # the unit sphere: r = 1, area element 1, area 4π
    unit = DeformedSphere({})
    U = sphere_points(50, rng=0)
    np.testing.assert_allclose(unit.area_element(U), 1.0, atol=1e-9)
    assert unit.area == pytest.approx(4 * np.pi, rel=1e-12)
    # points lie on the surface; the triangulation converges to the exact area (error ∝ h²: ÷4 per level)
    X = SURFACE.point(U)
    np.testing.assert_allclose(np.linalg.norm(X, axis=1), SURFACE.radius(U), rtol=1e-14)
    errs = [abs(SURFACE.triangulate(level).area - SURFACE.area) for level in (3, 4, 5)]
    assert errs[1] / errs[0] == pytest.approx(0.25, abs=0.05)
    assert errs[2] / errs[1] == pytest.approx(0.25, abs=0.05)
    # the area element against the first-order formula r ≈ 1 + εf ⇒ dA/dΩ ≈ 1 + 2εf (ε = 1e-4)
    tiny = DeformedSphere({(2, 1): 1.0}, epsilon=1e-4)
    f = shapes.real_spherical_harmonic(2, 1, U)
    np.testing.assert_allclose(tiny.area_element(U), 1 + 2e-4 * f, atol=1e-7)


def test_deformed_sphere_must_stay_star_shaped():
    with pytest.raises(errors.OptionError, match="not star-shaped"):
        DeformedSphere({(2, 0): 1.0}, epsilon=-2.0)  # r = 1 − 2·√(5/4π) < 0 at the poles
    with pytest.raises(errors.OptionError):
        DeformedSphere({(2, 3): 1.0})
    assert parse_coefficients("2,1:0.1;3,-2:0.05") == {(2, 1): 0.1, (3, -2): 0.05}
    with pytest.raises(errors.OptionError, match="l,m:c"):
        parse_coefficients("2:0.1")


@pytest.mark.parametrize("method", ["rejection", "stratified"])
def test_surface_samples_are_uniform_in_area(method):
    # chi-square goodness of fit of the counts in 48 (cos θ, φ) cells to their exact area fractions
    n = 20000
    X = sample_surface(SURFACE, n, method=method, rng=1)
    np.testing.assert_allclose(np.linalg.norm(X, axis=1), SURFACE.radius(X), rtol=1e-12)
    expected = n * _cell_fractions(SURFACE)
    counts = _cell_counts(X)
    # the cells differ in area by far more than the noise: uniform directions would fail
    assert stats.chisquare(_cell_counts(sphere_points(n, rng=1)), expected).pvalue < 1e-6
    p = stats.chisquare(counts, expected).pvalue
    assert p > ALPHA
    if method == "stratified":  # systematic allocation: far less spread than independent samples
        assert np.abs(counts - expected).max() < 0.5 * np.sqrt(expected).max()


def test_mesh_samples_are_uniform_in_area():
    # area fractions per face of a very irregular mesh (random hull), chi-square at ALPHA
    mesh = shapes.random_sphere(40, rng=3)
    X, f = sample_mesh(mesh, 30000, rng=2)
    A = np.asarray(mesh.face_areas)
    assert stats.chisquare(np.bincount(f, minlength=mesh.n_faces), 30000 * A / A.sum()).pvalue > ALPHA
    # each point lies in its triangle: barycentric coordinates in [0, 1] summing to 1
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    T = np.stack([V[F[f, 0]], V[F[f, 1]], V[F[f, 2]]], axis=-1)  # (n, 3, 3) columns are corners
    bary = np.linalg.solve(T, X[..., None])[..., 0]
    assert bary.min() > -1e-9 and np.allclose(bary.sum(axis=1), 1.0)
    # within one triangle, uniform: the mean of the barycentric coordinates is (1/3, 1/3, 1/3)
    np.testing.assert_allclose(bary.mean(axis=0), 1 / 3, atol=0.01)


@pytest.mark.parametrize("method", ["farthest", "greedy"])
def test_epsilon_net(method):
    X = sphere_points(3000, rng=4)
    net = epsilon_net(X, 0.2, method=method, rng=0)
    assert net.separation >= 0.2 and net.covering < 0.2
    # check both against brute force
    D = np.linalg.norm(X[:, None] - X[net.indices][None], axis=2)
    assert D.min(axis=1).max() == pytest.approx(net.covering)
    Dn = D[net.indices]
    np.fill_diagonal(Dn, np.inf)
    assert Dn.min() == pytest.approx(net.separation)


def test_point_measures_sum_to_the_area():
    X = sphere_points(4000, rng=5)
    for kind in ("local", "spherical-voronoi", "hull"):
        mu = point_measure(X, kind)
        assert mu.min() > 0
        assert mu.sum() == pytest.approx(4 * np.pi, rel=2e-3), kind  # hull and tangent planes: O(h²) low
    # the local tangent-plane cells agree with the exact spherical Voronoi cells (median 0.1 %)
    rel = local_voronoi_areas(X) / point_measure(X, "spherical-voronoi") - 1
    assert np.median(np.abs(rel)) < 2e-3 and np.abs(rel).max() < 0.02
    assert point_measure(X, "uniform", area=2.0).sum() == pytest.approx(2.0)
    with pytest.raises(errors.OptionError, match="area"):
        point_measure(X, "uniform")
    # on a deformed sphere, spherical cells × the area element approximate the surface area
    Y = sample_surface(SURFACE, 4000, rng=6)
    mu = point_measure(Y, "spherical-voronoi", surface=SURFACE)
    assert mu.sum() == pytest.approx(SURFACE.area, rel=2e-3)
    assert point_measure(Y, "local").sum() == pytest.approx(SURFACE.area, rel=5e-3)


def test_local_voronoi_is_exact_in_the_plane():
    from scipy.spatial import ConvexHull, Voronoi

    P = np.random.default_rng(7).random((800, 2))
    mu = local_voronoi_areas(P)
    vor = Voronoi(P)
    checked = 0
    for i, region in enumerate(vor.point_region):
        R = vor.regions[region]
        if -1 in R or not R or (vor.vertices[R] < 0).any() or (vor.vertices[R] > 1).any():
            continue
        assert mu[i] == pytest.approx(ConvexHull(vor.vertices[R]).volume, rel=1e-9)
        checked += 1
    assert checked > 600


def _lattice(kind: str, size: int = 20) -> tuple[np.ndarray, np.ndarray, float]:
    """A square or triangular lattice, which points lie 3+ rows from its edge, and its Voronoi cell area."""
    i, j = (g.ravel() for g in np.meshgrid(np.arange(float(size)), np.arange(float(size))))
    inner = (np.minimum(i, j) >= 3) & (np.maximum(i, j) <= size - 4)
    if kind == "square":
        return np.c_[i, j], inner, 1.0
    spacing = 0.3  # triangular lattice: each cell a regular hexagon of area (√3/2) a²
    return spacing * np.c_[i + 0.5 * j, j * np.sqrt(3) / 2], inner, np.sqrt(3) / 2 * spacing**2


@pytest.mark.parametrize("kind", ["square", "triangular"])
@pytest.mark.parametrize("ambient", [2, 3, 5])
def test_local_voronoi_of_a_lattice_is_its_cell(kind, ambient):
    # a plane lattice, rotated into R^d and shifted: the tangent plane is the lattice's plane and every
    # interior cell the lattice's Voronoi cell (a unit square; a regular hexagon), to round-off
    P, inner, cell = _lattice(kind)
    rotation = np.linalg.qr(np.random.default_rng(ambient).normal(size=(ambient, ambient)))[0]
    X = np.c_[P, np.zeros((len(P), ambient - 2))] @ rotation + 0.5
    mu = local_voronoi_areas(X)
    assert np.abs(mu[inner] / cell - 1).max() < 1e-12


def test_local_voronoi_of_a_duplicated_point_ignores_the_copy():
    # two coincident points have no bisector, so a copy cuts nothing from the other's cell: on a unit grid
    # each copy keeps the unit square
    P, inner, _ = _lattice("square")
    middle = int(np.flatnonzero(inner)[len(np.flatnonzero(inner)) // 2])
    mu = local_voronoi_areas(np.r_[P, P[[middle]]])
    assert mu[middle] == pytest.approx(1.0, rel=1e-12) and mu[-1] == pytest.approx(1.0, rel=1e-12)


def test_local_voronoi_sum_converges_to_the_sphere_area():
    # projecting cells of diameter ~h onto tangent planes loses O(h²) of the area, h² ∝ 1/n: at 20,000
    # uniform points the sum is within 1e-3 of 4π, and 4x the points cut the deficit by about 4x
    deficits = [1 - local_voronoi_areas(sphere_points(n, rng=11)).sum() / (4 * np.pi) for n in (5000, 20000)]
    assert 0 < deficits[1] < 1e-3
    assert 2.5 < deficits[0] / deficits[1] < 6.5


def test_local_voronoi_matches_a_per_point_halfspace_construction():
    # independently, point by point: the 16 nearest neighbours (brute force), their principal plane (SVD),
    # the cell as scipy's intersection of the bisector half-planes p·q <= |q|²/2, its area by Qhull;
    # compared where the cell's farthest vertex is within half the farthest neighbour's distance
    # (where a point beyond the 16 cannot cut the cell)
    from scipy.spatial import ConvexHull, HalfspaceIntersection

    X = sample_surface(SURFACE, 600, rng=8)
    mu = local_voronoi_areas(X)
    checked = 0
    for i in range(len(X)):
        near = np.argsort(np.linalg.norm(X - X[i], axis=1))[1:17]
        offsets = X[near] - X[i]
        plane = np.linalg.svd(offsets, full_matrices=False)[2][:2]
        q = offsets @ plane.T
        cell = HalfspaceIntersection(np.c_[q, -0.5 * (q * q).sum(axis=1)], np.zeros(2)).intersections
        if np.linalg.norm(cell, axis=1).max() > 0.5 * np.linalg.norm(q, axis=1).max():
            continue
        assert mu[i] == pytest.approx(ConvexHull(cell).volume, rel=1e-9)
        checked += 1
    assert checked > 300


def test_polar_hull_finds_the_convex_hull():
    # the vectorized Graham scan against Qhull, on random sets of 3 to 40 points around the origin
    from scipy.spatial import ConvexHull

    from spmorph.geometry.point_measures import _polar_hull

    rng = np.random.default_rng(3)
    for k in (3, 5, 16, 40):
        a = rng.normal(size=(200, k, 2)) * rng.uniform(0.2, 2.0, size=(200, k, 1))
        a = np.take_along_axis(a, np.argsort(np.arctan2(a[..., 1], a[..., 0]), axis=1)[..., None], axis=1)
        alive, nxt = _polar_hull(a)
        following = np.roll(a, -1, axis=1)
        around = ((a[..., 0] * following[..., 1] - a[..., 1] * following[..., 0]) > 0).all(axis=1)
        assert around.sum() >= 40  # the origin strictly inside: every angular gap below π
        for r in np.flatnonzero(around):
            hull = ConvexHull(a[r]).vertices  # counter-clockwise
            assert set(np.flatnonzero(alive[r])) == set(hull)
            assert all(nxt[r, hull[m]] == hull[(m + 1) % hull.size] for m in range(hull.size))


def test_point_cloud_in_any_dimension():
    X = sphere_points(100, 4, rng=0)
    cloud = PointCloud(X, dimension=4)
    assert cloud.points.shape == (100, 4) and cloud.dimension == 4
    assert PointCloud(np.zeros((3, 1)), dimension=1).n_points == 3
    with pytest.raises(errors.ArrayShapeError):
        PointCloud(X)  # 3 by default
    with pytest.raises(errors.ArrayShapeError):
        PointCloud(X, dimension=0)
    assert sphere_volume(3) == pytest.approx(2 * math.pi**2)


def test_tufted_measure_from_robust_laplacian():
    pytest.importorskip("robust_laplacian")
    X = sphere_points(2000, rng=8)
    mu = point_measure(X, "tufted")
    # robust-laplacian's lumped mass of its local tufted triangulations: positive, about the area
    # (measured 0.93 · 4π at 20,000 points: its local triangulations leave gaps)
    assert mu.min() > 0 and 0.85 * 4 * np.pi < mu.sum() < 1.01 * 4 * np.pi
    with pytest.raises(errors.OptionError, match="R³"):
        point_measure(sphere_points(50, 4, rng=0), "tufted")

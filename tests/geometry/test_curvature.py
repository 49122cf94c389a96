"""Discrete curvature (Meyer et al. 2002): spheres, Gauss–Bonnet, ellipsoid, torus, boundaries, normals."""

from __future__ import annotations

import numpy as np
import pytest

from spmorph import errors, shapes
from spmorph.geometry import (
    TriMesh,
    curvatures,
    gaussian_curvature,
    mean_curvature,
    mixed_areas,
    vertex_normals,
)
from spmorph.operators.cotan import mass_matrix


def test_sphere_curvature_error_shrinks_with_refinement():
    """H = 1/r and K = 1/r² on icospheres of radius 2; the max error falls ≥ 3× a level (seen: 4×, O(ē²))."""
    r = 2.0
    errs_h, errs_k = [], []
    for level in (2, 3, 4):
        c = curvatures(shapes.icosphere(level, radius=r))
        errs_h.append(np.abs(c.mean - 1 / r).max() * r)
        errs_k.append(np.abs(c.gaussian - 1 / r**2).max() * r**2)
    for errs in (errs_h, errs_k):
        assert errs[0] / errs[1] > 3 and errs[1] / errs[2] > 3, errs
    assert errs_h[-1] < 1e-4 and errs_k[-1] < 2e-3


@pytest.mark.parametrize(
    "mesh",
    [
        shapes.icosphere(3),
        shapes.random_sphere(800, rng=2),
        shapes.latlon_sphere(12, 24),
        shapes.torus(1.0, 0.3, n_major=40, n_minor=20),
        shapes.harmonic_sphere({(2, 0): 0.3, (3, 1): 0.2}, level=3),
    ],
    ids=["icosphere", "random", "latlon", "torus", "harmonic"],
)
def test_gauss_bonnet_exact_on_closed_meshes(mesh):
    c = curvatures(mesh)
    assert mesh.is_closed
    assert np.sum(c.gaussian * c.areas) == pytest.approx(2 * np.pi * mesh.euler_characteristic, abs=1e-9)


def test_gaussian_curvature_agrees_with_libigl_angle_defect():
    igl = pytest.importorskip("igl")
    mesh = shapes.random_sphere(500, rng=4)
    c = curvatures(mesh)
    defect = igl.gaussian_curvature(np.array(mesh.vertices), np.array(mesh.faces))   # 2π − Σθ (libigl)
    np.testing.assert_allclose(c.gaussian * c.areas, defect, rtol=1e-10, atol=1e-12)


def test_mixed_areas_match_the_operator_mass():
    mesh = shapes.random_sphere(600, rng=5)
    A = mixed_areas(mesh)
    np.testing.assert_allclose(A, mass_matrix(mesh.vertices, mesh.faces, "mixed").diagonal(), rtol=1e-12)
    assert A.sum() == pytest.approx(mesh.area, rel=1e-12)


def test_ellipsoid_and_torus_converge():
    """Ellipsoid: the area-weighted L2 error falls ≥ 1.8× per level (observed 2.2×); torus grid: O(ē²).

    On the ellipsoid (a stretched icosphere) the maximum error does not fall:
    pointwise cotan curvature is not consistent on irregular meshes.
    """
    a, b, c = 1.5, 1.0, 0.7
    errs = []
    for level in (3, 4):
        m = shapes.ellipsoid(a, b, c, level=level)
        H, K = shapes.ellipsoid_curvature(a, b, c, m.vertices)
        cv = curvatures(m)
        w = cv.areas / cv.areas.sum()
        errs.append((np.sqrt(np.sum(w * (cv.mean - H) ** 2) / np.sum(w * H * H)),
                     np.sqrt(np.sum(w * (cv.gaussian - K) ** 2) / np.sum(w * K * K))))
    assert errs[0][0] / errs[1][0] > 1.8 and errs[0][1] / errs[1][1] > 1.8, errs
    assert max(errs[1]) < 0.01
    R, r = 1.0, 0.4
    terr = []
    for k in (16, 32):
        t = shapes.torus(R, r, n_major=2 * k, n_minor=k)
        H, K = shapes.torus_curvature(R, r, t.vertices)
        cv = curvatures(t)
        terr.append((np.abs(cv.mean - H).max(), np.abs(cv.gaussian - K).max(), np.abs(cv.k1 - 1 / r).max()))
    for before, after in zip(terr[0], terr[1], strict=True):
        assert after < before / 3, terr
    assert terr[1][2] < 0.01 / r   # κ₁ = 1/r around the tube to 1 %
    v_cos = (np.hypot(t.vertices[:, 0], t.vertices[:, 1]) - R) / r
    np.testing.assert_allclose(cv.k2, v_cos / (R + r * v_cos), atol=0.02)   # κ₂ = cos v / (R + r cos v)


def test_sign_follows_orientation():
    mesh = shapes.icosphere(3)
    flipped = TriMesh(mesh.vertices, mesh.faces[:, ::-1])
    np.testing.assert_allclose(mean_curvature(flipped), -mean_curvature(mesh), rtol=1e-12)
    np.testing.assert_allclose(gaussian_curvature(flipped), gaussian_curvature(mesh), rtol=1e-12)
    assert np.all(np.einsum("ij,ij->i", vertex_normals(flipped, "mean-curvature"), mesh.vertices) < 0)


@pytest.mark.parametrize("weighting", ["area", "angle", "mean-curvature"])
def test_normals_on_sphere(weighting):
    mesh = shapes.icosphere(4)
    N = vertex_normals(mesh, weighting)
    np.testing.assert_allclose(np.linalg.norm(N, axis=1), 1.0, rtol=1e-12)
    assert np.abs(N - mesh.vertices).max() < 1e-2   # the exact normal is the position (observed 2e-3 to 5e-3)


def test_angle_weighting_ignores_how_a_fan_is_split():
    # a square pyramid's apex: splitting one side face in two changes the area-weighted normal's weights
    # but not the angle-weighted one (Thürmer & Wüthrich)
    V = np.array([[0, 0, 1.0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0.5, 0.5, 0.0]])
    F1 = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]])
    F2 = np.array([[0, 1, 5], [0, 5, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]])
    n1 = vertex_normals(TriMesh(V, F1), "angle")[0]
    n2 = vertex_normals(TriMesh(V, F2), "angle")[0]
    np.testing.assert_allclose(n1, n2, atol=1e-12)


def test_boundary_conventions(make_grid):
    grid = make_grid(6, 5)
    ext = curvatures(grid)                      # default: extrapolate from the interior
    raw = curvatures(grid, boundary="deficit")  # raw formulas, K = (π − Σθ)/A on the boundary
    on = np.zeros(grid.n_vertices, dtype=bool)
    on[np.unique(grid.boundary_edges)] = True
    assert np.array_equal(ext.boundary, on)
    assert np.abs(ext.mean).max() < 1e-12 and np.abs(ext.gaussian).max() < 1e-9   # flat: 0 everywhere
    assert np.isfinite(ext.k1).all() and np.isfinite(ext.k2).all()
    # corners of the grid turn by π/2 (geodesic curvature), edge vertices by 0
    assert np.sum(raw.gaussian * raw.areas) == pytest.approx(2 * np.pi * grid.euler_characteristic, abs=1e-9)
    assert np.abs(raw.gaussian[~on]).max() < 1e-9
    assert np.abs(raw.mean[on]).max() > 1.0      # the co-normal term the raw formula keeps


def test_boundary_extrapolation_on_a_sphere_cap():
    sphere = shapes.icosphere(4)
    keep = np.flatnonzero(sphere.vertices[sphere.faces].mean(axis=1)[:, 2] > 0.3)
    used, F = np.unique(sphere.faces[keep], return_inverse=True)
    cap = TriMesh(sphere.vertices[used], F.reshape(-1, 3))
    c = curvatures(cap)
    assert c.boundary.any()
    np.testing.assert_allclose(c.mean, 1.0, atol=1e-3)
    np.testing.assert_allclose(c.gaussian, 1.0, atol=1e-2)
    # Gauss–Bonnet with the turning-angle convention: ∫K + ∮κ_g = 2πχ for the disc
    raw = curvatures(cap, boundary="deficit")
    assert np.sum(raw.gaussian * raw.areas) == pytest.approx(2 * np.pi, abs=1e-9)


def test_bad_choices():
    with pytest.raises(errors.OptionError, match="'extrapolate', 'deficit'"):
        curvatures(shapes.icosphere(1), boundary="nan")
    with pytest.raises(errors.OptionError, match="'area', 'angle', 'mean-curvature'"):
        vertex_normals(shapes.icosphere(1), "uniform")

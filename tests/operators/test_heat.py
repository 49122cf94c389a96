"""Heat-kernel Laplacians of Belkin, Sun & Wang (2008): properties, the paper's formula, truncation."""

from __future__ import annotations

import sys

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.spatial.distance import cdist

import spmorph
from spmorph import errors, shapes
from spmorph.operators import METHODS
from spmorph.operators.heat import (
    DEFAULT_CUTOFF,
    default_h,
    heat_apply,
    heat_pairs,
    truncation_error,
)


def _rel(a, b):
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def _x2_error(op, mesh):
    x = mesh.vertices[:, 0]
    return _rel(op.apply(x**2), shapes.sphere_laplacian_of_x_squared(mesh.vertices))


def _dense_heat(mesh, areas, h):
    """The untruncated operator as dense matrices, written from the formula (n small)."""
    D2 = cdist(mesh.vertices, mesh.vertices, "sqeuclidean")
    W = areas[:, None] * areas[None, :] * np.exp(-D2 / (4 * h)) / (4 * np.pi * h * h)
    np.fill_diagonal(W, 0.0)
    return np.diag(W.sum(1)) - W


def test_registered():
    assert {"heat", "heat-voronoi"} <= set(METHODS)


@pytest.mark.parametrize("method", ["heat", "heat-voronoi"])
def test_symmetric_psd_constants_in_kernel_mass_is_area(method):
    mesh = shapes.random_sphere(300, rng=3)
    op = spmorph.laplacian(mesh, method, h=0.02)
    L, M = op
    A = L.toarray()
    assert np.array_equal(A, A.T)
    assert np.abs(A @ np.ones(mesh.n_vertices)).max() < 1e-12 * np.abs(A).max()
    assert np.linalg.eigvalsh(A).min() > -1e-10 * np.abs(A).max()   # PSD up to rounding
    assert (M - sp.diags_array(M.diagonal())).count_nonzero() == 0  # diagonal
    assert M.diagonal().min() > 0
    assert op.total_mass == pytest.approx(mesh.area, rel=1e-12)   # barycentric and mixed areas both sum to it
    assert op.parameters["h"] == 0.02 and op.parameters["cutoff"] == DEFAULT_CUTOFF


def test_apply_is_the_papers_formula():
    """−M⁻¹Lf equals 1/(4πh²) Σ_t A(t)/3 Σ_{q∈V(t)} exp(−|p−q|²/4h)(f(q) − f(p)), evaluated literally."""
    mesh = shapes.icosphere(1)
    h = 0.3
    f = np.sin(3 * mesh.vertices[:, 0]) + mesh.vertices[:, 2] ** 2
    V, F, At = mesh.vertices, mesh.faces, mesh.face_areas
    expected = np.zeros(mesh.n_vertices)
    for p in range(mesh.n_vertices):
        for t in range(mesh.n_faces):
            for q in F[t]:
                expected[p] += At[t] / 3 * np.exp(-np.sum((V[p] - V[q]) ** 2) / (4 * h)) * (f[q] - f[p])
    expected /= 4 * np.pi * h * h
    op = spmorph.laplacian(mesh, "heat", h=h, cutoff=100.0)   # a cutoff beyond the diameter: nothing dropped
    np.testing.assert_allclose(op.apply(f), expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


@pytest.fixture(scope="module")
def dense_case():
    mesh = shapes.icosphere(4)
    h = 0.004   # √h = 0.063: small against the radius (planar estimate), 0.7 ē² (the sum resolves the kernel)
    areas = spmorph.laplacian(mesh, "heat", h=h).mass.diagonal()
    return mesh, h, _dense_heat(mesh, areas, h)


@pytest.mark.parametrize("cutoff", [4.0, 5.0, 6.0, DEFAULT_CUTOFF])
@pytest.mark.slow
def test_kdtree_cutoff_matches_dense_to_the_stated_truncation(cutoff, dense_case):
    """‖(L_dense − L_cut) f‖ / ‖L_dense f‖ is within (1 + c²/4) e^{−c²/4} (the planar Gaussian tail)."""
    mesh, h, dense = dense_case
    op = spmorph.laplacian(mesh, "heat", h=h, cutoff=cutoff)
    bound = truncation_error(cutoff)[1]
    for f in (mesh.vertices[:, 0] ** 2, shapes.real_spherical_harmonic(3, 1, mesh.vertices)):
        err = _rel(op.stiffness @ f, dense @ f)
        assert err <= 1.5 * bound, (cutoff, err, bound)
        # the formula is the size of the effect, not a loose bound
        assert err >= 0.3 * bound, (
            cutoff,
            err,
            bound,
        )
    assert op.stiffness.nnz < 0.6 * mesh.n_vertices**2   # truncated, not dense


def test_truncation_error_formula():
    k, tail = truncation_error(7.5)
    assert k == pytest.approx(np.exp(-7.5**2 / 4)) and tail == pytest.approx((1 + 7.5**2 / 4) * k)
    assert tail < 2e-5   # the default cutoff's stated ~1e-5 relative truncation


def test_heat_converges_under_refinement_with_the_default_h():
    """Relative error of Δx² against 2 − 6x² falls ≥ 1.5× per halving of the edge length (observed ≈ 2×)."""
    errs = []
    for level in (2, 3, 4):
        mesh = shapes.icosphere(level)
        errs.append(_x2_error(spmorph.laplacian(mesh, "heat"), mesh))
    assert errs[0] / errs[1] > 1.5 and errs[1] / errs[2] > 1.5, errs
    assert errs[-1] < 0.05, errs


def test_heat_converges_on_random_points_with_the_default_h():
    errs = []
    for n in (500, 2000):
        mesh = shapes.random_sphere(n, rng=0)
        errs.append(_x2_error(spmorph.laplacian(mesh, "heat"), mesh))
    assert errs[0] / errs[1] > 1.5, errs


@pytest.mark.parametrize(
    "mesh", [shapes.icosphere(4), shapes.fibonacci_sphere(2000)], ids=["icosphere", "fibonacci"]
)
@pytest.mark.slow
def test_cotan_beats_heat_on_near_uniform_spheres(mesh):
    """The SP-MORPH report's conclusion: on near-uniform meshes cotan beats heat at any h of a wide range."""
    cot = _x2_error(spmorph.laplacian(mesh, "cotan", mass="mixed"), mesh)
    e2 = mesh.unique_edge_lengths.mean() ** 2
    x2 = mesh.vertices[:, 0] ** 2
    exact = shapes.sphere_laplacian_of_x_squared(mesh.vertices)
    hs = e2 * np.array([0.25, 0.5, 1, 2, 4])
    bary = spmorph.laplacian(mesh, "heat", h=hs[0]).mass.diagonal()
    heat = [_rel(v[0, :, 0], exact) for v in heat_apply(mesh, x2, hs, areas=bary)]
    assert cot < min(heat), (cot, heat)
    assert cot < _x2_error(spmorph.laplacian(mesh, "heat"), mesh)


@pytest.mark.slow
def test_voronoi_weighting_improves_heat_on_the_latlon_sphere():
    """The SP-MORPH report's conclusion: on the (non-uniform) latitude–longitude sphere heat-voronoi wins."""
    mesh = shapes.latlon_sphere(30, 60)
    assert _x2_error(spmorph.laplacian(mesh, "heat-voronoi"), mesh) < _x2_error(
        spmorph.laplacian(mesh, "heat"), mesh
    )
    e2 = mesh.unique_edge_lengths.mean() ** 2
    hs = e2 * np.array([0.25, 0.5, 1, 2, 4])
    areas = np.stack(
        [spmorph.laplacian(mesh, m, h=hs[0]).mass.diagonal() for m in ("heat", "heat-voronoi")], 1
    )
    out = heat_apply(mesh, mesh.vertices[:, 0] ** 2, hs, areas=areas)
    exact = shapes.sphere_laplacian_of_x_squared(mesh.vertices)
    heat = [_rel(o[0, :, 0], exact) for o in out]
    voronoi = [_rel(o[1, :, 0], exact) for o in out]
    assert min(voronoi) < min(heat), (heat, voronoi)


def test_heat_apply_equals_the_assembled_operators():
    mesh = shapes.random_sphere(400, rng=1)
    F = np.stack([mesh.vertices[:, 0] ** 2, mesh.vertices[:, 1]], 1)
    ops = [spmorph.laplacian(mesh, m, h=h) for h in (0.01, 0.04) for m in ("heat", "heat-voronoi")]
    areas = np.stack([ops[0].mass.diagonal(), ops[1].mass.diagonal()], 1)
    out = heat_apply(mesh, F, [0.01, 0.04], areas=areas, chunk_pairs=5000)   # many blocks
    for k, op in enumerate(ops):
        np.testing.assert_allclose(out[k // 2, k % 2], op.apply(F), rtol=1e-9, atol=1e-9)


def test_default_h_scales_with_length_squared():
    mesh = shapes.icosphere(3)
    assert default_h(mesh.transformed(scale=2.0)) == pytest.approx(4 * default_h(mesh), rel=1e-12)
    op1 = spmorph.laplacian(mesh, "heat")
    op2 = spmorph.laplacian(mesh.transformed(scale=2.0), "heat")
    x = mesh.vertices[:, 0]
    # Δ scales as 1/s² when h follows the rule
    np.testing.assert_allclose(op2.apply(x), op1.apply(x) / 4, rtol=1e-9, atol=1e-12)


def test_geodesic_distances():
    pytest.importorskip("potpourri3d")
    mesh = shapes.icosphere(3)
    h = 0.01
    i, j, d = heat_pairs(mesh, h, distance="geodesic")
    chord = np.linalg.norm(mesh.vertices[i] - mesh.vertices[j], axis=1)
    arc = 2 * np.arcsin(chord / 2)   # the exact great-circle distance on the unit sphere
    assert np.median(np.abs(d - arc) / arc) < 0.05
    assert d.max() < DEFAULT_CUTOFF * np.sqrt(h)
    op = spmorph.laplacian(mesh, "heat", h=h, distance="geodesic")
    L = op.stiffness
    assert abs(L - L.T).max() == 0 and op.parameters["distance"] == "geodesic"


def test_geodesic_without_potpourri3d_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "potpourri3d", None)   # import fails as if not installed
    with pytest.raises(errors.MissingDependencyError, match=r'pip install "spmorph\[geodesic\]"'):
        spmorph.laplacian(shapes.icosphere(1), "heat", distance="geodesic")


def test_bad_options_are_clear_errors():
    mesh = shapes.icosphere(1)
    with pytest.raises(errors.OptionError, match="h must be a finite number > 0"):
        spmorph.laplacian(mesh, "heat", h=-1.0)
    with pytest.raises(errors.OptionError, match="cutoff must be"):
        spmorph.laplacian(mesh, "heat", cutoff=float("nan"))
    with pytest.raises(errors.OptionError, match="'euclidean', 'geodesic'"):
        spmorph.laplacian(mesh, "heat-voronoi", distance="manhattan")
    with pytest.raises(errors.OptionError, match="does not take option"):
        spmorph.laplacian(mesh, "heat", mass="mixed")


def test_dirichlet_boundary(make_grid):
    grid = make_grid(6, 6)
    op = spmorph.laplacian(grid, "heat", boundary="dirichlet")
    assert np.array_equal(op.dirichlet, np.unique(grid.boundary_edges))
    spec = spmorph.eigs(op, 3)
    assert np.all(spec.eigenvectors[op.dirichlet] == 0)

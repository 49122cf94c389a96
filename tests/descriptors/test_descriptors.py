"""Shape-DNA, HKS, WKS against analytic sphere values and their defining properties."""

from __future__ import annotations

import numpy as np
import pytest

import spmorph
from spmorph import descriptors, errors, shapes


@pytest.fixture(scope="module")
def sphere_spec():
    # k = 16 holds the complete eigenspaces l = 0..3
    return spmorph.eigs(spmorph.laplacian(shapes.icosphere(4)), k=16)


def test_shape_dna_of_the_sphere_and_its_invariances(sphere_spec):
    dna = descriptors.shape_dna(sphere_spec)
    exact = 4 * np.pi * shapes.sphere_spectrum(16)[1:]  # area x l(l+1)
    np.testing.assert_allclose(dna, exact, rtol=2e-2)
    rng = np.random.default_rng(0)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    moved = shapes.icosphere(4).transformed(Q, translate=[1, 2, 3], scale=7.0)
    dna2 = descriptors.shape_dna(spmorph.eigs(spmorph.laplacian(moved), k=16))
    np.testing.assert_allclose(dna2, dna, rtol=1e-8)
    assert descriptors.shape_dna_distance(dna, dna2) < 1e-6 * np.linalg.norm(dna)
    with pytest.raises(errors.OptionError):
        descriptors.shape_dna(sphere_spec, k=99)


def test_shape_dna_tells_shapes_apart_but_not_meshes():
    def dna(mesh):
        return descriptors.shape_dna(spmorph.eigs(spmorph.laplacian(mesh), k=20))

    ico = dna(shapes.icosphere(4))
    fib = dna(shapes.fibonacci_sphere(2562))
    ell = dna(shapes.ellipsoid(1.0, 1.0, 1.3, level=4))
    D = descriptors.distance_matrix([ico, fib, ell], metric="relative")
    assert np.allclose(D, D.T) and np.all(np.diag(D) == 0)
    # a remeshed sphere is much closer than an ellipsoid of the same resolution
    assert D[0, 1] < 0.2 * D[0, 2]


def test_hks_on_the_sphere_matches_the_addition_theorem(sphere_spec):
    # complete eigenspaces: Σ_m Y_lm(x)² = (2l+1)/(4π) at every x
    t = np.array([0.05, 0.2, 1.0])
    hks = descriptors.heat_kernel_signature(sphere_spec, t)
    assert hks.shape == (sphere_spec.n, 3)
    lam = sphere_spec.eigenvalues
    # the same sum with the discrete eigenvalues: constant in x up to discretization
    groups = sphere_spec.eigenspaces(rtol=1e-2)
    expected = sum(len(g) / (4 * np.pi) * np.exp(-lam[g].mean() * t) for g in groups)
    np.testing.assert_allclose(hks, np.broadcast_to(expected, hks.shape), rtol=2e-2)


def test_hks_integrates_to_the_heat_trace(sphere_spec):
    t = np.geomspace(0.01, 1, 5)
    hks = descriptors.heat_kernel_signature(sphere_spec, t)
    trace = np.exp(-np.outer(sphere_spec.eigenvalues, t)).sum(axis=0)
    # Σ_x M_xx HKS(x, t) = Σ_i exp(-λ_i t) since the φ_i are M-normalized
    np.testing.assert_allclose(np.ones(sphere_spec.n) @ (sphere_spec.mass @ hks), trace, rtol=1e-10)


def test_wks_is_a_probability_over_the_surface(sphere_spec):
    wks = descriptors.wave_kernel_signature(sphere_spec, n_energies=20)
    assert wks.shape == (sphere_spec.n, 20) and np.all(wks >= 0)
    # Σ_x M_xx WKS(x, e) = Σ_i f_e(λ_i)² / Σ_i f_e(λ_i)² = 1 because φ_i are M-normalized
    np.testing.assert_allclose(np.ones(sphere_spec.n) @ (sphere_spec.mass @ wks), 1.0, rtol=1e-10)


def test_nodal_domains_of_zonal_harmonics():
    mesh = shapes.icosphere(4)
    for l in (1, 2, 3, 4):  # noqa: E741
        f = shapes.real_spherical_harmonic(l, 0, mesh.vertices) + 1e-6  # Y_l0 has l + 1 domains
        d = spmorph.spectral.nodal_domains(mesh, f)
        assert d.count == l + 1
        assert set(np.unique(d.signs).tolist()) == {-1, 1}


def test_nodal_set_of_the_equator():
    mesh = shapes.icosphere(4)
    seg = spmorph.spectral.nodal_set(mesh, mesh.vertices[:, 2] + 1e-9)
    assert seg.shape[1:] == (2, 3)
    np.testing.assert_allclose(seg[..., 2], 0.0, atol=1e-8)  # linear interpolation of z is exact
    length = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1).sum()
    assert length == pytest.approx(2 * np.pi, rel=5e-3)  # the equator, inscribed in the mesh


def test_courant_bound_on_sphere_eigenfunctions(sphere_spec):
    mesh = shapes.icosphere(4)
    bad = spmorph.spectral.courant_violations(mesh, sphere_spec.eigenvectors, sphere_spec.eigenvalues)
    assert bad.size == 0


def test_wks_follows_its_docstring_formula(sphere_spec):
    # WKS(x, e) = Σ φ_i(x)² w_e(λ_i) / Σ w_e(λ_i) with w_e(λ) = exp(−(e − log λ)² / (2σ²)) (Aubry et al.
    # 2011; pyFM), evaluated here term by term as the docstring writes it
    e = np.array([1.0, 2.0, 3.5])
    sigma = 0.4
    wks = descriptors.wave_kernel_signature(sphere_spec, e, sigma=sigma)
    keep = sphere_spec.nonzero
    lam, phi = sphere_spec.eigenvalues[keep], sphere_spec.eigenvectors[:, keep]
    expected = np.empty_like(wks)
    for j, ej in enumerate(e):
        w = np.array([np.exp(-((ej - np.log(li)) ** 2) / (2 * sigma**2)) for li in lam])
        expected[:, j] = (phi**2 @ w) / w.sum()
    np.testing.assert_allclose(wks, expected, rtol=1e-12)
    # the docstring's formula once had σ² where 2σ² belongs: that would differ by far more than round-off
    w_wrong = np.exp(-((e[None, :] - np.log(lam)[:, None]) ** 2) / sigma**2)
    assert np.max(np.abs(phi**2 @ w_wrong / w_wrong.sum(axis=0) - wks)) > 1e-3 * np.max(wks)


def test_compute_shape_dna_matches_lapy():
    # Reuter's Shape-DNA as lapy computes it: linear FEM stiffness and mass (lump=False), eigenvalues times
    # the area (normalize_ev, method "geometry"); spmorph's default follows it to solver round-off
    lapy = pytest.importorskip("lapy", reason="lapy is not installed")
    from lapy import shapedna

    mesh = shapes.harmonic_sphere({(2, 1): 0.3, (3, -2): 0.2}, level=3)
    tria = lapy.TriaMesh(np.asarray(mesh.vertices), np.asarray(mesh.faces))
    theirs = shapedna.normalize_ev(tria, shapedna.compute_shapedna(tria, k=21)["Eigenvalues"])[1:]
    ours = descriptors.compute_shape_dna(mesh, k=20)
    np.testing.assert_allclose(ours, theirs, rtol=1e-8)
    # the mixed (Voronoi) mass, spmorph.laplacian's default, is a different discretization
    mixed = descriptors.shape_dna(spmorph.eigs(spmorph.laplacian(mesh, mass="mixed"), k=21))
    assert np.max(np.abs(mixed - ours) / ours) > 1e-3


def test_compute_shape_dna_of_several_components_notes_the_zeros(caplog):
    import logging

    a = shapes.icosphere(3)
    two = spmorph.TriMesh(np.concatenate([a.vertices, a.vertices + [3.0, 0, 0]]),
                          np.concatenate([a.faces, a.faces + a.n_vertices]))
    caplog.set_level(logging.INFO, logger="spmorph")
    dna = descriptors.compute_shape_dna(two, k=6)
    # two unit spheres: the area doubles, so area x l(l+1) doubles; six copies of l = 1
    single = descriptors.compute_shape_dna(a, k=3)
    np.testing.assert_allclose(dna, 2 * np.repeat(single, 2), rtol=1e-9)
    assert "2 connected components, so its first 2 eigenvalues are zero" in caplog.text
    assert "k + 2 = 8 eigenpairs" in caplog.text

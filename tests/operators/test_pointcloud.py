"""Point-cloud operators (burago, belkin-niyogi): brute-force agreement, properties, sphere spectra."""

from __future__ import annotations

import math

import numpy as np
import pytest

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import PointCloud, epsilon_net, point_measure, sphere_points
from spmorph.geometry.spheres import sphere_volume, unit_ball_volume


def _brute_force(X, mu, radius, weight):
    """Dense construction from the full distance matrix (the definition, no KD-tree)."""
    D = np.linalg.norm(X[:, None] - X[None], axis=2)
    W = np.where((D < radius) & ~np.eye(len(X), dtype=bool), weight(D) * np.outer(mu, mu), 0.0)
    return np.diag(W.sum(axis=1)) - W


def test_kdtree_graph_equals_brute_force():
    X = sphere_points(300, rng=0)
    mu = point_measure(X, "spherical-voronoi")
    rho, n = 0.35, 2
    op = spmorph.laplacian(PointCloud(X), "burago", rho=rho, measure=mu)
    c = 2 * (n + 2) / (math.pi * rho ** (n + 2))
    np.testing.assert_allclose(
        op.stiffness.toarray(),
        _brute_force(X, mu, rho, lambda D: c + 0 * D),
        rtol=1e-12,
        atol=1e-12 * c * mu.max() ** 2,
    )
    np.testing.assert_allclose(op.mass.diagonal(), mu)
    t, cut = 0.01, 4.0
    op = spmorph.laplacian(PointCloud(X), "belkin-niyogi", t=t, cutoff=cut, measure=mu)
    ref = _brute_force(
        X, mu, cut * math.sqrt(2 * t), lambda D: np.exp(-(D**2) / (4 * t)) / (t * 4 * math.pi * t)
    )
    np.testing.assert_allclose(op.stiffness.toarray(), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    # the geodesic option on the sphere: pairs with 2 arcsin(d/2) < rho
    op = spmorph.laplacian(PointCloud(X), "burago", rho=rho, measure=mu, distance="sphere")
    D = np.linalg.norm(X[:, None] - X[None], axis=2)
    G = 2 * np.arcsin(np.minimum(D / 2, 1))
    assert op.parameters["pairs"] == int(((G < rho).sum() - len(X)) // 2)


@pytest.mark.parametrize("method", ["burago", "belkin-niyogi"])
def test_properties(method):
    rng = np.random.default_rng(1)
    X = sphere_points(800, rng=1)
    op = spmorph.laplacian(PointCloud(X), method)
    L, M = op
    assert abs(L - L.T).max() == 0 and np.abs(L @ np.ones(800)).max() < 1e-10 * abs(L).max()
    assert np.linalg.eigvalsh(L.toarray())[0] > -1e-10 * abs(L).max()
    assert M.nnz == 800 and M.diagonal().min() > 0
    # the local measure sums to the area up to its O(h²) tangent-plane error (1 % low at 800 points)
    assert M.diagonal().sum() == pytest.approx(4 * np.pi, rel=0.02)
    # rigid motions and permutations leave the spectrum unchanged
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    perm = rng.permutation(800)
    moved = spmorph.laplacian(PointCloud(X[perm] @ Q.T + [1.0, 2.0, 3.0]), method, **{
        k: op.parameters[k] for k in (("rho",) if method == "burago" else ("t",))})
    a = spmorph.eigs(op, 10).eigenvalues
    b = spmorph.eigs(moved, 10).eigenvalues
    np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-8)


@pytest.mark.slow
def test_burago_unit_sphere_20000_points_within_5_percent():
    # the target: 20,000 uniform random points, default options (local Voronoi measure,
    # rho ≈ 0.1): the first 15 non-zero eigenvalues within 5 % of 2 (×3), 6 (×5), 12 (×7),
    # and the worst error shrinks with N (measured: 5,000 points beside 20,000)
    exact = shapes.sphere_spectrum(16)[1:]
    worst = {}
    for n in (5000, 20000):
        op = spmorph.laplacian(PointCloud(sphere_points(n, rng=2)), "burago")
        values = spmorph.eigs(op, 16).eigenvalues
        assert abs(values[0]) < 1e-8
        worst[n] = float(np.abs(values[1:] / exact - 1).max())
    assert worst[20000] < 0.05
    assert worst[20000] < 0.75 * worst[5000]


@pytest.mark.slow
def test_uniform_measure_is_much_worse_than_local():
    # why the local measure is the default: area/N ignores the sample's density fluctuations
    X = sphere_points(8000, rng=3)
    exact = shapes.sphere_spectrum(16)[1:]
    err = {}
    for measure in ("uniform", "local"):
        op = spmorph.laplacian(PointCloud(X), "burago", rho=0.14, measure=measure, area=4 * np.pi)
        err[measure] = float(np.abs(spmorph.eigs(op, 16).eigenvalues[1:] / exact - 1).max())
    assert err["local"] < 0.05 < err["uniform"]


@pytest.mark.slow
def test_belkin_niyogi_unit_sphere():
    exact = shapes.sphere_spectrum(16)[1:]
    op = spmorph.laplacian(PointCloud(sphere_points(5000, rng=4)), "belkin-niyogi")
    assert np.abs(spmorph.eigs(op, 16).eigenvalues[1:] / exact - 1).max() < 0.06


@pytest.mark.slow
def test_three_sphere_in_r4():
    # S³ ⊂ R⁴: eigenvalues l(l+2) = 3 (×4), 8 (×9); intrinsic dimension n = 3, ν_3 = 4π/3.
    # Burago's setting: an ε-net (here ε = 0.12 from 40,000 random points, about 5,200 kept) with
    # the uniform measure area/N (there is no 3-D local Voronoi measure here).  Measured with the
    # default rho (≈ 0.3): 2.84-2.93 and 7.4-7.7, i.e. 2-8 % low; raw random points with area/N are
    # 13-18 % low (the measure ignores their density fluctuations).  Checked: the multiplicity
    # pattern (a clear gap after 4, then 9) and a 10 % band.
    Y = sphere_points(40000, 4, rng=0)
    net = epsilon_net(Y, 0.12, method="greedy", rng=0)
    X = Y[net.indices]
    op = spmorph.laplacian(PointCloud(X, dimension=4), "burago", dimension=3, measure="uniform",
                           area=sphere_volume(3))
    lam = spmorph.eigs(op, 14).eigenvalues
    first, second = lam[1:5], lam[5:14]
    assert abs(lam[0]) < 1e-8
    assert (first.max() - first.min()) < 0.2 * (second.min() - first.max())
    np.testing.assert_allclose(first, 3.0, rtol=0.10)
    np.testing.assert_allclose(second, 8.0, rtol=0.10)
    assert unit_ball_volume(3) == pytest.approx(4 * math.pi / 3)


@pytest.mark.slow
def test_on_a_triangle_mesh_uses_vertices_and_mixed_areas():
    # default rho (0.125 here).  On a regular lattice the error depends irregularly on rho / spacing
    # (measured: level 4 with rho 0.2 is 15 % low, level 5 with rho 0.125 within 3 %)
    mesh = shapes.icosphere(5)
    op = spmorph.laplacian(mesh, "burago")
    np.testing.assert_allclose(op.mass.diagonal(), spmorph.geometry.mixed_areas(mesh))
    assert op.parameters["measure"] == "mesh"
    exact = shapes.sphere_spectrum(16)[1:]
    assert np.abs(spmorph.eigs(op, 16).eigenvalues[1:] / exact - 1).max() < 0.05


def test_bad_options():
    cloud = PointCloud(sphere_points(50, rng=0))
    with pytest.raises(errors.OptionError, match="measure"):
        spmorph.laplacian(cloud, "burago", measure="voronoi")
    with pytest.raises(errors.OptionError, match=r"one per point \(50\); got shape \(49,\)"):
        spmorph.laplacian(cloud, "burago", measure=np.ones(49))
    with pytest.raises(errors.OptionError, match="area"):
        spmorph.laplacian(cloud, "burago", measure="uniform")
    with pytest.raises(errors.OptionError, match="rho"):
        spmorph.laplacian(cloud, "burago", rho=-1.0)
    with pytest.raises(errors.OptionError, match="dimension"):
        spmorph.laplacian(cloud, "burago", dimension=0)
    with pytest.raises(errors.OptionError, match="mesh"):
        spmorph.laplacian(cloud, "burago", measure="mesh")
    with pytest.raises(errors.OptionError):
        spmorph.laplacian(cloud, "burago", distance="manhattan")


def test_pair_laplacian_is_the_dense_graph_laplacian():
    # L = D − W with W symmetric from the pairs (a repeated pair adds its weights), canonical CSR
    from spmorph.operators.pointcloud import pair_laplacian

    rng = np.random.default_rng(5)
    i, j = rng.integers(0, 30, 200), rng.integers(0, 30, 200)
    keep = i != j
    i, j, w = i[keep], j[keep], rng.uniform(0.1, 1.0, keep.sum())
    W = np.zeros((30, 30))
    np.add.at(W, (i, j), w)
    np.add.at(W, (j, i), w)
    L = pair_laplacian(i, j, w, 30)
    assert L.has_canonical_format
    np.testing.assert_allclose(L.toarray(), np.diag(W.sum(axis=1)) - W, rtol=1e-14, atol=1e-14)

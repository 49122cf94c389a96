"""Spectra at scale: the PARDISO factorization and the band-by-band solver against the established paths.

References are the dense LAPACK solver, the CHOLMOD (cholespy) shift-invert
path that was the only one before, and closed forms: the periodic grid's
eigenvalues are sums of two cycle eigenvalues ``2 − 2 cos(2πa/m)``; an
icosphere's exact degeneracies (3-, 4- and 5-fold, the icosahedral group's
irreducible representations) come out of the dense solver.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
import spmorph.spectral.solvers as solvers
from spmorph import shapes
from spmorph.errors import OptionError
from spmorph.geometry import PointCloud, TriMesh
from spmorph.spectral import principal_angles
from spmorph.spectral.factorizations import NotPositiveDefiniteError, inertia
from spmorph.spectral.solvers import backward_errors
from torus_grid import torus_grid, torus_grid_spectrum

pardiso = pytest.mark.skipif(not solvers.FACTORIZATION_BACKENDS["pardiso"].available,
                             reason='pypardiso is not installed (pip install "spmorph[pardiso]")')


def _eigenspace_angles(a: spmorph.Spectrum, b: spmorph.Spectrum, rtol: float = 1e-6) -> float:
    """The largest principal angle between matching eigenspaces (groups of equal eigenvalues) of 2 spectra."""
    worst = 0.0
    for group in a.eigenspaces(rtol=rtol):
        idx = np.asarray(group)
        if idx[-1] == a.k - 1:  # the last group may be cut by k differently in the two results
            continue
        angles = principal_angles(a.eigenvectors[:, idx], b.eigenvectors[:, idx], mass=a.mass)
        worst = max(worst, float(angles.max()))
    return worst


# --------------------------------------------------------------------------- PARDISO beside CHOLMOD
@pardiso
@pytest.mark.parametrize("method", ["burago", "belkin-niyogi"])
@pytest.mark.slow  # dense ε-graphs of 3,000 points
def test_pardiso_agrees_with_cholmod_on_point_clouds(method):
    # the point-cloud operators' dense ε-graphs are what PARDISO's supernodal factorization is for
    op = spmorph.laplacian(PointCloud(spmorph.geometry.sphere_points(3000, rng=1)), method)
    ref = spmorph.eigs(op, k=30, factorization="cholespy")
    new = spmorph.eigs(op, k=30, factorization="pardiso")
    assert new.solver.factorization == "pardiso (MKL)"
    np.testing.assert_allclose(new.eigenvalues[1:], ref.eigenvalues[1:], rtol=1e-10)
    assert abs(new.eigenvalues[0]) < 1e-10
    assert _eigenspace_angles(new, ref) < 1e-6
    assert backward_errors(*op, new.eigenvalues, new.eigenvectors).max() < 1e-12
    # the block solver's own backward errors (L φ from its Rayleigh–Ritz step, no second product with L)
    # were trusted and agree with the direct ones in size
    for spec in (ref, new):
        direct = backward_errors(*op, spec.eigenvalues, spec.eigenvectors).max()
        assert spec.solver.solver == "block" and spec.solver.max_backward_error < 1e-13
        assert 0.1 < spec.solver.max_backward_error / direct < 10


@pardiso
def test_pardiso_agrees_with_dense_on_a_degenerate_mesh():
    # icosphere(3): eigenvalues with 3, 4 and 5 exact copies; every copy found, eigenspaces equal the dense
    # ones
    op = spmorph.laplacian(shapes.icosphere(3), mass="barycentric")
    dense = spmorph.eigs(op, k=40, solver="dense")
    spec = spmorph.eigs(op, k=40, factorization="pardiso")
    np.testing.assert_allclose(spec.eigenvalues, dense.eigenvalues, rtol=1e-9, atol=1e-10)
    assert _eigenspace_angles(spec, dense) < 1e-6


@pardiso
def test_pardiso_on_a_disconnected_point_cloud():
    # two separate clouds: two zero eigenvalues, then each cloud's spectrum (solved per component)
    X = spmorph.geometry.sphere_points(1500, rng=2)
    op = spmorph.laplacian(PointCloud(np.concatenate([X, X + [4.0, 0, 0]])), "burago", rho=0.25)
    ref = spmorph.eigs(op, k=20, factorization="cholespy")
    spec = spmorph.eigs(op, k=20, factorization="pardiso")
    assert spec.solver.components == 2
    np.testing.assert_allclose(spec.eigenvalues[:2], 0.0, atol=1e-10)
    np.testing.assert_allclose(spec.eigenvalues[2:], ref.eigenvalues[2:], rtol=1e-10)
    assert _eigenspace_angles(spec, ref) < 1e-6


@pardiso
def test_pardiso_refuses_an_indefinite_matrix_for_cholesky():
    L, M = spmorph.laplacian(shapes.icosphere(2))
    for shift in (3.0, 0.0):  # indefinite, and singular (L's constants)
        with pytest.raises(NotPositiveDefiniteError, match="not positive definite"):
            solvers.factorize(sp.csr_array(L - shift * M), "pardiso")
    solve, label = solvers.factorize(sp.csr_array(L + 1e-3 * M), "pardiso")
    assert label == "pardiso (MKL)"
    b = np.random.default_rng(0).normal(size=(L.shape[0], 3))
    np.testing.assert_allclose((L + 1e-3 * M) @ solve(b), b, atol=1e-9)


@pytest.mark.parametrize("method", ["superlu", pytest.param("pardiso", marks=pardiso)])
def test_inertia_counts_the_eigenvalues_below_a_shift(method):
    # Sylvester: the negative pivots of LDLᵀ(L − τM) are the eigenvalues below τ (dense solver as reference)
    op = spmorph.laplacian(shapes.icosphere(2), mass="barycentric")
    lam = spmorph.eigs(op, k=100, solver="dense").eigenvalues
    L, M = op
    for tau in (0.5 * (lam[0] + lam[1]), 0.5 * (lam[8] + lam[9]), 0.5 * (lam[60] + lam[61])):
        assert inertia(sp.csr_array(L - tau * M), method).negative == int(np.sum(lam < tau))


def test_inertia_refuses_cholesky_only_backends():
    L, M = spmorph.laplacian(shapes.icosphere(1))
    with pytest.raises(OptionError, match="no symmetric indefinite mode"):
        inertia(sp.csr_array(L - M), "cholespy")


def _sparse_cases():
    """Random sparse CSR matrices: symmetric; with an empty row and column; unsorted, with duplicates."""
    rng = np.random.default_rng(4)
    A = sp.random_array((60, 60), density=0.1, rng=rng, format="csr")
    yield sp.csr_array(A + A.T - 2.0 * sp.eye_array(60))
    B = sp.lil_array(A.copy())
    B[7, :] = 0.0
    B[:, 7] = 0.0
    yield sp.csr_array(B)
    rows, cols, values = rng.integers(0, 40, 300), rng.integers(0, 40, 300), rng.uniform(0.5, 1.5, 300)
    by_row = np.argsort(rows, kind="stable")  # rows grouped, columns unsorted and repeated within each
    indptr = np.r_[0, np.cumsum(np.bincount(rows, minlength=40))]
    D = sp.csr_array((values[by_row], cols[by_row], indptr), shape=(40, 40))
    assert not D.has_canonical_format
    yield D


def test_upper_triangle_is_the_dense_triu():
    from spmorph.spectral.factorizations import _upper_triangle

    for A in _sparse_cases():
        np.testing.assert_array_equal(_upper_triangle(A).toarray(), np.triu(A.toarray()))


def test_norm1_is_the_largest_absolute_column_sum():
    from spmorph.spectral.solvers import _norm1

    for A in _sparse_cases():
        dense = np.abs(A.toarray()).sum(axis=0).max()
        assert _norm1(A) == pytest.approx(dense, rel=1e-14)
        assert _norm1(sp.csc_array(A)) == pytest.approx(dense, rel=1e-14)
    assert _norm1(sp.csr_array((5, 5))) == 0.0


# --------------------------------------------------------------------------- the band-by-band solver
@pytest.fixture
def small_bands(monkeypatch):
    """Bands of 20 pairs, so that small problems cross many band boundaries."""
    monkeypatch.setattr(solvers, "BAND", 20)


@pytest.mark.parametrize("k", [40, 100, pytest.param(250, marks=pytest.mark.slow)])  # 250: slow, 250 pairs
def test_bands_find_every_copy_on_an_icosphere(small_bands, k):
    op = spmorph.laplacian(shapes.icosphere(3), mass="barycentric")
    dense = spmorph.eigs(op, k=k, solver="dense")
    spec = spmorph.eigs(op, k=k, solver="bands")
    assert spec.solver.solver == "bands" and spec.solver.bands >= k // 20
    np.testing.assert_allclose(spec.eigenvalues, dense.eigenvalues, rtol=1e-9, atol=1e-10)
    # no pair twice: the eigenvectors are M-orthonormal, and each eigenspace is the dense one
    gram = spec.eigenvectors.T @ (op.mass @ spec.eigenvectors)
    np.testing.assert_allclose(gram, np.eye(k), atol=1e-8)
    assert _eigenspace_angles(spec, dense) < 1e-6
    assert spec.solver.max_backward_error < 1e-10


@pytest.mark.parametrize("factorization", ["superlu", pytest.param("pardiso", marks=pardiso)])
def test_bands_recover_clusters_larger_than_the_block(small_bands, factorization):
    # the periodic grid has eigenvalues of 8 exact copies, more than a block of 6 finds: the inertia count
    # at a band's shift reveals the missed ones and the complement search finds them (exact values)
    spec = spmorph.eigs(torus_grid(30), k=120, solver="bands", factorization=factorization)
    np.testing.assert_allclose(spec.eigenvalues, torus_grid_spectrum(30, 120), atol=1e-12)
    np.testing.assert_allclose(spec.eigenvectors.T @ spec.eigenvectors, np.eye(120), atol=1e-8)


@pytest.mark.slow  # eight icospheres: 5,136 vertices, 120 pairs
def test_bands_on_a_mesh_with_eight_components(small_bands):
    # eight unit icospheres: every eigenvalue of one sphere eight times (each component solved band by band,
    # 113 pairs of each 642-vertex component, across bands of 20); nothing missed, nothing twice
    a = shapes.icosphere(3)
    V = np.concatenate([a.vertices + [3.0 * i, 0, 0] for i in range(8)])
    F = np.concatenate([a.faces + i * a.n_vertices for i in range(8)])
    op = spmorph.laplacian(TriMesh(V, F), mass="barycentric")
    one = spmorph.eigs(spmorph.laplacian(a, mass="barycentric"), k=20, solver="dense").eigenvalues
    spec = spmorph.eigs(op, k=120, solver="bands")
    assert spec.solver.components == 8 and spec.solver.solver == "bands"
    np.testing.assert_allclose(spec.eigenvalues, np.repeat(one, 8)[:120], rtol=1e-9, atol=1e-10)
    gram = spec.eigenvectors.T @ (op.mass @ spec.eigenvectors)
    np.testing.assert_allclose(gram, np.eye(120), atol=1e-8)


def _bumpy_sphere() -> TriMesh:
    """icosphere(3) with random radii: no symmetry, so no degenerate eigenvalues, and uneven triangles."""
    a = shapes.icosphere(3)
    r = 1.0 + 0.1 * np.random.default_rng(3).uniform(-1, 1, a.n_vertices)
    return TriMesh(a.vertices * r[:, None], a.faces)


def _bands_beside_block(op: spmorph.LaplaceOperator, k: int) -> tuple[spmorph.Spectrum, spmorph.Spectrum]:
    """The band and the single-shift block solvers' k pairs, after the checks every comparison makes."""
    block = spmorph.eigs(op, k=k, solver="block")
    bands = spmorph.eigs(op, k=k, solver="bands")
    assert bands.solver.solver == "bands" and bands.solver.bands >= 3  # several band boundaries are crossed
    np.testing.assert_allclose(bands.eigenvalues, block.eigenvalues, rtol=1e-9, atol=1e-10)
    assert _eigenspace_angles(bands, block) < 1e-6
    assert backward_errors(*op, bands.eigenvalues, bands.eigenvectors).max() <= 1e-10
    return bands, block


def test_bands_agree_with_the_single_shift_path_on_a_mesh(small_bands):
    _bands_beside_block(spmorph.laplacian(_bumpy_sphere(), mass="barycentric"), 120)


@pytest.mark.parametrize("method", ["burago", "belkin-niyogi"])
@pytest.mark.slow  # dense ε-graphs of 1,500 points, 100 pairs twice
def test_bands_agree_with_the_single_shift_path_on_a_point_cloud(small_bands, method):
    op = spmorph.laplacian(PointCloud(spmorph.geometry.sphere_points(1500, rng=4)), method)
    bands, _ = _bands_beside_block(op, 100)
    assert abs(bands.eigenvalues[0]) < 1e-10  # the constant, once


def test_bands_keep_icosphere_multiplicities_across_band_boundaries(small_bands):
    # icosahedral symmetry: eigenvalues come in 1, 3, 4 and 5 copies (the group's irreducible
    # representations); with bands of 20 many groups straddle a planned boundary, and each must come out
    # whole, exactly once
    op = spmorph.laplacian(shapes.icosphere(3), mass="barycentric")
    dense = spmorph.eigs(op, k=150, solver="dense")
    spec = spmorph.eigs(op, k=150, solver="bands")
    ref = [len(g) for g in dense.eigenspaces(rtol=1e-6)]
    got = [len(g) for g in spec.eigenspaces(rtol=1e-6)]
    assert set(ref[:-1]) >= {3, 4, 5}  # the reference has the degeneracies the test is about
    assert got[:-1] == ref[:-1]  # the last group may be cut by k
    assert spec.solver.bands >= 5


@pytest.mark.slow  # a 1,600-point ε-graph, 80 pairs twice
def test_bands_on_a_disconnected_point_cloud(small_bands):
    # two separate clouds, solved one component at a time, each band by band: two zero eigenvalues, no pair
    # twice
    X = spmorph.geometry.sphere_points(800, rng=5)
    op = spmorph.laplacian(PointCloud(np.concatenate([X, X + [4.0, 0, 0]])), "burago", rho=0.3)
    block = spmorph.eigs(op, k=80, solver="block")
    spec = spmorph.eigs(op, k=80, solver="bands")
    assert spec.solver.components == 2 and spec.solver.solver == "bands"
    np.testing.assert_allclose(spec.eigenvalues[:2], 0.0, atol=1e-10)
    np.testing.assert_allclose(spec.eigenvalues[2:], block.eigenvalues[2:], rtol=1e-9)
    gram = spec.eigenvectors.T @ (op.mass @ spec.eigenvectors)
    np.testing.assert_allclose(gram, np.eye(80), atol=1e-8)


def test_auto_falls_back_to_cholmod_without_pypardiso(monkeypatch):
    # where pypardiso is not installed, auto is CHOLMOD (cholespy) and the band solver's inertia is SuperLU's
    import dataclasses

    from spmorph.spectral import factorizations

    absent = dataclasses.replace(factorizations.FACTORIZATION_BACKENDS["pardiso"],
                                 module="spmorph_no_such_module")
    monkeypatch.setitem(factorizations.FACTORIZATION_BACKENDS, "pardiso", absent)
    assert factorizations.resolve("auto").name == "cholespy"
    op = spmorph.laplacian(shapes.icosphere(3), mass="barycentric")
    spec = spmorph.eigs(op, k=60, solver="bands")
    assert spec.solver.factorization == "cholmod (cholespy)"
    dense = spmorph.eigs(op, k=60, solver="dense")
    np.testing.assert_allclose(spec.eigenvalues, dense.eigenvalues, rtol=1e-9, atol=1e-10)
    with pytest.raises(spmorph.errors.MissingDependencyError, match=r"spmorph\[pardiso\]"):
        spmorph.eigs(op, k=10, factorization="pardiso")


@pardiso
@pytest.mark.slow  # a subprocess: a fresh interpreter loading MKL
def test_pardiso_runs_on_the_blas_threads_asked_for():
    # threadpoolctl limits only libraries already loaded: eigs must load MKL before it sets blas_threads,
    # or PARDISO would run on every core beside the other processes (checked in a fresh interpreter)
    import subprocess
    import sys

    code = """
import spmorph, spmorph.spectral.factorizations as f
seen = []
build = f._pardiso_ldl
def spy(A):
    import pypardiso
    seen.append(pypardiso.scipy_aliases.pypardiso_solver.libmkl.MKL_Get_Max_Threads())
    return build(A)
f._pardiso_ldl = spy
f.FACTORIZATION_BACKENDS["pardiso"] = f.FactorizationBackend(**{**vars(f.FACTORIZATION_BACKENDS["pardiso"]),
    "build": lambda A: spy(A).solve, "indefinite": spy})
spmorph.eigs(spmorph.laplacian(spmorph.shapes.icosphere(4)), k=5, blas_threads=1)
print(seen)
"""
    env = {k: v for k, v in __import__("os").environ.items() if not k.endswith("_NUM_THREADS")}
    env["MKL_NUM_THREADS"] = "2"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[1]"


def test_auto_takes_bands_for_many_pairs():
    assert solvers._chosen("auto", 100_000, solvers.BANDS_FROM) == "bands"
    assert solvers._chosen("auto", 100_000, solvers.BANDS_FROM - 1) == "block"


def test_bands_respect_the_time_limit():
    op = spmorph.laplacian(shapes.icosphere(5), mass="barycentric")
    with pytest.raises(spmorph.errors.TimeLimitError):
        spmorph.eigs(op, k=300, solver="bands", time_limit=0.05)

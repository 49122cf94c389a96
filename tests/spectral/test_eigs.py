"""Eigensolvers: convergence to analytic spectra, orthonormality, robustness, files."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import TriMesh
from spmorph.spectral import Spectrum, group_eigenvalues
from torus_grid import torus_grid, torus_grid_spectrum


@pytest.fixture(scope="module")
def sphere_spectra():
    """Mixed-mass cotan spectra (k = 50) of icospheres of levels 2..5."""
    return {level: spmorph.eigs(spmorph.laplacian(shapes.icosphere(level)), k=50) for level in (2, 3, 4, 5)}


@pytest.mark.slow
def test_sphere_eigenvalues_converge_at_second_order(sphere_spectra):
    exact = shapes.sphere_spectrum(50)  # l(l+1), multiplicity 2l+1
    errs = [np.max(np.abs(s.eigenvalues[1:] - exact[1:]) / exact[1:]) for s in sphere_spectra.values()]
    # each level halves h: second order means the error ratio tends to 4 (observed 3.6-4.0)
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all(ratios[1:] > 3.5), (errs, ratios)
    assert errs[-1] < 6e-3
    assert abs(sphere_spectra[5].eigenvalues[0]) < 1e-9


def test_sphere_multiplicities(sphere_spectra):
    # the 49 nonzero eigenvalues: l = 1..6 (3, 5, ..., 13) and the first of l = 7
    spec = sphere_spectra[5]
    sizes = [len(g) for g in spec.eigenspaces(rtol=5e-3)]
    assert sizes == [1, 3, 5, 7, 9, 11, 13, 1]


def test_m_orthonormal_and_residuals(sphere_spectra):
    spec = sphere_spectra[4]
    phi, M = spec.eigenvectors, spec.mass
    np.testing.assert_allclose(phi.T @ (M @ phi), np.eye(50), atol=1e-10)
    assert spec.solver.max_backward_error < 1e-12
    assert spec.solver.solver == "block"  # the default above the dense limit
    # the constant mode is 1/sqrt(area)
    np.testing.assert_allclose(np.abs(phi[:, 0]), 1 / np.sqrt(spec.total_mass), rtol=1e-8)


SPARSE_SOLVERS = pytest.mark.parametrize("solver", ["block", "arpack"])


@SPARSE_SOLVERS
def test_signs_are_deterministic(solver):
    op = spmorph.laplacian(shapes.icosphere(3))
    a, b = spmorph.eigs(op, k=12, solver=solver, rng=1), spmorph.eigs(op, k=12, solver=solver, rng=7)
    for phi in (a.eigenvectors, b.eigenvectors):
        assert np.all(phi[np.argmax(np.abs(phi), axis=0), np.arange(12)] > 0)
    # non-degenerate eigenvectors are then identical whatever the start vector
    np.testing.assert_allclose(a.eigenvectors[:, 0], b.eigenvectors[:, 0], atol=1e-10)


@SPARSE_SOLVERS
def test_sparse_dense_and_factorizations_agree(solver):
    op = spmorph.laplacian(shapes.harmonic_sphere({(2, 1): 0.2}, level=3), mass="fem")
    dense = spmorph.eigs(op, k=30, solver="dense").eigenvalues
    lam = spmorph.eigs(op, k=30, solver=solver, factorization="superlu")
    np.testing.assert_allclose(lam.eigenvalues[1:], dense[1:], rtol=1e-9)
    assert "superlu" in lam.solver.factorization


@pytest.mark.parametrize(("factorization", "module"),
                         [("cholespy", "cholespy"), ("scikit-sparse", "sksparse.cholmod")])
def test_cholmod_backends_agree_with_dense(factorization, module):
    pytest.importorskip(module, reason=f"{factorization} is not installed (optional CHOLMOD backend)")
    op = spmorph.laplacian(shapes.harmonic_sphere({(2, 1): 0.2}, level=3), mass="fem")
    dense = spmorph.eigs(op, k=30, solver="dense").eigenvalues
    spec = spmorph.eigs(op, k=30, solver="arpack", factorization=factorization)
    np.testing.assert_allclose(spec.eigenvalues[1:], dense[1:], rtol=1e-9)
    assert spec.solver.factorization == f"cholmod ({factorization})"


@SPARSE_SOLVERS
def test_several_components_give_several_zero_eigenvalues(solver):
    a = shapes.icosphere(3)
    V = np.concatenate([a.vertices, a.vertices + [3.0, 0, 0]])
    F = np.concatenate([a.faces, a.faces + a.n_vertices])
    spec = spmorph.eigs(spmorph.laplacian(TriMesh(V, F)), k=8, solver=solver)
    # two unit spheres: 0 twice, then 2 (six times: three per sphere)
    np.testing.assert_allclose(spec.eigenvalues[:2], 0.0, atol=1e-9)
    assert [len(g) for g in spec.eigenspaces(rtol=1e-2)] == [2, 6]


def test_neumann_square_spectrum():
    exact = shapes.square_neumann_spectrum(10)  # pi^2 (m^2 + n^2)
    errs = []
    for n in (8, 16, 32):
        lam = spmorph.eigs(spmorph.laplacian(shapes.unit_square(n)), k=10).eigenvalues
        errs.append(np.max(np.abs(lam[1:] - exact[1:]) / exact[1:]))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all(ratios > 3.5) and errs[-1] < 1e-2, (errs, ratios)


def test_dirichlet_square_spectrum():
    exact = shapes.square_dirichlet_spectrum(10)  # pi^2 (m^2 + n^2), m, n >= 1
    errs = []
    for n in (8, 16, 32):
        op = spmorph.laplacian(shapes.unit_square(n), boundary="dirichlet")
        spec = spmorph.eigs(op, k=10)
        assert np.all(spec.eigenvectors[op.dirichlet] == 0)
        errs.append(np.max(np.abs(spec.eigenvalues - exact) / exact))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all(ratios > 3.5) and errs[-1] < 2e-2, (errs, ratios)


@SPARSE_SOLVERS
def test_missed_degenerate_copies_are_recovered(solver):
    # single-vector Lanczos drops copies of exactly degenerate eigenvalues on icospheres (the
    # icosahedral group has 3-, 4- and 5-fold ones); the deflated check after ARPACK, and a block
    # of 6 vectors, must both return the dense solver's spectrum
    op = spmorph.laplacian(shapes.icosphere(3), mass="barycentric")
    dense = spmorph.eigs(op, k=40, solver="dense").eigenvalues
    lam = spmorph.eigs(op, k=40, solver=solver).eigenvalues
    np.testing.assert_allclose(lam, dense, rtol=1e-9, atol=1e-10)


@SPARSE_SOLVERS
def test_clusters_larger_than_the_block_are_recovered(solver):
    # the periodic grid's eigenvalue μ_1 + μ_2 has 8 exact copies ((±1, ±2) and (±2, ±1)), more than the
    # block of 6 can hold: the deflated check must find the others (exact values: sums of cycle eigenvalues)
    op = torus_grid(30)
    spec = spmorph.eigs(op, k=21, solver=solver)
    np.testing.assert_allclose(spec.eigenvalues, torus_grid_spectrum(30, 21), atol=1e-12)
    assert spec.solver.deflation_rounds >= 1
    np.testing.assert_allclose(spec.eigenvectors.T @ spec.eigenvectors, np.eye(21), atol=1e-9)


@pytest.mark.parametrize("k", range(1, 15))
def test_block_solver_converges_for_every_k(k):
    # the thick restart must keep a multiple of the block: with 8 kept vectors (k = 2 before) it never
    # converged
    op = spmorph.laplacian(shapes.icosphere(3))
    dense = spmorph.eigs(op, k=k, solver="dense").eigenvalues
    spec = spmorph.eigs(op, k=k, solver="block", fallback=False)
    np.testing.assert_allclose(spec.eigenvalues, dense, rtol=1e-9, atol=1e-10)
    assert spec.solver.solver == "block" and spec.solver.restarts < 30


@SPARSE_SOLVERS
def test_convergence_failure_says_what_converged(solver):
    op = spmorph.laplacian(shapes.icosphere(4))
    with pytest.raises(errors.ConvergenceError, match=r"converged on \d+ of 30") as exc:
        spmorph.eigs(op, k=30, solver=solver, maxiter=1)
    assert isinstance(exc.value, RuntimeError) and exc.value.converged < 30


def test_bad_k_is_an_error():
    op = spmorph.laplacian(shapes.icosphere(1))
    with pytest.raises(errors.OptionError, match="1 <= k < n = 42"):
        spmorph.eigs(op, k=42)
    with pytest.raises(errors.OptionError, match="'arpack'"):
        spmorph.eigs(op, k=3, solver="lanczos")


def test_save_and_load_round_trip(tmp_path, sphere_spectra):
    spec = sphere_spectra[2]
    path = spec.save(tmp_path / "sphere")
    assert path.name == "sphere.npz"
    back = Spectrum.load(path)
    np.testing.assert_array_equal(back.eigenvalues, spec.eigenvalues)
    np.testing.assert_array_equal(back.eigenvectors, spec.eigenvectors)
    assert (back.mass != spec.mass).nnz == 0
    assert back.operator == "cotan" and back.parameters["mass"] == "mixed"
    assert back.solver == spec.solver
    (tmp_path / "junk.npz").write_bytes(b"not a zip file")
    with pytest.raises(errors.FormatError, match="junk.npz"):
        Spectrum.load(tmp_path / "junk.npz")


def test_normalization_makes_scaled_spheres_agree():
    small = spmorph.eigs(spmorph.laplacian(shapes.icosphere(3)), k=10)
    big = spmorph.eigs(spmorph.laplacian(shapes.icosphere(3, radius=3.0)), k=10)
    np.testing.assert_allclose(big.normalized("area")[1:], small.normalized("area")[1:], rtol=1e-10)
    # on the unit sphere, area-normalized eigenvalues approach 4π l(l+1)
    np.testing.assert_allclose(small.normalized("area")[1], 4 * np.pi * 2, rtol=2e-2)
    np.testing.assert_allclose(small.normalized("first")[1:4], 1.0, rtol=1e-8)
    # Kirchhoff: 1ᵀM1 is the vertex count
    kir = spmorph.eigs(spmorph.laplacian(shapes.icosphere(2), "kirchhoff"), k=5)
    np.testing.assert_allclose(kir.normalized("mass"), kir.eigenvalues * 162)


def test_manifold_harmonics_reconstruct_coordinates():
    mesh = shapes.icosphere(3)
    spec = spmorph.eigs(spmorph.laplacian(mesh), k=20)
    X = np.asarray(mesh.vertices)
    coeff = spec.coefficients(X)
    # on the sphere x, y, z lie in the l = 1 eigenspace: modes 1..3 reconstruct them
    np.testing.assert_allclose(spec.reconstruct(coeff, 4), X, atol=2e-2)
    assert np.linalg.norm(coeff[4:]) < 1e-2 * np.linalg.norm(coeff[1:4])
    # all modes of a signal spanned by them come back exactly
    signal = spec.eigenvectors @ np.arange(20.0)
    np.testing.assert_allclose(spec.filter(signal, 20), signal, atol=1e-10)


def test_group_eigenvalues_tolerance():
    lam = np.array([0.0, 1e-12, 2.0, 2.0 * (1 + 1e-4), 2.1, 6.0])
    assert [g.tolist() for g in group_eigenvalues(lam, rtol=1e-3)] == [[0, 1], [2, 3], [4], [5]]
    assert [g.tolist() for g in group_eigenvalues(lam, rtol=1e-1)] == [[0, 1], [2, 3, 4], [5]]


def test_block_orthonormalization_replaces_dependent_directions():
    from spmorph.spectral._block import _cholesky_rows, _Mass, _morth

    rng = np.random.default_rng(0)
    n = 200
    M = sp.diags_array(rng.uniform(0.5, 2.0, n)).tocsr()
    mass = _Mass(M)
    basis = _cholesky_rows(rng.standard_normal((5, n)), mass)
    W = rng.standard_normal((4, n))
    W -= (W @ (M @ basis.T)) @ basis
    W[3] = W[0] + 2 * W[1]  # a dependent row: the Krylov space gave nothing new there
    Q, R = _morth(W, mass, rng, basis, 1e-13 * np.abs(W).max())
    np.testing.assert_allclose(Q @ (M @ Q.T), np.eye(4), atol=1e-12)  # all four orthonormal
    np.testing.assert_allclose(Q @ (M @ basis.T), 0.0, atol=1e-12)  # and orthogonal to the basis
    np.testing.assert_allclose(R.T @ Q, W, atol=1e-10)  # the Lanczos relation W = Rᵀ Q still holds


def test_operators_without_a_stiffness_matrix_have_no_spectrum():
    op = spmorph.laplacian(shapes.icosphere(2), "mayer")  # weights not symmetric: apply() only
    with pytest.raises(errors.OptionError, match="eigs needs a LaplaceOperator.*'mayer'"):
        spmorph.eigs(op, k=5)


@pytest.mark.slow
def test_lobpcg_with_amg_agrees_with_dense():
    pytest.importorskip("pyamg", reason="the amg extra (pyamg) is not installed")
    op = spmorph.laplacian(shapes.harmonic_sphere({(2, 1): 0.2}, level=3))
    dense = spmorph.eigs(op, k=12, solver="dense").eigenvalues
    spec = spmorph.eigs(op, k=12, solver="lobpcg")
    # LOBPCG is accurate to a backward error of ~1e-10 (LOBPCG_BACKWARD_ERROR accepts 1e-7), not to round-off
    np.testing.assert_allclose(spec.eigenvalues, dense, rtol=1e-6, atol=1e-8)
    assert spec.solver.solver == "lobpcg" and spec.solver.max_backward_error < 1e-7


def test_failed_factorization_falls_back_to_a_lower_shift():
    # a stiffness with a slightly negative direction (as round-off can leave one): L - σM is not
    # definite at the default shift, CHOLMOD refuses it, and the shift 100x further down works
    base = spmorph.laplacian(shapes.icosphere(3))
    mean_ratio = float(np.mean(base.stiffness.diagonal() / base.mass.diagonal()))
    L = base.stiffness - 1e-3 * mean_ratio * 1e-1 * base.mass
    op = spmorph.LaplaceOperator(L, base.mass, "shifted cotan")
    spec = spmorph.eigs(op, k=10)
    dense = spmorph.eigs(op, k=10, solver="dense").eigenvalues
    np.testing.assert_allclose(spec.eigenvalues, dense, rtol=1e-8, atol=1e-9)
    assert any("factorization" in f for f in spec.solver.fallbacks)
    with pytest.raises(errors.ConvergenceError, match="not positive definite"):
        spmorph.eigs(op, k=10, solver="block")  # a named solver: no fallback


def test_every_fallback_is_reported_when_all_fail():
    pytest.importorskip("pyamg", reason="the amg extra (pyamg) is not installed")
    op = spmorph.laplacian(shapes.icosphere(4))
    with pytest.raises(errors.ConvergenceError, match=r"tried: block .*; arpack .*; lobpcg") as exc:
        spmorph.eigs(op, k=30, maxiter=1)
    assert exc.value.converged < 30


def test_time_limit():
    op = spmorph.laplacian(shapes.icosphere(5))
    with pytest.raises(errors.TimeLimitError, match="time_limit=0.001 s") as exc:
        spmorph.eigs(op, k=30, time_limit=1e-3)
    assert isinstance(exc.value, errors.ConvergenceError) and "\n" not in str(exc.value)

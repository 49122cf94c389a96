"""eigs is never wrong and never unbounded: shifts, components, time and memory limits, trusted results."""

from __future__ import annotations

import logging
import re
import time

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import TriMesh
from spmorph.spectral import solvers
from spmorph.spectral.factorizations import NotPositiveDefiniteError, resolve
from spmorph.spectral.solvers import SOLVER_BACKENDS, SolverBackend, factorize


def _dense_reference(op: spmorph.LaplaceOperator, k: int) -> np.ndarray:
    """The k smallest eigenvalues by LAPACK on the whole matrices (no component splitting)."""
    L, M, _ = op.restricted()
    return sla.eigh(L.toarray(), M.toarray(), eigvals_only=True, subset_by_index=(0, k - 1))


# --------------------------------------------------------------------------- shifts
@pytest.mark.parametrize("sigma", [0.0, 1e-300, -1e-300, 3.0, 100.0])
def test_a_shift_not_below_the_spectrum_is_refused(sigma):
    # a Neumann operator has λ = 0: shift-invert at or above it would return the eigenvalues nearest σ
    # (before: [0, 2794, 2825, ...] at σ = 0, the l = 2 group "smallest" at σ = 3)
    op = spmorph.laplacian(shapes.icosphere(4))
    with pytest.raises(errors.OptionError, match="not safely below the smallest eigenvalue") as exc:
        spmorph.eigs(op, k=6, sigma=sigma)
    assert "pass sigma <=" in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("sigma", [float("nan"), float("inf"), -float("inf"), "0", None])
def test_a_shift_must_be_a_finite_number(sigma):
    op = spmorph.laplacian(shapes.icosphere(2))
    if sigma is None:
        assert spmorph.eigs(op, k=3, sigma=sigma).k == 3
        return
    with pytest.raises(errors.OptionError, match="sigma must be a finite number"):
        spmorph.eigs(op, k=3, sigma=sigma)


def test_a_negative_shift_gives_the_smallest_eigenvalues():
    op = spmorph.laplacian(shapes.icosphere(3))
    reference = spmorph.eigs(op, k=12, solver="dense").eigenvalues
    for sigma in (-1e-3, -0.5):
        spec = spmorph.eigs(op, k=12, sigma=sigma)
        np.testing.assert_allclose(spec.eigenvalues, reference, rtol=1e-9, atol=1e-10)
        assert spec.solver.sigma == sigma


@pytest.mark.slow
@pytest.mark.parametrize("solver", ["block", "arpack"])
def test_a_dirichlet_operator_takes_a_positive_shift_below_its_first_eigenvalue(solver):
    # the Dirichlet problem's eigenvalues are all > 0 (about 2π² first): σ = 0 and σ = λ₁/2 are below
    # them, so L − σM is positive definite and they are used; σ = 1.5 λ₁ is not below λ₁ and is refused
    op = spmorph.laplacian(shapes.unit_square(40), boundary="dirichlet")
    reference = spmorph.eigs(op, k=8, solver="dense").eigenvalues
    for sigma in (0.0, 0.5 * reference[0]):
        spec = spmorph.eigs(op, k=8, solver=solver, sigma=sigma)
        np.testing.assert_allclose(spec.eigenvalues, reference, rtol=1e-9)
        assert spec.solver.sigma == sigma
    with pytest.raises(errors.OptionError, match="not safely below"):
        spmorph.eigs(op, k=8, solver=solver, sigma=1.5 * reference[0])


def test_fallback_shifts_only_move_down():
    # the shift fallback must lower the shift (a positive σ was moved 100x up before)
    op = spmorph.laplacian(shapes.unit_square(40), boundary="dirichlet")
    L, M, _ = op.restricted()
    for sigma in (None, -1e-3, 0.0, 5.0):
        problem = solvers._Problem(L, M, 8, 1e-12, None, np.random.default_rng(0), solvers._Clock(None), True,
                                   sigma, solvers._factorization_chain("auto", True))
        shifts = sorted({s for _, s in solvers._Factors(problem).plan}, reverse=True)
        assert len(shifts) == 2 and shifts[1] < min(shifts[0], 0.0), shifts
        assert shifts[0] == (-solvers.DEFAULT_SHIFT * problem.scale if sigma is None else sigma)


@pytest.mark.parametrize("method", ["cholespy", "superlu"])
def test_factorizations_refuse_matrices_that_are_not_positive_definite(method):
    # SuperLU needs no definiteness, so its pivots are checked: by Sylvester's law of inertia a negative
    # pivot means an eigenvalue below the shift
    L, M = spmorph.laplacian(shapes.icosphere(3))
    with pytest.raises(NotPositiveDefiniteError, match="not positive|positive definite") as exc:
        factorize(sp.csr_array(L - 3.0 * M), method)
    assert isinstance(exc.value, ValueError) and isinstance(exc.value, errors.SpmorphError)
    solve, name = factorize(sp.csr_array(L + 1e-2 * M), method)
    b = np.arange(L.shape[0], dtype=float)
    np.testing.assert_allclose((L + 1e-2 * M) @ solve(b), b, rtol=1e-9, atol=1e-9)


# --------------------------------------------------------------------------- components
def _sphere_with_debris(n_debris: int, size: float = 0.01, level: int = 3) -> TriMesh:
    """A unit icosphere and ``n_debris`` separate small triangles beside it (a scan's debris)."""
    sphere = shapes.icosphere(level)
    rng = np.random.default_rng(5)
    corners = rng.uniform(2, 3, (n_debris, 1, 3)) + size * np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.3]])
    V = np.concatenate([sphere.vertices, corners.reshape(-1, 3)])
    F = np.concatenate([sphere.faces, sphere.n_vertices + np.arange(3 * n_debris).reshape(-1, 3)])
    return TriMesh(V, F)


@pytest.mark.slow
def test_thousands_of_debris_components_are_solved_per_component(caplog):
    # Shape-DNA and symmetry ask for k + n_components pairs: 2,011 here, which ran for minutes before
    mesh = _sphere_with_debris(2000)
    op = spmorph.laplacian(mesh)
    caplog.set_level(logging.INFO, logger="spmorph.spectral.solvers")
    start = time.perf_counter()
    spec = spmorph.eigs(op, k=10 + mesh.n_components)
    took = time.perf_counter() - start
    # the problem is block diagonal: 2,001 zeros (one per component), then the sphere's own spectrum
    # (the tiny triangles' non-zero eigenvalues are ~1e5, far above)
    alone = spmorph.eigs(spmorph.laplacian(shapes.icosphere(3)), k=11).eigenvalues
    np.testing.assert_allclose(spec.eigenvalues[: mesh.n_components], 0.0, atol=1e-9)
    np.testing.assert_allclose(spec.eigenvalues[mesh.n_components :], alone[1:], rtol=1e-9)
    assert spec.solver.components == 2001 and spec.solver.solver == "block"
    assert spec.solver.max_backward_error < 1e-12
    np.testing.assert_allclose(spec.eigenvectors.T @ (op.mass @ spec.eigenvectors), np.eye(spec.k), atol=1e-9)
    assert "2001 connected components, so its first 2001 eigenvalues are zero" in caplog.text
    assert "of the k = 2011 pairs asked for, 10 are non-zero" in caplog.text
    assert took < 60, took  # seconds on a loaded two-core machine (under 2 s idle); minutes before


@pytest.mark.parametrize("solver", ["auto", "block", "arpack", "dense"])
def test_components_whose_spectra_interleave_match_lapack_on_the_whole(solver):
    # triangles of edge 1-2 have eigenvalues among the sphere's, and one Dirichlet grid has no zero
    # eigenvalue at all: the merge of per-component solves must give the k smallest of the union
    sphere, grid = shapes.icosphere(3), spmorph.laplacian(shapes.unit_square(12), boundary="dirichlet")
    debris = spmorph.laplacian(_sphere_with_debris(30, size=1.5, level=0))
    Lg, Mg, _ = grid.restricted()
    L = sp.block_diag([spmorph.laplacian(sphere).stiffness, debris.stiffness, Lg], format="csr")
    M = sp.block_diag([spmorph.laplacian(sphere).mass, debris.mass, Mg], format="csr")
    op = spmorph.LaplaceOperator(L, M, "union")
    k = 60
    spec = spmorph.eigs(op, k=k, solver=solver)
    np.testing.assert_allclose(spec.eigenvalues, _dense_reference(op, k), rtol=1e-9, atol=1e-9)
    assert spec.solver.components == 1 + 31 + 1
    np.testing.assert_allclose(spec.eigenvectors.T @ (M @ spec.eigenvectors), np.eye(k), atol=1e-9)


def test_too_many_pairs_for_the_memory_limit_is_refused_with_the_fix(monkeypatch):
    mesh = _sphere_with_debris(2000)
    op = spmorph.laplacian(mesh)
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(2 * 10**6))
    with pytest.raises(errors.ResourceLimitError, match="2,001 connected components") as exc:
        spmorph.eigs(op, k=10 + mesh.n_components)
    assert "component_labels" in str(exc.value) and "spmorph.geometry.clean" in str(exc.value)


def test_the_dense_solver_guards_its_memory(monkeypatch):
    op = spmorph.laplacian(shapes.icosphere(3))  # 642 unknowns: two 642 x 642 matrices are 6.6 MB
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(6 * 10**6))
    with pytest.raises(errors.ResourceLimitError, match="dense eigensolver's matrices"):
        spmorph.eigs(op, k=330)  # k > n/2: auto picks the dense solver; the 330 vectors fit


# --------------------------------------------------------------------------- time
def test_a_factorization_that_cannot_finish_in_time_is_not_started():
    # CHOLMOD holds the GIL and cannot be interrupted (before: a 0.5 s limit took 17 s at 655k vertices);
    # a probe factorization of 4,096 unknowns predicts the 40,962-vertex one (~0.35 s idle) does not fit
    op = spmorph.laplacian(shapes.icosphere(6))
    start = time.perf_counter()
    with pytest.raises(errors.TimeLimitError, match=r"time_limit=0.08 s") as exc:
        spmorph.eigs(op, k=20, time_limit=0.08)
    took = time.perf_counter() - start
    assert "\n" not in str(exc.value)
    assert took < 5.0, took  # the whole solve takes 2-3 s idle, 5-20 s on this loaded machine


@pytest.mark.parametrize("sigma", [None, 0.0])
def test_a_refused_factorization_ends_the_call(monkeypatch, sigma):
    # a TimeLimitError is a RuntimeError too: it must not count as a failed factorization (no SuperLU,
    # no lower shift after it) nor as a shift that is not below the spectrum
    monkeypatch.setattr(solvers, "_estimate", lambda A, build, growth: (1e3, "a test's estimate"))
    op = spmorph.laplacian(shapes.unit_square(40), boundary="dirichlet")
    first = re.escape(resolve("auto").label)  # the first factorization of the auto chain (PARDISO or CHOLMOD)
    with pytest.raises(errors.TimeLimitError, match=rf"^the {first} factorization .* about 1e\+03 s") as exc:
        spmorph.eigs(op, k=8, sigma=sigma, time_limit=30)
    assert "superlu" not in str(exc.value) and "AMG" not in str(exc.value)


def test_the_dense_solver_keeps_the_time_limit():
    op = spmorph.laplacian(shapes.icosphere(4))  # 2,562 unknowns, above the dense limit: estimated first
    with pytest.raises(errors.TimeLimitError, match="time_limit=0.001 s"):
        spmorph.eigs(op, k=10, solver="dense", time_limit=1e-3)


def test_a_time_limit_that_fits_changes_nothing():
    op = spmorph.laplacian(shapes.icosphere(4))
    a = spmorph.eigs(op, k=10)
    b = spmorph.eigs(op, k=10, time_limit=600)
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)


def test_the_time_limit_stops_the_fallback_chain(monkeypatch):
    # the chain stops at a TimeLimitError (a type, not a phrase in a message): no LOBPCG after it
    calls = []

    def slow(problem, shifted):  # noqa: ANN001, ANN202
        calls.append(problem.k)
        time.sleep(0.05)
        problem.clock.check("in a slow test backend")
        raise AssertionError("unreachable: the clock has run out")

    monkeypatch.setitem(SOLVER_BACKENDS, "slow", SolverBackend(
        "slow", "sleeps past the limit", False, lambda n, k: None, lambda n, k: False, slow, 1e-8, "lobpcg"))
    op = spmorph.laplacian(shapes.icosphere(3))
    with pytest.raises(errors.TimeLimitError):
        spmorph.eigs(op, k=5, solver="slow", fallback=True, time_limit=0.01)
    assert calls == [5]


# --------------------------------------------------------------------------- trusted results, the tables
def test_an_untrusted_result_counts_as_a_failure(monkeypatch):
    # a backend is one entry of the table; one that returns wrong pairs is caught by the backward-error
    # check and the next backend of its chain runs
    def wrong(problem, shifted):  # noqa: ANN001, ANN202
        rng = np.random.default_rng(0)
        return solvers._Pairs(np.arange(problem.k, dtype=float), rng.standard_normal((problem.n, problem.k)))

    monkeypatch.setitem(SOLVER_BACKENDS, "wrong", SolverBackend(
        "wrong", "returns noise", False, lambda n, k: None, lambda n, k: False, wrong, 1e-8, "arpack"))
    op = spmorph.laplacian(shapes.icosphere(3))
    spec = spmorph.eigs(op, k=8, solver="wrong", fallback=True)
    np.testing.assert_allclose(spec.eigenvalues, _dense_reference(op, 8), rtol=1e-9, atol=1e-10)
    assert spec.solver.solver == "arpack"
    assert len(spec.solver.fallbacks) == 1 and "not trusted" in spec.solver.fallbacks[0]
    with pytest.raises(errors.ConvergenceError, match="backward error of .* not trusted"):
        spmorph.eigs(op, k=8, solver="wrong")


def test_every_table_entry_is_a_valid_choice():
    assert set(solvers.SOLVERS) == {"auto", *SOLVER_BACKENDS}
    assert set(solvers.FACTORIZATIONS) == {"auto", "cholmod", *solvers.FACTORIZATION_BACKENDS}
    for table in (SOLVER_BACKENDS, solvers.FACTORIZATION_BACKENDS):
        for name, backend in table.items():
            assert backend.name == name and (backend.next is None or backend.next in table)
    # auto picks dense for small problems and when k > n/2, block otherwise
    assert solvers._chosen("auto", 500, 10) == "dense" and solvers._chosen("auto", 5000, 2600) == "dense"
    assert solvers._chosen("auto", 5000, 50) == "block"
    with pytest.raises(errors.OptionError, match="solver='block' needs n >"):
        solvers._chosen("block", 50, 20)

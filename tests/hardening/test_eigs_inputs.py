"""The bad-input corpus against every solver and factorization of :func:`spmorph.eigs`; bad arguments.

Each case that :mod:`expectations` lets reach ``eigs`` runs through every
solver × factorization (and a sphere large enough for every solver to
apply, with Neumann and Dirichlet conditions): each combination gives the
k smallest eigenpairs (checked against LAPACK on the whole problem) or one
specific typed, one-line error, within a time limit.  Every argument of
``eigs`` of the wrong type, not finite or out of range gives an
:class:`~spmorph.errors.OptionError` naming it, before any work.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import pytest
import scipy.linalg as sla
from bad_inputs import CASE_NAMES, case
from expectations import OK, expected
from scipy.sparse.csgraph import connected_components

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import TriMesh
from spmorph.spectral.solvers import FACTORIZATIONS, SOLVER_BACKENDS, SOLVERS

#: every combination must end within this (seconds): a solve here takes milliseconds
LIMIT = 60.0


def _expected_failure(
    solver: str, factorization: str, n: int, k: int, parts: int
) -> type[errors.SpmorphError] | None:
    """The error a combination must give (None: a correct result)."""
    import importlib.util

    backends = spmorph.spectral.factorizations.FACTORIZATION_BACKENDS
    if factorization in backends and not backends[factorization].available:
        return errors.MissingDependencyError  # an optional backend, not installed
    backend = SOLVER_BACKENDS.get(solver)
    if backend is not None and backend.cannot_solve(n, k) is not None:
        return errors.OptionError  # e.g. the block solver on 42 unknowns: its basis does not fit
    # LOBPCG needs pyamg (the amg extra) where it runs: on a connected problem (with several connected
    # parts eigs solves each part, the small ones densely)
    if solver == "lobpcg" and parts == 1 and importlib.util.find_spec("pyamg") is None:
        return errors.MissingDependencyError
    return None


def _check_spectrum(op: spmorph.LaplaceOperator, spec: spmorph.Spectrum, k: int, solver: str) -> None:
    L, M, interior = op.restricted()
    reference = sla.eigh(L.toarray(), M.toarray(), eigvals_only=True, subset_by_index=(0, k - 1))
    lam = spec.eigenvalues
    assert np.isfinite(lam).all() and np.isfinite(spec.eigenvectors).all()
    # eigenvalues are accurate to about ε ||L|| / min M (the zero-area case has cotangent weights of ~1e8);
    # LOBPCG stops at a backward error of ~1e-10, not round-off
    atol = (1e-6 if solver == "lobpcg" else 1e-10) * abs(L).max() / M.diagonal().min()
    np.testing.assert_allclose(lam, reference, rtol=1e-6 if solver == "lobpcg" else 1e-8, atol=atol)
    phi = spec.eigenvectors[interior]
    np.testing.assert_allclose(phi.T @ (M @ phi), np.eye(k), atol=1e-8)
    assert spec.solver.max_backward_error < (1e-7 if solver == "lobpcg" else 1e-8)


def _run_every_combination(op: spmorph.LaplaceOperator, k: int) -> None:
    L = op.restricted()[0]
    n = L.shape[0]
    parts = connected_components(L, directed=False)[0]
    for solver in SOLVERS:
        # the factorization matters to the shift-invert solvers only: the others check the name, and run once
        shift_invert = solver == "auto" or SOLVER_BACKENDS[solver].shift_invert
        for factorization in FACTORIZATIONS if shift_invert else ("auto", "scikit-sparse"):
            want = _expected_failure(solver, factorization, n, k, parts)
            start = time.perf_counter()
            try:
                spec = spmorph.eigs(op, k=k, solver=solver, factorization=factorization, time_limit=LIMIT)
            except errors.SpmorphError as exc:
                assert want is not None and isinstance(exc, want), (solver, factorization, exc)
                assert "\n" not in str(exc)
            else:
                assert want is None, (solver, factorization, "gave a result instead of", want)
                _check_spectrum(op, spec, k, spec.solver.solver)
            assert time.perf_counter() - start < LIMIT


def _eigs_cases() -> list[str]:
    return [n for n in CASE_NAMES if expected(n, "mesh") == OK and expected(n, "eigs") == OK]


@pytest.mark.parametrize("name", _eigs_cases())
def test_every_solver_and_factorization_on_the_corpus(name: str) -> None:
    c = case(name)
    mesh = TriMesh(c.vertices, c.faces, colors=c.colors)
    with warnings.catch_warnings():
        # the operator's warning on non-manifold edges is the operator corpus's to check; here: the solvers
        warnings.simplefilter("ignore", errors.NonManifoldWarning)
        op = spmorph.laplacian(mesh)
    _run_every_combination(op, min(3, mesh.n_vertices - 1))


@pytest.mark.parametrize("boundary", ["neumann", "dirichlet"])
@pytest.mark.slow
def test_every_solver_and_factorization_where_all_apply(boundary: str) -> None:
    # 642 vertices (a hemisphere's worth held at zero with Dirichlet): every solver applies
    mesh = shapes.icosphere(3) if boundary == "neumann" else shapes.unit_square(26)
    _run_every_combination(spmorph.laplacian(mesh, boundary=boundary), 6)


BAD_ARGUMENTS = [
    ("k", 0),
    ("k", -2),
    ("k", 2.5),
    ("k", True),
    ("k", "3"),
    ("k", None),
    ("sigma", float("nan")),
    ("sigma", float("inf")),
    ("sigma", -float("inf")),
    ("sigma", "0"),
    ("sigma", True),
    ("tol", -1e-9),
    ("tol", float("nan")),
    ("tol", float("inf")),
    ("tol", 2.0),
    ("tol", "1e-9"),
    ("tol", None),
    ("maxiter", 0),
    ("maxiter", -5),
    ("maxiter", 1.5),
    ("maxiter", "10"),
    ("maxiter", True),
    ("rng", "x"),
    ("rng", -1),
    ("rng", 1.5),
    ("rng", [1, 2]),
    ("time_limit", "abc"),
    ("time_limit", float("nan")),
    ("time_limit", 0),
    ("time_limit", -1.0),
    ("time_limit", float("inf")),
    ("time_limit", True),
    ("blas_threads", 0),
    ("blas_threads", "2"),
    ("blas_threads", 1.5),
    ("fallback", "yes"),
    ("fallback", 1),
    ("solver", "lanczos"),
    ("solver", None),
    ("factorization", "mumps"),
    ("factorization", None),
]


@pytest.mark.parametrize(("option", "value"), BAD_ARGUMENTS, ids=[f"{o}={v!r}" for o, v in BAD_ARGUMENTS])
def test_bad_arguments_are_refused_before_any_work(option: str, value: object) -> None:
    # a large problem: any work before the check would show (tol=nan ran every fallback for 142 s before)
    op = spmorph.laplacian(shapes.icosphere(5))
    start = time.perf_counter()
    with pytest.raises(errors.OptionError, match=option) as exc:
        spmorph.eigs(op, **{"k": 10, option: value})
    assert "\n" not in str(exc.value)
    assert time.perf_counter() - start < 2.0


def test_bad_operators_are_refused() -> None:
    op = spmorph.laplacian(shapes.icosphere(2))
    with pytest.raises(errors.OptionError, match="needs a LaplaceOperator"):
        spmorph.eigs("cotan", k=3)  # type: ignore[arg-type]
    L, M = op
    bad = L.copy()
    bad.data[3] = np.nan
    with pytest.raises(errors.OptionError, match="stiffness matrix has 1 entries that are NaN"):
        spmorph.eigs(spmorph.LaplaceOperator(bad, M, "nan"), k=3)
    zero = M.copy()
    zero.data[[4, 9]] = 0.0
    with pytest.raises(errors.MeshError, match=r"vertices 2 \(4, 9\) have no positive mass") as exc:
        spmorph.eigs(spmorph.LaplaceOperator(L, zero, "massless"), k=3)
    assert exc.value.vertices.tolist() == [4, 9]

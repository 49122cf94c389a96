"""Eigensolvers for ``L φ = λ M φ``: shift-invert Lanczos on a sparse Cholesky factor.

Both sparse paths work on ``T = (L − σM)⁻¹ M`` with ``σ`` slightly below zero
and a sparse factorization of ``L − σM``: CHOLMOD through the ``cholespy``
wheel when it is importable, SuperLU otherwise (COLAMD ordering; SuperLU's
MMD ordering is far slower on meshes).  The default is a thick-restart block
Lanczos (:mod:`spmorph.spectral._block`), whose batched solves and
matrix-matrix products run about twice as fast as ARPACK's single-vector
shift-invert mode (``scipy.sparse.linalg.eigsh``), which stays available as
``solver="arpack"``.  Small problems use dense LAPACK.
"""

from __future__ import annotations

import importlib
import logging
import time
import warnings
from collections.abc import Callable
from typing import Literal

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._optional import require
from .._typing import RngLike
from ..errors import ConvergenceError, MissingDependencyError, OptionError, check_choice
from ..operators.base import LaplaceOperator
from ._block import _symmetric, block_lanczos
from .spectrum import Spectrum, fix_signs, group_eigenvalues

__all__ = ["eigs", "factorize", "backward_errors", "SOLVERS", "FACTORIZATIONS", "BLOCK", "BLOCK_TOL_FLOOR"]

log = logging.getLogger(__name__)

Solver = Literal["auto", "block", "arpack", "lobpcg", "dense"]
Factorization = Literal["auto", "cholmod", "cholespy", "scikit-sparse", "superlu"]
SOLVERS: tuple[str, ...] = ("auto", "block", "arpack", "lobpcg", "dense")
FACTORIZATIONS: tuple[str, ...] = ("auto", "cholmod", "cholespy", "scikit-sparse", "superlu")
#: CHOLMOD through these packages, in order of preference: (factorization name, module)
_CHOLMOD_BACKENDS = (("cholespy", "cholespy"), ("scikit-sparse", "sksparse.cholmod"))

#: Below this many unknowns (or when k is close to n) the dense solver is used.
DENSE_LIMIT = 600


def _importable(module: str) -> bool:
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True


def _cholespy_solver(A: sp.csr_array) -> Callable[[np.ndarray], np.ndarray]:
    import cholespy

    A = sp.csr_array(A)
    A.sort_indices()
    solver = cholespy.CholeskySolverD(
        A.shape[0], A.indptr.astype(np.int32), A.indices.astype(np.int32), A.data.astype(np.float64),
        cholespy.MatrixType.CSR,
    )

    def solve(b: np.ndarray) -> np.ndarray:
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        solver.solve(b, x)
        return x

    return solve


def _scikit_sparse_solver(A: sp.csr_array) -> Callable[[np.ndarray], np.ndarray]:
    from sksparse.cholmod import cholesky

    return cholesky(sp.csc_matrix(A))


def factorize(A: sp.csr_array, method: Factorization = "auto") -> tuple[Callable[[np.ndarray], np.ndarray], str]:
    """A solver ``b -> A⁻¹ b`` for a sparse symmetric positive definite ``A``, and its name.

    ``"cholespy"`` and ``"scikit-sparse"`` are CHOLMOD (with its own
    fill-reducing ordering) through either package; ``"cholmod"`` takes the
    first of them that is installed; ``"superlu"`` is SciPy's SuperLU with
    COLAMD ordering; ``"auto"`` is CHOLMOD when installed, SuperLU otherwise.
    cholespy installs from a wheel with no system library and is a
    dependency of spmorph; scikit-sparse below 0.5 builds against Debian's
    ``libsuitesparse-dev``.
    """
    check_choice("factorization", method, FACTORIZATIONS)
    if method in ("auto", "cholmod"):
        backend = next((m for m, mod in _CHOLMOD_BACKENDS if _importable(mod)), None)
        if backend is None and method == "cholmod":
            raise MissingDependencyError(
                "CHOLMOD needs cholespy (pip install cholespy) or scikit-sparse; neither is importable"
            )
        method = backend or "superlu"
    if method == "cholespy":
        if not _importable("cholespy"):
            raise MissingDependencyError("factorization='cholespy' needs cholespy: pip install cholespy")
        return _cholespy_solver(A), "cholmod (cholespy)"
    if method == "scikit-sparse":
        if not _importable("sksparse.cholmod"):
            raise MissingDependencyError(
                "factorization='scikit-sparse' needs scikit-sparse (with SuiteSparse): pip install scikit-sparse"
            )
        return _scikit_sparse_solver(A), "cholmod (scikit-sparse)"
    lu = spla.splu(sp.csc_matrix(A), permc_spec="COLAMD", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    return lu.solve, "superlu (COLAMD)"


def _norm1(A: sp.csr_array) -> float:
    return float(abs(A).sum(axis=0).max())


def backward_errors(L: sp.csr_array, M: sp.csr_array, lam: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Normwise backward error of each eigenpair: ``‖Lφ − λMφ‖₁ / ((‖L‖₁ + |λ| ‖M‖₁) ‖φ‖₁)``.

    A value near machine epsilon means the pair is exact for a nearby problem
    (Higham & Higham, "Structured backward error and condition of generalized
    eigenvalue problems", SIAM J. Matrix Anal. Appl. 20(2), 1998).
    """
    r = L @ phi - (M @ phi) * lam
    denom = (_norm1(L) + np.abs(lam) * _norm1(M)) * np.abs(phi).sum(axis=0)
    return np.abs(r).sum(axis=0) / np.maximum(denom, np.finfo(float).tiny)


def _default_shift(L: sp.csr_array, M: sp.csr_array) -> float:
    """A shift slightly below zero, relative to the operator's scale (mean of diag L / diag M)."""
    scale = float(np.mean(L.diagonal() / M.diagonal()))
    return -1e-5 * scale if scale > 0 else -1e-3


#: Eigenpairs sought in each deflated check for copies of degenerate eigenvalues that Lanczos missed.
GUARD = 3
#: ARPACK tolerance of the detection run (a missed eigenvalue lies clearly below the k-th one).
CHECK_TOL = 1e-5
#: Block size of the block solver: exactly degenerate eigenvalues of up to this many copies are found
#: without a check (5 is the largest irreducible representation of a finite point group, the icosahedral).
BLOCK = 6
#: A LOBPCG pair is accepted below this backward error (it reaches about 1e-10, not round-off).
LOBPCG_BACKWARD_ERROR = 1e-7
#: The block solver's residual tolerance never goes below this: its round-off floor.  Pairs at 1e-14
#: have backward errors of ~1e-15, as ARPACK's at tol=0 (machine precision) do.
BLOCK_TOL_FLOOR = 1e-14


def _arpack(L, M, k, shift, opinv, tol, maxiter, v0, ncv=None):  # noqa: ANN001, ANN202
    n = L.shape[0]
    OPinv = spla.LinearOperator((n, n), matvec=opinv, matmat=opinv, dtype=np.float64)
    try:
        return spla.eigsh(
            L, k=k, M=M, sigma=shift, which="LM", OPinv=OPinv, tol=tol, v0=v0, maxiter=maxiter, ncv=ncv
        )
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(
            f"ARPACK converged on {len(exc.eigenvalues)} of {k} eigenpairs in {maxiter} iterations; "
            "try a larger maxiter, a looser tol, a smaller k, or solver='dense' for small meshes",
            converged=len(exc.eigenvalues),
        ) from None


def _recover_missed(L, M, k, shift, solve, tol, maxiter, rng, lam, phi):  # noqa: ANN001, ANN202
    """Deflated checks until no eigenvalue below the k-th one was missed; found pairs are merged.

    Lanczos with a block of ``b`` vectors finds at most ``b`` copies of an
    exactly degenerate eigenvalue in exact arithmetic (one for ARPACK's
    single-vector Lanczos) and picks up further copies only through
    rounding, so on symmetric meshes (icospheres) it can return a later
    eigenvalue in place of a missed copy.  Each check runs ARPACK on the
    operator restricted to the M-orthogonal complement of the vectors found,
    where a missed copy is dominant.
    """
    n = L.shape[0]
    rounds = 0
    while n - k > 4 * GUARD + 10:
        phi = np.ascontiguousarray(phi / np.sqrt(np.einsum("ij,ij->j", phi, M @ phi)))
        # projections as (k, n) row blocks: one contiguous GEMV each
        phiT = np.ascontiguousarray(phi.T)
        MphiT = np.ascontiguousarray((M @ phi).T)

        def deflated(b, phiT=phiT, MphiT=MphiT):  # noqa: ANN001, ANN202
            # ARPACK only ever passes M x for x in the span of v0 and earlier outputs, all
            # M-orthogonal to Φ, so projecting the output alone keeps the iteration deflated
            y = solve(np.asarray(b).ravel())
            return y - phiT.T @ (MphiT @ y)

        v0 = rng.uniform(-1.0, 1.0, n)
        v0 -= phiT.T @ (MphiT @ v0)
        ncv = min(n - k - 1, 4 * GUARD + 8)
        top = np.max(lam)
        # detect with a loose tolerance (cheap); recompute accurately only when something was missed
        extra_lam, extra_phi = _arpack(L, M, GUARD, shift, deflated, max(tol, CHECK_TOL), maxiter, v0, ncv)
        rounds += 1
        if not np.any(extra_lam < top - 1e-6 * max(abs(top), 1.0)):
            break
        if tol < CHECK_TOL:
            extra_lam, extra_phi = _arpack(L, M, GUARD, shift, deflated, tol, maxiter, v0, ncv)
        missed = extra_lam < top - 1e-8 * max(abs(top), 1.0)
        if not missed.any() or rounds > k:  # the loose detection was a false alarm
            break
        log.info("eigs: %d eigenpair(s) below the %d-th were missed by Lanczos; merged", missed.sum(), k)
        lam = np.concatenate([lam, extra_lam[missed]])
        phi = np.concatenate([phi, extra_phi[:, missed]], axis=1)
        keep = np.argsort(lam)[:k]
        lam, phi = lam[keep], phi[:, keep]
    return lam, phi, rounds


def _block_size_and_basis(k: int, n: int) -> tuple[int, int] | None:
    """Block size and basis size of the block solver for ``k`` pairs, or None when ``n`` is too small."""
    b = BLOCK
    m = b * int(np.ceil((2.5 * k + 2 * b) / b))
    return (b, m) if m + 2 * b < n else None


def _block(L, M, k, shift, solve, tol, maxiter, rng):  # noqa: ANN001, ANN202
    """Block Lanczos, then the deflated check only if some eigenvalue came with ``b`` or more exact copies."""
    b, m = _block_size_and_basis(k, L.shape[0])  # type: ignore[misc]
    theta, X, stats = block_lanczos(M, k, solve, block=b, basis=m, tol=max(tol, BLOCK_TOL_FLOOR),
                                    maxiter=maxiter, rng=rng)
    # a final Rayleigh-Ritz step on L itself: Ritz values θ carry an absolute error of ε·θ_max = ε/|σ|,
    # which is a large relative error in λ = σ + 1/θ for the larger λ; Rayleigh quotients do not
    lam, Y = np.linalg.eigh(_symmetric(X @ (L @ X.T)))
    phi = np.ascontiguousarray(X.T @ Y)
    rounds = 0
    if max(len(g) for g in group_eigenvalues(np.sort(lam), rtol=1e-9, atol=1e-9 * max(abs(lam).max(), 1.0))) >= b:
        lam, phi, rounds = _recover_missed(L, M, k, shift, solve, tol, maxiter, rng, lam, phi)
    return lam, phi, rounds, stats


def _timed(solve: Callable[[np.ndarray], np.ndarray], deadline: float | None) -> Callable[[np.ndarray], np.ndarray]:
    if deadline is None:
        return solve

    def timed(b: np.ndarray) -> np.ndarray:
        if time.perf_counter() > deadline:
            raise ConvergenceError("the eigensolver ran out of its time limit", converged=0)
        return solve(b)

    return timed


def _lobpcg(L, M, k, tol, maxiter, rng, deadline):  # noqa: ANN001, ANN202
    """LOBPCG preconditioned by smoothed-aggregation AMG (pyamg) on ``L + δM``.

    References
    ----------
    A. V. Knyazev, "Toward the optimal preconditioned eigensolver: locally
    optimal block preconditioned conjugate gradient method", SIAM J. Sci.
    Comput. 23(2), 517–541, 2001.  P. Vaněk, J. Mandel and M. Brezina,
    "Algebraic multigrid by smoothed aggregation for second and fourth order
    elliptic problems", Computing 56, 179–196, 1996.
    """
    pyamg = require("pyamg", "amg", purpose="the LOBPCG fallback of eigs")
    n = L.shape[0]
    shift = -_default_shift(L, M)  # δ > 0 makes L + δM definite
    amg = pyamg.smoothed_aggregation_solver(sp.csr_matrix(L + shift * M)).aspreconditioner(cycle="V")
    precondition = _timed(lambda b: amg @ b, deadline)  # LOBPCG calls it every iteration
    P = spla.LinearOperator((n, n), matvec=precondition, matmat=precondition, dtype=np.float64)
    guard = max(10, k // 3)
    X = rng.uniform(-1.0, 1.0, (n, k + guard))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # lobpcg warns on non-convergence; the residuals below decide
        lam, phi = spla.lobpcg(L, X, B=M, M=P, largest=False, tol=max(tol, 1e-10), maxiter=maxiter)
    order = np.argsort(lam)[:k]
    lam, phi = lam[order], phi[:, order]
    good = backward_errors(L, M, lam, phi) < LOBPCG_BACKWARD_ERROR
    if not good.all():
        raise ConvergenceError(f"LOBPCG converged on {int(good.sum())} of {k} eigenpairs in {maxiter} iterations",
                               converged=int(good.sum()))
    return lam, phi


def _sparse(L, M, k, solver, factorization, sigma, tol, maxiter, rng, deadline, info, *, fallback):  # noqa: ANN001, ANN202
    """Shift-invert with the chosen solver; with ``fallback``, the documented chain when it fails.

    1. the solver (block Lanczos, or ARPACK) on a factorization of ``L − σM``;
    2. if the factorization fails (not positive definite: round-off in a
       nearly singular problem), a shift 100 times further below zero, then
       SuperLU, which does not need definiteness;
    3. if the solver does not converge, the other shift-invert solver on the
       same factorization;
    4. LOBPCG with an algebraic multigrid preconditioner (pyamg), which needs
       no factorization;
    then a :class:`ConvergenceError` naming every attempt and what converged.
    """
    default = _default_shift(L, M) if sigma is None else float(sigma)
    attempts: list[str] = []
    best = 0
    if solver == "lobpcg":
        plan: list[tuple[str, float, str]] = []
    else:
        shifts = [default, 100.0 * default] if fallback else [default]
        factorizations = [factorization] + (["superlu"] if fallback and factorization != "superlu" else [])
        others = {"block": "arpack", "arpack": "block"}
        solvers = [solver] + ([others[solver]] if fallback else [])
        plan = [(f, sh, sv) for f in factorizations for sh in shifts for sv in solvers]
    tried_factor: dict[tuple[str, float], object] = {}
    for fact, shift, which in plan:
        if which == "block" and _block_size_and_basis(k, L.shape[0]) is None:
            continue
        key = (fact, shift)
        if key not in tried_factor:
            try:
                tried_factor[key] = factorize(sp.csr_array(L - shift * M), fact)  # type: ignore[arg-type]
            except (ValueError, RuntimeError, np.linalg.LinAlgError) as exc:
                tried_factor[key] = exc
                attempts.append(f"{fact} factorization at sigma={shift:.3g}: {exc}")
        factored = tried_factor[key]
        if isinstance(factored, Exception):
            continue
        solve, name = factored  # type: ignore[misc]
        solve = _timed(solve, deadline)
        try:
            if which == "block":
                lam, phi, rounds, stats = _block(L, M, k, shift, solve, tol, maxiter, rng)
                info.update(block=BLOCK, **stats)
            else:
                lam, phi = _arpack(L, M, k, shift, solve, tol, maxiter, rng.uniform(-1.0, 1.0, L.shape[0]))
                lam, phi, rounds = _recover_missed(L, M, k, shift, solve, tol, maxiter, rng, lam, phi)
        except ConvergenceError as exc:
            attempts.append(f"{which} with {name} at sigma={shift:.3g}: {exc}")
            best = max(best, exc.converged)
            if "time limit" in str(exc):
                break
            continue
        info.update(solver=which, factorization=name, sigma=shift, tol=tol, deflation_rounds=rounds,
                    **({"fallbacks": attempts} if attempts else {}))
        return lam, phi
    if solver == "lobpcg" or (fallback and not (attempts and "time limit" in attempts[-1])):
        try:
            lam, phi = _lobpcg(L, M, k, tol, maxiter, rng, deadline)
            info.update(solver="lobpcg", factorization="none (pyamg preconditioner)", tol=tol, deflation_rounds=0,
                        **({"fallbacks": attempts} if attempts else {}))
            return lam, phi
        except (ConvergenceError, MissingDependencyError) as exc:
            attempts.append(f"lobpcg with pyamg: {exc}")
            best = max(best, getattr(exc, "converged", 0))
    if len(attempts) == 1:
        raise ConvergenceError(attempts[0].split(": ", 1)[1] if plan else attempts[0], converged=best)
    raise ConvergenceError(
        f"no eigensolver converged on {k} eigenpairs (best: {best}); tried: " + "; ".join(attempts)
        + ". Try a larger maxiter or time_limit, a looser tol, or a smaller k",
        converged=best,
    )


def eigs(
    op: LaplaceOperator,
    k: int = 50,
    *,
    solver: Solver = "auto",
    factorization: Factorization = "auto",
    sigma: float | None = None,
    tol: float = 1e-12,
    maxiter: int | None = None,
    rng: RngLike = 0,
    blas_threads: int | None = 1,
    time_limit: float | None = None,
    fallback: bool | None = None,
) -> Spectrum:
    """The ``k`` smallest eigenpairs of ``L φ = λ M φ``.

    Parameters
    ----------
    op : LaplaceOperator
        From :func:`spmorph.laplacian`; a Dirichlet operator is solved on its
        interior and its eigenvectors are zero on the boundary.
    k : int
        Number of eigenpairs (``1 <= k < n``).
    solver : {"auto", "block", "arpack", "lobpcg", "dense"}
        ``"block"``: thick-restart block Lanczos on ``(L − σM)⁻¹ M`` with a
        block of :data:`BLOCK` vectors, then a Rayleigh–Ritz step on ``L``;
        ``"arpack"``: SciPy's ``eigsh`` in shift-invert mode with a deflated
        check for missed degenerate copies; ``"lobpcg"``: SciPy's LOBPCG
        preconditioned by algebraic multigrid (pyamg; ``pip install
        "spmorph[amg]"``), which needs no factorization; ``"dense"``:
        LAPACK on dense matrices (n up to a few thousand); ``"auto"``: dense
        for small problems, block otherwise, with the fallbacks below.
    factorization : {"auto", "cholmod", "cholespy", "scikit-sparse", "superlu"}
        The sparse factorization of ``L − σM`` (see :func:`factorize`).
    sigma : float, optional
        The shift; default slightly below zero, ``−1e-5 · mean(diag L / diag M)``.
    tol : float
        Relative residual of the shift-inverted problem at which a pair has
        converged, ``‖T x − θ x‖_M ≤ tol · θ`` (ARPACK's criterion; the
        backward error of the result is about ``tol`` or smaller).  The block
        solver does not go below :data:`BLOCK_TOL_FLOOR`; ``0`` means machine
        precision for ARPACK and that floor for the block solver.
    maxiter : int, optional
        Restarts (ARPACK: iterations) allowed (default ``max(1000, 10 k)``).
    rng : int or Generator
        Seeds the starting vectors, so results are reproducible.
    blas_threads : int or None
        BLAS threads during the solve (``None``: leave as is).  The Lanczos
        vector work is memory-bound, and several BLAS threads spinning beside
        the factorization's own threads made it 2-4× slower on two cores.
    time_limit : float, optional
        Seconds the solve may take; past them a :class:`ConvergenceError`.
    fallback : bool, optional
        When the factorization or the solver fails, try the next of: a
        shift 100 times further below zero, SuperLU instead of CHOLMOD, the
        other shift-invert solver, LOBPCG with an AMG preconditioner (if
        pyamg is installed); ``solver["fallbacks"]`` lists what failed.
        Default: on for ``solver="auto"``, off when a solver is named.

    Returns
    -------
    Spectrum
        Ascending eigenvalues; M-orthonormal eigenvectors (``Φᵀ M Φ = I``)
        with deterministic signs; ``solver`` records the method, the
        factorization, the shift, the time and the largest backward error
        (see :func:`backward_errors`).

    Notes
    -----
    Lanczos with a block of ``b`` vectors finds at most ``b`` copies of an
    exactly degenerate eigenvalue (ARPACK: ``b = 1``) and can return a later
    eigenvalue in place of a missed copy, as on symmetric meshes such as
    icospheres.  A deflated check (a small ARPACK run on the M-orthogonal
    complement of the found eigenvectors, where a missed copy is dominant)
    recovers them; it runs after ARPACK always, and after the block solver
    when some eigenvalue came with ``b`` or more copies (several components,
    say).  The number of rounds is ``solver["deflation_rounds"]``.

    Raises
    ------
    ConvergenceError
        When the solver (and every fallback) stops early or runs out of
        ``time_limit``; says what was tried, how many pairs converged and
        what to try next.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(3))
    >>> spec = spmorph.eigs(op, k=9)
    >>> np.round(spec.eigenvalues, 2) + 0.0   # l(l+1) = 0, 2 (×3), 6 (×5), a little low on a coarse mesh
    array([0.  , 2.  , 2.  , 2.  , 5.97, 5.97, 5.97, 5.97, 5.97])
    """
    check_choice("solver", solver, SOLVERS)
    fallback = solver == "auto" if fallback is None else bool(fallback)
    if blas_threads is not None:
        from threadpoolctl import threadpool_limits

        with threadpool_limits(blas_threads, user_api="blas"):
            return eigs(op, k, solver=solver, factorization=factorization, sigma=sigma, tol=tol,
                        maxiter=maxiter, rng=rng, blas_threads=None, time_limit=time_limit, fallback=fallback)
    if not isinstance(op, LaplaceOperator):
        raise OptionError(
            f"eigs needs a LaplaceOperator (a stiffness and a mass matrix); {getattr(op, 'name', type(op).__name__)!r} "
            f"is a {type(op).__name__}, which has apply() only" + (f": {op.reason}" if hasattr(op, "reason") else "")
        )
    k = int(k)
    L, M, interior = op.restricted()
    n = L.shape[0]
    if not 1 <= k < n:
        raise OptionError(f"k must satisfy 1 <= k < n = {n} (unknowns); got {k}")
    start = time.perf_counter()
    if solver == "auto":
        solver = "dense" if n <= DENSE_LIMIT or k > n // 2 else "block" if _block_size_and_basis(k, n) else "arpack"
    if solver == "block" and _block_size_and_basis(k, n) is None:
        raise OptionError(f"solver='block' needs n well above 2.5 k + {3 * BLOCK}; n = {n}, k = {k}: use 'arpack' or 'dense'")
    info: dict[str, object] = {"solver": solver, "k": k}
    deadline = None if time_limit is None else start + float(time_limit)
    if solver == "dense":
        lam, phi = sla.eigh(L.toarray(), M.toarray(), subset_by_index=(0, k - 1))
        info["factorization"] = "none (LAPACK)"
    else:
        rng = np.random.default_rng(rng)
        maxiter = max(1000, 10 * k) if maxiter is None else int(maxiter)
        lam, phi = _sparse(L, M, k, solver, factorization, sigma, tol, maxiter, rng, deadline, info,
                           fallback=fallback)
    order = np.argsort(lam)
    lam, phi = lam[order], phi[:, order]
    # M-orthonormalize (ARPACK's vectors are, up to round-off; LAPACK's are exactly)
    gram = phi.T @ (M @ phi)
    phi = phi / np.sqrt(np.diag(gram))
    phi = fix_signs(phi)
    info.update(max_residual=float(backward_errors(L, M, lam, phi).max()), seconds=time.perf_counter() - start)
    log.debug("eigs: %s", info)
    if interior.size != op.n:
        full = np.zeros((op.n, k))
        full[interior] = phi
        phi = full
        mass = op.mass
    else:
        mass = M
    return Spectrum(lam, phi, mass, op.name, dict(op.parameters), info, op.n_vertices)

"""Eigensolvers for ``L φ = λ M φ``: backends as data, shift-invert on a certified factorization.

The solvers and the sparse factorizations are tables
(:data:`SOLVER_BACKENDS`, :data:`FACTORIZATION_BACKENDS`): each entry says
when it applies, how to run or build it and what to try next when it fails,
and :func:`eigs` walks them.  Adding a backend is adding an entry.

The shift-invert solvers work on ``T = (L − σM)⁻¹ M`` with a sparse
factorization of ``L − σM``: CHOLMOD through the ``cholespy`` wheel when it
is importable, SuperLU otherwise (COLAMD ordering; SuperLU's MMD ordering is
far slower on meshes).  Every factorization used certifies that ``L − σM``
is positive definite (CHOLMOD fails otherwise; SuperLU's pivots are checked),
which by Sylvester's law of inertia proves ``σ`` lies below every eigenvalue,
so the eigenvalues shift-invert finds nearest ``σ`` are the smallest.  The
default solver is a thick-restart block Lanczos (:mod:`spmorph.spectral._block`),
whose batched solves and matrix-matrix products run about twice as fast as
ARPACK's single-vector shift-invert mode (``scipy.sparse.linalg.eigsh``),
which stays available as ``solver="arpack"``.  Small problems use dense LAPACK.
"""

from __future__ import annotations

import logging
import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Literal

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
import scipy.sparse.linalg as spla

from .._limits import check_allocation
from .._optional import require
from .._typing import RngLike
from ..errors import (
    ConvergenceError,
    MeshError,
    MissingDependencyError,
    OptionError,
    TimeLimitError,
    check_choice,
    check_integer,
    check_number,
    check_positive,
    check_rng,
    describe_indices,
)
from ..operators.base import LaplaceOperator
from ._block import _symmetric, basis_size, block_lanczos
from .factorizations import (
    FACTORIZATION_BACKENDS,
    FACTORIZATIONS,
    Factorization,
    FactorizationBackend,
    Inertia,
    NotPositiveDefiniteError,
    Solve,
    factorize,
)
from .factorizations import chain as _factorization_chain
from .factorizations import estimate_seconds as _estimate
from .spectrum import SolverInfo, Spectrum, column_chunks, fix_signs, group_eigenvalues

__all__ = [
    "eigs",
    "factorize",
    "backward_errors",
    "SolverBackend",
    "FactorizationBackend",
    "SOLVER_BACKENDS",
    "FACTORIZATION_BACKENDS",
    "SOLVERS",
    "FACTORIZATIONS",
    "BLOCK",
    "BLOCK_TOL_FLOOR",
]

log = logging.getLogger(__name__)

Solver = Literal["auto", "bands", "block", "arpack", "lobpcg", "dense"]

#: Below this many unknowns (or when k is more than n/2) ``solver="auto"`` uses the dense solver.
DENSE_LIMIT = 600
#: Eigenpairs sought in each deflated check for copies of degenerate eigenvalues that Lanczos missed.
GUARD = 3
#: ARPACK tolerance of the detection run (a missed eigenvalue lies clearly below the k-th one).
CHECK_TOL = 1e-5
#: Block size of the block solver: exactly degenerate eigenvalues of up to this many copies are found
#: without a check (5 is the largest irreducible representation of a finite point group, the icosahedral).
BLOCK = 6
#: The block solver's residual tolerance never goes below this: its round-off floor.  Pairs at 1e-14
#: have backward errors of ~1e-15, as ARPACK's at tol=0 (machine precision) do.
BLOCK_TOL_FLOOR = 1e-14
#: A result whose largest backward error exceeds ``max(the backend's limit, TRUST_FACTOR · tol)`` is not
#: trusted: it counts as a failure (and the next fallback runs).
TRUST_FACTOR = 1e3
#: The default shift, ``−DEFAULT_SHIFT · s`` with ``s`` the operator's scale (mean of diag L / diag M).
DEFAULT_SHIFT = 1e-5
#: A shift above ``−SHIFT_MARGIN · s`` must be certified: ``L − (σ + SHIFT_MARGIN · s) M`` positive definite.
#: Closer to an eigenvalue than this, the block solver loses accuracy (backward error 1e-8 at 1e-9 · s).
SHIFT_MARGIN = 1e-7
#: ``solver="auto"`` computes this many pairs or more band by band (see :func:`_run_bands`).
BANDS_FROM = 300
#: Pairs each band keeps (about); it computes :data:`BAND_MARGIN` more, so that the next cut falls in it.
BAND = 100
BAND_MARGIN = 0.3
#: A cut between bands needs a gap wider than this (relative to the eigenvalue, or the operator's scale).
BAND_GAP = 1e-6
#: The band solver's residual tolerance never goes below this: with 100 or more pairs per band the
#: largest and smallest |θ| of a band differ by 10³–10⁴, and round-off in the largest bounds the rest.
BAND_TOL_FLOOR = 1e-12
#: Shifts tried near a planned one that falls on an eigenvalue (its LDLᵀ has a perturbed pivot).
BAND_TRIES = 3
#: Components of at most this many unknowns are solved together, by batched dense LAPACK.
SMALL_COMPONENT = 64
#: A step that cannot be interrupted starts only if this many times its estimate fits in the time left:
#: CHOLMOD estimates were 1.1-1.3x the factorization's time on an idle machine, 0.7-1.0x under load.
ESTIMATE_MARGIN = 1.5


# --------------------------------------------------------------------------- the call's context
class _Clock:
    """The ``time_limit`` of one :func:`eigs` call: every step asks it before it starts."""

    def __init__(self, limit: float | None) -> None:
        self.limit = limit
        self.start = time.perf_counter()
        self.deadline = None if limit is None else self.start + limit

    @property
    def limited(self) -> bool:
        return self.deadline is not None

    def left(self) -> float:
        return math.inf if self.deadline is None else self.deadline - time.perf_counter()

    def check(self, doing: str) -> None:
        """Raise :class:`TimeLimitError` when the time is up; ``doing`` says where."""
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise TimeLimitError(f"eigs ran past its time limit (time_limit={self.limit:g} s) {doing}")

    def afford(self, seconds: float, doing: str, how: str) -> None:
        """Refuse to start a step that cannot be interrupted and is estimated to take ``seconds``.

        It starts only when :data:`ESTIMATE_MARGIN` times the estimate fits in the time left.
        """
        if ESTIMATE_MARGIN * seconds > self.left():
            raise TimeLimitError(
                f"{doing} would take about {seconds:.2g} s by estimate ({how}), and the "
                f"{max(self.left(), 0.0):.2g} s left of time_limit={self.limit:g} s are less than "
                f"{ESTIMATE_MARGIN:g} times that; raise time_limit or ask for a smaller problem"
            )

    def timed(self, solve: Solve, doing: str) -> Solve:
        """``solve`` that first checks the clock (solves are short: the iterations stop within one)."""
        if self.deadline is None:
            return solve

        def timed(b: np.ndarray) -> np.ndarray:
            self.check(doing)
            return solve(b)

        return timed


@dataclass(frozen=True)
class _Problem:
    """One eigenproblem with the options of the call: the context every backend receives."""

    L: sp.csr_array
    M: sp.csr_array
    k: int
    tol: float
    maxiter: int | None
    rng: np.random.Generator
    clock: _Clock
    fallback: bool
    sigma: float | None
    factorizations: tuple[FactorizationBackend, ...]

    @property
    def n(self) -> int:
        return int(self.L.shape[0])

    @property
    def iterations(self) -> int:
        """Restarts (ARPACK: iterations) allowed: ``maxiter``, by default ``max(1000, 10 k)``."""
        return max(1000, 10 * self.k) if self.maxiter is None else self.maxiter

    @cached_property
    def scale(self) -> float:
        """The operator's scale: the mean of ``diag L / diag M`` (1 when that is not positive)."""
        d = self.M.diagonal()
        ratio = self.L.diagonal()[d > 0] / d[d > 0]
        s = float(np.mean(ratio)) if ratio.size else 0.0
        return s if math.isfinite(s) and s > 0 else 1.0

    def part(self, L: sp.csr_array, M: sp.csr_array, k: int) -> _Problem:
        """The same options on another matrix pair (a connected component)."""
        return replace(self, L=L, M=M, k=k)


@dataclass(frozen=True)
class _ShiftInvert:
    """A working factorization of ``L − σM``: ``solve(B) = (L − σM)⁻¹ B``."""

    sigma: float
    solve: Solve
    factorization: str


@dataclass
class _Pairs:
    """What a solver backend returns: eigenpairs (not yet sorted or normalized) and counters."""

    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    details: dict[str, int] = field(default_factory=dict)
    stiffness_times: np.ndarray | None = None  # L @ eigenvectors where the solver has it (spares a product)


class _Factors:
    """The factorizations of ``L − σM`` to try, in order, each built once: the first that works is used.

    Without ``fallback`` that is one: the chosen factorization at the shift.
    With it, a shift 100 times further below zero (for a user's shift at
    or above zero, the default shift), then the next factorization
    (SuperLU after CHOLMOD) at both.
    """

    def __init__(self, problem: _Problem) -> None:
        self.problem = problem
        first = _shift(problem)
        shifts = [first]
        if problem.fallback:
            shifts.append(100.0 * first if first < 0 else -DEFAULT_SHIFT * problem.scale)
        self.plan = [(b, s) for b in problem.factorizations for s in shifts]
        self.built: dict[tuple[str, float], _ShiftInvert | None] = {}

    def working(self, attempts: list[str]) -> _ShiftInvert | None:
        """The first factorization of the plan that works (failures are appended to ``attempts``)."""
        for backend, sigma in self.plan:
            key = (backend.name, sigma)
            if key not in self.built:
                self.built[key] = self._build(backend, sigma, attempts)
            if self.built[key] is not None:
                return self.built[key]
        return None

    def _build(self, backend: FactorizationBackend, sigma: float, attempts: list[str]) -> _ShiftInvert | None:
        p = self.problem
        try:
            solve = _factor_in_time(p, backend, sigma)
        except TimeLimitError:  # a RuntimeError too: not a failed factorization to fall back from
            raise
        except NotPositiveDefiniteError as exc:
            attempts.append(f"{backend.label} factorization at sigma={sigma:.3g}: L − σM is not positive "
                            f"definite ({exc})")
            return None
        except (ValueError, RuntimeError, MemoryError, np.linalg.LinAlgError) as exc:
            attempts.append(f"{backend.label} factorization at sigma={sigma:.3g}: {exc}")
            return None
        return _ShiftInvert(sigma, p.clock.timed(solve, "during the eigensolver's iterations"), backend.label)


def _factor_in_time(p: _Problem, backend: FactorizationBackend, sigma: float) -> Solve:
    """``backend``'s factorization of ``L − σM``, started only when it can finish within the time limit."""
    A = sp.csr_array(p.L - sigma * p.M)
    p.clock.check("before factorizing L − σM")
    if p.clock.limited:  # CHOLMOD holds the GIL and cannot be interrupted: do not start what cannot finish
        seconds, how = _estimate(A, backend.build, backend.growth)
        p.clock.afford(seconds, f"the {backend.label} factorization of L − σM (n = {p.n:,})", how)
    return backend.build(A)


def _shift(problem: _Problem) -> float:
    """The first shift: the default, or the user's once certified to lie below every eigenvalue."""
    s = problem.scale
    sigma = problem.sigma
    if sigma is None:
        return -DEFAULT_SHIFT * s
    if sigma <= -SHIFT_MARGIN * s:  # L is positive semi-definite: every eigenvalue is >= 0 > sigma
        return sigma
    margin = SHIFT_MARGIN * s
    backend = problem.factorizations[0]
    try:
        _factor_in_time(problem, backend, sigma + margin)
    except TimeLimitError:
        raise
    except (ValueError, RuntimeError, np.linalg.LinAlgError) as exc:
        why = "" if isinstance(exc, NotPositiveDefiniteError) else f" ({backend.label}: {exc})"
        raise OptionError(
            f"sigma={sigma:g} is not safely below the smallest eigenvalue: L − (σ + {SHIFT_MARGIN:g}·s) M is "
            f"not positive definite{why}, so an eigenvalue lies below σ + {margin:.3g} (s = mean(diag L / "
            f"diag M) = {s:.3g}), and shift-invert would return the eigenvalues nearest σ instead of the "
            "smallest; pass "
            f"sigma <= {-margin:.3g} or leave it None (the default, {-DEFAULT_SHIFT * s:.3g})"
        ) from None
    log.info("eigs: sigma=%g is below the smallest eigenvalue (L − σM is positive definite)", sigma)
    return sigma


# --------------------------------------------------------------------------- solvers
def _norm1(A: sp.csr_array) -> float:
    """``‖A‖₁``, the largest absolute column sum, by a ``bincount`` of the entries (5x faster than abs)."""
    if not A.nnz:
        return 0.0
    C = sp.csr_array(A)
    return float(np.bincount(C.indices, weights=np.abs(C.data), minlength=C.shape[1]).max())


def backward_errors(L: sp.csr_array, M: sp.csr_array, lam: np.ndarray, phi: np.ndarray, *,
                    norms: tuple[float, float] | None = None) -> np.ndarray:
    """Normwise backward error of each eigenpair: ``‖Lφ − λMφ‖₁ / ((‖L‖₁ + |λ| ‖M‖₁) ‖φ‖₁)``.

    A value near machine epsilon means the pair is exact for a nearby problem
    (Higham & Higham, "Structured backward error and condition of generalized
    eigenvalue problems", SIAM J. Matrix Anal. Appl. 20(2), 1998).  ``norms``
    gives ``(‖L‖₁, ‖M‖₁)`` of the whole problem when ``L, M`` are a block of it
    (a connected component, whose eigenvectors are zero elsewhere).

    Parameters
    ----------
    L, M : (n, n) sparse array of float
        The stiffness and mass matrices of ``L φ = λ M φ``.
    lam : (k,) array of float
        The eigenvalues.
    phi : (n, k) array of float
        The eigenvectors, one per column (any scaling: the error is
        scale-free).
    norms : (float, float), optional
        ``(‖L‖₁, ‖M‖₁)`` to use instead of those of ``L`` and ``M``.

    Returns
    -------
    (k,) ndarray of float64
        The backward error of each pair (dimensionless; 0 for an exact pair).
    """
    return _backward_errors(L, M, lam, phi, norms, None)


def _backward_errors(L: sp.csr_array, M: sp.csr_array, lam: np.ndarray, phi: np.ndarray,
                     norms: tuple[float, float] | None, stiffness_times: np.ndarray | None) -> np.ndarray:
    """:func:`backward_errors`, with ``L φ`` taken from ``stiffness_times`` where given."""
    lam = np.asarray(lam, dtype=np.float64)
    residual, size = np.empty(lam.shape), np.empty(lam.shape)
    for cols in column_chunks(lam.size):
        x = phi[:, cols]
        Lx = L @ x if stiffness_times is None else stiffness_times[:, cols]
        residual[cols] = np.abs(Lx - (M @ x) * lam[cols]).sum(axis=0)
        size[cols] = np.abs(x).sum(axis=0)
    normL, normM = (_norm1(L), _norm1(M)) if norms is None else norms
    return _relative(residual, normL, normM, lam, size)



def _relative(residual: np.ndarray, normL: float, normM: float, lam: np.ndarray,
              size: np.ndarray) -> np.ndarray:
    return residual / np.maximum((normL + np.abs(lam) * normM) * size, np.finfo(float).tiny)


def _finished(lam: np.ndarray, phi: np.ndarray, M: sp.csr_array) -> tuple[np.ndarray, np.ndarray]:
    """Ascending eigenvalues; eigenvectors M-normalized (ARPACK's are, up to round-off) with fixed signs.

    ``phi`` is a solver's own array: it is changed in place (at n × k it is the largest array of the solve).
    """
    order = np.argsort(lam, kind="stable")
    if np.any(order != np.arange(order.size)):
        lam, phi = lam[order], phi[:, order]
    norms = np.empty(lam.shape)
    for cols in column_chunks(lam.size):
        norms[cols] = np.einsum("ij,ij->j", phi[:, cols], M @ phi[:, cols])
    phi /= np.sqrt(norms)
    return lam, fix_signs(phi, in_place=True)


def _arpack(p: _Problem, shifted: _ShiftInvert, k: int, v0: np.ndarray, *, tol: float | None = None,
            solve: Solve | None = None, ncv: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    n = p.n
    opinv = solve or shifted.solve
    OPinv = spla.LinearOperator((n, n), matvec=opinv, matmat=opinv, dtype=np.float64)
    try:
        return spla.eigsh(p.L, k=k, M=p.M, sigma=shifted.sigma, which="LM", OPinv=OPinv,
                          tol=p.tol if tol is None else tol, v0=v0, maxiter=p.iterations, ncv=ncv)
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(
            f"ARPACK converged on {len(exc.eigenvalues)} of {k} eigenpairs in {p.iterations} iterations; "
            "try a larger maxiter, a looser tol, a smaller k, or solver='dense' for small meshes",
            converged=len(exc.eigenvalues),
        ) from None


def _recover_missed(p: _Problem, shifted: _ShiftInvert, lam: np.ndarray, phi: np.ndarray):  # noqa: ANN202
    """Deflated checks until no eigenvalue below the k-th one was missed; found pairs are merged.

    Lanczos with a block of ``b`` vectors finds at most ``b`` copies of an
    exactly degenerate eigenvalue in exact arithmetic (one for ARPACK's
    single-vector Lanczos) and picks up further copies only through
    rounding, so on symmetric meshes (icospheres) it can return a later
    eigenvalue in place of a missed copy.  Each check runs ARPACK on the
    operator restricted to the M-orthogonal complement of the vectors found,
    where a missed copy is dominant.
    """
    n, k, M = p.n, p.k, p.M
    rounds = 0
    while n - k > 4 * GUARD + 10:
        phi = np.ascontiguousarray(phi / np.sqrt(np.einsum("ij,ij->j", phi, M @ phi)))
        # projections as (k, n) row blocks: one contiguous GEMV each
        phiT = np.ascontiguousarray(phi.T)
        MphiT = np.ascontiguousarray((M @ phi).T)

        def deflated(b, phiT=phiT, MphiT=MphiT):  # noqa: ANN001, ANN202
            # ARPACK only ever passes M x for x in the span of v0 and earlier outputs, all
            # M-orthogonal to Φ, so projecting the output alone keeps the iteration deflated
            y = shifted.solve(np.asarray(b).ravel())
            return y - phiT.T @ (MphiT @ y)

        v0 = p.rng.uniform(-1.0, 1.0, n)
        v0 -= phiT.T @ (MphiT @ v0)
        ncv = min(n - k - 1, 4 * GUARD + 8)
        top = np.max(lam)
        # detect with a loose tolerance (cheap); recompute accurately only when something was missed
        extra_lam, extra_phi = _arpack(p, shifted, GUARD, v0, tol=max(p.tol, CHECK_TOL), solve=deflated,
                                       ncv=ncv)
        rounds += 1
        if not np.any(extra_lam < top - 1e-6 * max(abs(top), 1.0)):
            break
        if p.tol < CHECK_TOL:
            extra_lam, extra_phi = _arpack(p, shifted, GUARD, v0, solve=deflated, ncv=ncv)
        missed = extra_lam < top - 1e-8 * max(abs(top), 1.0)
        if not missed.any() or rounds > k:  # the loose detection was a false alarm
            break
        log.info("eigs: %d eigenpair(s) below the %d-th were missed by Lanczos; merged", missed.sum(), k)
        lam = np.concatenate([lam, extra_lam[missed]])
        phi = np.concatenate([phi, extra_phi[:, missed]], axis=1)
        keep = np.argsort(lam)[:k]
        lam, phi = lam[keep], phi[:, keep]
    return lam, phi, rounds


def _block_fits(n: int, k: int) -> str | None:
    m = basis_size(k, BLOCK)
    return None if m + 2 * BLOCK < n else f"needs n > {m + 2 * BLOCK} for k = {k} (its basis); n = {n}"


def _factored(shifted: _ShiftInvert | None) -> _ShiftInvert:
    """The factorization a shift-invert solver runs with (the table walk passes one to every such solver)."""
    if shifted is None:
        raise MissingDependencyError("a shift-invert solver needs a factorization of L − σM; none was built")
    return shifted


def _run_block(p: _Problem, shifted: _ShiftInvert | None) -> _Pairs:
    """Block Lanczos, then the deflated check only if some eigenvalue came with ``b`` or more exact copies."""
    shifted = _factored(shifted)
    b, m = BLOCK, basis_size(p.k, BLOCK)
    check_allocation(f"the block Lanczos basis ({m + b} vectors of {p.n:,} unknowns)", 8.0 * (m + b) * p.n,
                     hint="ask for fewer pairs")
    theta, X, stats = block_lanczos(p.M, p.k, shifted.solve, block=b, basis=m,
                                    tol=max(p.tol, BLOCK_TOL_FLOOR), maxiter=p.iterations, rng=p.rng)
    # a final Rayleigh-Ritz step on L itself: Ritz values θ carry an absolute error of ε·θ_max = ε/|σ|,
    # which is a large relative error in λ = σ + 1/θ for the larger λ; Rayleigh quotients do not
    LX = p.L @ X.T
    lam, Y = np.linalg.eigh(_symmetric(X @ LX))
    phi = np.ascontiguousarray(X.T @ Y)
    Lphi: np.ndarray | None = LX @ Y  # for the backward errors: a product with L costs seconds on an ε-graph
    del LX
    rounds = 0
    scale = max(float(abs(lam).max()), 1.0)
    if max(len(g) for g in group_eigenvalues(np.sort(lam), rtol=1e-9, atol=1e-9 * scale)) >= b:
        lam, phi, rounds = _recover_missed(p, shifted, lam, phi)
        Lphi = None
    return _Pairs(lam, phi, {"deflation_rounds": rounds, "block": b, **stats}, Lphi)


def _bands_fits(n: int, k: int) -> str | None:
    kb = _band_size(k)
    m = basis_size(kb, BLOCK)
    if m + 2 * BLOCK < n and k < n // 2:
        return None
    return f"needs n > {max(m + 2 * BLOCK, 2 * k)} for k = {k}; n = {n}"


def _band_size(k: int) -> int:
    """Pairs one band computes: :data:`BAND` and a margin, or all ``k`` and a margin when that is fewer."""
    wanted = min(k, BAND)
    return wanted + max(BLOCK, math.ceil(BAND_MARGIN * wanted))


def _indefinite_backend(p: _Problem) -> FactorizationBackend:
    """The factorization with an ``LDLᵀ`` mode (inertia) to use: the first of the call's chain with one."""
    for backend in (*p.factorizations, *FACTORIZATION_BACKENDS.values()):
        if backend.indefinite is not None and backend.available:
            return backend
    raise MissingDependencyError("no symmetric indefinite factorization is importable")  # pragma: no cover


def _inertia_in_time(p: _Problem, backend: FactorizationBackend, sigma: float) -> Inertia:
    """``backend``'s ``LDLᵀ`` of ``L − σM`` with its inertia, started only when it fits in the time left."""
    indefinite = backend.indefinite
    if indefinite is None:  # _indefinite_backend picks only backends that have the mode
        raise MissingDependencyError(f"{backend.label} has no symmetric indefinite (LDLᵀ) mode")
    A = sp.csr_array(p.L - sigma * p.M)
    p.clock.check("before factorizing L − σM")
    if p.clock.limited:
        seconds, how = _estimate(A, indefinite, backend.growth)
        p.clock.afford(seconds, f"the {backend.label} LDLᵀ factorization of L − σM (n = {p.n:,})", how)
    return indefinite(A)


def _band(p: _Problem, solve: Solve, sigma: float, kb: int,
          nearest: bool) -> tuple[np.ndarray, np.ndarray, dict]:
    """The ``kb`` eigenpairs nearest ``sigma`` (above it unless ``nearest``), ascending.

    By block Lanczos and a Rayleigh–Ritz step.
    """
    b, m = BLOCK, basis_size(kb, BLOCK)
    check_allocation(f"the band's block Lanczos basis ({m + b} vectors of {p.n:,} unknowns)",
                     8.0 * (m + b) * p.n, hint="ask for fewer pairs")
    theta, X, stats = block_lanczos(p.M, kb, p.clock.timed(solve, "during the eigensolver's iterations"),
                                    block=b, basis=m, tol=max(p.tol, BAND_TOL_FLOOR), maxiter=p.iterations,
                                    rng=p.rng, nearest=nearest)
    lam, Y = np.linalg.eigh(_symmetric(X @ (p.L @ X.T)))  # Rayleigh-Ritz on L (see _run_block)
    return lam, np.ascontiguousarray(X.T @ Y), stats


def _cut(lam: np.ndarray, above: float, floor: float, scale: float) -> float | None:
    """A value between two computed eigenvalues, at the widest gap of the band's top half (above ``above``).

    Cutting in a gap keeps every cluster of (near-)degenerate eigenvalues in
    one band.  When the top half is one tight cluster, the band above
    ``floor`` (the last cut) is searched; None when no gap there is wider than
    :data:`BAND_GAP` (relative to the eigenvalue).
    """
    for values in (lam[lam > above][lam[lam > above].size // 2:], lam[lam > floor]):
        if values.size < 2:
            continue
        gaps = np.diff(values)
        j = int(np.argmax(gaps))
        if gaps[j] > BAND_GAP * max(abs(float(values[j])), 1e-12 * scale):
            return 0.5 * float(values[j] + values[j + 1])
    return None


def _missed_below(p: _Problem, solve: Solve, sigma: float, found: list[np.ndarray],
                  missing: int) -> tuple[np.ndarray, np.ndarray, dict]:
    """The ``missing`` eigenpairs below ``sigma`` that are M-orthogonal to ``found``.

    ``found`` holds ``n × c`` blocks of eigenvectors, together M-orthonormal.
    On the M-orthogonal complement of the pairs found, the eigenvalues
    below ``σ`` are exactly the missed ones, and ``−(L − σM)⁻¹ M`` has them
    as its only positive eigenvalues ``1/(σ − λ)``: block Lanczos for its
    largest finds them.  The projection ``Y − F Fᵀ M Y`` is applied block by
    block of ``F``, from ``M Y``: no copy of the pairs found (at k = 1,000 they
    are the largest arrays of the solve, and copies of them were its peak).
    """

    def project_out(Y: np.ndarray) -> np.ndarray:
        MY = p.M @ Y
        for F in found:
            Y -= F @ (F.T @ MY)
        return Y

    def deflated(B: np.ndarray) -> np.ndarray:
        return project_out(-solve(B))

    kb = missing  # the only positive eigenvalues: the rest are 0 (the deflated pairs) or negative (above σ)
    b, m = BLOCK, basis_size(kb, BLOCK)
    check_allocation(f"the complement search's basis ({m + b} vectors of {p.n:,} unknowns)",
                     8.0 * (m + b) * p.n)
    theta, X, stats = block_lanczos(p.M, kb, p.clock.timed(deflated, "during the eigensolver's iterations"),
                                    block=b, basis=m, tol=max(p.tol, BAND_TOL_FLOOR), maxiter=p.iterations,
                                    rng=p.rng)
    X = np.ascontiguousarray(project_out(np.ascontiguousarray(X[theta > 0].T)).T)  # the start block's part
    G = _symmetric(X @ (p.M @ X.T))
    w, U = np.linalg.eigh(G)
    X = (U[:, w > 0.5] / np.sqrt(w[w > 0.5])).T @ X
    lam, Y = np.linalg.eigh(_symmetric(X @ (p.L @ X.T)))
    below = lam < sigma
    return lam[below][:missing], np.ascontiguousarray(X.T @ Y[:, below][:, :missing]), stats


def _gathered(values: list[np.ndarray], vectors: list[np.ndarray], k: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` smallest of the bands' pairs, ascending, in one new array; each band's is freed once copied.

    Pairs found by a complement search come after their band, so the order is
    sorted here; copying band by band keeps the peak at the bands' vectors and
    one ``n × k`` array (a concatenation and a reordering would make two more).
    """
    lam = np.concatenate(values)
    order = np.argsort(lam, kind="stable")[:k]
    where = np.full(lam.size, -1, dtype=np.intp)  # each pair's column in the result (-1: beyond k)
    where[order] = np.arange(order.size)
    out = np.empty((vectors[0].shape[0], order.size))
    start = 0
    for i in range(len(vectors)):
        width = vectors[i].shape[1]
        dest = where[start : start + width]
        out[:, dest[dest >= 0]] = vectors[i][:, dest >= 0]
        vectors[i] = None  # type: ignore[call-overload]
        start += width
    return lam[order], out


def _run_bands(p: _Problem, shifted: _ShiftInvert | None) -> _Pairs:
    """Band-by-band shift-invert, each band certified by an inertia count (Sylvester's law of inertia).

    The first band is the block solver's, at the certified shift below every
    eigenvalue.  Each next band is centred at a shift ``σ`` about half a band
    above the last cut (from the eigenvalue density of the band before), where
    an ``LDLᵀ`` factorization of ``L − σM`` serves both as the shift-invert
    operator for the pairs nearest ``σ`` (block Lanczos on largest ``|θ|``) and
    as the proof: its negative pivots count the eigenvalues below ``σ``, which
    must equal the pairs kept below ``σ`` — none missed, none twice.  Bands are
    cut in gaps of the spectrum, so a degenerate cluster lies in one band.
    When the count exceeds the pairs found (Lanczos with a block of ``b``
    vectors can miss copies of an eigenvalue of more than ``b`` copies), the
    missed ones are the only eigenvalues below ``σ`` on the complement of
    those found, and a deflated search there finds them.  Memory is that of
    one band's basis, whatever ``k``.

    References
    ----------
    B. Vallet and B. Lévy, "Spectral geometry processing with manifold
    harmonics", Computer Graphics Forum 27(2), 251–260, 2008 (the bands).
    B. N. Parlett, "The Symmetric Eigenvalue Problem", SIAM, 1998, §3.3
    (counting eigenvalues by the inertia of ``L − σM``).
    """
    shifted = _factored(shifted)
    k, scale = p.k, p.scale
    backend = _indefinite_backend(p)
    kept_lam: list[np.ndarray] = []
    kept_vec: list[np.ndarray] = []
    count = 0  # pairs kept: every eigenvalue below `cut`, certified
    cut = -math.inf
    # the Cholesky at sigma: no eigenvalue below it
    sigma, solve, below, nearest = shifted.sigma, shifted.solve, 0, False
    totals = {"solves": 0, "restarts": 0, "bands": 0}
    kb = _band_size(k)
    while True:
        p.clock.check("between bands")
        lam, phi, stats = _band(p, solve, sigma, kb, nearest)
        totals["solves"] += stats["solves"]
        totals["restarts"] += stats["restarts"]
        inside = (lam >= cut) & (lam < sigma)
        missing = below - count - int(inside.sum())
        if missing > 0:  # Lanczos missed copies of a degenerate eigenvalue (more than a block of them)
            log.info("eigs: L − σM at sigma=%.6g has %d negative eigenvalues, %d fewer than the pairs found "
                     "below it: searching the complement", sigma, below, missing)
            found = [*kept_vec, phi[:, inside]]
            extra_lam, extra_phi, extra = _missed_below(p, solve, sigma, found, missing)
            del found
            totals["solves"] += extra["solves"]
            kept_lam.append(extra_lam)
            kept_vec.append(extra_phi)
            count += extra_lam.size
            missing -= extra_lam.size
        if missing != 0:
            raise ConvergenceError(
                f"the band at sigma={sigma:.6g} found {below - missing} eigenvalues below it, but the "
                f"inertia of L − σM counts {below}; try solver='block'", converged=count)
        totals["bands"] += 1
        if below >= k:  # every eigenvalue below sigma is known, and the k smallest are among them
            kept_lam.append(lam[inside])
            kept_vec.append(phi[:, inside])
            del phi
            lam_all, phi_all = _gathered(kept_lam, kept_vec, k)
            return _Pairs(lam_all, phi_all, {"block": BLOCK, **totals})
        nxt = _cut(lam, max(sigma, cut), cut, scale)
        if nxt is None:
            raise ConvergenceError(f"the band at sigma={sigma:.6g} has no gap in its upper half to cut at (a "
                                   f"cluster of {lam.size} near-equal eigenvalues?); try solver='block'",
                                   converged=count)
        take = (lam >= cut) & (lam < nxt)
        kept_lam.append(lam[take])
        kept_vec.append(phi[:, take])
        count += int(take.sum())
        cut = nxt
        # the next shift, at the eigenvalue density of this band: half a band above the cut, or (for the
        # last band) just above where the k-th eigenvalue should be, with twice the pairs so that it reaches
        # the cut
        width = float(lam[-1] - lam[0]) / max(lam.size - 1, 1)
        remaining = max(k - count, 0)
        if remaining > BAND // 2:
            wanted = min(remaining, BAND)
            sigma, kb = cut + 0.5 * wanted * width, _band_size(wanted)
        else:
            sigma, kb = cut + (remaining + BLOCK) * width, _band_size(2 * (remaining + BLOCK))
        for _ in range(BAND_TRIES):
            try:
                factored = _inertia_in_time(p, backend, sigma)
                break
            except NotPositiveDefiniteError:  # sigma on an eigenvalue (a perturbed pivot): move it a little
                sigma += 0.01 * width
        else:
            raise ConvergenceError(f"no shift near {sigma:.6g} could be factorized with a certified inertia",
                                   converged=count)
        solve, below, nearest = factored.solve, factored.negative, True


def _arpack_fits(n: int, k: int) -> str | None:
    return None if k < n - 1 else f"needs k < n - 1; n = {n}, k = {k}"


def _run_arpack(p: _Problem, shifted: _ShiftInvert | None) -> _Pairs:
    shifted = _factored(shifted)
    ncv = min(p.n, max(2 * p.k + 1, 20))  # eigsh's default
    check_allocation(f"ARPACK's Lanczos basis ({ncv} vectors of {p.n:,} unknowns)", 8.0 * ncv * p.n,
                     hint="ask for fewer pairs")
    lam, phi = _arpack(p, shifted, p.k, p.rng.uniform(-1.0, 1.0, p.n))
    lam, phi, rounds = _recover_missed(p, shifted, lam, phi)
    return _Pairs(lam, phi, {"deflation_rounds": rounds})


def _lobpcg_fits(n: int, k: int) -> str | None:
    # below five times its block SciPy's lobpcg hands the problem to a dense solver (with a warning)
    blocksize = k + max(10, k // 3)
    if 5 * blocksize < n:
        return None
    return f"needs n > {5 * blocksize} for k = {k} (5 times its block); n = {n}"


def _run_lobpcg(p: _Problem, shifted: _ShiftInvert | None) -> _Pairs:
    """LOBPCG preconditioned by smoothed-aggregation AMG (pyamg) on ``L + δM``.

    References
    ----------
    A. V. Knyazev, "Toward the optimal preconditioned eigensolver: locally
    optimal block preconditioned conjugate gradient method", SIAM J. Sci.
    Comput. 23(2), 517–541, 2001.  P. Vaněk, J. Mandel and M. Brezina,
    "Algebraic multigrid by smoothed aggregation for second and fourth order
    elliptic problems", Computing 56, 179–196, 1996.
    """
    pyamg = require("pyamg", "amg", purpose="the LOBPCG solver of eigs")
    n, k = p.n, p.k
    A = sp.csr_matrix(p.L + DEFAULT_SHIFT * p.scale * p.M)  # δ > 0 makes L + δM definite

    def setup(B: sp.csr_matrix):  # noqa: ANN202
        return pyamg.smoothed_aggregation_solver(sp.csr_matrix(B)).aspreconditioner(cycle="V")

    p.clock.check("before the AMG setup")
    if p.clock.limited:
        seconds, how = _estimate(sp.csr_array(A), setup, 1.2)
        p.clock.afford(seconds, f"the AMG setup (n = {n:,})", how)
    amg = setup(A)
    precondition = p.clock.timed(lambda b: amg @ b, "during LOBPCG")  # LOBPCG calls it every iteration
    P = spla.LinearOperator((n, n), matvec=precondition, matmat=precondition, dtype=np.float64)
    guard = max(10, k // 3)  # extra vectors: LOBPCG converges the lowest of its block first
    check_allocation(f"LOBPCG's blocks ({k + guard} vectors of {n:,} unknowns)", 8.0 * 12 * (k + guard) * n,
                     hint="ask for fewer pairs")
    X = p.rng.uniform(-1.0, 1.0, (n, k + guard))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # lobpcg warns on non-convergence; the residuals below decide
        lam, phi = spla.lobpcg(p.L, X, B=p.M, M=P, largest=False, tol=max(p.tol, 1e-10), maxiter=p.iterations)
    order = np.argsort(lam)[:k]
    lam, phi = lam[order], phi[:, order]
    good = backward_errors(p.L, p.M, lam, phi) < SOLVER_BACKENDS["lobpcg"].max_backward_error
    if not good.all():
        raise ConvergenceError(f"LOBPCG converged on {int(good.sum())} of {k} eigenpairs in {p.iterations} "
                               "iterations", converged=int(good.sum()))
    return _Pairs(lam, phi)


def _dense_fits(n: int, k: int) -> str | None:
    return None if k <= n else f"needs k <= n; n = {n}, k = {k}"


def _run_dense(p: _Problem, shifted: _ShiftInvert | None) -> _Pairs:
    n, k = p.n, p.k
    # L and M as dense arrays, LAPACK's copies of both (measured peak 2.1-2.7 n² doubles), and the vectors
    check_allocation(f"the dense eigensolver's matrices (n = {n:,})", 8.0 * (4 * n * n + 2 * n * k),
                     hint="ask for k <= n/2 pairs (a sparse solver) or name solver='block' or 'arpack'")
    if p.clock.limited and n > DENSE_LIMIT:  # LAPACK holds the GIL: estimate from a small dense problem
        m = 256
        start = time.perf_counter()
        sla.eigh(p.L[:m, :m].toarray(), p.M[:m, :m].toarray(), subset_by_index=(0, max(0, k * m // n - 1)))
        took = time.perf_counter() - start
        p.clock.afford(took * (n / m) ** 3, f"the dense eigensolver (n = {n:,})",
                       f"n = {m} took {took:.2g} s; time grows as n^3")
    try:
        lam, phi = sla.eigh(p.L.toarray(), p.M.toarray(), subset_by_index=(0, k - 1))
    except np.linalg.LinAlgError as exc:
        raise ConvergenceError(f"LAPACK failed ({exc}): the mass matrix is not positive definite") from None
    return _Pairs(lam, phi)


@dataclass(frozen=True)
class SolverBackend:
    """One eigensolver: an entry of :data:`SOLVER_BACKENDS`.

    Attributes
    ----------
    name : str
        The value of ``solver=`` that picks it.
    summary : str
        What it is, in a few words.
    shift_invert : bool
        Whether it needs a factorization of ``L − σM`` (see :data:`FACTORIZATION_BACKENDS`).
    cannot_solve : callable
        ``cannot_solve(n, k)``: why it cannot take ``k`` pairs of ``n`` unknowns, or None.
    chosen_by_auto : callable
        ``chosen_by_auto(n, k)``: whether ``solver="auto"`` takes it (the first in the table that does).
    run : callable
        ``run(problem, shift_invert) -> pairs`` (the second argument is None unless ``shift_invert``).
    max_backward_error : float
        A result with a larger backward error (and larger than ``TRUST_FACTOR · tol``) is not trusted.
    next : str or None
        Tried next when it fails (with ``fallback``).
    """

    name: str
    summary: str
    shift_invert: bool
    cannot_solve: Callable[[int, int], str | None]
    chosen_by_auto: Callable[[int, int], bool]
    run: Callable[[_Problem, _ShiftInvert | None], _Pairs]
    max_backward_error: float
    next: str | None


#: The eigensolvers, in the order ``solver="auto"`` considers them.
SOLVER_BACKENDS: dict[str, SolverBackend] = {
    b.name: b
    for b in (
        SolverBackend("dense", "LAPACK on dense matrices", False, _dense_fits,
                      lambda n, k: n <= DENSE_LIMIT or k > n // 2, _run_dense, 1e-8, None),
        SolverBackend("bands", "band-by-band block Lanczos, shift-invert, certified by inertia counts", True,
                      _bands_fits, lambda n, k: k >= BANDS_FROM, _run_bands, 1e-8, "block"),
        SolverBackend("block", "thick-restart block Lanczos, shift-invert", True, _block_fits,
                      lambda n, k: True, _run_block, 1e-8, "arpack"),
        SolverBackend("arpack", "ARPACK (scipy eigsh), shift-invert", True, _arpack_fits,
                      lambda n, k: True, _run_arpack, 1e-8, "lobpcg"),
        SolverBackend("lobpcg", "LOBPCG with an AMG preconditioner (pyamg)", False, _lobpcg_fits,
                      lambda n, k: False, _run_lobpcg, 1e-7, None),
    )
}
SOLVERS: tuple[str, ...] = ("auto", *SOLVER_BACKENDS)


def _chosen(solver: str, n: int, k: int, *, parts: bool = False) -> str:
    """The backend for ``k`` pairs of ``n`` unknowns: auto's choice, or the named one if it can take them.

    With ``parts`` (one component of several) a named solver that cannot take
    it gives way to the dense solver, which takes any small problem.
    """
    if solver == "auto":
        return next(b.name for b in SOLVER_BACKENDS.values()
                    if b.chosen_by_auto(n, k) and not b.cannot_solve(n, k))
    why = SOLVER_BACKENDS[solver].cannot_solve(n, k)
    if why is None:
        return solver
    if parts and SOLVER_BACKENDS["dense"].cannot_solve(n, k) is None:
        return "dense"
    raise OptionError(f"solver={solver!r} {why}: use 'auto', 'arpack' or 'dense'")


@dataclass
class _Solved:
    """Eigenpairs of one connected problem and how they were found."""

    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    solver: str
    factorization: str
    sigma: float | None
    details: dict[str, int]
    fallbacks: list[str]
    max_backward_error: float


def _solve_connected(p: _Problem, solver: str) -> _Solved:
    """Walk the solver table from ``solver`` (along ``next`` with ``fallback``) until a result is trusted."""
    attempts: list[str] = []
    failures: list[ConvergenceError | MissingDependencyError] = []
    factors: _Factors | None = None
    name: str | None = solver
    tried: set[str] = set()
    while name is not None and name not in tried:
        tried.add(name)
        backend = SOLVER_BACKENDS[name]
        nxt = backend.next if p.fallback else None
        if backend.cannot_solve(p.n, p.k) is not None:
            name = nxt
            continue
        p.clock.check(f"before trying {name}")
        shifted = None
        if backend.shift_invert:
            factors = factors or _Factors(p)
            shifted = factors.working(attempts)
            if shifted is None:  # no factorization works: no shift-invert solver can run
                name = nxt
                continue
        where = f" with {shifted.factorization} at sigma={shifted.sigma:.3g}" if shifted else ""
        try:
            pairs = backend.run(p, shifted)
        except TimeLimitError as exc:
            raise TimeLimitError(str(exc) + ("; before it: " + "; ".join(attempts) if attempts else ""),
                                 converged=exc.converged) from None
        except (ConvergenceError, MissingDependencyError) as exc:
            attempts.append(f"{name}{where}: {exc}")
            failures.append(exc)
            name = nxt
            continue
        worst = float(np.max(_backward_errors(p.L, p.M, pairs.eigenvalues, pairs.eigenvectors, None,
                                              pairs.stiffness_times), initial=0.0))
        trusted = max(backend.max_backward_error, TRUST_FACTOR * p.tol)
        if not worst <= trusted:  # NaN too
            attempts.append(f"{name}{where}: a backward error of {worst:.1e}, above {trusted:.0e}: "
                            "not trusted")
            failures.append(ConvergenceError(attempts[-1].split(": ", 1)[1]))
            name = nxt
            continue
        details = pairs.details
        lam, phi = _finished(pairs.eigenvalues, pairs.eigenvectors, p.M)
        del pairs  # its eigenvectors were finished in place
        return _Solved(lam, phi, name, shifted.factorization if shifted else
                       ("none (LAPACK)" if name == "dense" else "none (pyamg preconditioner)"),
                       shifted.sigma if shifted else None, details, attempts, worst)
    best = max((getattr(f, "converged", 0) for f in failures), default=0)
    if len(attempts) == 1 and failures and isinstance(failures[0], MissingDependencyError):
        raise failures[0]
    if len(attempts) == 1:
        raise ConvergenceError(str(failures[0]) if failures else attempts[0], converged=best)
    raise ConvergenceError(
        f"no eigensolver converged on {p.k} eigenpairs (best: {best}); tried: " + "; ".join(attempts)
        + ". Try a larger maxiter or time_limit, a looser tol, or a smaller k",
        converged=best,
    )


# --------------------------------------------------------------------------- components
@dataclass
class _Components:
    """The connected components of the operator's graph, and which have a zero eigenvalue."""

    count: int
    labels: np.ndarray  # (n,) component of each unknown
    members: list[np.ndarray]  # unknowns of each component, ascending
    zero_mode: np.ndarray  # (count,) bool: the constant is in the component's kernel (L 1 = 0)


def _components(L: sp.csr_array, M: sp.csr_array) -> _Components:
    diagonal_mass = M.nnz == M.shape[0] and np.all(M.indices == np.arange(M.shape[0]))
    graph = L if diagonal_mass else sp.csr_array((L != 0).astype(np.int8) + (M != 0).astype(np.int8))
    count, labels = csgraph.connected_components(graph, directed=False)
    if count == 1:
        return _Components(1, labels, [np.arange(L.shape[0])], np.array([True]))
    order = np.argsort(labels, kind="stable")
    members = np.split(order, np.cumsum(np.bincount(labels, minlength=count))[:-1])
    worst_sum = np.zeros(count)
    np.maximum.at(worst_sum, labels, np.abs(L @ np.ones(L.shape[0])))
    worst_diag = np.zeros(count)
    np.maximum.at(worst_diag, labels, np.abs(L.diagonal()))
    return _Components(count, labels, members, worst_sum <= 1e-10 * worst_diag)


def _pairs_wanted(comps: _Components, k: int) -> np.ndarray:
    """How many of each component's smallest pairs can be among the ``k`` smallest of all.

    Every other component with a zero eigenvalue contributes one pair at 0,
    the least an operator that is positive semi-definite can have, so a
    component contributes at most ``k − (zero-mode components besides it)``.
    """
    sizes = np.array([m.size for m in comps.members])
    zeros = int(comps.zero_mode.sum())
    bound = k - zeros + comps.zero_mode.astype(int)
    capped = np.minimum(sizes, bound)
    return np.where(comps.zero_mode, np.maximum(capped, 1), np.clip(capped, 0, None))


def _batched_dense(L: sp.csr_array, M: sp.csr_array, members: list[np.ndarray]):  # noqa: ANN202
    """All eigenpairs of equally sized small components at once.

    Returns ``(g, s)`` ascending values, ``(g, s, s)`` M-orthonormal vectors
    with fixed signs, and the ``(g, s)`` 1-norms of their residuals.
    """
    g, s = len(members), members[0].size
    idx = np.concatenate(members)
    blocks = []
    for A in (L, M):
        sub = sp.coo_array(A[idx][:, idx])
        dense = np.zeros((g, s, s))
        dense[sub.row // s, sub.row % s, sub.col % s] = sub.data
        blocks.append(dense)
    Lb, Mb = blocks
    try:
        C = np.linalg.cholesky(Mb)  # M = C Cᵀ: the standard problem C⁻¹ L C⁻ᵀ y = λ y, φ = C⁻ᵀ y
    except np.linalg.LinAlgError:
        raise ConvergenceError("the mass matrix of a small component is not positive definite") from None
    Ci = np.linalg.solve(C, np.broadcast_to(np.eye(s), (g, s, s)))
    w, Y = np.linalg.eigh(_symmetric_batch(Ci @ Lb @ np.swapaxes(Ci, 1, 2)))
    phi = np.swapaxes(Ci, 1, 2) @ Y  # M-orthonormal, ascending
    residual = np.abs(Lb @ phi - (Mb @ phi) * w[:, None, :]).sum(axis=1)
    signs = np.sign(np.take_along_axis(phi, np.abs(phi).argmax(axis=1)[:, None, :], axis=1))
    return w, phi * np.where(signs == 0, 1.0, signs), residual


def _symmetric_batch(A: np.ndarray) -> np.ndarray:
    return 0.5 * (A + np.swapaxes(A, 1, 2))


def _solve_components(p: _Problem, solver: str, comps: _Components) -> _Solved:
    """Each component on its own (exact: the problem is block diagonal), merged: the ``k`` smallest of all.

    Every pair's backward error is computed on its component with the whole
    problem's norms (the eigenvector is zero elsewhere): no product with the
    ``n × k`` merged eigenvectors.
    """
    n, k = p.n, p.k
    wanted = _pairs_wanted(comps, k)
    norms = (_norm1(p.L), _norm1(p.M))
    values: list[np.ndarray] = []
    errors: list[np.ndarray] = []
    vectors: list[tuple[np.ndarray, np.ndarray]] = []  # (unknowns, their (size, j) eigenvector block)
    largest: _Solved | None = None
    fallbacks: list[str] = []
    small: dict[int, list[int]] = {}
    # the constant modes of all components at once (the matrices are block diagonal by component)
    L1, M1 = p.L @ np.ones(n), p.M @ np.ones(n)
    mass = np.bincount(comps.labels, weights=M1, minlength=comps.count)
    constant_lam = np.bincount(comps.labels, weights=L1, minlength=comps.count) / mass
    constant_residual = np.bincount(comps.labels, weights=np.abs(L1 - constant_lam[comps.labels] * M1),
                                    minlength=comps.count) / np.sqrt(mass)
    for c in np.argsort([-m.size for m in comps.members], kind="stable"):
        idx, kc = comps.members[c], int(wanted[c])
        if kc == 0:
            continue
        if comps.zero_mode[c] and kc == 1:  # the constant, exactly: no solve
            values.append(constant_lam[c : c + 1])
            errors.append(_relative(constant_residual[c : c + 1], *norms, constant_lam[c : c + 1],
                                    np.array([idx.size / math.sqrt(mass[c])])))
            vectors.append((idx, np.full((idx.size, 1), 1.0 / math.sqrt(mass[c]))))
            continue
        if idx.size <= SMALL_COMPONENT and largest is not None:
            small.setdefault(idx.size, []).append(c)
            continue
        p.clock.check("between components")
        part = p.part(sp.csr_array(p.L[idx][:, idx]), sp.csr_array(p.M[idx][:, idx]), kc)
        solved = _solve_connected(part, _chosen(solver, idx.size, kc, parts=True))
        if largest is None:
            largest = solved
        else:
            fallbacks += [f"component of {idx.size} unknowns: {a}" for a in solved.fallbacks]
        values.append(solved.eigenvalues)
        errors.append(backward_errors(part.L, part.M, solved.eigenvalues, solved.eigenvectors, norms=norms))
        vectors.append((idx, solved.eigenvectors))
    for size, cs in small.items():
        p.clock.check("between components")
        batch = max(1, 2**21 // size**2)  # bounded memory per batch
        for start in range(0, len(cs), batch):
            chunk = cs[start : start + batch]
            w, Y, residual = _batched_dense(p.L, p.M, [comps.members[c] for c in chunk])
            for j, c in enumerate(chunk):
                kc = wanted[c]
                values.append(w[j, :kc])
                errors.append(_relative(residual[j, :kc], *norms, w[j, :kc],
                                        np.abs(Y[j, :, :kc]).sum(axis=0)))
                vectors.append((comps.members[c], Y[j, :, :kc]))
    lam_all = np.concatenate(values)
    owner = np.repeat(np.arange(len(values)), [v.size for v in values])
    column = np.concatenate([np.arange(v.size) for v in values])
    chosen = np.argsort(lam_all, kind="stable")[:k]
    phi = np.zeros((n, k))
    for j, i in enumerate(chosen):
        idx, block = vectors[owner[i]]
        phi[idx, j] = block[:, column[i]]
    worst = float(np.max(np.concatenate(errors)[chosen], initial=0.0))
    if largest is None:  # every component was a constant or small
        return _Solved(lam_all[chosen], phi, "dense", "none (LAPACK)", None, {}, fallbacks, worst)
    return _Solved(lam_all[chosen], phi, largest.solver, largest.factorization, largest.sigma,
                   largest.details, largest.fallbacks + fallbacks, worst)


# --------------------------------------------------------------------------- eigs
def _checked_operator(op: object) -> tuple[sp.csr_array, sp.csr_array, np.ndarray]:
    if not isinstance(op, LaplaceOperator):
        raise OptionError(
            f"eigs needs a LaplaceOperator (a stiffness and a mass matrix); "
            f"{getattr(op, 'name', type(op).__name__)!r} is a {type(op).__name__}, which has apply() only"
            + (f": {op.reason}" if hasattr(op, "reason") else "")
        )
    L, M, interior = op.restricted()
    for name, A in (("stiffness", L), ("mass", M)):
        bad = ~np.isfinite(A.data)
        if bad.any():
            raise OptionError(f"the operator's {name} matrix has {int(bad.sum())} entries that are NaN or "
                              "infinite")
    d = M.diagonal()
    if not np.all(d > 0):  # a vertex in no face has no area: the generalized problem is singular there
        where = interior[np.flatnonzero(~(d > 0))]
        raise MeshError(f"the operator's mass matrix is not positive definite: vertices "
                        f"{describe_indices(where)} have no positive mass (used by no face?); drop them with "
                        "spmorph.geometry.clean(mesh)", vertices=where)
    return L, M, interior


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
    blas_threads: int | None = None,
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
        for small problems, block otherwise, with the fallbacks below.  The
        table :data:`SOLVER_BACKENDS` holds them.
    factorization : {"auto", "cholmod", "cholespy", "scikit-sparse", "superlu"}
        The sparse factorization of ``L − σM`` (see :func:`factorize`).
    sigma : float, optional
        The shift of the shift-invert solvers; default slightly below zero,
        ``−1e-5 · s`` with ``s = mean(diag L / diag M)``.  Any shift must lie
        below every eigenvalue, or shift-invert returns those nearest it
        instead of the smallest: a shift above ``−1e-7 · s`` is used only if
        ``L − (σ + 1e-7 · s) M`` is positive definite (a Dirichlet operator
        can take ``sigma=0``), and otherwise refused with an
        :class:`~spmorph.errors.OptionError` that says why.
    tol : float
        Relative residual of the shift-inverted problem at which a pair has
        converged, ``‖T x − θ x‖_M ≤ tol · θ`` (ARPACK's criterion; the
        backward error of the result is about ``tol`` or smaller); in
        ``[0, 1]``.  The block solver does not go below
        :data:`BLOCK_TOL_FLOOR`; ``0`` means machine precision for ARPACK
        and that floor for the block solver.
    maxiter : int, optional
        Restarts (ARPACK: iterations) allowed, ``>= 1`` (default ``max(1000, 10 k)``).
    rng : int or Generator
        Seeds the starting vectors, so results are reproducible.
    blas_threads : int, optional
        BLAS threads during the solve; None (the default) leaves the
        environment's setting (``OMP_NUM_THREADS`` and the like).  One thread
        suits a process that runs several solves side by side (the batch
        workers set it): the Lanczos vector work is memory-bound, and BLAS
        threads spinning beside other processes made it 2–4× slower on two
        cores.
    time_limit : float, optional
        Seconds the whole call may take (factorizations, iterations, dense
        solves, fallbacks), ``> 0``; past them a
        :class:`~spmorph.errors.TimeLimitError`.  Steps that cannot be
        interrupted (a CHOLMOD or SuperLU factorization, the AMG setup, a
        dense solve) are timed first on a small probe (about 0.02 s) and
        extrapolated, and started only when 1.5 times the estimate fits in
        the time left.  The estimates were 1.1–1.3× the CHOLMOD
        factorization's time at 41k–655k vertices on an idle machine and
        0.7–1.0× under load; a step that runs longer than 1.5 times its
        estimate can overrun the limit by the difference.
    fallback : bool, optional
        When the factorization or the solver fails, try the next of: a
        shift 100 times further below zero, SuperLU instead of CHOLMOD, the
        next solver of the table (block → ARPACK → LOBPCG with an AMG
        preconditioner, if pyamg is installed); ``solver.fallbacks`` lists
        what failed.  Default: on for ``solver="auto"``, off when a solver
        is named.

    Returns
    -------
    Spectrum
        Ascending eigenvalues; M-orthonormal eigenvectors (``Φᵀ M Φ = I``)
        with deterministic signs; ``spectrum.solver`` is a
        :class:`~spmorph.spectral.SolverInfo` (the method, the factorization,
        the shift, the time and the largest backward error, see
        :func:`backward_errors`).

    Raises
    ------
    OptionError
        For an argument of the wrong type or out of range (an operator with
        NaN entries too), or a shift not below the smallest eigenvalue.
    MeshError
        When vertices have no mass (used by no face), naming them.
    ConvergenceError
        When the solver (and every fallback) stops early; says what was
        tried, how many pairs converged and what to try next.
    TimeLimitError
        When ``time_limit`` is spent, or a step would not fit in what is left.
    ResourceLimitError
        When the eigenvectors (or the dense solver's matrices) would need
        more memory than ``SPMORPH_MAX_BYTES``.

    Notes
    -----
    Every result is checked: a pair whose backward error exceeds ``1e-8``
    (LOBPCG: ``1e-7``) and ``1000 · tol`` is not trusted, and counts as a
    failure of that solver.

    Lanczos with a block of ``b`` vectors finds at most ``b`` copies of an
    exactly degenerate eigenvalue (ARPACK: ``b = 1``) and can return a later
    eigenvalue in place of a missed copy, as on symmetric meshes such as
    icospheres.  A deflated check (a small ARPACK run on the M-orthogonal
    complement of the found eigenvectors, where a missed copy is dominant)
    recovers them; it runs after ARPACK always, and after the block solver
    when some eigenvalue came with ``b`` or more copies.  The number of
    rounds is ``solver.deflation_rounds``.

    An operator whose graph has several connected components (a scan with
    debris) is solved one component at a time, which is exact (the problem
    is block diagonal): each component contributes at most as many pairs as
    can be among the ``k`` smallest, components of up to
    :data:`SMALL_COMPONENT` unknowns are solved together by batched LAPACK,
    and a note is logged (at INFO level) that the first of them are zero.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(3))
    >>> spec = spmorph.eigs(op, k=9)
    >>> np.round(spec.eigenvalues, 2) + 0.0   # l(l+1) = 0, 2 (×3), 6 (×5), a little low on a coarse mesh
    array([0.  , 2.  , 2.  , 2.  , 5.97, 5.97, 5.97, 5.97, 5.97])
    >>> spec.solver.solver, spec.solver.k
    ('block', 9)
    """
    check_choice("solver", solver, ("auto", *SOLVER_BACKENDS))
    k = check_integer("k", k, minimum=1)
    sigma = None if sigma is None else check_number("sigma", sigma)
    tol = check_number("tol", tol, minimum=0.0, maximum=1.0)
    maxiter = None if maxiter is None else check_integer("maxiter", maxiter, minimum=1)
    generator = check_rng("rng", rng)
    if blas_threads is not None:
        blas_threads = check_integer("blas_threads", blas_threads, minimum=1)
    time_limit = None if time_limit is None else check_positive("time_limit", time_limit)
    if fallback is not None and not isinstance(fallback, bool | np.bool_):
        raise OptionError(f"fallback must be True, False or None; got {fallback!r}")
    fallback = solver == "auto" if fallback is None else bool(fallback)
    factorizations = _factorization_chain(factorization, fallback)
    clock = _Clock(time_limit)
    L, M, interior = _checked_operator(op)
    n = L.shape[0]
    if not k < n:
        raise OptionError(f"k must satisfy 1 <= k < n = {n} (unknowns); got {k}")
    problem = _Problem(L, M, k, tol, maxiter, generator, clock, fallback, sigma, factorizations)
    if blas_threads is None:
        return _eigs(op, problem, solver, interior)
    from threadpoolctl import threadpool_limits

    with threadpool_limits(blas_threads, user_api="blas"):
        return _eigs(op, problem, solver, interior)


def _eigs(op: LaplaceOperator, p: _Problem, solver: str, interior: np.ndarray) -> Spectrum:
    n, k = p.n, p.k
    comps = _components(p.L, p.M)
    hint = ""
    if comps.count > 1:
        zeros = int(comps.zero_mode.sum())
        log.info("eigs: the operator has %d connected components, so its first %d eigenvalues are zero (one "
                 "constant mode per component): of the k = %d pairs asked for, %d are non-zero",
                 comps.count, zeros, k, max(k - zeros, 0))
        hint = (f"the operator has {comps.count:,} connected components, one zero eigenvalue each: remove "
                "the small ones first (keep the faces of the largest component, by mesh.component_labels; "
                "spmorph.geometry.clean then drops the unused vertices)")
    # the eigenvectors and the Spectrum's copy (each solver checks its own workspace)
    check_allocation(f"{k:,} eigenvectors of {n:,} unknowns", 16.0 * n * k,
                     hint=hint or "ask for fewer pairs")
    if comps.count == 1:
        solved = _solve_connected(p, _chosen(solver, n, k))
    else:
        solved = _solve_components(p, solver, comps)
    lam, phi = solved.eigenvalues, solved.eigenvectors  # ascending, M-orthonormal, with fixed signs
    info = SolverInfo(
        solver=solved.solver, factorization=solved.factorization, k=k, sigma=solved.sigma,
        tol=None if solved.solver == "dense" else p.tol, max_backward_error=solved.max_backward_error,
        seconds=time.perf_counter() - p.clock.start,
        deflation_rounds=solved.details.get("deflation_rounds", 0),
        solves=solved.details.get("solves"), restarts=solved.details.get("restarts"),
        block=solved.details.get("block"), bands=solved.details.get("bands"), components=comps.count,
        fallbacks=tuple(solved.fallbacks),
    )
    log.debug("eigs: %s", info)
    if interior.size != op.n:
        full = np.zeros((op.n, k))
        full[interior] = phi
        phi = full
        mass = op.mass
    else:
        mass = p.M
    return Spectrum(lam, phi, mass, op.name, dict(op.parameters), info, op.n_vertices)

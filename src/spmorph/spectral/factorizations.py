"""Sparse factorizations of symmetric matrices, as a table: PARDISO, CHOLMOD or SuperLU.

:data:`FACTORIZATION_BACKENDS` holds one entry per backend (the module it
needs, how to build it, how its time grows, what to try next);
:func:`factorize` builds one.  Every backend certifies definiteness: CHOLMOD
and PARDISO's Cholesky fail on a matrix that is not positive definite, and
SuperLU (which needs no definiteness) has its inertia checked.
:func:`inertia` counts the negative eigenvalues of a symmetric matrix from
an ``LDLᵀ`` factorization (PARDISO's symmetric indefinite mode, or SuperLU;
Sylvester's law of inertia), which is how the band-by-band eigensolver
proves that no eigenvalue was missed.  :func:`estimate_seconds` times a
backend on a small patch of a large matrix,
for time limits: CHOLMOD holds the GIL and cannot be interrupted.
"""

from __future__ import annotations

import importlib
import os
import time
import weakref
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import MissingDependencyError, OptionError, SpmorphError, check_choice

__all__ = ["FactorizationBackend", "FACTORIZATION_BACKENDS", "FACTORIZATIONS", "factorize",
           "estimate_seconds", "inertia", "Inertia", "NotPositiveDefiniteError", "PROBE_SIZE"]

Factorization = Literal["auto", "pardiso", "cholmod", "cholespy", "scikit-sparse", "superlu"]
Solve = Callable[[np.ndarray], np.ndarray]

#: Unknowns of the probe whose timing estimates a large factorization's (only under a ``time_limit``).
PROBE_SIZE = 4096


class NotPositiveDefiniteError(SpmorphError, ValueError):
    """The matrix handed to :func:`factorize` is not (numerically) positive definite."""


def _importable(module: str) -> bool:
    if module == "pypardiso":
        _name_mkl_runtime()
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True


def _cholespy(A: sp.csr_array) -> Solve:
    import cholespy

    A = sp.csr_array(A)
    A.sort_indices()
    try:
        solver = cholespy.CholeskySolverD(
            A.shape[0], A.indptr.astype(np.int32), A.indices.astype(np.int32), A.data.astype(np.float64),
            cholespy.MatrixType.CSR,
        )
    except ValueError as exc:  # cholespy's only report of a failed Cholesky factorization
        raise NotPositiveDefiniteError(str(exc).rstrip("!.")) from None

    def solve(b: np.ndarray) -> np.ndarray:
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        solver.solve(b, x)
        return x

    return solve


def _scikit_sparse(A: sp.csr_array) -> Solve:
    from sksparse.cholmod import CholmodNotPositiveDefiniteError, cholesky

    try:
        return cholesky(sp.csc_matrix(A))
    except CholmodNotPositiveDefiniteError as exc:
        raise NotPositiveDefiniteError(str(exc)) from None


@dataclass(frozen=True)
class Inertia:
    """A factorization of a symmetric ``A`` with its inertia: ``solve(B) = A⁻¹ B``, ``negative`` eigenvalues.

    Attributes
    ----------
    solve : callable
        ``solve(B) -> A⁻¹ B`` for an ``(n,)`` or ``(n, c)`` array ``B``.
    negative : int
        The number of negative eigenvalues of ``A`` (negative pivots of its ``LDLᵀ``).
    label : str
        The factorization's name, as :class:`SolverInfo` records it.
    """

    solve: Solve
    negative: int
    label: str


def _superlu_ldl(A: sp.csr_array) -> Inertia:
    lu = spla.splu(sp.csc_matrix(A), permc_spec="COLAMD", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    # with symmetric pivoting P A Pᵀ = L U = L D Lᵀ, D = diag U: by Sylvester's law of inertia A has as many
    # negative eigenvalues as D has negative entries; a row interchange leaves the count uncertified
    if not np.array_equal(lu.perm_r, lu.perm_c):
        raise NotPositiveDefiniteError("SuperLU pivoted off the diagonal, so the inertia is not certified")
    pivots = lu.U.diagonal()
    if not np.all(np.isfinite(pivots)) or np.any(pivots == 0):
        raise NotPositiveDefiniteError("SuperLU met a zero pivot: the matrix is singular")
    return Inertia(lu.solve, int(np.sum(pivots < 0)), "superlu (COLAMD)")


def _superlu(A: sp.csr_array) -> Solve:
    factored = _superlu_ldl(A)
    if factored.negative:
        raise NotPositiveDefiniteError(f"{factored.negative} of SuperLU's pivots are not positive")
    return factored.solve


def _name_mkl_runtime() -> None:
    """Name MKL's runtime in ``PYPARDISO_MKL_RT`` from the mkl wheel's file list, before pypardiso's import.

    Its import makes a handle, which otherwise globs the environment's folders
    for the library (0.35 s of the 0.62 s import, measured); left to that
    search where the wheel lists no loadable library.
    """
    if "PYPARDISO_MKL_RT" in os.environ:
        return
    import ctypes
    from importlib.metadata import PackageNotFoundError, distribution

    try:
        files = distribution("mkl").files or []
    except PackageNotFoundError:
        return
    runtimes = (f for f in files if f.name.startswith(("libmkl_rt.", "mkl_rt.")))
    for file in sorted(runtimes, key=lambda f: len(f.name)):
        path = os.path.realpath(str(file.locate()))
        try:
            ctypes.CDLL(path)
        except OSError:
            continue
        os.environ["PYPARDISO_MKL_RT"] = path
        return


def _pardiso_solver(pypardiso, mtype: int = -2):  # noqa: ANN001, ANN202
    """A new PARDISO handle of matrix type ``mtype`` (-2 real symmetric indefinite, 2 positive definite).

    pypardiso searches the environment's folders for MKL's library at every
    handle it makes (0.6 s each, measured; its import makes one) unless
    ``PYPARDISO_MKL_RT`` names it: the library its import found is named
    there for the handles after it.
    """
    if "PYPARDISO_MKL_RT" not in os.environ:
        imported = getattr(getattr(pypardiso, "scipy_aliases", None), "pypardiso_solver", None)
        path = getattr(getattr(imported, "libmkl", None), "_name", None)
        if path:
            os.environ["PYPARDISO_MKL_RT"] = path
    return pypardiso.PyPardisoSolver(mtype=mtype)


def _pardiso_ldl(A: sp.csr_array) -> Inertia:
    """MKL PARDISO's symmetric indefinite ``LDLᵀ`` (supernodal, METIS ordering) through pypardiso.

    Bunch–Kaufman pivoting inside supernodes keeps it stable on indefinite
    matrices; a pivot it had to perturb (a numerically singular ``A``) leaves
    the inertia uncertified, and the factorization is refused.  Iterative
    refinement is off: the eigensolvers need ``A⁻¹ B`` to the factor's own
    accuracy, and each refinement step costs another solve.

    References
    ----------
    O. Schenk and K. Gärtner, "Solving unsymmetric sparse systems of linear
    equations with PARDISO", Future Generation Computer Systems 20(3),
    475–487, 2004.  J. R. Bunch and L. Kaufman, "Some stable methods for
    calculating inertia and solving symmetric linear systems", Mathematics of
    Computation 31(137), 163–179, 1977.
    """
    # user values, METIS, no refinement, 1e-8 pivot perturbation, Bunch-Kaufman pivoting
    solve, solver = _pardiso_factor(A, -2, ((1, 1), (2, 2), (8, 0), (10, 8), (21, 1)))
    perturbed, negative = int(solver.get_iparm(14)), int(solver.get_iparm(23))
    if perturbed:
        raise NotPositiveDefiniteError(f"PARDISO perturbed {perturbed} pivots (a numerically singular "
                                       "matrix), so the inertia is not certified")
    return Inertia(solve, negative, "pardiso (MKL)")


def _pardiso_factor(A: sp.csr_array, mtype: int, iparm: tuple[tuple[int, int], ...]) -> tuple[Solve, Any]:
    """PARDISO's factorization of ``A`` as matrix type ``mtype`` with ``iparm``: the solve and the handle.

    The handle is pypardiso's solver object (pypardiso ships no type information).
    """
    import pypardiso

    n = A.shape[0]
    upper = _upper_triangle(sp.csr_array(A))
    upper.sort_indices()
    missing = np.flatnonzero(np.diff(upper.indptr) == 0)
    if missing.size:  # PARDISO needs every diagonal entry stored (an empty row crashes it)
        upper = sp.csr_matrix(upper + sp.diags_array(np.zeros(n)).tocsr())
        upper.sort_indices()
    solver = _pardiso_solver(pypardiso, mtype)
    for parameter, value in iparm:
        solver.set_iparm(parameter, value)
    try:
        solver.factorize(upper)
    except pypardiso.pardiso_wrapper.PyPardisoError as exc:
        if mtype == 2 and getattr(exc, "value", None) == -4:  # a pivot that is not positive
            raise NotPositiveDefiniteError("PARDISO's Cholesky factorization met a pivot that is not "
                                           "positive: the matrix is not positive definite") from None
        raise NotPositiveDefiniteError(f"PARDISO failed: {exc}") from None

    def solve(b: np.ndarray) -> np.ndarray:
        return solver.solve(upper, np.asarray(b, dtype=np.float64))

    # MKL keeps the factor until told to release it: do so when the last reference to the solve goes
    weakref.finalize(solve, solver.free_memory, True)
    return solve, solver


def _upper_triangle(A: sp.csr_array) -> sp.csr_matrix:
    """The entries of ``A`` on and above the diagonal, in CSR order (a mask: 6x less CPU than ``sp.triu``)."""
    if not A.has_canonical_format:
        A = A.copy()
        A.sum_duplicates()
    n = A.shape[0]
    rows = np.repeat(np.arange(n, dtype=A.indices.dtype), np.diff(A.indptr))
    keep = A.indices >= rows
    indptr = np.zeros(n + 1, dtype=A.indptr.dtype)
    np.cumsum(np.bincount(rows[keep], minlength=n), out=indptr[1:])
    return sp.csr_matrix((A.data[keep], A.indices[keep], indptr), shape=A.shape)


def _pardiso(A: sp.csr_array) -> Solve:
    """PARDISO's supernodal Cholesky factorization (matrix type 2, METIS ordering, no iterative refinement).

    For the positive definite ``L − σM`` of shift-invert: 15 % faster to
    factorize and solve with than the ``LDLᵀ`` of :func:`_pardiso_ldl`
    (100,000-point Burago operator, one thread, measured), and it fails on a
    pivot that is not positive, which certifies definiteness.
    """
    solve, _ = _pardiso_factor(A, 2, ((1, 1), (2, 2), (8, 0)))  # user values, METIS, no refinement
    return solve


@dataclass(frozen=True)
class FactorizationBackend:
    """A factorization of symmetric positive definite matrices: one entry of :data:`FACTORIZATION_BACKENDS`.

    Attributes
    ----------
    name : str
        The value of ``factorization=`` that picks it.
    label : str
        How :class:`SolverInfo` names it.
    family : str
        ``"cholmod"`` for the CHOLMOD packages (``factorization="cholmod"`` takes the first
        installed).
    module : str
        The module it needs; ``install`` says how to get it.
    build : callable
        ``build(A) -> solve`` with ``solve(B) = A⁻¹ B``; raises when ``A`` is not positive definite.
    indefinite : callable or None
        ``indefinite(A) -> Inertia`` for a symmetric indefinite ``A`` (an ``LDLᵀ`` whose negative
        pivots count its negative eigenvalues), or None when the backend has no such mode (CHOLMOD's
        ``LLᵀ`` through cholespy).
    growth : float
        Its time grows about as ``n ** growth`` on surface meshes, from a probe of
        :data:`PROBE_SIZE` unknowns to the whole (measured 1.35–1.38 for CHOLMOD, 0.86–1.10 for
        PARDISO and 1.66–1.88 for SuperLU, icospheres of 41k–655k vertices): a ``time_limit``
        refuses a factorization whose estimate does not fit.
    next : str or None
        Tried next when it fails (with ``fallback``).
    """

    name: str
    label: str
    family: str
    module: str
    install: str
    build: Callable[[sp.csr_array], Solve]
    growth: float
    next: str | None
    indefinite: Callable[[sp.csr_array], Inertia] | None = None

    @property
    def available(self) -> bool:
        """Whether :attr:`module` can be imported here."""
        return _importable(self.module)


#: The sparse factorizations, in order of preference for ``factorization="auto"``: PARDISO's supernodal
#: ``LDLᵀ`` factorized icospheres of 163,842 and 655,362 vertices in 0.39× and 0.23× the time of
#: cholespy's simplicial CHOLMOD (one thread each, measured), and with it 50 pairs of a 100,000-point
#: Burago operator (85 neighbours a point) took 0.43× the time (37 s, 86 s).  Its growth 1.1 (measured
#: 0.86–1.10 from the probe to icospheres of 41k–655k vertices) put its time-limit estimates at 1.0–1.07×
#: the measured factorization at 163,842 and 655,362 vertices, 1.7× at 40,962.
FACTORIZATION_BACKENDS: dict[str, FactorizationBackend] = {
    b.name: b
    for b in (
        FactorizationBackend("pardiso", "pardiso (MKL)", "pardiso", "pypardiso",
                             'pip install "spmorph[pardiso]"', _pardiso, 1.1, "cholespy", _pardiso_ldl),
        FactorizationBackend("cholespy", "cholmod (cholespy)", "cholmod", "cholespy", "pip install cholespy",
                             _cholespy, 1.4, "superlu"),
        FactorizationBackend("scikit-sparse", "cholmod (scikit-sparse)", "cholmod", "sksparse.cholmod",
                             "pip install scikit-sparse (with SuiteSparse)", _scikit_sparse, 1.4, "superlu"),
        FactorizationBackend("superlu", "superlu (COLAMD)", "superlu", "scipy.sparse.linalg",
                             "pip install scipy", _superlu, 1.9, None, _superlu_ldl),
    )
}
FACTORIZATIONS: tuple[str, ...] = ("auto", "cholmod", *FACTORIZATION_BACKENDS)


def inertia(A: sp.csr_array, method: Factorization = "auto") -> Inertia:
    """An ``LDLᵀ`` of a sparse symmetric (indefinite) ``A`` with its count of negative eigenvalues.

    By Sylvester's law of inertia the number of negative pivots of
    ``P A Pᵀ = L D Lᵀ`` is the number of negative eigenvalues of ``A``; for
    ``A = L − τM`` (``M`` positive definite) it is the number of eigenvalues
    of ``L φ = λ M φ`` below ``τ``.  ``"auto"`` takes the first backend of
    :data:`FACTORIZATION_BACKENDS` that has an indefinite mode and is
    installed (PARDISO, else SuperLU).

    Parameters
    ----------
    A : (n, n) sparse array of float
        Symmetric; only its values matter, not which triangle is stored.
    method : {"auto", "pardiso", "superlu"}, default "auto"
        The backend; one without an indefinite mode (CHOLMOD) is refused.

    Returns
    -------
    Inertia
        The solve with the factor, the count of negative eigenvalues and the
        backend's label.

    Raises
    ------
    OptionError
        When ``method`` is unknown or names a backend without an indefinite
        mode.
    MissingDependencyError
        When the backend named is not installed.
    NotPositiveDefiniteError
        When the count is not certified (a perturbed or zero pivot: ``A`` is
        numerically singular, ``τ`` on an eigenvalue; SuperLU pivoting off
        the diagonal).
    """
    if method == "auto":  # SuperLU's mode comes with scipy, so one is always installed
        backend = next(b for b in FACTORIZATION_BACKENDS.values() if b.indefinite is not None and b.available)
    else:
        backend = resolve(method)
    if backend.indefinite is None:
        raise OptionError(f"factorization={method!r} has no symmetric indefinite mode; "
                          f"use one of {[b.name for b in FACTORIZATION_BACKENDS.values() if b.indefinite]}")
    return backend.indefinite(sp.csr_array(A))


def resolve(method: str) -> FactorizationBackend:
    """The backend ``factorization=method`` means (``"auto"``, ``"cholmod"`` or a name).

    Raises
    ------
    OptionError
        For an unknown name.
    MissingDependencyError
        When the backend it means is not installed.
    """
    check_choice("factorization", method, FACTORIZATIONS)
    if method in ("auto", "cholmod"):
        wanted = [b for b in FACTORIZATION_BACKENDS.values() if method == "auto" or b.family == method]
        found = next((b for b in wanted if b.available), None)
        if found is None:
            raise MissingDependencyError(
                "CHOLMOD needs cholespy (pip install cholespy) or scikit-sparse; neither is importable"
                if method == "cholmod" else "no sparse factorization is importable"
            )
        return found
    backend = FACTORIZATION_BACKENDS[method]
    if not backend.available:
        raise MissingDependencyError(f"factorization={method!r} needs {backend.module}: {backend.install}")
    return backend


def chain(method: str, fallback: bool) -> tuple[FactorizationBackend, ...]:
    """The factorizations to try in order: the chosen one, then (with ``fallback``) its ``next`` links."""
    chain = [resolve(method)]
    while fallback and chain[-1].next is not None and chain[-1].next not in {b.name for b in chain}:
        nxt = FACTORIZATION_BACKENDS[chain[-1].next]
        if not nxt.available:
            break
        chain.append(nxt)
    return tuple(chain)


def factorize(A: sp.csr_array, method: Factorization = "auto") -> tuple[Solve, str]:
    """A solver ``b -> A⁻¹ b`` for a sparse symmetric positive definite ``A``, and its name.

    ``"pardiso"`` is Intel MKL PARDISO's supernodal Cholesky factorization
    (through pypardiso: ``pip install "spmorph[pardiso]"``), which fails on a
    matrix that is not positive definite; ``"cholespy"`` and ``"scikit-sparse"`` are CHOLMOD (with its own
    fill-reducing ordering) through either package; ``"cholmod"`` takes the
    first of them that is installed; ``"superlu"`` is SciPy's SuperLU with
    COLAMD ordering; ``"auto"`` is the first installed of PARDISO, CHOLMOD
    and SuperLU.
    cholespy installs from a wheel with no system library and is a
    dependency of spmorph; scikit-sparse below 0.5 builds against Debian's
    ``libsuitesparse-dev``.

    Parameters
    ----------
    A : (n, n) sparse array of float
        Symmetric positive definite.
    method : {"auto", "pardiso", "cholmod", "cholespy", "scikit-sparse", "superlu"}, default "auto"
        The backend (see above).

    Returns
    -------
    solve : callable
        ``solve(b) -> A⁻¹ b`` for an ``(n,)`` or ``(n, c)`` array ``b``.
    label : str
        The backend's name, e.g. ``"cholmod (cholespy)"``.

    Raises
    ------
    OptionError
        For an unknown ``method``.
    NotPositiveDefiniteError
        (a ``ValueError``) When ``A`` is not positive definite (for SuperLU:
        when a pivot is not positive, or it pivoted off the diagonal).
    MissingDependencyError
        When the named package is not installed.
    """
    backend = resolve(method)
    return backend.build(sp.csr_array(A)), backend.label


def _neighbourhood(A: sp.csr_array, size: int) -> np.ndarray:
    """About ``size`` unknowns around unknown 0, grown ring by ring along the matrix graph (sorted)."""
    seen = np.zeros(A.shape[0], dtype=bool)
    seen[0] = True
    frontier = np.array([0])
    while frontier.size and seen.sum() < size:
        rows = A[frontier]
        frontier = np.unique(rows.indices)
        frontier = frontier[~seen[frontier]]
        seen[frontier] = True
    return np.flatnonzero(seen)[:size]


def estimate_seconds(A: sp.csr_array, build: Callable[[sp.csr_array], object],
                     growth: float) -> tuple[float, str]:
    """Seconds ``build(A)`` should take, from timing it on a patch of :data:`PROBE_SIZE` unknowns.

    The patch is a principal submatrix of about :data:`PROBE_SIZE` unknowns
    grown ring by ring around unknown 0 along the matrix graph; its time is
    scaled by ``(n / patch) ** growth``.

    Parameters
    ----------
    A : (n, n) sparse array of float
        The matrix to be factorized (symmetric positive definite, so the
        patch is too).
    build : callable
        ``build(A)``: the factorization timed (a backend's ``build``).
    growth : float
        The exponent of the backend's time in ``n`` (its
        :attr:`FactorizationBackend.growth`).

    Returns
    -------
    seconds : float
        The estimate; 0 for a matrix of at most ``4 · PROBE_SIZE`` unknowns,
        which is not probed.
    how : str
        How it was found, for messages (the patch size and its time).
    """
    n = A.shape[0]
    if n <= 4 * PROBE_SIZE:
        return 0.0, "small enough not to estimate"
    idx = _neighbourhood(A, PROBE_SIZE)
    sub = sp.csr_array(A[idx][:, idx])
    start = time.perf_counter()
    build(sub)  # a principal submatrix of a positive definite matrix is positive definite
    probe = time.perf_counter() - start
    m = idx.size
    return probe * (n / m) ** growth, f"{m:,} unknowns took {probe:.2g} s; time grows as n^{growth:g}"

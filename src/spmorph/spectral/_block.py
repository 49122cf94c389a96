"""Thick-restart block Lanczos for the largest eigenvalues of ``T = (L − σM)⁻¹ M`` in the M-inner product.

Block Krylov steps turn the work that bounds single-vector Lanczos — one
sparse triangular solve per vector and re-reading the whole basis for every
new vector — into batched solves (the factor is read once per block) and
matrix–matrix products.  With full reorthogonalization (classical
Gram–Schmidt twice) and thick restarts that keep the best Ritz vectors
(Wu & Simon 2000; Zhou & Saad 2008 for the block form), and a block of ``b``
random vectors, an eigenvalue of multiplicity up to ``b`` is found with all
its copies.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..errors import ConvergenceError

log = logging.getLogger(__name__)

__all__ = ["block_lanczos", "basis_size", "restart_size"]

#: Columns of the basis rotated at a time in a thick restart.
RESTART_CHUNK = 16384
#: Relative M-norm under which a new Lanczos direction counts as round-off and is replaced (deflated).
DROP = 1e-13


def _morth(  # noqa: ANN001
    W: np.ndarray, M, rng: np.random.Generator, against: np.ndarray, drop: float
) -> tuple[np.ndarray, np.ndarray]:
    """M-orthonormalize the rows of ``W`` (b × n); returns (Q, R) with ``W ≈ Rᵀ Q``.

    Cholesky QR when the block's condition number is below 10⁸ (where two
    passes of it are stable, Yamamoto et al. 2015); otherwise through the
    eigen-decomposition of its Gram matrix, where directions of M-norm below
    ``drop`` or below 10⁻⁷ of the largest (round-off, or an exhausted Krylov
    space) are replaced by random ones, M-orthogonal to ``against`` (the
    basis) and to the rest, with zero coefficients in ``R`` — deflation: the
    basis keeps growing and the Lanczos relation holds up to what was dropped.
    """
    G = _symmetric(W @ M.rows(W).T)
    try:
        R = sla.cholesky(G, lower=False)
        d = np.abs(np.diag(R))
        if d.min() > max(1e-8 * d.max(), drop):
            return _inverse_upper(R).T @ W, R
    except np.linalg.LinAlgError:
        pass
    w, U = np.linalg.eigh(G)
    good = np.sqrt(np.clip(w, 0.0, None)) > max(drop, 1e-7 * np.sqrt(max(float(w[-1]), 0.0)))
    g = int(good.sum())
    Q = np.empty_like(W)
    R = np.zeros_like(G)
    Q[:g] = (U[:, good] / np.sqrt(w[good])).T @ W
    R[:g] = (U[:, good] * np.sqrt(w[good])).T
    basis = np.concatenate([against, Q[:g]])
    Z = rng.uniform(-1.0, 1.0, (W.shape[0] - g, W.shape[1]))
    for _ in range(2):
        Z -= (M.rows(Z) @ basis.T) @ basis
        Z = _cholesky_rows(Z, M)
    Q[g:] = Z
    return Q, R


def _cholesky_rows(Z: np.ndarray, M) -> np.ndarray:  # noqa: ANN001
    R = sla.cholesky(_symmetric(Z @ M.rows(Z).T), lower=False)
    return _inverse_upper(R).T @ Z


def _inverse_upper(R: np.ndarray) -> np.ndarray:
    """``R⁻¹`` of a small upper triangular ``R``: then ``R⁻ᵀ W`` is one matrix product over the long rows."""
    return sla.solve_triangular(R, np.eye(R.shape[0]), lower=False)


class _Mass:
    """Products with the mass matrix for blocks stored as rows: ``rows(X) = (M Xᵀ)ᵀ``; diagonal M scales."""

    def __init__(self, M) -> None:  # noqa: ANN001
        self.M = M
        d = M.diagonal()
        is_diagonal = M.nnz == M.shape[0] and (M - sp.diags_array(d)).count_nonzero() == 0
        self.diag = d[None, :] if is_diagonal else None

    def rows(self, X: np.ndarray) -> np.ndarray:
        return X * self.diag if self.diag is not None else np.ascontiguousarray((self.M @ X.T).T)


def _symmetric(A: np.ndarray) -> np.ndarray:
    return 0.5 * (A + A.T)


def restart_size(k: int, block: int, basis: int) -> int:
    """Ritz vectors a thick restart keeps: a multiple of ``block``, ``>= k + block``, about half the basis.

    The basis grows a whole block at a time from there, so the kept size
    must be a multiple of the block: otherwise the basis never refills to
    ``basis`` exactly, and the Ritz pairs are read from a half-built one
    (they never converge).
    """
    at_least = block * -(-(k + block) // block)
    return min(basis - block, max(at_least, (basis + k) // 2 // block * block))


def basis_size(k: int, block: int) -> int:
    """Basis size before a restart for ``k`` pairs: a multiple of ``block``, about ``2.5 k + 2 block``.

    At least two blocks more than :func:`restart_size` keeps, so that every
    restart adds two blocks or more (for small ``k`` too).
    """
    m = block * -(-(5 * k + 4 * block) // (2 * block))
    return max(m, block * -(-(k + block) // block) + 2 * block)


def block_lanczos(
    M,  # noqa: ANN001
    k: int,
    solve: Callable[[np.ndarray], np.ndarray],
    *,
    block: int,
    basis: int,
    tol: float,
    maxiter: int,
    rng: np.random.Generator,
    nearest: bool = False,
) -> tuple[np.ndarray, np.ndarray, dict[str, int]]:
    """The ``k`` largest eigenpairs ``θ`` of ``T x = (L − σM)⁻¹ M x`` (M-self-adjoint).

    With ``nearest`` the ``k`` of largest ``|θ|``: the eigenvalues nearest a shift
    ``σ`` inside the spectrum, on both sides (``L − σM`` indefinite).

    Parameters
    ----------
    M : sparse (n, n)
    solve : callable
        ``solve(B)`` returns ``(L − σM)⁻¹ B`` for a ``(n, b)`` block.
    block : int
        Block size ``b``.
    basis : int
        Basis size before a restart (a multiple of ``block``; :func:`basis_size`).
    tol : float
        A pair converges when ``‖T x − θ x‖_M ≤ tol · θ``.
    maxiter : int
        Restarts allowed.

    Returns
    -------
    theta : (k,) descending (with ``nearest``: descending ``|θ|``)
    X : (k, n) M-orthonormal rows
    stats : solves, restarts

    References
    ----------
    K. Wu and H. Simon, "Thick-restart Lanczos method for large symmetric
    eigenvalue problems", SIAM J. Matrix Anal. Appl. 22(2), 602–616, 2000.
    Y. Zhou and Y. Saad, "Block Krylov–Schur method for large symmetric
    eigenvalue problems", Numerical Algorithms 47, 341–359, 2008.
    Y. Yamamoto, Y. Nakatsukasa, Y. Yanagisawa and T. Fukaya, "Roundoff error
    analysis of the CholeskyQR2 algorithm", Electron. Trans. Numer. Anal. 44,
    306–326, 2015.
    """
    n = M.shape[0]
    M = _Mass(M)
    b, m = block, basis
    Vt = np.empty((m + b, n))  # basis vectors as rows: blocks are contiguous, projections are GEMMs
    H = np.zeros((m + b, m + b))
    Vt[:b] = _cholesky_rows(_cholesky_rows(rng.uniform(-1.0, 1.0, (b, n)), M), M)
    a = 0  # the block Vt[a:a+b] is the next one to multiply by T
    solves = restarts = 0
    if m % b or m < restart_size(k, b, m) + b:
        raise ValueError(f"basis {m} must be a multiple of the block {b} with room for k = {k} and a block")
    keep = restart_size(k, b, m)
    while True:
        while a + b <= m:
            W = np.ascontiguousarray(solve(np.ascontiguousarray(M.rows(Vt[a : a + b]).T)).T)
            solves += b
            # the block three-term recurrence removes the large components (against the last two
            # blocks: two short reads); one pass of classical Gram-Schmidt over the whole basis then
            # removes what round-off and the restart's arrow couplings leave (two long reads)
            lo = max(0, a - b)
            C = np.zeros((a + b, b))
            local = Vt[lo : a + b]
            C[lo:] = local @ M.rows(W).T
            W -= C[lo:].T @ local
            V = Vt[: a + b]
            C2 = V @ M.rows(W).T
            W -= C2.T @ V
            C += C2
            # below this M-norm a direction is round-off of T's largest eigenvalue (≈ 1/|σ|): deflate it
            drop = DROP * max(float(np.abs(H).max()), float(np.abs(C).max()))
            Q, R = _morth(W, M, rng, V, drop)
            Q2, R2 = _morth(Q, M, rng, V, DROP)
            Vt[a + b : a + 2 * b] = Q2
            R = R2 @ R
            H[: a + b, a : a + b] = C
            H[a : a + b, : a + b] = C.T
            H[a + b : a + 2 * b, a : a + b] = R
            H[a : a + b, a + b : a + 2 * b] = R.T
            a += b
        theta, Y = np.linalg.eigh(_symmetric(H[:m, :m]))
        order = np.argsort(-np.abs(theta), kind="stable") if nearest else np.arange(m)[::-1]
        theta, Y = theta[order], Y[:, order]
        coupling = H[m : m + b, m - b : m] @ Y[m - b : m]  # the residual block of each Ritz pair
        residual = np.linalg.norm(coupling, axis=0)
        converged = residual[:k] <= tol * np.abs(theta[:k])
        log.debug("block lanczos restart %d: %d of %d converged, worst residual %.1e",
                  restarts, converged.sum(), k, np.max(residual[:k] / np.abs(theta[:k])))
        if converged.all():
            X = Y[:, :k].T @ Vt[:m]
            return theta[:k], X, {"solves": solves, "restarts": restarts}
        restarts += 1
        if restarts > maxiter:
            raise ConvergenceError(
                f"block Lanczos converged on {int(converged.sum())} of {k} eigenpairs in {maxiter} restarts; "
                "try a larger maxiter, a looser tol, or solver='arpack'",
                converged=int(converged.sum()),
            )
        # thick restart: keep the best Ritz vectors and the next block
        Yk = np.ascontiguousarray(Y[:, :keep].T)
        # in place, a slab of columns at a time: no second basis in memory
        for c in range(0, n, RESTART_CHUNK):
            Vt[:keep, c : c + RESTART_CHUNK] = Yk @ Vt[:m, c : c + RESTART_CHUNK]
        Vt[keep : keep + b] = Vt[m : m + b]
        H[:] = 0.0
        H[:keep, :keep] = np.diag(theta[:keep])
        H[keep : keep + b, :keep] = coupling[:, :keep]
        H[:keep, keep : keep + b] = coupling[:, :keep].T
        a = keep

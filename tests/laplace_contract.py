"""The contract every operator :func:`spmorph.laplacian` returns must keep, as one assertion.

:func:`assert_laplace_pair` checks a :class:`~spmorph.operators.LaplaceOperator`
against spmorph's conventions (docs/conventions.md): ``L`` and ``M`` square
CSR float64 in canonical form with finite entries; ``L`` symmetric, positive
semi-definite, with a non-negative diagonal (libigl's ``cotmatrix`` is
``−L``); ``L·1 = 0`` for the Neumann problem, and ``L`` restricted to the
interior positive definite for a Dirichlet one; ``M`` symmetric positive
definite; ``apply(f) = −M⁻¹ L f``.  :func:`assert_apply_only` checks an
:class:`~spmorph.operators.ApplyOnlyOperator`: finite weights with none on the
diagonal, positive finite scales, constants mapped to zero.  :func:`assert_operator`
picks the right one.

Tolerances are round-off scales of dense eigen-decompositions and sparse
products of matrices with entries of size ``max|L|``: 1e-10 relative for
eigenvalues (``n`` up to a few hundred), 1e-12 for symmetry and for row sums
(relative to the largest absolute row sum).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from spmorph.operators import ApplyOnlyOperator, LaplaceOperator

__all__ = ["assert_laplace_pair", "assert_apply_only", "assert_operator"]


def _scale(A: sp.csr_array) -> float:
    return max(float(abs(A).max()), 1e-300)


def assert_laplace_pair(op: LaplaceOperator, n: int | None = None) -> None:
    """Assert the stiffness/mass contract of a :class:`LaplaceOperator` on ``n`` vertices (module docstring).

    Higher-order finite elements have more unknowns than vertices: the vertices first
    (``op.n_vertices == n``), then edge and face nodes.
    """
    assert isinstance(op, LaplaceOperator), type(op)
    L, M = op
    if n is not None and op.n != n:
        assert op.n_vertices == n and op.n > n, (op.n, op.n_vertices, n)
    n = op.n
    for name, A in (("L", L), ("M", M)):
        assert isinstance(A, sp.csr_array) and A.dtype == np.float64, (name, type(A), A.dtype)
        assert A.shape == (n, n), (name, A.shape)
        assert A.has_canonical_format, name
        assert np.isfinite(A.data).all(), f"{name} has non-finite entries"
    s = _scale(L)
    assert abs(L - L.T).max() <= 1e-12 * s, "L is not symmetric"
    assert abs(M - M.T).max() <= 1e-14 * _scale(M), "M is not symmetric"
    assert L.diagonal().min() >= 0, "L has a negative diagonal entry (libigl's sign, not spmorph's)"
    assert np.any(L.data), "L is all zero"
    Ld = L.toarray()
    assert sla.eigvalsh(Ld)[0] >= -1e-10 * s, "L is not positive semi-definite"
    m = sla.eigvalsh(M.toarray())
    assert m[0] > 0, "M is not positive definite"
    if op.dirichlet is None:
        # constants are the null space of the Neumann problem
        assert abs(L @ np.ones(n)).max() <= 1e-12 * np.abs(Ld).sum(axis=1).max(), "L·1 != 0"
    else:
        L_ii, M_ii, interior = op.restricted()
        assert interior.size == n - op.dirichlet.size
        assert sla.eigvalsh(L_ii.toarray())[0] > 1e-12 * s, "L on the interior is not positive definite"
    f = np.cos(np.arange(n) * 0.7)
    np.testing.assert_allclose(M @ op.apply(f), -(L @ f), atol=1e-9 * s * np.abs(f).max())


def assert_apply_only(op: ApplyOnlyOperator, n: int | None = None) -> None:
    """Assert the contract of an :class:`ApplyOnlyOperator`.

    Finite weights, none on the diagonal, scales > 0, constants -> 0.
    """
    assert isinstance(op, ApplyOnlyOperator), type(op)
    n = op.n if n is None else n
    W = op.weights
    # cotangent weights may be negative; Mayer's are not
    assert W.shape == (n, n) and np.isfinite(W.data).all()
    assert not np.any(W.diagonal()), "a vertex weighs itself"
    assert np.isfinite(op.scale).all() and (op.scale > 0).all()
    assert op.reason, "an apply-only operator says why it has no stiffness/mass pair"
    f = np.cos(np.arange(n) * 0.7)
    out = op.apply(np.stack([f, np.full(n, 0.3)], axis=1))
    assert np.isfinite(out).all()
    scale = max(np.abs(out[:, 0]).max(), 1e-300)
    assert np.abs(out[:, 1]).max() <= 1e-12 * scale, "a constant is not in the kernel"


def assert_operator(op: object, n: int | None = None) -> None:
    """:func:`assert_laplace_pair` or :func:`assert_apply_only`, by type."""
    if isinstance(op, LaplaceOperator):
        assert_laplace_pair(op, n)
    else:
        assert_apply_only(op, n)  # type: ignore[arg-type]

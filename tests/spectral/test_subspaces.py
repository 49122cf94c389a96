"""Principal angles between subspaces (against scipy.linalg.subspace_angles and exact cases)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from spmorph import errors
from spmorph.spectral import principal_angles


def test_identical_and_orthogonal_spaces():
    rng = np.random.default_rng(0)
    A = rng.standard_normal((40, 3))
    # same span, another basis
    assert np.abs(principal_angles(A, A @ rng.standard_normal((3, 3)))).max() < 1e-14
    e = np.eye(4)
    np.testing.assert_allclose(principal_angles(e[:, :2], e[:, 2:]), [np.pi / 2] * 2, atol=1e-15)


def test_matches_scipy_and_small_angles_are_accurate():
    rng = np.random.default_rng(1)
    A, B = rng.standard_normal((30, 4)), rng.standard_normal((30, 2))
    np.testing.assert_allclose(principal_angles(A, B), np.sort(sla.subspace_angles(A, B)), atol=1e-13)
    C = A.copy()
    C[:, 0] += 1e-9 * rng.standard_normal(30)  # tilt by ~1e-9: arccos alone would give ~1e-8 or 0
    tiny = principal_angles(A, C)[-1]
    assert 1e-11 < tiny < 1e-8


def test_mass_inner_product_and_errors():
    rng = np.random.default_rng(2)
    d = rng.uniform(0.5, 2.0, 20)
    M = sp.diags_array(d).tocsr()
    A, B = rng.standard_normal((20, 2)), rng.standard_normal((20, 2))
    # in the M-inner product, angles equal the Euclidean ones of the M^(1/2)-scaled bases
    expected = np.sort(sla.subspace_angles(np.sqrt(d)[:, None] * A, np.sqrt(d)[:, None] * B))
    np.testing.assert_allclose(principal_angles(A, B, mass=M), expected, atol=1e-13)
    with pytest.raises(errors.ArrayShapeError, match="linearly dependent"):
        principal_angles(np.ones((5, 2)), B[:5])
    with pytest.raises(errors.ArrayShapeError, match="same n"):
        principal_angles(A, B[:5])

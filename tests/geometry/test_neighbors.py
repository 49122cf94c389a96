"""radius_pairs against a brute-force distance matrix."""

from __future__ import annotations

import numpy as np
import pytest

from spmorph import errors
from spmorph.geometry.neighbors import radius_pairs


@pytest.mark.parametrize("d", [2, 3, 4])
def test_radius_pairs_equal_brute_force(d):
    X = np.random.default_rng(d).uniform(size=(300, d))
    i, j, dist = radius_pairs(X, 0.2)
    D = np.linalg.norm(X[:, None] - X[None], axis=2)
    bi, bj = np.nonzero(np.triu(D < 0.2, 1))
    assert np.all(i < j)
    assert set(zip(i.tolist(), j.tolist(), strict=True)) == set(zip(bi.tolist(), bj.tolist(), strict=True))
    np.testing.assert_allclose(dist, D[i, j], rtol=1e-15)


def test_radius_is_strict_and_inputs_checked():
    X = np.array([[0.0, 0.0], [1.0, 0.0]])
    assert radius_pairs(X, 1.0)[0].size == 0 and radius_pairs(X, 1.0 + 1e-12)[0].size == 1
    with pytest.raises(errors.OptionError, match="radius must be a finite number > 0"):
        radius_pairs(X, 0.0)
    with pytest.raises(errors.NonFiniteVertexError, match="NaN or infinite"):
        radius_pairs(np.array([[0.0, np.nan]]), 1.0)
    with pytest.raises(errors.ArrayShapeError, match="non-empty"):
        radius_pairs(np.zeros((0, 2)), 1.0)

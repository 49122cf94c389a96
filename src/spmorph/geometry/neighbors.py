"""Pairs of points closer than a radius, through a KD-tree (never a dense distance matrix)."""

from __future__ import annotations

import numpy as np

from .._limits import check_allocation
from .._typing import FloatArray, IntArray
from ..errors import check_number
from .arrays import as_points

__all__ = ["radius_pairs", "estimate_pair_count", "BYTES_PER_PAIR"]

#: Peak bytes per neighbour pair of a pair-based operator: the search's ``(p, 2)`` output and index
#: copies, the distances, the weights and the CSR assembly (rows, columns and values of both
#: triangles, then the CSR arrays), which is what :func:`radius_pairs` checks against the memory limit.
BYTES_PER_PAIR = 128

#: Points sampled by :func:`estimate_pair_count`.
_SAMPLE = 256


def estimate_pair_count(tree: object, points: FloatArray, radius: float) -> float:
    """About how many pairs ``i < j`` of ``points`` are closer than ``radius``, without listing them.

    Counts the neighbours of up to 256 evenly spread points with a dual-tree
    count (``cKDTree.count_neighbors``, which counts whole nodes that lie
    inside the radius, so the cost does not grow with the answer) and scales
    to ``n (mean count) / 2``.  Exact when ``n <= 256``.

    Parameters
    ----------
    tree : scipy.spatial.cKDTree
        The tree of ``points``.
    points : (n, d) ndarray of float64
    radius : float
        The strict distance bound.

    Returns
    -------
    float
        The estimated number of pairs.

    Examples
    --------
    >>> from scipy.spatial import cKDTree
    >>> x = np.arange(10.0)[:, None]
    >>> estimate_pair_count(cKDTree(x), x, 1.5)   # 9 neighbouring pairs on a line of spacing 1
    9.0
    """
    from scipy.spatial import cKDTree

    X = np.asarray(points)
    n = X.shape[0]
    idx = np.unique(np.linspace(0, n - 1, min(n, _SAMPLE)).round().astype(np.int64))
    within = float(tree.count_neighbors(cKDTree(X[idx]), np.nextafter(radius, 0.0)))  # type: ignore[attr-defined]
    return max(within - idx.size, 0.0) / idx.size * n / 2.0


def radius_pairs(
    points: FloatArray,
    radius: float,
    *,
    what: str = "the neighbour pairs",
    hint: str = "pass a smaller radius",
) -> tuple[IntArray, IntArray, FloatArray]:
    """Every pair ``i < j`` with ``|x_i − x_j| < radius``, and its distance.

    Uses :class:`scipy.spatial.cKDTree` (``query_pairs``), so time grows as
    ``n log n`` plus the number of pairs and memory as the number of pairs.
    The pair count is estimated first (:func:`estimate_pair_count`) and
    refused when ``BYTES_PER_PAIR`` times it passes the memory limit
    (``SPMORPH_MAX_BYTES``), before anything is listed.

    Parameters
    ----------
    points : (n, d) ndarray of float64
    radius : float
        Strict upper bound on the distance; positive and finite.
    what, hint : str
        For the memory-limit message: what the pairs are for (e.g. "the
        neighbour pairs of heat with h=0.5") and how to need fewer.

    Returns
    -------
    i, j : (p,) ndarray of int64
        With ``i < j``, in no particular order (sorting would cost more
        than the search; CSR assembly sorts anyway).
    distance : (p,) ndarray of float64

    Raises
    ------
    ResourceLimitError
        When the pairs would pass the memory limit.
    ArrayShapeError, NonFiniteVertexError
        ``points`` is not a non-empty ``(n, d)`` numeric array, or has NaN or
        infinite coordinates (see :func:`spmorph.geometry.arrays.as_points`).
    OptionError
        ``radius`` is not a finite number > 0.

    Examples
    --------
    >>> x = np.array([[0.0, 0, 0], [0.5, 0, 0], [2.0, 0, 0]])
    >>> i, j, d = radius_pairs(x, 1.0)
    >>> i.tolist(), j.tolist(), d.tolist()
    ([0], [1], [0.5])
    """
    from scipy.spatial import cKDTree

    X = as_points(points, columns=None, nonempty=True)
    r = check_number("radius", radius, minimum=0, strict=True)
    tree = cKDTree(X)
    estimate = estimate_pair_count(tree, X, r)
    check_allocation(
        f"{what} (radius {r:.3g}, about {estimate:.2g} pairs)", estimate * BYTES_PER_PAIR, hint=hint
    )
    pairs = tree.query_pairs(np.nextafter(r, 0.0), output_type="ndarray").astype(np.int64, copy=False)
    i, j = pairs[:, 0].copy(), pairs[:, 1].copy()
    # one coordinate at a time: 1-D gathers, no (p, d) temporaries (7x faster than norm(X[i] - X[j]))
    squared = np.zeros(i.size)
    for k in range(X.shape[1]):
        column = np.ascontiguousarray(X[:, k])
        diff = column[i]
        diff -= column[j]
        diff *= diff
        squared += diff
    return i, j, np.sqrt(squared)

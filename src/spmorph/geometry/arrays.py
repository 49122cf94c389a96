"""Input arrays coerced once: the one check of point coordinates and of rectangular numeric input.

Every function that takes coordinates (mesh vertices, point clouds, query
points) goes through :func:`as_points`, so that a NaN, a ragged list or a
transposed array gets the same error wherever it is passed.
"""

from __future__ import annotations

import numpy as np

from .._typing import FloatArray
from ..errors import ArrayShapeError, NonFiniteVertexError, OptionError, describe_indices

__all__ = ["as_points", "unit_directions", "as_array", "readonly", "scatter_sum"]


def readonly(a: np.ndarray) -> np.ndarray:
    """A C-contiguous, read-only view (or copy, when ``a`` is not contiguous) of ``a``.

    Parameters
    ----------
    a : ndarray
        Any array.

    Returns
    -------
    ndarray
        The same values with ``flags.writeable`` off.
    """
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


def _ragged_rows(values: object) -> np.ndarray | None:
    """Row lengths of a sequence of sequences (None when ``values`` is not one)."""
    try:
        return np.fromiter((len(r) for r in values), dtype=np.int64)  # type: ignore[attr-defined]
    except TypeError:
        return None


def as_array(name: str, values: object) -> np.ndarray:
    """``np.asarray(values)``, with a clear error for ragged or unconvertible input.

    Parameters
    ----------
    name : str
        What the values are, for the message (``"faces"``, ``"points"``).
    values : array_like
        The input.

    Returns
    -------
    ndarray
        ``np.asarray(values)`` (not copied when it is an array already).

    Raises
    ------
    ArrayShapeError
        For rows of different lengths (naming the odd rows) or values numpy
        cannot convert.
    """
    try:
        return np.asarray(values)
    except (ValueError, TypeError) as exc:
        lengths = _ragged_rows(values)
        if lengths is not None and lengths.size and np.unique(lengths).size > 1:
            usual = int(np.bincount(lengths).argmax())
            odd = np.flatnonzero(lengths != usual)
            raise ArrayShapeError(
                f"{name} must be a rectangular array; its rows have lengths {sorted(set(lengths.tolist()))} "
                f"({describe_indices(odd)} rows differ from the usual {usual})"
                + ("; fan-triangulate polygons first (the readers do)" if name == "faces" else ""),
                faces=odd if name == "faces" else (),
                vertices=odd if name != "faces" else (),
            ) from None
        raise ArrayShapeError(f"{name} cannot be converted to a numeric array ({exc})") from None


def as_points(
    values: object, name: str = "points", *, columns: int | None = 3, nonempty: bool = False
) -> FloatArray:
    """Coordinates as a read-only C-contiguous ``(n, columns)`` float64 copy, or a clear error.

    Parameters
    ----------
    values : (n, columns) array_like of numbers
        The coordinates, one row per point.
    name : str, optional
        What they are, for the messages (``"vertices"``, ``"normals"``).
    columns : int or None, optional
        The number of coordinates per point (3 by default); None accepts any
        number of columns.
    nonempty : bool, optional
        Refuse an array without rows.

    Returns
    -------
    (n, columns) ndarray of float64
        A new, read-only array.

    Raises
    ------
    ArrayShapeError
        The array is not two-dimensional with ``columns`` columns (saying
        "transposed?" when it has ``columns`` rows instead), is not numeric,
        is ragged, or is empty when ``nonempty`` is set.
    NonFiniteVertexError
        Some rows hold NaN or an infinity; the error names them (its
        ``vertices`` attribute holds their indices).

    Examples
    --------
    >>> as_points([[0, 0, 1]]).dtype
    dtype('float64')
    >>> as_points([[0.0, float("nan"), 0.0]])
    Traceback (most recent call last):
    ...
    spmorph.errors.NonFiniteVertexError: points: 1 (0) rows have NaN or infinite coordinates
    """
    a = as_array(name, values)
    shape = f"(n, {columns})" if columns is not None else "(n, d)"
    if a.ndim != 2 or (columns is not None and a.shape[1] != columns):
        raise ArrayShapeError(
            f"{name} must have shape {shape}; got {a.shape}"
            + (" (transposed?)" if a.ndim == 2 and a.shape[0] == columns else "")
        )
    if nonempty and a.shape[0] == 0:
        raise ArrayShapeError(f"{name} must be a non-empty {shape} array; got shape {a.shape}")
    if not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)):
        raise ArrayShapeError(f"{name} must be numeric; got dtype {a.dtype}")
    with np.errstate(invalid="ignore"):  # a signalling NaN (float32 file data) casts quietly, reported below
        a = np.array(a, dtype=np.float64, order="C", copy=True)
    if np.isfinite(a).all():  # the common case, without a per-row pass
        return readonly(a)
    bad = np.flatnonzero(~np.isfinite(a).all(axis=1))
    raise NonFiniteVertexError(
        f"{name}: {describe_indices(bad)} rows have NaN or infinite coordinates",
        vertices=bad,
    )


def unit_directions(values: object, name: str = "points") -> FloatArray:
    """The directions ``p / |p|`` of points, or a clear error (the origin has none).

    Parameters
    ----------
    values : (n, 3) array_like of numbers
        The points.
    name : str, optional
        What they are, for the messages.

    Returns
    -------
    (n, 3) ndarray of float64
        Unit vectors, a new array.

    Raises
    ------
    ArrayShapeError, NonFiniteVertexError
        As :func:`as_points`.
    OptionError
        Some rows are the origin; the message names them.

    Examples
    --------
    >>> unit_directions([[0.0, 3.0, 4.0]]).tolist()
    [[0.0, 0.6, 0.8]]
    """
    P = as_points(values, name)
    norm = np.linalg.norm(P, axis=1)
    bad = np.flatnonzero(norm == 0.0)
    if bad.size:
        raise OptionError(f"{name}: {describe_indices(bad)} rows are the origin, which has no direction")
    return P / norm[:, None]


def scatter_sum(indices: np.ndarray, weights: np.ndarray, size: int) -> FloatArray:
    """Sums of ``weights`` grouped by ``indices``: ``out[k] = Σ_{indices[i] = k} weights[i]``.

    Parameters
    ----------
    indices : array_like of int
        Non-negative bin of each weight (flattened).
    weights : array_like of float
        One weight per index (flattened; the same number as ``indices``).
    size : int
        Length of the output (at least ``indices.max() + 1``).

    Returns
    -------
    (size,) ndarray of float64
        The sums; 0 for a bin without weights.

    Examples
    --------
    >>> scatter_sum(np.array([0, 2, 2]), np.array([1.0, 2.0, 3.0]), 4).tolist()
    [1.0, 0.0, 5.0, 0.0]
    """
    out = np.bincount(np.asarray(indices).ravel(), weights=np.asarray(weights).ravel(), minlength=size)
    return out.astype(np.float64, copy=False)

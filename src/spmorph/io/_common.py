"""Pieces shared by the format modules: the raw mesh record and text parsing helpers."""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import chain
from pathlib import Path

import numpy as np

from .._limits import DEFAULT_MAX_BYTES, format_bytes, max_bytes
from ..errors import FormatError

__all__ = [
    "MeshData",
    "read_bytes",
    "check_text",
    "parse_floats",
    "parse_ints",
    "fan_triangulate",
    "DEFAULT_MAX_BYTES",
    "max_bytes",
    "check_memory",
    "check_file_size",
    "format_bytes",
]

logger = logging.getLogger("spmorph.io")

def check_memory(path: Path, element: str, count: int, bytes_each: int, *, file_size: int | None = None) -> None:
    """Refuse (with :class:`FormatError`) a declared ``count`` of ``element`` that would exceed :func:`max_bytes`.

    ``bytes_each`` is what one element takes in memory once read (e.g. 24 for
    a vertex of three float64).  Called with the counts of a file's header,
    before any array is allocated.  When ``file_size`` is given and the file
    is too small to hold ``count`` elements at one byte each, the message says
    so too.
    """
    need = int(count) * int(bytes_each)
    limit = max_bytes()
    if need <= limit:
        return
    small = ""
    if file_size is not None and count > file_size:
        small = f"; the file's {file_size} bytes cannot hold them either (truncated or corrupt)"
    raise FormatError(
        path,
        f"declares {count} {element} elements, which would need {format_bytes(need)} of memory, more than "
        f"the limit of {format_bytes(limit)} (set SPMORPH_MAX_BYTES to raise it){small}",
    )


def check_file_size(path: Path) -> None:
    """Refuse a file larger than :func:`max_bytes` (its bytes alone would pass the limit)."""
    try:
        size = path.stat().st_size
    except OSError:
        return  # reported by the reader
    limit = max_bytes()
    if size > limit:
        raise FormatError(path, f"the file is {format_bytes(size)}, more than the memory limit of "
                          f"{format_bytes(limit)} (set SPMORPH_MAX_BYTES to raise it)")


@dataclass
class MeshData:
    """What a format reader found, before it becomes a :class:`~spmorph.geometry.TriMesh`.

    ``faces`` is None when the file has no face element / statement at all.
    """

    vertices: np.ndarray
    faces: np.ndarray | None = None
    colors: np.ndarray | None = None
    uvs: np.ndarray | None = None
    normals: np.ndarray | None = None


def read_bytes(path: Path) -> bytes:
    """The whole file, or :class:`FormatError` naming it."""
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise FormatError(path, "no such file") from None
    except IsADirectoryError:
        raise FormatError(path, "is a directory, not a mesh file") from None
    except OSError as exc:
        raise FormatError(path, f"cannot read the file ({exc.strerror or exc})") from None


def check_text(path: Path, data: bytes, what: str) -> None:
    """Raise :class:`FormatError` when ``data`` is clearly not a text file."""
    nul = data.find(b"\x00")
    if nul >= 0:
        raise FormatError(path, f"not a text {what} file (binary data: a NUL byte at offset {nul})")


def _first_bad(tokens: Sequence[Sequence[bytes]], lines: Sequence[int], convert: Callable) -> tuple[int, bytes]:
    for toks, line in zip(tokens, lines, strict=True):
        for t in toks:
            try:
                convert(t)
            except (ValueError, OverflowError):
                return line, t
    raise AssertionError("unreachable: a conversion failed but no token is bad")  # pragma: no cover


def parse_floats(
    path: Path, rows: Sequence[Sequence[bytes]], lines: Sequence[int], width: int, what: str
) -> np.ndarray:
    """Parse ``rows`` (each ``width`` byte tokens) into an ``(len(rows), width)`` float64 array.

    A token that is not a number raises :class:`FormatError` with its line.
    """
    count = len(rows) * width
    try:
        flat = np.fromiter(map(float, chain.from_iterable(rows)), dtype=np.float64, count=count)
    except (ValueError, OverflowError):
        line, tok = _first_bad(rows, lines, float)
        raise FormatError(path, f"{what}: {tok.decode('ascii', 'replace')!r} is not a number", line=line) from None
    return flat.reshape(len(rows), width)


def parse_ints(path: Path, rows: Sequence[Sequence[bytes]], lines: Sequence[int], count: int, what: str) -> np.ndarray:
    """Parse the concatenated tokens of ``rows`` (``count`` in all) into a flat int64 array."""
    try:
        return np.fromiter(map(int, chain.from_iterable(rows)), dtype=np.int64, count=count)
    except (ValueError, OverflowError):
        line, tok = _first_bad(rows, lines, _int64)
        text = tok.decode("ascii", "replace")[:40]
        try:
            int(tok)
        except ValueError:
            problem = "is not an integer"
        else:
            problem = "is too large (past 2**63)"
        raise FormatError(path, f"{what}: {text!r} {problem}", line=line) from None


_INT64 = np.iinfo(np.int64)


def _int64(token: bytes) -> int:
    """``int(token)``, with OverflowError outside int64 (as numpy raises when it stores it)."""
    value = int(token)
    if not _INT64.min <= value <= _INT64.max:
        raise OverflowError(token)
    return value


def fan_triangulate(corners: np.ndarray, sizes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split polygons into triangle fans ``(c0, c_i, c_{i+1})``.

    Parameters
    ----------
    corners : (c,) ndarray
        The corners of all polygons, one after the other.
    sizes : (p,) ndarray of int
        Number of corners of each polygon (all ≥ 3).

    Returns
    -------
    triangles : (t, 3) ndarray
        Rows of ``corners``' values, ``t = Σ (sizes − 2)``.
    polygon : (t,) ndarray of int64
        The polygon each triangle came from.

    Examples
    --------
    >>> tri, poly = fan_triangulate(np.array([0, 1, 2, 3, 4, 5, 6]), np.array([4, 3]))
    >>> tri.tolist(), poly.tolist()
    ([[0, 1, 2], [0, 2, 3], [4, 5, 6]], [0, 0, 1])
    """
    sizes = np.asarray(sizes, dtype=np.int64)
    if sizes.size and np.all(sizes == 3):
        return corners.reshape(-1, 3), np.arange(sizes.size, dtype=np.int64)
    starts = np.cumsum(sizes) - sizes
    n_tri = sizes - 2
    polygon = np.repeat(np.arange(sizes.size, dtype=np.int64), n_tri)
    first_tri = np.cumsum(n_tri) - n_tri
    j = np.arange(polygon.size, dtype=np.int64) - first_tri[polygon]
    s = starts[polygon]
    idx = np.stack([s, s + j + 1, s + j + 2], axis=1)
    return corners[idx], polygon

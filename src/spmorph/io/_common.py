"""Pieces shared by the format modules: the raw mesh record and text parsing helpers."""

from __future__ import annotations

import errno
import fcntl
import logging
import os
import stat
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import chain
from pathlib import Path
from typing import BinaryIO

import numpy as np

from .._limits import DEFAULT_MAX_BYTES, format_bytes, max_bytes
from ..errors import FilePermissionError, FormatError, MissingFileError

__all__ = [
    "MeshData",
    "open_input",
    "read_bytes",
    "read_open",
    "strip_bom",
    "normalize_text",
    "check_parse_memory",
    "parse_estimate",
    "check_text",
    "refuse_digit_separators",
    "parse_floats",
    "parse_ints",
    "fan_triangulate",
    "DEFAULT_MAX_BYTES",
    "max_bytes",
    "check_memory",
    "format_bytes",
]

logger = logging.getLogger("spmorph.io")

def check_memory(
    path: Path, element: str, count: int, bytes_each: int, *, file_size: int | None = None
) -> None:
    """Refuse a declared ``count`` of ``element`` that would exceed :func:`max_bytes` (a FormatError).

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


_KINDS = ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"), (stat.S_ISDIR, "a directory"))


def open_input(path: Path, *, what: str = "mesh file") -> BinaryIO:
    """Open ``path`` for binary reading if it is a regular file no larger than :func:`max_bytes`.

    The file is opened without blocking (``O_NONBLOCK``, so that a FIFO
    cannot hang the open) and checked with ``fstat`` on the open descriptor
    (so that what is checked is what is read): FIFOs, devices (a symlink to
    ``/dev/zero``), sockets and directories are refused, as are symlink
    loops.

    Raises
    ------
    MissingFileError
        No such file (a :class:`FileNotFoundError` too).
    FilePermissionError
        Not readable (a :class:`PermissionError` too).
    FormatError
        Not a regular file, a symlink loop, another OS error, or larger than the limit.
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except FileNotFoundError:
        dangling = " (a symbolic link to a missing file)" if os.path.islink(path) else ""
        raise MissingFileError(path, f"no such file{dangling}") from None
    except PermissionError:
        raise FilePermissionError(path, f"permission denied: the {what} cannot be read") from None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise FormatError(path, "a symbolic link loop (too many levels of symbolic links)") from None
        raise FormatError(path, f"cannot open the {what} ({exc.strerror or exc})") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = next((name for test, name in _KINDS if test(info.st_mode)), "not a regular file")
            if kind == "a directory":
                raise FormatError(path, f"is a directory, not a {what}")
            raise FormatError(path, f"is {kind}, not a regular file; spmorph reads regular files only")
        limit = max_bytes()
        if info.st_size > limit:
            raise FormatError(
                path,
                f"the file is {format_bytes(info.st_size)}, more than the memory limit of "
                f"{format_bytes(limit)} (set SPMORPH_MAX_BYTES to raise it)",
            )
        fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) & ~os.O_NONBLOCK)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_bytes(path: Path, *, what: str = "mesh file") -> bytes:
    """The whole of a regular file (see :func:`open_input`), at most :func:`max_bytes` of it.

    The cap holds while reading too: a file that grows past the limit (or a
    pseudo-file whose size is reported as 0) is refused, not read on.
    """
    with open_input(path, what=what) as fh:
        return read_open(path, fh, what=what)


def read_open(path: Path, fh: BinaryIO, *, what: str = "mesh file") -> bytes:
    """The rest of an open input (from :func:`open_input`), at most :func:`max_bytes` of it.

    Reads the size ``fstat`` reports (no buffer of the limit's size is
    allocated), then on in 1 MiB pieces while the file gives more, up to the
    limit.
    """
    limit = max_bytes()
    try:
        size = max(os.fstat(fh.fileno()).st_size - fh.tell(), 0)
        want = min(size, limit) + 1
        data = fh.read(want)
        if len(data) == want:  # more than fstat said: a growing file or a pseudo-file
            parts, total = [data], len(data)
            while total <= limit and (piece := fh.read(min(1 << 20, limit + 1 - total))):
                parts.append(piece)
                total += len(piece)
            data = b"".join(parts)
    except OSError as exc:
        raise FormatError(path, f"cannot read the {what} ({exc.strerror or exc})") from None
    if len(data) > limit:
        raise FormatError(path, f"the file is larger than the memory limit of {format_bytes(limit)} "
                          "(set SPMORPH_MAX_BYTES to raise it)")
    return data


_BOM = b"\xef\xbb\xbf"


def strip_bom(data: bytes) -> bytes:
    """``data`` without a leading UTF-8 byte-order mark."""
    return data[3:] if data.startswith(_BOM) else data


def normalize_text(data: bytes) -> bytes:
    """A text file's bytes without a UTF-8 byte-order mark and with CRLF (or lone CR) line ends as LF.

    Line numbers stay those of the file.
    """
    data = strip_bom(data)
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n").replace(b"\r", b"\n")
    return data


def parse_estimate(data: bytes, per_byte: float, per_word: float) -> int:
    """Bytes a text parser needs for ``data``: ``per_byte`` of them a byte and ``per_word`` a word.

    Words are counted as the blanks, tabs and line ends (a C-speed count,
    no split): Python parsers pay mostly per token (an object and a list
    slot each), numpy parsers per byte.
    """
    if not per_word:  # the numpy parsers: no pass over the file to count words
        return int(per_byte * len(data))
    words = data.count(b" ") + data.count(b"\t") + data.count(b"\n") + 1
    return int(per_byte * len(data) + per_word * words)


def check_parse_memory(path: Path, what: str, data: bytes, per_byte: float, per_word: float = 0.0) -> None:
    """Refuse a text file whose parse would need more than :func:`max_bytes` (see :func:`parse_estimate`).

    Each reader's constants are its measured peak memory (the tests measure
    it with :mod:`tracemalloc` on files of many shapes and hold each reader
    to its estimate).
    """
    need = parse_estimate(data, per_byte, per_word)
    limit = max_bytes()
    if need > limit:
        raise FormatError(path, f"parsing this {format_bytes(len(data))} {what} file needs about "
                          f"{format_bytes(need)} of memory, more than the limit of {format_bytes(limit)} "
                          "(set SPMORPH_MAX_BYTES to raise it)")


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


def refuse_digit_separators(path: Path, rows: Sequence[bytes], lines: Sequence[int], what: str) -> None:
    """Refuse a ``_`` in numbers: Python's ``float`` and ``int`` accept ``1_0``, no mesh format does."""
    if not rows or not any(b"_" in r for r in rows):
        return
    i = next(k for k, r in enumerate(rows) if b"_" in r)
    token = next(t for t in rows[i].split() if b"_" in t)
    raise FormatError(path, f"{what}: {token[:40].decode('ascii', 'replace')!r} is not a number "
                      "('_' digit separators are Python syntax, not part of the format)", line=lines[i])


def check_text(path: Path, data: bytes, what: str) -> None:
    """Raise :class:`FormatError` when ``data`` is clearly not a text file."""
    nul = data.find(b"\x00")
    if nul >= 0:
        raise FormatError(path, f"not a text {what} file (binary data: a NUL byte at offset {nul})")


def _first_bad(
    tokens: Sequence[Sequence[bytes]], lines: Sequence[int], convert: Callable
) -> tuple[int, bytes]:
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
        raise FormatError(
            path, f"{what}: {tok.decode('ascii', 'replace')!r} is not a number", line=line
        ) from None
    return flat.reshape(len(rows), width)


def parse_ints(
    path: Path, rows: Sequence[Sequence[bytes]], lines: Sequence[int], count: int, what: str
) -> np.ndarray:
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

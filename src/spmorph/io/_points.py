"""Point sets without connectivity: ``.xyz`` text (``x y z`` per line) and NumPy ``.npy`` arrays.

Both read regular files only, within the memory limit (:func:`~spmorph.io._common.open_input`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FormatError
from ._common import (
    MeshData,
    check_memory,
    check_parse_memory,
    check_text,
    normalize_text,
    open_input,
    parse_floats,
    read_bytes,
    read_open,
    refuse_digit_separators,
)

__all__ = ["read_xyz", "read_npy", "POINT_SET_FORMATS"]

#: Formats that hold points only (never faces), read by :func:`spmorph.io.read_point_cloud`.
POINT_SET_FORMATS: tuple[str, ...] = ("xyz", "npy")

#: Peak bytes of the .xyz parse per byte and per word of the file (Python tokens, as the OBJ reader).
_XYZ_PER_BYTE, _XYZ_PER_WORD = 2.0, 100.0


def read_xyz(path: Path) -> MeshData:
    """``x y z`` per line (spaces, tabs or commas); ``#`` starts a comment; later columns are ignored."""
    data = read_bytes(path, what="point file")
    check_text(path, data, "point")
    data = normalize_text(data)
    check_parse_memory(path, "point", data, _XYZ_PER_BYTE, _XYZ_PER_WORD)
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise FormatError(path, "not a text file (bytes that are not UTF-8)", line=line) from None
    rows, lines = [], []
    for number, raw in enumerate(data.split(b"\n"), 1):
        fields = raw.split(b"#", 1)[0].replace(b",", b" ").split()
        if not fields:
            continue
        if len(fields) < 3:
            raise FormatError(path, f"expected 'x y z', got {len(fields)} value(s)", line=number)
        rows.append(fields[:3])
        lines.append(number)
    if not rows:
        raise FormatError(path, "no points (an empty .xyz file)")
    refuse_digit_separators(path, [b" ".join(r) for r in rows], lines, "point")
    return MeshData(parse_floats(path, rows, lines, 3, "point"))


def read_npy(path: Path) -> MeshData:
    """An ``(n, 3)`` array of real numbers in NumPy's ``.npy`` format (never unpickled)."""
    with open_input(path, what="point file") as fh:
        try:
            version = np.lib.format.read_magic(fh)
            header = (
                np.lib.format.read_array_header_1_0
                if version == (1, 0)
                else np.lib.format.read_array_header_2_0
            )
            shape, fortran, dtype = header(fh)
        except (ValueError, OSError, SyntaxError, EOFError) as exc:
            raise FormatError(path, f"not a NumPy .npy file ({exc})") from None
        if dtype.hasobject or dtype.kind not in "iuf" or len(shape) != 2 or shape[1] != 3:
            raise FormatError(path, f"needs an (n, 3) array of numbers; it holds a {shape} array of {dtype}")
        check_memory(path, "point", int(shape[0]), 24)
        body = read_open(path, fh, what="point file")
    need = int(shape[0]) * 3 * dtype.itemsize
    if len(body) < need:
        raise FormatError(
            path, f"truncated: {shape[0]} points need {need} bytes of data, the file has {len(body)}"
        )
    values = np.frombuffer(body, dtype=dtype, count=int(shape[0]) * 3)
    points = values.reshape((int(shape[0]), 3), order="F" if fortran else "C")
    return MeshData(np.asarray(points, dtype=np.float64))

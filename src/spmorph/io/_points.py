"""Point sets without connectivity: ``.xyz`` text (``x y z`` per line) and NumPy ``.npy`` arrays."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FormatError
from ._common import MeshData, check_memory

__all__ = ["read_xyz", "read_npy", "POINT_SET_FORMATS"]

#: Formats that hold points only (never faces), read by :func:`spmorph.io.read_point_cloud`.
POINT_SET_FORMATS: tuple[str, ...] = ("xyz", "npy")


def read_xyz(path: Path) -> MeshData:
    """``x y z`` per line (spaces, tabs or commas); ``#`` starts a comment; columns after the third are ignored."""
    points = []
    with open(path, "rb") as f:
        for number, raw in enumerate(f, 1):
            try:
                line = raw.decode("utf-8")
            except UnicodeDecodeError:
                raise FormatError(path, "not a text file (bytes that are not UTF-8)", line=number) from None
            fields = line.split("#", 1)[0].replace(",", " ").split()
            if not fields:
                continue
            if len(fields) < 3:
                raise FormatError(path, f"expected 'x y z', got {len(fields)} value(s)", line=number)
            try:
                xyz = [float(v) for v in fields[:3]]
            except ValueError:
                raise FormatError(path, f"not numbers: {' '.join(fields[:3])!r}", line=number) from None
            points.append(xyz)
    if not points:
        raise FormatError(path, "no points (an empty .xyz file)")
    return MeshData(np.asarray(points, dtype=np.float64))


def read_npy(path: Path) -> MeshData:
    """An ``(n, 3)`` array of real numbers in NumPy's ``.npy`` format (never unpickled)."""
    with open(path, "rb") as f:
        try:
            version = np.lib.format.read_magic(f)
            header = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
            shape, _, dtype = header(f)
        except (ValueError, OSError, SyntaxError, EOFError) as exc:
            raise FormatError(path, f"not a NumPy .npy file ({exc})") from None
    if dtype.hasobject or dtype.kind not in "iuf" or len(shape) != 2 or shape[1] != 3:
        raise FormatError(path, f"needs an (n, 3) array of numbers; it holds a {shape} array of {dtype}")
    check_memory(path, "point", int(shape[0]), 24, file_size=path.stat().st_size)
    try:
        data = np.load(path, allow_pickle=False)
    except ValueError as exc:
        raise FormatError(path, f"unreadable .npy file ({exc})") from None
    return MeshData(np.asarray(data, dtype=np.float64))

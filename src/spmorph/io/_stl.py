"""STL, binary and ASCII: a small reader and writer of triangle soups.

Why not meshio: its ASCII reader fails on the blank line trimesh writes
before ``endsolid`` (a numpy reshape error), and it takes a file name, not
an open regular file.  STL has no shared vertices: the reader merges exactly
equal positions, in order of first appearance.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np

from ..errors import FormatError
from ._common import MeshData, check_memory, check_parse_memory, normalize_text, read_bytes

#: peak memory of the ASCII reader per byte of file (held to by tests/io)
ASCII_PARSE_COST = (5.0, 0.0)

__all__ = ["read_stl", "write_stl"]

_RECORD = np.dtype([("normal", "<f4", (3,)), ("points", "<f4", (3, 3)), ("attribute", "<u2")])
_VERTEX = re.compile(rb"^[ \t]*vertex[ \t]+([^\n]*)$", re.MULTILINE | re.IGNORECASE)
_FACET = re.compile(rb"^[ \t]*facet\b", re.MULTILINE | re.IGNORECASE)


def read_stl(path: Path) -> MeshData:
    data = read_bytes(path)
    size = len(data)
    if size == 0:
        raise FormatError(path, "empty file")
    if size >= 84:
        n = int.from_bytes(data[80:84], "little")
        if 84 + 50 * n == size:
            check_memory(path, "triangle", n, 150)
            soup = np.frombuffer(data, dtype=_RECORD, count=n, offset=84)["points"]
            return _merge(path, soup.reshape(-1, 3))
    check_parse_memory(path, "ASCII STL", data, *ASCII_PARSE_COST)
    text = normalize_text(data)
    if not text.lstrip().lower().startswith(b"solid"):
        n = int.from_bytes(data[80:84], "little") if size >= 84 else 0
        raise FormatError(
            path,
            "not an ASCII STL (it does not start with 'solid') and not a binary STL: "
            f"its header declares {n} triangles, which take 84 + 50 x {n} = {84 + 50 * n} bytes, "
            f"but the file has {size} (truncated, or wrong count)",
        )
    nul = text.find(b"\0")
    if nul >= 0:
        raise FormatError(path, f"not a text STL file (binary data: a NUL byte at offset {nul}), and "
                          f"not a binary STL of {size} bytes (84 + 50 per triangle)")
    rows = _VERTEX.findall(text)
    facets = len(_FACET.findall(text))
    if not rows:
        raise FormatError(path, "no triangles: an ASCII STL without 'facet ... vertex' lines, or truncated")
    if len(rows) != 3 * facets:
        raise FormatError(path, f"{facets} facets but {len(rows)} vertex lines; each facet needs 3 "
                          "(only triangles are STL facets)")
    joined = b" ".join(rows)
    values: np.ndarray | None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            values = np.fromstring(joined, dtype=np.float64, sep=" ")
    except (ValueError, DeprecationWarning):
        values = None
    if values is None or values.size != 3 * len(rows):
        _explain(path, text, rows)  # raises, naming the first bad row
    assert values is not None
    return _merge(path, values.reshape(-1, 3))


def _explain(path: Path, text: bytes, rows: list[bytes]) -> None:
    number = re.compile(rb"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?|nan|inf)", re.IGNORECASE)
    for m in _VERTEX.finditer(text):
        toks = m.group(1).split()
        bad = next((t for t in toks if not number.fullmatch(t)), None)
        if bad is not None or len(toks) != 3:
            line = text.count(b"\n", 0, m.start()) + 1
            what = (f"{bad.decode('ascii', 'replace')[:40]!r} is not a number" if bad is not None
                    else f"a vertex needs 3 coordinates; this one has {len(toks)}")
            raise FormatError(path, f"vertex: {what}", line=line)
    raise FormatError(path, "malformed vertex coordinates")  # pragma: no cover - one row above is bad


def _merge(path: Path, points: np.ndarray) -> MeshData:
    points = np.asarray(points, dtype=np.float64)
    if not points.size:
        raise FormatError(path, "no triangles")
    unique, first, inverse = np.unique(points, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")  # unique rows in order of first appearance
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    return MeshData(vertices=unique[order], faces=rank[inverse.reshape(-1)].reshape(-1, 3))


def write_stl(path: Path, vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray, *, binary: bool,
              comment: str) -> None:
    """Binary (float32, 50 bytes per triangle) or ASCII STL with unit facet normals."""
    tri = vertices[faces]
    if binary:
        rec = np.zeros(faces.shape[0], dtype=_RECORD)
        rec["normal"] = normals
        rec["points"] = tri
        head = comment.encode("ascii", "replace")[:80].ljust(80, b" ")
        with path.open("wb") as fh:
            fh.write(head + np.uint32(faces.shape[0]).tobytes() + rec.tobytes())
        return
    flat = np.concatenate([normals[:, None, :], tri], axis=1).reshape(faces.shape[0], 12).tolist()
    facet = ("facet normal %r %r %r\n outer loop\n  vertex %r %r %r\n  vertex %r %r %r\n  vertex %r %r %r\n"
             " endloop\nendfacet\n")
    with path.open("wb") as fh:
        fh.write(f"solid {comment}\n".encode("ascii", "replace"))
        for s in range(0, len(flat), 1 << 14):
            fh.write("".join(facet % tuple(r) for r in flat[s:s + (1 << 14)]).encode("ascii"))
        fh.write(b"endsolid\n")

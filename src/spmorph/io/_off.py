"""OFF (Geomview Object File Format), ASCII: ``[ST][C][N]OFF`` headers, polygons, vertex colours.

Why not meshio: its OFF reader accepts triangles only (anything else is an
error, and ``meshio.read`` turns a read error into ``sys.exit``), splits
the count line on single spaces (``"3  1 0"`` fails), knows no ``COFF``
colours and no counts on the header line, and parses numbers with
``np.fromfile(sep=" ")``, which stops silently (with a DeprecationWarning)
at the first bad token.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import FormatError
from ._common import (
    MeshData,
    check_memory,
    check_parse_memory,
    check_text,
    fan_triangulate,
    logger,
    normalize_text,
    parse_floats,
    parse_ints,
    read_bytes,
    refuse_digit_separators,
)

#: peak memory of :func:`read_off` per byte and per word of the file (held to by tests/io)
PARSE_COST = (3.0, 80.0)

__all__ = ["read_off", "write_off"]

_HEADER_RE = re.compile(rb"^(ST)?(C)?(N)?(4)?(n)?OFF$")


def _significant_lines(data: bytes) -> tuple[list[bytes], list[int]]:
    """Lines with something besides whitespace and comments, and their 1-based numbers.

    Bytes only, no per-line token lists: millions of small lists would keep
    the cyclic garbage collector busy for seconds.
    """
    lines = data.split(b"\n")
    if b"#" in data:
        lines = [ln.split(b"#", 1)[0] if b"#" in ln else ln for ln in lines]
    keep = [i for i, ln in enumerate(lines) if ln and not ln.isspace()]
    return [lines[i] for i in keep], [i + 1 for i in keep]


def _widths(rows: list[bytes]) -> np.ndarray:
    return np.fromiter(map(len, map(bytes.split, rows)), dtype=np.int64, count=len(rows))


def _floats(
    path: Path, rows: list[bytes], numbers: list[int], width: int, what: str
) -> tuple[np.ndarray, list[bytes]]:
    """Parse ``rows`` (``width`` numbers each) into ``(len(rows), width)`` float64, and the tokens."""
    toks = b" ".join(rows).split()
    try:
        flat = np.fromiter(map(float, toks), dtype=np.float64, count=len(toks))
    except ValueError:
        parse_floats(path, [r.split() for r in rows], numbers, width, what)  # raises, naming the line
        raise  # pragma: no cover - parse_floats found the same bad token
    return flat.reshape(len(rows), width), toks


def _is_float_text(tokens: list[bytes]) -> bool:
    text = b" ".join(tokens)
    return any(c in text for c in (b".", b"e", b"E", b"n", b"N"))


def _vertices(path: Path, rows: list[bytes], lines: list[int], *, normals: bool, color: bool,
              st: bool) -> MeshData:
    base = 3 + 3 * normals + 2 * st
    widths = _widths(rows)
    allowed = (base + 1, base + 3, base + 4) if color else (base,)
    bad = np.flatnonzero(~np.isin(widths, allowed))
    if bad.size:
        i = int(bad[0])
        raise FormatError(path, f"a vertex line needs {' or '.join(map(str, allowed))} values here; "
                          f"this one has {widths[i]}", line=lines[i])
    if color and not np.all(widths == widths[0]):
        i = int(np.flatnonzero(widths != widths[0])[0])
        raise FormatError(path, f"vertex lines differ in their number of colour values "
                          f"({widths[0]} on the first, {widths[i]} here)", line=lines[i])
    w = int(widths[0]) if widths.size else base
    arr, toks = _floats(path, rows, lines, w, "vertex")
    out = MeshData(vertices=arr[:, :3])
    k = 3
    if normals:
        out.normals = arr[:, k:k + 3]
        k += 3
    if color:
        nc = w - base
        if nc == 1:
            logger.warning("%s: colour-map indices are not supported; ignoring vertex colours", path)
        else:
            c = arr[:, k:k + nc]
            if not _is_float_text([t for j in range(k, k + nc) for t in toks[j::w]]):
                c = c / 255.0
            out.colors = c
        k += nc
    if st:
        out.uvs = arr[:, k:k + 2]
    return out


def _ints(path: Path, toks: list[bytes], rows: list[bytes], lines: list[int], what: str) -> np.ndarray:
    try:
        return np.fromiter(map(int, toks), dtype=np.int64, count=len(toks))
    except (ValueError, OverflowError):
        parse_ints(path, [r.split() for r in rows], lines, sum(map(len, map(bytes.split, rows))), what)
        raise  # pragma: no cover - parse_ints found the same bad token


def _faces(path: Path, rows: list[bytes], lines: list[int], n_vertices: int) -> np.ndarray:
    if not rows:
        return np.zeros((0, 3), dtype=np.int64)
    widths = _widths(rows)
    toks = b" ".join(rows).split()
    if np.all(widths == 4) and toks[::4].count(b"3") == len(rows):  # the usual all-triangles file
        sizes = np.full(len(rows), 3, dtype=np.int64)
        del toks[::4]
        corners = _ints(path, toks, rows, lines, "face")
    else:
        starts = np.cumsum(widths) - widths
        sizes = _ints(path, [toks[i] for i in starts.tolist()], rows, lines, "face size")
        extra = widths - 1 - sizes
        bad = np.flatnonzero((sizes < 3) | ~np.isin(extra, (0, 1, 3, 4)))
        if bad.size:
            i = int(bad[0])
            if sizes[i] < 3:
                msg = f"a face needs at least 3 vertices; this one says {sizes[i]}"
            else:
                msg = (f"a face of {sizes[i]} vertices needs {sizes[i]} indices (then 0, 1, 3 or 4 colour "
                       f"values); this line has {widths[i] - 1} values")
            raise FormatError(path, msg, line=lines[i])
        first = np.cumsum(sizes) - sizes
        within = np.arange(int(sizes.sum()), dtype=np.int64) - np.repeat(first, sizes)
        idx = np.repeat(starts + 1, sizes) + within
        corners = _ints(path, [toks[i] for i in idx.tolist()], rows, lines, "face")
    out_of_range = np.flatnonzero((corners < 0) | (corners >= n_vertices))
    if out_of_range.size:
        c = int(out_of_range[0])
        face = int(np.searchsorted(np.cumsum(sizes), c, side="right"))
        raise FormatError(path, f"face vertex index {corners[c]} is out of range 0..{n_vertices - 1}",
                          line=lines[face])
    triangles, _ = fan_triangulate(corners, sizes)
    if np.any(sizes > 3):
        logger.info("%s: %d polygons fan-triangulated", path, int(np.sum(sizes > 3)))
    return triangles


def read_off(path: Path, *, faces: bool = True) -> MeshData:
    """Read an ASCII OFF file (see the module docstring for the variants accepted)."""
    data = read_bytes(path)
    check_text(path, data, "OFF")
    data = normalize_text(data)
    # the header from the first lines alone: counts are checked before the whole file is split
    prefix = data[: 1 << 16]
    rows, numbers = _significant_lines(prefix if len(data) > len(prefix) else data)
    if len(rows) < 3 and len(data) > len(prefix):
        rows, numbers = _significant_lines(data)
    if not rows:
        raise FormatError(path, "empty file: no OFF header")
    line0 = numbers[0]
    head = rows[0].split()
    m = _HEADER_RE.match(head[0])
    if m is None:
        raise FormatError(
            path,
            f"not an OFF file: the first line is {head[0][:20].decode('ascii', 'replace')!r}, "
            "not an OFF header",
            line=line0,
        )
    st, color, normals, four, ndim = (g is not None for g in m.groups())
    if four or ndim:
        raise FormatError(path, f"{head[0].decode()} (4-D or n-D vertices) is not supported", line=line0)
    rest = head[1:]
    if rest and rest[0].upper() == b"BINARY":
        raise FormatError(path, "binary OFF is not supported", line=line0)
    body = 1
    count_line = line0
    if not rest:
        if len(rows) < 2:
            raise FormatError(path, "no vertex/face count line after the header", line=line0)
        count_line, rest = numbers[1], rows[1].split()
        body = 2
    if len(rest) not in (2, 3):
        raise FormatError(path, f"the count line needs 'vertices faces [edges]'; it has {len(rest)} values",
                          line=count_line)
    try:
        n_v, n_f = int(rest[0]), int(rest[1])
    except ValueError:
        raise FormatError(path, "the vertex and face counts are not integers", line=count_line) from None
    if n_v < 0 or n_f < 0:
        raise FormatError(path, "negative vertex or face count", line=count_line)
    check_memory(path, "vertex", n_v, 24, file_size=len(data))
    check_memory(path, "face", n_f, 24, file_size=len(data))
    check_parse_memory(path, "OFF", data, *PARSE_COST)
    if len(data) > len(prefix):
        rows, numbers = _significant_lines(data)
    have = len(rows) - body
    if have < n_v + n_f:
        raise FormatError(path, f"the header announces {n_v} vertices and {n_f} faces, but the file ends "
                          f"after {have} data lines (truncated, or wrong counts)", line=numbers[-1])
    if have > n_v + n_f:
        raise FormatError(path, f"more data than the header's {n_v} vertices and {n_f} faces announce "
                          "(wrong counts?)", line=numbers[body + n_v + n_f])
    refuse_digit_separators(path, rows[body:], numbers[body:], "vertex" if n_v else "face")
    out = _vertices(
        path, rows[body : body + n_v], numbers[body : body + n_v], normals=normals, color=color, st=st
    )
    if faces and n_f:
        out.faces = _faces(path, rows[body + n_v:], numbers[body + n_v:], n_v)
    return out


def write_off(path: Path, vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray | None,
              uvs: np.ndarray | None, *, comment: str) -> None:
    """``[ST][C]OFF``: positions as shortest exact reprs, colours (when given) as 0..255 integers, then s t.

    ``comment`` is not written (see below).
    """
    keyword = ("ST" if uvs is not None else "") + ("C" if colors is not None else "") + "OFF"
    parts = [f"{x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
    if colors is not None:
        q = np.rint(colors * 255.0).astype(np.int64).tolist()
        parts = [f"{p} {' '.join(map(str, c))}" for p, c in zip(parts, q, strict=True)]
    if uvs is not None:
        parts = [f"{p} {s!r} {t!r}" for p, (s, t) in zip(parts, uvs.tolist(), strict=True)]
    with path.open("wb") as fh:
        # no comment line: lapy and other simple readers take the line after the keyword for the counts
        fh.write(f"{keyword}\n{vertices.shape[0]} {faces.shape[0]} 0\n".encode())
        fh.write("".join(f"{p}\n" for p in parts).encode("ascii"))
        fh.write("".join(f"3 {a} {b} {c}\n" for a, b, c in faces.tolist()).encode("ascii"))

"""PLY through plyfile: ASCII and binary (either byte order), vertex colours and texture coordinates."""

from __future__ import annotations

import io
import re
import warnings
from pathlib import Path
from typing import BinaryIO

import numpy as np
import plyfile
from numpy.lib.recfunctions import structured_to_unstructured

from ..errors import FormatError
from ._common import (
    MeshData,
    check_memory,
    check_parse_memory,
    fan_triangulate,
    logger,
    normalize_text,
    open_input,
    read_open,
    strip_bom,
)

#: peak memory of plyfile's ASCII reader per byte and per word of the file (held to by tests/io)
ASCII_PARSE_COST = (3.0, 80.0)

__all__ = ["read_ply", "write_ply"]

_FACE_LISTS = ("vertex_indices", "vertex_index")
_COLOR_NAMES = (("red", "green", "blue", "alpha"), ("r", "g", "b", "a"),
                ("diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"))
_UV_NAMES = (("s", "t"), ("u", "v"), ("texture_u", "texture_v"), ("texture_s", "texture_t"))
_ELEMENT_RE = re.compile(rb"^element\s+(\S+)\s+(\S+)\s*$", re.MULTILINE)
_HEADER_END_RE = re.compile(rb"end_header\r?\n")


_HEADER_LINE_RE = re.compile(rb"^\s*(element|property)\b(.*)$", re.MULTILINE)


def _check_counts(path: Path, head: bytes, size: int) -> None:
    """Cheap guards before plyfile allocates arrays, from the header alone.

    A corrupt header can declare billions of rows.  Each element's count
    times what a row takes in memory (8 bytes per scalar property, 32 per
    list: three float64/int64 values and a length) must stay under
    :func:`~spmorph.io.max_bytes`; and each row takes at least one byte of
    the file, so a count above the file size is an error found without
    reading (or allocating) anything.
    """
    end = _HEADER_END_RE.search(head)
    header = head[: end.end()] if end else head
    elements: list[tuple[str, int | None, int]] = []  # name, count, bytes per row
    for kind, rest in _HEADER_LINE_RE.findall(header):
        if kind == b"element":
            parts = rest.split()
            name = parts[0].decode("ascii", "replace") if parts else "?"
            try:
                count: int | None = int(parts[1])
            except (IndexError, ValueError):
                count = None  # plyfile reports it
            elements.append((name, count, 0))
        elif elements:
            name, count, row = elements[-1]
            elements[-1] = (name, count, row + (32 if rest.split()[:1] == [b"list"] else 8))
    for name, count, row in elements:
        if count is None:
            continue
        if count < 0:
            raise FormatError(path, f"header declares a negative count ({count}) of {name!r} elements")
        if count > size:
            raise FormatError(
                path, f"header declares {count} {name!r} elements, "
                f"more than the file's {size} bytes can hold (truncated or corrupt)"
            )
        check_memory(path, repr(name), count, max(row, 8))


def _check_trailing(path: Path, ply: plyfile.PlyData, head: bytes, total: int) -> None:
    """A binary file read through the fixed-size fast path must end with its last element.

    Bytes left over mean the header's counts are wrong (say, 70 faces
    declared and 80 stored): refused rather than silently dropping data.
    A few stray bytes (less than one record of the last element, e.g. a
    final newline) are tolerated.
    """
    if ply.text or not ply.elements:
        return
    sizes = []
    for e in ply.elements:
        data = e.data
        if data.dtype.hasobject:
            return  # variable-length lists: no size to compare with
        sizes.append(data.dtype.itemsize)
    expected = sum(len(e.data) * k for e, k in zip(ply.elements, sizes, strict=True))
    end = _HEADER_END_RE.search(head)
    if end is None:
        return
    extra = total - end.end() - expected
    if extra >= max(sizes[-1], 1):
        last = ply.elements[-1]
        raise FormatError(path, f"{extra} bytes after the declared {len(last.data)} {last.name!r} elements "
                          "(wrong counts in the header?)")


def _plyfile_read(path: Path, stream: BinaryIO, known: dict) -> plyfile.PlyData:
    # plyfile (through numpy's loadtxt) warns on some corrupt bodies, e.g. "input contained no data";
    # the problem is reported as a FormatError (or by the checks after), so the warning goes to the log
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            stream.seek(0)
            return plyfile.PlyData.read(stream, mmap="c", known_list_len=known)
        finally:
            for w in caught:
                logger.debug("%s: warning inside plyfile: %s: %s", path, w.category.__name__, w.message)


def _ascii_body(path: Path, data: bytes) -> bytes:
    """An ASCII PLY without byte-order mark, CR line ends and blank body lines; digit separators refused.

    plyfile reads one row per line (a blank line is an "early end-of-line")
    and converts with Python's ``float``/``int``, which accept ``1_0``.
    """
    data = normalize_text(data)
    end = _HEADER_END_RE.search(data)
    if end is None:
        return data  # plyfile names what is missing
    header, body = data[: end.end()], data[end.end():]
    under = body.find(b"_")
    if under >= 0:
        line = header.count(b"\n") + body.count(b"\n", 0, under) + 1
        token = body[body.rfind(b"\n", 0, under) + 1:].split(b"\n", 1)[0].split()
        bad = next((t for t in token if b"_" in t), b"_")
        raise FormatError(path, f"{bad.decode('ascii', 'replace')[:40]!r} is not a number "
                          "('_' digit separators are Python syntax, not PLY)", line=line)
    if b"\n\n" in body or body.startswith(b"\n") or b"\n \n" in body:
        body = b"\n".join(ln for ln in body.split(b"\n") if ln.strip()) + b"\n"
    return header + body


def _load(path: Path) -> plyfile.PlyData:
    """Read with plyfile, trying its memory-mapped fixed-length-list fast path for triangles first.

    Binary files are read from the open (regular) file, memory-mapped;
    ASCII files, and any file with a byte-order mark or CR line ends in its
    header, from a normalized copy in memory (see :func:`_ascii_body`).
    """
    with open_input(path) as fh:
        size = fh.seek(0, io.SEEK_END)
        fh.seek(0)
        head = fh.read(1 << 16)
        clean_head = strip_bom(head)
        _check_counts(path, normalize_text(clean_head), size)
        text = re.search(rb"^format\s+ascii\b", clean_head, re.MULTILINE) is not None
        if text or clean_head is not head or b"\r" in head.split(b"end_header", 1)[0]:
            fh.seek(0)
            data = read_open(path, fh)
            if text:
                check_parse_memory(path, "ASCII PLY", data, *ASCII_PARSE_COST)
            data = _ascii_body(path, data) if text else _binary_header(data)
            return _parse(path, io.BytesIO(data), data[: 1 << 16], len(data))
        return _parse(path, fh, head, size)


def _binary_header(data: bytes) -> bytes:
    """A binary PLY with its header's byte-order mark and CR line ends removed (the body untouched)."""
    data = strip_bom(data)
    end = data.find(b"end_header")
    if end < 0:
        return data
    stop = data.find(b"\n", end) + 1 or len(data)
    return normalize_text(data[:stop]).rstrip(b"\n") + b"\n" + data[stop:]


def _parse(path: Path, stream: BinaryIO, head: bytes, size: int) -> plyfile.PlyData:
    known = {"face": {name: 3 for name in _FACE_LISTS} | {"texcoord": 6}}
    try:
        try:
            ply = _plyfile_read(path, stream, known)
        except plyfile.PlyElementParseError as exc:
            if "unexpected list length" not in str(exc) and not (
                "'vertex'" in str(exc) and "list" in str(exc)
            ):
                raise
            logger.debug("%s: faces are not all triangles (or the vertex element has lists); "
                         "reading them one by one", path)
            return _plyfile_read(path, stream, {})
        _check_trailing(path, ply, head, size)
        return ply
    except FormatError:
        raise
    except plyfile.PlyParseError as exc:
        hint = ""
        if "early end-of-file" in str(exc):
            hint = " (the file is truncated"
            hint += ", or some faces have fewer than 3 vertices)" if "'face'" in str(exc) else ")"
        raise FormatError(path, f"malformed PLY: {exc}{hint}") from None
    except OSError as exc:
        raise FormatError(path, f"cannot read the file ({exc.strerror or exc})") from None
    except Exception as exc:  # noqa: BLE001 - anything plyfile/numpy raise on corrupt input
        logger.debug("%s: plyfile failed", path, exc_info=True)
        raise FormatError(path, f"malformed PLY ({type(exc).__name__}: {exc})") from None


def _columns(data: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """``(n, k)`` array of the named fields.

    A view into plyfile's (memory-mapped) records when they share one type,
    so that the TriMesh constructor's copy is the only one.
    """
    fields = data[list(names)]
    kinds = {fields.dtype[n] for n in names}
    if len(kinds) == 1 and not data.dtype.hasobject:  # no view through records that hold lists
        return structured_to_unstructured(fields)
    return np.column_stack([np.asarray(data[n]) for n in names])


def _vertex_attributes(path: Path, vertex: plyfile.PlyElement) -> MeshData:
    data = vertex.data
    names = set(data.dtype.names or ())
    if not {"x", "y", "z"} <= names:
        raise FormatError(path, f"the 'vertex' element has no x, y, z properties (it has {sorted(names)})")
    lists = [p.name for p in vertex.properties if isinstance(p, plyfile.PlyListProperty)]
    if lists:
        logger.info("%s: list properties of the 'vertex' element ignored: %s", path, ", ".join(lists))
    out = MeshData(vertices=_columns(data, ("x", "y", "z")))
    for r, g, b, a in _COLOR_NAMES:
        if {r, g, b} <= names:
            cols = (r, g, b, a) if a in names else (r, g, b)
            c = _columns(data, cols)
            if np.issubdtype(c.dtype, np.integer) and c.dtype.itemsize == 2:
                c = c / 65535.0  # ushort colours
            out.colors = c
            break
    for u, v in _UV_NAMES:
        if {u, v} <= names:
            out.uvs = _columns(data, (u, v))
            break
    if {"nx", "ny", "nz"} <= names:
        out.normals = _columns(data, ("nx", "ny", "nz"))
    return out


def _faces(path: Path, face: plyfile.PlyElement) -> np.ndarray:
    data = face.data
    name = next((n for n in _FACE_LISTS if n in (data.dtype.names or ())), None)
    if name is None:
        lists = [p.name for p in face.properties if isinstance(p, plyfile.PlyListProperty)]
        if not lists:
            raise FormatError(path, "the 'face' element has no list property of vertex indices")
        name = lists[0]
    col = data[name]
    if col.dtype != object:  # fast path: a fixed-length (m, 3) block
        idx = np.asarray(col)  # (m, 3), a view; TriMesh converts to int64 as it copies
        if not np.issubdtype(idx.dtype, np.integer):
            raise FormatError(path, f"face indices have type {idx.dtype}, not an integer type")
        return idx.reshape(-1, 3)
    sizes = np.fromiter(map(len, col), dtype=np.int64, count=len(col))
    if sizes.size and sizes.min() < 3:
        bad = int(np.flatnonzero(sizes < 3)[0])
        raise FormatError(path, f"face {bad} has {sizes[bad]} vertices; a face needs at least 3")
    if sizes.size == 0:
        return np.zeros((0, 3), dtype=np.int64)
    corners = np.concatenate(list(col))
    if not np.issubdtype(corners.dtype, np.integer):
        raise FormatError(path, f"face indices have type {corners.dtype}, not an integer type")
    triangles, _ = fan_triangulate(corners.astype(np.int64), sizes)
    if np.any(sizes > 3):
        logger.info("%s: %d polygons with more than 3 corners fan-triangulated", path, int(np.sum(sizes > 3)))
    return triangles


def read_ply(path: Path, *, faces: bool = True) -> MeshData:
    """Read a PLY file's ``vertex`` element and (``faces=True``) its ``face`` element."""
    ply = _load(path)
    elements = {e.name: e for e in ply.elements}
    if "vertex" not in elements:
        raise FormatError(path, f"no 'vertex' element (elements: {sorted(elements)})")
    try:
        out = _vertex_attributes(path, elements["vertex"])
        if faces and "face" in elements:
            out.faces = _faces(path, elements["face"])
    except FormatError:
        raise
    except (ValueError, TypeError) as exc:
        raise FormatError(path, f"malformed PLY data ({exc})") from None
    return out


def _header(mesh_vertex: np.ndarray, face: np.ndarray, *, text: bool, comments: list[str]) -> bytes:
    elements = [plyfile.PlyElement.describe(mesh_vertex, "vertex")]
    elements.append(plyfile.PlyElement.describe(face, "face", len_types={"vertex_indices": "u1"}))
    data = plyfile.PlyData(elements, text=text, byte_order="<", comments=comments)
    return (data.header + "\n").encode("ascii")


def write_ply(path: Path, vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray | None,
              uvs: np.ndarray | None, *, binary: bool, comment: str) -> None:
    """Binary little-endian (or ASCII) PLY: double x, y, z; uchar colours; double s, t; int faces.

    The header comes from plyfile; the body is written with numpy in one go
    (plyfile serializes list properties one face at a time, 1.4 s per
    million faces).
    """
    n = vertices.shape[0]
    fields = [("x", "<f8"), ("y", "<f8"), ("z", "<f8")]
    channels: tuple[str, ...] = ()
    if colors is not None:
        channels = ("red", "green", "blue", "alpha")[: colors.shape[1]]
        fields += [(c, "u1") for c in channels]
    if uvs is not None:
        fields += [("s", "<f8"), ("t", "<f8")]
    vertex = np.empty(n, dtype=fields)
    for k, c in enumerate("xyz"):
        vertex[c] = vertices[:, k]
    if colors is not None:
        q = np.rint(colors * 255.0).astype(np.uint8)
        for k, c in enumerate(channels):
            vertex[c] = q[:, k]
    if uvs is not None:
        vertex["s"], vertex["t"] = uvs[:, 0], uvs[:, 1]
    index_type = "<i4" if n <= np.iinfo(np.int32).max else "<u4"
    face = np.empty(faces.shape[0], dtype=[("vertex_indices", index_type, (3,))])  # for the header only
    header = _header(vertex, face, text=not binary, comments=[comment])
    with path.open("wb") as fh:
        fh.write(header)
        if binary:
            fh.write(vertex.tobytes())
            body = np.empty(faces.shape[0], dtype=[("n", "u1"), ("i", index_type, (3,))])
            body["n"] = 3
            body["i"] = faces
            fh.write(body.tobytes())
        else:
            parts = [f"{x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
            if colors is not None:
                q = np.column_stack([vertex[c] for c in channels]).tolist()
                parts = [f"{p} {' '.join(map(str, c))}" for p, c in zip(parts, q, strict=True)]
            if uvs is not None:
                parts = [f"{p} {s!r} {t!r}" for p, (s, t) in zip(parts, uvs.tolist(), strict=True)]
            fh.write("".join(f"{p}\n" for p in parts).encode("ascii"))
            fh.write("".join(f"3 {a} {b} {c}\n" for a, b, c in faces.tolist()).encode("ascii"))

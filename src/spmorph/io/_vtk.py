"""Legacy VTK (``.vtk``): POLYDATA and UNSTRUCTURED_GRID, ASCII and binary, file versions 1.0 to 5.1.

Why a reader of its own: meshio reads unstructured grids only (POLYDATA,
what VTK, PyVista and lapy write, is refused) and, like VTK's own reader,
allocates whatever a header declares (a 111-byte STRUCTURED_POINTS header
asks for gigabytes).  The format is small and documented (Kitware, "VTK
File Formats"): here every declared count is checked against the memory
limit and the bytes left in the file before anything is allocated, numbers
are parsed by numpy in one call per section (``np.fromstring``, which, unlike
Python's ``float``, refuses ``1_0``), and errors name the line.

Written files are ``# vtk DataFile Version 4.2`` POLYDATA (the classic cell
layout that lapy's ``TriaMesh.read_vtk``, VTK 6 to 9, PyVista and ParaView
read), points as ``double``, colours as ``SCALARS RGB unsigned_char 3``
(VTK reads them as an unsigned-char RGB array), texture coordinates as
``TEXTURE_COORDINATES``.  lapy reads ASCII files only, hence ASCII is the
default for ``.vtk``.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path
from typing import BinaryIO

import numpy as np

from ..errors import FormatError
from ._common import MeshData, check_memory, check_parse_memory, logger, normalize_text, read_bytes, strip_bom
from ._numtext import number_text
from ._vtkcells import CellBlocks, point_attributes

#: peak memory of the ASCII reader per byte of file, beyond its arrays (held to by tests/io)
ASCII_PARSE_COST = (3.0, 0.0)

__all__ = ["read_vtk", "write_vtk", "as_declared"]

_TYPES = {
    "unsigned_char": "u1",
    "char": "i1",
    "unsigned_short": "u2",
    "short": "i2",
    "unsigned_int": "u4",
    "int": "i4",
    "unsigned_long": "u8",
    "long": "i8",
    "float": "f4",
    "double": "f8",
    "vtkidtype": "i4",  # VTK writes vtkIdType arrays of legacy files as 32-bit integers
    "vtktypeint8": "i1",
    "vtktypeuint8": "u1",
    "vtktypeint16": "i2",
    "vtktypeuint16": "u2",
    "vtktypeint32": "i4",
    "vtktypeuint32": "u4",
    "vtktypeint64": "i8",
    "vtktypeuint64": "u8",
    "vtktypefloat32": "f4",
    "vtktypefloat64": "f8",
}
_SURFACES = ("POLYDATA", "UNSTRUCTURED_GRID")
_CELL_SECTIONS = ("VERTICES", "LINES", "POLYGONS", "TRIANGLE_STRIPS")
# a line that starts a new section (a keyword), as opposed to one of numbers (nan and inf are numbers);
# searched from each line end (a literal that the regex engine skips to), not from every byte
_KEYWORD = rb"[ \t]*(?!(?:nan|inf)(?![A-Za-z_]))[A-Za-z_]"
_KEYWORD_HERE = re.compile(_KEYWORD, re.IGNORECASE)
_KEYWORD_NEXT = re.compile(rb"\n" + _KEYWORD, re.IGNORECASE)
_NUMBER = re.compile(
    rb"[+-]?(?:\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?|nan|inf|infinity)", re.IGNORECASE
)
_INTEGER = re.compile(rb"[+-]?\d+")


class _Reader:
    """A cursor over the file's bytes: header lines and the numeric sections between them."""

    def __init__(self, path: Path, data: bytes) -> None:
        self.path = path
        self.data = data
        self.pos = 0
        self.binary = False
        self.parse_checked = False

    def line_number(self, pos: int | None = None) -> int:
        return self.data.count(b"\n", 0, self.pos if pos is None else pos) + 1

    def error(self, message: str, pos: int | None = None) -> FormatError:
        return FormatError(self.path, message, line=self.line_number(pos))

    def raw_line(self) -> bytes | None:
        """The next line as it is (without its line end), or None at the end."""
        if self.pos >= len(self.data):
            return None
        end = self.data.find(b"\n", self.pos)
        end = len(self.data) if end < 0 else end
        line = self.data[self.pos:end].rstrip(b"\r")
        self.start = self.pos
        self.pos = end + 1
        return line

    def line(self) -> list[str] | None:
        """The next non-blank line's words, or None at the end of the file."""
        while True:
            raw = self.raw_line()
            if raw is None:
                return None
            if raw.strip():
                try:
                    return raw.decode("ascii").split()
                except UnicodeDecodeError:
                    raise self.error(
                        "binary data where a VTK keyword line was expected", self.start
                    ) from None

    def peek(self) -> list[str] | None:
        """The next line's words without moving on; None at the end or before binary data."""
        pos, start = self.pos, getattr(self, "start", 0)
        try:
            words = self.line()
        except FormatError:
            words = None
        self.pos, self.start = pos, start
        return words

    def count(self, word: str, what: str) -> int:
        if not _INTEGER.fullmatch(word.encode()):
            raise self.error(f"{what}: {word[:40]!r} is not an integer count", self.start)
        value = int(word)
        if value < 0:
            raise self.error(f"{what}: negative count ({value})", self.start)
        return value

    def dtype(self, word: str, what: str) -> np.dtype:
        code = _TYPES.get(word.lower())
        if code is None:
            raise self.error(f"{what}: unknown data type {word[:40]!r}", self.start)
        return np.dtype((">" if self.binary else "=") + code)

    def numbers(self, count: int, dtype: np.dtype, what: str) -> np.ndarray:
        """``count`` values of ``dtype`` from here: raw big-endian bytes, or whitespace-separated text.

        Binary values are a read-only view of the file's bytes in the file's
        (big-endian) byte order; their one conversion to native numbers is
        the copy that :class:`~spmorph.geometry.TriMesh` makes anyway.  Text
        values are native.
        """
        left = len(self.data) - self.pos
        declared = dtype
        start = self.pos  # line numbers are counted only for an error (a pass over the file before here)
        if not self.binary:  # text is parsed wide, then taken to the declared type (as VTK does)
            dtype = np.dtype("i8") if dtype.kind in "iu" else np.dtype("f8")
        check_memory(self.path, what, count, max(dtype.itemsize, 8), file_size=len(self.data))
        if self.binary:
            need = count * dtype.itemsize
            if need > left:
                raise self.error(f"{what}: {count} values of {dtype.itemsize} bytes need {need} bytes, "
                                 f"but {left} are left (truncated, or wrong counts)", start)
            values = np.frombuffer(self.data, dtype=dtype, count=count, offset=self.pos)
            self.pos += need
            while self.pos < len(self.data) and self.data[self.pos] in b" \t\r\n":
                self.pos += 1  # the line end after a binary block
            return values
        if count > (left + 1) // 2:
            raise self.error(f"{what}: {count} numbers cannot fit in the {left} bytes left "
                             "(truncated, or wrong counts)", start)
        if not self.parse_checked:  # after the first section's declared counts, before any parsing
            check_parse_memory(self.path, "ASCII VTK", self.data, *ASCII_PARSE_COST)
            self.parse_checked = True
        end = _block_end(self.data, self.pos)
        block = self.data[self.pos:end]
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                # (numpy reads a blank string as [-1.0]: isspace, which stops at the first number, guards it)
                values = (np.fromstring(block, dtype=dtype, sep=" ") if block and not block.isspace()
                          else np.zeros(0, dtype))
        except (ValueError, DeprecationWarning):
            values = np.zeros(0, dtype)
            count_ok = False
        else:
            count_ok = values.size == count
        if not count_ok:
            self._explain(block, count, dtype, what)
        self.pos = end
        try:
            return as_declared(self.path, values, declared.newbyteorder("="), what)
        except FormatError as exc:  # a value out of the declared type's range: name the section's line
            raise self.error(exc.detail, start) from None

    def _explain(self, block: bytes, count: int, dtype: np.dtype, what: str) -> None:
        pattern = _INTEGER if dtype.kind in "iu" else _NUMBER
        for k, m in enumerate(re.finditer(rb"\S+", block)):
            if k >= count:
                raise self.error(f"{what}: more than the {count} values declared", self.pos + m.start())
            if not pattern.fullmatch(m.group()):
                kind = "an integer" if dtype.kind in "iu" else "a number"
                raise self.error(f"{what}: {m.group().decode('ascii', 'replace')[:40]!r} is not {kind}",
                                 self.pos + m.start())
        found = len(re.findall(rb"\S+", block))
        if found == count:  # every token looks right: a value out of the type's range
            raise self.error(f"{what}: a value does not fit the declared type {dtype.name}", self.pos)
        raise self.error(
            f"{what}: {count} values declared, {found} found (truncated, or wrong counts)", self.pos
        )


def _block_end(data: bytes, pos: int) -> int:
    """Where the numbers that start at ``pos`` (a line start) end: the next keyword line, or the end."""
    if _KEYWORD_HERE.match(data, pos):
        return pos
    match = _KEYWORD_NEXT.search(data, pos)
    return match.start() + 1 if match else len(data)


def as_declared(path: Path, values: np.ndarray, dtype: np.dtype, what: str) -> np.ndarray:
    """Text values in their declared type: float32 rounded as the writer meant; integers range-checked."""
    if dtype.kind == "f":
        return values.astype(dtype) if dtype.itemsize < 8 else values
    info = np.iinfo(dtype)
    if values.size and (values.min() < info.min or values.max() > info.max):
        raise FormatError(path, f"{what}: a value does not fit the declared type {dtype.name}")
    return values


def read_vtk(path: Path, *, faces: bool = True) -> MeshData:
    """Read a legacy VTK POLYDATA or UNSTRUCTURED_GRID file."""
    data = strip_bom(read_bytes(path))
    if not data:
        raise FormatError(path, "empty file")
    if re.search(rb"^[ \t]*ASCII[ \t]*\r?$", data[:1024], re.MULTILINE | re.IGNORECASE):
        data = normalize_text(data)  # CR line ends; binary files keep their bytes
    r = _Reader(path, data)
    first = r.raw_line() or b""
    if not re.match(rb"\s*#\s*vtk\s+DataFile\s+Version\s+\d", first, re.IGNORECASE):
        raise FormatError(
            path,
            f"not a legacy VTK file: the first line is {first[:40].decode('ascii', 'replace')!r}, "
            "not '# vtk DataFile Version x.x'",
            line=1,
        )
    version = re.search(rb"Version\s+(\d+)(?:\.(\d+))?", first, re.IGNORECASE)
    major = int(version.group(1)) if version else 0
    r.raw_line()  # the title
    mode = r.line()
    if mode is None or mode[0].upper() not in ("ASCII", "BINARY"):
        raise r.error("the third line must be ASCII or BINARY", r.start if mode else None)
    r.binary = mode[0].upper() == "BINARY"
    words = r.line()
    while words and words[0].upper() == "FIELD":
        _skip_field(r, words)
        words = r.line()
    if not words or words[0].upper() != "DATASET" or len(words) < 2:
        raise r.error(
            "expected 'DATASET POLYDATA' or 'DATASET UNSTRUCTURED_GRID'", r.start if words else None
        )
    kind = words[1].upper()
    if kind not in _SURFACES:
        raise r.error(f"DATASET {words[1][:40]}: spmorph reads surface meshes (POLYDATA, UNSTRUCTURED_GRID), "
                      "not structured grids or images", r.start)
    cells = CellBlocks(path)
    points: np.ndarray | None = None
    ugrid: dict[str, np.ndarray | None] = {}
    attributes: list[tuple[str, str, np.ndarray]] = []
    while (words := r.line()) is not None:
        key = words[0].upper()
        if key == "POINTS":
            if len(words) < 3:
                raise r.error("POINTS needs a count and a data type", r.start)
            n = r.count(words[1], "POINTS")
            dt = r.dtype(words[2], "POINTS")
            points = r.numbers(3 * n, dt, "POINTS").reshape(n, 3)
        elif key in _CELL_SECTIONS or key == "CELLS":
            conn, offsets = _cell_section(r, words, major)
            if key == "POLYGONS":
                cells.add_polygons(conn, offsets)
            elif key == "TRIANGLE_STRIPS":
                cells.add_strips(conn, offsets)
            elif key == "CELLS":
                ugrid["connectivity"], ugrid["offsets"] = conn, offsets
            else:
                cells.skip({"VERTICES": "vertex", "LINES": "line"}[key],
                           conn.shape[0] if offsets is None else max(offsets.size - 1, 0))
        elif key == "CELL_TYPES":
            if len(words) < 2:
                raise r.error("CELL_TYPES needs a count", r.start)
            ugrid["types"] = r.numbers(r.count(words[1], "CELL_TYPES"), np.dtype(">i4" if r.binary else "i8"),
                                       "CELL_TYPES")
        elif key in ("POINT_DATA", "CELL_DATA"):
            if len(words) < 2:
                raise r.error(f"{key} needs a count", r.start)
            count = r.count(words[1], key)
            arrays = _data_section(r, count, key)
            if key == "POINT_DATA":
                attributes += arrays
        elif key == "METADATA":
            _skip_metadata(r)
        elif key == "FIELD":
            _skip_field(r, words)
        else:
            raise r.error(f"unexpected {words[0][:40]!r} in a {kind} dataset", r.start)
    if points is None:
        raise FormatError(path, "no POINTS section")
    if ugrid:
        if "types" not in ugrid or "connectivity" not in ugrid:
            raise FormatError(path, "an UNSTRUCTURED_GRID needs both CELLS and CELL_TYPES")
        connectivity, types = ugrid["connectivity"], ugrid["types"]
        assert connectivity is not None and types is not None  # both sections were read
        cells.add_cells(connectivity, ugrid["offsets"], types)
    out = MeshData(vertices=points)  # binary: the file's big-endian doubles, converted by TriMesh
    attrs = point_attributes(path, attributes, points.shape[0])
    out.colors, out.uvs, out.normals = attrs.get("colors"), attrs.get("uvs"), attrs.get("normals")
    if faces:
        out.faces = cells.faces()
    return out


def _cell_section(r: _Reader, words: list[str], major: int) -> tuple[np.ndarray, np.ndarray | None]:
    """Connectivity and ``n + 1`` offsets of a POLYGONS/TRIANGLE_STRIPS/VERTICES/LINES/CELLS section.

    Versions before 5 store ``k i0 .. ik-1`` per cell; version 5 ``OFFSETS``
    and ``CONNECTIVITY`` arrays (told apart by what follows, not by the
    version line, which writers get wrong).  Cells all of one size ``k`` in
    the older layout come as ``(n, k)`` rows (a view, no copy) and no
    offsets (see :class:`~spmorph.io._vtkcells.CellBlocks`).
    """
    key = words[0].upper()
    if len(words) < 3:
        raise r.error(f"{key} needs two counts", r.start)
    n = r.count(words[1], key)
    size = r.count(words[2], key)
    nxt = r.peek()
    if nxt and nxt[0].upper() == "OFFSETS":
        r.line()
        dt = r.dtype(nxt[1] if len(nxt) > 1 else "", f"{key} OFFSETS")
        offsets = r.numbers(n, dt, f"{key} OFFSETS")
        header = r.line()
        if not header or header[0].upper() != "CONNECTIVITY":
            raise r.error(f"{key}: CONNECTIVITY expected after OFFSETS", r.start if header else None)
        dt = r.dtype(header[1] if len(header) > 1 else "", f"{key} CONNECTIVITY")
        return r.numbers(size, dt, f"{key} CONNECTIVITY"), offsets
    if major >= 5 and n and size:
        logger.debug("%s: a version-5 file with version-4 cells", r.path)
    flat = r.numbers(size, np.dtype(">i4" if r.binary else "i8"), key)
    return _split_counted(r, flat, n, key)


def _split_counted(r: _Reader, flat: np.ndarray, n: int, key: str) -> tuple[np.ndarray, np.ndarray | None]:
    """``[k, i0, .., ik-1] * n`` to connectivity and offsets (or ``(n, k)`` rows, when all ``k`` are one)."""
    if n == 0:
        if flat.size:
            raise r.error(f"{key}: 0 cells but {flat.size} values")
        return flat, np.zeros(1, dtype=np.int64)
    if flat.size % n == 0:  # all cells of one size (the usual case)
        k = flat.size // n - 1
        rows = flat.reshape(n, k + 1)
        if k >= 0 and np.all(rows[:, 0] == k):
            return rows[:, 1:], None
    heads = np.empty(n, dtype=np.int64)
    pos = 0
    values = flat.tolist()
    total = len(values)
    for i in range(n):
        if pos >= total:
            raise r.error(f"{key}: the values end inside cell {i} of {n}")
        k = values[pos]
        if k < 0:
            raise r.error(f"{key}: cell {i} declares {k} points")
        heads[i] = pos
        pos += k + 1
    if pos != total:
        raise r.error(f"{key}: the cells take {pos} values, but {total} are declared")
    sizes = flat[heads]
    keep = np.ones(total, dtype=bool)
    keep[heads] = False
    return flat[keep], np.r_[0, np.cumsum(sizes)]


def _data_section(r: _Reader, n: int, where: str) -> list[tuple[str, str, np.ndarray]]:
    """The arrays of a POINT_DATA or CELL_DATA section: ``(name, role, values)``."""
    arrays: list[tuple[str, str, np.ndarray]] = []
    while (words := r.peek()) is not None:
        key = words[0].upper()
        if key in ("POINT_DATA", "CELL_DATA"):
            return arrays
        r.line()
        if key == "SCALARS":
            if len(words) < 3:
                raise r.error("SCALARS needs a name and a data type", r.start)
            comps = r.count(words[3], "SCALARS components") if len(words) > 3 else 1
            dt = r.dtype(words[2], f"SCALARS {words[1]}")
            nxt = r.peek()
            if nxt and nxt[0].upper() == "LOOKUP_TABLE":
                r.line()
            values = r.numbers(n * comps, dt, f"{where} SCALARS {words[1]}").reshape(n, comps)
            role = (
                "color" if words[2].lower() in ("unsigned_char", "vtktypeuint8") and comps in (3, 4) else ""
            )
            arrays.append((words[1], role, values))
        elif key == "COLOR_SCALARS":
            if len(words) < 3:
                raise r.error("COLOR_SCALARS needs a name and a component count", r.start)
            comps = r.count(words[2], "COLOR_SCALARS")
            dt = np.dtype("u1") if r.binary else np.dtype("f8")
            values = r.numbers(n * comps, dt, f"{where} COLOR_SCALARS {words[1]}").reshape(n, comps)
            if not r.binary:  # ASCII colour scalars are floats in [0, 1]; VTK stores them as bytes
                values = np.clip(np.rint(values * 255.0), 0, 255).astype(np.uint8)
            arrays.append((words[1], "color", values))
        elif key == "LOOKUP_TABLE":
            size = r.count(words[2], "LOOKUP_TABLE") if len(words) > 2 else 0
            r.numbers(4 * size, np.dtype("u1") if r.binary else np.dtype("f8"), "LOOKUP_TABLE")
        elif key in ("VECTORS", "NORMALS"):
            if len(words) < 3:
                raise r.error(f"{key} needs a name and a data type", r.start)
            values = r.numbers(3 * n, r.dtype(words[2], key), f"{where} {key} {words[1]}").reshape(n, 3)
            arrays.append((words[1], "normals" if key == "NORMALS" else "", values))
        elif key == "TEXTURE_COORDINATES":
            if len(words) < 4:
                raise r.error("TEXTURE_COORDINATES needs a name, a dimension and a data type", r.start)
            dim = r.count(words[2], "TEXTURE_COORDINATES")
            values = r.numbers(dim * n, r.dtype(words[3], key), f"{where} {key} {words[1]}").reshape(n, dim)
            arrays.append((words[1], "tcoords", values))
        elif key in ("TENSORS", "TENSORS6"):
            if len(words) < 3:
                raise r.error(f"{key} needs a name and a data type", r.start)
            r.numbers((9 if key == "TENSORS" else 6) * n, r.dtype(words[2], key), f"{where} {key}")
        elif key == "FIELD":
            arrays += _skip_field(r, words, keep=n)
        elif key == "METADATA":
            _skip_metadata(r)
        elif key == "GLOBAL_IDS" or key == "PEDIGREE_IDS":
            r.numbers(n, r.dtype(words[2] if len(words) > 2 else "", key), f"{where} {key}")
        else:
            raise r.error(f"unexpected {words[0][:40]!r} in {where}", r.start)
    return arrays


def _skip_field(r: _Reader, words: list[str], keep: int | None = None) -> list[tuple[str, str, np.ndarray]]:
    """A FIELD section; its arrays with ``keep`` tuples are returned (as unnamed-role arrays)."""
    if len(words) < 3:
        raise r.error("FIELD needs a name and an array count", r.start)
    arrays = []
    for _ in range(r.count(words[2], "FIELD")):
        head = r.line()
        if head is None or len(head) < 4:
            raise r.error("FIELD array needs 'name components tuples type'", r.start if head else None)
        comps, tuples = r.count(head[1], "FIELD array"), r.count(head[2], "FIELD array")
        values = r.numbers(
            comps * tuples, r.dtype(head[3], f"FIELD array {head[0]}"), f"FIELD array {head[0]}"
        )
        nxt = r.peek()
        if nxt and nxt[0].upper() == "METADATA":
            r.line()
            _skip_metadata(r)
        if keep is not None and tuples == keep:
            arrays.append((head[0], "", values.reshape(tuples, comps)))
    return arrays


def _skip_metadata(r: _Reader) -> None:
    """A METADATA block (VTK 8 and later): lines up to the next blank line."""
    while (raw := r.raw_line()) is not None and raw.strip():
        pass


def write_vtk(path: Path, vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray | None,
              uvs: np.ndarray | None, *, binary: bool, comment: str) -> None:
    """``# vtk DataFile Version 4.2`` POLYDATA: double points, ``3 a b c`` polygons, uint8 RGB(A), uvs."""
    n, m = vertices.shape[0], faces.shape[0]
    head = (f"# vtk DataFile Version 4.2\n{comment}\n{'BINARY' if binary else 'ASCII'}\n"
            f"DATASET POLYDATA\nPOINTS {n} double\n").encode("ascii")
    cells = np.empty((m, 4), dtype=np.int64)
    cells[:, 0] = 3
    cells[:, 1:] = faces
    with path.open("wb") as fh:
        fh.write(head)
        if faces.size and faces.max() > np.iinfo(np.int32).max:
            raise FormatError(
                path, "legacy VTK cells store 32-bit indices; use .vtp for more than 2**31 points"
            )
        _section(fh, vertices, ">f8", 3, binary)
        fh.write(f"POLYGONS {m} {4 * m}\n".encode("ascii"))
        _section(fh, cells, ">i4", 4, binary)
        if colors is None and uvs is None:
            return
        fh.write(f"POINT_DATA {n}\n".encode("ascii"))
        if colors is not None:
            k = colors.shape[1]
            fh.write(
                f"SCALARS {'RGB' if k == 3 else 'RGBA'} unsigned_char {k}\nLOOKUP_TABLE default\n".encode()
            )
            _section(fh, np.rint(colors * 255.0).astype(np.uint8), "u1", k, binary)
        if uvs is not None:
            fh.write(b"TEXTURE_COORDINATES uvs 2 double\n")
            _section(fh, uvs, ">f8", 2, binary)


def _section(fh: BinaryIO, values: np.ndarray, binary_type: str, per_line: int, binary: bool) -> None:
    """An array's values: big-endian bytes and a line end, or text lines of ``per_line`` numbers."""
    if binary:
        fh.write(values.astype(binary_type).tobytes())
        fh.write(b"\n")
    else:
        fh.writelines(number_text(values, per_line))

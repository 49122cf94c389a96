"""VTK XML PolyData (``.vtp``) and UnstructuredGrid (``.vtu``): ASCII, binary, appended; zlib, LZMA or LZ4.

Why a reader of its own: meshio reads no ``.vtp`` and decompresses whatever
a ``.vtu`` block header claims (a 5.5 MB file reached 8.5 GB), and VTK's own
reader (through PyVista) is an optional dependency with the same trust in
headers.  Here the XML part (everything before ``<AppendedData>``) is parsed
by :mod:`xml.etree.ElementTree` with document type declarations refused (no
entity expansion), and every array's size is checked before it is decoded:
its declared element count against the memory limit, the sizes in its
compression header against what the array must hold, and each compressed
block is inflated with an output bound (``max_length``), so that a lying
header cannot make a small file expand.  The blocks of a large array (64 or
more) are inflated in up to four threads (zlib and lzma release the GIL);
arrays that need no inflating are views of the file's bytes.

The binary layout is that of the VTK file formats document (Kitware, "VTK
File Formats"): each array is a header of ``header_type`` integers (the byte
count; or, compressed, the block count, block size, last block size and
each block's compressed size) followed by the data; inline ``binary`` arrays
are base64, the header encoded on its own when compressed.

Written files are version 1.0, little-endian, ``UInt64`` headers, with the
data appended raw (``binary=True``, zlib-compressed in 32 KiB blocks, as
VTK writes them; level 1, which is 3 to 4 times faster than zlib's default
and makes files 10 % larger) or as ASCII text; points ``Float64``, connectivity and
offsets ``Int32`` (``Int64`` for meshes with 2**31 or more corners or points: VTK reads
either, and the narrower type leaves a third less to inflate and convert), colours
``UInt8`` (the ``Scalars`` of the point data), texture coordinates ``Float64``
(``TCoords``).
"""

from __future__ import annotations

import binascii
import lzma
import os
import re
import warnings
import xml.etree.ElementTree as ET
import zlib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from ..errors import FormatError
from ._common import MeshData, check_memory, check_parse_memory, read_bytes, strip_bom
from ._numtext import format_numbers
from ._vtk import as_declared
from ._vtkcells import COLOR_KEYS, UV_KEYS, CellBlocks, point_attributes

#: peak memory of parsing the XML (element tree, text, base64) per byte of the part before
#: <AppendedData>, beyond the decoded arrays (held to by tests/io)
XML_PARSE_COST = (5.0, 0.0)

__all__ = ["read_vtk_xml", "write_vtk_xml"]

_TYPES = {"Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4", "UInt32": "u4",
          "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8"}
_COMPRESSORS = ("vtkZLibDataCompressor", "vtkLZMADataCompressor", "vtkLZ4DataCompressor")
_BLOCK = 1 << 15  # VTK's default compression block size
_PARALLEL_BLOCKS = 64  # arrays of this many compressed blocks (2 MiB at VTK's size) are inflated in threads


class _Arrays:
    """Decodes the DataArray elements of one file."""

    def __init__(
        self, path: Path, root: ET.Element, appended: memoryview | None, appended_encoding: str
    ) -> None:
        self.path = path
        order = root.get("byte_order", "LittleEndian")
        if order not in ("LittleEndian", "BigEndian"):
            raise FormatError(path, f"unknown byte_order {order[:40]!r}")
        self.endian = "<" if order == "LittleEndian" else ">"
        header = root.get("header_type", "UInt32")
        if header not in ("UInt32", "UInt64"):
            raise FormatError(path, f"unknown header_type {header[:40]!r}")
        self.header = np.dtype(self.endian + ("u4" if header == "UInt32" else "u8"))
        self.compressor = root.get("compressor", "")
        if self.compressor and self.compressor not in _COMPRESSORS:
            raise FormatError(path, f"unknown compressor {self.compressor[:40]!r}")
        self.appended = appended  # a view of the file's bytes: arrays are read from views of it
        self.appended_encoding = appended_encoding

    def read(self, element: ET.Element, count: int, what: str) -> np.ndarray:
        """The array's ``count`` values (components times tuples), as the declared type."""
        name = element.get("Name", what)
        where = f"DataArray {name!r} ({what})"
        kind = element.get("type", "")
        if kind not in _TYPES:
            raise FormatError(self.path, f"{where}: unsupported type {kind[:40]!r}")
        dtype = np.dtype(self.endian + _TYPES[kind])
        check_memory(self.path, where, count, max(dtype.itemsize, 8))
        fmt = element.get("format", "ascii")
        if fmt == "ascii":
            text = (element.text or "").encode("ascii", "replace")
            values = _ascii(self.path, text, dtype, count, where)
        elif fmt == "binary":
            payload = (element.text or "").encode("ascii", "replace").translate(None, b" \t\r\n")
            values = self._binary(memoryview(payload), dtype, count, where, encoded=True)
        elif fmt == "appended":
            if self.appended is None:
                raise FormatError(self.path, f"{where}: format 'appended' but the file has no AppendedData")
            offset = _int(self.path, element.get("offset", ""), f"{where} offset")
            if offset > len(self.appended):
                raise FormatError(self.path, f"{where}: offset {offset} is past the appended data "
                                  f"({len(self.appended)} bytes)")
            values = self._binary(self.appended[offset:], dtype, count, where,
                                  encoded=self.appended_encoding == "base64")
        else:
            raise FormatError(self.path, f"{where}: unknown format {fmt[:40]!r}")
        return values if values.dtype.isnative else values.astype(dtype.newbyteorder("="))

    def _binary(
        self, data: bytes | memoryview, dtype: np.dtype, count: int, where: str, *, encoded: bool
    ) -> np.ndarray:
        """Decode one array's header and data (raw bytes, or base64 text), checking sizes before decoding."""
        h = self.header.itemsize
        need = count * dtype.itemsize
        take = _Take(self.path, data, encoded, where)
        if not self.compressor:
            if encoded and b"=" not in bytes(data[: _chars(h)]):  # header and data encoded together
                declared = int(np.frombuffer(take.peek(h), self.header, count=1)[0])
                self._check_declared(declared, need, count, dtype, where)
                body = take.bytes(h + declared)[h:]
            else:
                declared = int(np.frombuffer(take.bytes(h), self.header, count=1)[0])
                self._check_declared(declared, need, count, dtype, where)
                body = take.bytes(declared)
            return np.frombuffer(body, dtype=dtype, count=count)
        n_blocks, block, last = (int(x) for x in np.frombuffer(take.peek(3 * h), self.header, count=3))
        if n_blocks > need // max(block, 1) + 1 or (block == 0 and n_blocks):
            raise FormatError(self.path, f"{where}: {n_blocks} compressed blocks of {block} bytes do not fit "
                              f"the {need} bytes of {count} values")
        head = np.frombuffer(take.bytes((3 + n_blocks) * h), self.header)
        sizes = head[3:].astype(np.int64)
        total = (n_blocks - 1) * block + (last or block) if n_blocks else 0
        if total != need:
            raise FormatError(
                self.path,
                f"{where}: the compression header declares {total} bytes, but {count} "
                f"values of {dtype.itemsize} bytes take {need}",
            )
        body = memoryview(take.bytes(int(sizes.sum())))
        out = bytearray(need)
        starts = (np.cumsum(sizes) - sizes).tolist()
        ends = np.cumsum(sizes).tolist()

        def inflate(first: int, stop: int) -> None:
            for i in range(first, stop):
                want = block if i < n_blocks - 1 or not last else last
                out[i * block:i * block + want] = self._inflate(body[starts[i]:ends[i]], want, where, i)

        workers = _workers(n_blocks)
        if workers == 1:
            inflate(0, n_blocks)
        else:  # zlib and lzma let go of the GIL while they inflate: the blocks in parallel
            bounds = np.linspace(0, n_blocks, 4 * workers + 1).astype(int).tolist()
            with ThreadPoolExecutor(workers) as pool:
                done = [pool.submit(inflate, a, b) for a, b in zip(bounds, bounds[1:], strict=False)]
                for future in done:  # in order: the error of the first corrupt block is the one raised
                    future.result()
        return np.frombuffer(out, dtype=dtype, count=count)

    def _check_declared(self, declared: int, need: int, count: int, dtype: np.dtype, where: str) -> None:
        if declared != need:
            raise FormatError(self.path, f"{where}: the block header says {declared} bytes, but "
                              f"{count} values of {dtype.itemsize} bytes take {need}")

    def _inflate(self, data: bytes | memoryview, want: int, where: str, index: int) -> bytes:
        try:
            if self.compressor == "vtkZLibDataCompressor":
                z = zlib.decompressobj()
                out = z.decompress(data, want)
                extra = bool(z.unconsumed_tail) or (len(out) == want and bool(z.decompress(b"", 1)))
            elif self.compressor == "vtkLZMADataCompressor":
                d = lzma.LZMADecompressor()
                out = d.decompress(data, max_length=want)
                extra = not d.eof and len(out) == want and bool(d.decompress(b"", max_length=1))
            else:
                try:
                    import lz4.block as lz4_block
                except ImportError:
                    raise FormatError(self.path, f"{where}: LZ4-compressed data need the lz4 package "
                                      "(pip install lz4)") from None
                out = lz4_block.decompress(data, uncompressed_size=want)
                extra = False
        except (zlib.error, lzma.LZMAError) as exc:
            raise FormatError(self.path, f"{where}: compressed block {index} is corrupt ({exc})") from None
        except Exception as exc:  # noqa: BLE001 - lz4's errors
            if isinstance(exc, FormatError):
                raise
            raise FormatError(self.path, f"{where}: compressed block {index} is corrupt ({exc})") from None
        if len(out) != want or extra:
            raise FormatError(self.path, f"{where}: compressed block {index} inflates to "
                              f"{'more' if extra else len(out)} bytes, not the {want} its header declares")
        return out


def _workers(blocks: int) -> int:
    """Threads to inflate ``blocks`` compressed blocks with: one for small arrays, else up to 4 (the CPUs)."""
    if blocks < _PARALLEL_BLOCKS:
        return 1
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return max(1, min(4, cpus))


def _chars(n: int) -> int:
    """Base64 characters that encode ``n`` bytes."""
    return 4 * -(-n // 3)


class _Take:
    """Consecutive pieces of an array's bytes: raw, or base64 pieces each encoded on its own."""

    def __init__(self, path: Path, data: bytes | memoryview, encoded: bool, where: str) -> None:
        self.path, self.data, self.encoded, self.where = path, data, encoded, where
        self.pos = 0

    def peek(self, n: int) -> bytes | memoryview:
        """The next ``n`` bytes without moving on (base64: decoded from the characters that hold them)."""
        if not self.encoded:
            return self.bytes(n, move=False)
        piece = self.data[self.pos:self.pos + _chars(n)]
        return _b64(self.path, piece[: len(piece) // 4 * 4], self.where)[:n].ljust(n, b"\0")

    def bytes(self, n: int, *, move: bool = True) -> bytes | memoryview:
        size = _chars(n) if self.encoded else n
        piece = self.data[self.pos:self.pos + size]
        if len(piece) < size:
            raise FormatError(
                self.path, f"{self.where}: {n} bytes declared, but the data end before (truncated)"
            )
        if move:
            self.pos += size
        if not self.encoded:
            return piece
        out = _b64(self.path, piece, self.where)
        if len(out) != n:
            raise FormatError(self.path, f"{self.where}: base64 data of the wrong length")
        return out


def _b64(path: Path, text: bytes | memoryview, where: str) -> bytes:
    """Strict base64 (no whitespace: the callers take whole pieces of whitespace-free text)."""
    try:
        return binascii.a2b_base64(text, strict_mode=True)
    except (binascii.Error, ValueError):
        raise FormatError(path, f"{where}: invalid base64 data") from None


def _int(path: Path, text: str | None, what: str) -> int:
    if text is None or not re.fullmatch(r"\s*\d+\s*", text):
        raise FormatError(path, f"{what}: {str(text)[:40]!r} is not a non-negative integer")
    return int(text)


def _ascii(path: Path, text: bytes, dtype: np.dtype, count: int, where: str) -> np.ndarray:
    wide = np.dtype("i8") if dtype.kind in "iu" else np.dtype("f8")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            values = (np.fromstring(text, dtype=wide, sep=" ") if text and not text.isspace()
                      else np.zeros(0, wide))  # (numpy reads a blank string as [-1])
    except (ValueError, DeprecationWarning):
        bad = next(
            (
                t
                for t in text.split()
                if not re.fullmatch(
                    rb"[+-]?\d+"
                    if dtype.kind in "iu"
                    else rb"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?|nan|inf)",
                    t,
                    re.IGNORECASE,
                )
            ),
            b"?",
        )
        raise FormatError(path, f"{where}: {bad.decode('ascii', 'replace')[:40]!r} is not "
                          f"{'an integer' if dtype.kind in 'iu' else 'a number'}") from None
    if values.size != count:
        raise FormatError(path, f"{where}: {count} values expected, {values.size} found")
    return as_declared(path, values, dtype.newbyteorder("="), where)


def _split(path: Path, data: bytes) -> tuple[bytes, memoryview | None, str]:
    """The XML before ``<AppendedData>`` (closed again), the bytes after its ``_``, their encoding."""
    at = data.find(b"<AppendedData")
    if at < 0:
        return data, None, ""
    tag_end = data.find(b">", at)
    if tag_end < 0:
        raise FormatError(path, "unterminated <AppendedData> tag")
    encoding = re.search(rb'encoding\s*=\s*["\'](\w+)["\']', data[at:tag_end])
    enc = encoding.group(1).decode() if encoding else "raw"
    if enc not in ("raw", "base64"):
        raise FormatError(path, f"AppendedData encoding {enc[:40]!r} is neither raw nor base64")
    underscore = data.find(b"_", tag_end)
    if underscore < 0:
        raise FormatError(path, "AppendedData without its '_' marker")
    end = data.rfind(b"</AppendedData>")
    body = memoryview(data)[underscore + 1: end if end > underscore else len(data)]  # a view: no copy
    return data[:at] + b"</VTKFile>", body, enc


_COUNT_RE = re.compile(rb'NumberOf(Points|Cells|Polys|Strips|Verts|Lines)\s*=\s*["\']\s*(\d+)')


def _declared_counts(path: Path, xml: bytes) -> None:
    """The Piece counts against the memory limit, before the XML is parsed (which costs memory itself)."""
    for kind, text in _COUNT_RE.findall(xml[: 1 << 20]):
        what = "point" if kind == b"Points" else "cell"
        check_memory(path, f"NumberOf{kind.decode()} ({what})", int(text), 24 if what == "point" else 16)


def read_vtk_xml(path: Path, fmt: str, *, faces: bool = True) -> MeshData:
    """Read a ``.vtp`` (PolyData) or ``.vtu`` (UnstructuredGrid) file."""
    data = strip_bom(read_bytes(path))
    if not data or data.isspace():  # (isspace stops at the first other byte; strip would copy the file)
        raise FormatError(path, "empty file")
    xml, appended, encoding = _split(path, data)
    _declared_counts(path, xml)
    check_parse_memory(path, f"VTK XML ({fmt})", xml, *XML_PARSE_COST)
    if re.search(rb"<!\s*(DOCTYPE|ENTITY)", xml[:1 << 16], re.IGNORECASE):
        raise FormatError(path, "document type declarations are not allowed in VTK XML files")
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as exc:
        line = exc.position[0] if getattr(exc, "position", None) else None
        raise FormatError(
            path, f"malformed XML ({exc.msg if hasattr(exc, 'msg') else exc})", line=line
        ) from None
    if root.tag != "VTKFile":
        raise FormatError(path, f"not a VTK XML file: the root element is <{root.tag[:40]}>, not <VTKFile>")
    kind = root.get("type", "")
    want = "PolyData" if fmt == "vtp" else "UnstructuredGrid"
    if kind != want:
        other = {"PolyData": ".vtp", "UnstructuredGrid": ".vtu"}.get(kind)
        hint = f" (name it {other})" if other else " (spmorph reads PolyData and UnstructuredGrid surfaces)"
        raise FormatError(path, f"the VTKFile type is {kind[:40]!r}, not {want!r}{hint}")
    dataset = root.find(kind)
    if dataset is None:
        raise FormatError(path, f"no <{kind}> element")
    arrays = _Arrays(path, root, appended, encoding)
    pieces = dataset.findall("Piece")
    if not pieces:
        raise FormatError(path, "no <Piece> element")
    vertices, blocks = [], CellBlocks(path)
    base = 0
    attrs_all: list[dict[str, np.ndarray]] = []
    for p_index, piece in enumerate(pieces):
        n = _int(path, piece.get("NumberOfPoints", "0"), f"Piece {p_index} NumberOfPoints")
        check_memory(path, f"Piece {p_index} NumberOfPoints (point)", n, 24)
        pts = piece.find("Points/DataArray")
        if pts is None:
            if n:
                raise FormatError(path, f"Piece {p_index}: no <Points> array")
            P = np.zeros((0, 3))
        else:
            comps = _int(path, pts.get("NumberOfComponents", "1"), "Points NumberOfComponents")
            if comps != 3:
                raise FormatError(path, f"Piece {p_index}: Points have {comps} components, not 3")
            P = arrays.read(pts, 3 * n, "points").reshape(n, 3)
        vertices.append(P)
        if kind == "PolyData":
            for section, adder in (("Polys", blocks.add_polygons), ("Strips", blocks.add_strips),
                                   ("Verts", None), ("Lines", None)):
                count = _int(path, piece.get(f"NumberOf{section}", "0"), f"NumberOf{section}")
                if not count:
                    continue
                conn, offsets = _cells(path, arrays, piece, section, count)
                if adder is None:
                    blocks.skip({"Verts": "vertex", "Lines": "line"}[section], count)
                else:
                    adder(conn.astype(np.int64) + base if base else conn, offsets)
        else:
            count = _int(path, piece.get("NumberOfCells", "0"), "NumberOfCells")
            if count:
                conn, offsets = _cells(path, arrays, piece, "Cells", count)
                types_el = _named(piece, "Cells", "types")
                if types_el is None:
                    raise FormatError(path, f"Piece {p_index}: Cells without a 'types' array")
                types = arrays.read(types_el, count, "cell types")
                blocks.add_cells(conn.astype(np.int64) + base if base else conn, offsets, types)
        attrs_all.append(_point_data(path, arrays, piece, n))
        base += n
    V = np.concatenate(vertices) if len(vertices) > 1 else vertices[0]
    out = MeshData(vertices=np.asarray(V, dtype=np.float64))
    for key in ("colors", "uvs", "normals"):
        parts = [part for a in attrs_all if (part := a.get(key)) is not None]
        if len(parts) == len(attrs_all):
            setattr(out, key, np.concatenate(parts) if len(parts) > 1 else parts[0])
    if faces:
        out.faces = blocks.faces()
    return out


def _named(piece: ET.Element, section: str, name: str) -> ET.Element | None:
    for el in piece.findall(f"{section}/DataArray"):
        if el.get("Name") == name:
            return el
    return None


def _cells(
    path: Path, arrays: _Arrays, piece: ET.Element, section: str, count: int
) -> tuple[np.ndarray, np.ndarray]:
    offsets_el = _named(piece, section, "offsets")
    conn_el = _named(piece, section, "connectivity")
    if offsets_el is None or conn_el is None:
        raise FormatError(path, f"<{section}> needs 'connectivity' and 'offsets' arrays")
    offsets = arrays.read(offsets_el, count, f"{section} offsets")
    # the connectivity length is the last offset (offsets may or may not start with 0)
    length = int(offsets[-1]) if offsets.size else 0
    if length < 0:
        raise FormatError(path, f"<{section}> offsets end at {length}")
    # in the file's integer type (TriMesh makes the one conversion to int64)
    return arrays.read(conn_el, length, f"{section} connectivity"), offsets


def _point_data(path: Path, arrays: _Arrays, piece: ET.Element, n: int) -> dict[str, np.ndarray]:
    pd = piece.find("PointData")
    if pd is None:
        return {}
    roles = {pd.get("Scalars"): "color", pd.get("TCoords"): "tcoords", pd.get("Normals"): "normals"}
    found: list[tuple[str, str, np.ndarray]] = []
    for el in pd.findall("DataArray"):
        name = el.get("Name", "")
        comps = _int(path, el.get("NumberOfComponents", "1"), f"DataArray {name!r} NumberOfComponents")
        role = roles.get(name, "")
        wanted = role or name.lower() in COLOR_KEYS + UV_KEYS + ("normals",)
        if not wanted or el.get("type") not in _TYPES:
            continue  # other arrays are not decoded at all
        if role == "color" and (comps not in (3, 4) or el.get("type") not in ("UInt8", "Float32", "Float64")):
            role = ""
        found.append((name, role, arrays.read(el, comps * n, f"point data {name!r}").reshape(n, comps)))
    return point_attributes(path, found, n)


# -- writing ---------------------------------------------------------------------------------------


def write_vtk_xml(path: Path, fmt: str, vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray | None,
                  uvs: np.ndarray | None, *, binary: bool, comment: str, level: int = 1) -> None:
    """PolyData (``fmt="vtp"``) or UnstructuredGrid (``"vtu"``) of triangles; see the module docstring."""
    n, m = vertices.shape[0], faces.shape[0]
    arrays: list[tuple[str, str, np.ndarray, int]] = []  # section, name, values, components
    point_data = []
    if colors is not None:
        name = "RGB" if colors.shape[1] == 3 else "RGBA"
        point_data.append((name, np.rint(colors * 255.0).astype(np.uint8), colors.shape[1]))
    if uvs is not None:
        point_data.append(("uvs", np.ascontiguousarray(uvs, dtype=np.float64), 2))
    # 32-bit cells where they fit (every VTK reader takes them): a third less to inflate and read
    index = np.int32 if 3 * m <= np.iinfo(np.int32).max and n <= np.iinfo(np.int32).max else np.int64
    offsets = np.arange(1, m + 1, dtype=index) * index(3)
    conn = np.ascontiguousarray(faces, dtype=index)
    for name, values, comps in point_data:
        arrays.append(("PointData", name, values, comps))
    arrays.append(("Points", "Points", np.ascontiguousarray(vertices, dtype=np.float64), 3))
    cell_section = "Polys" if fmt == "vtp" else "Cells"
    arrays.append((cell_section, "connectivity", conn, 1))
    arrays.append((cell_section, "offsets", offsets, 1))
    if fmt == "vtu":
        arrays.append(("Cells", "types", np.full(m, 5, dtype=np.uint8), 1))
    kind = "PolyData" if fmt == "vtp" else "UnstructuredGrid"
    codes = {v: k for k, v in _TYPES.items()}
    blobs: list[bytes] = []
    offset = 0
    elements: dict[str, list[str]] = {}
    for section, name, values, comps in arrays:
        type_name = codes[values.dtype.str.lstrip("<>=|")]
        attrs = f'type="{type_name}" Name="{name}"' + (f' NumberOfComponents="{comps}"' if comps > 1 else "")
        if binary:
            blob = _encode(values, level)
            text = f'<DataArray {attrs} format="appended" offset="{offset}"/>'
            blobs.append(blob)
            offset += len(blob)
        else:
            rows = format_numbers(values, 12).decode("ascii")
            text = f'<DataArray {attrs} format="ascii">\n{rows}</DataArray>'
        elements.setdefault(section, []).append(text)
    counts = (
        f'NumberOfPoints="{n}" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="{m}"'
        if fmt == "vtp"
        else f'NumberOfPoints="{n}" NumberOfCells="{m}"'
    )
    scalars = "".join(f' {role}="{name}"' for role, name in (("Scalars", "RGB" if colors is not None and
                                                               colors.shape[1] == 3 else "RGBA"),
                                                              ("TCoords", "uvs"))
                      if any(a[1] == name for a in arrays if a[0] == "PointData"))
    body = [f'<?xml version="1.0"?>\n<!-- {comment} -->\n<VTKFile type="{kind}" version="1.0" '
            f'byte_order="LittleEndian" header_type="UInt64"'
            + (' compressor="vtkZLibDataCompressor"' if binary else "") + ">",
            f"  <{kind}>", f"    <Piece {counts}>"]
    for section in ("PointData", "Points", cell_section):
        if section not in elements:
            continue
        extra = scalars if section == "PointData" else ""
        body.append(f"      <{section}{extra}>")
        body += [f"        {e}" for e in elements[section]]
        body.append(f"      </{section}>")
    body += ["    </Piece>", f"  </{kind}>"]
    with path.open("wb") as fh:
        fh.write(("\n".join(body) + "\n").encode("ascii"))
        if binary:
            fh.write(b'  <AppendedData encoding="raw">\n   _')
            for blob in blobs:
                fh.write(blob)
            fh.write(b"\n  </AppendedData>\n")
        fh.write(b"</VTKFile>\n")


def _encode(values: np.ndarray, level: int) -> bytes:
    """A zlib-compressed array: the ``UInt64`` block header, then the blocks."""
    raw = np.ascontiguousarray(values).view(np.uint8).reshape(-1)
    size = raw.size
    view = memoryview(raw)  # type: ignore[arg-type]  # slices without copies (numpy lacks Buffer in its stub)
    blocks = [zlib.compress(view[i:i + _BLOCK], level) for i in range(0, size, _BLOCK)]
    last = size % _BLOCK
    header = np.array([len(blocks), _BLOCK, last] + [len(b) for b in blocks], dtype="<u8")
    return header.tobytes() + b"".join(blocks)

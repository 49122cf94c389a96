"""The corpus of bad inputs of docs/hardening.md, generated (nothing is stored).

Two halves:

* :data:`CASES` - meshes as raw in-memory arrays (``vertices``, ``faces``,
  possibly of the wrong shape, ragged, with NaN, ...): every case of the
  issue's list, each small (at most ~100 vertices) so that a test can run
  every operator on it in milliseconds.  :func:`write_case` writes one of
  them, *as it is* (no validation), to any supported format: PLY ASCII and
  binary, OBJ, OFF, STL (ASCII and binary), legacy VTK and VTU (ASCII).
* :func:`malformed_files` - broken files of every format: truncated, wrong
  counts, text in binary, binary in text, huge declared counts, garbage.

Run as a script to write the whole corpus into a folder::

    python tests/hardening/bad_inputs.py OUTDIR

The writers here are deliberately independent of :mod:`spmorph.io` (which
refuses to write invalid meshes): they emit exactly the arrays they are given.
"""

from __future__ import annotations

import struct
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from spmorph import shapes

__all__ = ["Case", "CASES", "CASE_NAMES", "case", "FILE_FORMATS", "write_case", "Malformed",
           "malformed_files", "valid_bytes"]


@dataclass(frozen=True)
class Case:
    """One bad (or awkward) input: raw arrays, as a scanner or a user might hand them over."""

    name: str
    description: str
    vertices: object
    faces: object
    #: whether the arrays can be written to files at all (ragged faces, 2-D points: some formats only)
    colors: np.ndarray | None = None


def _ico() -> tuple[np.ndarray, np.ndarray]:
    m = shapes.icosphere(1)  # 42 vertices, 80 faces, closed, well shaped
    return np.array(m.vertices), np.array(m.faces)


def _with(v: np.ndarray | None = None, f: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    V, F = _ico()
    return (V if v is None else v), (F if f is None else f)


def _make_cases() -> list[Case]:
    V, F = _ico()
    n = V.shape[0]
    a, b, c = F[0]
    out: list[Case] = []

    def add(
        name: str, description: str, vertices: object, faces: object, colors: np.ndarray | None = None
    ) -> None:
        out.append(Case(name, description, vertices, faces, colors))

    add("clean", "the unit icosphere of level 1 (the control)", V, F)
    v = V.copy()
    v[5, 0] = np.nan
    add("nan_coordinate", "vertex 5 has a NaN x coordinate", v, F)
    v = V.copy()
    v[7, 2] = np.inf
    add("inf_coordinate", "vertex 7 has an infinite z coordinate", v, F)
    f = F.copy()
    f[3, 1] = n + 10
    add("index_out_of_range", f"face 3 refers to vertex {n + 10} of {n}", V, f)
    f = F.copy()
    f[4, 2] = -1
    add("negative_index", "face 4 refers to vertex -1", V, f)
    f = F.copy()
    f[2] = [f[2, 0], f[2, 0], f[2, 1]]
    add("repeated_vertex", "face 2 uses one vertex twice", V, f)
    v = V.copy()
    v[c] = 0.5 * (V[a] + V[b])
    add(
        "zero_area", "face 0 is collinear (its third vertex moved to the midpoint of the opposite edge)", v, F
    )
    v = V.copy()
    v[c] = V[a] + 1e-3 * (V[c] - V[a])
    add("needle", "face 0 is a needle: one edge 1000 times shorter than the others", v, F)
    # duplicated vertices: vertex 0 copied, and half of its faces use the copy (a slit, as in an STL soup)
    around = np.flatnonzero((F == 0).any(axis=1))
    f = F.copy()
    f[around[: around.size // 2]] = np.where(
        f[around[: around.size // 2]] == 0, n, f[around[: around.size // 2]]
    )
    add(
        "duplicate_vertices",
        "vertex 42 is an exact copy of vertex 0, used by half its faces",
        np.vstack([V, V[:1]]),
        f,
    )
    add("duplicate_faces", "face 80 repeats face 0", V, np.vstack([F, F[:1]]))
    p = 1.5 * (V[a] + V[b]) / 2
    add("non_manifold_edge", "a third face (80) on the edge of face 0 between its first two vertices",
        np.vstack([V, p]), np.vstack([F, [[a, b, n]]]))
    q = 1.5 * V[0] + np.array([[0.3, 0, 0], [0, 0.3, 0]])
    add("bow_tie", "vertex 0 joins the sphere and a triangle (face 80) that shares nothing else",
        np.vstack([V, q]), np.vstack([F, [[0, n, n + 1]]]))
    f = F.copy()
    f[6] = f[6, ::-1]
    add("flipped_face", "face 6 is oriented against its neighbours", V, f)
    add(
        "isolated_vertices", "vertices 42 and 43 belong to no face", np.vstack([V, [[3, 0, 0], [0, 3, 0]]]), F
    )
    add("two_components", "two disjoint icospheres", np.vstack([V, V + [3.0, 0, 0]]), np.vstack([F, F + n]))
    keep = ~(F == 0).any(axis=1)
    add("open_boundary", "a hole: the five faces around vertex 0 removed (vertex 0 unreferenced)", V, F[keep])
    g = shapes.grid(4, 4)
    add("open_disk", "a flat 4 x 4 grid (boundary everywhere)", np.array(g.vertices), np.array(g.faces))
    add("huge_coordinates", "the icosphere scaled by 1e8", V * 1e8, F)
    add("tiny_coordinates", "the icosphere scaled by 1e-8", V * 1e-8, F)
    add("no_faces", "three vertices and no faces", V[:3], np.zeros((0, 3), dtype=np.int64))
    add("one_face", "a single triangle", np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    add("planar_2d", "vertices with two coordinates (n, 2)", V[:, :2].copy(), F)
    quad = [[0, 1, 2, 3], [0, 3, 4]]
    add("mixed_polygons", "a quad and a triangle (faces of 4 and 3 vertices)",
        np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [-1, 0.5, 0]]), quad)
    rng = np.random.default_rng(11)
    add("colored", "the icosphere with random vertex colours (0..255)", V, F,
        colors=rng.integers(0, 256, size=(n, 3), dtype=np.uint8))
    return out


CASES: tuple[Case, ...] = tuple(_make_cases())
CASE_NAMES: tuple[str, ...] = tuple(c.name for c in CASES)


def case(name: str) -> Case:
    """The case called ``name``."""
    for c in CASES:
        if c.name == name:
            return c
    raise KeyError(name)


# --------------------------------------------------------------------------- writers of raw arrays
def _rows(values: object) -> list[list]:
    return [list(r) for r in (values.tolist() if isinstance(values, np.ndarray) else values)]


def _fmt(x: float) -> str:
    return repr(float(x)) if np.isfinite(x) else ("nan" if np.isnan(x) else ("inf" if x > 0 else "-inf"))


def _pad3(vertices: object) -> list[list[float]]:
    return [list(r) + [0.0] * (3 - len(r)) for r in _rows(vertices)]


def _ply_ascii(c: Case) -> bytes:
    V, F = _rows(c.vertices), _rows(c.faces)
    props = "".join(f"property double {'xyz'[k]}\n" for k in range(len(V[0]) if V else 3))
    if c.colors is not None:
        props += "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    head = (f"ply\nformat ascii 1.0\nelement vertex {len(V)}\n{props}"
            f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
    body = []
    for i, r in enumerate(V):
        extra = "" if c.colors is None else " " + " ".join(map(str, c.colors[i].tolist()))
        body.append(" ".join(map(_fmt, r)) + extra)
    body += [" ".join(map(str, [len(f), *f])) for f in F]
    return (head + "\n".join(body) + "\n").encode()


def _ply_binary(c: Case) -> bytes:
    V, F = _rows(c.vertices), _rows(c.faces)
    dim = len(V[0]) if V else 3
    props = "".join(f"property double {'xyz'[k]}\n" for k in range(dim))
    if c.colors is not None:
        props += "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    head = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(V)}\n{props}"
            f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    parts = [head]
    for i, r in enumerate(V):
        parts.append(struct.pack(f"<{dim}d", *r))
        if c.colors is not None:
            parts.append(bytes(c.colors[i].tolist()))
    for f in F:
        parts.append(struct.pack(f"<B{len(f)}i", len(f), *f))
    return b"".join(parts)


def _obj(c: Case) -> bytes:
    lines = ["# bad-input corpus"]
    for i, r in enumerate(_rows(c.vertices)):
        col = "" if c.colors is None else " " + " ".join(repr(x / 255) for x in c.colors[i].tolist())
        lines.append("v " + " ".join(map(_fmt, r)) + col)
    # OBJ is 1-based; a negative index in the corpus is written as 0 (invalid in OBJ: "indices start at 1")
    lines += ["f " + " ".join(str(i + 1) if i >= 0 else str(i + 1) for i in f) for f in _rows(c.faces)]
    return ("\n".join(lines) + "\n").encode()


def _off(c: Case) -> bytes:
    V, F = _rows(c.vertices), _rows(c.faces)
    key = "COFF" if c.colors is not None else "OFF"
    lines = [key, f"{len(V)} {len(F)} 0"]
    for i, r in enumerate(V):
        col = "" if c.colors is None else " " + " ".join(map(str, c.colors[i].tolist())) + " 255"
        lines.append(" ".join(map(_fmt, r)) + col)
    lines += [" ".join(map(str, [len(f), *f])) for f in F]
    return ("\n".join(lines) + "\n").encode()


def _triangles(c: Case) -> list[list[list[float]]]:
    """Positions of each triangle corner (STL has no shared vertices); fan-split polygons."""
    V = _pad3(c.vertices)
    tris = []
    for f in _rows(c.faces):
        for k in range(1, len(f) - 1):
            tris.append([V[f[0]], V[f[k]], V[f[k + 1]]])
    return tris


def _stl_ascii(c: Case) -> bytes:
    lines = ["solid corpus"]
    for t in _triangles(c):
        lines += ["facet normal 0 0 0", " outer loop"]
        lines += ["  vertex " + " ".join(map(_fmt, p)) for p in t]
        lines += [" endloop", "endfacet"]
    lines.append("endsolid corpus")
    return ("\n".join(lines) + "\n").encode()


def _stl_binary(c: Case) -> bytes:
    tris = _triangles(c)
    parts = [b"bad-input corpus".ljust(80, b" "), struct.pack("<I", len(tris))]
    for t in tris:
        parts.append(struct.pack("<12fH", 0, 0, 0, *[x for p in t for x in p], 0))
    return b"".join(parts)


def _vtk(c: Case) -> bytes:
    V, F = _pad3(c.vertices), _rows(c.faces)
    size = sum(len(f) + 1 for f in F)
    lines = ["# vtk DataFile Version 4.2", "corpus", "ASCII", "DATASET UNSTRUCTURED_GRID",
             f"POINTS {len(V)} double"]
    lines += [" ".join(map(_fmt, r)) for r in V]
    lines.append(f"CELLS {len(F)} {size}")
    lines += [" ".join(map(str, [len(f), *f])) for f in F]
    lines.append(f"CELL_TYPES {len(F)}")
    lines += [{3: "5", 4: "9"}.get(len(f), "7") for f in F]
    return ("\n".join(lines) + "\n").encode()


def _vtu(c: Case) -> bytes:
    V, F = _pad3(c.vertices), _rows(c.faces)
    conn = " ".join(str(i) for f in F for i in f)
    offsets = " ".join(str(x) for x in np.cumsum([len(f) for f in F]).tolist()) if F else ""
    types = " ".join({3: "5", 4: "9"}.get(len(f), "7") for f in F)
    pts = " ".join(_fmt(x) for r in V for x in r)
    xml = f"""<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
<UnstructuredGrid>
<Piece NumberOfPoints="{len(V)}" NumberOfCells="{len(F)}">
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">{pts}</DataArray></Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="ascii">{conn}</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">{offsets}</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">{types}</DataArray>
</Cells>
</Piece>
</UnstructuredGrid>
</VTKFile>
"""
    return xml.encode()


#: file format label -> (suffix, writer of a case)
FILE_FORMATS: dict[str, tuple[str, Callable[[Case], bytes]]] = {
    "ply-ascii": (".ply", _ply_ascii),
    "ply-binary": (".ply", _ply_binary),
    "obj": (".obj", _obj),
    "off": (".off", _off),
    "stl-ascii": (".stl", _stl_ascii),
    "stl-binary": (".stl", _stl_binary),
    "vtk": (".vtk", _vtk),
    "vtu": (".vtu", _vtu),
}


def write_case(c: Case | str, folder: Path, fmt: str = "ply-ascii") -> Path:
    """Write case ``c`` as it is (no validation) into ``folder`` in file format ``fmt``; return the path."""
    c = case(c) if isinstance(c, str) else c
    suffix, writer = FILE_FORMATS[fmt]
    path = Path(folder) / f"{c.name}-{fmt}{suffix}"
    path.write_bytes(writer(c))
    return path


def valid_bytes(fmt: str) -> bytes:
    """A small valid file of format ``fmt`` (the clean icosphere; the seed of the fuzzers)."""
    return FILE_FORMATS[fmt][1](case("clean"))


# --------------------------------------------------------------------------- malformed files
@dataclass(frozen=True)
class Malformed:
    """A broken file: its name (with the format's suffix), its bytes, and what is wrong."""

    name: str
    fmt: str
    data: bytes
    description: str

    def write(self, folder: Path) -> Path:
        path = Path(folder) / self.name
        path.write_bytes(self.data)
        return path


_HUGE = 10**12


def malformed_files() -> list[Malformed]:
    """Broken files of every format: truncated, wrong counts, text in binary, huge counts, garbage."""
    out: list[Malformed] = []

    def add(name: str, fmt: str, data: bytes, description: str) -> None:
        out.append(Malformed(name, fmt, data, description))

    garbage = np.random.default_rng(0).integers(0, 256, 2000, dtype=np.uint8).tobytes()
    for label, (suffix, _) in FILE_FORMATS.items():
        good = valid_bytes(label)
        add(f"truncated-half-{label}{suffix}", label, good[: len(good) // 2], "cut at half its length")
        add(f"truncated-header-{label}{suffix}", label, good[:40], "only its first 40 bytes")
        add(f"empty-{label}{suffix}", label, b"", "an empty file")
        add(f"garbage-{label}{suffix}", label, garbage, "2000 random bytes")
    # wrong counts
    ply_a, ply_b = valid_bytes("ply-ascii"), valid_bytes("ply-binary")
    add("more-vertices-declared-ply-ascii.ply", "ply-ascii",
        ply_a.replace(b"element vertex 42", b"element vertex 50"), "header says 50 vertices, the file has 42")
    add("fewer-faces-declared-ply-binary.ply", "ply-binary",
        ply_b.replace(b"element face 80", b"element face 70"), "header says 70 faces, the file has 80")
    add(
        "huge-count-ply-ascii.ply",
        "ply-ascii",
        ply_a.replace(b"element vertex 42", f"element vertex {_HUGE}".encode()),
        f"header declares {_HUGE} vertices",
    )
    add("huge-count-ply-binary.ply", "ply-binary",
        ply_b.replace(b"element face 80", f"element face {_HUGE}".encode()), f"header declares {_HUGE} faces")
    add("negative-count-ply.ply", "ply-ascii",
        ply_a.replace(b"element vertex 42", b"element vertex -5"), "a negative vertex count")
    head, _, body = ply_b.partition(b"end_header\n")
    add("text-in-binary-ply.ply", "ply-binary", head + b"end_header\n" + ply_a.partition(b"end_header\n")[2],
        "a binary header with an ASCII body")
    add(
        "binary-in-text-ply.ply",
        "ply-ascii",
        ply_a.partition(b"end_header\n")[0].replace(b"format binary_little_endian", b"format ascii")
        + b"end_header\n"
        + body,
        "an ASCII header with a binary body",
    )
    add("bad-format-line-ply.ply", "ply-ascii", ply_a.replace(b"format ascii 1.0", b"format ascii 9.9 extra"),
        "an unknown format line")
    add("float-indices-ply.ply", "ply-ascii",
        ply_a.replace(b"property list uchar int vertex_indices", b"property list uchar float vertex_indices"),
        "face indices of type float")
    off = valid_bytes("off")
    add(
        "more-vertices-declared-off.off",
        "off",
        off.replace(b"42 80 0", b"50 80 0", 1),
        "counts say 50 vertices",
    )
    add(
        "fewer-faces-declared-off.off",
        "off",
        off.replace(b"42 80 0", b"42 70 0", 1),
        "counts say 70 faces of 80",
    )
    add(
        "huge-count-off.off",
        "off",
        off.replace(b"42 80 0", f"{_HUGE} {_HUGE} 0".encode(), 1),
        "counts of 1e12",
    )
    add("text-token-off.off", "off", off.replace(b"\n3 ", b"\n3 x ", 1), "a word among the face indices")
    add("binary-in-text-off.off", "off", off[:60] + ply_b[-200:], "binary bytes inside the text")
    add("binary-off.off", "off", b"OFF BINARY\n" + struct.pack(">3i", 3, 1, 0), "binary OFF")
    obj = valid_bytes("obj")
    add("huge-index-obj.obj", "obj", obj + b"f 1 2 99999999999999999999999\n", "a face index past int64")
    add("index-zero-obj.obj", "obj", obj + b"f 0 1 2\n", "OBJ index 0")
    add("two-corner-face-obj.obj", "obj", obj + b"f 1 2\n", "a face of two corners")
    add("word-coordinate-obj.obj", "obj", obj.replace(b"\nv ", b"\nv abc ", 1), "a word for a coordinate")
    add("binary-in-text-obj.obj", "obj", obj[:100] + b"\x00\x01\x02" + obj[100:], "NUL bytes in the text")
    add("no-vertices-obj.obj", "obj", b"# nothing\nf 1 2 3\n", "faces without vertices")
    stl_b = valid_bytes("stl-binary")
    add("huge-count-stl-binary.stl", "stl-binary", stl_b[:80] + struct.pack("<I", 2**32 - 1) + stl_b[84:],
        "binary STL declaring 4,294,967,295 triangles")
    add("wrong-count-stl-binary.stl", "stl-binary", stl_b[:80] + struct.pack("<I", 81) + stl_b[84:],
        "binary STL declaring 81 triangles, holding 80")
    add("text-in-binary-stl.stl", "stl-binary", stl_b[:84] + valid_bytes("stl-ascii")[: 50 * 80],
        "binary STL header, ASCII body")
    stl_a = valid_bytes("stl-ascii")
    add(
        "missing-endloop-stl-ascii.stl",
        "stl-ascii",
        stl_a.replace(b" endloop\n", b"", 1),
        "a facet without endloop",
    )
    vtk = valid_bytes("vtk")
    add("huge-count-vtk.vtk", "vtk", vtk.replace(b"POINTS 42 double", f"POINTS {_HUGE} double".encode()),
        "POINTS 1e12")
    add(
        "huge-cells-vtk.vtk",
        "vtk",
        vtk.replace(b"CELLS 80 320", f"CELLS {_HUGE} {4 * _HUGE}".encode()),
        "CELLS 1e12",
    )
    add(
        "wrong-count-vtk.vtk", "vtk", vtk.replace(b"POINTS 42 double", b"POINTS 50 double"), "POINTS 50 of 42"
    )
    add("binary-vtk.vtk", "vtk", vtk.replace(b"ASCII", b"BINARY"), "declared BINARY, body ASCII")
    vtu = valid_bytes("vtu")
    add(
        "huge-count-vtu.vtu",
        "vtu",
        vtu.replace(b'NumberOfPoints="42"', f'NumberOfPoints="{_HUGE}"'.encode()),
        "NumberOfPoints 1e12",
    )
    add(
        "wrong-count-vtu.vtu",
        "vtu",
        vtu.replace(b'NumberOfCells="80"', b'NumberOfCells="90"'),
        "NumberOfCells 90 of 80",
    )
    add("broken-xml-vtu.vtu", "vtu", vtu.replace(b"</Points>", b""), "unbalanced XML")
    add("volume-cells-vtk.vtk", "vtk", vtk.replace(b"CELL_TYPES 80\n5\n", b"CELL_TYPES 80\n10\n"),
        "a tetrahedron cell type for a triangle")
    return out


def write_corpus(folder: Path) -> list[Path]:
    """Write every case in every format, and every malformed file, into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = [write_case(c, folder, fmt) for c in CASES for fmt in FILE_FORMATS if writable(c, fmt)]
    paths += [m.write(folder) for m in malformed_files()]
    return paths


def writable(c: Case, fmt: str) -> bool:
    """Whether case ``c`` can be expressed in file format ``fmt`` at all.

    STL stores corner positions, not indices: cases about indices (out of
    range, negative, repeated) or about vertices no face uses cannot be
    written.
    """
    if fmt.startswith("stl"):
        return c.name not in ("index_out_of_range", "negative_index", "isolated_vertices", "no_faces",
                              "duplicate_vertices", "open_boundary")
    return True


if __name__ == "__main__":  # pragma: no cover
    written = write_corpus(Path(sys.argv[1] if len(sys.argv) > 1 else "bad-inputs"))
    print(f"wrote {len(written)} files")

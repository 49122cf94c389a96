"""Wavefront OBJ: a small reader and writer that keep the ``v`` lines exactly as they are.

Why not trimesh or meshio: trimesh splits and duplicates vertices per
texture coordinate (with trimesh 5.2.5 the ICT rig's 26,719 vertices become
28,911 with ``process=False`` and 257,701 with ``maintain_order=True``), and
meshio fails when a file has a different number of ``vt`` than ``v`` lines
(``ValueError: len(points) = 2930, but len(point_data["obj:vt"]) = 3225``
for Spot).  Spectral processing needs the file's vertex order and identity, so
this reader keeps them and stores texture coordinates per face corner.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from itertools import compress
from operator import methodcaller
from pathlib import Path

import numpy as np

from ..errors import FormatError
from ._common import (
    MeshData,
    check_parse_memory,
    check_text,
    fan_triangulate,
    logger,
    normalize_text,
    parse_floats,
    read_bytes,
    refuse_digit_separators,
)

#: peak memory of :func:`parse_obj` per byte and per word of the file (held to by tests/io)
PARSE_COST = (3.0, 120.0)
_KEYWORD = re.compile(rb"[A-Za-z_][A-Za-z0-9_]*")

__all__ = ["ObjData", "parse_obj", "read_obj", "write_obj", "find_texture"]

# Statements of the OBJ specification that this reader accepts and ignores.
_IGNORED = frozenset(
    b"vn vp l p g o s mg cstype deg bmat step curv curv2 surf parm trim hole scrv sp end con "
    b"bevel c_interp d_interp lod maplib usemap shadow_obj trace_obj ctech stech call csh".split()
)
_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tga", ".bmp", ".tif", ".tiff")
# map_Kd options and how many arguments each takes (MTL specification)
_MAP_OPTIONS = {"-blendu": 1, "-blendv": 1, "-bm": 1, "-boost": 1, "-cc": 1, "-clamp": 1, "-imfchan": 1,
                "-mm": 2, "-o": 3, "-s": 3, "-t": 3, "-texres": 1, "-type": 1}


@dataclass
class ObjData:
    """An OBJ file's geometry with its per-corner texture indices (triangulated).

    Attributes
    ----------
    vertices : (n, 3) ndarray of float64
        The ``v`` lines, in file order.
    faces : (m, 3) ndarray of int64
        0-based vertex indices of the (fan-triangulated) faces.
    corner_uv : (m, 3) ndarray of int64
        0-based index into ``uv_table`` of each face corner, -1 where a corner has none.
    uv_table : (k, 2) ndarray of float64
        The ``vt`` lines (u, v).
    colors : (n, 3) or (n, 4) ndarray of float64 or None
        From the ``v x y z r g b`` extension, when every ``v`` line has them.
    face_material : (m,) ndarray of int64
        Index into ``materials`` of each triangle (-1: none).
    materials : list of str
        ``usemtl`` names in order of first use.
    mtllibs : list of str
        ``mtllib`` file names.
    n_polygons : int
        Faces in the file before triangulation.
    """

    vertices: np.ndarray
    faces: np.ndarray
    corner_uv: np.ndarray
    uv_table: np.ndarray
    colors: np.ndarray | None = None
    face_material: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    materials: list[str] = field(default_factory=list)
    mtllibs: list[str] = field(default_factory=list)
    n_polygons: int = 0

    def vertex_uvs(self) -> np.ndarray | None:
        """(n, 2) one texture coordinate per vertex: its corners' ``vt`` if unique, else its first corner's.

        None when no face corner has a ``vt``.  When the file has one ``vt``
        per ``v`` and every corner uses ``v/vt`` with equal indices, the
        ``vt`` table itself (unused vertices included); otherwise vertices
        without a textured corner get (0, 0).
        """
        F = self.faces.ravel()
        T = self.corner_uv.ravel()
        has = T >= 0
        if not has.any():
            return None
        if self.uv_table.shape[0] == self.vertices.shape[0] and np.array_equal(F, T):
            return self.uv_table.copy()  # one vt per v, in the same order (unused vertices included)
        F, T = F[has], T[has]
        order = np.argsort(F, kind="stable")  # corners of each vertex together, in file order
        Fs, Ts = F[order], T[order]
        starts = np.r_[True, Fs[1:] != Fs[:-1]]
        first = np.flatnonzero(starts)
        uv = np.zeros((self.vertices.shape[0], 2))
        uv[Fs[first]] = self.uv_table[Ts[first]]
        group = np.cumsum(starts) - 1  # which vertex group each sorted corner is in
        seams = np.unique(Fs[Ts != Ts[first][group]])
        if seams.size:
            logger.debug(
                "%d vertices have more than one vt (UV seams); keeping their first corner's", seams.size
            )
        return uv


def _material_name(tokens: list[bytes]) -> str:
    return b" ".join(tokens[1:]).decode("utf-8", "replace")


def _join_continuations(lines: list[bytes]) -> tuple[list[bytes], list[int]]:
    """Join lines ending in a backslash with the next one; keep each statement's first line number."""
    out: list[bytes] = []
    numbers: list[int] = []
    pending = b""
    start = 0
    for i, line in enumerate(lines, 1):
        stripped = line.rstrip()
        if not pending:
            start = i
        if stripped.endswith(b"\\"):
            pending += stripped[:-1] + b" "
            continue
        out.append(pending + line)
        numbers.append(start)
        pending = b""
    if pending:
        out.append(pending)
        numbers.append(start)
    return out, numbers


def _stream(raw: list[bytes], key: bytes) -> tuple[list[bytes], int] | None:
    """The value tokens of statements ``raw`` (each starting with ``key``) when all have the same count.

    Returns the tokens with the keys removed and the count per statement,
    or None (then the caller goes line by line).  The test is exact: the
    keys must sit at every ``w + 1``-th token, and the caller's conversion
    of the rest fails on a stray key.
    """
    toks = b" ".join(raw).split()
    n = len(raw)
    if len(toks) % n:
        return None
    w1 = len(toks) // n
    if toks[::w1].count(key) != n:
        return None
    del toks[::w1]
    return toks, w1 - 1


def _tokens(raw: list[bytes]) -> list[list[bytes]]:
    """The value tokens of each statement (key removed); the careful path only (many small lists)."""
    return [r.split()[1:] for r in raw]


def _vertex_colors(path: Path, colors: np.ndarray) -> np.ndarray:
    top = colors[np.isfinite(colors)].max(initial=0.0)
    if 1.0 < top <= 255.0:
        logger.info("%s: 'v' line colours exceed 1; reading them as 0..255", path)
        colors = colors / 255.0
    return colors


def _parse_vertices(path: Path, raw: list[bytes], lines: list[int]) -> tuple[np.ndarray, np.ndarray | None]:
    fast = _stream(raw, b"v")
    if fast is not None and fast[1] in (3, 4, 6, 7):
        toks, w = fast
        try:
            arr = np.fromiter(map(float, toks), dtype=np.float64, count=len(toks)).reshape(-1, w)
        except ValueError:
            pass  # the careful path names the line
        else:
            return arr[:, :3].copy(), (_vertex_colors(path, arr[:, 3:]) if w >= 6 else None)
    v_tok = _tokens(raw)
    widths = np.fromiter(map(len, v_tok), dtype=np.int64, count=len(v_tok))
    bad = np.flatnonzero(~np.isin(widths, (3, 4, 6, 7)))
    if bad.size:
        i = int(bad[0])
        raise FormatError(path, f"a 'v' line needs 3 coordinates (optionally w, or r g b [a]); "
                          f"this one has {widths[i]} values", line=lines[i])
    if np.all(widths == widths[0]):
        w = int(widths[0])
        arr = parse_floats(path, v_tok, lines, w, "vertex")
        return arr[:, :3].copy(), (_vertex_colors(path, arr[:, 3:]) if w >= 6 else None)
    # mixed widths: positions of every line; colours only if all lines have them
    positions = parse_floats(path, [t[:3] for t in v_tok], lines, 3, "vertex")
    logger.warning("%s: only %d of %d 'v' lines have colours; ignoring vertex colours",
                   path, int(np.sum(widths >= 6)), len(v_tok))
    return positions, None


def _parse_uvs(path: Path, raw: list[bytes], lines: list[int]) -> np.ndarray:
    if not raw:
        return np.zeros((0, 2))
    fast = _stream(raw, b"vt")
    if fast is not None and fast[1] in (2, 3):
        toks, w = fast
        try:
            return (
                np.fromiter(map(float, toks), dtype=np.float64, count=len(toks)).reshape(-1, w)[:, :2].copy()
            )
        except ValueError:
            pass
    vt_tok = _tokens(raw)
    widths = np.fromiter(map(len, vt_tok), dtype=np.int64, count=len(vt_tok))
    bad = np.flatnonzero((widths < 1) | (widths > 3))
    if bad.size:
        i = int(bad[0])
        raise FormatError(path, f"a 'vt' line needs 1 to 3 values; this one has {widths[i]}", line=lines[i])
    rows = [(t[:2] if len(t) >= 2 else [t[0], b"0"]) for t in vt_tok]
    return parse_floats(path, rows, lines, 2, "texture coordinate")


def _resolve(path: Path, raw: np.ndarray, defined_before: np.ndarray, total: int, corner_line: np.ndarray,
             what: str) -> np.ndarray:
    """1-based and negative (relative) OBJ indices to 0-based, or a FormatError naming the line."""
    idx = np.where(raw > 0, raw - 1, defined_before + raw)
    bad = np.flatnonzero((raw == 0) | (idx < 0) | (idx >= total))
    if bad.size:
        b = int(bad[0])
        hint = " (OBJ indices start at 1)" if raw[b] == 0 else ""
        plural = "vertices" if what == "vertex" else f"{what}s"
        raise FormatError(path, f"face {what} index {raw[b]} is out of range: {total} {plural} are defined"
                          + (f", {defined_before[b]} before this line" if raw[b] < 0 else "") + hint,
                          line=int(corner_line[b]))
    return idx


_STYLE_WIDTH = (1, 2, 2, 3)  # v, v/vt, v//vn, v/vt/vn
_count_slashes = methodcaller("count", b"/")
_count_doubles = methodcaller("count", b"//")


def _corners_fast(corners: list[bytes]) -> tuple[np.ndarray, np.ndarray] | None:
    """Raw (v, vt) integers of corner tokens when all share one style and parse; else None.

    Exact: every corner must have the slash count (and ``//`` count) of the
    first, and the fields must number exactly ``corners x width``, so no
    field is empty.
    """
    slashes = set(map(_count_slashes, corners))
    if len(slashes) != 1:
        return None
    s = slashes.pop()
    if s > 2:
        return None
    if s == 2:
        doubles = set(map(_count_doubles, corners))
        if len(doubles) != 1 or doubles.pop() not in (0, 1):
            return None
        style = 2 if b"//" in corners[0] else 3
    else:
        style = s
    nc = len(corners)
    width = _STYLE_WIDTH[style]
    joined = b" ".join(corners)
    toks = joined.replace(b"//", b" ").replace(b"/", b" ").split() if style else corners
    if len(toks) != nc * width:  # an empty field such as "1/" or "/2"
        return None
    try:
        flat = np.fromiter(map(int, toks), dtype=np.int64, count=nc * width).reshape(nc, width)
    except (ValueError, OverflowError):  # OverflowError: an index past int64
        return None
    return flat[:, 0], (flat[:, 1] if style in (1, 3) else np.zeros(nc, dtype=np.int64))


def _corners_careful(
    path: Path, corners: list[bytes], corner_line: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """One corner at a time (mixed styles, or an error to locate); vt 0 = none."""
    nc = len(corners)
    lines_of = corner_line.tolist()
    v = np.empty(nc, dtype=np.int64)
    vt = np.zeros(nc, dtype=np.int64)
    for i, c in enumerate(corners):
        n_slash, n_double = c.count(b"/"), c.count(b"//")
        style = 0 if n_slash == 0 else 1 if n_slash == 1 else 2 if n_double == 1 else 3
        p = c.replace(b"//", b"/").split(b"/")
        try:
            if n_slash > 2 or n_double > 1 or len(p) != _STYLE_WIDTH[style]:
                raise ValueError
            v[i] = int(p[0])
            if style in (1, 3):
                vt[i] = int(p[1])
        except ValueError:
            raise FormatError(path, f"malformed face corner {c.decode('ascii', 'replace')!r}",
                              line=lines_of[i]) from None
        except OverflowError:
            raise FormatError(
                path,
                f"face corner {c.decode('ascii', 'replace')[:40]!r}: the index is too large (past 2**63)",
                line=lines_of[i],
            ) from None
    return v, vt


def _parse_faces(path: Path, raw: list[bytes], lines: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Raw (v, vt) integers of all corners, and the corner count of each face."""
    fast = _stream(raw, b"f")
    if fast is not None:
        corners, k = fast
        sizes = np.full(len(raw), k, dtype=np.int64)
    else:
        toks = b" ".join(raw).split()
        counts = np.fromiter(map(len, map(bytes.split, raw)), dtype=np.int64, count=len(raw))
        sizes = counts - 1
        keep = np.ones(len(toks), dtype=bool)
        keep[np.cumsum(counts) - counts] = False  # the "f" of each line
        corners = list(compress(toks, keep.tolist()))
    small = np.flatnonzero(sizes < 3)
    if small.size:
        i = int(small[0])
        raise FormatError(path, f"a face needs at least 3 vertices; this one has {sizes[i]}", line=lines[i])
    parsed = _corners_fast(corners)
    if parsed is None:
        parsed = _corners_careful(path, corners, np.repeat(np.asarray(lines, dtype=np.int64), sizes))
    return parsed[0], parsed[1], sizes


_WS = np.frombuffer(b" \t\r\v\f", dtype=np.uint8)


def _classify(data: bytes) -> dict[str, np.ndarray]:
    """Boolean masks over the lines: v, vt, vn, f statements written the usual way, blank/comment lines."""
    buf = np.frombuffer(data + b"\n\n\n", dtype=np.uint8)
    starts = np.r_[0, np.flatnonzero(buf[: len(data)] == 10) + 1]  # n_lines of them, as data.split(b"\n")
    c0, c1, c2 = buf[starts], buf[starts + 1], buf[starts + 2]
    ws1, ws2 = np.isin(c1, _WS), np.isin(c2, _WS)
    v = c0 == ord("v")
    skip = (c0 == ord("#")) | (c0 == 10) | (c0 == 13)
    hashes = np.flatnonzero(buf[: len(data)] == ord("#"))
    line_of = np.searchsorted(starts, hashes, side="right") - 1
    commented = np.zeros(starts.size, dtype=bool)
    commented[line_of[~skip[line_of]]] = True
    return {
        "v": v & ws1,
        "vt": v & (c1 == ord("t")) & ws2,
        "vn": v & (c1 == ord("n")) & ws2,
        "f": (c0 == ord("f")) & ws1,
        "skip": skip,
        "commented": commented,  # statements with a trailing comment
    }


def _check_first_statement(path: Path, data: bytes) -> None:
    """Fail fast on a file that is not OBJ: its first statement must start with a keyword."""
    for number, line in enumerate(data[: 1 << 16].split(b"\n")[:-1] or [data[: 1 << 16]], 1):
        tok = line.split(b"#", 1)[0].split()
        if tok:
            if _KEYWORD.fullmatch(tok[0]) is None:
                raise FormatError(
                    path,
                    f"not an OBJ file: the first statement starts with "
                    f"{tok[0][:40].decode('ascii', 'replace')!r}, not an OBJ keyword",
                    line=number,
                )
            return


def parse_obj(path: Path, data: bytes) -> ObjData:
    """Parse the bytes of an OBJ file (see :class:`ObjData`).

    Statements are classified with numpy over the first bytes of every
    line; only unusual lines (``usemtl``, leading blanks, other keywords) go
    through Python one by one.
    """
    check_text(path, data, "OBJ")
    data = normalize_text(data)
    _check_first_statement(path, data)
    check_parse_memory(path, "OBJ", data, *PARSE_COST)
    lines = data.split(b"\n")
    numbers: np.ndarray | None = None
    if b"\\\n" in data or b"\\\r\n" in data:
        joined, nums = _join_continuations(lines)
        lines, numbers = joined, np.asarray(nums, dtype=np.int64)
        data = b"\n".join(lines)
    kinds = _classify(data)
    for i in np.flatnonzero(kinds["commented"]).tolist():
        lines[i] = lines[i].split(b"#", 1)[0]
    is_v, is_vt, is_f = kinds["v"], kinds["vt"], kinds["f"]
    other = np.flatnonzero(~(is_v | is_vt | is_f | kinds["vn"] | kinds["skip"]))
    materials: dict[str, int] = {}
    mtllibs: list[str] = []
    usemtl_at: list[int] = []
    usemtl_id: list[int] = []
    unknown: dict[bytes, int] = {}
    for i in other.tolist():
        tok = lines[i].split()
        if not tok:
            continue
        key = tok[0]
        if key in (b"v", b"vt", b"f"):  # e.g. leading blanks: normalize and classify
            lines[i] = b" ".join(tok)
            {b"v": is_v, b"vt": is_vt, b"f": is_f}[key][i] = True
        elif key in _IGNORED:
            continue
        elif key == b"usemtl":
            usemtl_at.append(i)
            usemtl_id.append(materials.setdefault(_material_name(tok), len(materials)))
        elif key == b"mtllib":
            mtllibs.append(_material_name(tok))
        elif _KEYWORD.fullmatch(key) is None:
            raise FormatError(path, f"{key[:40].decode('ascii', 'replace')!r} is not an OBJ statement",
                              line=int(numbers[i]) if numbers is not None else i + 1)
        else:
            unknown.setdefault(key, int(numbers[i]) if numbers is not None else i + 1)
    if unknown:
        shown = ", ".join(
            f"{k.decode('ascii', 'replace')!r} (line {n})" for k, n in list(unknown.items())[:5]
        )
        logger.warning("%s: ignored unknown OBJ statements: %s", path, shown)

    def select(mask: np.ndarray) -> tuple[np.ndarray, list[bytes], list[int]]:
        idx = np.flatnonzero(mask)
        raw = [lines[i] for i in idx.tolist()]
        nums = (numbers[idx] if numbers is not None else idx + 1).tolist()
        return idx, raw, nums

    v_idx, v_raw, v_line = select(is_v)
    if not v_raw:
        raise FormatError(path, "no vertices: not an OBJ file, or one without 'v' lines")
    _, vt_raw, vt_line = select(is_vt)
    f_idx, f_raw, f_line = select(is_f)
    for raw, nums, what in ((v_raw, v_line, "vertex"), (vt_raw, vt_line, "texture coordinate"),
                            (f_raw, f_line, "face")):
        refuse_digit_separators(path, raw, nums, what)
    vertices, colors = _parse_vertices(path, v_raw, v_line)
    uv_table = _parse_uvs(path, vt_raw, vt_line)
    n_v = vertices.shape[0]
    if not f_raw:
        return ObjData(vertices, np.zeros((0, 3), np.int64), np.zeros((0, 3), np.int64), uv_table, colors,
                       materials=list(materials), mtllibs=mtllibs)
    raw_v, raw_vt, sizes = _parse_faces(path, f_raw, f_line)
    # the v and vt statements before each face, for relative (negative) indices
    f_nv = np.cumsum(is_v)[f_idx]
    f_nvt = np.cumsum(is_vt)[f_idx]
    corner_line = np.repeat(np.asarray(f_line, dtype=np.int64), sizes)
    v = _resolve(path, raw_v, np.repeat(f_nv, sizes), n_v, corner_line, "vertex")
    has_vt = raw_vt != 0
    vt = np.full(raw_v.shape, -1, dtype=np.int64)
    if has_vt.any():
        vt[has_vt] = _resolve(path, raw_vt[has_vt], np.repeat(f_nvt, sizes)[has_vt], uv_table.shape[0],
                              corner_line[has_vt], "texture coordinate")
    tri_v, polygon = fan_triangulate(v, sizes)
    tri_vt, _ = fan_triangulate(vt, sizes)
    if polygon.size != sizes.size:
        logger.info("%s: %d polygons fan-triangulated into %d triangles", path,
                    int(np.sum(sizes > 3)), int(np.sum(sizes[sizes > 3] - 2)))
    # the material of each face: the last usemtl before it
    face_mtl = np.full(f_idx.size, -1, dtype=np.int64)
    if usemtl_at:
        k = np.searchsorted(np.asarray(usemtl_at), f_idx, side="right") - 1
        ids = np.asarray(usemtl_id, dtype=np.int64)
        face_mtl = np.where(k >= 0, ids[np.maximum(k, 0)], -1)
    return ObjData(
        vertices=vertices,
        faces=tri_v,
        corner_uv=tri_vt,
        uv_table=uv_table,
        colors=colors,
        face_material=face_mtl[polygon],
        materials=list(materials),
        mtllibs=mtllibs,
        n_polygons=int(sizes.size),
    )


def _parse_mtl(path: Path) -> dict[str, str]:
    """``newmtl`` name -> ``map_Kd`` file name, from an MTL file."""
    maps: dict[str, str] = {}
    current = None
    text = normalize_text(read_bytes(path, what="material library")).decode("utf-8", "replace")
    for line in text.splitlines():
        tok = line.split("#", 1)[0].split()
        if not tok:
            continue
        if tok[0] == "newmtl":
            current = " ".join(tok[1:])
        elif tok[0] == "map_Kd" and current is not None:
            rest = tok[1:]
            while rest and rest[0] in _MAP_OPTIONS:
                rest = rest[1 + _MAP_OPTIONS[rest[0]]:]
            if rest:
                maps[current] = " ".join(rest)
    return maps


def _confined(path: Path, name: str, what: str, allow: bool) -> Path:
    """The file an OBJ's ``mtllib`` or an MTL's ``map_Kd`` names, relative to the OBJ file's folder.

    Unless ``allow``, a name that leads outside that folder (``..``, an
    absolute path, a symbolic link out of it) is refused: a model's files
    must not make spmorph read others.
    """
    folder = path.parent
    candidate = Path(name.replace("\\", "/"))
    target = candidate if candidate.is_absolute() else folder / candidate
    if allow:
        return target
    inside = not candidate.is_absolute() and ".." not in candidate.parts
    if inside:
        try:
            inside = target.resolve().is_relative_to(folder.resolve())
        except (OSError, RuntimeError):  # a symlink loop: reported when the file is read
            inside = True
    if not inside:
        raise FormatError(
            path,
            f"{what} {name!r} points outside the model's folder {folder}; pass "
            "allow_external_textures=True (CLI: --allow-external-textures) to read it, or texture=PATH",
        )
    return target


def find_texture(path: Path, obj: ObjData, *, allow_external: bool = False) -> Path:
    """The diffuse texture image of an OBJ file.

    First the ``map_Kd`` of the materials the faces use, from the file's
    ``mtllib`` next to it; failing that an image beside the file named after
    it: ``<stem>``, ``<stem>_texture`` or ``<stem>_diffuse`` with an image
    suffix, for the full stem and each shorter ``_``-separated prefix of it
    (``spot_triangulated.obj`` finds ``spot_texture.png``), when exactly one
    such file exists.  Raises :class:`FormatError` otherwise, and (unless
    ``allow_external``) when an ``mtllib`` or ``map_Kd`` path leads outside
    the OBJ file's folder.
    """
    folder = path.parent
    tried: list[str] = []
    images: set[Path] = set()
    libs = [
        n
        for lib in obj.mtllibs
        for n in ([lib] if (folder / lib).is_file() or " " not in lib else lib.split())
    ]
    for lib in libs:  # "mtllib a.mtl b.mtl" names two files, unless "a.mtl b.mtl" is one
        mtl = _confined(path, lib, "mtllib", allow_external)
        if not os.path.lexists(mtl):
            tried.append(f"mtllib {lib!r} (missing)")
            continue
        maps = _parse_mtl(mtl)
        used = obj.materials or list(maps)
        for name in used:
            if name in maps:
                images.add(_confined(path, maps[name], f"map_Kd of material {name!r}", allow_external))
        tried.append(
            f"mtllib {lib!r} (map_Kd of the used materials: {sorted(str(p.name) for p in images) or 'none'})"
        )
    if len(images) == 1:
        return images.pop()
    if len(images) > 1:
        raise FormatError(path, f"the materials use {len(images)} different textures "
                          f"({', '.join(sorted(p.name for p in images))}); pass texture= to choose one")
    parts = path.stem.split("_")
    candidates: list[Path] = []
    for k in range(len(parts), 0, -1):
        stem = "_".join(parts[:k])
        for suffix in ("", "_texture", "_diffuse"):
            for ext in _IMAGE_SUFFIXES:
                p = folder / f"{stem}{suffix}{ext}"
                if p.is_file() and p not in candidates:
                    candidates.append(p)
    if len(candidates) == 1:
        logger.info("%s: no texture in a material file; using %s found beside it", path, candidates[0].name)
        return candidates[0]
    why = "; ".join(tried) if tried else "no mtllib"
    if candidates:
        why += f"; several images beside it ({', '.join(p.name for p in candidates)})"
    raise FormatError(path, f"no texture image found ({why}); pass texture=PATH")


def read_obj(path: Path) -> tuple[ObjData, MeshData]:
    """Parse an OBJ file; return its :class:`ObjData` and the mesh record."""
    obj = parse_obj(path, read_bytes(path))
    faces = obj.faces if obj.n_polygons else None
    return obj, MeshData(vertices=obj.vertices, faces=faces, colors=obj.colors, uvs=obj.vertex_uvs())


def write_obj(path: Path, vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray | None,
              uvs: np.ndarray | None, *, comment: str) -> None:
    """``v x y z [r g b [a]]``, a ``vt`` per vertex with ``uvs``, ``f a/a b/b c/c``; shortest exact reprs."""
    rows = vertices.tolist() if colors is None else np.hstack([vertices, colors]).tolist()
    F = (faces + 1).tolist()
    with path.open("wb") as fh:
        fh.write(f"# {comment}\n".encode())
        fh.write("".join(f"v {' '.join(map(repr, r))}\n" for r in rows).encode("ascii"))
        if uvs is not None:
            fh.write("".join(f"vt {u!r} {v!r}\n" for u, v in uvs.tolist()).encode("ascii"))
            fh.write("".join(f"f {a}/{a} {b}/{b} {c}/{c}\n" for a, b, c in F).encode("ascii"))
        else:
            fh.write("".join(f"f {a} {b} {c}\n" for a, b, c in F).encode("ascii"))

"""VTK cells to triangles, and VTK point data to colours, texture coordinates and normals.

Shared by the legacy (``.vtk``) and XML (``.vtp``, ``.vtu``) readers.  The
cell type numbers and the triangle-strip rule are those of the VTK file
formats document (Kitware, "VTK File Formats", the VTK User's Guide,
chapter 19).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FormatError
from ..geometry.topology import repeats_vertex
from ._common import fan_triangulate, logger

__all__ = ["CellBlocks", "strips_to_triangles", "point_attributes", "COLOR_KEYS", "UV_KEYS"]

#: point-data array names (any case) read as vertex colours and texture coordinates
COLOR_KEYS = ("rgb", "rgba", "colors", "colours", "color", "colour")
UV_KEYS = ("uvs", "uv", "texture_coordinates", "tcoords", "texcoords", "texture_coords")

# VTK cell types (vtkCellType.h)
_TRIANGLE, _STRIP, _POLYGON, _PIXEL, _QUAD = 5, 6, 7, 8, 9
_NO_AREA = {1: "vertex", 2: "poly-vertex", 3: "line", 4: "poly-line", 21: "quadratic edge", 35: "cubic line",
            68: "Lagrange curve", 75: "Bezier curve"}
_VOLUME = {10: "tetra", 11: "voxel", 12: "hexahedron", 13: "wedge", 14: "pyramid", 15: "pentagonal prism",
           16: "hexagonal prism", 24: "quadratic tetra", 25: "quadratic hexahedron", 26: "quadratic wedge",
           27: "quadratic pyramid", 29: "triquadratic hexahedron", 42: "polyhedron", 71: "Lagrange tetra",
           72: "Lagrange hexahedron", 73: "Lagrange wedge", 74: "Lagrange pyramid"}
_OTHER = {
    0: "empty cell",
    22: "quadratic triangle",
    23: "quadratic quad",
    28: "biquadratic quad",
    30: "quadratic polygon",
    34: "biquadratic triangle",
    36: "quadratic linear quad",
    69: "Lagrange triangle",
    70: "Lagrange quadrilateral",
    76: "Bezier triangle",
    77: "Bezier quadrilateral",
}


class CellBlocks:
    """Triangles gathered from a file's cell sections, and the cells without area it skipped.

    A section's cells come as flat ``connectivity`` with ``offsets`` (``n + 1`` starting at 0, or ``n`` end
    offsets), or, when all have the same number ``k`` of points, as ``(n, k)`` rows with ``offsets`` None.
    Arrays may be read-only views of a file's bytes in its byte order: triangles that need no splitting are
    kept as such views (the conversion to native int64 is the copy :class:`~spmorph.geometry.TriMesh` makes
    anyway).
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self.triangles: list[np.ndarray] = []
        self.skipped: dict[str, int] = {}
        self.polygons = 0

    def skip(self, kind: str, count: int) -> None:
        if count:
            self.skipped[kind] = self.skipped.get(kind, 0) + int(count)

    def add_polygons(
        self, connectivity: np.ndarray, offsets: np.ndarray | None, what: str = "polygon"
    ) -> None:
        """Polygons; fan-triangulated."""
        rows = _rows(connectivity, offsets)
        if rows is not None and rows.shape[1] == 3:
            self.triangles.append(rows)
            return
        connectivity, offsets = _flat(connectivity, offsets)
        sizes = _sizes(self.path, connectivity, offsets, what)
        if sizes.size == 0:
            return
        if sizes.min() < 3:
            bad = int(np.flatnonzero(sizes < 3)[0])
            raise FormatError(self.path, f"{what} {bad} has {sizes[bad]} points; a polygon needs at least 3")
        tri, _ = fan_triangulate(connectivity.astype(np.int64, copy=False), sizes)
        self.polygons += int(np.count_nonzero(sizes > 3))
        self.triangles.append(tri)

    def add_strips(self, connectivity: np.ndarray, offsets: np.ndarray | None) -> None:
        connectivity, offsets = _flat(connectivity, offsets)
        sizes = _sizes(self.path, connectivity, offsets, "triangle strip")
        if sizes.size:
            self.triangles.append(
                strips_to_triangles(self.path, connectivity.astype(np.int64, copy=False), sizes)
            )

    def add_cells(self, connectivity: np.ndarray, offsets: np.ndarray | None, types: np.ndarray) -> None:
        """Unstructured-grid cells: triangles, quads, pixels, polygons and strips; no-area cells skipped."""
        connectivity, offsets = _flat(connectivity, offsets)
        sizes = _sizes(self.path, connectivity, offsets, "cell")
        types = np.asarray(types, dtype=np.int64)
        if types.shape != sizes.shape:
            raise FormatError(self.path, f"{sizes.size} cells but {types.size} cell types")
        volume = {_VOLUME[t]: int(c) for t, c in zip(*np.unique(types, return_counts=True), strict=True)
                  if t in _VOLUME}
        if volume:
            listed = ", ".join(f"{n} {k}" for k, n in volume.items())
            raise FormatError(self.path, f"volume cells ({listed}): spmorph reads surface meshes; "
                              "extract the boundary surface first")
        known = np.isin(types, (_TRIANGLE, _STRIP, _POLYGON, _PIXEL, _QUAD) + tuple(_NO_AREA))
        if not known.all():
            t = int(types[~known][0])
            name = _OTHER.get(t, f"type {t}")
            raise FormatError(
                self.path,
                f"unsupported cell type {name!r} (VTK {t}): spmorph reads linear surface "
                "cells (triangles, quads, pixels, polygons, triangle strips)",
            )
        conn = connectivity.astype(np.int64, copy=False)
        starts = np.cumsum(sizes) - sizes
        for t in np.unique(types[np.isin(types, tuple(_NO_AREA))]).tolist():
            self.skip(_NO_AREA[t], int(np.count_nonzero(types == t)))
        if np.all(types == _TRIANGLE) and np.all(sizes == 3):
            self.triangles.append(conn.reshape(-1, 3))
            return
        # keep the file's cell order: each cell's triangles in place
        pieces: list[tuple[np.ndarray, np.ndarray]] = []  # (cell index of each triangle, triangles)
        flat = np.isin(types, (_TRIANGLE, _POLYGON, _QUAD, _PIXEL))
        if flat.any():
            cells = np.flatnonzero(flat)
            if np.any(sizes[cells] < 3):
                bad = int(cells[sizes[cells] < 3][0])
                raise FormatError(
                    self.path, f"cell {bad} has {sizes[bad]} points; a surface cell needs at least 3"
                )
            wrong = cells[((types[cells] == _TRIANGLE) & (sizes[cells] != 3))
                          | (np.isin(types[cells], (_QUAD, _PIXEL)) & (sizes[cells] != 4))]
            if wrong.size:
                raise FormatError(self.path, f"cell {int(wrong[0])} of VTK type {int(types[wrong[0]])} has "
                                  f"{int(sizes[wrong[0]])} points")
            sz, st = sizes[cells], starts[cells]
            first = np.cumsum(sz) - sz
            corners = conn[np.repeat(st - first, sz) + np.arange(int(sz.sum()))]
            pixel = types[cells] == _PIXEL
            if pixel.any():  # a pixel's points run 0 1 3 2 around it
                p = first[pixel]
                corners[p + 2], corners[p + 3] = conn[st[pixel] + 3], conn[st[pixel] + 2]
            tri, owner = fan_triangulate(corners, sizes[cells])
            self.polygons += int(np.count_nonzero(sizes[cells] > 3))
            pieces.append((cells[owner], tri))
        for c in np.flatnonzero(types == _STRIP).tolist():
            s, k = int(starts[c]), int(sizes[c])
            tri = strips_to_triangles(self.path, conn[s:s + k], np.array([k]))
            pieces.append((np.full(len(tri), c), tri))
        if not pieces:
            return
        owner = np.concatenate([p[0] for p in pieces])
        tri = np.concatenate([p[1] for p in pieces])
        self.triangles.append(tri[np.argsort(owner, kind="stable")])

    def faces(self) -> np.ndarray | None:
        if self.skipped:
            logger.warning("%s: ignored cells without area: %s", self.path,
                           ", ".join(f"{n} {k}" for k, n in self.skipped.items()))
        if self.polygons:
            logger.info("%s: %d polygons fan-triangulated", self.path, self.polygons)
        if not self.triangles:
            return None
        return np.concatenate(self.triangles) if len(self.triangles) > 1 else self.triangles[0]


def _flat(connectivity: np.ndarray, offsets: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Flat connectivity and ``n + 1`` offsets, from either form :class:`CellBlocks` takes."""
    if offsets is not None:
        return connectivity, offsets
    n, k = connectivity.shape
    return connectivity.reshape(-1), np.arange(n + 1, dtype=np.int64) * k


def _rows(connectivity: np.ndarray, offsets: np.ndarray | None) -> np.ndarray | None:
    """The cells as ``(n, k)`` rows when all have ``k`` points (the usual case: one comparison), else None."""
    if offsets is None:
        return connectivity
    total = connectivity.size
    if offsets.size < 2 or total == 0:
        return None
    first = int(offsets[0])
    n = offsets.size - 1 if first == 0 else offsets.size  # n + 1 offsets from 0, or n end offsets
    k = total // n
    if k == 0 or k * n != total or int(offsets[-1]) != total:
        return None
    step = 1 << 16  # compared a piece at a time: no array of the offsets' size is made
    for s in range(0, offsets.size, step):
        piece = offsets[s:s + step]
        if not np.array_equal(piece, np.arange(piece.size) * k + (first + s * k)):
            return None
    return connectivity.reshape(n, k)


def _sizes(path: Path, connectivity: np.ndarray, offsets: np.ndarray, what: str) -> np.ndarray:
    """Cell sizes from offsets: ``n + 1`` offsets from 0 (VTK ≥ 9), or ``n`` end offsets (older XML)."""
    offsets = np.asarray(offsets, dtype=np.int64)
    total = connectivity.size
    if offsets.size == 0:
        if total:
            raise FormatError(path, f"{what} connectivity of {total} points but no offsets")
        return np.zeros(0, dtype=np.int64)
    bounds = offsets if offsets[0] == 0 else np.r_[0, offsets]
    sizes = np.diff(bounds)
    if np.any(sizes < 0) or bounds[-1] != total:
        raise FormatError(path, f"{what} offsets do not fit the connectivity ({total} points; "
                          f"offsets {'decrease' if np.any(sizes < 0) else f'end at {int(bounds[-1])}'})")
    return sizes


def strips_to_triangles(path: Path, corners: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Triangles of triangle strips, all with the first triangle's orientation.

    Strip ``s`` gives ``(s_j, s_j+1, s_j+2)`` for even ``j`` and
    ``(s_j+1, s_j, s_j+2)`` for odd ``j``.

    Triangles that repeat a point (the degenerate joints of stitched strips)
    are dropped.
    """
    sizes = np.asarray(sizes, dtype=np.int64)
    if np.any(sizes < 3):
        bad = int(np.flatnonzero(sizes < 3)[0])
        raise FormatError(path, f"triangle strip {bad} has {sizes[bad]} points; a strip needs at least 3")
    starts = np.cumsum(sizes) - sizes
    n_tri = sizes - 2
    strip = np.repeat(np.arange(sizes.size), n_tri)
    j = np.arange(int(n_tri.sum())) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri)
    base = starts[strip] + j
    odd = (j % 2).astype(bool)
    a = np.where(odd, base + 1, base)
    b = np.where(odd, base, base + 1)
    tri = np.stack([corners[a], corners[b], corners[base + 2]], axis=1)
    repeated = repeats_vertex(tri)
    if repeated.any():
        logger.info("%s: %d degenerate triangles of triangle strips dropped", path, int(repeated.sum()))
        tri = tri[~repeated]
    return tri


def point_attributes(path: Path, arrays: list[tuple[str, str, np.ndarray]], n: int) -> dict[str, np.ndarray]:
    """Colours, texture coordinates and normals among a file's point-data arrays.

    ``arrays`` holds ``(name, role, values)``; ``role`` is what the file
    declares the array to be (``"color"`` for legacy ``COLOR_SCALARS`` or the
    XML ``Scalars`` attribute naming a 3- or 4-component array, ``"tcoords"``,
    ``"normals"``, else ``""``).  A colour array is the declared one, else
    the first whose name is one of :data:`COLOR_KEYS`: unsigned bytes are
    0..255, floats 0..1 (or 0..255 when they exceed 1, with a note in the
    log).  Other arrays are ignored, with a debug note.
    """
    out: dict[str, np.ndarray] = {}
    used: set[str] = set()

    def fits(values: np.ndarray, widths: tuple[int, ...]) -> bool:
        return values.ndim == 2 and values.shape[0] == n and values.shape[1] in widths

    for role, keys, widths, key in (
        ("color", COLOR_KEYS, (3, 4), "colors"),
        ("tcoords", UV_KEYS, (2, 3), "uvs"),
        ("normals", ("normals",), (3,), "normals"),
    ):
        chosen = next((a for a in arrays if a[1] == role and fits(a[2], widths)), None)
        if chosen is None:
            chosen = next((a for a in arrays if a[0].lower() in keys and fits(a[2], widths)), None)
        if chosen is None:
            continue
        used.add(chosen[0])
        values = chosen[2]
        if key == "colors":
            values = _colors(path, chosen[0], values)
        elif key == "uvs":
            values = np.asarray(values[:, :2], dtype=np.float64)
        else:
            values = np.asarray(values, dtype=np.float64)
        out[key] = values
    ignored = [a[0] for a in arrays if a[0] not in used]
    if ignored:
        logger.debug("%s: point-data arrays not read: %s", path, ", ".join(ignored))
    return out


def _colors(path: Path, name: str, values: np.ndarray) -> np.ndarray:
    if np.issubdtype(values.dtype, np.integer):
        top = int(values.max(initial=0))
        if values.min(initial=0) < 0 or top > 255:
            if values.dtype.itemsize == 2 and values.min(initial=0) >= 0:
                return values / 65535.0
            raise FormatError(path, f"point-data colour array {name!r} has integers outside 0..255")
        return values.astype(np.uint8)
    floats = np.asarray(values, dtype=np.float64)
    largest = float(floats[np.isfinite(floats)].max(initial=0.0))
    if 1.0 < largest <= 255.0:
        logger.info("%s: colour array %r exceeds 1; reading it as 0..255", path, name)
        floats = floats / 255.0
    return floats

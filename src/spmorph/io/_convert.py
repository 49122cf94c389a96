"""Meshes and point clouds of other libraries as spmorph's :class:`TriMesh` and :class:`PointCloud`.

The other library is never imported here: an object is recognized by the
module its type comes from, so that accepting a pyvista or Open3D object
costs nothing when those libraries are not installed.  The way back is
:meth:`TriMesh.to_trimesh`, :meth:`TriMesh.to_pyvista` and
:meth:`TriMesh.to_lapy`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..errors import MeshError, OptionError
from ..geometry.mesh import PointCloud, TriMesh
from ._common import fan_triangulate
from ._vtkcells import COLOR_KEYS, UV_KEYS

__all__ = ["as_mesh", "as_point_cloud"]


def _library(obj: object) -> str:
    return type(obj).__module__.split(".", 1)[0]


def _named_point_array(
    arrays: object, keys: tuple[str, ...], widths: tuple[int, ...], n: int
) -> np.ndarray | None:
    """The first array of a name in ``keys`` (any case) with ``n`` rows of one of ``widths`` columns."""
    try:
        names = list(arrays.keys())  # type: ignore[attr-defined]
    except AttributeError:
        return None
    for key in keys:
        for name in names:
            if str(name).lower() == key:
                a = np.asarray(arrays[name])  # type: ignore[index]
                if a.ndim == 2 and a.shape[0] == n and a.shape[1] in widths:
                    return a
    return None


def _colors(values: np.ndarray | None) -> np.ndarray | None:
    """Colour arrays as TriMesh takes them: integers 0..255 or floats in [0, 1]; an opaque alpha dropped."""
    if values is None:
        return None
    a = np.asarray(values)
    if a.shape[1] == 4 and np.issubdtype(a.dtype, np.integer) and np.all(a[:, 3] == 255):
        a = a[:, :3]
    return a


def _pyvista_colors(obj: object, n: int) -> np.ndarray | None:
    pd = obj.point_data  # type: ignore[attr-defined]
    colors = _named_point_array(pd, COLOR_KEYS, (3, 4), n)
    if colors is None:
        active = getattr(pd, "active_scalars", None)
        if active is not None:
            a = np.asarray(active)
            if a.ndim == 2 and a.shape[1] in (3, 4) and a.dtype == np.uint8:
                colors = a
    return _colors(colors)


def as_mesh(obj: Any) -> TriMesh:  # Any: the other libraries' objects are duck-typed
    """A :class:`~spmorph.geometry.TriMesh` from another library's triangle mesh (or ``(V, F)``).

    Accepted: a ``TriMesh`` (returned as is); ``(vertices, faces)``; a
    :class:`trimesh.Trimesh` (vertex colours, or texture UVs, kept); a
    :class:`pyvista.PolyData` (triangulated first, with ``triangulate()``;
    uint8 ``RGB``/``RGBA`` or named colour point data and the active
    texture coordinates kept); a :class:`meshio.Mesh` (triangles, quads and
    polygons, fan-triangulated); a :class:`lapy.TriaMesh`; an Open3D
    ``TriangleMesh`` (vertex colours kept).  Vertex order is always the
    object's own.

    Raises
    ------
    OptionError
        For an object of another kind (a point cloud: use :func:`as_point_cloud`).
    MeshError
        When its arrays make no valid mesh (e.g. NaN coordinates).

    Examples
    --------
    >>> mesh = as_mesh(([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]))
    >>> mesh.n_faces
    1
    """
    if isinstance(obj, TriMesh):
        return obj
    if isinstance(obj, tuple | list) and len(obj) == 2:
        return TriMesh(obj[0], obj[1])
    lib, name = _library(obj), type(obj).__name__
    if lib == "trimesh" and hasattr(obj, "faces") and hasattr(obj, "vertices"):
        V, F = np.asarray(obj.vertices), np.asarray(obj.faces)
        visual: Any = getattr(obj, "visual", None)
        colors = uvs = None
        kind = getattr(visual, "kind", None)
        if kind == "vertex":
            colors = _colors(np.asarray(visual.vertex_colors))
        elif kind == "texture" and getattr(visual, "uv", None) is not None and len(visual.uv) == len(V):
            uvs = np.asarray(visual.uv)
        return TriMesh(V, F, colors=colors, uvs=uvs)
    if lib == "pyvista" or lib == "vtkmodules":
        import pyvista as pv

        data = pv.wrap(obj) if lib == "vtkmodules" else obj
        if not isinstance(data, pv.PolyData):
            raise OptionError(f"as_mesh takes a pyvista.PolyData; got {type(data).__name__} "
                              "(use .extract_surface() first)")
        if data.n_cells and not data.is_all_triangles:
            data = data.triangulate()
        n = data.n_points
        polys = np.asarray(data.faces)  # [3, a, b, c] per triangle once triangulated (lines and verts apart)
        faces = polys.reshape(-1, 4)[:, 1:] if polys.size else np.zeros((0, 3), dtype=np.int64)
        tc = data.active_texture_coordinates
        uvs = np.asarray(tc) if tc is not None and len(tc) == n else None
        return TriMesh(np.asarray(data.points), faces, colors=_pyvista_colors(data, n), uvs=uvs)
    if lib == "meshio" and name == "Mesh":
        return _from_meshio(obj)
    if lib == "lapy" and hasattr(obj, "v") and hasattr(obj, "t"):
        return TriMesh(np.asarray(obj.v), np.asarray(obj.t))
    if lib == "open3d" and hasattr(obj, "triangles"):
        colors = np.asarray(obj.vertex_colors) if obj.has_vertex_colors() else None
        return TriMesh(np.asarray(obj.vertices), np.asarray(obj.triangles), colors=colors)
    if isinstance(obj, str | Path):
        raise OptionError(f"as_mesh takes a mesh object, not a path; use spmorph.read({str(obj)!r})")
    raise OptionError(
        f"as_mesh cannot convert a {lib}.{name}: it takes a TriMesh, (vertices, faces), "
        "trimesh.Trimesh, pyvista.PolyData, meshio.Mesh, lapy.TriaMesh or an Open3D TriangleMesh"
        + (
            "; a point cloud? use spmorph.as_point_cloud"
            if "cloud" in name.lower() or isinstance(obj, np.ndarray)
            else ""
        )
    )


def _from_meshio(obj: object) -> TriMesh:
    points = np.asarray(obj.points, dtype=np.float64)  # type: ignore[attr-defined]
    if points.ndim == 2 and points.shape[1] == 2:
        points = np.column_stack([points, np.zeros(len(points))])
    blocks = []
    for block in obj.cells:  # type: ignore[attr-defined]
        data = np.asarray(block.data)
        if block.type in ("triangle", "quad", "polygon") and data.ndim == 2 and data.shape[1] >= 3:
            sizes = np.full(data.shape[0], data.shape[1], dtype=np.int64)
            blocks.append(fan_triangulate(data.astype(np.int64).ravel(), sizes)[0])
        elif block.type not in ("vertex", "line"):
            raise MeshError(
                f"meshio cells of type {block.type!r}: as_mesh takes triangles, quads and polygons"
            )
    faces = np.concatenate(blocks) if blocks else np.zeros((0, 3), dtype=np.int64)
    n = points.shape[0]
    colors = _colors(_named_point_array(obj.point_data, COLOR_KEYS, (3, 4), n))  # type: ignore[attr-defined]
    uvs = _named_point_array(obj.point_data, UV_KEYS, (2, 3), n)  # type: ignore[attr-defined]
    return TriMesh(points, faces, colors=colors, uvs=None if uvs is None else uvs[:, :2])


def as_point_cloud(obj: Any) -> PointCloud:  # Any: as for as_mesh
    """A :class:`~spmorph.geometry.PointCloud` from points of another library (or a numpy array).

    Accepted: a ``PointCloud`` (returned as is); a ``TriMesh`` (its
    vertices); an ``(n, 3)`` array; a pyvista data set (its points, with
    ``Normals`` and colour point data); an Open3D ``PointCloud`` (normals
    and colours kept); a :class:`trimesh.PointCloud` or ``Trimesh`` (its
    vertices); a :class:`meshio.Mesh` (its points).

    Examples
    --------
    >>> as_point_cloud(np.eye(3)).n_points
    3
    """
    if isinstance(obj, PointCloud):
        return obj
    if isinstance(obj, TriMesh):
        return PointCloud.from_mesh(obj)
    lib, name = _library(obj), type(obj).__name__
    if lib == "pyvista" or lib == "vtkmodules":
        import pyvista as pv

        data = pv.wrap(obj) if lib == "vtkmodules" else obj
        n = data.n_points
        normals = _named_point_array(data.point_data, ("normals",), (3,), n)
        return PointCloud(np.asarray(data.points), normals=normals, colors=_pyvista_colors(data, n))
    if lib == "open3d" and hasattr(obj, "points"):
        normals = np.asarray(obj.normals) if obj.has_normals() else None
        colors = np.asarray(obj.colors) if obj.has_colors() else None
        return PointCloud(np.asarray(obj.points), normals=normals, colors=colors)
    if lib == "trimesh" and hasattr(obj, "vertices"):
        colors = getattr(obj, "colors", None) if name == "PointCloud" else None
        colors = None if colors is None or len(colors) != len(obj.vertices) else _colors(np.asarray(colors))
        return PointCloud(np.asarray(obj.vertices), colors=colors)
    if lib == "meshio" and name == "Mesh":
        return PointCloud(np.asarray(obj.points, dtype=np.float64))
    if isinstance(obj, str | Path):
        raise OptionError(
            f"as_point_cloud takes points, not a path; use spmorph.io.read_point_cloud({str(obj)!r})"
        )
    if isinstance(obj, np.ndarray) or isinstance(obj, list | tuple):
        return PointCloud(np.asarray(obj))
    raise OptionError(f"as_point_cloud cannot convert a {lib}.{name}: it takes a PointCloud, TriMesh, (n, 3) "
                      "array, pyvista data set, Open3D PointCloud, trimesh.PointCloud or meshio.Mesh")

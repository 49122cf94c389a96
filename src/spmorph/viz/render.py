"""Off-screen renders of fields on meshes (PNG), through PyVista/VTK.

PyVista drives VTK, which renders off-screen with EGL or OSMesa and needs
neither a display nor a GPU (Mesa's software rasterizer does the work on
these machines); matplotlib's 3-D axes are too slow and sort polygons badly
beyond a few thousand faces.  PyVista is imported only here, lazily.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._files import atomic_output
from .._limits import check_allocation
from .._optional import require
from .._typing import FloatArray
from ..errors import ArrayShapeError, OptionError, check_choice
from ..geometry import TriMesh
from . import _canvas

__all__ = ["render", "grid", "CAMERAS", "DISPLAYS", "display_transform", "level_set_segments", "save_png"]

CAMERAS: tuple[str, ...] = ("auto", "three-quarter", "fitted", "front", "back", "left", "right", "top",
                            "bottom")
DISPLAYS: tuple[str, ...] = ("linear", "quarter-root")

#: camera presets: direction from the centre to the camera, and the view-up vector
_PRESETS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "front": ((0, 0, 1), (0, 1, 0)),
    "back": ((0, 0, -1), (0, 1, 0)),
    "left": ((-1, 0, 0), (0, 1, 0)),
    "right": ((1, 0, 0), (0, 1, 0)),
    "top": ((0, 1, 0), (0, 0, -1)),
    "bottom": ((0, -1, 0), (0, 0, 1)),
}
_UP = np.array([0.0, 1.0, 0.0])  # the up axis of the mesh formats spmorph reads (OBJ, PLY, OFF scans: +y)
_VIEW_ANGLE = 30.0  # degrees, vertical


def _pyvista():
    # VTK picks an X window first and warns without a display; EGL renders off-screen without one
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    pv = require("pyvista", "viz", purpose="off-screen rendering")
    pv.OFF_SCREEN = True
    return pv


def display_transform(values: FloatArray, display: str = "linear") -> FloatArray:
    """Map a field for display: ``"linear"`` keeps it; ``"quarter-root"`` is ``|u|^(1/4)``.

    The quarter root (the SP-MORPH display transform) flattens the field
    away from zero and sharpens it near zero, so nodal lines stand out and a
    symmetric and an antisymmetric mode look alike.

    Parameters
    ----------
    values : array of float
        The field, any shape.
    display : {"linear", "quarter-root"}, default "linear"
        The transform.

    Returns
    -------
    ndarray of float64
        The transformed values, of the same shape (non-negative for
        ``"quarter-root"``).

    Raises
    ------
    OptionError
        When ``display`` is not one of :data:`DISPLAYS`.

    Examples
    --------
    >>> display_transform(np.array([-16.0, 0.0, 1.0]), "quarter-root")
    array([2., 0., 1.])
    """
    check_choice("display", display, DISPLAYS)
    v = np.asarray(values, dtype=np.float64)
    return np.abs(v) ** 0.25 if display == "quarter-root" else v


def level_set_segments(mesh: TriMesh, values: FloatArray, level: float) -> FloatArray:
    """Segments ``(s, 2, 3)`` of the level set ``values == level`` of the piecewise-linear field.

    Parameters
    ----------
    mesh : TriMesh
        The mesh the field lives on.
    values : (n_vertices,) array of float
        The field's value at each vertex.
    level : float
        The value whose level set is drawn.

    Returns
    -------
    (s, 2, 3) ndarray of float64
        The two end points of each segment, one per face the level crosses
        (see :func:`spmorph.spectral.nodal_set`).

    Raises
    ------
    ArrayShapeError
        When ``values`` does not have one value per vertex.
    """
    from ..spectral.nodal import nodal_set

    return nodal_set(mesh, np.asarray(values, dtype=np.float64) - level)


def _field(mesh: TriMesh, field: object) -> tuple[FloatArray | None, bool]:
    """(values, is_colour) for a field given as None, (n,) scalars or (n, 3|4) colours."""
    if field is None:
        if mesh.colors is not None:
            return np.asarray(mesh.colors[:, :3]), True
        return None, False
    a = np.asarray(field, dtype=np.float64)
    n = mesh.n_vertices
    if a.shape == (n,):
        if not np.all(np.isfinite(a)):
            raise ArrayShapeError("the field has NaN or infinite values; render shows finite values only")
        return a, False
    if a.ndim == 2 and a.shape[0] == n and a.shape[1] in (3, 4):
        if not (np.all(np.isfinite(a)) and a.min() >= 0 and a.max() <= 1):
            raise ArrayShapeError("colour fields must be floats in [0, 1]")
        return a[:, :3], True
    raise ArrayShapeError(f"field must have shape ({n},) or ({n}, 3|4) (one value or colour per vertex); "
                          f"got {a.shape}")


def _segments(segments: object) -> FloatArray:
    """Line segments to draw over a view: ``(s, 2, 3)`` finite coordinates (each row two end points)."""
    a = np.asarray(segments, dtype=np.float64)
    if a.ndim != 3 or a.shape[1:] != (2, 3):
        raise ArrayShapeError(f"segments must have shape (s, 2, 3) (two 3-D end points each); got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ArrayShapeError("segments have NaN or infinite coordinates")
    return a


def _unit(v: np.ndarray) -> np.ndarray:
    return v / (np.linalg.norm(v) or 1.0)


def _open_view(mesh: TriMesh) -> tuple[np.ndarray, np.ndarray]:
    """Direction and up for a mesh with a boundary: facing the side the surface bulges towards.

    The largest boundary loop (a face scan's rim, a head's neck) spans a
    plane; the surface bulges away from it on one side (the face, the
    crown), and that side is the one people look at.  The view is made
    horizontal about the up axis (+y) so that faces stand upright, unless
    the bulge points almost straight up or down, where the three-quarter
    view from the bulging side is used.
    """
    V = np.asarray(mesh.vertices)
    loop = max(mesh.boundary_loops, key=len)
    B = V[loop]
    centre_b = B.mean(axis=0)
    spread, axes = np.linalg.svd(B - centre_b, full_matrices=True)[1:]
    # no plane to speak of: a slit, an edge
    if len(B) < 3 or spread[1] <= 1e-9 * max(float(spread[0]), 1e-300):
        return _three_quarter(mesh), _UP
    normal = axes[2]
    F = np.asarray(mesh.faces)
    areas = np.asarray(mesh.face_areas)
    centroid = (V[F].mean(axis=1) * areas[:, None]).sum(axis=0) / (areas.sum() or 1.0)
    if (centroid - centre_b) @ normal < 0:
        normal = -normal
    horizontal = normal - (normal @ _UP) * _UP
    if np.linalg.norm(horizontal) < 0.3:  # a bowl or a cap: from above (or below) at a slant
        slant = _three_quarter(mesh)
        return _unit(slant * np.array([1.0, np.sign(normal @ _UP) or 1.0, 1.0])), _UP
    return _unit(horizontal), _UP


def _three_quarter(mesh: TriMesh) -> np.ndarray:
    """The three-quarter view of a closed mesh, from the side its highest part leans towards.

    A figure or an animal is looked at from the side of its head, and its
    head is usually its highest part: the front is the horizontal direction
    from the centroid to the top 3 % of the vertices (by +y), when that
    leans clearly to one side, else +z.  The view turns 35° round +y from
    that front and looks 20° down.
    """
    V = np.asarray(mesh.vertices)
    top = V[V[:, 1] >= np.quantile(V[:, 1], 0.97)].mean(axis=0) - V.mean(axis=0)
    lean = top - (top @ _UP) * _UP
    leans = np.linalg.norm(lean) > 0.1 * float(np.ptp(V, axis=0).max())
    front = _unit(lean) if leans else np.array([0.0, 0.0, 1.0])
    side = np.cross(_UP, front)
    turned = np.cos(np.radians(35)) * front + np.sin(np.radians(35)) * side
    return _unit(np.cos(np.radians(20)) * turned + np.sin(np.radians(20)) * _UP)


def _direction(mesh: TriMesh, camera: str) -> tuple[np.ndarray, np.ndarray]:
    """(unit direction from the centre to the camera, view up) of a camera preset."""
    if camera == "auto":
        return _open_view(mesh) if mesh.n_boundary_loops else (_three_quarter(mesh), _UP)
    if camera == "three-quarter":
        return _three_quarter(mesh), _UP
    if camera == "fitted":
        # look along the axis of least extent, so the silhouette is as large as possible
        V = np.asarray(mesh.vertices)
        X = V - V.mean(axis=0)
        _, _, axes = np.linalg.svd(X[:: max(1, len(X) // 20000)], full_matrices=False)
        direction, up = axes[2], axes[1]
        if direction @ np.array([0.2, 0.3, 1.0]) < 0:
            direction = -direction
        return direction, up
    direction, up = (np.asarray(v, dtype=float) for v in _PRESETS[camera])
    return direction, up


def _camera(mesh: TriMesh, camera: str | Mapping[str, Sequence[float]],
            aspect: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(position, focal point, view up) for a preset name or an explicit mapping.

    A preset's camera is as close as lets the whole mesh fit the picture
    (``aspect`` = width / height) with a small margin, aimed at the centre of
    the mesh's extent across the view.
    """
    V = np.asarray(mesh.vertices)
    lo, hi = V.min(axis=0), V.max(axis=0)
    centre = 0.5 * (lo + hi)
    if isinstance(camera, Mapping) and "direction" in camera:
        direction = np.asarray(camera["direction"], dtype=float)
        up = np.asarray(camera.get("view_up", (0, 1, 0)), dtype=float)
        if direction.shape != (3,) or not np.all(np.isfinite(direction)) or not np.any(direction):
            raise OptionError(f"a camera direction must be a non-zero 3-vector; got {camera['direction']!r}")
    elif isinstance(camera, Mapping):
        try:
            pos = np.asarray(camera["position"], dtype=float)
            focal = np.asarray(camera.get("focal_point", centre), dtype=float)
            up = np.asarray(camera.get("view_up", (0, 1, 0)), dtype=float)
        except KeyError:
            raise OptionError("an explicit camera needs 'position' (and optionally 'focal_point', "
                              "'view_up'), or 'direction' (and optionally 'view_up')") from None
        return pos, focal, up
    else:
        check_choice("camera", camera, CAMERAS)
        direction, up = _direction(mesh, camera)
    direction = _unit(np.asarray(direction, dtype=float))
    up = np.asarray(up, dtype=float) - (np.asarray(up, dtype=float) @ direction) * direction
    if np.linalg.norm(up) < 1e-6:  # up along the view: any perpendicular will do
        up = np.cross(direction, [1.0, 0.0, 0.0] if abs(direction[0]) < 0.9 else [0.0, 0.0, 1.0])
    up = _unit(up)
    right = np.cross(direction * -1.0, up)
    X = V[:: max(1, len(V) // 50000)] - centre
    u, v, z = X @ right, X @ up, X @ direction
    uc, vc = 0.5 * (u.min() + u.max()), 0.5 * (v.min() + v.max())
    tan = np.tan(np.radians(_VIEW_ANGLE / 2)) * 0.9
    distance = float(np.max(z + np.maximum(np.abs(u - uc) / (tan * aspect), np.abs(v - vc) / tan)))
    if not np.isfinite(distance) or distance <= 0:
        distance = 1.0
    focal = centre + uc * right + vc * up
    return focal + direction * distance, focal, up


def _polydata(pv, mesh: TriMesh):  # noqa: ANN001, ANN202
    F = np.asarray(mesh.faces)
    cells = np.empty((F.shape[0], 4), dtype=np.int64)
    cells[:, 0] = 3
    cells[:, 1:] = F
    return pv.PolyData(np.asarray(mesh.vertices), cells.ravel())


def _scale(shown: FloatArray, colormap: str | None, clim: tuple[float, float] | None,
           display: str) -> _canvas.Scale:
    """The colour scale of display values: diverging, centred at zero, for signed fields, else sequential."""
    signed = display == "linear" and shown.min() < 0 < shown.max()
    if clim is None:
        top = float(np.max(np.abs(shown))) if shown.size else 1.0
        clim = (-top, top) if signed else (float(shown.min()), float(shown.max()))
        if not clim[1] > clim[0]:
            clim = (clim[0] - 0.5, clim[1] + 0.5)
    low, high = (float(c) for c in clim)
    if not (np.isfinite(low) and np.isfinite(high) and high > low):
        raise OptionError(f"clim must be two finite numbers, low < high; got {clim}")
    return _canvas.Scale(colormap or ("RdBu_r" if signed else "viridis"), low, high)


def _required_scale(scale: _canvas.Scale | None) -> _canvas.Scale:
    """The colour scale a scalar field is drawn against (every caller computes one for a field)."""
    if scale is None:
        raise OptionError("a scalar field is drawn against a colour scale, and none was given")
    return scale


def _default_label(display: str) -> str:
    return "|value|^(1/4)" if display == "quarter-root" else "value"


class _Views:
    """One off-screen plotter of one size that draws many views (a grid reuses it for every cell).

    A grid draws many fields on one mesh: its surface (with the vertex
    normals of smooth shading) and its camera are made once per mesh, the
    surface's actor is kept while only its values change, and a view renders
    once (adding actors does not render).
    """

    def __init__(self, size: tuple[int, int], background: str = "white") -> None:
        self.pv = _pyvista()
        self.size = (int(size[0]), int(size[1]))
        self.background = background
        self.plotter = self.pv.Plotter(off_screen=True, window_size=self.size)
        self.plotter.set_background(background)
        # PyVista ships no types: its PolyData and actors are Any
        self._surfaces: dict[tuple[int, str], Any] = {}
        self._cameras: dict[tuple[int, str], tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._meshes: list[TriMesh] = []  # keeps the meshes alive, so their ids stay theirs
        self._key: tuple[object, ...] | None = None  # what the surface actor shows, but for its values
        self._actor: Any = None
        self._lines: Any = None

    def _surface(self, mesh: TriMesh, shading: str):  # noqa: ANN202 - a PyVista PolyData
        key = (id(mesh), shading)
        if key not in self._surfaces:
            poly = _polydata(self.pv, mesh)
            if shading == "smooth":  # the point normals, once: VTK shades smoothly with them
                poly = poly.compute_normals(cell_normals=False, point_normals=True, split_vertices=False,
                                            consistent_normals=False, auto_orient_normals=False)
            self._surfaces[key] = poly
            self._meshes.append(mesh)
        return self._surfaces[key].copy(deep=False)

    def _camera(self, mesh: TriMesh, camera: str | Mapping[str, Sequence[float]]
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        key = (id(mesh), repr(camera))
        if key not in self._cameras:
            self._cameras[key] = _camera(mesh, camera, self.size[0] / self.size[1])
            self._meshes.append(mesh)
        return self._cameras[key]

    def __enter__(self) -> _Views:
        return self

    def __exit__(self, *exc: object) -> None:
        self.plotter.clear_actors()
        self._key = self._actor = self._lines = None
        self._surfaces.clear()
        self._cameras.clear()
        self._meshes.clear()

    def close(self) -> None:
        self.plotter.close()



    def draw(
        self,
        mesh: TriMesh,
        values: FloatArray | None,
        is_colour: bool,
        *,
        scale: _canvas.Scale | None,
        display: str,
        camera: str | Mapping[str, Sequence[float]],
        shading: str,
        wireframe: bool,
        levels: Sequence[float],
        nodal: bool,
        line_color: str,
        segments: FloatArray | None = None,
        line_width: float | None = None,
    ) -> np.ndarray:
        pv, plotter = self.pv, self.plotter
        width, height = self.size
        pos, focal, up = self._camera(mesh, camera)
        if self._lines is not None:
            plotter.remove_actor(self._lines, render=False)
            self._lines = None
        kind = "plain" if values is None else "rgb" if is_colour else "scalar"
        key = (id(mesh), shading, wireframe, kind, scale.colormap if scale is not None else None)
        if key == self._key:
            # the same surface again with other values: only the values change, which VTK draws about three
            # times as fast as a new actor
            from vtkmodules.util.numpy_support import vtk_to_numpy

            if values is not None:
                name, new = (("rgb", np.clip(np.round(values * 255), 0, 255).astype(np.uint8))
                             if kind == "rgb" else ("field", display_transform(values, display)))
                array = self._actor.mapper.GetInput().GetPointData().GetArray(name)
                # in place: the mapper's own array
                vtk_to_numpy(array)[...] = new.reshape(vtk_to_numpy(array).shape)
                array.Modified()
            if kind == "scalar":
                scale = _required_scale(scale)
                self._actor.mapper.scalar_range = (scale.low, scale.high)
        else:
            plotter.clear_actors()
            poly = self._surface(mesh, shading)
            options = {"show_edges": wireframe, "edge_color": "#404040", "lighting": True, "specular": 0.1,
                       "interpolation": "gouraud" if shading == "smooth" else "flat", "render": False}
            if values is None:
                surface = plotter.add_mesh(poly, color="#d9d4c7", **options)
            elif is_colour:
                poly.point_data["rgb"] = np.clip(np.round(values * 255), 0, 255).astype(np.uint8)
                surface = plotter.add_mesh(poly, scalars="rgb", rgb=True, **options)
            else:
                scale = _required_scale(scale)
                poly.point_data["field"] = display_transform(values, display)
                surface = plotter.add_mesh(poly, scalars="field", cmap=scale.colormap,
                                           clim=(scale.low, scale.high), show_scalar_bar=False, **options)
            # push the surface back in depth so curves lying on it are not half hidden
            surface.mapper.SetResolveCoincidentTopologyToPolygonOffset()
            surface.mapper.SetRelativeCoincidentTopologyPolygonOffsetParameters(2.0, 4.0)
            self._key, self._actor = key, surface
        curves = [_segments(segments)] if segments is not None else []
        if values is not None and not is_colour:
            curves += [level_set_segments(mesh, values, c) for c in (*levels, *([0.0] if nodal else []))]
        if curves:
            segments = np.concatenate([c for c in curves if c.size] or [np.zeros((0, 2, 3))])
            if segments.size:
                # overlap neighbouring segments a little, so wide lines have no gaps where they meet
                step = segments[:, 1] - segments[:, 0]
                segments = np.stack([segments[:, 0] - 0.2 * step, segments[:, 1] + 0.2 * step], axis=1)
                pts = segments.reshape(-1, 3)
                # lift the curves towards the eye: their picture stays where it was (a point moves along its
                # own line of sight) but they now lie in front of the surface, so they are drawn unbroken
                lo, hi = np.asarray(mesh.vertices).min(axis=0), np.asarray(mesh.vertices).max(axis=0)
                lift = 0.004 * float(np.linalg.norm(hi - lo))
                sight = pos - pts
                pts = pts + lift * sight / np.maximum(np.linalg.norm(sight, axis=1, keepdims=True), 1e-300)
                lines = np.column_stack([np.full(len(segments), 2), np.arange(0, len(pts), 2),
                                         np.arange(1, len(pts), 2)])
                width_px = max(2.0, min(width, height) / 170) if line_width is None else float(line_width)
                self._lines = plotter.add_mesh(pv.PolyData(pts, lines=lines.ravel()), color=line_color,
                                               line_width=width_px,
                                               render_lines_as_tubes=False, lighting=False, render=False)
        plotter.camera_position = [tuple(pos), tuple(focal), tuple(up)]
        plotter.camera.view_angle = _VIEW_ANGLE
        plotter.reset_camera_clipping_range()
        plotter.render()  # the one frame of this view (a screenshot alone returns the last frame drawn)
        return np.asarray(plotter.screenshot(return_img=True))[:, :, :3].copy()


#: plotters kept for reuse, by size and background: making one and its first frame (the OpenGL context
#: and its shaders) costs 0.2-0.5 s, far more than a view (10-40 ms), and a study draws many grids of one
#: size
_POOL: dict[tuple[int, int, str], _Views] = {}
_POOL_SIZE = 3


def _views(size: tuple[int, int], background: str = "white") -> _Views:
    """A plotter of ``size`` from the pool (the least recently used one is closed past three)."""
    key = (int(size[0]), int(size[1]), str(background))
    views = _POOL.pop(key, None) or _Views(size, background)
    _POOL[key] = views  # most recently used last
    while len(_POOL) > _POOL_SIZE:
        _POOL.pop(next(iter(_POOL))).close()
    return views


def _check_size(size: tuple[int, int], what: str = "size") -> tuple[int, int]:
    try:
        width, height = (int(s) for s in size)
    except (TypeError, ValueError):
        raise OptionError(f"{what} must be (width, height) in pixels; got {size!r}") from None
    if not (16 <= width <= 8192 and 16 <= height <= 8192):
        raise OptionError(f"{what} must be between 16 and 8192 pixels a side; got {size}")
    return width, height


def _font_size(width: int, height: int) -> int:
    return int(np.clip(round(min(width, height) / 14), 11, 22))


def render(
    mesh: TriMesh,
    field: FloatArray | None = None,
    *,
    path: str | os.PathLike[str] | None = None,
    size: tuple[int, int] = (1024, 1024),
    camera: str | Mapping[str, Sequence[float]] = "auto",
    colormap: str | None = None,
    clim: tuple[float, float] | None = None,
    display: str = "linear",
    shading: str = "smooth",
    wireframe: bool = False,
    levels: Sequence[float] = (),
    nodal: bool = False,
    colorbar: bool = True,
    colorbar_label: str | None = None,
    title: str | None = None,
    background: str = "white",
    line_color: str = "black",
    segments: FloatArray | None = None,
    line_width: float | None = None,
) -> np.ndarray:
    """Render a mesh, optionally with a field, off-screen; return the image (and save a PNG).

    Parameters
    ----------
    mesh : TriMesh
        The surface drawn.
    field : (n,) or (n, 3|4) ndarray, optional
        Scalar values (drawn with a colormap and a labelled colour bar) or
        colours in [0, 1]; by default the mesh's own colours, if any.
    path : path, optional
        Write the image as PNG here (atomically).
    size : (width, height)
        Of the whole picture: the view, its title above and its colour bar
        on the right.
    camera : str or mapping
        A preset, or ``{"position", "focal_point", "view_up"}``.
        ``"auto"`` (the default) shows a shape as people look at it: a mesh
        with a boundary (a face scan, a head open at the neck) from the side
        its surface bulges towards, away from the boundary, level and upright
        (+y up); a closed mesh from a three-quarter view (``"three-quarter"``:
        35° round +y from its front, 20° above the horizon, where the front
        is the side its highest part leans to, a figure's head, else +z).
        ``"fitted"`` looks along the axis of least extent; ``"front"`` looks down −z with
        +y up; ``"back"``, ``"left"``, ``"right"``, ``"top"``, ``"bottom"``.
        Presets frame the mesh as large as fits, and so does
        ``{"direction", "view_up"}``: a view from the centre towards
        ``direction`` (``{"direction": (1, 0, 0), "view_up": (0, 0, 1)}``
        shows a sphere's equator with its poles at ±z up and down).
    colormap : str, optional
        A matplotlib colormap name; default diverging ``"RdBu_r"`` centred at
        zero for a field with both signs, ``"viridis"`` otherwise.
    clim : (low, high), optional
        Colour limits; default symmetric ``±max|u|`` for signed fields.
    display : {"linear", "quarter-root"}
        ``"quarter-root"`` draws ``|u|^(1/4)`` (see :func:`display_transform`).
    shading : {"smooth", "flat"}
        Gouraud shading with vertex normals, or one normal per face.
    wireframe : bool
        Draw the edges on top.
    levels : sequence of float
        Draw these level sets of the (untransformed) field as curves.
    nodal : bool
        Draw the nodal set (the zero level) as a curve.
    colorbar : bool
        Draw a colour bar for a scalar field, labelled ``colorbar_label``
        (default ``"value"``, or ``"|value|^(1/4)"`` for the quarter root).
    colorbar_label : str, optional
        The quantity on the colour bar; None: the default above.
    title : str, optional
        Written above the view (wrapped to its width), in a font with Greek
        letters: ``"φ₃, λ₃ = 0.0376"``.
    background : str, default "white"
        The colour behind the mesh (a name VTK and Pillow both know, or
        ``"#rrggbb"``).
    line_color : str
        The colour of level sets, nodal lines and ``segments``.
    segments : (s, 2, 3) array_like, optional
        Line segments drawn over the surface (a graph's edges, curves on
        it), each from ``segments[i, 0]`` to ``segments[i, 1]``, lifted a
        little towards the eye like level sets so that lines lying on the
        surface are not half hidden by it.
    line_width : float, optional
        Pixels; default ``max(2, min(size) / 170)``.  Thin lines (0.5-1) suit
        dense graphs.

    Returns
    -------
    (height, width, 3) ndarray of uint8
        The picture, rows from the top.

    Raises
    ------
    ArrayShapeError
        When ``field`` or ``segments`` has the wrong shape or non-finite
        values, or colours leave [0, 1].
    OptionError
        An unknown camera, display or shading, bad colour limits, or a size
        outside 16..8192 pixels or too small for the title and colour bar.

    Examples
    --------
    >>> from spmorph import shapes
    >>> sphere = shapes.icosphere(3)
    >>> image = render(sphere, sphere.vertices[:, 0], size=(200, 160), camera="front", nodal=True)
    >>> image.shape
    (160, 200, 3)
    >>> edges = sphere.vertices[sphere.edges]          # the mesh's own edges as lines
    >>> render(sphere, segments=edges, line_width=1.0, size=(120, 120)).shape
    (120, 120, 3)
    """
    from PIL import Image

    check_choice("shading", shading, ("smooth", "flat"))
    check_choice("display", display, DISPLAYS)
    values, is_colour = _field(mesh, field)
    width, height = _check_size(size)
    fs = _font_size(width, height)
    scale = (None if values is None or is_colour
             else _scale(display_transform(values, display), colormap, clim, display))
    head = _canvas.text_block(title, int(fs * 1.15), width) if title else None
    view_h = height - (head.height if head else 0)
    bar = None
    if scale is not None and colorbar:
        label = _default_label(display) if colorbar_label is None else colorbar_label
        bar = _canvas.colorbar_image(scale, label, length=view_h, size=fs)
    view_w = width - (bar.width if bar else 0)
    if view_w < 16 or view_h < 16:
        raise OptionError(f"size {size} leaves no room for the view beside its title and colour bar")
    with _views((view_w, view_h), background) as views:
        view = views.draw(mesh, values, is_colour, scale=scale, display=display, camera=camera,
                          shading=shading, wireframe=wireframe, levels=levels, nodal=nodal,
                          line_color=line_color, segments=None if segments is None else _segments(segments),
                          line_width=line_width)
    canvas = Image.new("RGB", (width, height), background)
    canvas.paste(Image.fromarray(view), (0, height - view_h))
    if head is not None:
        canvas.paste(head, (0, 0))
    if bar is not None:
        canvas.paste(bar, (view_w, height - view_h))
    image = np.asarray(canvas)
    if path is not None:
        save_png(path, image)
    return image


def save_png(path: str | os.PathLike[str], image: np.ndarray) -> Path:
    """Write an ``(h, w, 3|4)`` uint8 image as PNG, atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file written (replaced if it exists).
    image : (h, w, 3) or (h, w, 4) array of uint8
        RGB or RGBA pixels, rows from the top.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    from PIL import Image

    path = Path(path)
    with atomic_output(path, overwrite=True) as tmp:
        # compression level 3: twice as fast as the default 6, for files 5-10 % larger
        Image.fromarray(np.asarray(image, dtype=np.uint8)).save(tmp, format="PNG", compress_level=3)
    return path


def _per_cell(options: Sequence[Mapping[str, object]] | None, count: int,
              what: str) -> list[dict[str, object]]:
    if not options:
        return [{} for _ in range(count)]
    if len(options) != count:
        raise ArrayShapeError(f"{what} has {len(options)} entries for {count}; give one mapping each")
    return [dict(o) for o in options]


def grid(
    meshes: TriMesh | Sequence[TriMesh],
    fields: Sequence[Sequence[FloatArray | None]],
    *,
    row_titles: Sequence[str] | None = None,
    col_titles: Sequence[str] | None = None,
    cell_titles: Sequence[Sequence[str | None]] | None = None,
    title: str | None = None,
    caption: str | None = None,
    colorbar: str | None = None,
    colorbar_label: str | Sequence[str] = "",
    normalize: bool = False,
    cell_size: tuple[int, int] = (320, 320),
    row_options: Sequence[Mapping[str, object]] | None = None,
    column_options: Sequence[Mapping[str, object]] | None = None,
    path: str | os.PathLike[str] | None = None,
    **render_options: object,
) -> np.ndarray:
    """Many fields on many meshes in one image: rows are meshes, columns fields.

    Parameters
    ----------
    meshes : TriMesh or sequence of TriMesh
        One mesh per row (a single mesh is used for every row).
    fields : sequence of sequences
        ``fields[r][c]`` is drawn on ``meshes[r]`` (``None`` leaves the cell blank).
    row_titles, col_titles : sequences of str, optional
        Written left of each row and above each column (e.g. asymmetry levels
        and eigenfunction indices).
    cell_titles : sequence of sequences of str, optional
        A label above each cell (``"φ₇, λ₇ = 12.01"``); ``None`` entries stay blank.
    title, caption : str, optional
        Written above and below the grid, wrapped to its width.
    colorbar : {"shared", "rows", "columns", "none"}, optional
        Scalar fields share one colour scale and one colour bar (``"shared"``,
        the default when any cell is colour-mapped, drawn right of the grid),
        or one per row (right of it) or per column (under it); the scale
        spans the values of all the cells that share it (symmetric about
        zero when they have both signs) unless ``clim`` fixes it.
    colorbar_label : str or sequence of str
        The quantity on the bar (one string, or one per row or column);
        its meaning belongs here (``"error / the row's 99th percentile"``).
    normalize : bool, default False
        Divide each scalar cell by its largest ``|value|`` first, so every
        cell uses the whole colour range and the bar reads −1 to 1 (say so
        in its label): for eigenfunctions, whose scale and sign are arbitrary.
        Level sets (``levels``) are then levels of the divided field.
    cell_size : (width, height), default (320, 320)
        Pixels of each cell's view (16..8192 a side); titles and bars come on
        top of it.
    row_options, column_options : sequences of mappings, optional
        Render options for one row or column, over ``render_options`` (a
        second camera for the same fields, a row's own ``clim``).
    path : str or os.PathLike, optional
        Write the image as PNG here (atomically).
    **render_options
        Passed to :func:`render` for every cell (``camera``, ``display``,
        ``nodal``, ``colormap``, ``clim``, ...).

    Returns
    -------
    (height, width, 3) ndarray of uint8
        The composed picture, rows from the top.

    Raises
    ------
    ArrayShapeError
        When ``fields`` is empty or has an empty row, the meshes, per-row or
        per-column options, colour-bar labels or cell titles do not match
        the rows and columns, or a field has the wrong shape.
    OptionError
        An unknown render option, colour-bar mode, display or camera, or a
        bad cell size.
    ResourceLimitError
        When the picture would need more memory than the limit.

    Examples
    --------
    >>> from spmorph import shapes
    >>> s = shapes.icosphere(2)
    >>> img = grid(s, [[s.vertices[:, 0], s.vertices[:, 1]]], col_titles=["x", "y"], cell_size=(96, 96),
    ...            colorbar_label="coordinate")
    >>> img.shape[1] >= 2 * 96
    True
    """
    from PIL import Image

    rows = [list(r) for r in fields]
    if not rows or not all(rows):
        raise ArrayShapeError("fields must be a non-empty list of non-empty rows")
    mesh_list = [meshes] * len(rows) if isinstance(meshes, TriMesh) else list(meshes)
    if len(mesh_list) != len(rows):
        raise ArrayShapeError(f"{len(rows)} rows of fields but {len(mesh_list)} meshes")
    n_rows, n_cols = len(rows), max(len(r) for r in rows)
    w, h = _check_size(cell_size, "cell_size")
    # the canvas (RGB), with the cells' own frames while they are composed: about twice the picture
    check_allocation(f"a grid of {n_rows} × {n_cols} cells of {w} × {h} pixels",
                     2.0 * n_rows * n_cols * w * h * 3, hint="draw fewer or smaller cells")
    legacy = render_options.pop("colorbar", None)  # render's per-picture switch: here one bar for the grid
    if colorbar is None:
        colorbar = "none" if legacy is False else "shared"
    check_choice("colorbar", colorbar, ("shared", "rows", "columns", "none"))
    by_row = _per_cell(row_options, n_rows, "row_options")
    by_col = _per_cell(column_options, n_cols, "column_options")
    allowed = {"camera", "colormap", "clim", "display", "shading", "wireframe", "levels", "nodal",
               "background", "line_color", "segments", "line_width"}
    unknown = sorted({k for o in (render_options, *by_row, *by_col) for k in o} - allowed)
    if unknown:
        raise OptionError(f"unknown render options {unknown}; use {sorted(allowed)}")

    cells: dict[tuple[int, int], tuple[FloatArray | None, bool, dict[str, object]]] = {}
    for r, (mesh, row) in enumerate(zip(mesh_list, rows, strict=True)):
        for c, f in enumerate(row):
            if f is None:
                continue
            values, is_colour = _field(mesh, f)
            if normalize and values is not None and not is_colour:
                values = values / (float(np.max(np.abs(values))) or 1.0)
            options = {"camera": "auto", "display": "linear", **render_options, **by_row[r], **by_col[c]}
            check_choice("display", options["display"], DISPLAYS)
            cells[(r, c)] = (values, is_colour, options)
    scalar = {k: v for k, v in cells.items() if v[0] is not None and not v[1]}
    if not scalar:
        colorbar = "none"

    def group(key: tuple[int, int]) -> int:
        return {"shared": 0, "rows": key[0], "columns": key[1]}.get(str(colorbar), key[0] * n_cols + key[1])

    scales: dict[int, _canvas.Scale] = {}
    for g in sorted({group(k) for k in scalar}):
        members = [v for k, v in scalar.items() if group(k) == g]
        shown = np.concatenate([display_transform(v[0], str(v[2]["display"]))  # type: ignore[arg-type]
                                for v in members])
        first = members[0][2]
        scales[g] = _scale(shown, first.get("colormap"), first.get("clim"),  # type: ignore[arg-type]
                           str(first["display"]))

    n_bars = {"shared": 1, "rows": n_rows, "columns": n_cols}.get(str(colorbar), 0)
    if n_bars:
        labels = ([colorbar_label] * n_bars if isinstance(colorbar_label, str)
                  else [str(t) for t in colorbar_label])
        if len(labels) != n_bars:
            raise ArrayShapeError(f"colorbar_label has {len(labels)} labels for {n_bars} colour bars "
                                  f"({colorbar})")
    if cell_titles is not None and (len(cell_titles) != n_rows or any(len(t) > n_cols for t in cell_titles)):
        raise ArrayShapeError(f"cell_titles must have {n_rows} rows of at most {n_cols} labels")

    fs = _font_size(w, h)
    # the pieces, then the layout: [title] [column titles] rows of [row title | cell titles over cells | bar]
    # [column bars] [caption]
    room = max(60, int(w * 0.45))
    pad_left = max((int(max(_canvas.text_width(line, fs) for line in _canvas.wrap(str(t), fs, room - 8))) + 12
                    for t in row_titles or ()), default=0)
    row_heads = [_canvas.text_block(str(t), fs, pad_left, align="left") for t in row_titles or ()]
    col_heads = [_canvas.text_block(str(t), fs, w, max_lines=3) for t in col_titles or ()]
    col_head_h = max((im.height for im in col_heads), default=0)
    cell_head_h = 0
    if cell_titles is not None:
        cell_head_h = max((_canvas.text_block(str(t), fs, w, max_lines=2).height
                           for row in cell_titles for t in row if t), default=0)
    row_h = cell_head_h + h
    bars: dict[int, Image.Image] = {}
    if colorbar == "shared":
        bars[0] = _canvas.colorbar_image(scales[0], labels[0], length=n_rows * row_h, size=fs)
    elif colorbar == "rows":
        bars = {g: _canvas.colorbar_image(scales[g], labels[g], length=row_h, size=fs) for g in scales}
    elif colorbar == "columns":
        bars = {g: _canvas.colorbar_image(scales[g], labels[g], length=w, size=fs, vertical=False)
                for g in scales}
    bar_w = max((b.width for b in bars.values()), default=0) if colorbar in ("shared", "rows") else 0
    bar_h = max((b.height for b in bars.values()), default=0) if colorbar == "columns" else 0
    body_w = pad_left + n_cols * w + bar_w
    head = _canvas.text_block(title, int(fs * 1.25), body_w) if title else None
    foot = _canvas.text_block(caption, max(10, int(fs * 0.9)), body_w, align="left") if caption else None
    top = (head.height if head else 0) + col_head_h
    canvas = Image.new("RGB", (body_w, top + n_rows * row_h + bar_h + (foot.height if foot else 0)), "white")
    if head:
        canvas.paste(head, (0, 0))
    for c, im in enumerate(col_heads):
        canvas.paste(im, (pad_left + c * w, top - col_head_h + (col_head_h - im.height)))
    with _views((w, h)) as views:
        for (r, c), (values, is_colour, options) in cells.items():
            g = group((r, c))
            view = views.draw(
                mesh_list[r], values, is_colour, scale=scales.get(g), display=str(options["display"]),
                camera=options["camera"], shading=str(options.get("shading", "smooth")),  # type: ignore[arg-type]
                wireframe=bool(options.get("wireframe", False)),
                levels=tuple(options.get("levels", ())),  # type: ignore[arg-type]
                nodal=bool(options.get("nodal", False)), line_color=str(options.get("line_color", "black")),
                segments=None if options.get("segments") is None else _segments(options["segments"]),
                line_width=None if options.get("line_width") is None else float(options["line_width"]))  # type: ignore[arg-type]
            canvas.paste(Image.fromarray(view), (pad_left + c * w, top + r * row_h + cell_head_h))
    if cell_titles is not None:
        for r, titles in enumerate(cell_titles):
            for c, t in enumerate(titles):
                if t:
                    im = _canvas.text_block(str(t), fs, w, max_lines=2)
                    canvas.paste(im, (pad_left + c * w, top + r * row_h + (cell_head_h - im.height)))
    for r, im in enumerate(row_heads):
        canvas.paste(im, (2, top + r * row_h + cell_head_h + (h - im.height) // 2))
    x_bar = pad_left + n_cols * w
    if colorbar == "shared":
        canvas.paste(bars[0], (x_bar, top + (n_rows * row_h - bars[0].height) // 2))
    elif colorbar == "rows":
        for g, b in bars.items():
            canvas.paste(b, (x_bar, top + g * row_h))
    elif colorbar == "columns":
        for g, b in bars.items():
            canvas.paste(b, (pad_left + g * w, top + n_rows * row_h))
    if foot:
        canvas.paste(foot, (0, canvas.height - foot.height))
    image = np.asarray(canvas)
    if path is not None:
        save_png(path, image)
    return image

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

import numpy as np

from .._files import atomic_output
from .._optional import require
from .._typing import FloatArray
from ..errors import ArrayShapeError, OptionError, check_choice
from ..geometry import TriMesh

__all__ = ["render", "grid", "CAMERAS", "DISPLAYS", "display_transform", "level_set_segments", "save_png"]

CAMERAS: tuple[str, ...] = ("fitted", "front", "back", "left", "right", "top", "bottom")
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

    Examples
    --------
    >>> display_transform(np.array([-16.0, 0.0, 1.0]), "quarter-root")
    array([2., 0., 1.])
    """
    check_choice("display", display, DISPLAYS)
    v = np.asarray(values, dtype=np.float64)
    return np.abs(v) ** 0.25 if display == "quarter-root" else v


def level_set_segments(mesh: TriMesh, values: FloatArray, level: float) -> FloatArray:
    """Segments ``(s, 2, 3)`` of the level set ``values == level`` of the piecewise-linear field."""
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
    raise ArrayShapeError(f"field must have shape ({n},) or ({n}, 3|4) (one value or colour per vertex); got {a.shape}")


def _camera(mesh: TriMesh, camera: str | Mapping[str, Sequence[float]]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(position, focal point, view up) for a preset name or an explicit mapping."""
    V = np.asarray(mesh.vertices)
    lo, hi = V.min(axis=0), V.max(axis=0)
    centre = 0.5 * (lo + hi)
    radius = 0.5 * float(np.linalg.norm(hi - lo)) or 1.0
    if isinstance(camera, Mapping):
        try:
            pos = np.asarray(camera["position"], dtype=float)
            focal = np.asarray(camera.get("focal_point", centre), dtype=float)
            up = np.asarray(camera.get("view_up", (0, 1, 0)), dtype=float)
        except KeyError:
            raise OptionError("an explicit camera needs 'position' (and optionally 'focal_point', 'view_up')") from None
        return pos, focal, up
    check_choice("camera", camera, CAMERAS)
    if camera == "fitted":
        # look along the axis of least extent, so the silhouette is as large as possible
        X = V - V.mean(axis=0)
        _, _, axes = np.linalg.svd(X[:: max(1, len(X) // 20000)], full_matrices=False)
        direction, up = axes[2], axes[1]
        if direction @ np.array([0.2, 0.3, 1.0]) < 0:
            direction = -direction
    else:
        direction, up = (np.asarray(v, dtype=float) for v in _PRESETS[camera])
    # distance that fits a sphere of the bounding radius in a 30° view angle
    return centre + direction * radius / np.tan(np.radians(15.0)), centre, up


def _polydata(pv, mesh: TriMesh):  # noqa: ANN001, ANN202
    F = np.asarray(mesh.faces)
    cells = np.empty((F.shape[0], 4), dtype=np.int64)
    cells[:, 0] = 3
    cells[:, 1:] = F
    return pv.PolyData(np.asarray(mesh.vertices), cells.ravel())


def render(
    mesh: TriMesh,
    field: FloatArray | None = None,
    *,
    path: str | os.PathLike[str] | None = None,
    size: tuple[int, int] = (1024, 1024),
    camera: str | Mapping[str, Sequence[float]] = "fitted",
    colormap: str | None = None,
    clim: tuple[float, float] | None = None,
    display: str = "linear",
    shading: str = "smooth",
    wireframe: bool = False,
    levels: Sequence[float] = (),
    nodal: bool = False,
    colorbar: bool = True,
    title: str | None = None,
    background: str = "white",
    line_color: str = "black",
) -> np.ndarray:
    """Render a mesh, optionally with a field, off-screen; return the image (and save a PNG).

    Parameters
    ----------
    mesh : TriMesh
    field : (n,) or (n, 3|4) ndarray, optional
        Scalar values (drawn with a colormap and a colour bar) or colours in
        [0, 1]; by default the mesh's own colours, if any.
    path : path, optional
        Write the image as PNG here (atomically).
    size : (width, height)
    camera : str or mapping
        A preset (``"fitted"``: along the axis of least extent; ``"front"``
        looks down −z with +y up; ``"back"``, ``"left"``, ``"right"``,
        ``"top"``, ``"bottom"``), or ``{"position", "focal_point", "view_up"}``.
    colormap : str, optional
        A matplotlib colormap name; default diverging ``"RdBu_r"`` centred at
        zero for a field with both signs, ``"viridis"`` otherwise.
    clim : (low, high), optional
        Colour limits; default symmetric ``±max|u|`` for signed fields.
    display : {"linear", "quarter-root"}
        ``"quarter-root"`` draws ``|u|^(1/4)`` (see :func:`display_transform`).
    shading : {"smooth", "flat"}
    wireframe : bool
        Draw the edges on top.
    levels : sequence of float
        Draw these level sets of the (untransformed) field as curves.
    nodal : bool
        Draw the nodal set (the zero level) as a curve.

    Returns
    -------
    (height, width, 3) ndarray of uint8

    Examples
    --------
    >>> from spmorph import shapes
    >>> sphere = shapes.icosphere(3)
    >>> image = render(sphere, sphere.vertices[:, 0], size=(200, 160), camera="front", nodal=True)
    >>> image.shape
    (160, 200, 3)
    """
    check_choice("shading", shading, ("smooth", "flat"))
    values, is_colour = _field(mesh, field)
    pv = _pyvista()
    width, height = (int(s) for s in size)
    if not (16 <= width <= 8192 and 16 <= height <= 8192):
        raise OptionError(f"size must be between 16 and 8192 pixels a side; got {size}")
    plotter = pv.Plotter(off_screen=True, window_size=(width, height))
    try:
        plotter.set_background(background)
        poly = _polydata(pv, mesh)
        options = {"smooth_shading": shading == "smooth", "show_edges": wireframe, "edge_color": "#404040",
                   "lighting": True, "specular": 0.1}
        if values is None:
            plotter.add_mesh(poly, color="#d9d4c7", **options)
        elif is_colour:
            poly.point_data["rgb"] = np.clip(np.round(values * 255), 0, 255).astype(np.uint8)
            plotter.add_mesh(poly, scalars="rgb", rgb=True, **options)
        else:
            shown = display_transform(values, display)
            signed = display == "linear" and shown.min() < 0 < shown.max()
            cmap = colormap or ("RdBu_r" if signed else "viridis")
            if clim is None:
                top = float(np.max(np.abs(shown))) or 1.0
                clim = (-top, top) if signed else (float(shown.min()), float(shown.max()) or 1.0)
                if clim[0] == clim[1]:
                    clim = (clim[0] - 0.5, clim[1] + 0.5)
            poly.point_data["field"] = shown
            bar = {"title": "", "n_labels": 5, "fmt": "%.3g", "color": "black", "vertical": True,
                   "position_x": 0.82, "position_y": 0.1, "height": 0.8, "width": 0.05} if colorbar else None
            surface = plotter.add_mesh(poly, scalars="field", cmap=cmap, clim=clim, show_scalar_bar=colorbar,
                                       scalar_bar_args=bar, **options)
            # push the surface back in depth so curves lying on it are not half hidden
            surface.mapper.SetResolveCoincidentTopologyToPolygonOffset()
            surface.mapper.SetRelativeCoincidentTopologyPolygonOffsetParameters(2.0, 4.0)
            curves = [level_set_segments(mesh, values, c) for c in (*levels, *([0.0] if nodal else []))]
            segments = np.concatenate([c for c in curves if c.size] or [np.zeros((0, 2, 3))])
            if segments.size:
                pts = segments.reshape(-1, 3)
                lines = np.column_stack([np.full(len(segments), 2), np.arange(0, len(pts), 2), np.arange(1, len(pts), 2)])
                plotter.add_mesh(pv.PolyData(pts, lines=lines.ravel()), color=line_color,
                                 line_width=max(2.0, width / 400), render_lines_as_tubes=False)
        if title:
            plotter.add_text(title, position="upper_left", font_size=max(8, width // 64), color="black")
        pos, focal, up = _camera(mesh, camera)
        plotter.camera_position = [tuple(pos), tuple(focal), tuple(up)]
        plotter.camera.view_angle = 30.0
        image = np.asarray(plotter.screenshot(return_img=True))[:, :, :3].copy()
    finally:
        plotter.close()
    if path is not None:
        save_png(path, image)
    return image


def save_png(path: str | os.PathLike[str], image: np.ndarray) -> Path:
    """Write an ``(h, w, 3|4)`` uint8 image as PNG, atomically."""
    from PIL import Image

    path = Path(path)
    with atomic_output(path, overwrite=True) as tmp:
        Image.fromarray(np.asarray(image, dtype=np.uint8)).save(tmp, format="PNG")
    return path


def _title_font(ImageFont, size: int):  # noqa: ANN001, ANN202
    """DejaVu Sans from matplotlib's data (it has Greek: φ, λ), else Pillow's default font."""
    try:
        from matplotlib import font_manager

        return ImageFont.truetype(font_manager.findfont("DejaVu Sans", fallback_to_default=True), size)
    except (ImportError, OSError, ValueError):
        return ImageFont.load_default(size=size)


def grid(
    meshes: TriMesh | Sequence[TriMesh],
    fields: Sequence[Sequence[FloatArray | None]],
    *,
    row_titles: Sequence[str] | None = None,
    col_titles: Sequence[str] | None = None,
    cell_size: tuple[int, int] = (320, 320),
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
    render_options
        Passed to :func:`render` for every cell (``camera``, ``display``,
        ``nodal``, ...); colour bars are off unless ``colorbar=True``.

    Examples
    --------
    >>> from spmorph import shapes
    >>> s = shapes.icosphere(2)
    >>> img = grid(s, [[s.vertices[:, 0], s.vertices[:, 1]]], col_titles=["x", "y"], cell_size=(96, 96))
    >>> img.shape[1] >= 2 * 96
    True
    """
    from PIL import Image, ImageDraw, ImageFont

    rows = [list(r) for r in fields]
    if not rows or not all(rows):
        raise ArrayShapeError("fields must be a non-empty list of non-empty rows")
    mesh_list = [meshes] * len(rows) if isinstance(meshes, TriMesh) else list(meshes)
    if len(mesh_list) != len(rows):
        raise ArrayShapeError(f"{len(rows)} rows of fields but {len(mesh_list)} meshes")
    n_cols = max(len(r) for r in rows)
    w, h = (int(s) for s in cell_size)
    pad_left = 0 if not row_titles else max(60, w // 3)
    pad_top = 0 if not col_titles else max(24, h // 8)
    canvas = Image.new("RGB", (pad_left + n_cols * w, pad_top + len(rows) * h), "white")
    draw = ImageDraw.Draw(canvas)
    font = _title_font(ImageFont, max(12, min(w, h) // 14))
    render_options.setdefault("colorbar", False)
    for r, (mesh, row) in enumerate(zip(mesh_list, rows, strict=True)):
        for c, field in enumerate(row):
            if field is None:
                continue
            cell = render(mesh, field, size=(w, h), **render_options)  # type: ignore[arg-type]
            canvas.paste(Image.fromarray(cell), (pad_left + c * w, pad_top + r * h))
        if row_titles:
            draw.text((6, pad_top + r * h + h // 2), str(row_titles[r]), fill="black", font=font, anchor="lm")
    if col_titles:
        for c, t in enumerate(col_titles):
            draw.text((pad_left + c * w + w // 2, pad_top // 2), str(t), fill="black", font=font, anchor="mm")
    image = np.asarray(canvas)
    if path is not None:
        save_png(path, image)
    return image

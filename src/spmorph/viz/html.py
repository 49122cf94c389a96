"""Interactive HTML viewers: one self-contained page with a small WebGL viewer.

The page needs no network, no server and no third-party JavaScript: the mesh
and its fields are embedded as base64 binary arrays, and the viewer
(``_viewer.js`` beside this module, written for spmorph) draws them with
WebGL, per-vertex colours and Lambert lighting.  Open the file in any
current browser, also offline.
"""

from __future__ import annotations

import base64
import html
import json
import logging
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, Literal, get_args

import numpy as np
import numpy.typing as npt

from .._files import atomic_output
from ..errors import ArrayShapeError, MeshError, OptionError, check_choice, check_integer, describe_indices
from ..geometry import TriMesh

__all__ = ["viewer_html", "write_viewer", "write_page", "PAGE_HEAD", "COLORMAPS", "ViewerColormap"]

logger = logging.getLogger(__name__)

ViewerColormap = Literal["auto", "sequential", "diverging"]
#: colormap choices: ``"auto"`` picks ``"diverging"`` (centred at zero) for a
#: field with both signs and ``"sequential"`` otherwise
COLORMAPS: tuple[str, ...] = get_args(ViewerColormap)

#: control points (position, RGB in [0, 1]) of the two colour ramps, linearly
#: interpolated into 256-entry tables: a dark-violet to yellow ramp of
#: increasing lightness, and blue - near-white - red
_RAMPS: dict[str, tuple[tuple[float, tuple[float, float, float]], ...]] = {
    "sequential": (
        (0.00, (0.16, 0.05, 0.33)),
        (0.25, (0.22, 0.32, 0.55)),
        (0.50, (0.13, 0.57, 0.55)),
        (0.75, (0.37, 0.79, 0.38)),
        (1.00, (0.99, 0.91, 0.15)),
    ),
    "diverging": (
        (0.00, (0.19, 0.25, 0.70)),
        (0.25, (0.52, 0.66, 0.96)),
        (0.50, (0.95, 0.95, 0.95)),
        (0.75, (0.96, 0.60, 0.48)),
        (1.00, (0.70, 0.05, 0.15)),
    ),
}

_BACKGROUND = (246, 246, 246)  # RGB of the canvas background
_QUANT = 65535  # scalar fields travel as uint16 levels 0.._QUANT of their colour range


def _lut(name: str) -> npt.NDArray[np.uint8]:
    """(256, 3) uint8 colour table of ramp ``name``."""
    pos = np.array([p for p, _ in _RAMPS[name]])
    rgb = np.array([c for _, c in _RAMPS[name]])
    t = np.linspace(0.0, 1.0, 256)
    table = np.stack([np.interp(t, pos, rgb[:, k]) for k in range(3)], axis=1)
    return np.round(table * 255).astype(np.uint8)


def _b64(a: np.ndarray, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode("ascii")


def _label(x: float) -> str:
    return f"{x:.4g}"


@lru_cache(maxsize=1)
def _viewer_js() -> str:
    js = resources.files(__package__).joinpath("_viewer.js").read_text(encoding="utf-8")
    if "</script" in js.lower():  # pragma: no cover - guards edits of the asset
        raise RuntimeError("_viewer.js must not contain '</script'")
    return js


def _scalar_field(name: str, a: np.ndarray, colormap: str) -> dict[str, Any]:
    f = a.astype(np.float64)
    bad = np.flatnonzero(~np.isfinite(f))
    if bad.size:
        raise ArrayShapeError(
            f"field {name!r}: {describe_indices(bad)} vertices have NaN or infinite values;"
            " the viewer draws finite values only (replace or mask them first)",
            vertices=bad,
        )
    lo, hi = (float(f.min()), float(f.max())) if f.size else (0.0, 0.0)
    cmap = colormap if colormap != "auto" else ("diverging" if lo < 0.0 < hi else "sequential")
    if cmap == "diverging":
        a_max = max(abs(lo), abs(hi))
        lo, hi = -a_max, a_max
        labels = [_label(lo), "0", _label(hi)]
    else:
        labels = [_label(lo), "", _label(hi)]
    span = hi - lo
    t = (f - lo) / span if span > 0 else np.full_like(f, 0.5)
    q = np.round(np.clip(t, 0.0, 1.0) * _QUANT).astype("<u2")
    return {
        "name": name,
        "kind": "scalar",
        "colormap": cmap,
        "min": lo,
        "max": hi,
        "labels": labels,
        "data": _b64(q, "<u2"),
    }


def _color_field(name: str, a: np.ndarray) -> dict[str, Any]:
    if np.issubdtype(a.dtype, np.integer):
        if a.size and (a.min() < 0 or a.max() > 255):
            raise ArrayShapeError(f"field {name!r}: integer colours must lie in 0..255")
        c = a.astype(np.float64) / 255.0
    else:
        c = a.astype(np.float64)
    bad = np.flatnonzero(~(np.isfinite(c) & (c >= 0.0) & (c <= 1.0)).all(axis=1))
    if bad.size:
        raise ArrayShapeError(
            f"field {name!r}: colours must be finite and lie in [0, 1]; {describe_indices(bad)} vertices do "
            "not",
            vertices=bad,
        )
    rgb = np.round(c[:, :3] * 255).astype(np.uint8)
    return {"name": name, "kind": "color", "data": _b64(rgb, "u1")}


def _field(name: object, values: object, n: int, colormap: str) -> dict[str, Any]:
    if not isinstance(name, str) or not name:
        raise OptionError(f"field names must be non-empty strings; got {name!r}")
    a = np.asarray(values)
    if not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)):
        raise ArrayShapeError(f"field {name!r} must be numeric; got dtype {a.dtype}")
    if a.ndim == 1 and a.shape[0] == n:
        return _scalar_field(name, a, colormap)
    if a.ndim == 2 and a.shape[0] == n and a.shape[1] in (3, 4):
        return _color_field(name, a)
    raise ArrayShapeError(
        f"field {name!r} must have shape ({n},) (a scalar per vertex) or ({n}, 3) / ({n}, 4)"
        f" (colours per vertex); got {a.shape}"
        + (" (transposed?)" if a.ndim == 2 and a.shape[1] == n else "")
    )


def viewer_html(
    mesh: TriMesh,
    fields: Mapping[str, npt.ArrayLike],
    *,
    title: str = "spmorph",
    caption: str = "",
    colormap: ViewerColormap = "auto",
    max_faces: int | None = None,
) -> str:
    """A self-contained HTML page showing ``mesh`` and its fields in 3-D.

    The page embeds the mesh, the fields and a small WebGL viewer; it loads
    nothing from the network.  Drag to rotate, scroll to zoom, double-click
    to reset the view, and pick a field in the drop-down list.

    Parameters
    ----------
    mesh : TriMesh
        The surface, with at least one face.
    fields : mapping of str to array_like
        Field name to values, shown in this order (the first one initially):

        * ``(n,)`` float -- a scalar per vertex, drawn through a colour ramp
          with a colour bar labelled with its range;
        * ``(n, 3)`` or ``(n, 4)`` float in [0, 1] (or integers in 0..255) --
          a colour per vertex, drawn as is (alpha is ignored) without a
          colour bar.

        When empty, the page shows ``mesh.colors`` (as a field ``"colors"``)
        or, without them, a plain grey surface (as a field ``"surface"``).
    title : str, default "spmorph"
        Page title, shown above the view.
    caption : str, optional
        What the page shows and how to read it, under the title.
    colormap : {"auto", "sequential", "diverging"}, default "auto"
        Colour ramp of the scalar fields.  ``"diverging"`` (blue, near-white,
        red) is centred at zero, over ``[-a, a]`` with ``a`` the largest
        absolute value; ``"sequential"`` (dark violet to yellow) spans
        ``[min, max]``; ``"auto"`` uses ``"diverging"`` for a field with both
        signs and ``"sequential"`` otherwise.
    max_faces : int, optional
        Refuse meshes with more faces than this (to keep pages small);
        ``None`` (the default) accepts any size.

    Returns
    -------
    str
        The HTML document.

    Raises
    ------
    MeshError
        If ``mesh`` is not a :class:`TriMesh` or has no faces.
    ArrayShapeError
        If a field has the wrong shape or dtype (the message names it), a
        scalar field has NaN or infinite values (they are not drawn as a
        "missing" colour: mask or replace them first), or colours lie outside
        [0, 1].
    OptionError
        If ``colormap`` is unknown, a field name is not a non-empty string,
        ``fields`` is not a mapping, ``title`` is not a string, or the mesh
        has more than ``max_faces`` faces.

    Notes
    -----
    Positions travel as float32 (centred on the bounding box and scaled to a
    unit radius), faces as uint32, each scalar field as uint16 levels of its
    colour range (65,536 levels, far finer than the 256-entry colour table;
    the range itself is kept exactly for the labels) and each colour field as
    uint8 RGB, all little-endian and base64-encoded: about 16 bytes per face
    and 16 per vertex, plus 2.7 bytes per vertex for each scalar field (4 for
    a colour field), e.g. 5.1 MB for 100,000 faces, 50,000 vertices and 20
    scalar fields.  Vertex normals (area-weighted face normals) are computed
    in the browser; both sides of a face are lit, so open surfaces and
    inconsistent orientations look right.

    The page defines ``window.spmorphViewer`` with ``fields`` (the names),
    ``field`` (the current one), ``setField(name)``, ``ready`` (true after
    the first frame), ``frames`` (frames drawn), ``loadMs`` (milliseconds from
    navigation start to the first frame), ``background`` (canvas RGB) and
    ``error`` (a message when WebGL is unavailable, else null).

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> mesh = shapes.icosphere(2)
    >>> page = viewer_html(mesh, {"height": mesh.vertices[:, 2], "x": mesh.vertices[:, 0]})
    >>> page.startswith("<!DOCTYPE html>"), '<option value="height">' in page, "http" in page
    (True, True, False)
    """
    if not isinstance(mesh, TriMesh):
        raise MeshError(f"viewer_html needs a TriMesh; got {type(mesh).__name__}")
    if mesh.n_faces == 0:
        raise MeshError("the mesh has no faces to draw")
    if not isinstance(fields, Mapping):
        raise OptionError(
            f"fields must be a mapping of names to per-vertex arrays, e.g. {{'height': z}}; got "
            f"{type(fields).__name__}"
        )
    if not isinstance(title, str):
        raise OptionError(f"title must be a string; got {type(title).__name__}")
    if not isinstance(caption, str):
        raise OptionError(f"caption must be a string; got {type(caption).__name__}")
    check_choice("colormap", colormap, COLORMAPS)
    if max_faces is not None:
        max_faces = check_integer("max_faces", max_faces, minimum=1)
        if mesh.n_faces > max_faces:
            raise OptionError(
                f"the mesh has {mesh.n_faces} faces, more than max_faces={max_faces}; "
                "decimate it first or raise max_faces"
            )

    n = mesh.n_vertices
    if fields:
        items = [_field(k, v, n, colormap) for k, v in fields.items()]
    elif mesh.colors is not None:
        items = [_field("colors", mesh.colors, n, colormap)]
    else:
        items = [_field("surface", np.full((n, 3), 0.8), n, colormap)]

    V = mesh.vertices
    lo, hi = V.min(axis=0), V.max(axis=0)
    centre = (lo + hi) / 2.0
    radius = float(np.sqrt(((V - centre) ** 2).sum(axis=1).max()))
    P = (V - centre) / (radius if radius > 0 else 1.0)

    used = sorted({f["colormap"] for f in items if f["kind"] == "scalar"})
    data = {
        "title": title,
        "nVertices": n,
        "nFaces": mesh.n_faces,
        "positions": _b64(P, "<f4"),
        "faces": _b64(mesh.faces, "<u4"),
        "levels": _QUANT,
        "background": list(_BACKGROUND),
        "colormaps": {name: _b64(_lut(name), "u1") for name in used},
        "fields": items,
    }
    # JSON inside <script>: escape what could end the element or start a comment
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False)
    payload = payload.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    options = "".join(
        f'<option value="{html.escape(f["name"], quote=True)}">{html.escape(f["name"])}</option>'
        for f in items
    )
    page = _TEMPLATE.format(
        title=html.escape(title),
        caption=(f'<p id="caption">{html.escape(caption)}</p>' if caption else ""),
        options=options,
        info=f"{n:,} vertices, {mesh.n_faces:,} faces",
        background="rgb({},{},{})".format(*_BACKGROUND),
        payload=payload,
        script=_viewer_js(),
    )
    logger.debug("viewer page: %d fields, %d faces, %d bytes", len(items), mesh.n_faces, len(page))
    return page


def write_viewer(path: str | Path, mesh: TriMesh, fields: Mapping[str, npt.ArrayLike], **kw: Any) -> Path:
    """Write :func:`viewer_html` of ``mesh`` and ``fields`` to ``path`` (UTF-8, atomically).

    Parameters
    ----------
    path : str or Path
        The ``.html`` file; replaced if it exists.  Its directory must exist.
    mesh, fields
        As for :func:`viewer_html`.
    **kw
        ``title``, ``caption``, ``colormap`` and ``max_faces``, as for :func:`viewer_html`.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> from spmorph.geometry import shapes
    >>> mesh = shapes.grid(8, 8)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     out = write_viewer(Path(tmp) / "grid.html", mesh, {"x": mesh.vertices[:, 0]})
    ...     out.name, out.stat().st_size > 1000
    ('grid.html', True)
    """
    return write_page(path, viewer_html(mesh, fields, **kw))


def write_page(path: str | Path, page: str) -> Path:
    """Write an HTML page as UTF-8, atomically (a reader never sees half a page); return its path.

    Parameters
    ----------
    path : str or path-like
    page : str
        The whole document.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    with atomic_output(path, overwrite=True) as tmp:
        tmp.write_text(page, encoding="utf-8")
    return path


#: the start of every page spmorph writes, up to its style sheet (``{title}`` filled in, braces doubled)
PAGE_HEAD = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="spmorph">
<title>{title}</title>
"""

_TEMPLATE = PAGE_HEAD + """<style>
html, body {{ margin: 0; height: 100%; font: 14px system-ui, sans-serif; color: #222;
  background: {background}; }}
body {{ display: flex; flex-direction: column; }}
#bar {{ display: flex; flex-wrap: wrap; align-items: center; gap: 6px 16px; padding: 8px 12px;
  background: #fff; border-bottom: 1px solid #ddd; }}
#title {{ font-size: 16px; margin: 0; font-weight: 600; }}
#field-name {{ font-weight: 600; }}
#colorbar {{ display: flex; flex-direction: column; width: 220px; }}
#colorbar[hidden] {{ display: flex; visibility: hidden; }}
#cb {{ width: 100%; height: 14px; border: 1px solid #999; box-sizing: border-box; }}
#cb-labels {{ display: flex; justify-content: space-between; font-size: 12px;
  font-variant-numeric: tabular-nums; }}
#info {{ color: #666; font-size: 12px; margin-left: auto; }}
#view {{ flex: 1 1 0; width: 100%; min-height: 0; display: block; touch-action: none; cursor: grab; }}
#message {{ padding: 16px; color: #a00; }}
#caption {{ margin: 0; padding: 4px 12px 6px; background: #fff; border-bottom: 1px solid #ddd;
  font-size: 13px; }}
</style>
</head>
<body>
<div id="bar">
<h1 id="title">{title}</h1>
<label>field <select id="field">{options}</select></label>
<span id="field-name"></span>
<div id="colorbar" hidden><canvas id="cb" width="256" height="1"></canvas>
<div id="cb-labels"><span id="cb-min"></span><span id="cb-mid"></span><span id="cb-max"></span></div></div>
<span id="info">{info} &middot; drag to rotate, scroll to zoom, double-click to reset</span>
</div>
{caption}
<div id="message" hidden></div>
<canvas id="view"></canvas>
<script type="application/json" id="spmorph-data">{payload}</script>
<script>
{script}
</script>
</body>
</html>
"""

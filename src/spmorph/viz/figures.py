"""Draw the figure specifications that studies return (:mod:`spmorph.studies.results`).

:func:`draw` writes ``<name>.png`` (or ``<name>.html`` for a viewer) into a
folder and returns the path, so a study's figures need no code of their own.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import OptionError
from ..studies.results import BarFigure, ContourFigure, FigureSpec, LineFigure, MeshFigure, ViewerSpec
from .html import write_viewer
from .plots import _figure, _finish, error_contour, error_plot
from .render import grid

__all__ = ["draw"]


def _line(spec: LineFigure, path: Path) -> None:
    if spec.logx and spec.logy and spec.reference_slopes:
        error_plot([s.x for s in spec.series], [s.y for s in spec.series], labels=[s.label for s in spec.series],
                   xlabel=spec.xlabel, ylabel=spec.ylabel, reference_slopes=spec.reference_slopes,
                   title=spec.title, path=path)
        return
    fig = _figure((6.0, 4.2), 150)
    ax = fig.add_subplot()
    for s in spec.series:
        ax.plot(s.x, s.y, marker=s.marker, markersize=4, linestyle=s.linestyle, drawstyle=s.drawstyle,
                linewidth=1.2, label=s.label, **({"color": s.color} if s.color else {}))
    ax.set_xscale("log" if spec.logx else "linear")
    ax.set_yscale("log" if spec.logy else "linear")
    ax.set_xlabel(spec.xlabel)
    ax.set_ylabel(spec.ylabel)
    ax.grid(True, which="major", alpha=0.3)
    if any(s.label for s in spec.series):
        ax.legend(fontsize="small", handlelength=3.5)  # long enough to tell the dash patterns apart
    _finish(fig, ax, spec.title, path)


def _bars(spec: BarFigure, path: Path) -> None:
    fig = _figure((max(5.0, 0.9 * len(spec.categories) * max(1, len(spec.groups)) ** 0.5 + 2), 4.2), 150)
    ax = fig.add_subplot()
    x = np.arange(len(spec.categories))
    width = 0.8 / max(1, len(spec.groups))
    for j, (label, values) in enumerate(spec.groups.items()):
        ax.bar(x + (j - (len(spec.groups) - 1) / 2) * width, np.asarray(values, dtype=float), width, label=label)
    ax.set_xticks(x, list(spec.categories), rotation=20 if len(spec.categories) > 4 else 0)
    ax.set_ylabel(spec.ylabel)
    if spec.logy:
        ax.set_yscale("log")
    ax.grid(True, axis="y", alpha=0.3)
    if len(spec.groups) > 1:
        ax.legend(fontsize="small")
    _finish(fig, ax, spec.title, path)


def draw(spec: FigureSpec, folder: str | Path) -> Path:
    """Draw one figure specification into ``folder``; return the file written.

    Examples
    --------
    >>> import tempfile
    >>> from spmorph.studies import LineFigure, Series
    >>> spec = LineFigure("line", "t", "x", "y", (Series("a", [1, 2], [3, 4]),))
    >>> draw(spec, tempfile.mkdtemp()).name
    'line.png'
    """
    folder = Path(folder)
    if isinstance(spec, ViewerSpec):
        return write_viewer(folder / f"{spec.name}.html", spec.mesh, spec.fields, title=spec.title)
    path = folder / f"{spec.name}.png"
    if isinstance(spec, LineFigure):
        _line(spec, path)
    elif isinstance(spec, BarFigure):
        _bars(spec, path)
    elif isinstance(spec, ContourFigure):
        error_contour(spec.z, x=spec.x, y=spec.y, levels=spec.levels, xlabel=spec.xlabel, ylabel=spec.ylabel,
                      colorbar_label=spec.colorbar_label, yscale=spec.yscale, scale=spec.scale,  # type: ignore[arg-type]
                      title=spec.title, path=path)
    elif isinstance(spec, MeshFigure):
        meshes = spec.meshes[0] if len(spec.meshes) == 1 else list(spec.meshes)
        grid(meshes, [list(r) for r in spec.fields], row_titles=spec.row_titles, col_titles=spec.col_titles,
             cell_size=spec.cell_size, path=path, **dict(spec.render_options))
    else:
        raise OptionError(f"cannot draw {type(spec).__name__}; expected one of the spmorph.studies figure specs")
    return path

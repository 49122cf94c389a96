"""Draw the figure specifications that studies return (:mod:`spmorph.studies.results`).

:func:`draw` writes ``<name>.png`` (or ``<name>.html`` for a viewer) into a
folder and returns the path, so a study's figures need no code of their own;
:func:`draw_figures` draws a study's list and reports progress.

Every picture carries its title above and its caption below, so a PNG read
on its own says what it shows.  Curves get a colour, a line style and a
marker each from a colour-blind-safe palette (Okabe & Ito), so no two
labels look alike in colour or in grey; series that share a label share a
style and one legend entry; ``Series.panel`` draws small multiples that
share their axes.  Log axes get ticks that do not collide, index axes
integer ticks.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import OptionError
from ..studies.results import (
    BarFigure,
    ContourFigure,
    FigureSpec,
    LineFigure,
    MeshFigure,
    Series,
    ViewerSpec,
    line_panels,
)
from . import _canvas
from .html import write_viewer
from .plots import _figure, error_contour, reference_lines, slope_label
from .render import grid, save_png

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.axis import Axis
    from matplotlib.figure import Figure

__all__ = ["draw", "draw_figures", "plot_figure", "PALETTE", "series_styles"]

#: Okabe & Ito's colour-blind-safe colours (yellow replaced by olive, which reads on white)
PALETTE: tuple[str, ...] = (
    "#0072B2",
    "#D55E00",
    "#009E73",
    "#CC79A7",
    "#E69F00",
    "#56B4E9",
    "#000000",
    "#999933",
)
_LINESTYLES: tuple[object, ...] = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)), (0, (1, 1)),
                                   (0, (8, 2, 2, 2)))
_MARKERS: tuple[str, ...] = ("o", "s", "^", "D", "v", "P", "X", "*")
_DPI = 150


def series_styles(labels: Sequence[str]) -> dict[str, tuple[str, object, str]]:
    """``label -> (colour, line style, marker)``: the i-th label gets the i-th of each (8 distinct).

    Parameters
    ----------
    labels : sequence of str
        Series labels (repeats share a style).

    Returns
    -------
    dict
        Label to ``(colour, line style, marker)``.
    """
    n = len(PALETTE)
    out: dict[str, tuple[str, object, str]] = {}
    for i, label in enumerate(dict.fromkeys(labels)):
        # past eight labels, shift the line style against the colour so pairs stay distinct
        out[label] = (
            PALETTE[i % n],
            _LINESTYLES[(i + i // n) % len(_LINESTYLES)],
            _MARKERS[(i + 2 * (i // n)) % n],
        )
    return out


def _points(pt: float) -> int:
    return int(round(pt * _DPI / 72))


def _plain(value: float, _pos: object = None) -> str:
    if value == 0:
        return "0"
    if 1e-3 <= abs(value) < 1e4:
        return f"{value:g}"
    exponent = int(math.floor(math.log10(abs(value))))
    mantissa = value / 10**exponent
    mantissa_text = "" if abs(mantissa - 1) < 1e-9 else rf"{mantissa:g}\times"
    return rf"${mantissa_text}10^{{{exponent}}}$"


def _log_axis(axis: Axis, lo: float, hi: float) -> None:
    """Ticks for a log axis over ``[lo, hi]`` whose labels do not collide.

    Over a decade and a half or more: the powers of ten (at most about
    eight).  Over less: a few round values (1, 2, 5 × 10^k, finer if need
    be) written out plainly, instead of matplotlib's crowded minor labels.
    """
    from matplotlib.ticker import (
        FixedLocator,
        FuncFormatter,
        LogFormatterSciNotation,
        LogLocator,
        NullFormatter,
    )

    if not (lo > 0 and hi > lo):
        return
    if math.log10(hi / lo) >= 1.5:
        axis.set_major_locator(LogLocator(base=10, numticks=8))
        axis.set_major_formatter(LogFormatterSciNotation(labelOnlyBase=True))
        axis.set_minor_locator(LogLocator(base=10, subs=tuple(range(2, 10)), numticks=12))
        axis.set_minor_formatter(NullFormatter())
        return
    ticks: list[float] = []
    for mantissas in ((1, 2, 5), (1, 1.5, 2, 3, 5, 7), (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 7, 8, 9)):
        ticks = [m * 10.0**k for k in range(math.floor(math.log10(lo)) - 1, math.ceil(math.log10(hi)) + 1)
                 for m in mantissas if lo <= m * 10.0**k <= hi]
        if len(ticks) >= 3:
            break
    if len(ticks) > 6:
        ticks = ticks[:: math.ceil(len(ticks) / 6)]
    axis.set_major_locator(FixedLocator(ticks))
    axis.set_major_formatter(FuncFormatter(_plain))
    axis.set_minor_formatter(NullFormatter())


def _save(fig: Figure, path: Path, title: str, caption: str) -> None:
    """Write the figure as PNG (atomically) with its title above and its caption below, wrapped to its width.

    Both are drawn in the figure's own font (DejaVu Sans) outside the
    figure, so that a long title wraps instead of running off the edge and
    no legend or panel title collides with it.
    """
    from PIL import Image

    fig.canvas.draw()
    image = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[:, :, :3])  # type: ignore[attr-defined]
    head = _canvas.text_block(title, _points(12), image.width, pad=8) if title else None
    foot = _canvas.text_block(caption, _points(8.5), image.width, align="left", pad=10) if caption else None
    save_png(path, np.asarray(_canvas.stack([head, image, foot])))


def _integral(series: Sequence[Series]) -> bool:
    values = np.concatenate([s.x for s in series]) if series else np.zeros(0)
    return (
        bool(values.size)
        and bool(np.all(np.isfinite(values)))
        and bool(np.allclose(values, np.round(values)))
    )


def _legend(fig: Figure, ax: Axes, handles: dict[str, Any], panels: int) -> None:
    if not handles:
        return
    if panels > 1:
        fig.legend(list(handles.values()), list(handles), loc="outside upper center",
                   ncols=min(4, len(handles)), fontsize="small")
    elif len(handles) <= 4:
        ax.legend(list(handles.values()), list(handles), fontsize="small")
    else:
        fig.legend(list(handles.values()), list(handles), loc="outside right upper", fontsize="small")


def _line(spec: LineFigure) -> Figure:
    panels = line_panels(spec)
    n = len(panels)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    size = (6.4, 4.2) if n == 1 else (min(13.0, 4.1 * cols), 3.2 * rows + 0.9)
    fig = _figure(size, _DPI)
    axes = fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False).ravel()
    styles = series_styles([s.label for s in spec.series])
    handles: dict[str, object] = {}
    for ax, (panel, series) in zip(axes, panels, strict=False):
        for s in series:
            colour, linestyle, marker = styles[s.label]
            (line,) = ax.plot(
                s.x,
                s.y,
                color=s.color or colour,
                linestyle=linestyle if s.linestyle is None else s.linestyle,
                marker=marker if s.marker is None else s.marker,
                markersize=4,
                linewidth=1.3,
                drawstyle=s.drawstyle,
                label=s.label or "_nolegend_",
            )
            if s.label and s.label not in handles:
                handles[s.label] = line
            for x, y, text in zip(s.x, s.y, s.point_labels, strict=False):
                ax.annotate(
                    text, (x, y), xytext=(3, 3), textcoords="offset points", fontsize=6.5, color="0.25"
                )
        if spec.reference_slopes and spec.logx and spec.logy:
            names = spec.reference_labels or tuple(slope_label(p) for p in spec.reference_slopes)
            reference_lines(ax, [s.x for s in series], [s.y for s in series], spec.reference_slopes, names)
            for line in ax.lines:
                if line.get_gid() == "reference-slope" and line.get_label() not in handles:
                    handles[line.get_label()] = line
        ax.set_xscale("log" if spec.logx else "linear")
        ax.set_yscale("log" if spec.logy else "linear")
        if panel:
            ax.set_title(panel, fontsize="medium")
        ax.grid(True, which="major", alpha=0.3)
        if spec.aspect == "equal":
            ax.set_aspect("equal", adjustable="datalim")
    for ax in axes[n:]:
        ax.set_visible(False)
    shown = axes[:n]
    for i, ax in enumerate(shown):
        if i + cols >= n:  # nothing drawn below it: it shows the shared x ticks itself
            ax.xaxis.set_tick_params(labelbottom=True)
    for ax in shown:
        if spec.logx:
            _log_axis(ax.xaxis, *ax.get_xlim())
        elif _integral(spec.series):
            from matplotlib.ticker import MaxNLocator

            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        if spec.logy:
            _log_axis(ax.yaxis, *ax.get_ylim())
    if n == 1:
        shown[0].set_xlabel(spec.xlabel)
        shown[0].set_ylabel(spec.ylabel)
    else:
        fig.supxlabel(spec.xlabel, fontsize="medium")
        fig.supylabel(spec.ylabel, fontsize="medium")
    _legend(fig, shown[0], handles, n)
    return fig


def _bars(spec: BarFigure) -> Figure:
    fig = _figure((max(5.0, 0.9 * len(spec.categories) * max(1, len(spec.groups)) ** 0.5 + 2), 4.2), _DPI)
    ax = fig.add_subplot()
    x = np.arange(len(spec.categories))
    width = 0.8 / max(1, len(spec.groups))
    for j, (label, values) in enumerate(spec.groups.items()):
        ax.bar(
            x + (j - (len(spec.groups) - 1) / 2) * width,
            np.asarray(values, dtype=float),
            width,
            label=label,
            color=PALETTE[j % len(PALETTE)],
        )
    ax.set_xticks(x, list(spec.categories), rotation=20 if len(spec.categories) > 4 else 0)
    ax.set_xlabel(spec.xlabel)
    ax.set_ylabel(spec.ylabel)
    if spec.logy:
        ax.set_yscale("log")
        _log_axis(ax.yaxis, *ax.get_ylim())
    ax.grid(True, axis="y", alpha=0.3)
    if len(spec.groups) > 1:
        _legend(fig, ax, {h.get_label(): h for h in ax.containers}, 1)  # type: ignore[misc]
    return fig


def _contour(spec: ContourFigure) -> Figure:
    return error_contour(
        spec.z,
        x=spec.x,
        y=spec.y,
        levels=spec.levels,
        xlabel=spec.xlabel,
        ylabel=spec.ylabel,
        colorbar_label=spec.colorbar_label,
        yscale=spec.yscale,  # type: ignore[arg-type]
        scale=spec.scale,  # type: ignore[arg-type]
        dpi=_DPI,
    )


def plot_figure(spec: LineFigure | BarFigure | ContourFigure) -> Figure:
    """The matplotlib figure of a plot specification, without its title and caption (:func:`draw` adds them).

    Parameters
    ----------
    spec : LineFigure, BarFigure or ContourFigure

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from spmorph.studies import LineFigure, Series
    >>> fig = plot_figure(LineFigure("f", "t", "x", "y",
    ...                              (Series("a", [1, 2], [3, 4]), Series("b", [1, 2], [4, 3]))))
    >>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    ['a', 'b']
    """
    if isinstance(spec, LineFigure):
        return _line(spec)
    if isinstance(spec, BarFigure):
        return _bars(spec)
    if isinstance(spec, ContourFigure):
        return _contour(spec)
    raise OptionError(f"plot_figure draws line, bar and contour specs; got {type(spec).__name__}")


def _mesh(spec: MeshFigure, path: Path) -> None:
    meshes = spec.meshes[0] if len(spec.meshes) == 1 else list(spec.meshes)
    options = {k: v for k, v in spec.render_options.items() if k != "colorbar"}  # the spec's colorbar decides
    grid(
        meshes,
        [list(r) for r in spec.fields],
        row_titles=spec.row_titles,
        col_titles=spec.col_titles,
        cell_titles=spec.cell_titles,
        title=spec.title,
        caption=spec.caption,
        colorbar=spec.colorbar,
        colorbar_label=spec.colorbar_label,
        normalize=spec.normalize,
        cell_size=spec.cell_size,
        row_options=spec.row_options or None,
        column_options=spec.column_options or None,
        path=path,
        **options,
    )


def draw(spec: FigureSpec, folder: str | Path) -> Path:
    """Draw one figure specification into ``folder``; return the file written.

    Parameters
    ----------
    spec : LineFigure, MeshFigure, ContourFigure, BarFigure or ViewerSpec
        The specification (title, caption and labels included).
    folder : str or path-like
        Where to write ``<spec.name>.png`` (``.html`` for a viewer).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    MissingDependencyError
        Without matplotlib (plots) or PyVista (mesh pictures).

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
        return write_viewer(folder / f"{spec.name}.html", spec.mesh, spec.fields, title=spec.title,
                            caption=spec.caption)
    path = folder / f"{spec.name}.png"
    if isinstance(spec, LineFigure | BarFigure | ContourFigure):
        _save(plot_figure(spec), path, spec.title, spec.caption)
    elif isinstance(spec, MeshFigure):
        _mesh(spec, path)
    else:
        raise OptionError(
            f"cannot draw {type(spec).__name__}; expected one of the spmorph.studies figure specs"
        )
    return path


def draw_figures(specs: Sequence[FigureSpec], folder: str | Path, *,
                 progress: Callable[[int, int, str], None] | None = None) -> list[Path]:
    """Draw every specification into ``folder`` in order; ``progress(done, total, file name)`` after each.

    Parameters
    ----------
    specs : sequence of figure specifications
    folder : str or path-like
    progress : callable, optional

    Returns
    -------
    list of pathlib.Path
        The files written, in order.
    """
    paths = []
    for i, spec in enumerate(specs, start=1):
        paths.append(draw(spec, folder))
        if progress is not None:
            progress(i, len(specs), paths[-1].name)
    return paths

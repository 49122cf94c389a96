"""Plots of spectra and of their errors (PNG), through matplotlib.

Every function builds its own :class:`matplotlib.figure.Figure` on an Agg
canvas and returns it: nothing goes through :mod:`matplotlib.pyplot`, no
backend is switched and no global figure manager holds the figure, so the
functions are safe in scripts, tests, notebooks and worker processes alike,
and the figure is freed like any other object.  With ``path=`` the figure
is also written as PNG, atomically (a reader never sees a half-written
file).  matplotlib is imported lazily, inside the functions; without it they
raise :class:`~spmorph.errors.MissingDependencyError` naming the ``viz``
extra.

Data are passed as numbers, never as ad-hoc dicts: a :class:`~spmorph.Spectrum`
or a 1-D array for one spectrum, a list of them (or a 2-D array, one per row)
for several.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Literal, cast

import numpy as np

from .._files import atomic_output
from .._optional import require
from .._typing import FloatArray
from ..errors import ArrayShapeError, OptionError, check_choice, check_number, describe_indices
from ..spectral.spectrum import NORMALIZATIONS, Normalization, Spectrum

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.colors import Colormap
    from matplotlib.figure import Figure

__all__ = [
    "spectrum_plot",
    "error_plot",
    "error_contour",
    "staircase_plot",
    "NORMALIZATIONS",
    "DEFAULT_ERROR_LEVELS",
    "reference_lines",
    "slope_label",
]


DEFAULT_ERROR_LEVELS: FloatArray = np.logspace(-4.0, 0.0, 9)
"""Fixed contour levels of :func:`error_contour`: ``1e-4, 10^-3.5, …, 1``, two per decade."""
DEFAULT_ERROR_LEVELS.flags.writeable = False

_YLABELS = {
    "none": r"eigenvalue $\lambda_i$",
    "mass": r"$\lambda_i \, \mathbf{1}^{\top} M \mathbf{1}$",
    "area": r"$\lambda_i \, \mathbf{1}^{\top} M \mathbf{1}$",
    "first": r"$\lambda_i / \lambda_1$",
}
_SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")
_REFERENCE_STYLES = (":", "-.", "--", (0, (6, 2, 1, 2, 1, 2)))


# -- validation -----------------------------------------------------------------
def _vector(name: str, values: object) -> FloatArray:
    """``values`` as a non-empty 1-D float64 array of finite numbers."""
    try:
        a = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ArrayShapeError(f"{name} must be a 1-D array of numbers; got {type(values).__name__}") from None
    if a.ndim != 1:
        raise ArrayShapeError(f"{name} must be 1-D; got shape {a.shape}")
    if a.size == 0:
        raise ArrayShapeError(f"{name} is empty")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise OptionError(f"{name} has NaN or infinite values at {describe_indices(bad)}")
    return a


def _items(name: str, obj: object) -> list[object]:
    """Split "one series or several" into a list: a Spectrum or 1-D array is one, a 2-D array one per row."""
    if isinstance(obj, Spectrum):
        return [obj]
    if isinstance(obj, np.ndarray):
        if obj.ndim == 1:
            return [obj]
        if obj.ndim == 2:
            if obj.shape[0] == 0:
                raise ArrayShapeError(f"{name} is empty")
            return list(obj)
        raise ArrayShapeError(
            f"{name} must be 1-D (one series) or 2-D (one series per row); got shape {obj.shape}"
        )
    if isinstance(obj, (str, bytes)) or not isinstance(obj, Iterable):
        raise ArrayShapeError(f"{name} must be an array or a sequence of arrays; got {type(obj).__name__}")
    items = list(obj)
    if not items:
        raise ArrayShapeError(f"{name} is empty")
    if all(not isinstance(x, Spectrum) and np.ndim(x) == 0 for x in items):
        return [np.asarray(items)]  # a plain list of numbers: one series
    return items


def _one_or_many(name: str, i: int, n: int) -> str:
    return f"{name}[{i}]" if n > 1 else name


def _eigenvalue_series(name: str, spectra: object,
                       normalization: Normalization) -> list[tuple[FloatArray, str]]:
    """(eigenvalues, default label) for each spectrum, normalized as asked."""
    check_choice("normalization", normalization, NORMALIZATIONS)
    items = _items(name, spectra)
    out: list[tuple[FloatArray, str]] = []
    for i, item in enumerate(items):
        where = _one_or_many(name, i, len(items))
        if isinstance(item, Spectrum):
            lam = item.normalized(normalization)
            label = f"{item.operator}, n = {item.n}" if item.operator else f"n = {item.n}"
            out.append((np.asarray(lam, dtype=np.float64), label))
            continue
        lam = _vector(where, item)
        if np.any(np.diff(lam) < 0):
            raise ArrayShapeError(f"{where} must be sorted ascending (as a Spectrum stores its eigenvalues)")
        if normalization in ("mass", "area"):
            raise OptionError(
                f"normalization={normalization!r} needs Spectrum objects with a mass matrix, but {where} is "
                "a plain array; scale it yourself, or pass normalization='none' or 'first'"
            )
        if normalization == "first":
            nz = lam[lam > 1e-8 * max(1.0, float(lam[-1]))]
            if nz.size == 0:
                raise OptionError(
                    f"{where} has no non-zero eigenvalue to normalize by (normalization='first')"
                )
            lam = lam / nz[0]
        out.append((lam, f"spectrum {i}"))
    return out


def _labels(name: str, labels: object, defaults: Sequence[str]) -> list[str]:
    if labels is None:
        return list(defaults)
    if isinstance(labels, str):
        labels = [labels]
    if not isinstance(labels, Iterable):
        raise OptionError(f"{name} must be a sequence of strings; got {type(labels).__name__}")
    out = [str(s) for s in labels]
    if len(out) != len(defaults):
        raise ArrayShapeError(
            f"{name} has {len(out)} entries for {len(defaults)} series; give one label per series"
        )
    return out


def _figsize(figsize: object) -> tuple[float, float]:
    try:
        w, h = cast("Sequence[object]", figsize)
    except (TypeError, ValueError):
        raise OptionError(f"figsize must be (width, height) in inches; got {figsize!r}") from None
    return (check_number("figsize width", w, minimum=0, strict=True),
            check_number("figsize height", h, minimum=0, strict=True))


def _positive(name: str, a: FloatArray, why: str) -> None:
    bad = np.flatnonzero(a <= 0)
    if bad.size:
        raise OptionError(f"{name} must be positive {why}; the values at {describe_indices(bad)} are <= 0")


def _increasing(name: str, a: FloatArray) -> None:
    if np.any(np.diff(a) <= 0):
        raise OptionError(f"{name} must be strictly increasing; got {a.tolist()}")


# -- matplotlib plumbing ----------------------------------------------------------
def _figure(figsize: object, dpi: object) -> Figure:
    """A new Figure on its own Agg canvas (no pyplot, no backend switch)."""
    size = _figsize(figsize)
    dpi = check_number("dpi", dpi, minimum=0, strict=True)
    require("matplotlib", "viz", purpose="plots")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _colormap(name: str) -> Colormap:
    import matplotlib

    try:
        return matplotlib.colormaps[name]
    except KeyError:
        raise OptionError(
            f"unknown colormap {name!r}; use a matplotlib colormap name such as 'viridis'"
        ) from None


def _finish(fig: Figure, ax: Axes, title: str | None, path: str | os.PathLike[str] | None) -> Figure:
    if title is not None:
        ax.set_title(str(title))
    if path is not None:
        with atomic_output(Path(path), overwrite=True) as tmp:
            fig.savefig(tmp, format="png", dpi=fig.dpi)
    return fig


def _integer_ticks(axis: object) -> None:
    from matplotlib.ticker import MaxNLocator

    axis.set_major_locator(MaxNLocator(integer=True))  # type: ignore[attr-defined]


def reference_lines(ax: Axes, xs: Sequence[FloatArray], curves: Sequence[FloatArray], slopes: Sequence[float],
                    labels: Sequence[str]) -> None:
    """Grey ``C · xˢ`` guides over the x range, anchored at half the first curve's error at its finer end.

    The finer end is the end where that curve's error is smaller, so the
    asymptotic rate is compared where it matters.  Each line has
    ``gid="reference-slope"``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    xs, curves : sequence of (k,) arrays of float
        The parameter values and errors of each plotted curve.
    slopes : sequence of float
        The exponents ``s``.
    labels : sequence of str
        One legend label per slope.
    """
    lo = min(float(x.min()) for x in xs)
    hi = max(float(x.max()) for x in xs)
    if not hi > lo:
        return
    x0, e0 = xs[0], curves[0]
    fine = int(np.argmin(x0)) if e0[np.argmin(x0)] <= e0[np.argmax(x0)] else int(np.argmax(x0))
    xa, ya = float(x0[fine]), 0.5 * float(e0[fine])
    for j, (s, name) in enumerate(zip(slopes, labels, strict=True)):
        xr = np.array([lo, hi])
        ax.plot(xr, ya * (xr / xa) ** s, color="0.4", linewidth=1.0,
                linestyle=_REFERENCE_STYLES[j % len(_REFERENCE_STYLES)], label=name, gid="reference-slope")


# -- the plots ------------------------------------------------------------------
def spectrum_plot(
    spectra: object,
    *,
    labels: Sequence[str] | None = None,
    normalization: Normalization = "none",
    exact: FloatArray | Sequence[float] | None = None,
    exact_label: str = "exact",
    title: str | None = None,
    figsize: tuple[float, float] = (6.4, 4.0),
    dpi: float = 150,
    path: str | os.PathLike[str] | None = None,
) -> Figure:
    """Eigenvalue against index for one or several spectra, on one axis.

    Parameters
    ----------
    spectra : Spectrum, (k,) array_like, or sequence of them, or (s, k) ndarray
        One spectrum, or several (of different meshes or methods; their
        lengths may differ).  Plain arrays must be ascending.
    labels : sequence of str, optional
        One legend label per spectrum; default the operator and vertex count
        of a :class:`~spmorph.Spectrum`, ``"spectrum i"`` for an array.
    normalization : {"none", "mass", "area", "first"}
        As :meth:`spmorph.Spectrum.normalized`: ``"mass"``/``"area"``
        multiplies by ``1ᵀ M 1`` (Spectrum objects with a mass matrix only),
        ``"first"`` divides by the first non-zero eigenvalue.
    exact : (j,) array_like, optional
        Reference eigenvalues (e.g. :func:`spmorph.shapes.sphere_spectrum`),
        in the same normalization, drawn as a dashed black staircase
        (``drawstyle="steps-mid"``), so each degenerate eigenvalue is one
        flat tread as wide as its multiplicity.
    exact_label : str
        Its legend label.
    title : str, optional
    figsize : (width, height), default (6.4, 4.0)
        In inches; the PNG is ``figsize × dpi`` pixels.
    dpi : float, default 150
    path : path-like, optional
        Also write the figure there as PNG (atomically).

    Returns
    -------
    matplotlib.figure.Figure
        One Axes; its lines are the spectra, in the order given (markers on a
        thin line, x = index ``0 … k-1``, y = the eigenvalues), then the exact
        values.

    Raises
    ------
    ArrayShapeError
        A spectrum that is not 1-D, empty or not ascending; labels of the wrong length.
    OptionError
        An unknown ``normalization``, NaN values, a mass normalization of a plain array.

    Examples
    --------
    >>> import spmorph
    >>> exact = spmorph.shapes.sphere_spectrum(9)
    >>> fig = spectrum_plot([exact * 0.99, exact * 0.98], labels=["fine", "coarse"], exact=exact)
    >>> [line.get_label() for line in fig.axes[0].lines]
    ['fine', 'coarse', 'exact']
    """
    series = _eigenvalue_series("spectra", spectra, normalization)
    names = _labels("labels", labels, [d for _, d in series])
    reference = None if exact is None else _vector("exact", exact)
    fig = _figure(figsize, dpi)
    ax = fig.add_subplot()
    for (lam, _), name in zip(series, names, strict=True):
        ax.plot(np.arange(lam.size), lam, marker="o", markersize=3.5, linewidth=0.8, label=name)
    if reference is not None:
        ax.plot(
            np.arange(reference.size), reference, color="black", linestyle="--", linewidth=1.0,
            drawstyle="steps-mid", label=str(exact_label), zorder=1.5,
        )
    ax.set_xlabel("eigenvalue index $i$")
    ax.set_ylabel(_YLABELS[normalization])
    _integer_ticks(ax.xaxis)
    ax.grid(True, alpha=0.3)
    if len(series) > 1 or reference is not None or labels is not None:
        ax.legend()
    return _finish(fig, ax, title, path)


def slope_label(slope: float, variable: str = "h") -> str:
    """``O(h)``, ``O(h²)``, ``O(h⁻¹)``, ``O(1)``; mathtext ``O(h^{1.5})`` for fractions (h: ``variable``).

    Parameters
    ----------
    slope : float
    variable : str, optional

    Returns
    -------
    str
    """
    if slope == int(slope):
        s = int(slope)
        if s == 0:
            return "O(1)"
        return f"O({variable})" if s == 1 else f"O({variable}{str(s).translate(_SUPERSCRIPTS)})"
    return rf"$O({variable}^{{{slope:g}}})$"


def error_plot(
    parameter: object,
    errors: object,
    *,
    labels: Sequence[str] | None = None,
    xlabel: str = "mesh size h",
    ylabel: str = "error",
    loglog: bool = True,
    reference_slopes: Sequence[float] | None = (1, 2),
    reference_labels: Sequence[str] | None = None,
    title: str | None = None,
    figsize: tuple[float, float] = (5.6, 4.2),
    dpi: float = 150,
    path: str | os.PathLike[str] | None = None,
) -> Figure:
    """Error curves against a parameter (mesh size, vertex count), on log–log axes.

    Parameters
    ----------
    parameter : (p,) array_like, or a sequence of them
        The abscissa: one array shared by every curve, or one per curve.
    errors : (p,) array_like, sequence of them, or (c, p) ndarray
        One curve, or several (one per row); each as long as its parameter.
    labels : sequence of str, optional
        One legend label per curve (default ``"curve i"``; a lone curve has no entry).
    xlabel, ylabel : str
    loglog : bool, default True
        Logarithmic axes (parameter and errors must then be positive);
        ``False`` draws linear axes and no reference slopes.  On log axes
        with at most 8 distinct parameter values, those values are the x ticks.
    reference_slopes : sequence of float, optional
        Draw a grey reference line ``C · xˢ`` for each slope ``s`` over the
        parameter range, anchored at half the first curve's error at its
        finer end (the end where that curve's error is smaller), so the
        asymptotic rate is compared where it matters.  ``None`` or ``()``:
        none.
    reference_labels : sequence of str, optional
        Their legend labels; default ``"O(h)"``, ``"O(h²)"``, … from the
        slopes.  When the parameter is a vertex count ``n ~ h⁻²`` pass e.g.
        ``reference_slopes=(-0.5, -1), reference_labels=("O(h)", "O(h²)")``.
    title : str, optional
    figsize : (width, height), default (5.6, 4.2)
    dpi : float, default 150
    path : path-like, optional
        Also write the figure there as PNG (atomically).

    Returns
    -------
    matplotlib.figure.Figure
        One Axes: the curves (markers on lines) in the order given, then the
        reference lines (two points each, ``gid="reference-slope"``).

    Raises
    ------
    ArrayShapeError
        Curves and parameters of different lengths or counts; labels of the wrong length.
    OptionError
        NaN values; non-positive values on log axes.

    Examples
    --------
    >>> h = np.array([0.4, 0.2, 0.1, 0.05])
    >>> fig = error_plot(h, [h**2, 3 * h], labels=["eigenvalue", "eigenvector"])
    >>> ax = fig.axes[0]
    >>> ax.get_xscale(), ax.get_yscale()
    ('log', 'log')
    >>> [line.get_label() for line in ax.lines]
    ['eigenvalue', 'eigenvector', 'O(h)', 'O(h²)']
    """
    items = _items("errors", errors)
    curves = [_vector(_one_or_many("errors", i, len(items)), e) for i, e in enumerate(items)]
    params = _items("parameter", parameter)
    if len(params) == 1:
        params = params * len(curves)
    elif len(params) != len(curves):
        raise ArrayShapeError(
            f"parameter gives {len(params)} arrays for {len(curves)} error curves; "
            "pass one shared (p,) array or one per curve"
        )
    xs = [_vector(_one_or_many("parameter", i, len(curves)), p) for i, p in enumerate(params)]
    for i, (x, e) in enumerate(zip(xs, curves, strict=True)):
        if x.size != e.size:
            raise ArrayShapeError(
                f"{_one_or_many('errors', i, len(curves))} has {e.size} values but its parameter has "
                f"{x.size}; "
                "each curve (a row of errors) needs one value per parameter value"
            )
        if loglog:
            _positive(_one_or_many("parameter", i, len(curves)), x, "on log axes (loglog=True)")
            _positive(
                _one_or_many("errors", i, len(curves)),
                e,
                "on log axes (loglog=True); pass loglog=False to draw zeros",
            )
    defaults = [f"curve {i}" for i in range(len(curves))] if len(curves) > 1 else ["_curve 0"]
    names = _labels("labels", labels, defaults)
    slopes: list[float] = []
    for s in () if reference_slopes is None else reference_slopes:
        slopes.append(check_number("reference_slopes", s))
    ref_names = _labels("reference_labels", reference_labels, [slope_label(s) for s in slopes])

    fig = _figure(figsize, dpi)
    from matplotlib.ticker import NullFormatter

    ax = fig.add_subplot()
    for x, e, name in zip(xs, curves, names, strict=True):
        ax.plot(x, e, marker="o", markersize=4, linewidth=1.2, label=name)
    if loglog:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ticks = np.unique(np.concatenate(xs))
        if ticks.size <= 8:  # label the parameter values themselves: clearer than crowded minor labels
            ax.set_xticks(ticks, [f"{v:g}" for v in ticks])
            ax.xaxis.set_minor_formatter(NullFormatter())
        reference_lines(ax, xs, curves, slopes, ref_names)
    ax.set_xlabel(str(xlabel))
    ax.set_ylabel(str(ylabel))
    ax.grid(True, which="major", alpha=0.3)
    if any(not str(line.get_label()).startswith("_") for line in ax.lines):
        ax.legend()
    return _finish(fig, ax, title, path)


def error_contour(
    errors: object,
    *,
    x: object,
    y: object,
    levels: object = None,
    xlabel: str = "eigenvalue index",
    ylabel: str = "vertices",
    colorbar_label: str = "error",
    yscale: Literal["linear", "log"] = "log",
    scale: Literal["log", "linear"] = "log",
    cmap: str = "viridis",
    title: str | None = None,
    figsize: tuple[float, float] = (6.4, 4.2),
    dpi: float = 150,
    path: str | os.PathLike[str] | None = None,
) -> Figure:
    """Filled contours of an error matrix over eigenvalue index × mesh resolution.

    Parameters
    ----------
    errors : (len(y), len(x)) array_like
        ``errors[r, i]``: the error of eigenvalue ``x[i]`` on the mesh of
        resolution ``y[r]`` (one row per mesh), finite and >= 0.
    x : (nx,) array_like
        Eigenvalue indices, strictly increasing, ``nx >= 2``.
    y : (ny,) array_like
        Resolutions (e.g. vertex counts), strictly increasing, ``ny >= 2``.
    levels : (L,) array_like, optional
        Contour levels, strictly increasing (positive for ``scale="log"``);
        default :data:`DEFAULT_ERROR_LEVELS` (``1e-4 … 1``, two per decade).
        They are fixed, not fitted to the data, so figures of different
        studies share one colour scale.
    xlabel, ylabel, colorbar_label : str
    yscale : {"log", "linear"}
        Scale of the resolution axis (``"log"`` suits meshes refined by
        factors; ``y`` must then be positive).  When ``ny <= 12`` its ticks
        are the resolutions themselves.
    scale : {"log", "linear"}
        The colour scale of the levels: logarithmic (default), or linear,
        e.g. the robustness paper's 0 to 0.1 in steps of 0.01.
    cmap : str, default "viridis"
    title : str, optional
    figsize : (width, height), default (6.4, 4.2)
    dpi : float, default 150
    path : path-like, optional
        Also write the figure there as PNG (atomically).

    Returns
    -------
    matplotlib.figure.Figure
        The contour Axes and its colour bar.  The filled
        :class:`~matplotlib.contour.QuadContourSet` has exactly ``levels``,
        a :class:`~matplotlib.colors.LogNorm` from the first to the last
        level, and ``extend="both"``; thin black lines mark the levels that
        fall inside the data range.

    Notes
    -----
    Colours are logarithmic in the error.  Errors below the lowest level
    (zeros included) take the colour for "below", errors above the highest
    the colour for "above" (the colour bar's end triangles); values below
    ``levels[0]² / levels[1]`` are raised to it before contouring, since
    matplotlib masks zeros on a log scale.

    Raises
    ------
    ArrayShapeError
        ``errors`` not of shape ``(len(y), len(x))``, or fewer than 2 × 2 values.
    OptionError
        Negative or NaN errors; ``x``, ``y`` or ``levels`` not strictly
        increasing; non-positive levels, or non-positive ``y`` on a log axis.

    Examples
    --------
    >>> idx, verts = np.arange(1, 9), np.array([42, 162, 642, 2562])
    >>> err = np.outer(1 / verts, idx**2.0)
    >>> fig = error_contour(err, x=idx, y=verts)
    >>> filled = fig.axes[0].collections[0]
    >>> np.allclose(filled.levels, DEFAULT_ERROR_LEVELS), len(fig.axes)
    (True, 2)
    """
    xv, yv = _vector("x", x), _vector("y", y)
    try:
        Z = np.asarray(errors, dtype=np.float64)
    except (TypeError, ValueError):
        raise ArrayShapeError(f"errors must be a 2-D array of numbers; got {type(errors).__name__}") from None
    if Z.shape != (yv.size, xv.size):
        raise ArrayShapeError(
            f"errors must have shape (len(y), len(x)) = ({yv.size}, {xv.size}), one row per resolution; got "
            f"{Z.shape}"
        )
    if xv.size < 2 or yv.size < 2:
        raise ArrayShapeError(f"a contour plot needs at least 2 × 2 values; got errors of shape {Z.shape}")
    _increasing("x", xv)
    _increasing("y", yv)
    if not np.all(np.isfinite(Z)):
        rows, cols = np.nonzero(~np.isfinite(Z))
        raise OptionError(f"errors has NaN or infinite values, first at [{rows[0]}, {cols[0]}]")
    if np.any(Z < 0):
        rows, cols = np.nonzero(Z < 0)
        raise OptionError(
            f"errors must be >= 0 (magnitudes); got {Z[rows[0], cols[0]]:g} at [{rows[0]}, {cols[0]}]"
        )
    lv = DEFAULT_ERROR_LEVELS.copy() if levels is None else _vector("levels", levels)
    if lv.size < 2:
        raise OptionError(f"levels needs at least 2 values; got {lv.tolist()}")
    _increasing("levels", lv)
    check_choice("scale", scale, ("log", "linear"))
    if scale == "log":
        _positive("levels", lv, "(the colours are logarithmic; pass scale='linear' for levels from 0)")
    check_choice("yscale", yscale, ("log", "linear"))
    if yscale == "log":
        _positive("y", yv, "on a log axis (yscale='log')")

    fig = _figure(figsize, dpi)
    from matplotlib.colors import LogNorm
    from matplotlib.ticker import NullLocator

    colormap = _colormap(cmap)
    ax = fig.add_subplot()
    if scale == "log":
        Zp = np.maximum(Z, lv[0] * (lv[0] / lv[1]))  # zeros would be masked (with a warning) on a log scale
        norm = LogNorm(vmin=lv[0], vmax=lv[-1])
    else:
        Zp, norm = Z, None
    filled = ax.contourf(xv, yv, Zp, levels=lv, norm=norm, cmap=colormap, extend="both")
    inside = lv[(lv > Zp.min()) & (lv < Zp.max())]
    if inside.size:
        ax.contour(xv, yv, Zp, levels=inside, colors="black", linewidths=0.4, alpha=0.6)
    fig.colorbar(filled, ax=ax, label=str(colorbar_label))
    ax.set_yscale(yscale)
    if yv.size <= 12:
        ax.set_yticks(yv, [f"{v:g}" for v in yv])
        ax.yaxis.set_minor_locator(NullLocator())
    if np.allclose(xv, np.round(xv)):
        _integer_ticks(ax.xaxis)
    ax.set_xlabel(str(xlabel))
    ax.set_ylabel(str(ylabel))
    return _finish(fig, ax, title, path)


def staircase_plot(
    eigenvalue_sets: object,
    *,
    resolutions: object,
    resolution_label: str = "vertices",
    normalization: Normalization = "none",
    exact: FloatArray | Sequence[float] | None = None,
    exact_label: str = "exact",
    offset: float = 0.0,
    cmap: str = "viridis",
    title: str | None = None,
    figsize: tuple[float, float] = (6.4, 4.8),
    dpi: float = 150,
    path: str | os.PathLike[str] | None = None,
) -> Figure:
    """Eigenvalue "staircases" of one shape across mesh resolutions.

    For each resolution the eigenvalues are drawn against their index as a
    step curve (``drawstyle="steps-mid"``): eigenvalue ``i`` is a flat tread
    one unit wide centred on ``i``, so a degenerate eigenspace of
    multiplicity ``m`` is one tread ``m`` wide (the sphere's ``l(l+1)``,
    ``2l + 1`` times), and a coarse mesh that splits it shows a broken stair.

    The curves are overlaid on one 2-D axis, coloured by resolution (a
    sequential colormap, coarse to fine), optionally shifted apart by
    ``offset``.  This reads better than a 3-D surface (index × resolution ×
    eigenvalue): in 3-D the perspective keeps eigenvalues from being read off
    an axis, the fine meshes hide the coarse ones, a flat stair tilts with
    the viewpoint, and every set would need the same length; on a 2-D axis
    treads are horizontal, convergence shows as the gap between curves at
    one index closing, and sets may have different lengths.

    Parameters
    ----------
    eigenvalue_sets : sequence of Spectrum or (k,) array_like, or (s, k) ndarray
        One spectrum per resolution (lengths may differ; arrays ascending).
    resolutions : (s,) array_like
        The resolution of each set (e.g. vertex count), for colours and legend.
    resolution_label : str, default "vertices"
        The legend title.
    normalization : {"none", "mass", "area", "first"}
        As in :func:`spectrum_plot`.
    exact : (j,) array_like, optional
        Reference eigenvalues, drawn unshifted as a dashed black staircase.
    exact_label : str
    offset : float, default 0.0
        Set ``r`` (in the order given) is drawn shifted up by ``r · offset``
        eigenvalue units; ``0`` overlays them, which shows convergence best.
    cmap : str, default "viridis"
    title : str, optional
    figsize : (width, height), default (6.4, 4.8)
    dpi : float, default 150
    path : path-like, optional
        Also write the figure there as PNG (atomically).

    Returns
    -------
    matplotlib.figure.Figure
        One Axes; its lines are the sets in the order given (y = eigenvalues
        ``+ r · offset``), then the exact staircase.

    Raises
    ------
    ArrayShapeError
        ``resolutions`` not one per set; a set that is not 1-D, empty or not ascending.
    OptionError
        An unknown ``normalization`` or colormap; NaN values; a non-finite offset.

    Examples
    --------
    >>> import spmorph
    >>> sets = [spmorph.eigs(spmorph.laplacian(spmorph.shapes.icosphere(s)), k=9) for s in (1, 2)]
    >>> fig = staircase_plot(sets, resolutions=[s.n for s in sets], exact=spmorph.shapes.sphere_spectrum(9))
    >>> [(line.get_label(), line.get_drawstyle()) for line in fig.axes[0].lines]
    [('42', 'steps-mid'), ('162', 'steps-mid'), ('exact', 'steps-mid')]
    """
    series = _eigenvalue_series("eigenvalue_sets", eigenvalue_sets, normalization)
    res = _vector("resolutions", resolutions)
    if res.size != len(series):
        raise ArrayShapeError(
            f"resolutions has {res.size} values for {len(series)} eigenvalue sets; give one per set"
        )
    offset = check_number("offset", offset)
    reference = None if exact is None else _vector("exact", exact)

    fig = _figure(figsize, dpi)
    colormap = _colormap(cmap)
    ax = fig.add_subplot()
    rank = np.argsort(np.argsort(res, kind="stable"), kind="stable")
    shades = np.full(rank.size, 0.5) if rank.size == 1 else 0.1 + 0.75 * rank / (rank.size - 1)
    for r, (lam, _) in enumerate(series):
        colour = colormap(float(shades[r]))
        ax.plot(
            np.arange(lam.size), lam + r * float(offset), drawstyle="steps-mid", color=colour,
            linewidth=1.4, label=f"{res[r]:g}",
        )
    if reference is not None:
        ax.plot(
            np.arange(reference.size), reference, color="black", linestyle="--", linewidth=1.0,
            drawstyle="steps-mid", label=str(exact_label),
        )
    ax.set_xlabel("eigenvalue index $i$")
    ylabel = _YLABELS[normalization]
    ax.set_ylabel(ylabel if offset == 0 else f"{ylabel} (set $r$ shifted by $r \\cdot {float(offset):g}$)")
    _integer_ticks(ax.xaxis)
    ax.grid(True, alpha=0.3)
    ax.legend(title=str(resolution_label), fontsize="small", ncols=1 if len(series) <= 8 else 2)
    return _finish(fig, ax, title, path)

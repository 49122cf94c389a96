"""What a study returns: tidy tables, figure specifications and a Markdown report.

Studies compute; they never print or draw.  :mod:`spmorph.viz.figures` draws
the specifications here, and ``spmorph study`` writes everything to a folder.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, TypeAlias

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..errors import ArrayShapeError
from ..geometry import TriMesh

if TYPE_CHECKING:
    from .claims import Claim

__all__ = [
    "StepReporter",
    "Table",
    "Series",
    "LineFigure",
    "MeshFigure",
    "ContourFigure",
    "BarFigure",
    "ViewerSpec",
    "FigureSpec",
    "StudyResult",
    "markdown_table",
    "figure_problems",
    "line_panels",
    "MAX_SERIES_PER_AXES",
    "COLORBARS",
    "subscript",
    "mode_label",
]

_SUBSCRIPTS = str.maketrans("0123456789-+=()", "₀₁₂₃₄₅₆₇₈₉₋₊₌₍₎")

MAX_SERIES_PER_AXES = 8
"""More series than this on one axes cannot be told apart: use small multiples (``Series.panel``)."""

COLORBARS: tuple[str, ...] = ("shared", "rows", "columns", "none")
"""Where a :class:`MeshFigure` draws its colour bars: one for the grid, one per row or column, or none."""


def subscript(value: object) -> str:
    """``subscript(12)`` is ``"₁₂"``: indices of labels such as ``φ₁₂``.

    Parameters
    ----------
    value : object
        Digits and the signs ``- + = ( )``; other characters stay as they are.

    Returns
    -------
    str
        ``str(value)`` in subscript characters.
    """
    return str(value).translate(_SUBSCRIPTS)


def mode_label(index: int, eigenvalue: float | None = None, *, digits: int = 4) -> str:
    """The panel label of eigenfunction ``index``: ``"φ₇, λ₇ = 12.01"`` (or ``"φ₇"`` without an eigenvalue).

    Parameters
    ----------
    index : int
        The eigenfunction's index.
    eigenvalue : float, optional
        Its eigenvalue.
    digits : int, optional
        Significant digits of the eigenvalue.

    Returns
    -------
    str

    Examples
    --------
    >>> mode_label(7, 12.0137)
    'φ₇, λ₇ = 12.01'
    """
    i = subscript(index)
    return f"φ{i}" if eigenvalue is None else f"φ{i}, λ{i} = {eigenvalue:.{digits}g}"


class StepReporter:
    """Counts a study's steps and reports each one to ``progress(done, total, message)``.

    Every study calls it once per step, with what the step did; the command
    line shows that as a progress bar (``spmorph study``), a library call may
    pass no ``progress`` at all.

    Parameters
    ----------
    total : int
        How many steps the study will report.
    progress : callable or None
        ``progress(done, total, message)``, called after each step; None
        reports nothing.

    Examples
    --------
    >>> seen = []
    >>> step = StepReporter(2, lambda done, total, message: seen.append((done, total, message)))
    >>> step("first"); step("second")
    >>> seen
    [(1, 2, 'first'), (2, 2, 'second')]
    """

    def __init__(self, total: int, progress: ProgressCallback | None) -> None:
        self.total = total
        self.done = 0
        self._progress = progress

    def __call__(self, message: str) -> None:
        """Count one step, and report it with ``message``."""
        self.done += 1
        if self._progress is not None:
            self._progress(self.done, self.total, message)


@dataclass(frozen=True)
class Table:
    """A tidy table: one row per observation, one column per variable.

    Parameters
    ----------
    name : str
        The file stem it is written under (``<name>.csv``).
    columns : mapping of str to sequence
        Column name to values; all of one length.
    description : str
        One sentence on what a row is (goes into the report).
    """

    name: str
    columns: Mapping[str, Sequence[object]]
    description: str = ""

    def __post_init__(self) -> None:
        cols = {k: list(v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.columns.items()}
        lengths = {len(v) for v in cols.values()}
        if len(lengths) > 1:
            raise ArrayShapeError(f"table {self.name!r}: columns have different lengths {sorted(lengths)}")
        object.__setattr__(self, "columns", MappingProxyType(cols))

    @classmethod
    def from_rows(cls, name: str, header: Sequence[str], rows: Sequence[Sequence[object]],
                  description: str = "") -> Table:
        """Build from row tuples in the order of ``header``.

        Parameters
        ----------
        name : str
            The table's file stem.
        header : sequence of str
            The column names.
        rows : sequence of sequences
            One tuple per row, in the order of ``header``.
        description : str, optional
            One sentence on what a row is.

        Returns
        -------
        Table

        Raises
        ------
        ArrayShapeError
            A row of the wrong length.
        """
        bad = [i for i, r in enumerate(rows) if len(r) != len(header)]
        if bad:
            raise ArrayShapeError(f"table {name!r}: row {bad[0]} has {len(rows[bad[0]])} values for "
                                  f"{len(header)} columns")
        return cls(name, {h: [r[i] for r in rows] for i, h in enumerate(header)}, description)

    @property
    def header(self) -> tuple[str, ...]:
        """The column names, in order."""
        return tuple(self.columns)

    @property
    def n_rows(self) -> int:
        """The number of rows."""
        return len(next(iter(self.columns.values()), []))

    def rows(self) -> list[tuple[object, ...]]:
        """The rows as tuples in the order of :attr:`header`.

        Returns
        -------
        list of tuple
        """
        return list(zip(*self.columns.values(), strict=True))

    def column(self, name: str) -> np.ndarray:
        """One column as an array.

        Parameters
        ----------
        name : str
            The column's name.

        Returns
        -------
        ndarray
        """
        return np.asarray(self.columns[name])

    def where(self, **equal: object) -> Table:
        """The rows whose columns equal the given values.

        Parameters
        ----------
        **equal : object
            ``column=value`` pairs that a row must match.

        Returns
        -------
        Table
            The matching rows, under the same name and description.
        """
        keep = [i for i in range(self.n_rows) if all(self.columns[k][i] == v for k, v in equal.items())]
        return Table(self.name, {k: [v[i] for i in keep] for k, v in self.columns.items()}, self.description)


@dataclass(frozen=True)
class Series:
    """One curve of a :class:`LineFigure`.

    Series that share a ``label`` share a style (colour, marker, line style)
    and one legend entry: a family of curves (the eigenvalues of one method)
    reads as one thing.  ``marker``, ``linestyle`` and ``color`` left at
    ``None`` are chosen by the drawing so that no two labels look alike.
    ``panel`` puts the series on its own axes of a row of small multiples
    (the axes are titled with it and share their scales); ``point_labels``
    writes a name beside each point.
    """

    label: str
    x: FloatArray
    y: FloatArray
    marker: str | None = None
    linestyle: str | tuple[float, tuple[float, ...]] | None = None
    """A matplotlib line style: a name, or ``(offset, (on, off, ...))`` dashes; ``None`` chooses one."""
    drawstyle: str = "default"
    """matplotlib's drawstyle: ``"steps-mid"`` draws eigenvalue staircases."""
    color: str | None = None
    panel: str = ""
    point_labels: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        x, y = np.asarray(self.x, dtype=np.float64), np.asarray(self.y, dtype=np.float64)
        if x.shape != y.shape or x.ndim != 1:
            raise ArrayShapeError(f"series {self.label!r}: x and y must be 1-D of one length; got {x.shape}, "
                                  f"{y.shape}")
        if self.point_labels and len(self.point_labels) != x.size:
            raise ArrayShapeError(f"series {self.label!r}: {len(self.point_labels)} point labels for "
                                  f"{x.size} points")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "point_labels", tuple(str(t) for t in self.point_labels))


@dataclass(frozen=True)
class LineFigure:
    """Curves on one axis, or on a row of small multiples (``<name>.png``).

    ``reference_slopes`` draws ``C·x^p`` guides on log–log axes, labelled by
    ``reference_labels`` (default ``O(h^p)``; say ``O(ē)`` when x is an edge
    length).  ``aspect="equal"`` draws one unit alike on both axes, where
    distances matter (an embedding).  ``tables`` names the tables the figure
    is drawn from (``<table>.csv``).
    """

    name: str
    title: str
    xlabel: str
    ylabel: str
    series: tuple[Series, ...]
    logx: bool = False
    logy: bool = False
    reference_slopes: tuple[float, ...] = ()
    caption: str = ""
    reference_labels: tuple[str, ...] = ()
    aspect: str = "auto"
    tables: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.reference_labels and len(self.reference_labels) != len(self.reference_slopes):
            raise ArrayShapeError(f"figure {self.name!r}: {len(self.reference_labels)} reference labels for "
                                  f"{len(self.reference_slopes)} reference slopes")


@dataclass(frozen=True)
class MeshFigure:
    """A grid of renders (``<name>.png``): ``fields[r][c]`` drawn on ``meshes[r]``.

    A field is ``(n,)`` scalars or ``(n, 3)`` colours in [0, 1] (for a
    mesh's own colours pass ``mesh.colors[:, :3]``); ``None`` leaves the
    cell blank.  ``render_options`` go to :func:`spmorph.viz.render`
    (``camera``, ``clim``, ``colormap``, ``nodal``, ...); ``row_options[r]``
    and ``column_options[c]`` override them for one row or column (a
    second camera, a row's own colour limits).  ``cell_titles[r][c]`` labels
    one cell (``φ₇, λ₇ = 12.01``).  Scalar fields share colour scales and
    colour bars as ``colorbar`` says (:data:`COLORBARS`): one for the grid
    (``colorbar_label`` a string), one per row or per column (a label each).
    ``tables`` names the tables the figure shows (``<table>.csv``).
    """

    name: str
    title: str
    meshes: tuple[TriMesh, ...]
    fields: tuple[tuple[FloatArray | None, ...], ...]
    row_titles: tuple[str, ...] | None = None
    col_titles: tuple[str, ...] | None = None
    cell_size: tuple[int, int] = (280, 280)
    render_options: Mapping[str, object] = field(default_factory=dict)
    caption: str = ""
    cell_titles: tuple[tuple[str | None, ...], ...] | None = None
    colorbar: str = "shared"
    colorbar_label: str | tuple[str, ...] = ""
    normalize: bool = False
    """Divide each scalar cell by its largest ``|value|`` (eigenfunctions: arbitrary scale and sign)."""
    row_options: tuple[Mapping[str, object], ...] = ()
    column_options: tuple[Mapping[str, object], ...] = ()
    tables: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if len(self.meshes) not in (1, len(self.fields)):
            raise ArrayShapeError(f"figure {self.name!r}: {len(self.fields)} rows but {len(self.meshes)} "
                                  "meshes")
        if self.colorbar not in COLORBARS:
            raise ArrayShapeError(f"figure {self.name!r}: colorbar must be one of {COLORBARS}; got "
                                  f"{self.colorbar!r}")

    @property
    def has_scalar_fields(self) -> bool:
        """Whether any cell is colour-mapped (an ``(n,)`` field), so needs a colour bar."""
        return any(f is not None and np.ndim(f) == 1 for row in self.fields for f in row)


@dataclass(frozen=True)
class ContourFigure:
    """Filled contours of ``z[r, c]`` over ``x[c]`` × ``y[r]`` (``<name>.png``)."""

    name: str
    title: str
    x: FloatArray
    y: FloatArray
    z: FloatArray
    levels: tuple[float, ...] | None = None
    xlabel: str = ""
    ylabel: str = ""
    colorbar_label: str = ""
    yscale: str = "linear"
    scale: str = "log"
    """Colour scale of the levels: ``"log"`` (positive levels) or ``"linear"``."""
    caption: str = ""
    tables: tuple[str, ...] = ()


@dataclass(frozen=True)
class BarFigure:
    """Grouped bars (``<name>.png``): ``groups[label][i]`` is the bar of ``categories[i]``."""

    name: str
    title: str
    categories: tuple[str, ...]
    groups: Mapping[str, Sequence[float]]
    ylabel: str = ""
    logy: bool = False
    caption: str = ""
    xlabel: str = ""
    tables: tuple[str, ...] = ()


@dataclass(frozen=True)
class ViewerSpec:
    """An interactive HTML viewer (``<name>.html``) of one mesh with named fields."""

    name: str
    title: str
    mesh: TriMesh
    fields: Mapping[str, FloatArray]
    caption: str = ""
    tables: tuple[str, ...] = ()


FigureSpec: TypeAlias = LineFigure | MeshFigure | ContourFigure | BarFigure | ViewerSpec


@dataclass(frozen=True)
class StudyResult:
    """Everything a study produced: tables, figure specifications and a Markdown report.

    ``report`` refers to figures by file name (``<name>.png`` or
    ``<name>.html``) and to tables as ``<name>.csv``, as ``spmorph study``
    writes them side by side.  ``claims`` is the ledger of the source's
    claims (:mod:`spmorph.studies.claims`): :meth:`output_tables` adds it as
    the ``claims`` table and :meth:`full_report` opens the report with it.
    """

    name: str
    tables: tuple[Table, ...]
    figures: tuple[FigureSpec, ...]
    report: str
    parameters: Mapping[str, object] = field(default_factory=dict)
    claims: tuple[Claim, ...] = ()

    def output_tables(self) -> tuple[Table, ...]:
        """The tables to write: the claims ledger first (when there is one), then the study's own.

        Returns
        -------
        tuple of Table
        """
        from .claims import claims_table

        return ((claims_table(self.claims),) if self.claims else ()) + self.tables

    def full_report(self) -> str:
        """The Markdown report with the claims ledger after its title line (failures first).

        Returns
        -------
        str
            :attr:`report` with the ledger inserted (or as it is without claims).
        """
        from .claims import claims_markdown

        ledger = claims_markdown(self.claims)
        if not ledger:
            return self.report
        head, sep, rest = self.report.partition("\n")
        if head.startswith("# "):
            return f"{head}\n\n{ledger}\n{rest.lstrip()}"
        return f"{ledger}\n{self.report}"

    def table(self, name: str) -> Table:
        """The study's table called ``name``.

        Parameters
        ----------
        name : str
            The table's name.

        Returns
        -------
        Table

        Raises
        ------
        KeyError
            Naming the tables there are.
        """
        for t in self.tables:
            if t.name == name:
                return t
        raise KeyError(f"study {self.name!r} has no table {name!r}; it has {[t.name for t in self.tables]}")


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[object]], *, floats: str = ".3g") -> str:
    """A GitHub-flavoured Markdown table (floats formatted with ``floats``).

    Parameters
    ----------
    header : sequence of str
        The column names.
    rows : sequence of sequences
        The cells, row by row.
    floats : str, optional
        The format specification of floating-point cells.

    Returns
    -------
    str
        The table, one line per row.
    """

    def cell(v: object) -> str:
        return format(v, floats) if isinstance(v, float | np.floating) else str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def line_panels(spec: LineFigure) -> list[tuple[str, list[Series]]]:
    """The axes of a line figure: ``(panel name, its series)`` in the order the panels first appear.

    Parameters
    ----------
    spec : LineFigure
        The figure.

    Returns
    -------
    list of (str, list of Series)
        One entry per axes.
    """
    panels: dict[str, list[Series]] = {}
    for s in spec.series:
        panels.setdefault(s.panel, []).append(s)
    return list(panels.items())


def _labels_of(series: Sequence[Series]) -> list[str]:
    return list(dict.fromkeys(s.label for s in series))


def figure_problems(spec: FigureSpec) -> list[str]:
    """What keeps a figure from being read on its own; empty when nothing does.

    A figure needs a title, a caption that says what is shown and how to
    read it, labelled axes (or a labelled colour bar for every colour-mapped
    render), and at most :data:`MAX_SERIES_PER_AXES` distinguishable series
    per axes, each labelled when there are several.

    Parameters
    ----------
    spec : figure specification
        A :class:`LineFigure`, :class:`MeshFigure`, :class:`ContourFigure`, :class:`BarFigure` or
        :class:`ViewerSpec`.

    Returns
    -------
    list of str
        One sentence per problem, naming the figure.

    Examples
    --------
    >>> figure_problems(LineFigure("f", "", "x", "", (Series("a", [1], [2]),)))
    ['f: no title', 'f: no caption', 'f: no y label']
    """
    name = spec.name
    problems: list[str] = []

    def need(text: object, what: str) -> None:
        if not str(text or "").strip():
            problems.append(f"{name}: no {what}")

    need(spec.title, "title")
    if not str(spec.caption or "").strip():
        problems.append(f"{name}: no caption")
    elif len(spec.caption.strip()) < 40:
        problems.append(f"{name}: the caption {spec.caption!r} is too short to say what is shown and how to "
                        "read it")
    if isinstance(spec, LineFigure):
        need(spec.xlabel, "x label")
        need(spec.ylabel, "y label")
        for panel, series in line_panels(spec):
            labels = _labels_of(series)
            where = f" (panel {panel!r})" if panel else ""
            if len(labels) > MAX_SERIES_PER_AXES:
                problems.append(f"{name}: {len(labels)} series on one axes{where}, more than "
                                f"{MAX_SERIES_PER_AXES}; split them into panels (Series.panel)")
            if len(labels) > 1 and "" in labels:
                problems.append(f"{name}: an unlabelled series among {len(labels)}{where}")
    elif isinstance(spec, ContourFigure):
        need(spec.xlabel, "x label")
        need(spec.ylabel, "y label")
        need(spec.colorbar_label, "colour bar label")
    elif isinstance(spec, BarFigure):
        need(spec.ylabel, "y label")
        if len(spec.groups) > MAX_SERIES_PER_AXES:
            problems.append(f"{name}: {len(spec.groups)} bar groups, more than {MAX_SERIES_PER_AXES}")
        if len(spec.groups) > 1 and any(not str(k).strip() for k in spec.groups):
            problems.append(f"{name}: an unlabelled bar group")
    elif isinstance(spec, MeshFigure) and spec.has_scalar_fields:
        bar_labels = spec.colorbar_label
        count = {"shared": 1, "rows": len(spec.fields),
                 "columns": max(len(r) for r in spec.fields)}.get(spec.colorbar)
        if count is None:
            problems.append(f"{name}: colour-mapped renders without a colour bar (colorbar='none')")
        elif spec.colorbar == "shared":
            if not isinstance(bar_labels, str) or not bar_labels.strip():
                problems.append(f"{name}: the shared colour bar has no label (colorbar_label)")
        elif (isinstance(bar_labels, str) or len(bar_labels) != count
              or not all(str(t).strip() for t in bar_labels)):
            problems.append(f"{name}: one colour bar per {spec.colorbar[:-1]} needs {count} labels; got "
                            f"{bar_labels!r}")
    return problems

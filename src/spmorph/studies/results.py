"""What a study returns: tidy tables, figure specifications and a Markdown report.

Studies compute; they never print or draw.  :mod:`spmorph.viz.figures` draws
the specifications here, and ``spmorph study`` writes everything to a folder.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TypeAlias

import numpy as np

from .._typing import FloatArray
from ..errors import ArrayShapeError
from ..geometry import TriMesh

__all__ = [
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
]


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
    def from_rows(cls, name: str, header: Sequence[str], rows: Sequence[Sequence[object]], description: str = "") -> Table:
        """Build from row tuples in the order of ``header``."""
        bad = [i for i, r in enumerate(rows) if len(r) != len(header)]
        if bad:
            raise ArrayShapeError(f"table {name!r}: row {bad[0]} has {len(rows[bad[0]])} values for {len(header)} columns")
        return cls(name, {h: [r[i] for r in rows] for i, h in enumerate(header)}, description)

    @property
    def header(self) -> tuple[str, ...]:
        return tuple(self.columns)

    @property
    def n_rows(self) -> int:
        return len(next(iter(self.columns.values()), []))

    def rows(self) -> list[tuple[object, ...]]:
        return list(zip(*self.columns.values(), strict=True))

    def column(self, name: str) -> np.ndarray:
        return np.asarray(self.columns[name])

    def where(self, **equal: object) -> Table:
        """The rows whose columns equal the given values."""
        keep = [i for i in range(self.n_rows) if all(self.columns[k][i] == v for k, v in equal.items())]
        return Table(self.name, {k: [v[i] for i in keep] for k, v in self.columns.items()}, self.description)


@dataclass(frozen=True)
class Series:
    """One curve of a :class:`LineFigure`."""

    label: str
    x: FloatArray
    y: FloatArray
    marker: str = "o"
    linestyle: str | tuple[float, tuple[float, ...]] = "-"
    """A matplotlib line style: a name, or ``(offset, (on, off, ...))`` dashes for more than four distinct ones."""
    drawstyle: str = "default"
    """matplotlib's drawstyle: ``"steps-mid"`` draws eigenvalue staircases."""
    color: str | None = None
    """A matplotlib colour (``"C3"``: the fourth of the cycle); ``None`` takes the next of the cycle."""

    def __post_init__(self) -> None:
        x, y = np.asarray(self.x, dtype=np.float64), np.asarray(self.y, dtype=np.float64)
        if x.shape != y.shape or x.ndim != 1:
            raise ArrayShapeError(f"series {self.label!r}: x and y must be 1-D of one length; got {x.shape}, {y.shape}")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)


@dataclass(frozen=True)
class LineFigure:
    """Curves on one axis (``<name>.png``); ``reference_slopes`` draws O(x^p) guides on log–log axes."""

    name: str
    title: str
    xlabel: str
    ylabel: str
    series: tuple[Series, ...]
    logx: bool = False
    logy: bool = False
    reference_slopes: tuple[float, ...] = ()
    caption: str = ""


@dataclass(frozen=True)
class MeshFigure:
    """A grid of renders (``<name>.png``): ``fields[r][c]`` drawn on ``meshes[r]``.

    A field is ``(n,)`` scalars or ``(n, 3)`` colours in [0, 1] (for a
    mesh's own colours pass ``mesh.colors[:, :3]``); ``None`` leaves the
    cell blank.  ``render_options`` go to :func:`spmorph.viz.render`
    (``camera``, ``clim``, ``colormap``, ``nodal``, ...).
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

    def __post_init__(self) -> None:
        if len(self.meshes) not in (1, len(self.fields)):
            raise ArrayShapeError(f"figure {self.name!r}: {len(self.fields)} rows but {len(self.meshes)} meshes")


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


@dataclass(frozen=True)
class ViewerSpec:
    """An interactive HTML viewer (``<name>.html``) of one mesh with named fields."""

    name: str
    title: str
    mesh: TriMesh
    fields: Mapping[str, FloatArray]
    caption: str = ""


FigureSpec: TypeAlias = LineFigure | MeshFigure | ContourFigure | BarFigure | ViewerSpec


@dataclass(frozen=True)
class StudyResult:
    """Everything a study produced: tables, figure specifications and a Markdown report.

    ``report`` refers to figures by file name (``<name>.png`` or
    ``<name>.html``) and to tables as ``<name>.csv``, as ``spmorph study``
    writes them side by side.
    """

    name: str
    tables: tuple[Table, ...]
    figures: tuple[FigureSpec, ...]
    report: str
    parameters: Mapping[str, object] = field(default_factory=dict)

    def table(self, name: str) -> Table:
        for t in self.tables:
            if t.name == name:
                return t
        raise KeyError(f"study {self.name!r} has no table {name!r}; it has {[t.name for t in self.tables]}")


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[object]], *, floats: str = ".3g") -> str:
    """A GitHub-flavoured Markdown table (floats formatted with ``floats``)."""

    def cell(v: object) -> str:
        return format(v, floats) if isinstance(v, float | np.floating) else str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)

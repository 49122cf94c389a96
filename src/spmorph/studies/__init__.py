"""The reproducible experiments: each returns a :class:`StudyResult` (tables, figure specs, a report).

Run them with ``spmorph study NAME --out DIR``; the library functions never
print and never draw (:mod:`spmorph.viz.figures` draws the figure specs).
"""

from .claims import Claim, claims_markdown, claims_table
from .results import (
    BarFigure,
    ContourFigure,
    FigureSpec,
    LineFigure,
    MeshFigure,
    Series,
    StudyResult,
    Table,
    ViewerSpec,
    markdown_table,
)

__all__ = [
    "StudyResult",
    "Table",
    "Series",
    "LineFigure",
    "MeshFigure",
    "ContourFigure",
    "BarFigure",
    "ViewerSpec",
    "FigureSpec",
    "markdown_table",
    "Claim",
    "claims_table",
    "claims_markdown",
]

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
    StepReporter,
    StudyResult,
    Table,
    ViewerSpec,
    figure_problems,
    line_panels,
    markdown_table,
    mode_label,
    subscript,
)

__all__ = [
    "StudyResult",
    "StepReporter",
    "Table",
    "Series",
    "LineFigure",
    "MeshFigure",
    "ContourFigure",
    "BarFigure",
    "ViewerSpec",
    "FigureSpec",
    "markdown_table",
    "figure_problems",
    "line_panels",
    "mode_label",
    "subscript",
    "Claim",
    "claims_table",
    "claims_markdown",
]

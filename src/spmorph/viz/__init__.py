"""Pictures: off-screen renders (PNG), plots, and self-contained interactive HTML viewers.

The only subpackage that imports plotting libraries; PyVista and matplotlib
(and markdown-it-py, for ``report.html``) are imported lazily, inside the functions that draw
(``pip install "spmorph[viz]"``).
"""

from ..spectral.bases import harmonic_basis
from .figures import draw, draw_figures
from .html import viewer_html, write_viewer
from .plots import error_contour, error_plot, spectrum_plot, staircase_plot
from .render import CAMERAS, DISPLAYS, display_transform, grid, level_set_segments, render, save_png
from .report import report_html, write_report_html

__all__ = [
    "draw",
    "draw_figures",
    "report_html",
    "write_report_html",
    "harmonic_basis",
    "render",
    "grid",
    "display_transform",
    "level_set_segments",
    "save_png",
    "CAMERAS",
    "DISPLAYS",
    "viewer_html",
    "write_viewer",
    "spectrum_plot",
    "error_plot",
    "error_contour",
    "staircase_plot",
]

"""The study framework: tidy tables, figure specs drawn to files, ``spmorph study`` writing a folder."""

from __future__ import annotations

import json

import numpy as np
import pytest

from extras import require
from spmorph import errors, shapes
from spmorph.cli.study import write_study
from spmorph.studies import (
    BarFigure,
    ContourFigure,
    LineFigure,
    MeshFigure,
    Series,
    StudyResult,
    Table,
    ViewerSpec,
    markdown_table,
)


def test_table_is_tidy_and_checked():
    t = Table.from_rows("errors", ["method", "h", "error"],
                        [("cotan", 0.1, 0.5), ("heat", 0.1, 0.7), ("heat", 0.2, 0.9)])
    assert t.header == ("method", "h", "error") and t.n_rows == 3
    assert t.where(method="heat").column("error").tolist() == [0.7, 0.9]
    with pytest.raises(errors.ArrayShapeError, match="different lengths"):
        Table("bad", {"a": [1, 2], "b": [1]})
    with pytest.raises(errors.ArrayShapeError, match="row 1 has 1 values for 2 columns"):
        Table.from_rows("bad", ["a", "b"], [(1, 2), (3,)])
    with pytest.raises(errors.ArrayShapeError, match="one length"):
        Series("s", [1, 2], [1])


def test_markdown_table_formats_floats():
    assert markdown_table(["a", "b"], [("x", 0.123456)]).splitlines() == ["| a | b |", "|---|---|",
                                                                          "| x | 0.123 |"]


def test_write_study_draws_every_kind_of_figure(tmp_path):
    require("matplotlib", "viz")
    sphere = shapes.icosphere(2)
    x = np.array([1.0, 2.0, 4.0])
    figures = (
        LineFigure("lines", "t", "h", "error", (Series("a", x, x**2), Series("b", x, x)), logx=True,
                   logy=True, reference_slopes=(1.0,)),
        LineFigure("linear", "t", "x", "y", (Series("a", x, -x),)),
        BarFigure("bars", "t", ("pinkall", "meyer"), {"rmse": [0.1, 0.2], "psnr": [30.0, 31.0]}),
        ContourFigure("contour", "t", np.arange(1, 4.0), np.array([100.0, 200.0]), np.full((2, 3), 0.05),
                      levels=(0.01, 0.1)),
        MeshFigure("maps", "t", (sphere,), ((sphere.vertices[:, 0], sphere.vertices[:, 1]),),
                   cell_size=(64, 64)),
        ViewerSpec("viewer", "t", sphere, {"x": sphere.vertices[:, 0]}),
    )
    result = StudyResult("toy", (Table("t", {"a": [1, 2]}),), figures, "# Toy\n", {"k": 3})
    written = write_study(result, tmp_path)
    names = sorted(p.name for p in written)
    assert names == sorted(["t.csv", "lines.png", "linear.png", "bars.png", "contour.png", "maps.png",
                            "viewer.html", "parameters.json", "report.md", "report.html"])
    for p in written:
        assert p.stat().st_size > 0
    assert (tmp_path / "t.csv").read_text() == "a\n1\n2\n"
    assert json.loads((tmp_path / "parameters.json").read_text()) == {"study": "toy", "k": 3}
    with pytest.raises(errors.ArrayShapeError, match="2 rows but 3 meshes"):
        MeshFigure("bad", "t", (sphere,) * 3, ((None,), (None,)))

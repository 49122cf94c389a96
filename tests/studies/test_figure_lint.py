"""The figure lint: every figure of every study (quick configuration) can be read on its own.

Each specification needs a title, a caption that says what is shown and how
to read it, labelled axes or a labelled colour bar for every colour-mapped
render, and at most eight series per axes unless it uses small multiples
(:func:`spmorph.studies.figure_problems`).  The specifications are built for
all five studies; a representative few are drawn, and one study is written
whole to check that its report.html shows every PNG it wrote.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from extras import missing_extra_skips
from spmorph import shapes
from spmorph.cli import build_parser
from spmorph.cli._common import ProgressBar
from spmorph.cli.study import STUDIES, write_study
from spmorph.studies import (
    BarFigure,
    ContourFigure,
    LineFigure,
    MeshFigure,
    Series,
    StudyResult,
    ViewerSpec,
    figure_problems,
    line_panels,
)
from spmorph.studies.results import MAX_SERIES_PER_AXES

NAMES = [m.NAME for m in STUDIES]


@pytest.fixture(scope="session")
def quick_results(tmp_path_factory: pytest.TempPathFactory) -> dict[str, StudyResult]:
    """Every study's StudyResult in its --quick configuration (built, not drawn)."""
    out = tmp_path_factory.mktemp("lint")
    results = {}
    for module in STUDIES:
        args = build_parser().parse_args(["study", module.NAME, "--quick", "--out", str(out / module.NAME)])
        with missing_extra_skips():  # the robustness study decimates with VTK (the viz extra)
            results[module.NAME] = module.run(args, lambda done, total, message: None)
    return results


def test_the_lint_finds_what_is_missing() -> None:
    x = np.arange(1.0, 4.0)
    crowded = LineFigure("crowded", "t", "x", "y", tuple(Series(f"s{i}", x, x + i) for i in range(9)),
                         caption="nine curves on one axes cannot be told apart by colour and line style")
    assert figure_problems(crowded) == ["crowded: 9 series on one axes, more than 8; split them into panels "
                                        "(Series.panel)"]
    split = LineFigure("split", "t", "x", "y",
                       tuple(Series(f"s{i}", x, x + i, panel=f"p{i // 5}") for i in range(9)),
                       caption="nine curves in two panels of at most five, which can be told apart")
    assert figure_problems(split) == []
    ico = shapes.icosphere(0)
    unbarred = MeshFigure("maps", "t", (ico,), ((np.zeros(12),),),
                          caption="a colour-mapped render without a bar label")
    assert figure_problems(unbarred) == ["maps: the shared colour bar has no label (colorbar_label)"]
    rows = MeshFigure("rows", "t", (ico,), ((np.zeros(12),), (np.ones(12),)), colorbar="rows",
                      colorbar_label="one",
                      caption="one colour bar per row needs one label per row, here two")
    assert figure_problems(rows) == ["rows: one colour bar per row needs 2 labels; got 'one'"]
    colours = MeshFigure("colours", "t", (ico,), ((np.zeros((12, 3)),),),
                         caption="a mesh's own colours need no colour bar at all")
    assert figure_problems(colours) == []
    terse = BarFigure("bars", "t", ("a",), {"v": [1.0]}, caption="short")
    assert figure_problems(terse) == [
        "bars: the caption 'short' is too short to say what is shown and how to read it", "bars: no y label"]
    unlabelled = LineFigure("u", "t", "x", "y", (Series("a", x, x), Series("", x, x)),
                            caption="one of two curves has no name in the legend, so it cannot be read")
    assert figure_problems(unlabelled) == ["u: an unlabelled series among 2"]


@pytest.mark.parametrize("study", NAMES)
@pytest.mark.slow
def test_every_figure_of_every_study_passes_the_lint(quick_results: dict[str, StudyResult],
                                                     study: str) -> None:
    result = quick_results[study]
    assert result.figures, f"{study} has no figures"
    problems = [p for spec in result.figures for p in figure_problems(spec)]
    assert problems == []
    names = [spec.name for spec in result.figures]
    assert len(names) == len(set(names)), "two figures would write one file"
    tables = {t.name for t in result.output_tables()}
    for spec in result.figures:
        assert set(spec.tables) <= tables, (spec.name, spec.tables)  # the tables a figure names exist
        if isinstance(spec, LineFigure):
            for _, series in line_panels(spec):
                assert len({s.label for s in series}) <= MAX_SERIES_PER_AXES


@pytest.mark.slow
def test_the_studies_key_comparisons_are_drawn(quick_results: dict[str, StudyResult]) -> None:
    accuracy = {s.name: s for s in quick_results["accuracy"].figures}
    for name in (n for n in accuracy if n.startswith("density_")):
        labels = {s.label for s in accuracy[name].series}
        assert {"heat", "heat-voronoi"} <= labels and any(label.startswith("cotan") for label in labels)
    for name in (n for n in accuracy if n.startswith("convergence_")):
        assert accuracy[name].reference_labels == ("O(ē)", "O(ē²)")  # slopes in the axis's own variable
    maps = accuracy["error_maps"]
    cameras = {str(o["camera"]) for o in maps.column_options}
    assert len(cameras) == 2  # every map from the equator and from a pole
    splitting = next(s for s in quick_results["eigenspaces"].figures if s.name == "splitting")
    assert len({s.label for s in splitting.series}) == 3  # one legend entry per method, styled alike
    renders = [s for s in quick_results["sharpening"].figures if isinstance(s, MeshFigure)]
    assert renders and all(min(s.cell_size) >= 160 for s in renders)


@pytest.mark.slow
def test_a_representative_subset_is_drawn(quick_results: dict[str, StudyResult], tmp_path: Path) -> None:
    from PIL import Image

    from spmorph.viz import draw

    kinds: dict[type, object] = {}
    for result in quick_results.values():
        for spec in result.figures:
            if isinstance(spec, MeshFigure) and MeshFigure in kinds:
                continue
            key = (type(spec), bool(isinstance(spec, LineFigure) and len(line_panels(spec)) > 1))
            kinds.setdefault(key, spec)
    assert {k[0] for k in kinds} >= {LineFigure, MeshFigure, ContourFigure, BarFigure}
    for spec in kinds.values():
        path = draw(spec, tmp_path)
        if not isinstance(spec, ViewerSpec):
            with Image.open(path) as png:
                assert png.format == "PNG" and min(png.size) > 100


@pytest.mark.slow
def test_a_written_study_shows_every_png_in_report_html(quick_results: dict[str, StudyResult], tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    result = quick_results["symmetry"]
    write_study(result, tmp_path, ProgressBar("figures"))
    n = len(result.figures)
    lines = capsys.readouterr().err.splitlines()  # the figures' progress: always the first and the last
    assert lines[0].startswith(f"figures [1/{n} ") and lines[-1].startswith(f"figures [{n}/{n} ")
    page = (tmp_path / "report.html").read_text(encoding="utf-8")
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert len(pngs) == sum(not isinstance(s, ViewerSpec) for s in result.figures)
    for name in pngs:
        assert f'<a href="{name}">{name}</a>' in page
    assert len(re.findall("data:image/png;base64,", page)) == len(pngs)
    for spec in result.figures:
        body = re.search(rf'<figure id="figure-{re.escape(spec.name)}">(.*?)</figure>', page, re.S)
        assert body is not None and "<figcaption>" in body.group(1)


def test_the_demo_figures_pass_the_lint() -> None:
    from spmorph import eigs, laplacian
    from spmorph.studies.demo import demo_figures

    sphere, torus = shapes.icosphere(3), shapes.torus(1.0, 0.4)
    spec = eigs(laplacian(sphere, "cotan", mass="mixed"), k=16)
    figures = demo_figures(sphere, spec, shapes.sphere_spectrum(16), torus, eigs(laplacian(torus), k=21),
                           cell=120, torus_cell=140)
    assert [p for f in figures for p in figure_problems(f)] == []
    modes = next(f for f in figures if f.name == "sphere_eigenfunctions")
    assert "real spherical harmonics" in modes.caption  # the canonical basis is said
    assert modes.cell_titles[0] == ("Y₁,₋₁ ∝ y", "Y₁,₀ ∝ z", "Y₁,₁ ∝ x")

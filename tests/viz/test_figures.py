"""Figure specifications drawn: styles tell series apart, ticks do not collide, titles and captions show."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("matplotlib", reason="the viz extra (matplotlib) is not installed")
from PIL import Image  # noqa: E402

from spmorph import shapes  # noqa: E402
from spmorph.studies import BarFigure, ContourFigure, LineFigure, MeshFigure, Series  # noqa: E402
from spmorph.viz import draw  # noqa: E402
from spmorph.viz.figures import PALETTE, plot_figure, series_styles  # noqa: E402

CAPTION = "What the figure shows and how to read it, in one sentence or two."


def _legend_texts(fig):
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    return [t.get_text() for legend in legends for t in legend.get_texts()]


def _tick_boxes(fig, axis):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    labels = [t for t in (axis.get_ticklabels(which="both")) if t.get_visible() and t.get_text()]
    return [t.get_window_extent(renderer) for t in labels]


def _overlaps(boxes):
    return [(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1 :] if a.overlaps(b)]


def test_eight_labels_get_eight_colours_line_styles_and_markers():
    styles = series_styles([f"s{i}" for i in range(8)])
    colours, lines, markers = zip(*styles.values(), strict=True)
    assert len(set(colours)) == len(set(map(str, lines))) == len(set(markers)) == 8
    assert set(colours) == set(PALETTE)
    more = series_styles([f"s{i}" for i in range(16)])
    assert len({(c, str(ls)) for c, ls, _ in more.values()}) == 16  # past eight: still no two alike


def test_series_sharing_a_label_share_a_style_and_one_legend_entry():
    x = np.arange(5.0)
    series = [Series("burago", x, x + i) for i in range(6)] + [Series("cotan", x, x - i) for i in range(6)]
    fig = plot_figure(LineFigure("f", "t", "ε", "λ", tuple(series), caption=CAPTION))
    lines = fig.axes[0].lines
    assert len(lines) == 12
    assert len({(line.get_color(), line.get_linestyle()) for line in lines[:6]}) == 1
    assert lines[0].get_color() != lines[6].get_color()
    assert _legend_texts(fig) == ["burago", "cotan"]
    legend_colours = [h.get_color() for h in fig.axes[0].get_legend().legend_handles]
    assert legend_colours == [lines[0].get_color(), lines[6].get_color()]  # the legend matches the lines


def test_panels_draw_small_multiples_with_shared_axes_and_one_legend():
    x = np.geomspace(0.01, 1.0, 6)
    series = tuple(
        Series(op, x, x**a, panel=f"n = {n}") for n in (100, 200, 400, 800) for a, op in ((1, "a"), (2, "b"))
    )
    fig = plot_figure(LineFigure("f", "t", "h", "error", series, logx=True, logy=True, caption=CAPTION))
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in shown] == ["n = 100", "n = 200", "n = 400", "n = 800"]
    assert len({ax.get_ylim() for ax in shown}) == 1  # shared scales
    assert _legend_texts(fig) == ["a", "b"]


@pytest.mark.parametrize(("lo", "hi"), [(0.1, 0.6), (0.095, 0.13), (1e-6, 3e2), (2.0, 9.0)])
def test_log_tick_labels_do_not_collide(lo, hi):
    x = np.geomspace(lo, hi, 7)
    fig = plot_figure(
        LineFigure("f", "t", "x", "y", (Series("a", x, x),), logx=True, logy=True, caption=CAPTION)
    )
    ax = fig.axes[0]
    for axis in (ax.xaxis, ax.yaxis):
        boxes = _tick_boxes(fig, axis)
        assert len(boxes) >= 2, "at least two labelled ticks"
        assert not _overlaps(boxes)


def test_index_axes_have_integer_ticks():
    x = np.arange(1, 11, dtype=float)
    fig = plot_figure(LineFigure("f", "t", "eigenvalue index", "λ", (Series("a", x, x**2),), caption=CAPTION))
    ax = fig.axes[0]
    lo, hi = ax.get_xlim()
    ticks = [t for t in ax.get_xticks() if lo <= t <= hi]
    assert ticks and all(float(t).is_integer() for t in ticks)


def test_equal_aspect_and_point_names():
    spec = LineFigure("e", "t", "MDS 1", "MDS 2", (Series("a", [0, 10, 0], [0, 0, 1], linestyle="none",
                                                          point_labels=("p", "q", "r")),), aspect="equal",
                      caption=CAPTION)
    fig = plot_figure(spec)
    ax = fig.axes[0]
    fig.canvas.draw()
    assert ax.get_aspect() == 1.0
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    box = ax.get_window_extent()
    assert (x1 - x0) / box.width == pytest.approx((y1 - y0) / box.height, rel=0.02)  # one unit, one length
    assert sorted(t.get_text() for t in ax.texts) == ["p", "q", "r"]


def test_reference_slopes_take_the_axis_variable():
    e = np.array([0.4, 0.2, 0.1, 0.05])
    fig = plot_figure(
        LineFigure(
            "c",
            "t",
            "mean edge length ē",
            "error",
            (Series("cotan", e, e**2),),
            logx=True,
            logy=True,
            reference_slopes=(1.0, 2.0),
            reference_labels=("O(ē)", "O(ē²)"),
            caption=CAPTION,
        )
    )
    assert _legend_texts(fig) == ["cotan", "O(ē)", "O(ē²)"]


def test_the_png_carries_title_and_caption_and_wraps_a_long_title(tmp_path):
    x = np.arange(1.0, 6.0)
    short = draw(LineFigure("short", "Short", "x", "y", (Series("a", x, x),)), tmp_path)
    long_title = (
        "A title long enough that it would run off the edge of the figure if it were not wrapped " * 2
    )
    long = draw(LineFigure("long", long_title, "x", "y", (Series("a", x, x),), caption=CAPTION * 3), tmp_path)
    a, b = np.asarray(Image.open(short)), np.asarray(Image.open(long))
    assert a.shape[1] == b.shape[1]  # same width: the title wrapped instead of widening or clipping
    assert b.shape[0] > a.shape[0] + 80  # two more title lines and the caption
    bottom = b[-40:]
    assert np.any(np.all(bottom < 80, axis=2))  # the caption is ink at the bottom


def test_every_kind_of_spec_is_drawn(tmp_path):
    sphere = shapes.icosphere(2)
    specs = (
        BarFigure("bars", "t", ("a", "b"), {"x": [1.0, 2.0], "y": [2.0, 1.0]}, ylabel="v", caption=CAPTION),
        ContourFigure("contour", "t", np.arange(1, 4.0), np.array([100.0, 200.0]), np.full((2, 3), 0.05),
                      levels=(0.01, 0.1), xlabel="i", ylabel="n", colorbar_label="error", caption=CAPTION),
        MeshFigure("maps", "Maps", (sphere,), ((sphere.vertices[:, 0],),), cell_size=(80, 80),
                   colorbar_label="x coordinate", caption=CAPTION),
    )
    for spec in specs:
        path = draw(spec, tmp_path)
        with Image.open(path) as png:
            assert png.format == "PNG" and png.size[0] > 80


def test_the_mds_embedding_has_equal_axes_and_names_its_points(tmp_path):
    from spmorph.batch import embedding_figure
    from spmorph.studies import figure_problems

    Y = np.array([[0.0, 0.0], [4.0, 0.1], [1.0, 2.0], [3.0, -1.0]])
    spec = embedding_figure(["a", "b", "c", "d"], ["x", "x", "y", "y"], Y)
    assert spec.aspect == "equal" and figure_problems(spec) == []
    assert sorted(n for s in spec.series for n in s.point_labels) == ["a", "b", "c", "d"]
    fig = plot_figure(spec)
    assert fig.axes[0].get_aspect() == 1.0 and _legend_texts(fig) == ["x", "y"]
    assert sorted(t.get_text() for t in fig.axes[0].texts) == ["a", "b", "c", "d"]
    assert draw(spec, tmp_path).name == "embedding.png"

"""matplotlib plots: the figures hold the data that was passed, the PNGs the asked size."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import spmorph
from spmorph import errors, shapes

pytest.importorskip("matplotlib", reason="the viz extra (matplotlib) is not installed")
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.contour import ContourSet  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from PIL import Image  # noqa: E402

from spmorph.viz.plots import (  # noqa: E402
    DEFAULT_ERROR_LEVELS,
    error_contour,
    error_plot,
    spectrum_plot,
    staircase_plot,
)

K = 16


@pytest.fixture(scope="module")
def spectra():
    """Cotan spectra (k = 16) of icospheres with 42, 162 and 642 vertices."""
    return [spmorph.eigs(spmorph.laplacian(shapes.icosphere(level)), k=K) for level in (1, 2, 3)]


@pytest.fixture(scope="module")
def exact():
    return shapes.sphere_spectrum(K)


def _png_size(path):
    with Image.open(path) as png:
        assert png.format == "PNG"
        return png.size, np.asarray(png.convert("RGB"))


def _data_lines(ax):
    return [line for line in ax.lines if line.get_gid() != "reference-slope"]


# -- spectrum_plot -----------------------------------------------------------------
def test_spectrum_plot_draws_the_eigenvalues_against_their_index(spectra):
    spec = spectra[1]
    fig = spectrum_plot(spec)
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    (line,) = ax.lines
    np.testing.assert_array_equal(line.get_xdata(), np.arange(K))
    np.testing.assert_array_equal(line.get_ydata(), spec.eigenvalues)
    assert line.get_label() == "cotan, n = 162"
    assert ax.get_legend() is None  # one spectrum, nothing to tell apart


def test_spectrum_plot_several_meshes_and_the_exact_staircase(spectra, exact):
    labels = ["42", "162", "642"]
    fig = spectrum_plot(spectra, labels=labels, exact=exact)
    ax = fig.axes[0]
    assert len(ax.lines) == 4
    for line, spec in zip(ax.lines[:3], spectra, strict=True):
        np.testing.assert_array_equal(line.get_ydata(), spec.eigenvalues)
        assert line.get_linestyle() == "-" and line.get_marker() == "o"
    ref = ax.lines[3]
    np.testing.assert_array_equal(ref.get_ydata(), exact)
    assert ref.get_linestyle() == "--" and ref.get_drawstyle() == "steps-mid"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == labels + ["exact"]
    # the finest mesh is closest to l(l+1)
    gaps = [np.abs(line.get_ydata() - exact).max() for line in ax.lines[:3]]
    assert gaps == sorted(gaps, reverse=True)


def test_spectrum_plot_accepts_plain_arrays_of_different_lengths():
    a, b = shapes.sphere_spectrum(9), shapes.sphere_spectrum(4).tolist()
    fig = spectrum_plot([a, b])
    ys = [line.get_ydata() for line in fig.axes[0].lines]
    np.testing.assert_array_equal(ys[0], a)
    np.testing.assert_array_equal(ys[1], b)
    # a plain list of numbers is one spectrum, a 2-D array one per row
    assert len(spectrum_plot([0.0, 2.0, 2.0]).axes[0].lines) == 1
    assert len(spectrum_plot(np.tile(a, (3, 1))).axes[0].lines) == 3


@pytest.mark.parametrize("how", ["mass", "area", "first", "none"])
def test_spectrum_plot_normalizes_like_the_spectrum(spectra, how):
    fig = spectrum_plot(spectra[:2], normalization=how)
    for line, spec in zip(fig.axes[0].lines, spectra[:2], strict=True):
        np.testing.assert_allclose(line.get_ydata(), spec.normalized(how))
    assert "lambda" in fig.axes[0].get_ylabel()


def test_spectrum_plot_first_normalization_of_arrays():
    fig = spectrum_plot(np.array([0.0, 2.0, 2.0, 6.0]), normalization="first")
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), [0, 1, 1, 3])


def test_spectrum_plot_png_has_the_asked_size(spectra, exact, tmp_path):
    path = tmp_path / "spectrum.png"
    fig = spectrum_plot(spectra, exact=exact, figsize=(4, 3), dpi=50, path=path)
    size, pixels = _png_size(path)
    assert size == (200, 150)
    assert pixels.min() < 100 and pixels.max() > 240  # something dark drawn on white
    assert [p.name for p in tmp_path.iterdir()] == ["spectrum.png"]  # no temporary file left
    # the default size and resolution: 6.4 x 4 inches at 150 dpi
    spectrum_plot(spectra[0], path=path)
    assert _png_size(path)[0] == (960, 600)
    assert fig.dpi == 50


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"spectra": []}, errors.ArrayShapeError, "spectra is empty"),
        ({"spectra": np.zeros((2, 2, 2))}, errors.ArrayShapeError, "spectra must be 1-D .* or 2-D"),
        ({"spectra": [[0.0, 1.0], [[1.0]]]}, errors.ArrayShapeError, r"spectra\[1\] must be 1-D"),
        ({"spectra": [2.0, 0.0]}, errors.ArrayShapeError, "sorted ascending"),
        ({"spectra": [0.0, np.nan]}, errors.OptionError, "NaN"),
        ({"spectra": "abc"}, errors.ArrayShapeError, "spectra must be an array"),
        ({"spectra": [0.0, 1.0], "labels": ["a", "b"]}, errors.ArrayShapeError, "labels has 2 entries for 1"),
        ({"spectra": [0.0, 1.0], "normalization": "mass"}, errors.OptionError, "needs Spectrum objects"),
        ({"spectra": [0.0, 0.0], "normalization": "first"}, errors.OptionError, "no non-zero eigenvalue"),
        ({"spectra": [0.0, 1.0], "normalization": "log"}, errors.OptionError,
         "unknown normalization 'log'.*'first'"),
        ({"spectra": [0.0, 1.0], "exact": [[1.0]]}, errors.ArrayShapeError, "exact must be 1-D"),
        ({"spectra": [0.0, 1.0], "dpi": 0}, errors.OptionError, "dpi must be a finite number > 0"),
        ({"spectra": [0.0, 1.0], "figsize": (4,)}, errors.OptionError, "figsize must be"),
        ({"spectra": [0.0, 1.0], "figsize": (4, -1)}, errors.OptionError, "figsize height"),
    ],
)
def test_spectrum_plot_rejects_bad_input(kwargs, error, match):
    with pytest.raises(error, match=match):
        spectrum_plot(**kwargs)


def test_spectrum_plot_mass_normalization_needs_the_mass(spectra):
    bare = spmorph.Spectrum(spectra[0].eigenvalues, spectra[0].eigenvectors)
    with pytest.raises(errors.OptionError, match="mass"):
        spectrum_plot(bare, normalization="mass")


# -- error_plot ----------------------------------------------------------------------
H = np.array([0.4, 0.2, 0.1, 0.05])


def test_error_plot_log_axes_curves_and_reference_slopes():
    curves = [H**2, 3 * H, 0.5 * H**1.5]
    fig = error_plot(H, curves, labels=["a", "b", "c"])
    ax = fig.axes[0]
    assert (ax.get_xscale(), ax.get_yscale()) == ("log", "log")
    data = _data_lines(ax)
    assert len(data) == 3 and len(ax.lines) == 5
    for line, e in zip(data, curves, strict=True):
        np.testing.assert_array_equal(line.get_xdata(), H)
        np.testing.assert_array_equal(line.get_ydata(), e)
    refs = [line for line in ax.lines if line.get_gid() == "reference-slope"]
    assert [r.get_label() for r in refs] == ["O(h)", "O(h²)"]
    for ref, slope in zip(refs, (1, 2), strict=True):
        x, y = np.asarray(ref.get_xdata(), float), np.asarray(ref.get_ydata(), float)
        fitted = np.polyfit(np.log(x), np.log(y), 1)[0]
        assert fitted == pytest.approx(slope, abs=1e-12)
        assert x.min() == H.min() and x.max() == H.max()  # spans the data
        # anchored just below the first curve at its fine end (smallest h)
        assert y[np.argmin(x)] == pytest.approx(0.5 * curves[0][-1])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["a", "b", "c", "O(h)", "O(h²)"]
    np.testing.assert_allclose(ax.get_xticks(), np.sort(H))  # the parameter values label the axis


def test_error_plot_with_vertex_counts_of_real_meshes(spectra, exact, tmp_path):
    n = np.array([s.n for s in spectra], dtype=float)
    rel = np.array([np.abs(s.eigenvalues[4:9] - exact[4:9]).max() / 6 for s in spectra])
    path = tmp_path / "errors.png"
    fig = error_plot(
        n, rel, xlabel="vertices", reference_slopes=(-1,), reference_labels=["O(h²)"],
        figsize=(5, 4), dpi=40, path=path,
    )
    ax = fig.axes[0]
    (curve,) = _data_lines(ax)
    np.testing.assert_array_equal(curve.get_ydata(), rel)
    (ref,) = [line for line in ax.lines if line.get_gid() == "reference-slope"]
    x, y = np.asarray(ref.get_xdata(), float), np.asarray(ref.get_ydata(), float)
    assert np.polyfit(np.log(x), np.log(y), 1)[0] == pytest.approx(-1)
    assert ref.get_label() == "O(h²)" and ax.get_xlabel() == "vertices"
    assert _png_size(path)[0] == (200, 160)
    # the cotan eigenvalues converge at about O(h²) = O(1/n)
    rate = np.polyfit(np.log(n), np.log(rel), 1)[0]
    assert -1.3 < rate < -0.7


def test_error_plot_one_parameter_array_per_curve_and_no_references():
    xs = [H, H[:3]]
    es = [H**2, H[:3] ** 2]
    ax = error_plot(xs, es, reference_slopes=None).axes[0]
    assert len(ax.lines) == 2
    np.testing.assert_array_equal(ax.lines[1].get_xdata(), H[:3])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["curve 0", "curve 1"]


def test_error_plot_linear_axes_allow_zeros_and_draw_no_slopes():
    ax = error_plot(H, np.array([0.0, 1.0, 2.0, 3.0]), loglog=False).axes[0]
    assert (ax.get_xscale(), ax.get_yscale()) == ("linear", "linear")
    assert len(ax.lines) == 1 and ax.get_legend() is None


def test_error_plot_fractional_and_negative_slope_labels():
    ax = error_plot(H, H, reference_slopes=(0.5, -2, 3)).axes[0]
    labels = [line.get_label() for line in ax.lines if line.get_gid() == "reference-slope"]
    assert labels == ["$O(h^{0.5})$", "O(h⁻²)", "O(h³)"]


@pytest.mark.parametrize(
    ("args", "kwargs", "error", "match"),
    [
        ((H, H[:3]), {}, errors.ArrayShapeError, "errors has 3 values but its parameter has 4"),
        ((H, [H, H[:2]]), {}, errors.ArrayShapeError, r"errors\[1\] has 2 values"),
        (([H, H, H], [H, H]), {}, errors.ArrayShapeError, "parameter gives 3 arrays for 2 error curves"),
        ((H, [H, -H]), {}, errors.OptionError, r"errors\[1\] must be positive on log axes.*loglog=False"),
        ((H, H * 0), {}, errors.OptionError, "errors must be positive on log axes"),
        ((-H, H), {}, errors.OptionError, "parameter must be positive on log axes"),
        ((H, [1, 2, np.inf, 3]), {}, errors.OptionError, "errors has NaN or infinite values at 1 \\(2\\)"),
        ((H, [H, H]), {"labels": ["one"]}, errors.ArrayShapeError, "labels has 1 entries for 2"),
        (
            (H, H),
            {"reference_slopes": (1, "x")},
            errors.OptionError,
            "reference_slopes must be a finite number",
        ),
        ((H, H), {"reference_labels": ["a"]}, errors.ArrayShapeError, "reference_labels has 1 entries for 2"),
    ],
)
def test_error_plot_rejects_bad_input(args, kwargs, error, match):
    with pytest.raises(error, match=match):
        error_plot(*args, **kwargs)


# -- error_contour ---------------------------------------------------------------------
def _filled(ax):
    (cs,) = [c for c in ax.collections if isinstance(c, ContourSet) and c.filled]
    return cs


def test_error_contour_uses_the_fixed_log_levels(spectra, exact):
    idx = np.arange(1, K)
    n = np.array([s.n for s in spectra], dtype=float)
    rel = np.array([np.abs(s.eigenvalues[1:] - exact[1:]) / exact[1:] for s in spectra])
    fig = error_contour(rel, x=idx, y=n)
    ax, bar = fig.axes
    cs = _filled(ax)
    np.testing.assert_allclose(cs.levels, DEFAULT_ERROR_LEVELS)
    np.testing.assert_allclose(DEFAULT_ERROR_LEVELS[[0, -1]], [1e-4, 1.0])
    assert isinstance(cs.norm, LogNorm) and (cs.norm.vmin, cs.norm.vmax) == (1e-4, 1.0)
    assert cs.extend == "both"
    assert bar.get_ylabel() == "error"
    assert (
        ax.get_yscale() == "log" and ax.get_xlabel() == "eigenvalue index" and ax.get_ylabel() == "vertices"
    )
    np.testing.assert_allclose(ax.get_yticks(), n)  # the resolutions label the axis
    # the same levels whatever the data: a tenfold smaller error keeps the scale
    np.testing.assert_allclose(
        _filled(error_contour(rel / 10, x=idx, y=n).axes[0]).levels, DEFAULT_ERROR_LEVELS
    )


def test_error_contour_custom_levels_and_zero_errors_draw_without_warnings():
    levels = [1e-3, 1e-2, 1e-1]
    Z = np.array([[0.0, 5e-3, 5e-2], [0.0, 2e-3, 0.5]])
    fig = error_contour(Z, x=[0, 1, 2], y=[10, 20], levels=levels, yscale="linear")
    cs = _filled(fig.axes[0])
    np.testing.assert_allclose(cs.levels, levels)
    assert (cs.norm.vmin, cs.norm.vmax) == (1e-3, 1e-1)
    lines = [c for c in fig.axes[0].collections if isinstance(c, ContourSet) and not c.filled]
    np.testing.assert_allclose(lines[0].levels, levels)  # all three lie inside the data range


def test_error_contour_colour_is_logarithmic_in_the_error(tmp_path):
    import matplotlib

    # a constant error of 2e-2 lies in the band [1e-2, 10^-1.5): one colour over the whole axes
    path = tmp_path / "c.png"
    fig = error_contour(
        np.full((3, 4), 2e-2), x=np.arange(4), y=[1, 10, 100], path=path, figsize=(4, 3), dpi=60
    )
    size, pixels = _png_size(path)
    assert size == (240, 180)
    box = fig.axes[0].get_window_extent()
    row, col = int(size[1] - (box.y0 + box.y1) / 2), int((box.x0 + box.x1) / 2)
    band_middle = np.sqrt(1e-2 * 10**-1.5)
    t = LogNorm(1e-4, 1.0)(band_middle)  # 0.5625 on the log scale, 0.0116 on a linear one
    expected = np.array(matplotlib.colormaps["viridis"](t)[:3]) * 255
    np.testing.assert_allclose(pixels[row, col], expected, atol=3)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"errors": np.ones((3, 2))}, errors.ArrayShapeError, r"shape \(len\(y\), len\(x\)\) = \(2, 3\)"),
        (
            {"errors": np.ones((1, 3)), "y": [1]},
            errors.ArrayShapeError,
            r"at least 2 × 2 values; got .* \(1, 3\)",
        ),
        ({"errors": -np.ones((2, 3))}, errors.OptionError, "errors must be >= 0"),
        ({"errors": np.full((2, 3), np.nan)}, errors.OptionError, "errors has NaN"),
        ({"x": [0, 2, 1]}, errors.OptionError, "x must be strictly increasing"),
        ({"y": [5, 5]}, errors.OptionError, "y must be strictly increasing"),
        ({"y": [0, 5]}, errors.OptionError, "y must be positive on a log axis"),
        ({"levels": [1e-2, 1e-3]}, errors.OptionError, "levels must be strictly increasing"),
        ({"levels": [0, 1e-3]}, errors.OptionError, "levels must be positive"),
        ({"levels": [1e-3]}, errors.OptionError, "levels needs at least 2"),
        ({"yscale": "symlog"}, errors.OptionError, "unknown yscale"),
        ({"cmap": "no-such-map"}, errors.OptionError, "unknown colormap"),
    ],
)
def test_error_contour_rejects_bad_input(kwargs, error, match):
    args = {"errors": np.full((2, 3), 1e-2), "x": [0, 1, 2], "y": [10, 40]} | kwargs
    with pytest.raises(error, match=match):
        error_contour(args.pop("errors"), **args)


# -- staircase_plot ---------------------------------------------------------------------
def test_staircase_plot_draws_one_step_curve_per_resolution(spectra, exact, tmp_path):
    n = [s.n for s in spectra]
    path = tmp_path / "stairs.png"
    fig = staircase_plot(spectra, resolutions=n, exact=exact, path=path, figsize=(5, 4), dpi=30)
    ax = fig.axes[0]
    assert len(ax.lines) == 4
    for line, spec in zip(ax.lines[:3], spectra, strict=True):
        np.testing.assert_array_equal(line.get_xdata(), np.arange(K))
        np.testing.assert_array_equal(line.get_ydata(), spec.eigenvalues)
        assert line.get_drawstyle() == "steps-mid"
    assert ax.lines[3].get_linestyle() == "--"
    np.testing.assert_array_equal(ax.lines[3].get_ydata(), exact)
    assert len({tuple(line.get_color()) for line in ax.lines[:3]}) == 3  # one colour per resolution
    legend = ax.get_legend()
    assert legend.get_title().get_text() == "vertices"
    assert [t.get_text() for t in legend.get_texts()] == ["42", "162", "642", "exact"]
    assert _png_size(path)[0] == (150, 120)
    # the sphere's degenerate eigenspaces are flat treads: l = 1 is three equal values
    assert np.ptp(ax.lines[2].get_ydata()[1:4]) < 1e-6


def test_staircase_plot_colours_follow_resolution_not_order(spectra):
    fwd = staircase_plot(spectra, resolutions=[42, 162, 642]).axes[0].lines
    rev = staircase_plot(spectra[::-1], resolutions=[642, 162, 42]).axes[0].lines
    assert fwd[0].get_color() == rev[2].get_color() and fwd[2].get_color() == rev[0].get_color()


def test_staircase_plot_offset_shifts_each_set(spectra):
    ax = staircase_plot(spectra, resolutions=[1, 2, 3], offset=5.0, normalization="first").axes[0]
    for r, (line, spec) in enumerate(zip(ax.lines, spectra, strict=True)):
        np.testing.assert_allclose(line.get_ydata(), spec.normalized("first") + 5.0 * r)
    assert "shifted" in ax.get_ylabel()


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"resolutions": [1, 2]}, errors.ArrayShapeError, "resolutions has 2 values for 3 eigenvalue sets"),
        ({"resolutions": [1, 2, np.nan]}, errors.OptionError, "resolutions has NaN"),
        ({"offset": np.inf}, errors.OptionError, "offset must be a finite number"),
        ({"normalization": "max"}, errors.OptionError, "unknown normalization"),
    ],
)
def test_staircase_plot_rejects_bad_input(spectra, kwargs, error, match):
    args = {"resolutions": [42, 162, 642]} | kwargs
    with pytest.raises(error, match=match):
        staircase_plot(spectra, **args)


def test_staircase_plot_rejects_unsorted_arrays():
    with pytest.raises(errors.ArrayShapeError, match=r"eigenvalue_sets\[1\] must be sorted ascending"):
        staircase_plot([[0.0, 1.0], [1.0, 0.0]], resolutions=[1, 2])


# -- imports ----------------------------------------------------------------------------
@pytest.mark.slow
def test_matplotlib_is_imported_lazily_and_pyplot_never(tmp_path):
    code = (
        "import sys\n"
        "import spmorph.viz.plots as p\n"
        "assert 'matplotlib' not in sys.modules, 'imported at module level'\n"
        "p.error_contour([[1e-3, 1e-2], [1e-2, 1e-1]], x=[0, 1], y=[1, 2], "
        f"path={str(tmp_path / 'x.png')!r})\n"
        "p.staircase_plot([[0.0, 2.0]], resolutions=[1])\n"
        "assert 'matplotlib' in sys.modules\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot was imported'\n"
    )
    proc = subprocess.run(
        [sys.executable, "-W", "error", "-c", code], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0, proc.stderr


def test_missing_matplotlib_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(errors.MissingDependencyError, match=r"spmorph\[viz\]"):
        spectrum_plot([0.0, 2.0])

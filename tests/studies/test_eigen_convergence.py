"""The finite-element part of the accuracy study: its numbers are the operators' own, its figures readable."""

from __future__ import annotations

import numpy as np
import pytest

import spmorph
from spmorph import shapes
from spmorph.studies.eigen_convergence import VARIANTS, ConvergenceConfig, eigen_convergence, rate_of, surface

SMALL = ConvergenceConfig(eigenvalues=8, max_dofs=700, refinements=4, coarser_reference=2)


@pytest.fixture(scope="module")
def small():
    return eigen_convergence(SMALL, surfaces=(surface("sphere"), surface("torus")))


@pytest.mark.slow
def test_rows_are_the_operators_own_errors(small):
    tables, _, _ = small
    data = tables[0]
    row = data.where(surface="sphere", variant="P2 curved (exact surface)", refinement=2)
    mesh = shapes.icosphere(2)
    op = spmorph.laplacian(mesh, "fem", order=2, project=shapes.sphere_projection())
    lam = spmorph.eigs(op, 9).eigenvalues[1:]
    exact = shapes.sphere_spectrum(9)[1:]
    assert float(row.column("max_rel_error")[0]) == pytest.approx(np.max(np.abs(lam - exact) / exact),
                                                                  rel=1e-9)
    assert int(row.column("dofs")[0]) == op.n
    assert set(data.column("surface")) == {"sphere", "torus"}
    # the torus's reference is a P3 solve, stated as such, with an estimate of its own error
    ref = tables[2].where(surface="torus")
    source = ref.column("source")[0]
    assert ref.n_rows == 8 and "P3 curved" in source and "estimated" in source
    assert tables[2].where(surface="sphere").column("source")[0] == "exact l(l+1)"


@pytest.mark.slow
def test_rates_order_the_variants_as_the_theory_does(small):
    tables, _, _ = small
    # small meshes (up to 700 dofs): the rates are pre-asymptotic, but curved P2 beats h² clearly
    assert rate_of(tables, "sphere", "P2 curved (exact surface)") > 3.5
    assert rate_of(tables, "sphere", "P1 (cotan, FEM mass)") == pytest.approx(2.0, abs=0.3)
    assert rate_of(tables, "sphere", "P2 flat") < 3.0


@pytest.mark.slow
def test_figures_have_titles_captions_axes_and_distinct_series(small, tmp_path):
    pytest.importorskip("matplotlib", reason="the viz extra (matplotlib) is not installed")
    from spmorph.viz import draw
    from spmorph.viz.figures import plot_figure

    _, figures, report = small
    assert [f.name for f in figures] == ["eigen_convergence_sphere", "eigen_convergence_torus"]
    for fig in figures:
        assert fig.title and fig.caption and fig.xlabel == "degrees of freedom"
        assert "relative error" in fig.ylabel
        assert fig.logx and fig.logy
        assert len({s.color for s in fig.series}) == len(fig.series)
        assert len({str(s.linestyle) for s in fig.series}) == len(fig.series)
        assert len({s.label for s in fig.series}) == len(fig.series) == len(VARIANTS)
        assert f"{fig.name}.png" in report and fig.caption in report
    # the drawn figure: log-log axes, labels, and a legend that matches the series in colour and dashes
    path = draw(figures[0], tmp_path)
    assert path.stat().st_size > 0
    fig = plot_figure(figures[0])  # what draw puts under the title and above the caption
    ax = fig.axes[0]
    assert ax.get_xscale() == ax.get_yscale() == "log"
    assert ax.get_xlabel() == figures[0].xlabel and ax.get_ylabel() == figures[0].ylabel
    legend = ax.get_legend() or fig.legends[0]  # beside the axes when the series are many
    assert [t.get_text() for t in legend.get_texts()] == [s.label for s in figures[0].series]
    handles = legend.legend_handles
    assert len({h.get_color() for h in handles}) == len(handles)
    assert len({str(h.get_linestyle()) + str(h._dash_pattern) for h in handles}) == len(handles)

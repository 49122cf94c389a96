"""The demo study: the numbers it reports against the exact sphere, its figures, and its two reports."""

from __future__ import annotations

import numpy as np

from spmorph import shapes
from spmorph.studies import figure_problems
from spmorph.studies.demo import DemoConfig, demo_study


def test_the_quick_demo_measures_the_sphere_against_its_exact_values():
    run = demo_study(DemoConfig.quick_config(pictures=False))
    refinement = run.result.table("sphere_refinement")
    errors = refinement.column("relative_area_error").astype(float)
    # inscribed icospheres: the area error falls by about 4 per level (O(h²), h halving each level)
    assert np.all(errors[1:-1] / errors[2:] > 3.5)
    assert set(refinement.column("euler_characteristic").tolist()) == {2}
    spectrum = run.result.table("sphere_spectrum")
    np.testing.assert_array_equal(spectrum.column("exact"), shapes.sphere_spectrum(16))  # l(l+1), 2l+1 times
    rel = spectrum.column("relative_error").astype(float)
    assert run.max_relative_error == rel[1:].max() and rel[1:].max() < 0.05  # a 642-vertex icosphere
    np.testing.assert_array_equal(spectrum.column("eigenvalue"), run.spectrum.eigenvalues)
    assert {"icosphere3", "torus", "ellipsoid"} == set(run.surfaces)
    assert run.summary["torus"]["genus"] == 1


def test_the_demo_figures_pass_the_lint_and_the_report_says_what_was_drawn():
    with_pictures = demo_study(DemoConfig.quick_config())
    assert [p for f in with_pictures.result.figures for p in figure_problems(f)] == []
    assert [f.name for f in with_pictures.result.figures][-1] == "viewer"
    assert "![](sphere_eigenfunctions.png)" in with_pictures.result.report
    without = demo_study(DemoConfig.quick_config(pictures=False))
    assert "![](" not in without.result.report and "left out" in without.result.report
    assert without.result.parameters["pictures"] is False

"""The accuracy study: its numbers come from the operators, and `spmorph study accuracy --quick` runs."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import spmorph
from extras import require_command
from spmorph import errors, shapes
from spmorph.cli import main
from spmorph.studies import accuracy_claims as ac
from spmorph.studies.accuracy import (
    DISCRETIZATIONS,
    AccuracyConfig,
    accuracy_study,
    continuous_heat_eigenvalue,
    pole_equator_ratio,
    relative_error,
    sphere_discretization,
)
from spmorph.studies.claims import VERDICTS

TINY = AccuracyConfig(n_points=300, sizes=(300, 600), h_factors=(0.5, 1.0, 2.0, 4.0), eig_points=0,
                      geodesic_points=0, curvature_level=2, density_kinds=("fibonacci", "latlon", "random"),
                      fem_max_dofs=0, valence_points=162, valence_flips=(0.0, 0.1), cost_points=2000)


@pytest.fixture(scope="module")
def tiny():
    return accuracy_study(TINY)


def test_discretizations():
    sizes = {k: sphere_discretization(k, 2000, seed=1).n_vertices for k in DISCRETIZATIONS}
    k = round(math.sqrt(2000 / 2))   # latlon_sphere(k, 2k) has 2 + (k - 1) 2k vertices
    nu = round(math.sqrt(1998 / 10))  # the geodesic sphere of frequency ν has 10ν² + 2
    assert sizes == {"latlon": 2 + (k - 1) * 2 * k, "latlon-grid": 2 + (k - 1) * 2 * k,
                     "icosphere": 10 * nu * nu + 2, "fibonacci": 2000, "random": 2000}
    for k in DISCRETIZATIONS:
        m = sphere_discretization(k, 500)
        assert m.is_closed and np.allclose(np.linalg.norm(m.vertices, axis=1), 1.0)
    with pytest.raises(errors.OptionError, match="'latlon', 'latlon-grid'"):
        sphere_discretization("cube", 100)


def test_the_two_latlon_triangulations_share_points_and_cotan_stiffness_but_not_areas():
    """Every lat-long quad is cocircular, so its diagonal's cotan weight is 0 whichever diagonal splits it."""
    hull, grid = (sphere_discretization(k, 2000) for k in ("latlon", "latlon-grid"))
    np.testing.assert_array_equal(hull.vertices, grid.vertices)
    a, b = (spmorph.laplacian(m, "cotan", mass="mixed") for m in (hull, grid))
    assert abs(a.stiffness - b.stiffness).max() < 1e-12
    # the mixed areas depend on the triangles
    assert np.abs(a.mass.diagonal() - b.mass.diagonal()).max() > 1e-6


def test_pole_equator_ratio():
    m = shapes.latlon_sphere(20, 40)
    z = np.abs(m.vertices[:, 2])
    assert pole_equator_ratio(m, np.ones(m.n_vertices)) == pytest.approx(1.0)
    field = np.where(z > 0.95, 3.0, 1.0)  # three times larger at the poles
    assert pole_equator_ratio(m, field) == pytest.approx(3.0)
    with pytest.raises(errors.OptionError, match="no vertex"):
        pole_equator_ratio(shapes.icosphere(0), np.ones(12))


def test_relative_error_norms():
    assert relative_error(np.array([2.0, 1.0]), np.array([1.0, 1.0])) == pytest.approx(math.sqrt(0.5))
    assert relative_error(np.array([2.0, 1.0]), np.array([1.0, 1.0]),
                          np.array([3.0, 1.0])) == pytest.approx(math.sqrt(0.75))


def test_continuous_heat_eigenvalue_closed_form():
    """Degree 1 with chords has the closed form 2(1 − e^{−1/h}(1 + 1/h)) (the Funk–Hecke integral by hand)."""
    for h in (0.01, 0.3, 1.0):
        assert continuous_heat_eigenvalue(1, h) == pytest.approx(2 * (1 - math.exp(-1 / h) * (1 + 1 / h)),
                                                                 rel=1e-9)
    # small h, chords: relative bias −(l−1)(l+2)h/2 (Taylor expansion of P_l at 1: P_l'(1) = l(l+1)/2,
    # P_l''(1) = (l−1)l(l+1)(l+2)/8, moments ∫ s^k e^{−s/2h} ds); arcs: about twice that at l = 2
    for deg in (2, 3, 4):
        bias = continuous_heat_eigenvalue(deg, 1e-3) / (deg * (deg + 1)) - 1
        assert bias == pytest.approx(-(deg - 1) * (deg + 2) * 1e-3 / 2, rel=0.02)
    arc_bias = continuous_heat_eigenvalue(2, 1e-3, "great-circle") / 6 - 1
    ratio = arc_bias / (continuous_heat_eigenvalue(2, 1e-3) / 6 - 1)
    assert 1.8 < ratio < 2.2  # great-circle distances: about twice the chord bias at l = 2 (expansion above)


def test_tables_hold_the_operators_own_errors(tiny):
    """A row of the errors table equals op.apply of spmorph.laplacian, recomputed here."""
    t = tiny.table("errors")
    mesh = sphere_discretization("latlon", TINY.n_points)
    exact = shapes.sphere_laplacian_of_x_squared(mesh.vertices)
    x2 = mesh.vertices[:, 0] ** 2
    for method in ("heat", "heat-voronoi"):
        row = t.where(discretization="latlon", operator=method, function="x^2", h_rule=False)
        h, err = float(row.column("h")[2]), float(row.column("error_vertex")[2])
        assert err == pytest.approx(relative_error(spmorph.laplacian(mesh, method, h=h).apply(x2), exact),
                                    rel=1e-9)
        rule = t.where(discretization="latlon", operator=method, function="x^2", h_rule=True)
        assert float(rule.column("error_vertex")[0]) == pytest.approx(
            relative_error(spmorph.laplacian(mesh, method).apply(x2), exact), rel=1e-9)
    cot = t.where(discretization="latlon", operator="cotan", function="x^2")
    assert float(cot.column("error_vertex")[0]) == pytest.approx(
        relative_error(spmorph.laplacian(mesh, "cotan", mass="mixed").apply(x2), exact), rel=1e-12)
    assert set(t.column("discretization")) == set(DISCRETIZATIONS)


def test_study_contents(tiny):
    names = {t.name for t in tiny.tables}
    assert names == {"errors", "regions", "density", "optimal_h", "h_fit", "convergence", "valence", "cost",
                     "eigenvalues", "geodesic", "curvature"}
    curv = tiny.table("curvature")
    gb = curv.where(quantity="K").column("gauss_bonnet_residual").astype(float)
    assert np.abs(gb).max() < 1e-9   # Gauss–Bonnet is exact for every closed mesh of the check
    conv = tiny.table("convergence")
    assert set(conv.column("operator")) >= {"cotan", "heat (default rule)", "heat-voronoi (optimal h)"}
    figs = {f.name for f in tiny.figures}
    assert {"laplacian_x2", "error_maps", "wireframes", "poles", "valence", "cost", "optimal_h",
            "density_random", "convergence_random"} <= figs
    assert {f"error_vs_h_{k}" for k in DISCRETIZATIONS} <= figs
    assert "## The lat-long points: Delaunay or grid" in tiny.report


def test_valence_experiment_keeps_the_points_and_spreads_the_valences(tiny):
    t = tiny.table("valence")
    spread = [float(v) for v in t.where(operator="heat").column("valence_std")]
    # flips spread the valences (the geodesic sphere has 12 of valence 5, the rest 6)
    assert spread[0] < spread[1]
    assert set(t.column("operator")) == {"cotan", "heat", "heat-voronoi"}


def test_cost_rises_with_h(tiny):
    t = tiny.table("cost")
    nz = t.column("nonzeros").astype(int)
    assert np.all(np.diff(nz) > 0) and np.all(np.diff(t.column("bytes").astype(int)) > 0)


def test_the_ledger_covers_the_reports_claims_with_computed_verdicts(tiny):
    claims = tiny.claims
    where = {c.location for c in claims}
    for place in ("Fig. 4 text", "Fig. 5 text, first bullet", "Fig. 5 text, second bullet",
                  "Fig. 5 text, third bullet", "Fig. 5 text, fourth bullet", "Fig. 7 (left) text",
                  "Fig. 7 (right) text", "Quantitative comparisons, second paragraph",
                  "Summary after Fig. 7"):
        assert place in where, place
    assert all(c.verdict in VERDICTS and c.test and c.measured for c in claims)
    assert len(claims) >= 25
    ledger = tiny.full_report()
    assert ledger.index("## Claims ledger") < ledger.index("## The spheres")


# -- the claim tests, fed numbers where they must pass, fail and partly pass
# ---------------------------------------
def test_always_more_accurate_than_the_other_two():
    """The issue's numbers: heat-voronoi at its best h beat cotan on Fibonacci spheres at every density."""
    cot = {"1k": 0.02, "4k": 0.01}
    passes = ac.cotan_always_best(cot, {"1k": 0.04, "4k": 0.02}, {"1k": 0.03, "4k": 0.015})
    fails = ac.cotan_always_best(cot, {"1k": 0.01, "4k": 0.005}, {"1k": 0.01, "4k": 0.005})
    # only heat is beaten
    partly = ac.cotan_always_best(cot, {"1k": 0.04, "4k": 0.02}, {"1k": 0.015, "4k": 0.007})
    assert (passes.verdict, fails.verdict, partly.verdict) == ("reproduced", "not reproduced",
                                                               "partly reproduced")
    assert partly.counterexamples == ("1k vs heat-voronoi", "4k vs heat-voronoi")


def test_similar_means_a_factor_of_one_and_a_half():
    # cotan 0.028 against heat 0.0136 on the Delaunay lat-long sphere: 2.06x, not similar
    assert ac.latlon_cotan_similar_to_heat({"8k": 0.028}, {"8k": 0.0136}).verdict == "not reproduced"
    assert ac.latlon_cotan_similar_to_heat({"8k": 0.012}, {"8k": 0.0136}).verdict == "reproduced"
    assert ac.latlon_cotan_similar_to_heat({"1k": 0.012, "8k": 0.028},
                                           {"1k": 0.0136, "8k": 0.0136}).verdict == "partly reproduced"


def test_little_impact_means_ten_percent():
    # the random-sphere numbers (0.0303 vs 0.0280, 7.6 %) are "little impact"
    assert ac.random_voronoi_little_impact({"8k": 0.0280}, {"8k": 0.0303}).verdict == "reproduced"
    assert ac.random_voronoi_little_impact({"8k": 0.0280}, {"8k": 0.0350}).verdict == "not reproduced"


def test_pole_claims_need_a_ratio_beyond_similar():
    assert ac.cotan_pole_errors(40.0).verdict == "reproduced"
    assert ac.cotan_pole_errors(1.27).verdict == "not reproduced"  # the grid split: poles barely worse
    assert ac.heat_no_pole_errors(1.03).verdict == "reproduced"
    assert ac.heat_no_pole_errors(2.4).verdict == "not reproduced"


def test_valley_and_density_dependent_optimum():
    h = [1.0, 2.0, 4.0, 8.0]
    valley = ac.valley_in_h({"1k": (h, [0.4, 0.2, 0.3, 0.5]), "4k": (h, [0.4, 0.2, 0.1, 0.05])})
    # the minimum at an end
    assert valley.verdict == "partly reproduced" and valley.counterexamples == ("4k",)
    # not monotone after it
    assert ac.valley_in_h({"1k": (h, [0.4, 0.2, 0.25, 0.2])}).verdict == "not reproduced"
    assert ac.optimum_depends_on_density({"1k": 0.01, "4k": 0.005, "16k": 0.002}).verdict == "reproduced"
    assert ac.optimum_depends_on_density({"1k": 0.01, "4k": 0.01}).verdict == "not reproduced"


def test_consistency_is_the_spread_over_the_near_uniform_spheres():
    consistent = {"cotan": {"ico": 0.001, "fib": 0.0012}, "heat": {"ico": 0.01, "fib": 0.02}}
    assert ac.cotan_more_consistent(consistent).verdict == "reproduced"
    measured = {"cotan": {"ico": 0.00104, "fib": 0.00805}, "heat": {"ico": 0.00957, "fib": 0.0163}}
    assert ac.cotan_more_consistent(measured).verdict == "not reproduced"


def test_valence_claims():
    spread = {"0": 0.07, "10": 1.1, "30": 1.9}
    sensitive = {"0": {"heat": 0.017, "heat-voronoi": 0.010}, "10": {"heat": 0.029, "heat-voronoi": 0.011},
                 "30": {"heat": 0.037, "heat-voronoi": 0.013}}
    assert ac.heat_sensitive_to_valence(sensitive, spread).verdict == "reproduced"
    assert ac.voronoi_attenuates_valence(sensitive, spread).verdict == "reproduced"
    flat = {"0": {"heat": 0.017, "heat-voronoi": 0.010}, "10": {"heat": 0.0175, "heat-voronoi": 0.012},
            "30": {"heat": 0.02, "heat-voronoi": 0.03}}
    assert ac.heat_sensitive_to_valence(flat, spread).verdict == "partly reproduced"  # 3 % then 18 %
    assert ac.voronoi_attenuates_valence(flat, spread).verdict == "not reproduced"


def test_visual_similarity_threshold():
    ok = ac.visual_similarity({"latlon": {"cotan": 0.28, "heat": 0.05}}, 6.0)  # below 5 % of the range 6
    bad = ac.visual_similarity({"latlon": {"cotan": 0.31, "heat": 0.05}}, 6.0)
    assert ok.verdict == "reproduced" and bad.verdict == "partly reproduced"
    assert bad.counterexamples == ("latlon: cotan",)


def test_existential_and_cost_claims():
    assert ac.voronoi_helps_somewhere({"a": (0.02, 0.01, 0.01, 0.005)}).verdict == "reproduced"
    assert ac.voronoi_helps_somewhere({"a": (0.02, 0.01, 0.01, 0.02)}).verdict == "not reproduced"
    grows = ac.large_neighbourhoods_cost([1, 2, 4], [10, 20, 40], [100, 200, 400], [0.01, 0.02, 0.04])
    assert grows.verdict == "reproduced"
    saturates = ac.large_neighbourhoods_cost([1, 2, 4], [10, 20, 20], [100, 200, 200], [0.01, 0.011, 0.012])
    assert saturates.verdict == "not reproduced"
    assert ac.chords_fine_for_small_h({}, {}).verdict == "not testable"


def test_bad_configuration():
    with pytest.raises(errors.OptionError, match="density kind"):
        accuracy_study(AccuracyConfig(density_kinds=("cube",)))
    with pytest.raises(errors.OptionError, match="h_factors"):
        accuracy_study(AccuracyConfig(h_factors=(0.0, 1.0)))


@pytest.mark.slow
def test_cli_quick_end_to_end(tmp_path, capsys):
    require_command("study")
    out = tmp_path / "acc"
    assert main(["study", "accuracy", "--quick", "--out", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    for name in ("report.md", "errors.csv", "density.csv", "curvature.csv", "eigenvalues.csv", "geodesic.csv",
                 "error_maps.png", "error_vs_h_random.png", "optimal_h.png", "parameters.json",
                 "eigen_convergence.csv", "eigen_rates.csv", "eigen_reference.csv",
                 "eigen_convergence_sphere.png", "eigen_convergence_torus.png",
                 "eigen_convergence_ellipsoid.png"):
        assert (out / name).stat().st_size > 0, name
    with open(out / "errors.csv") as f:
        rows = list(csv.DictReader(f))
    assert {r["operator"] for r in rows} == {"cotan", "heat", "heat-voronoi"}
    assert all(0 < float(r["error_vertex"]) < 10 for r in rows)
    # refuses to overwrite without --force
    assert main(["study", "accuracy", "--quick", "--out", str(out)]) == 1

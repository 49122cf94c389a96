"""The accuracy study: its numbers are the operators' own, and `spmorph study accuracy --quick` runs end to end."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import spmorph
from spmorph import errors, shapes
from spmorph.cli import main
from spmorph.studies.accuracy import (
    DISCRETIZATIONS,
    AccuracyConfig,
    accuracy_study,
    continuous_heat_eigenvalue,
    relative_error,
    sphere_discretization,
)

TINY = AccuracyConfig(n_points=300, sizes=(300, 600), h_factors=(0.5, 1.0, 2.0, 4.0), eig_points=0, geodesic_points=0,
                      curvature_level=2, density_kinds=("random",), fem_max_dofs=0)


@pytest.fixture(scope="module")
def tiny():
    return accuracy_study(TINY)


def test_discretizations():
    sizes = {k: sphere_discretization(k, 2000, seed=1).n_vertices for k in DISCRETIZATIONS}
    k = round(math.sqrt(2000 / 2))   # latlon_sphere(k, 2k) has 2 + (k - 1) 2k vertices
    assert sizes == {"latlon": 2 + (k - 1) * 2 * k, "icosphere": 2562, "fibonacci": 2000, "random": 2000}
    for k in DISCRETIZATIONS:
        m = sphere_discretization(k, 500)
        assert m.is_closed and np.allclose(np.linalg.norm(m.vertices, axis=1), 1.0)
    with pytest.raises(errors.OptionError, match="'latlon', 'icosphere'"):
        sphere_discretization("cube", 100)


def test_relative_error_norms():
    assert relative_error(np.array([2.0, 1.0]), np.array([1.0, 1.0])) == pytest.approx(math.sqrt(0.5))
    assert relative_error(np.array([2.0, 1.0]), np.array([1.0, 1.0]), np.array([3.0, 1.0])) == pytest.approx(math.sqrt(0.75))


def test_continuous_heat_eigenvalue_closed_form():
    """Degree 1 with chords has the closed form 2(1 − e^{−1/h}(1 + 1/h)) (Funk–Hecke integral done by hand)."""
    for h in (0.01, 0.3, 1.0):
        assert continuous_heat_eigenvalue(1, h) == pytest.approx(2 * (1 - math.exp(-1 / h) * (1 + 1 / h)), rel=1e-9)
    # small h, chords: relative bias −(l−1)(l+2)h/2 (Taylor expansion of P_l at 1: P_l'(1) = l(l+1)/2,
    # P_l''(1) = (l−1)l(l+1)(l+2)/8, moments ∫ s^k e^{−s/2h} ds); arcs: about twice that at l = 2
    for deg in (2, 3, 4):
        bias = continuous_heat_eigenvalue(deg, 1e-3) / (deg * (deg + 1)) - 1
        assert bias == pytest.approx(-(deg - 1) * (deg + 2) * 1e-3 / 2, rel=0.02)
    ratio = (continuous_heat_eigenvalue(2, 1e-3, "great-circle") / 6 - 1) / (continuous_heat_eigenvalue(2, 1e-3) / 6 - 1)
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
        assert err == pytest.approx(relative_error(spmorph.laplacian(mesh, method, h=h).apply(x2), exact), rel=1e-9)
        rule = t.where(discretization="latlon", operator=method, function="x^2", h_rule=True)
        assert float(rule.column("error_vertex")[0]) == pytest.approx(
            relative_error(spmorph.laplacian(mesh, method).apply(x2), exact), rel=1e-9)
    cot = t.where(discretization="latlon", operator="cotan", function="x^2")
    assert float(cot.column("error_vertex")[0]) == pytest.approx(
        relative_error(spmorph.laplacian(mesh, "cotan", mass="mixed").apply(x2), exact), rel=1e-12)
    assert set(t.column("discretization")) == set(DISCRETIZATIONS)


def test_study_contents(tiny):
    names = {t.name for t in tiny.tables}
    assert names == {"errors", "density", "optimal_h", "h_fit", "convergence", "eigenvalues", "geodesic", "curvature"}
    curv = tiny.table("curvature")
    gb = curv.where(quantity="K").column("gauss_bonnet_residual").astype(float)
    assert np.abs(gb).max() < 1e-9   # Gauss–Bonnet is exact for every closed mesh of the check
    conv = tiny.table("convergence")
    assert set(conv.column("operator")) >= {"cotan", "heat (default rule)", "heat-voronoi (optimal h)"}
    figs = {f.name for f in tiny.figures}
    assert {"error_maps", "optimal_h", "density_random", "convergence_random"} <= figs
    assert {f"error_vs_h_{k}" for k in DISCRETIZATIONS} <= figs
    for phrase in ("sensitive to h", "Voronoi weighting", "near-uniform", "Agree"):
        assert phrase in tiny.report


def test_bad_configuration():
    with pytest.raises(errors.OptionError, match="density kind"):
        accuracy_study(AccuracyConfig(density_kinds=("cube",)))
    with pytest.raises(errors.OptionError, match="h_factors"):
        accuracy_study(AccuracyConfig(h_factors=(0.0, 1.0)))


def test_cli_quick_end_to_end(tmp_path, capsys):
    out = tmp_path / "acc"
    assert main(["study", "accuracy", "--quick", "--out", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    for name in ("report.md", "errors.csv", "density.csv", "curvature.csv", "eigenvalues.csv", "geodesic.csv",
                 "error_maps.png", "error_vs_h_random.png", "optimal_h.png", "parameters.json",
                 "eigen_convergence.csv", "eigen_rates.csv", "eigen_reference.csv", "eigen_convergence_sphere.png",
                 "eigen_convergence_torus.png", "eigen_convergence_ellipsoid.png"):
        assert (out / name).stat().st_size > 0, name
    with open(out / "errors.csv") as f:
        rows = list(csv.DictReader(f))
    assert {r["operator"] for r in rows} == {"cotan", "heat", "heat-voronoi"}
    assert all(0 < float(r["error_vertex"]) < 10 for r in rows)
    assert main(["study", "accuracy", "--quick", "--out", str(out)]) == 1   # refuses to overwrite without --force

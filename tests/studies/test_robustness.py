"""The robustness study (Dyer, Zhang & Möller 2007): measurements, claims, and the CLI end to end."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from spmorph.cli import main
from spmorph.errors import MeshError, OptionError
from spmorph.geometry import TriMesh, shapes
from spmorph.studies.robustness import contour_levels, operator_spec, robustness_study


def test_bary_cot_is_more_robust_than_kirchhoff_under_edge_flips():
    """Dyer et al.: an order of magnitude between them; we assert bary-cot < Kirchhoff, measured here."""
    sphere = shapes.icosphere(4)  # 2,562 vertices
    result = robustness_study([("sphere", sphere)], operators=("kirchhoff", "bary-cot"), families=("flips",),
                              flip_fractions=(300 / sphere.n_edges,), k=50, ellipsoid_axes=(), rng=0)
    errors = result.table("errors")
    assert errors.column("parameter").tolist() == [300.0, 300.0]
    mean = dict(zip(errors.column("operator"), errors.column("mean_error"), strict=True))
    assert 0 < mean["bary-cot"] < mean["kirchhoff"]
    # the per-index errors are what the summary says they are
    eig = result.table("eigenvalues").where(family="flips", operator="bary-cot")
    assert np.isclose(np.mean(eig.column("relative_error")), mean["bary-cot"])
    lam, ref = eig.column("eigenvalue"), eig.column("reference")
    assert np.allclose(eig.column("relative_error"), np.abs(lam - ref) / ref)


@pytest.fixture(scope="module")
def small_study():
    return robustness_study([("ico", shapes.icosphere(3))], operators=("kirchhoff", "bary-cot", "fem"),
                            fractions=(0.7, 0.45), flip_fractions=(0.02, 0.05), k=12,
                            ellipsoid_axes=(1.59, 1.65), ellipsoid_level=3, render=False, rng=1)


def test_study_tables_and_figures(small_study):
    r = small_study
    names = [t.name for t in r.tables]
    assert names == ["eigenvalues", "errors", "timings", "eigenvectors", "ellipsoid", "ellipsoid_matching", "claims"]
    errors = r.table("errors")
    assert set(errors.column("family")) == {"quadric", "random", "flips"}
    assert errors.n_rows == 3 * 3 * 2  # operators x families x levels
    # decimated meshes have the asked vertex counts (within the decimation tolerance)
    dec = errors.where(family="random", operator="fem")
    assert sorted(dec.column("n_vertices").tolist()) == [round(0.45 * 642), round(0.7 * 642)]
    # fem eigenvalues of coarser meshes lie above the fine ones (a Rayleigh-Ritz bound on nested spaces,
    # and what the paper found); the study's measurement reports it
    claims = {c: (m, a) for c, m, a in r.table("claims").rows()}
    assert any(c.startswith("fem") for c in claims)
    vec = r.table("eigenvectors")
    assert np.all(vec.column("mean_overlap") <= 1 + 1e-9) and np.all(vec.column("max_angle_deg") >= 0)
    timings = r.table("timings")
    assert np.all(timings.column("seconds") > 0) and np.all(timings.column("min_angle") > 0)
    figure_names = [f.name for f in r.figures]
    assert len(figure_names) == len(set(figure_names))
    assert {"flip_errors", "timings", "ellipsoid_eigenvalues"} <= set(figure_names)
    contours = [f for f in r.figures if f.name.startswith("contour_")]
    assert contours and all(f.levels == contour_levels() and f.scale == "linear" for f in contours)
    assert contour_levels() == (0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1)
    assert "## The paper's claims" in r.report and "bary-cot" in r.report


def test_the_ellipsoids_swap_two_eigenfunctions(small_study):
    """Dyer et al., figure 1: between a = 1.59 and 1.65 (b = 0.5, c = 0.7) two eigenfunctions change order."""
    match = small_study.table("ellipsoid_matching")
    swapped = [(i, j) for i, j, s in zip(match.column("index"), match.column("matched_index"),
                                         match.column("swapped"), strict=True) if s]
    assert swapped and all((j, i) in swapped for i, j in swapped)
    assert np.all(match.column("overlap") > 0.9)


def test_operator_names():
    assert operator_spec("bary-cot") == ("cotan", {"mass": "barycentric"})
    assert operator_spec("kirchhoff") == ("kirchhoff", {})
    assert operator_spec("cotan") == ("cotan", {})  # any registered method, with its defaults
    with pytest.raises(OptionError, match="unknown operator"):
        operator_spec("qslim")
    with pytest.raises(OptionError, match="family"):
        robustness_study([("s", shapes.icosphere(2))], families=("subdivision",))
    two = shapes.icosphere(2)
    pair = TriMesh(np.vstack([two.vertices, two.vertices + 3.0]), np.vstack([two.faces, two.faces + two.n_vertices]))
    with pytest.raises(MeshError, match="2 connected components"):
        robustness_study([("pair", pair)], k=5)


def test_cli_quick_run(tmp_path):
    out = tmp_path / "study"
    code = main(["study", "robustness", "--quick", "--operators", "bary-cot,kirchhoff", "--no-ellipsoids",
                 "--families", "quadric,flips",
                 "--out", str(out)])
    assert code == 0
    assert (out / "report.md").read_text().startswith("# Spectral robustness")
    with open(out / "errors.csv") as f:
        rows = list(csv.DictReader(f))
    assert {r["operator"] for r in rows} == {"bary-cot", "kirchhoff"}
    assert (out / "flip_errors.png").stat().st_size > 0 and (out / "parameters.json").exists()
    # a second run refuses to overwrite without --force
    assert main(["study", "robustness", "--quick", "--families", "flips", "--out", str(out)]) == 1

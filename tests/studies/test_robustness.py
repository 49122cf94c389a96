"""The robustness study (Dyer, Zhang & Möller 2007): measurements, verdicts per mesh, the CLI."""

from __future__ import annotations

import csv
from dataclasses import replace

import numpy as np
import pytest

from extras import missing_extra_skips, require_command
from spmorph.cli import main
from spmorph.errors import MeshError, OptionError
from spmorph.geometry import TriMesh, shapes
from spmorph.studies.robustness import (
    RobustnessConfig,
    _flip_claims,
    _Run,
    contour_levels,
    error_ridges,
    operator_spec,
    robustness_study,
    sphere_mesh,
)

SMALL = RobustnessConfig(operators=("kirchhoff", "bary-cot"), families=("flips",), spheres=(),
                         ellipsoid_axes=())


def test_bary_cot_is_more_robust_than_kirchhoff_under_edge_flips():
    """Dyer et al.: an order of magnitude between them; we assert bary-cot < Kirchhoff, measured here."""
    sphere = shapes.icosphere(4)  # 2,562 vertices
    result = robustness_study([("sphere", sphere)],
                              replace(SMALL, flip_fractions=(300 / sphere.n_edges,), k=50))
    errors = result.table("errors")
    assert errors.column("parameter").tolist() == [300.0, 300.0]
    mean = dict(zip(errors.column("operator"), errors.column("mean_error"), strict=True))
    assert 0 < mean["bary-cot"] < mean["kirchhoff"]
    # the per-index errors are what the summary says they are
    eig = result.table("eigenvalues").where(family="flips", operator="bary-cot")
    assert np.isclose(np.mean(eig.column("relative_error")), mean["bary-cot"])
    lam, ref = eig.column("eigenvalue"), eig.column("reference")
    assert np.allclose(eig.column("relative_error"), np.abs(lam - ref) / ref)
    # the ledger judges the order-of-magnitude claim with its literal threshold, per mesh
    claim = next(c for c in result.claims if "order of magnitude" in c.claim)
    assert "≥ 10" in claim.test and claim.measured.startswith("sphere: median")


def _fake_run(ratios: dict[str, float]) -> _Run:
    """A run with one flip count per mesh, where Kirchhoff's errors are ``ratio`` times bary-cot's."""
    k = 4
    run = _Run(k, ["kirchhoff", "bary-cot"], {}, [], {}, {}, {}, {}, {}, [], [])
    for mesh, ratio in ratios.items():
        run.n_vertices[(mesh, "input", 1.0)] = 100
        run.n_vertices[(mesh, "flips", 10.0)] = 100
        run.inputs[mesh] = shapes.icosphere(1)
        for op, err in (("bary-cot", 0.01), ("kirchhoff", 0.01 * ratio)):
            run.errors[(mesh, "flips", 10.0, op)] = np.full(k, err)
            run.signed[(mesh, "flips", 10.0, op)] = np.full(k, err)
    return run


def test_one_mesh_contradicting_a_claim_makes_it_partly_reproduced_and_names_that_mesh():
    claims = _flip_claims(_fake_run({"hand": 25.0, "spot": 3.0, "bob": 12.0}))
    order = next(c for c in claims if "order of magnitude" in c.claim)
    assert order.verdict == "partly reproduced" and order.counterexamples == ("spot",)
    assert "spot: median 3.0" in order.measured
    # the "consistently and significantly" claim (a ratio of at least 1.5 in 90 % of the cases) holds for all
    # three
    significant = next(c for c in claims if "significantly" in c.claim)
    assert significant.verdict == "reproduced"
    none = next(c for c in _flip_claims(_fake_run({"spot": 2.0})) if "order of magnitude" in c.claim)
    assert none.verdict == "not reproduced" and none.counterexamples == ("spot",)


def test_error_ridges_and_valleys():
    ridges, valleys = error_ridges(np.array([1.0, 1.4, 1.0, 3.0, 1.0, 1.0, 0.5, 1.0]))
    assert ridges.tolist() == [3]  # 1.4 is not 1.5x its neighbours
    assert valleys.tolist() == [6]


def test_sphere_family_members():
    assert [sphere_mesh("icosphere", n).n_vertices for n in (600, 2500, 10000)] == [642, 2562, 10242]
    a, b = sphere_mesh("random", 500, seed=1), sphere_mesh("random", 500, seed=1)
    assert a.n_vertices == 500 and np.array_equal(a.vertices, b.vertices)
    assert np.allclose(np.linalg.norm(sphere_mesh("fibonacci", 300).vertices, axis=1), 1.0)
    with pytest.raises(OptionError, match="sphere kind"):
        sphere_mesh("latlon", 500)


@pytest.fixture(scope="module")
def small_study():
    cfg = RobustnessConfig(operators=("kirchhoff", "bary-cot", "fem"), fractions=(0.7, 0.45),
                           flip_fractions=(0.02, 0.05), k=12, spheres=(("icosphere", 162), ("fibonacci", 300),
                                                                      ("fibonacci", 600)),
                           sphere_reference=("icosphere", 2562), ellipsoid_axes=(1.59, 1.65),
                           ellipsoid_level=3, render=False, seed=1)
    with missing_extra_skips():  # its decimations are VTK's (the viz extra)
        return robustness_study([("ico", shapes.icosphere(3))], cfg)


@pytest.mark.slow
def test_study_tables_and_figures(small_study):
    r = small_study
    names = [t.name for t in r.tables]
    assert names == ["eigenvalues", "errors", "timings", "timing_table", "ridges", "eigenvectors",
                     "ellipsoid", "ellipsoid_matching"]
    assert [t.name for t in r.output_tables()][0] == "claims"  # the ledger first
    errors = r.table("errors")
    assert set(errors.column("family")) == {"quadric", "random", "flips", "icosphere", "fibonacci"}
    assert errors.where(dataset="ico").n_rows == 3 * 3 * 2  # operators x families x levels
    # decimated meshes have the asked vertex counts (within the decimation tolerance)
    dec = errors.where(dataset="ico", family="random", operator="fem")
    assert sorted(dec.column("n_vertices").tolist()) == [round(0.45 * 642), round(0.7 * 642)]
    # the sphere family is measured against the reference sphere, not against itself
    spheres = errors.where(dataset="sphere")
    assert sorted(set(spheres.column("n_vertices").tolist())) == [162, 300, 600]
    vec = r.table("eigenvectors")
    assert np.all(vec.column("mean_overlap") <= 1 + 1e-9) and np.all(vec.column("max_angle_deg") >= 0)
    timings = r.table("timings")
    assert np.all(timings.column("seconds") > 0) and np.all(timings.column("min_angle") > 0)
    table = r.table("timing_table")
    assert table.column("operator").tolist() == ["kirchhoff", "bary-cot", "fem"]
    assert table.header[1:] == ("ico (642 vertices)", "sphere (2562 vertices)")
    figure_names = [f.name for f in r.figures]
    assert len(figure_names) == len(set(figure_names))
    assert {"flip_errors", "timings", "ellipsoid_eigenvalues", "kirchhoff_ridges", "staircase_ico_quadric",
            "staircase_sphere_fibonacci", "contour_ico_flips_kirchhoff",
            "contour_sphere_fibonacci_fem"} <= set(figure_names)
    contours = [f for f in r.figures if f.name.startswith("contour_")]
    assert contours and all(f.levels == contour_levels() and f.scale == "linear" for f in contours)
    flips = next(f for f in contours if f.name == "contour_ico_flips_kirchhoff")
    assert flips.ylabel == "number of edge flips" and flips.y.tolist() == sorted(flips.y.tolist())
    assert contour_levels() == (0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1)


@pytest.mark.slow
def test_the_ledger_judges_fem_above_and_bary_cot_below_per_group(small_study):
    """The fem eigenvalues of coarser meshes lie above the fine ones.

    A Rayleigh-Ritz bound, and the paper's finding; the verdict is computed from the signed errors of the
    eigenvalues table, group by group.
    """
    claim = next(c for c in small_study.claims if c.claim.startswith("The eigenvalues of fem"))
    signed = small_study.table("eigenvalues")
    groups = {}
    for d, f, o, s in zip(signed.column("dataset"), signed.column("family"), signed.column("operator"),
                          signed.column("signed_error"), strict=True):
        if o == "fem" and f not in ("input", "flips"):
            groups.setdefault((d, f), []).append(s > 0)
    shares = {g: np.mean(v) for g, v in groups.items()}
    expected = "reproduced" if all(s >= 0.9 for s in shares.values()) else "partly reproduced"
    assert claim.verdict in (expected, "not reproduced")
    for (d, f), s in shares.items():
        label = f"{f} spheres" if d == "sphere" else f"{d} ({f})"
        assert f"{label} {s:.0%}" in claim.measured
    verdicts = {c.verdict for c in small_study.claims}
    assert verdicts <= {"reproduced", "partly reproduced", "not reproduced", "not testable"}


@pytest.mark.slow
def test_the_ellipsoids_swap_two_eigenfunctions(small_study):
    """Dyer et al., figure 1: between a = 1.59 and 1.65 (b = 0.5, c = 0.7) two eigenfunctions change order."""
    match = small_study.table("ellipsoid_matching")
    swapped = [(i, j) for i, j, s in zip(match.column("index"), match.column("matched_index"),
                                         match.column("swapped"), strict=True) if s]
    assert swapped and all((j, i) in swapped for i, j in swapped)
    assert np.all(match.column("overlap") > 0.9)
    claim = next(c for c in small_study.claims if "ellipsoids" in c.claim)
    assert claim.verdict == ("reproduced" if any(3 <= min(s) and max(s) <= 5 for s in swapped) else "not "
                             "reproduced")


def test_operator_names_and_bad_input():
    assert operator_spec("bary-cot") == ("cotan", {"mass": "barycentric"})
    assert operator_spec("kirchhoff") == ("kirchhoff", {})
    assert operator_spec("cotan") == ("cotan", {})  # any registered method, with its defaults
    with pytest.raises(OptionError, match="unknown operator"):
        operator_spec("qslim")
    with pytest.raises(OptionError, match="family"):
        robustness_study([("s", shapes.icosphere(2))], replace(SMALL, families=("subdivision",)))
    with pytest.raises(OptionError, match="flip criterion"):
        robustness_study([("s", shapes.icosphere(2))], replace(SMALL, flip_criterion="delaunay"))
    with pytest.raises(OptionError, match="at least one mesh"):
        robustness_study([], SMALL)
    two = shapes.icosphere(2)
    pair = TriMesh(np.vstack([two.vertices, two.vertices + 3.0]),
                   np.vstack([two.faces, two.faces + two.n_vertices]))
    with pytest.raises(MeshError, match="2 connected components"):
        robustness_study([("pair", pair)], replace(SMALL, k=5))


@pytest.mark.slow
def test_cli_quick_run(tmp_path):
    require_command("study")
    out = tmp_path / "study"
    code = main(["study", "robustness", "--quick", "--operators", "bary-cot,kirchhoff", "--no-ellipsoids",
                 "--no-sphere-family", "--families", "quadric,flips", "--flip-criterion", "min-angle",
                 "--out", str(out)])
    assert code == 0
    report = (out / "report.md").read_text()
    assert report.startswith("# Spectral robustness") and "## Claims ledger" in report
    assert "new angles ≥ 2°" in report  # the flip test that was asked for
    with open(out / "errors.csv") as f:
        rows = list(csv.DictReader(f))
    assert {r["operator"] for r in rows} == {"bary-cot", "kirchhoff"}
    with open(out / "claims.csv") as f:
        ledger = list(csv.DictReader(f))
    assert ledger and list(ledger[0]) == ["seed", "location", "claim", "test", "measured", "verdict"]
    assert (out / "flip_errors.png").stat().st_size > 0 and (out / "parameters.json").exists()
    # a second run refuses to overwrite without --force
    assert main(["study", "robustness", "--quick", "--families", "flips", "--out", str(out)]) == 1

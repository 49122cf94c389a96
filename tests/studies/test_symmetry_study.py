"""The symmetry study and the ``spmorph study symmetry`` and ``spmorph symmetry`` commands."""

from __future__ import annotations

import csv
from dataclasses import replace

import numpy as np
import pytest

import spmorph
from extras import require_command
from spmorph.cli import main
from spmorph.errors import NotAFaceScanWarning, OptionError
from spmorph.geometry import Plane, controlled_asymmetry, shapes, synthetic_face
from spmorph.studies import symmetry_claims as sc
from spmorph.studies.claims import VERDICTS
from spmorph.studies.symmetry import SymmetryConfig, symmetry_study

SMALL = SymmetryConfig(levels=(0, 10), k=4, variants=0, synthetic=False, compare_operator=None)


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def study():
    """A small face with its variants, the generated face's family and heat beside cotan: every part runs."""
    cfg = SymmetryConfig(levels=(0, 6, 20), k=6, variants=2, synthetic_resolution=8)
    return symmetry_study(synthetic_face(10, holes=True), cfg, face_name="synthetic")


def test_study_tables_and_figures(study):
    r = study
    templates = r.table("templates")
    assert templates.column("template").tolist() == ["synthetic + 2 variants", "synthetic",
                                                     "synthetic_face(8, holes=True) + 2 variants"]
    assert templates.column("faces_averaged").tolist() == [3, 1, 3]
    summary = r.table("summary").where(template="synthetic + 2 variants")
    idx = summary.column("spectral_asymmetry_index")
    assert idx[0] < 1e-14 and np.all(np.diff(idx) > 0)
    base = summary.column("baseline_rms")
    assert base[0] < 1e-12 and np.all(np.diff(base) > 0)
    eig = r.table("eigenvalues")
    assert eig.n_rows == 3 * 6 and np.all(eig.where(level_percent=0.0).column("relative_shift") == 0.0)
    scores = r.table("scores").where(level_percent=0.0).column("score")
    assert np.allclose(np.abs(scores), 1.0, atol=1e-9)
    figs = {f.name: f for f in r.figures}
    grid, deformed = figs["eigenfunctions"], figs["eigenfunctions_deformed"]
    assert len(grid.fields) == 6 and all(len(row) == 3 for row in grid.fields)  # rows φ1..φ6, columns levels
    # rows levels, each on its face
    assert len(deformed.meshes) == 3 and all(len(row) == 6 for row in deformed.fields)
    assert not np.allclose(deformed.meshes[2].vertices, deformed.meshes[0].vertices)
    assert grid.render_options["display"] == "quarter-root" and grid.render_options["nodal"] is True
    moved = figs["displacement"].fields[0][0]
    left = figs["displacement"].meshes[0].vertices[:, 0] > 0
    assert np.all(moved[~left] == 0.0) and moved[left].max() > 0  # the Fig. 8 colouring: the right side stays
    ops = r.table("operators")
    assert set(ops.column("quantity")) == {"eigenvalue", "eigenfunction overlap", "spectral asymmetry index"}


def test_the_ledger_judges_every_claim_it_makes(study):
    verdicts = {c.claim: c.verdict for c in study.claims}
    assert all(v in VERDICTS for v in verdicts.values())
    swaps = [c for c in study.claims if "change places" in c.claim]
    assert [c.verdict for c in swaps] == ["not testable", "not testable"]  # k = 6 does not reach φ10
    template = "Averaging the faces with their mirrored copies gives a perfectly symmetric template."
    assert verdicts[template] == "reproduced"
    plain = next(c for c in study.claims if c.location == "Fig. 8 text")
    assert plain.verdict == "reproduced"  # the default is the report's plain scaling
    banded = symmetry_study(synthetic_face(10, holes=True), SymmetryConfig(
        levels=(0, 20), k=4, variants=0, synthetic=False, compare_operator=None, band=0.2))
    assert next(c for c in banded.claims if c.location == "Fig. 8 text").verdict == "not reproduced"


def test_closed_meshes_get_a_warning_and_faces_do_not():
    with pytest.warns(NotAFaceScanWarning, match="open face scans.*closed"):
        symmetry_study(shapes.random_sphere(300, rng=1), SMALL)
    # a face raises nothing (pytest turns any warning into an error here)
    symmetry_study(synthetic_face(8, holes=True), SMALL)


def test_study_on_a_resampled_face():
    cfg = SymmetryConfig(levels=(0, 20), k=4, correspondence="resample", variants=0, synthetic_resolution=8,
                         compare_operator=None)
    r = symmetry_study(synthetic_face(10, holes=True), cfg)
    # the resampled face and the generated one beside it (paired by its mirrored closest points, which its
    # mirror-symmetric triangulation makes an exact involution): both templates exactly symmetric
    templates = r.table("templates")
    assert "resampled" in r.parameters["face"] and templates.n_rows == 2
    assert templates.column("connectivity").tolist() == ["mirrored", "mirrored"]
    for name in templates.column("template"):
        idx = r.table("summary").where(template=name).column("spectral_asymmetry_index")
        assert idx[0] < 1e-14 < idx[1], name


def test_the_config_checks_every_field():
    assert SymmetryConfig(levels=[0, 2.5]).levels == (0.0, 2.5)
    assert SymmetryConfig().cell_size == (220, 220) and SymmetryConfig.quick_config(seed=3).seed == 3
    bad = [
        ({"levels": ()}, "at least one"),
        ({"levels": (2, 6)}, "first must be 0"),
        ({"levels": (0, float("nan"))}, "levels"),
        ({"levels": (0, -100)}, "levels"),
        ({"k": 0}, "k must be"),
        ({"operator": "nope"}, "operator"),
        ({"compare_operator": "nope"}, "compare_operator"),
        ({"correspondence": "dense"}, "correspondence"),
        ({"side": 0}, "side"),
        ({"side": True}, "side"),
        ({"band": 0.0}, "band"),
        ({"band": 1.5}, "band"),
        ({"variants": -1}, "variants"),
        ({"variants": 1.5}, "variants"),
        ({"synthetic": "yes"}, "synthetic"),
        ({"synthetic_resolution": 1}, "synthetic_resolution"),
        ({"seed": -1}, "seed"),
        ({"cell_size": (0, 10)}, "cell_size"),
        ({"cell_size": (10,)}, "cell_size"),
    ]
    for change, message in bad:
        with pytest.raises(OptionError, match=message):
            SymmetryConfig(**change)
    with pytest.raises(OptionError, match="band"):  # replace() checks too
        replace(SymmetryConfig(), band=-0.1)
    options = {"mass": "barycentric"}
    cfg = SymmetryConfig(operator_options=options)
    options["mass"] = "mixed"
    assert cfg.operator_options["mass"] == "barycentric"  # a copy, read-only
    with pytest.raises(TypeError):
        cfg.operator_options["mass"] = "mixed"  # type: ignore[index]


# -- the claim tests, fed numbers where they must pass, fail and partly pass ------------------------------
def test_swap_claims():
    swaps = {"a": [(6.0, 9, 10), (20.0, 11, 12)], "b": [(20.0, 3, 4)]}
    assert sc.swap_found(9, 10, {"a": swaps["a"]}).verdict == "reproduced"
    partly = sc.swap_found(9, 10, swaps)
    assert partly.verdict == "partly reproduced" and partly.counterexamples == ("b",)
    assert sc.swap_found(9, 10, {"b": swaps["b"]}).verdict == "not reproduced"
    assert sc.swap_found(9, 10, swaps, k=6).verdict == "not testable"
    assert sc.swaps_between_close_eigenvalues({}).verdict == "not testable"
    close = sc.swaps_between_close_eigenvalues({"a: φ9↔φ10": (0.01, 0.1), "b: φ3↔φ4": (0.2, 0.1)})
    assert close.verdict == "partly reproduced"


def test_progressive_change_claim():
    levels = (0, 2, 6)
    rising = {"t": [0.0, 1e-4, 1e-3]}
    assert sc.progressive_change(rising, rising, levels).verdict == "reproduced"
    falls = {"t": [0.0, 1e-3, 1e-4]}
    assert sc.progressive_change(rising, falls, levels).verdict == "partly reproduced"
    flat = {"t": [0.0, 0.0, 0.0]}
    assert sc.progressive_change(flat, flat, levels).verdict == "not reproduced"


def test_not_too_different_means_within_a_factor_of_one_and_a_half():
    lam = ([1.0, 2.0], [1.1, 2.2])
    close = sc.diffusion_close_to_cotan({"t": lam}, {"t": {"20 %": (0.016, 0.02)}}, {"t": [0.95, 0.9]})
    assert close.verdict == "reproduced"
    # the measured numbers on the generated face: the index 2.4x cotan's
    far = sc.diffusion_close_to_cotan({"t": lam}, {"t": {"20 %": (0.016, 0.038)}}, {"t": [0.95, 0.9]})
    assert far.verdict == "partly reproduced"
    assert "index at 20 %" in far.measured


def test_exactness_claims():
    assert sc.template_symmetric({"t": 0.0}, {"t": 1e-28}).verdict == "reproduced"
    assert sc.template_symmetric({"t": 1e-3}, {"t": 1e-4}).verdict == "not reproduced"
    assert sc.plain_scaling_exact({"t": (2e-16, 0.0)}, 20).verdict == "reproduced"
    assert sc.plain_scaling_exact({"t": (0.05, 0.0)}, 20).verdict == "not reproduced"
    assert sc.quarter_root_symmetric({"t": 1.0 - 1e-15, "u": 0.9}).verdict == "partly reproduced"


@pytest.mark.slow
def test_study_command_quick(tmp_path, capsys):
    require_command("study")
    out = tmp_path / "study"
    assert main(["study", "symmetry", "--quick", "--out", str(out)]) == 0
    capsys.readouterr()
    for name in ("claims.csv", "templates.csv", "summary.csv", "eigenvalues.csv", "scores.csv", "swaps.csv",
                 "tracking.csv", "operators.csv", "report.md", "eigenfunctions.png",
                 "eigenfunctions_deformed.png", "displacement.png", "eigenvalue_shifts.png",
                 "asymmetry_index.png", "baseline.png", "scores.png", "operators.png"):
        assert (out / name).is_file(), name
    rows = _rows(out / "summary.csv")
    first = rows[0]["template"]
    idx = [float(r["spectral_asymmetry_index"]) for r in rows if r["template"] == first]
    assert len(idx) == 3 and idx[0] < 1e-14 and all(b > a for a, b in zip(idx, idx[1:], strict=False))
    assert {r["verdict"] for r in _rows(out / "claims.csv")} <= set(VERDICTS)
    assert main(["study", "symmetry", "--quick", "--out", str(out)]) == 1  # refuses to clobber
    capsys.readouterr()


def test_symmetry_command(tmp_path, capsys):
    face = synthetic_face(10)
    plane = Plane([1.0, 0.0, 0.0], 0.0)
    paths = []
    for p in (0, 10):
        paths.append(tmp_path / f"face{p}.ply")
        spmorph.write(paths[-1], controlled_asymmetry(face, plane, p))
    out = tmp_path / "asymmetry.csv"
    assert main(["symmetry", *map(str, paths), "-k", "8", "--out", str(out)]) == 0
    rows = _rows(out)
    assert [r["mesh"] for r in rows] == ["face0.ply", "face10.ply"]
    idx = [float(r["spectral_asymmetry_index"]) for r in rows]
    rms = [float(r["baseline_rms"]) for r in rows]
    assert idx[0] < 1e-12 < idx[1] and rms[0] < 1e-9 < rms[1]
    assert abs(abs(float(rows[0]["plane_normal_x"])) - 1) < 1e-9
    assert main(["symmetry", str(paths[0]), "--out", str(paths[0])]) == 1  # never overwrites an input
    capsys.readouterr()


def test_symmetry_command_warns_on_a_closed_mesh(tmp_path, capsys):
    sphere = tmp_path / "sphere.ply"
    spmorph.write(sphere, shapes.random_sphere(300, rng=1))
    meant = "sphere.ply: the symmetry analysis is meant for open face scans"
    with pytest.warns(NotAFaceScanWarning, match=meant):
        assert main(["symmetry", str(sphere), "-k", "4", "--out", str(tmp_path / "s.csv")]) == 0
    capsys.readouterr()


def test_help_shows_examples(capsys):
    import pytest

    for argv in (["symmetry", "--help"], ["study", "symmetry", "--help"]):
        with pytest.raises(SystemExit):
            main(argv)
        assert "spmorph " + " ".join(argv[:-1]) in capsys.readouterr().out.split("example")[-1]

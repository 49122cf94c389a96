"""The command line: exit codes, one-line errors, outputs that are written and never clobbered."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import spmorph
from extras import require
from spmorph import shapes
from spmorph.cli import main
from spmorph.spectral import Spectrum


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture
def sphere_file(tmp_path):
    path = tmp_path / "sphere.ply"
    spmorph.write(path, shapes.icosphere(3))
    return path


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0 and spmorph.__version__ in capsys.readouterr().out


def test_usage_errors_exit_2(capsys):
    for argv in (
        [],
        ["info"],
        ["spectrum", "x.ply"],
        ["nonsense"],
        ["spectrum", "x.ply", "--out", "o", "--mass", "area"],
    ):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
    capsys.readouterr()


def test_help_shows_an_example(capsys):
    from spmorph.cli import COMMANDS
    from spmorph.cli.study import STUDIES

    commands = [[c.__name__.rsplit(".", 1)[-1]] for c in COMMANDS] + [["study", m.NAME] for m in STUDIES]
    assert ["sharpen"] in commands and ["study", "accuracy"] in commands
    for command in commands:
        with pytest.raises(SystemExit) as exc:
            main([*command, "--help"])
        assert exc.value.code == 0
        assert f"spmorph {' '.join(command)}" in capsys.readouterr().out.split("example")[-1], command
    with pytest.raises(SystemExit):
        main(["study", "--help"])
    assert "spmorph study eigenspaces" in capsys.readouterr().out


@pytest.mark.slow
def test_demo_writes_results_and_refuses_to_clobber(tmp_path, capsys):
    for module in ("pyvista", "matplotlib", "markdown_it"):  # its pictures and report.html
        require(module, "viz")
    out = tmp_path / "demo"
    code, stdout, err = run(capsys, "demo", "--out", str(out))
    assert code == 0 and "[6/6" in err  # progress on stderr
    refinement = rows(out / "sphere_refinement.csv")
    assert [int(r["euler_characteristic"]) for r in refinement] == [2] * 7
    errors = [float(r["relative_area_error"]) for r in refinement]
    assert all(a > 3.5 * b for a, b in zip(errors[1:], errors[2:], strict=False))  # area error O(h²)
    spectrum = rows(out / "sphere_spectrum.csv")
    rel = np.array([float(r["relative_error"]) for r in spectrum[1:]])
    assert len(spectrum) == 50 and rel.max() < 6e-3  # l(l+1) on a 10,242-vertex icosphere
    assert Spectrum.load(out / "sphere_spectrum.npz").k == 50
    summary = json.loads((out / "summary.json").read_text())
    assert summary["torus"]["genus"] == 1 and summary["ellipsoid"]["genus"] == 0
    assert spmorph.read(out / "meshes" / "torus.ply").n_faces == 2 * 64 * 32
    from PIL import Image

    for name in ("sphere_spectrum.png", "sphere_eigenfunctions.png", "torus_eigenfunctions.png"):
        with Image.open(out / name) as png:
            assert png.format == "PNG" and min(png.size) > 200
    html = (out / "viewer.html").read_text()
    assert "eigenfunction 20" in html and "http://" not in html and "https://" not in html
    before = (out / "summary.json").stat().st_mtime_ns
    code, _, err = run(capsys, "demo", "--out", str(out))
    assert code == 1 and "--force" in err and "is not empty" in err and len(err.strip().splitlines()) == 1
    assert (out / "summary.json").stat().st_mtime_ns == before
    assert run(capsys, "demo", "--quick", "--out", str(out), "--force")[0] == 0
    # replaced as a whole: the quick demo's files only, nothing left of the first run's
    assert not (out / "meshes" / "icosphere5.ply").exists() and (out / "meshes" / "icosphere3.ply").exists()
    assert json.loads((out / "provenance.json").read_text())["quick"] is True


def test_info_text_and_json(sphere_file, capsys):
    code, out, _ = run(capsys, "info", str(sphere_file))
    assert code == 0 and "vertices 642" in out and "genus 0" in out and "all checks pass" in out
    code, out, _ = run(capsys, "info", str(sphere_file), "--json")
    data = json.loads(out)
    assert data["n_faces"] == 1280 and data["euler_characteristic"] == 2 and data["valid"] is True


def test_info_reports_validation_findings(tmp_path, capsys):
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [5, 5, 5]])
    bad = spmorph.TriMesh(V, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])  # non-manifold edge, unused vertex
    path = tmp_path / "bad.off"
    spmorph.write(path, bad)
    code, out, _ = run(capsys, "info", str(path))
    assert code == 0 and "non_manifold_edges" in out and "unreferenced" in out


def test_bad_input_is_one_line_exit_1(tmp_path, capsys):
    garbage = tmp_path / "garbage.ply"
    garbage.write_bytes(b"\x00\x01 not a ply file")
    for argv in (["info", str(garbage)], ["info", str(tmp_path / "missing.obj")]):
        code, out, err = run(capsys, *argv)
        assert code == 1 and out == ""
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err and argv[1] in err
    with pytest.raises(spmorph.errors.FormatError):
        main(["--debug", "info", str(garbage)])


def test_convert_round_trip_and_output_safety(sphere_file, tmp_path, capsys):
    target = tmp_path / "sphere.obj"
    assert run(capsys, "convert", str(sphere_file), str(target))[0] == 0
    a, b = spmorph.read(sphere_file), spmorph.read(target)
    np.testing.assert_array_equal(a.faces, b.faces)
    np.testing.assert_allclose(a.vertices, b.vertices, rtol=1e-15)
    # an existing output needs --force; an input is never overwritten
    assert run(capsys, "convert", str(sphere_file), str(target))[0] == 1
    assert run(capsys, "convert", str(sphere_file), str(target), "--force")[0] == 0
    code, _, err = run(capsys, "convert", str(sphere_file), str(sphere_file), "--force")
    assert code == 1 and "input" in err


def test_spectrum_command(sphere_file, tmp_path, capsys):
    out = tmp_path / "spec"
    code, stdout, _ = run(
        capsys, "spectrum", str(sphere_file), "-k", "9", "--normalization", "area", "--out", str(out)
    )
    assert code == 0 and "9 eigenvalues" in stdout
    table = rows(out / "eigenvalues.csv")
    spec = Spectrum.load(out / "spectrum.npz")
    np.testing.assert_array_equal([float(r["eigenvalue"]) for r in table], spec.eigenvalues)
    np.testing.assert_allclose([float(r["normalized_area"]) for r in table][1:4], 4 * np.pi * 2, rtol=2e-2)
    assert spec.parameters["mass"] == "mixed"
    assert run(capsys, "spectrum", str(sphere_file), "-k", "9", "--out", str(out))[0] == 1  # exists


def test_spectrum_old_normalize_flag_still_works_and_says_it_is_deprecated(sphere_file, tmp_path, capsys):
    out = tmp_path / "old"
    code, _, err = run(capsys, "spectrum", str(sphere_file), "-k", "5", "--normalize", "first",
                       "--out", str(out))
    assert code == 0 and "--normalize is deprecated" in err and "--normalization" in err
    table = rows(out / "eigenvalues.csv")
    np.testing.assert_allclose(float(table[1]["normalized_first"]), 1.0, rtol=1e-12)  # λ₁ / λ₁
    with pytest.raises(SystemExit) as exc:  # the alias takes the same values
        main(["spectrum", str(sphere_file), "--normalize", "log", "--out", str(tmp_path / "bad")])
    assert exc.value.code == 2 and "invalid choice: 'log'" in capsys.readouterr().err


def test_shapedna_command(tmp_path, capsys):
    paths = []
    for name, mesh in {
        "a": shapes.icosphere(3),
        "b": shapes.icosphere(3, radius=2.0),
        "c": shapes.torus(),
    }.items():
        paths.append(tmp_path / f"{name}.ply")
        spmorph.write(paths[-1], mesh)
    table = tmp_path / "d.csv"
    assert run(capsys, "shapedna", *map(str, paths), "-k", "8", "--out", str(table))[0] == 0
    D = np.array([[float(v) for v in list(r.values())[1:]] for r in rows(table)])
    assert np.allclose(D, D.T) and np.all(np.diag(D) == 0)
    assert D[0, 1] < 1e-6 * D[0, 2]  # Shape-DNA is scale invariant; a torus is not a sphere


def test_operators_lists_every_method(capsys):
    code, out, _ = run(capsys, "operators")
    assert code == 0
    for method in spmorph.operators.METHODS:
        assert f"{method}\n" in out
    assert "Pinkall" in out and "Meyer" in out


@pytest.mark.slow
def test_python_dash_m(sphere_file):
    proc = subprocess.run([sys.executable, "-m", "spmorph", "info", str(sphere_file), "--json"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and json.loads(proc.stdout)["n_vertices"] == 642


def test_render_command(sphere_file, tmp_path, capsys):
    pytest.importorskip("pyvista", reason="the viz extra (pyvista) is not installed")
    from PIL import Image

    single, modes = tmp_path / "x.png", tmp_path / "modes.png"
    assert (
        run(
            capsys,
            "render",
            str(sphere_file),
            "--field",
            "x",
            "--nodal",
            "--size",
            "200x150",
            "--out",
            str(single),
        )[0]
        == 0
    )
    with Image.open(single) as png:
        assert png.size == (200, 150)
    assert (
        run(
            capsys, "render", str(sphere_file), "--field", "eig:1-3", "--size", "100x100", "--out", str(modes)
        )[0]
        == 0
    )
    with Image.open(modes) as png:
        assert png.size[0] >= 3 * 100
    code, _, err = run(
        capsys, "render", str(sphere_file), "--field", "eig:5-2", "--out", str(tmp_path / "y.png")
    )
    assert code == 1 and "ascend" in err
    code, _, err = run(
        capsys, "render", str(sphere_file), "--field", "colors", "--out", str(tmp_path / "c.png")
    )
    assert code == 1 and "no vertex colours" in err


def test_view_command(sphere_file, tmp_path, capsys):
    out = tmp_path / "viewer.html"
    assert run(capsys, "view", str(sphere_file), "-k", "5", "--out", str(out))[0] == 0
    html = out.read_text()
    assert "eigenfunction 5" in html and "https://" not in html


def test_operator_options_from_the_command_line(sphere_file, tmp_path, capsys):
    code, _, _ = run(capsys, "spectrum", str(sphere_file), "-k", "5", "--option", "degenerate=clamp",
                     "--out", str(tmp_path / "a"))
    assert code == 0
    assert Spectrum.load(tmp_path / "a" / "spectrum.npz").parameters["degenerate"] == "clamp"
    code, _, err = run(
        capsys, "spectrum", str(sphere_file), "--option", "h=0.1", "--out", str(tmp_path / "b")
    )
    assert code == 1 and "does not take option 'h'" in err and "mass, boundary, degenerate" in err
    code, _, err = run(
        capsys,
        "spectrum",
        str(sphere_file),
        "--operator",
        "kirchhoff",
        "--boundary",
        "dirichlet",
        "--out",
        str(tmp_path / "c"),
    )
    assert code == 1 and "closed" in err
    code, _, err = run(
        capsys, "spectrum", str(sphere_file), "--option", "degenerate", "--out", str(tmp_path / "d")
    )
    assert code == 1 and "NAME=VALUE" in err

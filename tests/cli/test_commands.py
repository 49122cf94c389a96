"""What each command promises beyond the output policy.

Clean, formats and attributes, point clouds, options, messages, provenance,
help texts, errors of every kind.
"""

from __future__ import annotations

import argparse
import csv
import json

import numpy as np
import pytest

import spmorph
from extras import require
from spmorph import shapes
from spmorph.cli import build_parser, main
from spmorph.errors import MissingDependencyError


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ": error: " in ln]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture
def sphere_file(tmp_path):
    path = tmp_path / "sphere.ply"
    spmorph.write(path, shapes.icosphere(2))
    return path


# --------------------------------------------------------------------------- spmorph clean
def test_clean_repairs_a_triangle_soup(tmp_path, capsys):
    """Clean gives back the icosphere's counts, oriented, from an STL-like soup of it.

    The soup: every face with its own three vertices, two faces flipped, a
    degenerate face, a duplicate face and an unused vertex.
    """
    ico = shapes.icosphere(2)
    V, F = np.asarray(ico.vertices), np.asarray(ico.faces)
    soup_v = V[F.ravel()]
    soup_f = np.arange(soup_v.shape[0]).reshape(-1, 3)
    soup_f[[3, 7]] = soup_f[[3, 7]][:, [0, 2, 1]]
    extra = soup_v.shape[0]
    soup_v = np.vstack([soup_v, [[5.0, 5.0, 5.0], [6.0, 5.0, 5.0], [7.0, 5.0, 5.0], [9.0, 9.0, 9.0]]])
    # collinear; a duplicate of face 0
    soup_f = np.vstack([soup_f, [[extra, extra + 1, extra + 2]], soup_f[:1]])
    path = tmp_path / "soup.ply"
    spmorph.write(path, spmorph.TriMesh(soup_v, soup_f))
    out = tmp_path / "clean.ply"
    code, stdout, _ = run(capsys, "clean", path, "-o", out, "--json")
    assert code == 0
    report = json.loads(stdout)
    fixed = spmorph.read(out)
    assert (fixed.n_vertices, fixed.n_faces) == (ico.n_vertices, ico.n_faces)
    assert report["merged_vertices"] == 3 * ico.n_faces - ico.n_vertices  # each vertex kept once
    assert report["dropped_degenerate_faces"] == 1 and report["dropped_duplicate_faces"] == 1
    assert report["dropped_unreferenced_vertices"] == 4  # the collinear face's three and the stray one
    assert report["flipped_faces"] == 2 and report["faces_still_inconsistently_oriented"] == 0
    spmorph.geometry.validate(fixed)  # manifold, consistently oriented, nothing unused
    # closed and outward: the enclosed volume is positive (divergence theorem)
    Vf, Ff = np.asarray(fixed.vertices), np.asarray(fixed.faces)
    assert np.einsum("ij,ij->", Vf[Ff[:, 0]], np.cross(Vf[Ff[:, 1]], Vf[Ff[:, 2]])) > 0


def test_clean_turns_an_inward_sphere_outward(tmp_path, capsys):
    ico = shapes.icosphere(1)
    inward = tmp_path / "inward.off"
    spmorph.write(inward, spmorph.TriMesh(ico.vertices, np.asarray(ico.faces)[:, [0, 2, 1]]))
    code, stdout, _ = run(capsys, "clean", inward, "-o", tmp_path / "out.off")
    assert code == 0 and f"flipped {ico.n_faces} faces" in stdout
    np.testing.assert_array_equal(spmorph.read(tmp_path / "out.off").faces, ico.faces)


def test_clean_says_what_a_non_orientable_part_keeps(tmp_path, capsys):
    """A Möbius strip of 5 quads: no orientation makes every shared edge opposite."""
    n = 5
    t = np.arange(n)
    V = np.concatenate(
        [[(np.cos(2 * np.pi * i / n), np.sin(2 * np.pi * i / n), s * 0.3) for i in t] for s in (-1, 1)]
    )
    F = []
    for i in t:
        j = (i + 1) % n
        a, b, c, d = i, j, i + n, j + n
        if j == 0:  # the half twist: the strip's top meets its bottom
            b, d = d, b
        F += [[a, b, d], [a, d, c]]
    path = tmp_path / "moebius.obj"
    spmorph.write(path, spmorph.TriMesh(V, F))
    code, stdout, _ = run(capsys, "clean", path, "-o", tmp_path / "out.obj", "--json")
    assert code == 0 and json.loads(stdout)["faces_still_inconsistently_oriented"] > 0


# --------------------------------------------------------------------------- formats and attributes
def test_convert_names_the_attributes_a_format_drops(tmp_path, capsys):
    ico = shapes.icosphere(1)
    coloured = tmp_path / "c.ply"
    spmorph.write(
        coloured,
        spmorph.TriMesh(
            ico.vertices,
            ico.faces,
            colors=np.ones((ico.n_vertices, 3)) * 0.5,
            uvs=np.zeros((ico.n_vertices, 2)),
        ),
    )
    code, _, err = run(capsys, "convert", coloured, tmp_path / "c.stl")
    line = error_line(err)
    assert code == 1 and "colours and UVs" in line and "--drop-attributes" in line
    assert not (tmp_path / "c.stl").exists()
    code, stdout, _ = run(capsys, "convert", coloured, tmp_path / "c.stl", "--drop-attributes")
    assert code == 0 and "without its colours and UVs" in stdout
    assert spmorph.read(tmp_path / "c.stl").n_faces == ico.n_faces
    # OFF holds colours only as COFF, which lapy and VTK do not read: asked for with --colors
    code, _, err = run(capsys, "convert", coloured, tmp_path / "c.off")
    assert code == 1 and "--colors" in error_line(err) and not (tmp_path / "c.off").exists()
    assert run(capsys, "convert", coloured, tmp_path / "c.off", "--colors")[0] == 0
    assert (tmp_path / "c.off").read_text().startswith("STCOFF")
    assert spmorph.read(tmp_path / "c.off").colors is not None
    code, _, err = run(capsys, "convert", coloured, tmp_path / "c.dat")
    assert code == 1 and "--output-format" in error_line(err)
    assert run(capsys, "convert", coloured, tmp_path / "c.dat", "--output-format", "ply")[0] == 0


def test_sharpen_refuses_a_format_without_colours_before_reading(tmp_path, capsys):
    code, _, err = run(capsys, "sharpen", tmp_path / "not-read.ply", "-o", tmp_path / "out.stl")
    line = error_line(err)
    assert code == 1 and "STL cannot hold colours" in line and ".ply" in line


def test_format_overrides_the_suffix(sphere_file, tmp_path, capsys):
    odd = tmp_path / "sphere.mesh"
    odd.write_bytes(sphere_file.read_bytes())
    code, _, err = run(capsys, "info", odd)
    assert code == 1 and "--format" in error_line(err)
    code, out, _ = run(capsys, "info", odd, "--format", "ply")
    assert code == 0 and "vertices 162" in out


# --------------------------------------------------------------------------- point clouds
def test_spectrum_and_shapedna_of_point_clouds(tmp_path, capsys):
    rng = np.random.default_rng(0)
    points = spmorph.geometry.sphere_points(600, 3, rng=rng)
    np.save(tmp_path / "a.npy", points)
    (tmp_path / "b.xyz").write_text("".join(f"{x} {y} {z}\n" for x, y, z in 2 * points))
    code, out, _ = run(capsys, "spectrum", tmp_path / "a.npy", "-k", "5", "--operator", "burago",
                       "--out", tmp_path / "spec")
    assert code == 0 and "burago (rho=" in out
    lam = spmorph.Spectrum.load(tmp_path / "spec" / "spectrum.npz").eigenvalues
    # the unit sphere's first non-zero eigenvalue, l(l+1) = 2, three times; a graph Laplacian of 600 points
    # is within a few tens of percent of it (Burago, Ivanov & Kurylev 2014 bound the error by O(rho))
    assert lam[0] == pytest.approx(0, abs=1e-8) and np.all(np.abs(lam[1:4] / 2 - 1) < 0.3)
    table = tmp_path / "d.csv"
    code, _, err = run(capsys, "shapedna", tmp_path / "a.npy", tmp_path / "b.xyz", "-k", "3",
                       "--operator", "burago", "--out", table)
    assert code == 0, err
    with open(table) as f:
        d = float(list(csv.reader(f))[1][2])
    # Shape-DNA is scale invariant: the same points at twice the size give (nearly) the same sequence
    assert d < 0.2 * 4 * np.pi * 2


def test_a_point_cloud_needs_a_point_cloud_operator(tmp_path, sphere_file, capsys):
    np.save(tmp_path / "a.npy", spmorph.geometry.sphere_points(100, 3, rng=0))
    code, _, err = run(capsys, "spectrum", tmp_path / "a.npy", "--out", tmp_path / "o")
    line = error_line(err)
    assert code == 1 and "--operator burago | belkin-niyogi | tufted" in line
    faceless = tmp_path / "points.off"
    faceless.write_text("OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n")
    code, _, err = run(capsys, "spectrum", faceless, "--out", tmp_path / "o")
    assert code == 1 and "pass --points with a point-cloud operator" in error_line(err)
    code, _, err = run(capsys, "info", faceless)
    assert code == 1 and "read them with --points" in error_line(err)
    # --points reads a mesh's vertices as a cloud
    code, out, _ = run(capsys, "spectrum", sphere_file, "--points", "--operator", "burago", "-k", "4",
                       "--out", tmp_path / "p")
    assert code == 0 and "burago" in out


# --------------------------------------------------------------------------- options and messages
def test_summaries_say_what_was_computed(sphere_file, tmp_path, capsys):
    code, out, _ = run(
        capsys, "spectrum", sphere_file, "-k", "4", "--option", "mass=fem", "--out", tmp_path / "a"
    )
    assert code == 0 and "cotan (mass=fem, boundary=neumann, degenerate=raise)" in out
    provenance = json.loads((tmp_path / "a" / "provenance.json").read_text())
    assert provenance["options"]["mass"] == "fem" and provenance["k"] == 4
    assert provenance["spmorph_version"] == spmorph.__version__ and provenance["command"].startswith(
        "spmorph spectrum"
    )


def test_an_inapplicable_option_is_an_error(sphere_file, tmp_path, capsys):
    for argv, phrase in (
        (["--operator", "kirchhoff", "--mass", "fem"], "--mass: operator 'kirchhoff' has no mass"),
        (["--operator", "burago", "--boundary", "neumann"], "--boundary: operator 'burago'"),
        (["--mass", "fem", "--option", "mass=mixed"], "--option mass: given twice"),
        (["--option", "rho=0.1"], "does not take option 'rho'"),
    ):
        code, _, err = run(capsys, "spectrum", sphere_file, *argv, "--out", tmp_path / "x")
        assert code == 1 and phrase in error_line(err), err
        assert not (tmp_path / "x").exists()


def test_only_solvable_operators_are_offered_where_a_spectrum_is_needed(sphere_file, tmp_path, capsys):
    for command in (
        ["spectrum", sphere_file, "--out", tmp_path / "x"],
        ["view", sphere_file, "--out", tmp_path / "v"],
        ["shapedna", sphere_file, sphere_file, "--out", tmp_path / "d.csv"],
    ):
        with pytest.raises(SystemExit) as exc:
            main([*map(str, command), "--operator", "mayer"])
        assert exc.value.code == 2
    assert "invalid choice: 'mayer'" in capsys.readouterr().err


def test_messages_echo_the_k_the_user_typed(tmp_path, capsys):
    path = tmp_path / "tetra.off"
    V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    spmorph.write(path, spmorph.TriMesh(V, [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]))
    code, _, err = run(capsys, "view", path, "-k", "3", "--out", tmp_path / "v.html")
    assert code == 1 and "-k 3:" in error_line(err) and "at most 2" in err  # view solves k + 1 pairs
    code, _, err = run(capsys, "shapedna", path, path, "-k", "3", "--out", tmp_path / "d.csv")
    assert code == 1 and "-k 3:" in error_line(err) and "at most 2" in err  # k + one zero mode


def test_list_options_never_swallow_the_positional_arguments(tmp_path):
    args = build_parser().parse_args(["study", "robustness", "--operators", "kirchhoff,tutte", "mesh.ply",
                                      "--families", "flips", "--out", str(tmp_path)])
    assert (
        args.operators == ("kirchhoff", "tutte")
        and args.meshes == ["mesh.ply"]
        and args.families == ("flips",)
    )
    args = build_parser().parse_args(
        ["study", "robustness", "--operators", "kirchhoff, fem", "--out", str(tmp_path)]
    )
    assert args.operators == ("kirchhoff", "fem")


def test_every_default_is_in_the_help(capsys):
    """Every optional option with a value says its default in --help (a value, or what its absence does)."""
    from spmorph.cli._common import HelpFormatter
    from spmorph.cli._main import _all_parsers

    parsers = list(_all_parsers(build_parser()))
    assert len(parsers) > 15
    for parser in parsers:
        formatter = HelpFormatter(parser.prog)
        for action in parser._actions:
            if not action.option_strings or action.nargs == 0 or action.required:
                continue
            if action.help == argparse.SUPPRESS:  # not in --help at all (a deprecated spelling)
                continue
            text = formatter._get_help_string(action) or ""
            assert "default" in text, (parser.prog, action.option_strings)


def test_study_help_says_each_description_once(capsys):
    from spmorph.cli.study import STUDIES

    for module in STUDIES:
        with pytest.raises(SystemExit):
            main(["study", module.NAME, "--help"])
        text = capsys.readouterr().out
        lines = [ln.strip() for ln in text.split("options:")[0].splitlines() if len(ln.strip()) > 30]
        assert len(lines) == len(set(lines)), module.NAME
        assert text.count(module.HELP[:40]) <= 1, module.NAME


def test_the_time_limit_reaches_the_eigensolver(tmp_path, capsys):
    path = tmp_path / "s.ply"
    spmorph.write(path, shapes.icosphere(4))
    code, _, err = run(capsys, "spectrum", path, "-k", "20", "--time-limit", "1e-6", "--out", tmp_path / "o")
    assert code == 1 and "time limit" in error_line(err)
    assert not (tmp_path / "o").exists()
    with pytest.raises(SystemExit) as exc:
        main(["spectrum", str(path), "--time-limit", "-1", "--out", str(tmp_path / "o")])
    assert exc.value.code == 2
    capsys.readouterr()


# --------------------------------------------------------------------------- tables: provenance, plain JSON,
# escaping
def test_single_tables_have_a_provenance_sidecar_and_escaped_names(tmp_path, capsys):
    a, b = tmp_path / "=HYPERLINK(1).ply", tmp_path / "-2+3.ply"
    spmorph.write(a, shapes.icosphere(2))
    spmorph.write(b, shapes.icosphere(2, radius=3.0))
    table = tmp_path / "d.csv"
    assert run(capsys, "shapedna", a, b, "-k", "3", "--mass", "fem", "--out", table)[0] == 0
    with open(table) as f:
        rows = list(csv.reader(f))
    # a spreadsheet runs a cell that starts with = + - @ as a formula: such names are written with a leading '
    assert rows[0] == ["mesh", "'=HYPERLINK(1).ply", "'-2+3.ply"]
    assert [r[0] for r in rows[1:]] == ["'=HYPERLINK(1).ply", "'-2+3.ply"]
    assert float(rows[1][2]) >= 0  # numbers stay numbers
    sidecar = json.loads((tmp_path / "d.csv.json").read_text())
    assert (
        sidecar["table"] == "d.csv" and sidecar["operator"] == "cotan" and sidecar["options"]["mass"] == "fem"
    )
    assert sidecar["k"] == 3 and sidecar["inputs"] == [str(a), str(b)] and sidecar["spmorph_version"]


def _no_json_in_strings(value: object) -> None:
    if isinstance(value, dict):
        for v in value.values():
            _no_json_in_strings(v)
    elif isinstance(value, list):
        for v in value:
            _no_json_in_strings(v)
    elif isinstance(value, str) and value[:1] in "[{":
        with pytest.raises(ValueError):
            json.loads(value)


def test_json_outputs_are_plain(sphere_file, tmp_path, capsys):
    assert run(capsys, "spectrum", sphere_file, "-k", "3", "--out", tmp_path / "s")[0] == 0
    _no_json_in_strings(json.loads((tmp_path / "s" / "provenance.json").read_text()))
    code, out, _ = run(capsys, "info", sphere_file, "--json")
    _no_json_in_strings(json.loads(out))


# --------------------------------------------------------------------------- errors of every kind
def test_any_exception_is_one_line_and_debug_shows_the_traceback(sphere_file, monkeypatch, capsys):
    import spmorph.cli.info as info

    for exc, phrase in (
        (MemoryError(), "out of memory"),
        (PermissionError(13, "Permission denied", "x.ply"), "x.ply: Permission denied"),
        (ZeroDivisionError("boom"), "ZeroDivisionError: boom (an unexpected error; rerun with --debug"),
    ):

        def fail(args, exc=exc):  # noqa: ANN001, ANN202
            raise exc

        monkeypatch.setattr(info, "summarize", fail)
        code, out, err = run(capsys, "info", sphere_file)
        assert code == 1 and out == "" and phrase in error_line(err)
        with pytest.raises(type(exc)):
            main(["info", str(sphere_file), "--debug"])  # --debug also after the command
        capsys.readouterr()

    def interrupt(args):  # noqa: ANN001, ANN202
        raise KeyboardInterrupt

    monkeypatch.setattr(info, "summarize", interrupt)
    code, out, err = run(capsys, "info", sphere_file)
    assert (code, out, err) == (130, "", "")


def test_advice_is_said_the_command_line_way():
    from spmorph.cli._common import cli_advice

    said = cli_advice("2 faces have zero area, so their cotangents are infinite; pass degenerate='mollify' "
                      "(or 'clamp'), or drop them with spmorph.geometry.clean(mesh, degenerate='drop')")
    assert said.endswith(
        "pass --option degenerate=mollify (or clamp), or drop them with 'spmorph clean IN -o OUT'"
    )
    assert "pass --format, one of" in cli_advice(
        "x: cannot tell the format from its suffix; pass format= one of 'ply'"
    )
    assert "pass --force" in cli_advice("x: exists already; pass overwrite=True to replace it")


# --------------------------------------------------------------------------- optional extras, checked first
def _without(monkeypatch, *missing: str) -> None:
    import importlib.util

    real = importlib.util.find_spec

    def find_spec(name, *args, **kwargs):  # noqa: ANN001, ANN202
        return None if name.split(".")[0] in missing else real(name, *args, **kwargs)

    monkeypatch.setattr(importlib.util, "find_spec", find_spec)


def test_a_missing_extra_is_named_before_any_work(sphere_file, tmp_path, monkeypatch, capsys):
    _without(monkeypatch, "pyvista")
    code, _, err = run(capsys, "render", sphere_file, "--out", tmp_path / "x.png")
    assert code == 1 and 'pip install "spmorph[viz]"' in error_line(err) and "[1/" not in err
    code, _, err = run(capsys, "study", "sharpening", "--quick", "--out", tmp_path / "s")
    assert code == 1 and 'pip install "spmorph[viz]"' in error_line(err) and "study sharpening [" not in err
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "s").exists()
    _without(monkeypatch, "pyvista", "robust_laplacian")
    code, _, err = run(capsys, "spectrum", sphere_file, "--operator", "tufted", "--out", tmp_path / "t")
    assert code == 1 and 'pip install "spmorph[pointcloud]"' in error_line(err) and "[1/" not in err


def test_the_dashboard_is_an_extra(sphere_file, tmp_path, monkeypatch, capsys):
    require("distributed", "batch")  # without the batch extra the command stops before the dashboard
    _without(monkeypatch, "bokeh")
    code, _, err = run(capsys, "batch", sphere_file, "--out", tmp_path / "b", "--dashboard")
    assert (
        code == 1 and 'pip install "spmorph[dashboard]"' in error_line(err) and not (tmp_path / "b").exists()
    )


def test_demo_without_the_pictures_extra_runs_without_pictures(tmp_path, monkeypatch, capsys):
    _without(monkeypatch, "pyvista", "matplotlib")
    code, out, err = run(capsys, "demo", "--quick", "--out", tmp_path / "d")
    assert code == 0 and 'pip install "spmorph[viz]"' in err.splitlines()[0] and "(no pictures)" in out
    written = {p.name for p in (tmp_path / "d").iterdir()}
    assert {"sphere_refinement.csv", "sphere_spectrum.csv", "viewer.html", "provenance.json"} <= written
    assert not {n for n in written if n.endswith(".png")}


def test_the_accuracy_study_leaves_out_its_geodesic_part_without_potpourri3d(monkeypatch):
    import spmorph.cli._study_accuracy as acc
    from spmorph.studies import StudyResult

    seen = {}

    def study(cfg, progress=None):  # noqa: ANN001, ANN202
        seen["cfg"] = cfg
        return StudyResult("accuracy", (), (), "# report\n", {"seed": cfg.seed})

    monkeypatch.setattr(acc, "accuracy_study", study)
    monkeypatch.setattr(acc, "available", lambda name: name != "potpourri3d")
    args = build_parser().parse_args(["study", "accuracy", "--quick", "--out", "unused"])
    result = acc.run(args, None)
    assert seen["cfg"].geodesic_points == 0  # the geodesic comparison is not run
    assert "## Left out" in result.report and 'pip install "spmorph[geodesic]"' in result.report
    assert result.parameters["left_out"] == [acc.GEODESIC_SKIPPED]
    monkeypatch.setattr(acc, "available", lambda name: True)
    acc.run(args, None)
    assert seen["cfg"].geodesic_points > 0


def test_missing_dependency_error_is_what_require_raises():
    from spmorph._optional import check_available, require

    with pytest.raises(MissingDependencyError) as a:
        require("no_such_module_xyz", "viz")
    with pytest.raises(MissingDependencyError) as b:
        check_available("no_such_module_xyz", "viz")
    assert str(a.value) == str(b.value)


def test_labels_that_are_not_utf8_fail_before_the_batch(tmp_path, sphere_file, capsys):
    pytest.importorskip("distributed", reason="the batch extra (dask.distributed) is not installed")
    pytest.importorskip("pyarrow", reason="the batch extra (pyarrow) is not installed")
    labels = tmp_path / "labels.csv"
    labels.write_bytes(b"name,group\nsphere,\xff\xfe\n")
    code, _, err = run(capsys, "batch", sphere_file, "--out", tmp_path / "b", "--labels", labels,
                       "--label-column", "group")
    assert code == 1 and "not UTF-8" in error_line(err) and not (tmp_path / "b").exists()


def test_python_help_lists_the_exit_statuses(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert "exit status" in out and "spmorph clean" in out

"""The sharpening study and the sharpen command, end to end (small configurations)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import spmorph
from extras import require_command
from spmorph.cli import main
from spmorph.geometry import TriMesh
from spmorph.operators.sharpening import SHARPENING_METHODS
from spmorph.studies.sharpening import (
    VARIANTS,
    SharpeningConfig,
    checkered_cube,
    sharpening_study,
    strength_sweep,
    subdivide_textured,
)


def test_checkered_cube():
    cube = checkered_cube(8, 4)
    assert cube.n_vertices == 6 * 8 * 8 + 2 and cube.is_closed and cube.genus == 0
    assert cube.area == pytest.approx(6.0, rel=1e-14)
    # outward: the signed volume (divergence theorem) is +1
    V, F = cube.vertices, cube.faces
    assert np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6 == pytest.approx(1.0)
    red = np.all(cube.colors == [1, 0, 0], axis=1)
    assert red.sum() + np.all(cube.colors == [0, 0, 1], axis=1).sum() == cube.n_vertices
    # a checkerboard: an edge inside a square keeps its colour, and both colours cover about half the surface
    assert 0.4 < red.mean() < 0.6


def test_study_on_the_cube_alone():
    cfg = SharpeningConfig(strengths=(0.02, 0.2, 1.0, 4.0), cube_n=10, cube_squares=2, timing_repeats=1,
                           texture_models=(), image="synthetic", image_size=32, cell_size=(400, 400),
                           quick=True)
    calls = []
    res = sharpening_study(cfg, synthetic=[("checkered cube", checkered_cube(10, 2))], real=[],
                           progress=lambda d, t, m: calls.append((d, t)))
    assert calls[-1][0] == calls[-1][1]
    best = res.table("best")
    for method in SHARPENING_METHODS:
        row = best.where(method=method)
        assert row.column("rmse_after")[0] < row.column("rmse_before")[0]
    # each variant's sweep holds the four strengths and whatever it added past an end (and says so)
    sweep = res.table("sweep")
    for label, _, _ in VARIANTS:
        strengths = sweep.where(method=label).column("strength")
        assert {0.02, 0.2, 1.0, 4.0} <= set(strengths.tolist())
        extended = strengths.size > 4
        assert extended == (f"{label} on the checkered cube: the sweep was extended" in res.report)
    assert res.table("timing").n_rows == len(VARIANTS)
    assert "## Claims ledger" in res.full_report() and "(the paper's Table 1)" in res.report
    cube = next(c for c in res.claims if c.claim.startswith("All five"))
    rows = {m: (b, a, cb, ca) for m, b, a, cb, ca in zip(best.column("method"), best.column("rmse_before"),
                                                         best.column("rmse_after"),
                                                         best.column("contrast_ratio_before"),
                                                         best.column("contrast_ratio_after"), strict=True)}
    expected = all(a < b and ca > cb for m, (b, a, cb, ca) in rows.items() if m in SHARPENING_METHODS)
    assert cube.verdict == ("reproduced" if expected else cube.verdict) and cube.verdict != "not testable"
    # the image experiment: Pinkall on the grid is the paper's image Laplacian to rounding
    exact = next(c for c in res.claims if "extends the image Laplacian" in c.claim)
    assert exact.verdict == "reproduced"
    renders = [f for f in res.figures if f.name.startswith(("renders_", "image_"))]
    assert renders and all(min(f.cell_size) >= 400 for f in renders)


def test_the_sweep_extends_itself_past_an_end():
    # the minimum of (log10 s − 2)² lies at s = 100, two steps above a sweep that ends at 10
    sweep = strength_sweep(lambda s: (np.log10(s) - 2.0) ** 2, (0.1, 1.0, 10.0))
    assert sweep.strengths == pytest.approx((0.1, 1.0, 10.0, 100.0, 1000.0))
    assert sweep.best_strength == pytest.approx(100.0) and not sweep.at_edge
    assert "extended by 2 steps above" in sweep.note("x")
    # a monotone curve runs out of extensions and says the best is still at the end
    falling = strength_sweep(lambda s: s, (1.0, 2.0, 4.0), max_extensions=3)
    assert falling.strengths[0] == pytest.approx(0.125) and falling.at_edge
    assert "still at the end" in falling.note("y")
    inside = strength_sweep(lambda s: (s - 2.0) ** 2, (1.0, 2.0, 4.0))
    assert inside.note("z") == "" and inside.strengths == (1.0, 2.0, 4.0)


def test_midpoint_subdivision_keeps_the_surface_and_its_texture_coordinates():
    cube = checkered_cube(3, 1)
    uv = cube.vertices[cube.faces][:, :, :2]  # any per-corner coordinates: here x, y
    V, F, UV = subdivide_textured(cube.vertices, cube.faces, uv)
    fine = TriMesh(V, F)
    assert fine.n_faces == 4 * cube.n_faces and fine.n_vertices == cube.n_vertices + cube.n_edges
    assert fine.area == pytest.approx(cube.area, rel=1e-14) and fine.is_closed
    # a corner coordinate is the linear one at its position (x, y of the point), as on the coarse faces
    np.testing.assert_allclose(UV, V[F][:, :, :2], atol=1e-14)


@pytest.mark.slow
def test_texture_experiment_on_spot(shared_data):
    cfg = SharpeningConfig(strengths=(0.01, 0.1, 1.0), max_extensions=2, texture_models=(("spot", 1),),
                           texture_samples=20_000, image="synthetic", image_size=24, timing_repeats=1,
                           quick=True)
    res = sharpening_study(cfg, synthetic=[("checkered cube", checkered_cube(6, 2))], real=[])
    tex = res.table("texture")
    assert sorted(set(tex.column("n_vertices").tolist())) == [2930, 2930 + 8784]  # one subdivision: + edges
    # the finer mesh holds more of the texture (a lower RMSE of the baked colours), as the ledger reports
    rmse = dict(zip(tex.column("n_vertices").tolist(), tex.column("rmse_baked").tolist(), strict=True))
    assert rmse[2930 + 8784] < rmse[2930]
    lost = next(c for c in res.claims if c.claim.startswith("Converting a texture"))
    assert lost.verdict in ("reproduced", "partly reproduced") and "spot" in lost.measured


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
def test_study_command_quick(tmp_path, capsys):
    require_command("study")
    out = tmp_path / "study"
    assert main(["study", "sharpening", "--quick", "--out", str(out)]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"report.md", "best.csv", "sweep.csv", "timing.csv", "winners.csv", "parameters.json",
            "claims.csv", "texture.csv", "image.csv", "image_sharpening.png", "renders_checkered_cube.png",
            "rmse_checkered_cube.png"} <= names
    best = _rows(out / "best.csv")
    assert {r["method"] for r in best} >= set(SHARPENING_METHODS)
    for r in best:
        if r["method"] in SHARPENING_METHODS:
            assert float(r["rmse_after"]) < float(r["rmse_before"]), r
    report = (out / "report.md").read_text()
    for name in names:
        if name.endswith(".png"):
            assert f"({name})" in report
    assert main(["study", "sharpening", "--quick", "--out", str(out)]) == 1  # no clobbering without --force


def test_sharpen_command_ply_and_textured_obj(tmp_path, capsys, shared_data):
    out = tmp_path / "spot.ply"
    code = main(["sharpen", str(shared_data / "spot_triangulated.obj"), "-o", str(out), "--method", "meyer",
                 "--strength", "0.5"])
    assert code == 0
    baked = spmorph.read(shared_data / "spot_triangulated.obj", texture_colors=True)
    got = spmorph.read(out)
    np.testing.assert_array_equal(got.vertices, baked.vertices)
    np.testing.assert_array_equal(got.faces, baked.faces)
    want = spmorph.sharpen(baked, "meyer", strength=0.5).colors
    np.testing.assert_array_equal(got.colors, np.rint(want * 255) / 255)
    out2 = tmp_path / "bob.ply"
    assert main(["sharpen", str(shared_data / "bob_vertex_colors.ply"), "-o", str(out2),
                 "--method", "mayer"]) == 0


def test_sharpen_command_errors(tmp_path, capsys):
    plain = tmp_path / "plain.ply"
    spmorph.write(plain, spmorph.shapes.icosphere(1))
    assert main(["sharpen", str(plain), "-o", str(tmp_path / "o.ply")]) == 1
    assert "no per-vertex colours" in capsys.readouterr().err
    coloured = tmp_path / "c.ply"
    spmorph.write(coloured, checkered_cube(4, 2))
    assert main(["sharpen", str(coloured), "-o", str(coloured)]) == 1  # never over the input
    assert main(["sharpen", str(coloured), "-o", str(tmp_path / "x.ply"), "--method", "meyer",
                 "--absolute"]) == 1
    assert main(["sharpen", str(coloured), "-o", str(tmp_path / "y.ply"), "--strength", "0.3",
                 "--iterations", "2", "--space", "linear"]) == 0
    with pytest.raises(SystemExit) as exc:
        main(["sharpen", str(coloured), "-o", str(tmp_path / "z.ply"), "--method", "cotan"])
    assert exc.value.code == 2

"""OFF (own reader), STL, VTK and VTU (meshio): variants, cell types, vertex merging, errors."""

from __future__ import annotations

import logging
from pathlib import Path

import meshio
import numpy as np
import pytest

import spmorph
from spmorph.errors import FormatError

TRI = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"


def _file(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


# -- OFF ------------------------------------------------------------------------------


@pytest.mark.parametrize("text", [
    "OFF\n4 2 0\n" + TRI + "3 0 1 2\n3 0 2 3\n",
    "OFF 4 2 0\n" + TRI + "3 0 1 2\n3 0 2 3\n",                 # counts on the header line
    "# comment\nOFF\n\n4  2\t0\n" + TRI + "3 0 1 2  # c\n3  0 2 3\n",
    "OFF\n4 1 0\n" + TRI + "4 0 1 2 3\n",                        # a quad
    "OFF\n4 2 0\n" + TRI + "3 0 1 2 255 0 0\n3 0 2 3 0.5 0.5 0.5 1\n",  # face colours (ignored)
])
def test_off_variants(tmp_path: Path, text: str) -> None:
    mesh = spmorph.io.read(_file(tmp_path, "m.off", text))
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3]])
    np.testing.assert_array_equal(mesh.vertices[2], [1, 1, 0])


def test_coff_integer_and_float_colours(tmp_path: Path) -> None:
    ints = "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 51 255\n3 0 1 2\n"
    mesh = spmorph.io.read(_file(tmp_path, "i.off", ints))
    np.testing.assert_allclose(mesh.colors, [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 0.2, 1]])
    floats = "COFF\n3 1 0\n0 0 0 1.0 0 0\n1 0 0 0 1.0 0\n0 1 0 0 0 0.5\n3 0 1 2\n"
    mesh = spmorph.io.read(_file(tmp_path, "f.off", floats))
    np.testing.assert_allclose(mesh.colors, [[1, 0, 0], [0, 1, 0], [0, 0, 0.5]])


def test_noff_and_stoff(tmp_path: Path) -> None:
    text = "STNOFF\n3 1 0\n0 0 0 0 0 1 0 0\n1 0 0 0 0 1 1 0\n0 1 0 0 0 1 0 1\n3 0 1 2\n"
    path = _file(tmp_path, "m.off", text)
    cloud = spmorph.io.read_point_cloud(path)
    np.testing.assert_array_equal(cloud.normals, np.tile([0, 0, 1.0], (3, 1)))
    np.testing.assert_array_equal(spmorph.io.read(path).uvs, [[0, 0], [1, 0], [0, 1]])


@pytest.mark.parametrize(("text", "line", "what"), [
    ("OFF\n4 2 0\n" + TRI + "3 0 1 2\n", 7, "ends after"),                # fewer faces than announced
    ("OFF\n3 1 0\n" + TRI + "3 0 1 2\n", 7, "more data"),                 # one vertex too many
    ("OFF\n3 2 0\n" + TRI + "3 0 1 2\n", 6, "a face needs at least 3"),   # ... read as a face
    ("OFF\n4 1 0\n" + TRI + "3 0 1 2\n3 0 2 3\n", 8, "more data"),        # more faces than announced
    ("OFF\n4 1 0\n" + TRI + "3 0 1 4\n", 7, "out of range 0..3"),
    ("OFF\n4 1 0\n0 0 0\n1 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", 5, "'x' is not a number"),
    ("OFF\n4 1 0\n0 0 0\n1 0 0\n1 0\n0 1 0\n3 0 1 2\n", 5, "needs 3 values"),
    ("OFF\nfour 1 0\n" + TRI + "3 0 1 2\n", 2, "not integers"),
    ("FOO\n4 1 0\n" + TRI + "3 0 1 2\n", 1, "not an OFF file"),
    ("OFF\n4 1 0\n" + TRI + "3 0 1 2 3 4 5 6 7\n", 7, "needs 3 indices"),
])
def test_off_errors_name_the_line(tmp_path: Path, text: str, line: int, what: str) -> None:
    path = _file(tmp_path, "m.off", text)
    with pytest.raises(FormatError, match=what) as info:
        spmorph.io.read(path)
    assert info.value.line == line and info.value.path == str(path)


def test_off_binary_is_rejected_clearly(tmp_path: Path) -> None:
    with pytest.raises(FormatError, match="binary OFF is not supported"):
        spmorph.io.read(_file(tmp_path, "m.off", "OFF BINARY\n"))


# -- STL --------------------------------------------------------------------------------

SOUP = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                 [[1, 0, 0], [1, 1, 0], [0, 1, 0]]], dtype=np.float64)


def _stl(path: Path, binary: bool) -> Path:
    m = meshio.Mesh(SOUP.reshape(-1, 3), [("triangle", np.arange(6).reshape(2, 3))])
    meshio.stl.write(str(path), m, binary=binary)
    return path


@pytest.mark.parametrize("binary", [True, False])
def test_stl_merges_equal_positions_in_order_of_first_appearance(tmp_path: Path, binary: bool) -> None:
    mesh = spmorph.io.read(_stl(tmp_path / "m.stl", binary))
    np.testing.assert_array_equal(mesh.vertices, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [1, 3, 2]])
    assert mesh.n_boundary_loops == 1 and mesh.euler_characteristic == 1


def test_stl_written_by_spmorph_has_unit_normals(tmp_path: Path) -> None:
    mesh = spmorph.shapes.icosphere(1)
    spmorph.io.write(tmp_path / "m.stl", mesh, binary=False)
    text = (tmp_path / "m.stl").read_text()
    normal = [float(x) for x in text.splitlines()[1].split()[2:5]]
    np.testing.assert_allclose(normal, mesh.face_normals[0])


def test_degenerate_triangle_to_stl(tmp_path: Path) -> None:
    mesh = spmorph.TriMesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]])
    spmorph.io.write(tmp_path / "m.stl", mesh)  # zero normal, no warning (filterwarnings=error)
    np.testing.assert_array_equal(spmorph.io.read(tmp_path / "m.stl").vertices, mesh.vertices)


# -- VTK / VTU ---------------------------------------------------------------------------

PTS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [2, 1, 0], [3, 0.5, 0]], dtype=float)


@pytest.mark.parametrize("fmt", ["vtk", "vtu"])
def test_quads_and_polygons_are_triangulated(tmp_path: Path, fmt: str) -> None:
    cells = [("quad", np.array([[0, 1, 2, 3]])), ("polygon", np.array([[1, 4, 6, 5, 2]])),
             ("triangle", np.array([[4, 6, 5]]))]
    path = tmp_path / f"m.{fmt}"
    meshio.Mesh(PTS, cells).write(str(path))
    mesh = spmorph.io.read(path)
    np.testing.assert_array_equal(
        mesh.faces, [[0, 1, 2], [0, 2, 3], [1, 4, 6], [1, 6, 5], [1, 5, 2], [4, 6, 5]]
    )


@pytest.mark.parametrize("fmt", ["vtk", "vtu"])
def test_volume_cells_are_rejected(tmp_path: Path, fmt: str) -> None:
    path = tmp_path / f"m.{fmt}"
    meshio.Mesh(PTS[:4] + [[0, 0, 0]], [("tetra", np.array([[0, 1, 2, 3]]))]).write(str(path))
    with pytest.raises(FormatError, match="volume cells"):
        spmorph.io.read(path)


def test_lines_and_vertices_are_ignored_with_a_warning(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    path = tmp_path / "m.vtk"
    meshio.Mesh(PTS, [("triangle", np.array([[0, 1, 2]])), ("line", np.array([[0, 4]])),
                      ("vertex", np.array([[6]]))]).write(str(path))
    with caplog.at_level(logging.WARNING, logger="spmorph.io"):
        mesh = spmorph.io.read(path)
    assert mesh.n_faces == 1
    assert "ignored cells without area" in caplog.text


def test_vtk_uint8_colours(tmp_path: Path) -> None:
    path = tmp_path / "m.vtu"
    rgb = (np.arange(21).reshape(7, 3) * 12).astype(np.uint8)
    meshio.Mesh(PTS, [("triangle", np.array([[0, 1, 2]]))], point_data={"RGB": rgb}).write(str(path))
    np.testing.assert_array_equal(spmorph.io.read(path).colors, rgb / 255.0)


def test_meshio_never_exits_or_prints(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    for fmt in ("stl", "vtk", "vtu"):
        path = _file(tmp_path, f"bad.{fmt}", "solid\nthis is not a mesh\n")
        with pytest.raises(FormatError, match=f"bad.{fmt}"):
            spmorph.io.read(path)
    spmorph.io.write(tmp_path / "a.vtk", spmorph.shapes.icosphere(0), binary=False)  # meshio warns on ASCII
    out = capsys.readouterr()
    assert out.out == "" and out.err == ""

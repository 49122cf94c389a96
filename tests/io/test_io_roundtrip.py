"""write -> read round trips on random small meshes, for every format, binary and ASCII.

Tolerances, by what each writer stores:

* PLY, VTK, VTP, VTU (binary and ASCII), OBJ, OFF, STL ASCII: positions
  exact (float64, or shortest round-trip decimal repr);
* STL binary: float32 — positions equal ``float32(x)`` exactly;
* colours (k/255) exact wherever stored (8-bit in PLY/OFF/VTK/VTP/VTU, repr
  in OBJ; OFF only with ``colors=True``, as COFF); texture coordinates with
  the position tolerance of the format;
* faces equal, except STL, which has no shared vertices: there the
  triangle soups ``V[F]`` are compared.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from io_helpers import meshes

import spmorph
from spmorph.geometry import TriMesh

CASES = [(fmt, binary) for fmt in spmorph.io.FORMATS for binary in (True, False)
         if binary or fmt in {"ply", "stl", "vtk", "vtp", "vtu"}]


def _expected_positions(V: np.ndarray, fmt: str, binary: bool) -> np.ndarray:
    if fmt == "stl" and binary:
        return V.astype(np.float32).astype(np.float64)
    return V


def _check_close(actual: np.ndarray, expected: np.ndarray, fmt: str, binary: bool) -> None:
    np.testing.assert_array_equal(actual, expected)


def roundtrip(mesh: TriMesh, fmt: str, binary: bool, folder: Path) -> TriMesh:
    path = folder / f"mesh.{fmt}"
    spmorph.io.write(path, mesh, binary=binary, colors=True, overwrite=True)
    return spmorph.io.read(path)


@pytest.mark.parametrize(("fmt", "binary"), CASES)
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mesh=meshes())
@pytest.mark.slow
def test_roundtrip(fmt: str, binary: bool, mesh: TriMesh) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        back = roundtrip(mesh, fmt, binary, Path(tmp))
    V = _expected_positions(np.asarray(mesh.vertices), fmt, binary)
    if fmt == "stl":
        _check_close(back.vertices[back.faces], V[mesh.faces], fmt, binary)
        assert back.colors is None and back.uvs is None
        # exactly equal positions were merged, in order of first appearance
        assert np.unique(back.vertices, axis=0).shape[0] == back.n_vertices
        return
    assert back.n_vertices == mesh.n_vertices
    np.testing.assert_array_equal(back.faces, mesh.faces)
    _check_close(back.vertices, V, fmt, binary)
    if mesh.colors is not None:
        assert back.colors is not None
        np.testing.assert_array_equal(back.colors, mesh.colors)
    else:
        assert back.colors is None
    if mesh.uvs is not None:
        assert back.uvs is not None
        _check_close(back.uvs, mesh.uvs, fmt, binary)
    else:
        assert back.uvs is None


@pytest.mark.parametrize("fmt", ["ply", "obj", "off", "vtk", "vtp", "vtu"])
@settings(max_examples=15, deadline=None)
@given(mesh=meshes(colors=True, uvs=False))
def test_point_cloud_reads_the_vertices(fmt: str, mesh: TriMesh) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"mesh.{fmt}"
        spmorph.io.write(path, mesh, colors=True)
        cloud = spmorph.io.read_point_cloud(path)
    np.testing.assert_array_equal(cloud.points, mesh.vertices)
    np.testing.assert_array_equal(cloud.colors, mesh.colors)


def test_icosphere_every_format(tmp_path: Path) -> None:
    mesh = spmorph.shapes.icosphere(2)
    for fmt, binary in CASES:
        back = roundtrip(mesh, fmt, binary, tmp_path)
        assert back.n_faces == mesh.n_faces
        assert back.n_vertices == mesh.n_vertices  # the icosphere has no duplicate positions: STL too
        assert back.euler_characteristic == 2


def test_ply_binary_is_little_endian_and_ascii_is_ascii(tmp_path: Path) -> None:
    mesh = spmorph.shapes.icosphere(0)
    spmorph.io.write(tmp_path / "b.ply", mesh)
    spmorph.io.write(tmp_path / "a.ply", mesh, binary=False)
    assert b"format binary_little_endian 1.0" in (tmp_path / "b.ply").read_bytes()[:200]
    text = (tmp_path / "a.ply").read_text("ascii")
    assert "format ascii 1.0" in text and "property double x" in text


def test_colour_quantization_rounds(tmp_path: Path) -> None:
    """Colours that are not k/255 are written as round(255 c)."""
    c = np.array([[0.0, 0.5, 1.0], [0.2, 0.002, 0.998], [1 / 3, 2 / 3, 0.999]])
    mesh = TriMesh(np.eye(3), [[0, 1, 2]], colors=c)
    for fmt in ("ply", "off", "vtk", "vtp", "vtu"):
        back = roundtrip(mesh, fmt, True, tmp_path)
        np.testing.assert_array_equal(back.colors * 255, np.rint(c * 255))
    back = roundtrip(mesh, "obj", True, tmp_path)
    np.testing.assert_array_equal(back.colors, c)  # OBJ keeps floats


def test_suffix_is_case_insensitive_and_format_overrides(tmp_path: Path) -> None:
    mesh = spmorph.shapes.icosphere(0)
    spmorph.io.write(tmp_path / "UP.PLY", mesh)
    assert spmorph.io.read(tmp_path / "UP.PLY").n_faces == 20
    spmorph.io.write(tmp_path / "mesh.dat", mesh, format="off")
    assert (tmp_path / "mesh.dat").read_text().startswith("OFF")
    assert spmorph.io.read(tmp_path / "mesh.dat", format="off").n_faces == 20

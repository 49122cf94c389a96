"""PLY: files written by plyfile in every encoding, property spellings, polygons, corrupt files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import plyfile
import pytest

import spmorph
from spmorph.errors import FaceIndexError, FormatError, NonFiniteVertexError

V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]])


def _write(path: Path, vertex: np.ndarray, faces: list | np.ndarray | None, *, text: bool = False,
           byte_order: str = "<", face_dtype: str = "i4") -> Path:
    elements = [plyfile.PlyElement.describe(vertex, "vertex")]
    if faces is not None:
        if isinstance(faces, np.ndarray):
            fd = np.empty(len(faces), dtype=[("vertex_indices", face_dtype, (faces.shape[1],))])
            fd["vertex_indices"] = faces
        else:  # ragged: an object array
            fd = np.empty(len(faces), dtype=[("vertex_indices", object)])
            fd["vertex_indices"] = [np.asarray(f, dtype=face_dtype) for f in faces]
        elements.append(plyfile.PlyElement.describe(fd, "face"))
    plyfile.PlyData(elements, text=text, byte_order=byte_order).write(str(path))
    return path


def _vertex(dtype: str = "f4", **extra: tuple[str, np.ndarray]) -> np.ndarray:
    fields = [("x", dtype), ("y", dtype), ("z", dtype)] + [(k, v[0]) for k, v in extra.items()]
    out = np.empty(len(V), dtype=fields)
    out["x"], out["y"], out["z"] = V.T
    for k, (_, values) in extra.items():
        out[k] = values
    return out


F = np.array([[0, 1, 2], [0, 2, 3], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])


@pytest.mark.parametrize("text", [False, True])
@pytest.mark.parametrize("byte_order", ["<", ">"])
@pytest.mark.parametrize("dtype", ["f4", "f8"])
def test_reads_every_encoding(tmp_path: Path, text: bool, byte_order: str, dtype: str) -> None:
    path = _write(tmp_path / "m.ply", _vertex(dtype), F, text=text, byte_order=byte_order)
    mesh = spmorph.io.read(path)
    np.testing.assert_array_equal(mesh.vertices, V)
    np.testing.assert_array_equal(mesh.faces, F)
    assert mesh.vertices.dtype == np.float64 and mesh.faces.dtype == np.int64


@pytest.mark.parametrize("index_type", ["i4", "u4", "i2", "u1"])
def test_index_types(tmp_path: Path, index_type: str) -> None:
    mesh = spmorph.io.read(_write(tmp_path / "m.ply", _vertex(), F, face_dtype=index_type))
    np.testing.assert_array_equal(mesh.faces, F)


def test_vertex_index_spelling(tmp_path: Path) -> None:
    fd = np.empty(len(F), dtype=[("vertex_index", "u4", (3,))])
    fd["vertex_index"] = F
    plyfile.PlyData(
        [
            plyfile.PlyElement.describe(_vertex(), "vertex"),
            plyfile.PlyElement.describe(fd, "face", len_types={"vertex_index": "i4"}),
        ]
    ).write(str(tmp_path / "m.ply"))
    np.testing.assert_array_equal(spmorph.io.read(tmp_path / "m.ply").faces, F)


def test_uchar_colours_with_alpha(tmp_path: Path) -> None:
    rgba = np.arange(20, dtype=np.uint8).reshape(5, 4) * 12
    vertex = _vertex(red=("u1", rgba[:, 0]), green=("u1", rgba[:, 1]), blue=("u1", rgba[:, 2]),
                     alpha=("u1", rgba[:, 3]))
    mesh = spmorph.io.read(_write(tmp_path / "m.ply", vertex, F))
    np.testing.assert_array_equal(mesh.colors, rgba / 255.0)


def test_float_and_ushort_colours(tmp_path: Path) -> None:
    c = np.linspace(0, 1, 15).reshape(5, 3)
    vertex = _vertex(red=("f4", c[:, 0]), green=("f4", c[:, 1]), blue=("f4", c[:, 2]))
    mesh = spmorph.io.read(_write(tmp_path / "f.ply", vertex, F))
    np.testing.assert_allclose(mesh.colors, c, atol=1e-7)
    q = np.rint(c * 65535).astype(np.uint16)
    vertex = _vertex(red=("u2", q[:, 0]), green=("u2", q[:, 1]), blue=("u2", q[:, 2]))
    mesh = spmorph.io.read(_write(tmp_path / "u.ply", vertex, F))
    np.testing.assert_allclose(mesh.colors, c, atol=1e-5)


@pytest.mark.parametrize(("u", "v"), [("s", "t"), ("u", "v"), ("texture_u", "texture_v")])
def test_texture_coordinate_spellings(tmp_path: Path, u: str, v: str) -> None:
    uv = np.linspace(0, 1, 10).reshape(5, 2)
    mesh = spmorph.io.read(
        _write(tmp_path / "m.ply", _vertex(**{u: ("f8", uv[:, 0]), v: ("f8", uv[:, 1])}), F)
    )
    np.testing.assert_array_equal(mesh.uvs, uv)


def test_polygon_faces_are_fan_triangulated(tmp_path: Path) -> None:
    path = _write(tmp_path / "m.ply", _vertex(), [[0, 1, 2, 3], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    mesh = spmorph.io.read(path)
    np.testing.assert_array_equal(mesh.faces, F)  # (0,1,2,3) -> (0,1,2), (0,2,3)


def test_all_quads(tmp_path: Path) -> None:
    mesh = spmorph.io.read(_write(tmp_path / "m.ply", _vertex(), np.array([[0, 1, 2, 3]])))
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3]])


def test_point_cloud_with_normals(tmp_path: Path) -> None:
    n = np.tile([0.0, 0.0, 1.0], (5, 1))
    vertex = _vertex(nx=("f4", n[:, 0]), ny=("f4", n[:, 1]), nz=("f4", n[:, 2]))
    cloud = spmorph.io.read_point_cloud(_write(tmp_path / "p.ply", vertex, None))
    np.testing.assert_array_equal(cloud.points, V)
    np.testing.assert_array_equal(cloud.normals, n)


def test_no_faces_is_an_error_for_read(tmp_path: Path) -> None:
    path = _write(tmp_path / "p.ply", _vertex(), None)
    with pytest.raises(FormatError, match="no faces"):
        spmorph.io.read(path)


def test_extra_elements_and_properties_are_ignored(tmp_path: Path) -> None:
    vertex = _vertex(quality=("f4", np.arange(5.0)))
    fd = np.empty(len(F), dtype=[("vertex_indices", "i4", (3,)), ("flags", "i4")])
    fd["vertex_indices"], fd["flags"] = F, 7
    edge = np.array([(0, 1)], dtype=[("vertex1", "i4"), ("vertex2", "i4")])
    plyfile.PlyData([plyfile.PlyElement.describe(vertex, "vertex"), plyfile.PlyElement.describe(fd, "face"),
                     plyfile.PlyElement.describe(edge, "edge")]).write(str(tmp_path / "m.ply"))
    mesh = spmorph.io.read(tmp_path / "m.ply")
    np.testing.assert_array_equal(mesh.faces, F)


# -- corrupt files ---------------------------------------------------------------


def test_truncated_binary(tmp_path: Path) -> None:
    good = tmp_path / "good.ply"
    spmorph.io.write(good, spmorph.shapes.icosphere(1))
    data = good.read_bytes()
    header_end = data.index(b"end_header\n") + len(b"end_header\n")
    for cut in (10, header_end - 5, header_end + 100, len(data) - 1):
        bad = tmp_path / f"cut{cut}.ply"
        bad.write_bytes(data[:cut])
        with pytest.raises(FormatError) as info:
            spmorph.io.read(bad)
        assert str(bad) in str(info.value)


def test_truncated_ascii(tmp_path: Path) -> None:
    good = tmp_path / "good.ply"
    spmorph.io.write(good, spmorph.shapes.icosphere(1), binary=False)
    bad = tmp_path / "bad.ply"
    bad.write_bytes(good.read_bytes()[:-30])
    with pytest.raises(FormatError, match="bad.ply"):
        spmorph.io.read(bad)


def test_huge_declared_count_fails_fast(tmp_path: Path) -> None:
    bad = tmp_path / "huge.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 900000000000\nproperty float x\n"
                    b"property float y\nproperty float z\nend_header\n0 0 0\n")
    with pytest.raises(FormatError, match="more than the file"):
        spmorph.io.read(bad)


def test_bad_number_in_ascii(tmp_path: Path) -> None:
    bad = tmp_path / "bad.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                   "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n")
    with pytest.raises(FormatError, match="bad.ply"):
        spmorph.io.read(bad)


def test_index_out_of_range(tmp_path: Path) -> None:
    path = _write(tmp_path / "m.ply", _vertex(), np.array([[0, 1, 5]]))
    with pytest.raises(FaceIndexError) as info:
        spmorph.io.read(path)
    assert str(path) in str(info.value) and info.value.path == str(path)
    path = _write(tmp_path / "neg.ply", _vertex(), np.array([[0, 1, -1]]))
    with pytest.raises(FaceIndexError, match="neg.ply"):
        spmorph.io.read(path)


def test_nan_coordinate(tmp_path: Path) -> None:
    vertex = _vertex()
    vertex["y"][2] = np.nan
    path = _write(tmp_path / "nan.ply", vertex, F)
    with pytest.raises(NonFiniteVertexError) as info:
        spmorph.io.read(path)
    assert "nan.ply" in str(info.value)
    assert info.value.vertices.tolist() == [2]


def test_missing_vertex_properties(tmp_path: Path) -> None:
    vd = np.zeros(3, dtype=[("a", "f4"), ("b", "f4")])
    plyfile.PlyData([plyfile.PlyElement.describe(vd, "vertex")]).write(str(tmp_path / "m.ply"))
    with pytest.raises(FormatError, match="no x, y, z"):
        spmorph.io.read_point_cloud(tmp_path / "m.ply")


def test_face_with_two_vertices(tmp_path: Path) -> None:
    path = _write(tmp_path / "m.ply", _vertex(), [[0, 1, 2], [0, 1]])
    with pytest.raises(FormatError, match="fewer than 3 vertices"):
        spmorph.io.read(path)
    path = _write(tmp_path / "text.ply", _vertex(), [[0, 1, 2], [0, 1]], text=True)
    with pytest.raises(FormatError, match="face 1 has 2 vertices"):
        spmorph.io.read(path)

"""OBJ: the reader keeps ``v`` lines as they are; corner syntaxes, polygons, colours, texture baking."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import spmorph
from spmorph.errors import FormatError, NonFiniteVertexError, OptionError
from spmorph.io.texture import bake_texture_colors, sample_bilinear

SQUARE = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"


def _obj(tmp_path: Path, text: str, name: str = "m.obj") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("faces", [
    "f 1 2 3\nf 1 3 4\n",
    "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n",
    "f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n",
    "f -4 -3 -2\nf -4/-4 -2/-2 -1/-1\n",           # relative indices (mixed styles across faces)
    "f 1 2 3 4\n",                                    # a quad, fan-triangulated
    "f 1 2 \\\n 3 4\n",                               # a continuation line
    "f 1 2 3  # comment\n\n# another\nf\t1 3 4\r\n",  # comments, tab, CRLF
])
def test_face_syntaxes(tmp_path: Path, faces: str) -> None:
    vt = "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
    mesh = spmorph.io.read(_obj(tmp_path, SQUARE + vt + faces))
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3]])
    assert mesh.n_vertices == 4


def test_polygon_fan(tmp_path: Path) -> None:
    mesh = spmorph.io.read(_obj(tmp_path, SQUARE + "v 0.5 -1 0\nf 1 5 2 3 4\n"))
    np.testing.assert_array_equal(mesh.faces, [[0, 4, 1], [0, 1, 2], [0, 2, 3]])


def test_relative_indices_count_from_the_current_line(tmp_path: Path) -> None:
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n"
    np.testing.assert_array_equal(spmorph.io.read(_obj(tmp_path, text)).faces, [[0, 1, 2], [0, 1, 3]])


def test_vertices_are_neither_merged_nor_split(tmp_path: Path) -> None:
    # two coincident vertices, one vertex with two different vt (a seam), more vt than v
    text = ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0\n"
            "vt 0.1 0.1\nvt 0.9 0.1\nvt 0.1 0.9\nvt 0.5 0.5\nvt 0.7 0.7\n"
            "f 1/1 2/2 3/3\nf 4/4 3/5 2/2\n")
    mesh = spmorph.io.read(_obj(tmp_path, text))
    assert mesh.n_vertices == 4
    np.testing.assert_array_equal(mesh.vertices[0], mesh.vertices[3])
    # vertex 2 has vt 3 and vt 5: the first corner's wins
    np.testing.assert_array_equal(mesh.uvs, [[0.1, 0.1], [0.9, 0.1], [0.1, 0.9], [0.5, 0.5]])


def test_vertex_colour_extension(tmp_path: Path) -> None:
    text = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n"
    mesh = spmorph.io.read(_obj(tmp_path, text))
    np.testing.assert_array_equal(mesh.colors, np.eye(3))
    text255 = "v 0 0 0 255 0 0\nv 1 0 0 0 255 0\nv 0 1 0 0 0 51\nf 1 2 3\n"
    mesh = spmorph.io.read(_obj(tmp_path, text255, "b.obj"))
    np.testing.assert_allclose(mesh.colors, [[1, 0, 0], [0, 1, 0], [0, 0, 0.2]])


def test_homogeneous_w_and_mixed_widths(tmp_path: Path) -> None:
    mesh = spmorph.io.read(_obj(tmp_path, "v 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nf 1 2 3\n"))
    np.testing.assert_array_equal(mesh.vertices, [[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert mesh.colors is None


def test_other_statements_are_ignored(tmp_path: Path) -> None:
    text = ("mtllib x.mtl\no thing\ng group\ns 1\nusemtl red\n" + SQUARE +
            "vp 0.5\nl 1 2\np 3\nf 1 2 3\ncurv 0 1 1 2\nusemtl blue\nf 1 3 4\n")
    obj = spmorph.io.parse_obj(Path("m.obj"), text.encode())
    assert obj.materials == ["red", "blue"] and obj.mtllibs == ["x.mtl"]
    assert obj.face_material.tolist() == [0, 1]


def test_writer_output(tmp_path: Path) -> None:
    mesh = spmorph.TriMesh([[0, 0, 0], [0.1, 0, 0], [0, 1, 0]], [[0, 1, 2]], uvs=[[0, 0], [1, 0], [0, 1]])
    spmorph.io.write(tmp_path / "w.obj", mesh)
    lines = (tmp_path / "w.obj").read_text().splitlines()
    assert lines[1:] == ["v 0.0 0.0 0.0", "v 0.1 0.0 0.0", "v 0.0 1.0 0.0",
                         "vt 0.0 0.0", "vt 1.0 0.0", "vt 0.0 1.0", "f 1/1 2/2 3/3"]


# -- errors -------------------------------------------------------------------------


@pytest.mark.parametrize(("text", "line", "what"), [
    (SQUARE + "f 1 2 5\n", 5, "out of range"),
    (SQUARE + "f 1 2 3\nf 0 1 2\n", 6, "start at 1"),
    (SQUARE + "f -5 1 2\n", 5, "out of range"),
    (SQUARE + "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 2/9 3/1\n", 9, "texture coordinate index 9"),
    ("v 0 0 0\nv 1 0 zero\nv 0 1 0\nf 1 2 3\n", 2, "'zero' is not a number"),
    ("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", 2, "needs 3 coordinates"),
    (SQUARE + "f 1 2\n", 5, "at least 3"),
    (SQUARE + "f 1 2 x\n", 5, "malformed face corner 'x'"),
    (SQUARE + "f 1/ 2/ 3/\n", 5, "malformed face corner"),
    (SQUARE + "f 1/1/1/1 2 3\n", 5, "malformed face corner"),
])
def test_errors_name_the_line(tmp_path: Path, text: str, line: int, what: str) -> None:
    path = _obj(tmp_path, text)
    with pytest.raises(FormatError, match=what) as info:
        spmorph.io.read(path)
    assert info.value.line == line
    assert info.value.path == str(path)
    assert f"line {line}" in str(info.value)


def test_nan_coordinate(tmp_path: Path) -> None:
    with pytest.raises(NonFiniteVertexError, match="m.obj"):
        spmorph.io.read(_obj(tmp_path, "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"))


def test_not_an_obj(tmp_path: Path) -> None:
    with pytest.raises(FormatError, match="no vertices"):
        spmorph.io.read(_obj(tmp_path, "hello world\nthis is not a mesh\n"))
    path = tmp_path / "bin.obj"
    path.write_bytes(b"\x00\x01\x02garbage")
    with pytest.raises(FormatError, match="NUL byte"):
        spmorph.io.read(path)


def test_no_faces(tmp_path: Path) -> None:
    path = _obj(tmp_path, SQUARE)
    with pytest.raises(FormatError, match="no faces"):
        spmorph.io.read(path)
    assert spmorph.io.read_point_cloud(path).n_points == 4


# -- texture baking -------------------------------------------------------------------


def _texture(tmp_path: Path, name: str = "tex.png") -> tuple[Path, np.ndarray]:
    rng = np.random.default_rng(7)
    pixels = rng.integers(0, 256, (6, 8, 3), dtype=np.uint8)
    Image.fromarray(pixels).save(tmp_path / name)
    return tmp_path / name, pixels / 255.0


TEXTURED = (SQUARE + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.25 0.6\n"
            "f 1/1 2/2 3/3\nf 1/5 3/3 4/4\n")


def test_bake_from_mtl(tmp_path: Path) -> None:
    tex, image = _texture(tmp_path)
    (tmp_path / "m.mtl").write_text("newmtl skin\nKd 1 1 1\nmap_Kd -s 1 1 1 tex.png\n")
    path = _obj(tmp_path, "mtllib m.mtl\nusemtl skin\n" + TEXTURED)
    mesh = spmorph.io.read(path, texture_colors=True)
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.25, 0.6]])
    s = sample_bilinear(image, uv)
    expected = np.stack([(s[0] + s[4]) / 2, s[1], s[2], s[3]])  # vertex 0: mean of its two corners
    np.testing.assert_allclose(mesh.colors, expected, atol=1e-12)
    # corners: pixel centres at the ends of the unit square, v flipped
    np.testing.assert_allclose(s[3], image[0, 0])
    np.testing.assert_allclose(s[1], image[-1, -1])


def test_bake_with_explicit_texture_and_by_name(tmp_path: Path) -> None:
    tex, _ = _texture(tmp_path, "other.png")
    path = _obj(tmp_path, TEXTURED, "cow_triangulated.obj")
    with pytest.raises(FormatError, match="no texture image found"):
        spmorph.io.read(path, texture_colors=True)
    a = spmorph.io.read(path, texture=tex)
    _texture(tmp_path, "cow_texture.png")  # found beside the file by its name
    b = spmorph.io.read(path, texture_colors=True)
    np.testing.assert_array_equal(a.colors, b.colors)


def test_bake_errors(tmp_path: Path) -> None:
    path = _obj(tmp_path, SQUARE + "f 1 2 3\n")
    with pytest.raises(FormatError, match="no face corner has a texture coordinate"):
        spmorph.io.read(path, texture_colors=True)
    with pytest.raises(FormatError, match="no such file"):
        spmorph.io.read(_obj(tmp_path, TEXTURED, "t.obj"), texture=tmp_path / "missing.png")
    (tmp_path / "bad.png").write_bytes(b"not an image")
    with pytest.raises(FormatError, match="cannot be decoded"):
        spmorph.io.read(_obj(tmp_path, TEXTURED, "t.obj"), texture=tmp_path / "bad.png")
    spmorph.io.write(tmp_path / "m.ply", spmorph.shapes.icosphere(0))
    with pytest.raises(OptionError, match="OBJ files only"):
        spmorph.io.read(tmp_path / "m.ply", texture_colors=True)


def test_bake_function_ignores_corners_without_uv() -> None:
    img = np.zeros((2, 2, 3))
    img[0, 0] = 1.0  # top-left
    F = np.array([[0, 1, 2]])
    uv = np.array([[[0.0, 1.0], [np.nan, np.nan], [1.0, 0.0]]])
    out = bake_texture_colors(img, F, uv, 4)
    np.testing.assert_array_equal(out[:, 0], [1.0, 0.0, 0.0, 0.0])

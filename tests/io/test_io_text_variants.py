"""Text formats with a byte-order mark, CRLF line ends and blank lines read as the clean file.

Python-only number syntax (``1_0``) is refused; awkward files of other tools
are read.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph.errors import FormatError

BOM = b"\xef\xbb\xbf"
# the text forms spmorph writes, and where each may take blank lines (between statements / lines)
TEXT = [("m.obj", True), ("m.off", True), ("m.ply", False), ("m.stl", False), ("m.vtk", False),
        ("m.vtp", False), ("m.vtu", False)]


def _mesh() -> spmorph.TriMesh:
    mesh = spmorph.shapes.icosphere(1)
    return mesh.replace(colors=np.random.default_rng(0).integers(0, 256, (mesh.n_vertices, 3)))


def _variants(clean: bytes, suffix: str) -> dict[str, bytes]:
    lines = clean.split(b"\n")
    if suffix == ".ply":  # blank lines in the body only: a PLY header has none
        end = lines.index(b"end_header") + 1
        blank = b"\n".join(lines[:end] + [b""] + [x for ln in lines[end:] for x in (ln, b"")])
    elif suffix in (".vtp", ".vtu"):
        blank = clean.replace(b">\n", b">\n\n")
    elif suffix == ".vtk":  # not the title line (line 2), which may itself be blank
        blank = b"\n".join(lines[:2] + [x for ln in lines[2:] for x in (ln, b"")])
    else:
        blank = b"\n".join(x for ln in lines for x in (ln, b"", b"  "))
    return {"bom": BOM + clean, "crlf": clean.replace(b"\n", b"\r\n"), "blank": blank,
            "all": BOM + blank.replace(b"\n", b"\r\n")}


@pytest.mark.parametrize(("name", "_"), TEXT)
@pytest.mark.parametrize("variant", ["bom", "crlf", "blank", "all"])
def test_variants_read_as_the_clean_file(tmp_path: Path, name: str, _: bool, variant: str) -> None:
    clean_path = tmp_path / name
    spmorph.write(clean_path, _mesh(), binary=False, colors=True)
    clean = spmorph.read(clean_path)
    path = tmp_path / f"{variant}{clean_path.suffix}"
    path.write_bytes(_variants(clean_path.read_bytes(), clean_path.suffix)[variant])
    mesh = spmorph.read(path)
    np.testing.assert_array_equal(mesh.vertices, clean.vertices)
    np.testing.assert_array_equal(mesh.faces, clean.faces)
    if clean.colors is None:
        assert mesh.colors is None
    else:
        np.testing.assert_array_equal(mesh.colors, clean.colors)


def test_obj_with_bom_keeps_its_first_vertex(tmp_path: Path) -> None:
    path = tmp_path / "bom.obj"
    path.write_bytes(BOM + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    mesh = spmorph.read(path)
    assert mesh.n_vertices == 3
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2]])


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("u.obj", "v 0 0 0\nv 1_0 0 0\nv 0 1 0\nf 1 2 3\n"),
        ("u.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1_0\n"),
        ("u.off", "OFF\n3 1 0\n0 0 0\n1_0 0 0\n0 1 0\n3 0 1 2\n"),
        (
            "u.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1_0 0 0\n0 1 0\n3 0 "
            "1 2\n",
        ),
        (
            "u.stl",
            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1_0 0 0\nvertex 0 1 0\nendloop\n"
            "endfacet\nendsolid\n",
        ),
        (
            "u.vtk",
            "# vtk DataFile Version 4.2\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n0 0 0 1_0 0 0 0 1 0\n"
            "POLYGONS 1 4\n3 0 1 2\n",
        ),
    ],
)
def test_digit_separators_are_refused(tmp_path: Path, name: str, text: str) -> None:
    """Python's float('1_0') is 10.0; no mesh format allows it (nor does C's strtod)."""
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(FormatError, match="1_0") as info:
        spmorph.read(path)
    assert info.value.line is not None and "\n" not in str(info.value)


def test_vtp_digit_separators_are_refused(tmp_path: Path) -> None:
    spmorph.write(tmp_path / "a.vtp", spmorph.shapes.icosphere(0), binary=False)
    text = (tmp_path / "a.vtp").read_text()
    first = text.split('Name="Points" NumberOfComponents="3" format="ascii">\n', 1)
    (tmp_path / "b.vtp").write_text(
        first[0] + 'Name="Points" NumberOfComponents="3" format="ascii">\n1_0 ' + first[1]
    )
    with pytest.raises(FormatError, match="1_0"):
        spmorph.read(tmp_path / "b.vtp")


def test_ply_vertex_element_with_list_properties(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    header = (
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "property list uchar int neighbours\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    )
    body = "0 0 0 2 1 2 255 0 0\n1 0 0 0 0 255 0\n0 1 0 1 0 0 0 255\n3 0 1 2\n"
    (tmp_path / "l.ply").write_text(header + body)
    with caplog.at_level(logging.INFO, logger="spmorph.io"):
        mesh = spmorph.read(tmp_path / "l.ply")
    np.testing.assert_array_equal(mesh.vertices, [[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    np.testing.assert_array_equal(mesh.colors, np.eye(3))
    assert "neighbours" in caplog.text  # the note that the list property was ignored
    # the same in binary
    import warnings

    import plyfile

    with warnings.catch_warnings():  # plyfile's loadtxt warns on the empty list of vertex 1
        warnings.simplefilter("ignore", UserWarning)
        ascii_ply = plyfile.PlyData.read(str(tmp_path / "l.ply"))
    plyfile.PlyData(ascii_ply.elements, text=False, byte_order="<").write(str(tmp_path / "b.ply"))
    np.testing.assert_array_equal(spmorph.read(tmp_path / "b.ply").vertices, mesh.vertices)


def test_stl_blank_line_before_endsolid(tmp_path: Path) -> None:
    text = ("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
            "endfacet\n\nendsolid t\n")
    (tmp_path / "t.stl").write_text(text)
    mesh = spmorph.read(tmp_path / "t.stl")
    assert mesh.n_faces == 1 and mesh.n_vertices == 3


def test_junk_obj_fails_on_its_first_line(tmp_path: Path) -> None:
    path = tmp_path / "junk.obj"
    path.write_bytes(b"%$!garbage that is no OBJ\n" + b"v 0 0 0\n" * 200000)
    with pytest.raises(FormatError, match="not an OBJ") as info:
        spmorph.read(path)
    assert info.value.line == 1

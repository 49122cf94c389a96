"""The sample meshes of spmorph.datasets load with their documented counts and topology.

Each test skips (with the reason) when the data folder or the file is
absent.  Baked texture colours are compared with the shipped
``*_vertex_colors.ply``: those store round(255 c) of the same means, so the
difference is at most half a step, 0.5/255 (observed: exactly that bound,
and equality after rounding).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from io_helpers import data_folder, sample

import spmorph
from spmorph.errors import OptionError
from spmorph.io import datasets

ALL = datasets.names()


@pytest.mark.parametrize("name", ALL)
def test_documented_counts_and_topology(name: str) -> None:
    record = datasets.info(name)
    mesh = spmorph.io.read(sample(name))
    assert (mesh.n_vertices, mesh.n_faces) == (record.n_vertices, record.n_faces)
    if record.genus is not None:
        assert mesh.genus == record.genus
    if record.n_boundary_loops is not None:
        assert mesh.n_boundary_loops == record.n_boundary_loops
    if record.euler_characteristic is not None:
        assert mesh.euler_characteristic == record.euler_characteristic
    if record.closed is not None:
        assert mesh.is_closed == record.closed
    if record.color == "rgb":
        assert mesh.colors is not None and mesh.colors.shape == (mesh.n_vertices, 3)
    if record.color in ("uv", "uv+texture"):
        assert mesh.uvs is not None


def test_the_readme_examples() -> None:
    face = spmorph.io.read(sample("ict_face"))
    assert (face.n_vertices, face.n_faces, face.n_boundary_loops, face.euler_characteristic) == (
        9409,
        18460,
        4,
        -2,
    )
    assert face.area == pytest.approx(836.8, abs=0.05)
    assert spmorph.io.read(sample("spot")).genus == 0 and spmorph.io.read(sample("spot")).is_closed
    assert spmorph.io.read(sample("bob")).genus == 1
    mp = spmorph.io.read(sample("mediapipe_face"))
    assert (mp.n_vertices, mp.n_faces, mp.n_boundary_loops) == (468, 898, 1)
    ogre = spmorph.io.read(sample("ogre"))
    assert (ogre.n_vertices, ogre.n_faces, ogre.n_boundary_loops) == (19985, 39856, 1)
    rig = spmorph.io.read(sample("ict_head"))
    assert rig.n_vertices == 26719  # not split by texture coordinate (a splitting loader gives ~258k)


def test_ict_rig_face_region_matches_the_face_ply() -> None:
    rig = spmorph.io.read(sample("ict_head"))
    face = spmorph.io.read(sample("ict_face"))
    np.testing.assert_allclose(rig.vertices[:9409], face.vertices, atol=1e-5)  # the PLY stores float32
    # the same triangles: the PLY lists the (0,1,2) halves of the 9230 quads first, then the (0,2,3) halves
    quads = face.n_faces // 2
    np.testing.assert_array_equal(rig.faces[0 : face.n_faces : 2], face.faces[:quads])
    np.testing.assert_array_equal(rig.faces[1 : face.n_faces : 2], face.faces[quads:])


@pytest.mark.parametrize(
    ("obj", "ply"), [("spot", "spot_colors"), ("bob", "bob_colors"), ("ogre", "ogre_colors")]
)
@pytest.mark.slow  # real meshes and their texture images
def test_texture_baking_reproduces_the_shipped_colours(obj: str, ply: str) -> None:
    sample(obj), sample(ply)
    baked = datasets.load(obj, texture_colors=True)
    shipped = spmorph.io.read(sample(ply))
    assert baked.n_vertices == shipped.n_vertices
    np.testing.assert_array_equal(baked.faces, shipped.faces)
    diff = np.abs(baked.colors - shipped.colors)
    assert diff.max() <= 0.5 / 255 + 1e-12
    np.testing.assert_array_equal(np.rint(baked.colors * 255), np.rint(shipped.colors * 255))


@pytest.mark.slow  # real meshes and their texture images
def test_bob_texture_comes_from_its_mtl() -> None:
    path = sample("bob")
    a = spmorph.io.read(path, texture_colors=True)  # bob_tri.mtl: map_Kd bob_diffuse.png
    b = spmorph.io.read(path, texture=path.parent / "bob_diffuse.png")
    np.testing.assert_array_equal(a.colors, b.colors)


def test_point_clouds_of_samples() -> None:
    cloud = spmorph.io.read_point_cloud(sample("spot_colors"))
    assert cloud.n_points == 2930 and cloud.colors is not None


# -- the registry and the folder lookup -----------------------------------------------


def test_registry() -> None:
    assert set(datasets.REGISTRY) == set(ALL)
    assert datasets.info("spot_triangulated.obj").name == "spot"
    with pytest.raises(OptionError, match="known ones are"):
        datasets.info("teapot")
    with pytest.raises(TypeError):
        datasets.REGISTRY["x"] = datasets.REGISTRY["spot"]  # type: ignore[index]


def test_available_lists_present_files() -> None:
    data = data_folder()
    present = datasets.available()
    assert present and all((data / datasets.info(n).filename).is_file() for n in present)


def test_env_var_pointing_nowhere(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SPMORPH_DATA", str(tmp_path / "nowhere"))
    with pytest.raises(datasets.DataNotFoundError, match="SPMORPH_DATA") as info:
        datasets.data_dir()
    assert isinstance(info.value, FileNotFoundError) and isinstance(info.value, spmorph.SpmorphError)
    assert datasets.available() == []
    with pytest.raises(datasets.DataNotFoundError):
        datasets.load("spot")


def test_env_var_wins(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SPMORPH_DATA", str(tmp_path))
    assert datasets.data_dir() == tmp_path
    spmorph.io.write(tmp_path / "lapy_icosahedron.off", spmorph.shapes.icosphere(0))
    assert datasets.available() == ["lapy_icosahedron"]
    assert datasets.load("lapy_icosahedron").n_faces == 20
    with pytest.raises(datasets.DataNotFoundError, match="'spot' is not in the data folder"):
        datasets.path("spot")


def test_no_folder_anywhere(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SPMORPH_DATA", raising=False)
    monkeypatch.setattr(
        datasets, "_candidates", lambda: [("<here>", tmp_path / "a"), ("<there>", tmp_path / "b")]
    )
    with pytest.raises(datasets.DataNotFoundError) as info:
        datasets.data_dir()
    message = str(info.value)
    assert str(tmp_path / "a") in message and str(tmp_path / "b") in message and "SPMORPH_DATA=" in message


def test_default_location_is_beside_the_repository(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SPMORPH_DATA", raising=False)
    repo = Path(datasets.__file__).resolve().parents[3]
    assert datasets._candidates()[0][1] == repo.parent / "shared" / "data"

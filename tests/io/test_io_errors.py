"""Malformed input is a FormatError naming the file; writes are atomic and never clobber by default."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph.errors import FormatError, OptionError, OutputExistsError, SpmorphError
from spmorph.io import _ply

FORMATS = spmorph.io.FORMATS


def _garbage(seed: int, size: int = 1000) -> bytes:
    return np.random.default_rng(seed).integers(0, 256, size, dtype=np.uint8).tobytes()


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_garbage_bytes(tmp_path: Path, fmt: str, seed: int) -> None:
    path = tmp_path / f"garbage.{fmt}"
    path.write_bytes(_garbage(seed))
    with pytest.raises(FormatError) as info:
        spmorph.io.read(path)
    assert info.value.path == str(path) and str(path) in str(info.value)


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("content", [b"", b"hello world\nthis is not a mesh\n", b"\xff\xfe\xfd text \n" * 20])
def test_text_garbage_and_empty_files(tmp_path: Path, fmt: str, content: bytes) -> None:
    path = tmp_path / f"bad.{fmt}"
    path.write_bytes(content)
    with pytest.raises(FormatError, match="bad"):
        spmorph.io.read(path)


@pytest.mark.parametrize("fmt", FORMATS)
def test_truncated_files(tmp_path: Path, fmt: str) -> None:
    good = tmp_path / f"good.{fmt}"
    spmorph.io.write(good, spmorph.shapes.icosphere(2))
    data = good.read_bytes()
    for frac in (0.3, 0.7):
        bad = tmp_path / f"cut.{fmt}"
        bad.write_bytes(data[: int(len(data) * frac)])
        with pytest.raises(SpmorphError, match="cut"):  # FormatError, or a MeshError when a text file cut
            spmorph.io.read(bad)                         # at a line end is well formed but inconsistent


@pytest.mark.parametrize("fmt", FORMATS)
def test_missing_file_and_directory(tmp_path: Path, fmt: str) -> None:
    with pytest.raises(FormatError, match="no such file") as info:
        spmorph.io.read(tmp_path / f"absent.{fmt}")
    assert info.value.path == str(tmp_path / f"absent.{fmt}")
    (tmp_path / f"dir.{fmt}").mkdir()
    with pytest.raises(FormatError, match="directory"):
        spmorph.io.read(tmp_path / f"dir.{fmt}")


def test_unknown_format(tmp_path: Path) -> None:
    with pytest.raises(OptionError, match="'ply', 'obj', 'off', 'stl', 'vtk', 'vtp', 'vtu'"):
        spmorph.io.read(tmp_path / "mesh.xyz")
    with pytest.raises(OptionError, match="valid values are"):
        spmorph.io.write(tmp_path / "mesh.ply", spmorph.shapes.icosphere(0), format="glb")
    with pytest.raises(OptionError):
        spmorph.io.read_point_cloud(tmp_path / "mesh.stl")


def test_write_needs_a_trimesh(tmp_path: Path) -> None:
    with pytest.raises(TypeError, match="TriMesh"):
        spmorph.io.write(tmp_path / "m.ply", np.zeros((3, 3)))  # type: ignore[arg-type]


# -- atomic writes -----------------------------------------------------------------------


def test_overwrite_false_refuses(tmp_path: Path) -> None:
    mesh = spmorph.shapes.icosphere(0)
    target = tmp_path / "m.ply"
    spmorph.io.write(target, mesh)
    before = target.read_bytes()
    with pytest.raises(OutputExistsError, match="overwrite=True"):
        spmorph.io.write(target, spmorph.shapes.icosphere(1))
    assert target.read_bytes() == before
    spmorph.io.write(target, spmorph.shapes.icosphere(1), overwrite=True)
    assert spmorph.io.read(target).n_faces == 80
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.ply"]


@pytest.mark.parametrize("existing", [False, True])
def test_failed_write_leaves_nothing_behind(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, existing: bool
) -> None:
    target = tmp_path / "m.ply"
    if existing:
        target.write_bytes(b"old content")

    def half_then_fail(path: Path, *args: object, **kwargs: object) -> None:
        path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 12\n")  # a partial file
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(_ply, "write_ply", half_then_fail)
    with pytest.raises(RuntimeError, match="disk on fire"):
        spmorph.io.write(target, spmorph.shapes.icosphere(0), overwrite=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == (["m.ply"] if existing else [])
    if existing:
        assert target.read_bytes() == b"old content"


def test_interrupted_write_leaves_nothing_behind(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def interrupted(path: Path, *args: object, **kwargs: object) -> None:
        path.write_bytes(b"partial")
        raise KeyboardInterrupt

    monkeypatch.setattr(_ply, "write_ply", interrupted)
    with pytest.raises(KeyboardInterrupt):
        spmorph.io.write(tmp_path / "m.ply", spmorph.shapes.icosphere(0))
    assert list(tmp_path.iterdir()) == []


def test_write_into_a_missing_folder(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="does not exist"):
        spmorph.io.write(tmp_path / "nope" / "m.ply", spmorph.shapes.icosphere(0))


def test_written_file_has_normal_permissions(tmp_path: Path) -> None:
    import os
    import stat

    umask = os.umask(0o022)
    os.umask(umask)
    spmorph.io.write(tmp_path / "m.obj", spmorph.shapes.icosphere(0))
    mode = stat.S_IMODE((tmp_path / "m.obj").stat().st_mode)
    assert mode == 0o666 & ~umask

"""Readers that cannot be made to hang or exhaust memory: special files, sizes, parse memory, textures.

The special files (FIFO, a symbolic link to /dev/zero, a symbolic link loop)
are read in a child process under a timeout, so that a regression fails the
test instead of hanging the suite.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import tracemalloc
import zlib
from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph.errors import FilePermissionError, FormatError, MissingFileError, SpmorphError

SRC = Path(__file__).resolve().parents[2] / "src"
_CHILD = """
import json, sys
sys.path.insert(0, sys.argv[1])
import spmorph
out = {}
for path in sys.argv[2:]:
    try:
        spmorph.read(path, texture_colors=path.endswith(".obj") and "tex" in path)
        out[path] = "read"
    except spmorph.SpmorphError as exc:
        out[path] = type(exc).__name__ + ": " + str(exc)
print(json.dumps(out))
"""


def _read_in_child(paths: list[Path], timeout: float = 60.0) -> dict[str, str]:
    done = subprocess.run([sys.executable, "-c", _CHILD, str(SRC), *map(str, paths)], capture_output=True,
                          text=True, timeout=timeout, env=os.environ | {"SPMORPH_MAX_BYTES": str(50 * 2**20)})
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this platform")
@pytest.mark.slow
def test_special_files_are_refused_without_blocking(tmp_path: Path) -> None:
    paths = []
    for suffix in spmorph.io.FORMATS:
        fifo = tmp_path / f"fifo.{suffix}"
        os.mkfifo(fifo)
        zero = tmp_path / f"zero.{suffix}"
        zero.symlink_to("/dev/zero")
        loop = tmp_path / f"loop.{suffix}"
        loop.symlink_to(tmp_path / f"loop2.{suffix}")
        (tmp_path / f"loop2.{suffix}").symlink_to(loop)
        paths += [fifo, zero, loop]
    start = time.monotonic()
    results = _read_in_child(paths)
    assert time.monotonic() - start < 60
    for path in paths:
        message = results[str(path)]
        assert message.startswith("FormatError"), message
        kind = {"fifo": "a FIFO", "zero": "a character device", "loop": "symbolic link loop"}[path.stem]
        assert kind in message and str(path) in message


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this platform")
@pytest.mark.slow
def test_texture_fifo_is_refused(tmp_path: Path) -> None:
    (tmp_path / "tex.obj").write_text("mtllib tex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                      "usemtl m\nf 1/1 2/2 3/3\n")
    (tmp_path / "tex.mtl").write_text("newmtl m\nmap_Kd tex.png\n")
    os.mkfifo(tmp_path / "tex.png")
    message = _read_in_child([tmp_path / "tex.obj"])[str(tmp_path / "tex.obj")]
    assert message.startswith("FormatError") and "a FIFO" in message and "tex.png" in message


def test_missing_and_unreadable_files_are_os_errors_too(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    with pytest.raises(FileNotFoundError) as info:
        spmorph.read(tmp_path / "absent.ply")
    assert isinstance(info.value, MissingFileError) and isinstance(info.value, SpmorphError)
    (tmp_path / "dangling.obj").symlink_to(tmp_path / "nowhere.obj")
    with pytest.raises(MissingFileError, match="symbolic link to a missing file"):
        spmorph.read(tmp_path / "dangling.obj")
    locked = tmp_path / "locked.ply"
    spmorph.write(locked, spmorph.shapes.icosphere(0))
    locked.chmod(0)
    try:
        if os.access(locked, os.R_OK):  # root reads a mode-000 file: have the OS refuse as it would others
            def refuse(*args: object, **kwargs: object) -> int:
                raise PermissionError(13, "Permission denied")

            monkeypatch.setattr("spmorph.io._common.os.open", refuse)
        with pytest.raises(PermissionError) as perm:
            spmorph.read(locked)
        assert isinstance(perm.value, FilePermissionError)
    finally:
        locked.chmod(0o644)


# -- declared sizes and compressed data ------------------------------------------------------


def _bomb_vtu(path: Path, points: int) -> None:
    """A VTU whose zlib-compressed points inflate to ``points * 24`` bytes of zeros (a few KB on disk)."""
    raw = bytes(24 * points)
    block = 1 << 20
    blocks = [zlib.compress(raw[i:i + block], 9) for i in range(0, len(raw), block)]
    header = np.array(
        [len(blocks), block, len(raw) % block] + [len(b) for b in blocks], dtype="<u8"
    ).tobytes()
    conn = np.array([0, 1, 2], dtype="<i8").tobytes()
    plain = lambda b: (np.array([len(b)], dtype="<u8").tobytes() + b)  # noqa: E731
    payload = header + b"".join(blocks)
    cells = plain(conn) + plain(np.array([3], "<i8").tobytes()) + plain(np.array([5], "u1").tobytes())
    xml = (f'<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
           f'header_type="UInt64" compressor="vtkZLibDataCompressor"><UnstructuredGrid>'
           f'<Piece NumberOfPoints="{points}" NumberOfCells="1"><Points>'
           f'<DataArray type="Float64" NumberOfComponents="3" format="appended" offset="0"/></Points><Cells>'
           f'<DataArray type="Int64" Name="connectivity" format="appended" offset="{len(payload)}"/>'
           f'</Cells></Piece></UnstructuredGrid><AppendedData encoding="raw">_')
    path.write_bytes(xml.encode() + payload + cells + b"</AppendedData></VTKFile>")


@pytest.mark.slow
def test_compressed_bomb_is_refused_before_inflating(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "bomb.vtu"
    _bomb_vtu(path, 10_000_000)  # 240 MB of points from ~240 KB
    assert path.stat().st_size < 1_000_000
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(100 * 2**20))
    tracemalloc.start()
    with pytest.raises(FormatError, match="NumberOfPoints.*more than the limit"):
        spmorph.read(path)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 20 * 2**20


def test_lying_block_header_cannot_inflate_past_it(tmp_path: Path) -> None:
    """A block that inflates to more than its header says is an error, found with a bounded output."""
    spmorph.write(tmp_path / "ok.vtp", spmorph.shapes.icosphere(1))
    data = (tmp_path / "ok.vtp").read_bytes()
    at = data.index(b"_", data.index(b"<AppendedData")) + 1
    header = np.frombuffer(data[at:at + 24], "<u8")
    n, block, last = (int(x) for x in header)
    assert n >= 1
    evil = zlib.compress(bytes(10 * 2**20))
    first = np.array([1, block, last] + [len(evil)], "<u8").tobytes()
    (tmp_path / "evil.vtp").write_bytes(data[:at] + first + evil + data[at + 24 + 8 * n:])
    tracemalloc.start()
    with pytest.raises(FormatError, match="block 0"):
        spmorph.read(tmp_path / "evil.vtp")
    assert tracemalloc.get_traced_memory()[1] < 5 * 2**20
    tracemalloc.stop()


def test_structured_points_header_allocates_nothing(tmp_path: Path) -> None:
    path = tmp_path / "grid.vtk"
    path.write_bytes(b"# vtk DataFile Version 3.0\nbomb\nASCII\nDATASET STRUCTURED_POINTS\n"
                     b"DIMENSIONS 1000 1000 1000\nSPACING 1 1 1\nORIGIN 0 0 0\n")
    assert path.stat().st_size < 150
    with pytest.raises(FormatError, match="STRUCTURED_POINTS: spmorph reads surface meshes"):
        spmorph.read(path)


# -- parse memory -----------------------------------------------------------------------------


def _text_meshes(folder: Path) -> list[Path]:
    rng = np.random.default_rng(0)
    n = 20000
    V = rng.integers(0, 9, (n, 3))
    F = rng.integers(0, n, (2 * n, 3))
    Q = rng.integers(0, n, (n, 4))
    files = {
        "ints.obj": "".join(f"v {a} {b} {c}\n" for a, b, c in V.tolist())
        + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in F.tolist()),
        "quads.obj": "".join(f"v {a} {b} {c}\nvt 0.5 0.5\n" for a, b, c in V.tolist())
        + "".join(f"f {a + 1}/1 {b + 1}/1 {c + 1}/1 {d + 1}/1\n" for a, b, c, d in Q.tolist()),
        "ints.off": f"OFF\n{n} {2 * n} 0\n" + "".join(f"{a} {b} {c}\n" for a, b, c in V.tolist())
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in F.tolist()),
    }
    paths = []
    for name, text in files.items():
        (folder / name).write_text(text)
        paths.append(folder / name)
    mesh = spmorph.shapes.torus(n_major=60, n_minor=40)
    mesh = mesh.replace(colors=rng.integers(0, 256, (mesh.n_vertices, 3)))
    for name in ("m.obj", "m.off", "m.ply", "m.stl", "m.vtk", "m.vtp", "m.vtu"):
        spmorph.write(folder / name, mesh, binary=False, colors=True)
        paths.append(folder / name)
    return paths


@pytest.mark.slow
def test_parse_memory_stays_within_each_readers_estimate(tmp_path: Path) -> None:
    """The constants each text reader checks before parsing bound its measured peak (tracemalloc)."""
    from spmorph.io import _obj, _off, _ply, _stl, _vtk, _vtkxml
    from spmorph.io._common import parse_estimate

    costs = {".obj": _obj.PARSE_COST, ".off": _off.PARSE_COST, ".ply": _ply.ASCII_PARSE_COST,
             ".stl": _stl.ASCII_PARSE_COST, ".vtk": _vtk.ASCII_PARSE_COST, ".vtp": _vtkxml.XML_PARSE_COST,
             ".vtu": _vtkxml.XML_PARSE_COST}
    for path in _text_meshes(tmp_path):
        data = path.read_bytes()
        mesh = spmorph.read(path)  # warm: imports and caches are not the parser's
        arrays = (
            mesh.vertices.nbytes + mesh.faces.nbytes * 2 + (0 if mesh.colors is None else mesh.colors.nbytes)
        )
        tracemalloc.start()
        spmorph.read(path)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        estimate = parse_estimate(data, *costs[path.suffix]) + len(data) + arrays
        assert peak <= estimate, f"{path.name}: peak {peak} > estimate {estimate}"


def test_text_parse_refused_under_a_small_limit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A valid OBJ whose parse needs more than the limit is refused before parsing, naming the estimate."""
    path = _text_meshes(tmp_path)[0]
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(3 * path.stat().st_size))
    tracemalloc.start()
    with pytest.raises(FormatError, match="parsing this .* OBJ file needs about .* more than the limit"):
        spmorph.read(path)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 3 * path.stat().st_size


# -- textures ---------------------------------------------------------------------------------


def _textured(folder: Path, map_kd: str, mtllib: str = "m.mtl") -> Path:
    (folder / "m.obj").write_text(f"mtllib {mtllib}\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                  "usemtl skin\nf 1/1 2/2 3/3\n")
    (folder / "m.mtl").write_text(f"newmtl skin\nmap_Kd {map_kd}\n")
    return folder / "m.obj"


def test_texture_pixels_checked_before_decoding(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from PIL import Image

    Image.new("L", (6000, 6000)).save(tmp_path / "big.png")  # 36 Mpx in ~40 KB
    assert (tmp_path / "big.png").stat().st_size < 200_000
    path = _textured(tmp_path, "big.png")
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(100 * 2**20))
    tracemalloc.start()
    with pytest.raises(FormatError, match="6000 x 6000 pixels would need .* more than the limit"):
        spmorph.read(path, texture_colors=True)
    assert tracemalloc.get_traced_memory()[1] < 20 * 2**20
    tracemalloc.stop()


@pytest.mark.parametrize("where", ["../outside.png", "/tmp/outside.png", "link.png"])
def test_texture_paths_stay_inside_the_models_folder(tmp_path: Path, where: str) -> None:
    from PIL import Image

    model = tmp_path / "model"
    model.mkdir()
    Image.new("RGB", (2, 2), (255, 0, 0)).save(tmp_path / "outside.png")
    (model / "link.png").symlink_to(tmp_path / "outside.png")
    target = where if where != "/tmp/outside.png" else str(tmp_path / "outside.png")
    path = _textured(model, target)
    with pytest.raises(FormatError, match="outside the model's folder.*allow_external_textures=True"):
        spmorph.read(path, texture_colors=True)
    mesh = spmorph.read(path, texture_colors=True, allow_external_textures=True)
    np.testing.assert_array_equal(mesh.colors, [[1, 0, 0]] * 3)


def test_mtllib_outside_the_folder_is_refused(tmp_path: Path) -> None:
    model = tmp_path / "model"
    model.mkdir()
    path = _textured(model, "t.png", mtllib="../m.mtl")
    with pytest.raises(FormatError, match="mtllib '../m.mtl' points outside"):
        spmorph.read(path, texture_colors=True)

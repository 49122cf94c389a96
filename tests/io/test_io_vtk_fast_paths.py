"""The VTK readers' and writers' fast paths: blocks inflated in threads, 32-bit VTP cells."""

from __future__ import annotations

import zlib
from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph.errors import FormatError
from spmorph.io import _vtkxml


def _blocks(data: bytes) -> tuple[int, list[tuple[int, int]]]:
    """The first appended array's compressed blocks: where its header starts, and (start, size) of each."""
    at = data.index(b"_", data.index(b"<AppendedData")) + 1
    n = int(np.frombuffer(data[at:at + 8], "<u8")[0])
    sizes = np.frombuffer(data[at + 24:at + 24 + 8 * n], "<u8").astype(int).tolist()
    starts = (at + 24 + 8 * n + np.cumsum([0] + sizes[:-1])).tolist()
    return at, list(zip(starts, sizes, strict=True))


@pytest.fixture
def big_vtp(tmp_path: Path) -> tuple[spmorph.TriMesh, Path]:
    mesh = spmorph.shapes.torus(n_major=400, n_minor=250)  # 100,000 points: 2.4 MB, 74 blocks of 32 KiB
    path = tmp_path / "big.vtp"
    spmorph.write(path, mesh)
    _, blocks = _blocks(path.read_bytes())
    assert len(blocks) >= _vtkxml._PARALLEL_BLOCKS
    return mesh, path


def test_threaded_and_sequential_inflation_read_the_same(big_vtp, monkeypatch: pytest.MonkeyPatch) -> None:
    mesh, path = big_vtp
    threaded = spmorph.read(path)
    monkeypatch.setattr(_vtkxml, "_workers", lambda blocks: 1)
    sequential = spmorph.read(path)
    for m in (threaded, sequential):
        assert m.vertices.tobytes() == mesh.vertices.tobytes()
        np.testing.assert_array_equal(m.faces, mesh.faces)


@pytest.mark.parametrize("workers", [1, 4])
def test_the_first_corrupt_block_is_the_one_named(big_vtp, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                  workers: int) -> None:
    _, path = big_vtp
    data = bytearray(path.read_bytes())
    _, blocks = _blocks(bytes(data))
    for index in (60, 10):  # two corrupt blocks, in different threads' shares: the lower one is reported
        start, size = blocks[index]
        data[start:start + size] = zlib.compress(bytes(size))[:size].ljust(size, b"\x01")[::-1]
    bad = tmp_path / "bad.vtp"
    bad.write_bytes(bytes(data))
    monkeypatch.setattr(_vtkxml, "_workers", lambda blocks: workers)
    with pytest.raises(FormatError, match=r"bad\.vtp.*DataArray 'Points'.*compressed block 10 "):
        spmorph.read(bad)


def test_vtp_cells_are_32_bit_and_read_by_vtk(tmp_path: Path) -> None:
    mesh = spmorph.shapes.icosphere(2)
    for suffix in (".vtp", ".vtu"):
        path = tmp_path / f"m{suffix}"
        spmorph.write(path, mesh)
        head = path.read_bytes().split(b"<AppendedData")[0].decode()
        assert 'type="Int32" Name="connectivity"' in head and 'type="Int32" Name="offsets"' in head
        np.testing.assert_array_equal(spmorph.read(path).faces, mesh.faces)
        pv = pytest.importorskip("pyvista")
        ref = pv.read(path)
        cells = ref.regular_faces if suffix == ".vtp" else ref.cells_dict[5]
        np.testing.assert_array_equal(cells, mesh.faces)

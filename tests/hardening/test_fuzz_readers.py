"""Property-based fuzzing of every reader, with a bounded budget (docs/hardening.md).

For each file format (PLY ASCII and binary, OBJ, OFF, STL ASCII and binary,
VTK, VTU) :func:`spmorph.io.read` gets random bytes and mutations of a small
valid file (truncation, byte flips, inserted and deleted runs, changed
numbers - which include the header counts); :func:`spmorph.io.read_point_cloud`
gets the same for PLY, OBJ and OFF.

The contract checked: a read either returns a mesh (or cloud) with finite
coordinates and face indices in range, or raises
:class:`~spmorph.errors.FormatError` (the file is malformed) or a
:class:`~spmorph.errors.MeshError` subclass (the bytes parse into arrays that
make no valid mesh: NaN coordinates, an index out of range in a binary file,
documented in :func:`spmorph.io.read`), and does so within a second.  Any
other exception - ``ValueError``, ``IndexError``, ``MemoryError``,
``UnicodeDecodeError``, ``SystemExit`` - fails the test.

Budget: :data:`EXAMPLES` examples per format and strategy (about 1 to 3 s per
format on a shared 2-core machine); ``SPMORPH_FUZZ_EXAMPLES`` raises it for a
longer run.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import numpy as np
import pytest
from bad_inputs import FILE_FORMATS, valid_bytes
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import spmorph
from spmorph.errors import FormatError, MeshError

EXAMPLES = int(os.environ.get("SPMORPH_FUZZ_EXAMPLES", "150"))
ALLOWED = (FormatError, MeshError)
POINT_FORMATS = ("ply-ascii", "ply-binary", "obj", "off")
_SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                     suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@st.composite
def mutated(draw, seed: bytes) -> bytes:  # noqa: ANN001
    """A valid file changed in one to three ways."""
    data = bytearray(seed)
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["truncate", "flip", "insert", "delete", "number"]))
        n = len(data)
        if kind == "truncate" and n:
            data = data[: draw(st.integers(0, n - 1))]
        elif kind == "flip" and n:
            for _ in range(draw(st.integers(1, 8))):
                i = draw(st.integers(0, n - 1))
                data[i] = draw(st.integers(0, 255))
        elif kind == "insert":
            i = draw(st.integers(0, n))
            data[i:i] = draw(st.binary(min_size=1, max_size=32))
        elif kind == "delete" and n:
            i = draw(st.integers(0, n - 1))
            del data[i: i + draw(st.integers(1, 64))]
        elif kind == "number":
            numbers = [m.span() for m in re.finditer(rb"-?\d+", bytes(data[:4096]))]
            if numbers:
                a, b = draw(st.sampled_from(numbers))
                value = draw(st.one_of(st.integers(-5, 200), st.integers(10**6, 10**13), st.just(2**31),
                                       st.just(2**63)))
                data[a:b] = str(value).encode()
    return bytes(data)


def _check_read(path: Path, *, cloud: bool = False) -> None:
    start = time.perf_counter()
    try:
        if cloud:
            result = spmorph.io.read_point_cloud(path)
            assert np.isfinite(result.points).all()
        else:
            mesh = spmorph.io.read(path)
            assert np.isfinite(mesh.vertices).all()
            assert mesh.n_faces > 0
            assert mesh.faces.min() >= 0 and mesh.faces.max() < mesh.n_vertices
    except ALLOWED as exc:
        assert str(path.name) in str(exc), f"the message names the file: {exc}"
    elapsed = time.perf_counter() - start
    assert elapsed < 1.0, f"a read of {path.stat().st_size} bytes took {elapsed:.2f} s"


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@pytest.mark.parametrize("fmt", list(FILE_FORMATS))
def test_random_bytes(fmt: str, folder: Path) -> None:
    suffix = FILE_FORMATS[fmt][0]
    path = folder / f"random-{fmt}{suffix}"
    header = {".ply": b"ply\n", ".off": b"OFF\n", ".obj": b"v ", ".stl": b"solid ", ".vtk": b"# vtk DataFile",
              ".vtu": b"<?xml"}[suffix]

    @_SETTINGS
    @given(st.binary(max_size=1500), st.booleans())
    def run(data: bytes, with_magic: bool) -> None:
        path.write_bytes(header + data if with_magic else data)
        _check_read(path)

    run()


@pytest.mark.parametrize("fmt", list(FILE_FORMATS))
@pytest.mark.slow
def test_mutated_valid_files(fmt: str, folder: Path) -> None:
    suffix = FILE_FORMATS[fmt][0]
    path = folder / f"mutated-{fmt}{suffix}"
    seed = valid_bytes(fmt)
    path.write_bytes(seed)
    _check_read(path)  # the seed itself reads

    @_SETTINGS
    @given(mutated(seed))
    def run(data: bytes) -> None:
        path.write_bytes(data)
        _check_read(path)

    run()


@pytest.mark.parametrize("fmt", POINT_FORMATS)
@pytest.mark.slow
def test_point_cloud_reader(fmt: str, folder: Path) -> None:
    suffix = FILE_FORMATS[fmt][0]
    path = folder / f"cloud-{fmt}{suffix}"
    seed = valid_bytes(fmt)

    @_SETTINGS
    @given(st.one_of(mutated(seed), st.binary(max_size=1000)))
    def run(data: bytes) -> None:
        path.write_bytes(data)
        _check_read(path, cloud=True)

    run()

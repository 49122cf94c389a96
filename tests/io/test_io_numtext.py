"""The ASCII writers' numbers (spmorph.io._numtext) against Python's own ``repr`` and ``float``.

Python's ``repr`` (David Gay's correctly rounded dtoa) is the reference: it
gives the shortest decimal that reads back to the double, the nearest of
those.  The vectorized formatter must read back bit for bit everywhere,
give ``repr``'s digits (above 2**53 in magnitude, where ``repr``'s decimal
may lie exactly halfway between two doubles, longer ones), and ``repr``'s
very text from 1e-4 to 1e5, where both write positionally.
"""

from __future__ import annotations

import re
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph.io._numtext import format_numbers


def _doubles(seed: int, n: int = 60_000) -> np.ndarray:
    """Every kind of double.

    Random bit patterns (all exponents, subnormals, NaN, infinities),
    decimal-looking values, powers of two and of ten and their neighbours,
    and the extremes.
    """
    rng = np.random.default_rng(seed)
    bits = rng.integers(-(2**63), 2**63, n, dtype=np.int64).view(np.float64)
    decimal = np.round(rng.standard_normal(n) * 10.0 ** rng.integers(-6, 7, n) * 1e6) / 1e6
    tens = 10.0 ** np.arange(-120, 121)
    special = [0.0, -0.0, np.nan, np.inf, -np.inf, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
               0.1, 0.5, 1.0, 20.0, 99999.99999999999, 1e5, 1e-4, 9.999999999999999e-05, 1e-5, 1e16, 1e23]
    return np.concatenate([bits, decimal, rng.uniform(-300, 300, n), 2.0 ** np.arange(-1074, 1024), tens,
                           np.nextafter(tens, 0.0), np.nextafter(tens, np.inf), special])


def _significant(text: str) -> str:
    mantissa = text.lstrip("-").partition("e")[0]
    return mantissa.replace(".", "").strip("0")


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.slow
def test_doubles_read_back_bit_for_bit_with_the_digits_of_repr(seed: int) -> None:
    x = _doubles(seed)
    text = format_numbers(x, 1)
    tokens = text.decode("ascii").split("\n")[:-1]
    assert len(tokens) == x.size
    back = np.array([float(t) for t in tokens])
    same = (back.view(np.int64) == x.view(np.int64)) | (np.isnan(back) & np.isnan(x))
    assert same.all(), [
        (repr(v), tokens[i]) for i, v in zip(np.flatnonzero(~same)[:5], x[~same][:5], strict=True)
    ]
    parsed = np.fromstring(text, sep=" ")  # numpy's parser (VTK's readers use C's strtod likewise)
    assert ((parsed.view(np.int64) == x.view(np.int64)) | (np.isnan(parsed) & np.isnan(x))).all()
    for value, token in zip(x.tolist(), tokens, strict=True):
        expected = repr(value)
        if not np.isfinite(value) or value == 0.0:
            assert token == expected
        elif abs(value) < 2.0**53:
            assert _significant(token) == _significant(expected), (expected, token)
            if 1e-4 <= abs(value) < 1e5:
                assert token == expected
            else:
                assert re.fullmatch(r"-?\d(\.\d+)?e[+-]\d{2,3}", token), token
        elif _significant(token) != _significant(
            expected
        ):  # repr's decimal is exactly halfway to a neighbour
            exact, decimal = Fraction(value), Fraction(expected)
            neighbour = Fraction(float(np.nextafter(value, np.inf if decimal > exact else -np.inf)))
            assert 2 * decimal == exact + neighbour, (expected, token)
            assert len(_significant(token)) <= 17


def test_lines_separators_and_chunks() -> None:
    x = np.arange(40_001, dtype=np.float64) / 7.0  # more than one chunk; lines cross the chunks' bounds
    text = format_numbers(x.reshape(-1, 1), 3).decode("ascii")
    lines = text.split("\n")
    assert lines[-1] == "" and text.endswith("\n") and "  " not in text and not text.startswith(" ")
    assert all(len(line.split(" ")) == 3 for line in lines[:-2]) and len(lines[-2].split(" ")) == 40_001 % 3
    assert [float(t) for t in text.split()] == x.tolist()
    assert format_numbers(np.zeros((0, 3)), 3) == b""


def test_float32_values_are_written_as_their_float64() -> None:
    x = np.array([0.1, 1 / 3, 1e-30, 3e38], dtype=np.float32)
    assert format_numbers(x, 4).split() == [repr(float(v)).encode() for v in x]


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.uint8, np.uint64])
def test_integers_as_str(dtype: type) -> None:
    info = np.iinfo(dtype)
    rng = np.random.default_rng(2)
    edges = [int(info.min), int(info.max)] + [k for k in (0, 9, 10, 99, 100, 9999, 10**4, 10**7 - 1, 10**7)
                                              if k <= info.max]
    values = np.concatenate([rng.integers(info.min, info.max, 5000, dtype=dtype, endpoint=True),
                             np.array(edges, dtype=dtype)])
    for scale in (1, 10**3, 10**6, 10**12):  # the one-word, two-word and three-word layouts, and the rest
        v = values // dtype(min(scale, int(info.max)))
        text = format_numbers(v, 5)
        assert text.split() == [str(int(i)).encode() for i in v.tolist()]
        assert all(len(line.split()) == 5 for line in text.split(b"\n")[:-2])


def test_ascii_vtk_keeps_every_double(tmp_path: Path) -> None:
    """A mesh with coordinates of every magnitude through the ASCII writers and back, bit for bit."""
    rng = np.random.default_rng(3)
    mesh = spmorph.shapes.icosphere(2)
    V = mesh.vertices * 10.0 ** rng.integers(-12, 12, (mesh.n_vertices, 1)) + rng.standard_normal(
        (mesh.n_vertices, 3)
    )
    mesh = mesh.replace(vertices=V, uvs=rng.random((mesh.n_vertices, 2)))
    for suffix in (".vtk", ".vtp", ".vtu"):
        spmorph.write(tmp_path / f"m{suffix}", mesh, binary=False)
        back = spmorph.read(tmp_path / f"m{suffix}")
        assert back.vertices.tobytes() == mesh.vertices.tobytes(), suffix
        assert back.uvs.tobytes() == mesh.uvs.tobytes(), suffix
    pv = pytest.importorskip("pyvista")
    ref = pv.read(tmp_path / "m.vtk")  # VTK's own parser reads the same doubles
    assert np.asarray(ref.points, dtype=np.float64).tobytes() == mesh.vertices.tobytes()

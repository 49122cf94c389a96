"""Helpers for the io tests: the sample meshes (skipping when absent) and hypothesis strategies.

A plain module, not a conftest.py: the geometry tests import ``flat_grid``
``from conftest``, which a second conftest module would shadow.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import strategies as st

from spmorph.geometry import TriMesh
from spmorph.io import datasets


def data_folder() -> Path:
    """The sample data folder via :func:`spmorph.io.datasets.data_dir`; skips the test when it is absent."""
    try:
        return datasets.data_dir()
    except datasets.DataNotFoundError as exc:
        pytest.skip(f"sample data absent: {exc}")


def sample(name: str) -> Path:
    """The file of sample mesh ``name``; skips the test when it is absent."""
    try:
        return datasets.path(name)
    except datasets.DataNotFoundError as exc:
        pytest.skip(f"sample mesh {name!r} absent: {exc}")

#: Any double of magnitude 1e-30 to 1e6, or zero: two distinct ones differ by at least 1e-46, so a mesh of
#: them never spans less than TriMesh's smallest extent (1e-75; below it squared areas underflow) and is
#: never refused for it.
_magnitudes = st.floats(min_value=1e-30, max_value=1e6, allow_nan=False, width=64)
coordinates = st.one_of(st.just(0.0), _magnitudes, _magnitudes.map(lambda x: -x))


@st.composite
def meshes(
    draw, *, colors: bool | None = None, uvs: bool | None = None, alpha: bool | None = None
) -> TriMesh:
    """A random small TriMesh: 3..20 vertices, 1..30 triangles of distinct indices.

    Colours (when drawn) are integers k in 0..255, i.e. k/255 after the
    constructor; texture coordinates are floats in [0, 1].
    """
    n = draw(st.integers(3, 20))
    V = np.array(draw(st.lists(st.tuples(coordinates, coordinates, coordinates), min_size=n, max_size=n)))
    tri = st.lists(st.integers(0, n - 1), min_size=3, max_size=3, unique=True)
    F = np.array(draw(st.lists(tri, min_size=1, max_size=30)), dtype=np.int64)
    C = UV = None
    if colors if colors is not None else draw(st.booleans()):
        k = 4 if (alpha if alpha is not None else draw(st.booleans())) else 3
        C = np.array(draw(st.lists(st.lists(st.integers(0, 255), min_size=k, max_size=k),
                                   min_size=n, max_size=n)), dtype=np.uint8)
    if uvs if uvs is not None else draw(st.booleans()):
        unit = st.floats(0.0, 1.0, allow_nan=False, allow_subnormal=False)
        UV = np.array(draw(st.lists(st.tuples(unit, unit), min_size=n, max_size=n)))
    return TriMesh(V, F, colors=C, uvs=UV)

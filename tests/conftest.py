"""Shared fixtures: tiny meshes with hand-computable answers, and the sample data folder."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from spmorph.geometry import TriMesh

REPO = Path(__file__).resolve().parents[1]


def data_dir() -> Path:
    return Path(os.environ.get("SPMORPH_DATA", REPO.parent / "shared" / "data"))


@pytest.fixture
def shared_data() -> Path:
    """The folder of the sample meshes (spmorph.datasets' default, or $SPMORPH_DATA); skips when absent."""
    d = data_dir()
    if not d.is_dir():
        pytest.skip(f"sample data folder {d} is absent (set SPMORPH_DATA to run this test)")
    return d


@pytest.fixture
def right_triangle() -> TriMesh:
    """The 3-4-5 right triangle: legs 3 (x) and 4 (y), area 6, right angle at vertex 0."""
    return TriMesh([[0.0, 0, 0], [3, 0, 0], [0, 4, 0]], [[0, 1, 2]])


@pytest.fixture
def tetrahedron() -> TriMesh:
    """Regular tetrahedron with unit edges, faces oriented outward."""
    V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float) / np.sqrt(8)
    F = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    return TriMesh(V, F)


@pytest.fixture
def cube() -> TriMesh:
    """Surface of the unit cube [0,1]^3 in 12 outward triangles."""
    V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    # vertex index = 4x + 2y + z
    quads = [
        (0, 1, 3, 2),  # x = 0
        (4, 6, 7, 5),  # x = 1
        (0, 4, 5, 1),  # y = 0
        (2, 3, 7, 6),  # y = 1
        (0, 2, 6, 4),  # z = 0
        (1, 5, 7, 3),  # z = 1
    ]
    F = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return TriMesh(V, F)


def flat_grid(nx: int, ny: int) -> TriMesh:
    """(nx+1) x (ny+1) vertices on [0,1]^2, two triangles per cell, normals +z."""
    x, y = np.meshgrid(np.linspace(0, 1, nx + 1), np.linspace(0, 1, ny + 1), indexing="ij")
    V = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    idx = np.arange(V.shape[0]).reshape(nx + 1, ny + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return TriMesh(V, F)


@pytest.fixture
def grid() -> TriMesh:
    return flat_grid(4, 3)


@pytest.fixture
def make_grid():
    """``make_grid(nx, ny)``: the flat grid of :func:`flat_grid` (vertex ``(i, j)`` is ``i (ny+1) + j``)."""
    return flat_grid


@pytest.fixture(autouse=True, scope="session")
def one_blas_thread():
    """One BLAS thread for the run, as the batch workers have.

    ``eigs`` leaves BLAS threads to the environment, and on a shared two-core
    machine two per process made solves up to 10x slower.  threadpoolctl
    limits only the libraries loaded when the limit is set, so PARDISO's MKL
    is loaded first.
    """
    from threadpoolctl import threadpool_limits

    from spmorph.spectral.factorizations import FACTORIZATION_BACKENDS

    FACTORIZATION_BACKENDS["pardiso"].available  # noqa: B018 - imports pypardiso (and MKL) where installed

    with threadpool_limits(1, user_api="blas"):
        yield

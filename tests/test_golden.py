"""spmorph against reference values stored from libigl and lapy: the agreement checks without those libraries.

``tests/data/golden_*.npz`` hold input meshes and what libigl 2.6 and lapy 1.7 computed on them
(``tests/data/README.md`` says how each file was made; ``tests/data/make_golden.py`` regenerates them).
The same comparisons run live against the installed libraries in tests/operators, tests/geometry and
tests/descriptors; these keep the core of them in every install, the numpy+scipy-only one included.
Tolerances are those of the live tests: both sides evaluate the same closed formulas, so they agree
to round-off.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
from spmorph.geometry.curvature import curvatures
from spmorph.operators.cotan import mass_matrix

DATA = Path(__file__).resolve().parent / "data"
LIBIGL = np.load(DATA / "golden_libigl.npz")
LAPY = np.load(DATA / "golden_lapy.npz")


def _mesh(store: np.lib.npyio.NpzFile, name: str) -> spmorph.TriMesh:
    return spmorph.TriMesh(store[f"{name}_vertices"], store[f"{name}_faces"])


def _csr(store: np.lib.npyio.NpzFile, key: str) -> sp.csr_array:
    shape = tuple(int(s) for s in store[f"{key}_shape"])
    return sp.csr_array((store[f"{key}_data"], store[f"{key}_indices"], store[f"{key}_indptr"]), shape=shape)


def test_the_files_say_how_they_were_made():
    for store, library in ((LIBIGL, "libigl"), (LAPY, "lapy")):
        made = json.loads(str(store["provenance"]))
        assert made["reference"] == library and made["command"] == "python tests/data/make_golden.py"
        assert library in made["versions"] and "numpy" in made["versions"]


@pytest.mark.parametrize("name", ["harmonic", "flipped", "random", "cap", "spiky"])
def test_cotan_and_masses_equal_libigls(name):
    mesh = _mesh(LIBIGL, name)
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    ref = _csr(LIBIGL, f"{name}_cotmatrix")  # libigl's sign: -L
    L = spmorph.laplacian(mesh, "cotan").stiffness
    assert abs(L + ref).max() <= 1e-10 * abs(ref).max()
    # libigl's "Voronoi" mass is Meyer's mixed area (obtuse triangles handled)
    for ours, theirs in (("barycentric", "mass_barycentric"), ("mixed", "mass_voronoi")):
        np.testing.assert_allclose(mass_matrix(V, F, ours).diagonal(), LIBIGL[f"{name}_{theirs}"], rtol=1e-10)


@pytest.mark.parametrize("name", ["harmonic", "flipped", "cap", "spiky"])
def test_intrinsic_delaunay_cotan_equals_libigls(name):
    # both are exact flip algorithms (Fisher et al. 2007), so they agree to round-off, cone points included
    mesh = _mesh(LIBIGL, name)
    ref = _csr(LIBIGL, f"{name}_intrinsic_delaunay_cotmatrix")
    L = spmorph.laplacian(mesh, "idt-cotan").stiffness
    assert abs(L + ref).max() <= 1e-10 * abs(ref).max()


def test_the_flipped_mesh_needs_intrinsic_flips():
    # otherwise the intrinsic-Delaunay comparison above would repeat the cotan one
    mesh = _mesh(LIBIGL, "flipped")
    assert (
        abs(_csr(LIBIGL, "flipped_intrinsic_delaunay_cotmatrix") - _csr(LIBIGL, "flipped_cotmatrix")).max()
        > 0
    )
    assert spmorph.laplacian(mesh, "idt-cotan").parameters["flips"] > 0


@pytest.mark.parametrize("name", ["harmonic", "random", "cap"])
def test_gaussian_curvature_equals_libigls_angle_defect(name):
    mesh = _mesh(LIBIGL, name)
    c = curvatures(mesh)
    interior = np.ones(mesh.n_vertices, dtype=bool)
    interior[np.unique(mesh.boundary_edges)] = False  # libigl's boundary defect is 2π − Σθ, not π − Σθ
    np.testing.assert_allclose(
        (c.gaussian * c.areas)[interior],
        LIBIGL[f"{name}_gaussian_curvature"][interior],
        rtol=1e-10,
        atol=1e-12,
    )


@pytest.mark.parametrize("name", ["shapedna", "cap"])
def test_fem_matrices_and_spectrum_equal_lapys(name):
    mesh = _mesh(LAPY, name)
    op = spmorph.laplacian(mesh, "cotan", mass="fem")
    # lapy's FEM stiffness A is our L, its consistent mass B our fem mass
    K, M = _csr(LAPY, f"{name}_stiffness"), _csr(LAPY, f"{name}_mass")
    assert abs(op.stiffness - K).max() <= 1e-10 * abs(K).max()
    assert abs(op.mass - M).max() <= 1e-10 * abs(M).max()
    lam = spmorph.eigs(op, k=21).eigenvalues
    np.testing.assert_allclose(lam[1:], LAPY[f"{name}_eigenvalues"][1:], rtol=1e-8)


def test_shape_dna_equals_lapys():
    # Reuter et al. 2006 as lapy computes it: linear FEM, eigenvalues times the area
    mesh = _mesh(LAPY, "shapedna")
    ours = spmorph.descriptors.compute_shape_dna(mesh, k=20)
    np.testing.assert_allclose(ours, LAPY["shapedna_shape_dna"], rtol=1e-8)

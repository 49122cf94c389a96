"""Operators: exact tiny cases, convergence, libigl/lapy agreement on real meshes.

The contract of every operator at every option value is in test_registry.py.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import TriMesh
from spmorph.operators import METHODS, laplacian
from spmorph.operators.cotan import MASS, mass_matrix, prepare_lengths

# -- exact tiny cases -----------------------------------------------------------


def test_regular_tetrahedron_weights_are_all_equal(tetrahedron):
    # every angle is 60°: each edge weight (cot 60° + cot 60°)/2 = 1/√3, degree 3
    L = laplacian(tetrahedron).stiffness.toarray()
    w = 1 / np.sqrt(3)
    np.testing.assert_allclose(L, np.where(np.eye(4, dtype=bool), 3 * w, -w), rtol=1e-14)


def test_unit_cube_diagonal_three_rows_sum_to_zero(cube):
    # right isosceles triangles: legs get (cot 45° + cot 45°)/2 = 1, face diagonals cot 90° = 0
    L = laplacian(cube).stiffness.toarray()
    np.testing.assert_allclose(np.diag(L), 3.0, rtol=1e-14)
    np.testing.assert_allclose(L.sum(axis=1), 0.0, atol=1e-14)
    off = L[~np.eye(8, dtype=bool)]
    np.testing.assert_allclose(np.sort(np.unique(np.round(off, 12))), [-1.0, 0.0])
    assert np.count_nonzero(np.abs(off + 1) < 1e-12) == 2 * 12  # the 12 cube edges


def test_right_triangle_by_hand(right_triangle):
    # 3-4-5 triangle, cot = (0 at vertex 0, 3/4 at 1, 4/3 at 2); area 6
    L = laplacian(right_triangle).stiffness.toarray()
    w01, w02, w12 = (4 / 3) / 2, (3 / 4) / 2, 0.0
    expected = np.array([[w01 + w02, -w01, -w02], [-w01, w01 + w12, -w12], [-w02, -w12, w02 + w12]])
    np.testing.assert_allclose(L, expected, rtol=1e-14, atol=1e-15)
    V, F = right_triangle.vertices, right_triangle.faces
    # Meyer's Voronoi shares (1/8)(l² cot) for a non-obtuse triangle: 3, 1.5, 1.5
    np.testing.assert_allclose(mass_matrix(V, F, "mixed").diagonal(), [3.0, 1.5, 1.5], rtol=1e-14)
    np.testing.assert_allclose(mass_matrix(V, F, "voronoi").diagonal(), [3.0, 1.5, 1.5], rtol=1e-14)
    np.testing.assert_allclose(mass_matrix(V, F, "barycentric").diagonal(), [2.0, 2.0, 2.0], rtol=1e-14)
    # consistent FEM mass: A/6 = 1 on the diagonal, A/12 = 0.5 off it
    np.testing.assert_allclose(
        mass_matrix(V, F, "fem").toarray(), [[1, 0.5, 0.5], [0.5, 1, 0.5], [0.5, 0.5, 1]]
    )


def test_obtuse_triangle_mixed_and_voronoi_areas():
    # obtuse at vertex 2; area 0.05
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 0.1, 0]])
    F = np.array([[0, 1, 2]])
    np.testing.assert_allclose(mass_matrix(V, F, "mixed").diagonal(), [0.0125, 0.0125, 0.025], rtol=1e-12)
    # pure circumcentric cells: the obtuse vertex's share is negative -> singular mass, an error
    with pytest.raises(errors.MeshError, match="mass='mixed'"):
        mass_matrix(V, F, "voronoi")


def test_lumped_fem_equals_row_sums_of_fem(tetrahedron):
    V, F = tetrahedron.vertices, tetrahedron.faces
    fem = mass_matrix(V, F, "fem")
    np.testing.assert_allclose(mass_matrix(V, F, "lumped").diagonal(), fem.sum(axis=1), rtol=1e-14)


def test_kirchhoff_and_tutte_on_the_cube(cube):
    L, M = laplacian(cube, "kirchhoff")
    assert np.all(L.diagonal() == np.bincount(cube.edges.ravel()))
    assert M.diagonal().tolist() == [1.0] * 8
    L2, M2 = laplacian(cube, "tutte")
    assert (L2 != L).nnz == 0
    np.testing.assert_array_equal(M2.diagonal(), L.diagonal())


# -- properties (the contract over every operator and option value is in test_registry.py) ------------


@pytest.fixture(scope="module")
def bumpy():
    """A non-symmetric closed surface: a harmonic sphere with irregular triangles."""
    return shapes.harmonic_sphere({(2, 1): 0.15, (3, -2): 0.1}, level=2)


@pytest.mark.parametrize("mass", [m for m in MASS.choices if m != "identity"])
def test_total_mass_is_the_area(bumpy, mass):
    # every mass kind but M = I distributes the faces' areas: barycentric thirds, circumcentric cells, mixed
    # cells, the FEM mass (whose entries sum to the area) and its row sums
    for method in ("cotan", "idt-cotan"):
        assert laplacian(bumpy, method, mass=mass).total_mass == pytest.approx(bumpy.area, rel=1e-12)


def test_apply_is_minus_m_inverse_l(bumpy):
    for mass in ("mixed", "fem"):
        op = laplacian(bumpy, mass=mass)
        f = bumpy.vertices[:, 0] ** 2
        np.testing.assert_allclose(op.stiffness @ f, -(op.mass @ op.apply(f)), atol=1e-10)
    with pytest.raises(errors.ArrayShapeError):
        op.apply(np.ones(3))


def test_laplacian_of_x_squared_on_the_sphere_converges():
    # Δ x² = 2 - 6x² on the unit sphere (spmorph.shapes); error measured in the M-weighted L2 norm
    errs, hs = [], []
    for level in (2, 3, 4, 5):
        mesh = shapes.icosphere(level)
        op = laplacian(mesh, mass="mixed")
        exact = shapes.sphere_laplacian_of_x_squared(mesh.vertices)
        diff = op.apply(mesh.vertices[:, 0] ** 2) - exact
        errs.append(np.sqrt(diff @ (op.mass @ diff) / (4 * np.pi)))
        hs.append(mesh.quality.mean_edge_length)
    rates = np.diff(np.log(errs)) / np.diff(np.log(hs))
    # pointwise convergence of the cotan Laplacian is only first order in general (Xu 2004;
    # Wardetzky 2008); on icospheres we observe rates 1.1-1.4 and assert at least first order
    assert np.all(rates > 1.0), (errs, rates)


def test_libigl_sign_and_unpacking(tetrahedron):
    op = laplacian(tetrahedron)
    L, M = op
    assert abs(op.to_libigl_sign() + L).max() == 0
    assert M is op.mass and "cotan" in repr(op)


def test_closed_vocabularies_list_valid_names(tetrahedron):
    with pytest.raises(errors.OptionError, match="'cotan', 'fem', 'kirchhoff', 'tutte'"):
        laplacian(tetrahedron, "cot")
    with pytest.raises(errors.OptionError, match="'mixed'"):
        laplacian(tetrahedron, mass="area")
    with pytest.raises(TypeError):
        laplacian(tetrahedron, "cotan", "mixed")  # options are keyword-only
    with pytest.raises(errors.OptionError, match="does not take option.*mass.*its options are .boundary."):
        laplacian(tetrahedron, "kirchhoff", mass="fem")
    # the message lists the whole vocabulary, in the order spmorph operators prints it
    with pytest.raises(errors.OptionError) as exc:
        laplacian(tetrahedron, "cot")
    listed = [m.strip(" '") for m in str(exc.value).split("valid values are ")[1].split(",")]
    assert listed == list(METHODS) and len(listed) >= 14


def test_degenerate_policies():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0], [0, -1, 0]])
    mesh = TriMesh(V, [[0, 1, 2], [0, 3, 1], [0, 4, 3]])  # face 1 is flat (collinear)
    with pytest.raises(errors.DegenerateFaceError, match=r"1 \(1\) faces") as exc:
        laplacian(mesh)
    assert exc.value.faces.tolist() == [1]
    for policy in ("clamp", "mollify"):
        L, M = laplacian(mesh, degenerate=policy)
        assert np.all(np.isfinite(L.data)) and np.all(M.diagonal() > 0)
    # mollification keeps a healthy mesh unchanged
    good = shapes.icosphere(1)
    np.testing.assert_array_equal(prepare_lengths(good.edge_lengths, "mollify"), good.edge_lengths)


def test_dirichlet_marks_boundary_vertices():
    square = shapes.unit_square(8)
    op = laplacian(square, boundary="dirichlet")
    assert set(op.dirichlet.tolist()) == set(np.unique(square.boundary_edges).tolist())
    assert op.interior.size == 7 * 7
    with pytest.raises(errors.OptionError, match="closed"):
        laplacian(shapes.icosphere(1), boundary="dirichlet")


# -- agreement with the libraries users know ----------------------------------------------


def _real_meshes(shared_data):
    return [
        spmorph.read(shared_data / name)
        for name in ("spot_triangulated.obj", "ict_face_generic_neutral_mesh.ply")
    ]


def test_matches_libigl(shared_data):
    igl = pytest.importorskip("igl", reason="libigl is not installed")
    for mesh in _real_meshes(shared_data):
        V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
        L = laplacian(mesh).stiffness
        ref = -sp.csr_array(igl.cotmatrix(V, F))
        assert abs(L - ref).max() <= 1e-10 * abs(ref).max()
        for ours, theirs in (
            ("barycentric", igl.MASSMATRIX_TYPE_BARYCENTRIC),
            ("mixed", igl.MASSMATRIX_TYPE_VORONOI),
        ):
            # libigl's "Voronoi" mass is Meyer's mixed area (obtuse triangles handled)
            M = mass_matrix(V, F, ours).diagonal()
            Mref = sp.csr_array(igl.massmatrix(V, F, theirs)).diagonal()
            np.testing.assert_allclose(M, Mref, rtol=1e-10)


@pytest.mark.slow
def test_matches_lapy(shared_data):
    lapy = pytest.importorskip("lapy", reason="lapy is not installed")
    for mesh in _real_meshes(shared_data):
        tria = lapy.TriaMesh(np.asarray(mesh.vertices), np.asarray(mesh.faces))
        solver = lapy.Solver(tria, lump=False, use_cholmod=False)
        L = laplacian(mesh, mass="fem")
        # lapy's FEM stiffness A is our L, its consistent mass B our fem mass
        assert abs(L.stiffness - sp.csr_array(solver.stiffness)).max() <= 1e-10 * abs(L.stiffness).max()
        assert abs(L.mass - sp.csr_array(solver.mass)).max() <= 1e-10 * abs(L.mass).max()
        lam_ref, _ = solver.eigs(k=20)
        lam = spmorph.eigs(L, k=20).eigenvalues
        np.testing.assert_allclose(lam[1:], lam_ref[1:], rtol=1e-8)

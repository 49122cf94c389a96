"""Robust operators: intrinsic Delaunay cotan (idt-cotan) and the tufted-cover Laplacian.

Sources of the expected values: the definition of local Delaunay-ness
(``cot α + cot β >= 0``), libigl's ``intrinsic_delaunay_cotmatrix`` (an
independent implementation of the same flip algorithm), robust-laplacian
(Sharp & Crane's code; with no mollification it is the intrinsic Delaunay
Laplacian on a manifold mesh), SciPy's Delaunay triangulation (intrinsic =
extrinsic on a flat mesh) and the clean icosphere the thin-triangle meshes
are made from.  Every tolerance is stated where it is used.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import PointCloud, TriMesh, random_edge_flips
from spmorph.geometry.intrinsic import DELAUNAY_TOL, intrinsic_delaunay
from spmorph.geometry.topology import repeats_vertex
from spmorph.operators import MASS_KINDS, METHODS, laplacian


def _weights(L):
    """Off-diagonal weights ``-L_ij`` of the upper triangle (one per vertex pair)."""
    U = sp.triu(L, k=1).tocoo()
    return -U.data


def _thin_sphere(level=3, fraction=0.2, rng=0):
    """A sphere with many thin triangles, made as the robustness study makes them."""
    clean = shapes.icosphere(level)
    flipped = random_edge_flips(
        clean, int(fraction * clean.n_edges), rng=rng, normal_threshold=0.95, min_angle=2.0
    )
    return clean, flipped


@pytest.fixture(scope="module")
def thin_sphere():
    return _thin_sphere()


@pytest.fixture(scope="module")
def spiky():
    """icosphere(1) with three vertices pulled out 3-8x: cone points whose IDT repeats vertices in faces."""
    rng = np.random.default_rng(0)
    V = np.array(shapes.icosphere(1).vertices)
    V[rng.choice(len(V), 3, replace=False)] *= rng.uniform(3, 8, size=(3, 1))
    return TriMesh(V, shapes.icosphere(1).faces)


def _repeats(F):
    return int(repeats_vertex(F).sum())


# -- the intrinsic triangulation -------------------------------------------------


def test_thin_triangles_get_non_negative_weights_same_area_and_delaunay_edges(thin_sphere):
    _, mesh = thin_sphere
    assert _weights(laplacian(mesh, "cotan").stiffness).min() < -0.1  # the input has clearly negative weights
    tri = intrinsic_delaunay(mesh.faces, mesh.edge_lengths, mesh.n_vertices, topology=mesh.edge_topology)
    assert tri.n_flips >= 0.1 * mesh.n_edges
    # every interior edge, flipped ones included, is locally Delaunay: cot a + cot b >= -tol
    assert tri.is_delaunay().all() and tri.flipped.sum() > 0
    assert tri.cotan_weights()[tri.flipped].min() >= -DELAUNAY_TOL / 2
    # the metric is unchanged: same total area (Heron on both; round-off only)
    np.testing.assert_allclose(tri.face_areas().sum(), mesh.area, rtol=1e-12)
    # edges never flipped keep their input lengths (same edge ids as mesh.edges)
    keep = ~tri.flipped
    np.testing.assert_array_equal(tri.edge_lengths[keep], mesh.unique_edge_lengths[keep])
    L = laplacian(mesh, "idt-cotan").stiffness
    assert _weights(L).min() >= -DELAUNAY_TOL / 2


def test_matches_libigl_intrinsic_delaunay_cotmatrix(thin_sphere, spiky):
    igl = pytest.importorskip("igl", reason="libigl is not installed")
    for mesh in (thin_sphere[1], spiky):
        L = laplacian(mesh, "idt-cotan").stiffness
        L_igl, _, _ = igl.intrinsic_delaunay_cotmatrix(np.array(mesh.vertices), np.array(mesh.faces))
        # libigl's sign is -L; both are exact flip algorithms, so they agree to round-off
        np.testing.assert_allclose(L.toarray(), -L_igl.toarray(), atol=1e-10 * abs(L).max())


def test_cone_points_repeat_vertices_and_stay_correct(spiky):
    tri = intrinsic_delaunay(spiky.faces, spiky.edge_lengths, spiky.n_vertices)
    assert _repeats(tri.faces) > 0  # a face with a loop edge: the case the arrays must represent
    ev = np.sort(tri.edge_vertices, axis=1)
    assert len(np.unique(ev, axis=0)) < tri.n_edges  # and two intrinsic edges joining the same vertices
    np.testing.assert_allclose(tri.face_areas().sum(), spiky.area, rtol=1e-12)
    assert tri.is_delaunay().all()
    op = laplacian(spiky, "idt-cotan", mass="fem")
    L, M = op
    assert abs(L - L.T).max() == 0 and abs(L @ np.ones(op.n)).max() < 1e-12 * abs(L).max()
    assert sla.eigvalsh(L.toarray())[0] > -1e-12 * abs(L).max()
    np.testing.assert_allclose(M.sum(), spiky.area, rtol=1e-12)
    assert sla.eigvalsh(M.toarray())[0] > 0


@pytest.mark.parametrize("mass", MASS_KINDS)
def test_delaunay_mesh_flips_nothing_and_equals_cotan_exactly(mass):
    mesh = shapes.icosphere(3)
    assert intrinsic_delaunay(mesh.faces, mesh.edge_lengths, mesh.n_vertices).n_flips == 0
    a, b = laplacian(mesh, "idt-cotan", mass=mass), laplacian(mesh, "cotan", mass=mass)
    assert (a.stiffness != b.stiffness).nnz == 0 and (a.mass != b.mass).nnz == 0
    assert a.parameters["flips"] == 0


def test_flat_mesh_recovers_scipy_delaunay():
    # flat: intrinsic flips are extrinsic flips, so the IDT is the Delaunay triangulation of the points
    # (boundary = convex hull, never flipped; random points, so no co-circular ties)
    from scipy.spatial import Delaunay

    rng = np.random.default_rng(3)
    P = rng.random((300, 2))
    F = Delaunay(P).simplices.astype(np.int64)
    d1, d2 = P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]
    F[d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0] < 0] = F[d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0] < 0][
        :, [0, 2, 1]
    ]
    delaunay = TriMesh(np.column_stack([P, np.zeros(len(P))]), F)
    bad = random_edge_flips(delaunay, 250, rng=1, normal_threshold=0.99, min_angle=0.5)
    tri = intrinsic_delaunay(bad.faces, bad.edge_lengths, bad.n_vertices)
    assert tri.n_flips >= 250
    key = {tuple(sorted(f)) for f in delaunay.faces.tolist()}
    assert {tuple(sorted(f)) for f in tri.faces.tolist()} == key
    for mass in ("mixed", "fem"):
        a, b = laplacian(bad, "idt-cotan", mass=mass), laplacian(delaunay, "cotan", mass=mass)
        np.testing.assert_allclose(
            a.stiffness.toarray(), b.stiffness.toarray(), atol=1e-9 * abs(b.stiffness).max()
        )
        np.testing.assert_allclose(a.mass.toarray(), b.mass.toarray(), atol=1e-12 * abs(b.mass).max())


def test_boundary_edges_are_never_flipped_and_dirichlet_works(make_grid):
    grid = make_grid(8, 8)  # right isosceles triangles: co-circular, nothing to flip within the tolerance
    bad = random_edge_flips(grid, 60, rng=0, normal_threshold=0.99, min_angle=1.0)
    tri = intrinsic_delaunay(bad.faces, bad.edge_lengths, bad.n_vertices)
    assert tri.n_flips > 0 and not (tri.flipped & tri.is_boundary).any()
    np.testing.assert_array_equal(np.sort(np.sort(tri.edge_vertices[tri.is_boundary], axis=1), axis=0),
                                  np.sort(np.sort(grid.boundary_edges, axis=1), axis=0))
    # the clean grid is Delaunay (every square co-circular: diagonals get weight 0), so idt == cotan of the
    # grid
    a, b = laplacian(bad, "idt-cotan", mass="mixed"), laplacian(grid, "cotan", mass="mixed")
    np.testing.assert_allclose(a.stiffness.toarray(), b.stiffness.toarray(), atol=1e-12)
    np.testing.assert_allclose(a.mass.diagonal(), b.mass.diagonal(), rtol=1e-12)
    d = laplacian(bad, "idt-cotan", boundary="dirichlet")
    np.testing.assert_array_equal(d.dirichlet, np.unique(grid.boundary_edges))
    # Dirichlet eigenvalues of the unit square: π² (m² + n²), lowest 2π²; the 8x8 grid is within 5 %
    lam = spmorph.eigs(d, 1).eigenvalues[0]
    assert abs(lam / (2 * np.pi**2) - 1) < 0.05


def test_eigenvalues_match_the_clean_mesh_better_than_cotan(thin_sphere):
    # the promise of idt-cotan: on the needle-rich sphere, idt-cotan's eigenvalues are closer to those of the
    # cotan operator on the clean icosphere (same vertices, same surface) than plain cotan's are.
    # Measured (icosphere(3), 20 % of the edges flipped): mean relative error 0.13 % vs 0.56 %.
    clean, thin = thin_sphere
    k = 16  # l = 0..3
    ref = spmorph.eigs(laplacian(clean, "cotan"), k).eigenvalues[1:]
    err = {m: np.mean(np.abs(spmorph.eigs(laplacian(thin, m), k).eigenvalues[1:] / ref - 1))
           for m in ("cotan", "idt-cotan")}
    assert err["idt-cotan"] < 0.5 * err["cotan"], err


def test_properties_on_thin_triangles(thin_sphere):
    _, mesh = thin_sphere
    for mass in MASS_KINDS:
        op = laplacian(mesh, "idt-cotan", mass=mass)
        L, M = op
        assert abs(L - L.T).max() == 0 and abs(M - M.T).max() == 0
        assert abs(L @ np.ones(op.n)).max() < 1e-12 * abs(L).max()
        if mass != "identity":  # the intrinsic triangles cover the same area
            np.testing.assert_allclose(op.total_mass, mesh.area, rtol=1e-12)
    Ld = L.toarray()
    assert sla.eigvalsh(Ld)[0] > -1e-12 * abs(Ld).max()
    # an M-matrix: with non-negative weights the stiffness has no positive off-diagonal entry
    assert Ld[~np.eye(len(Ld), dtype=bool)].max() <= DELAUNAY_TOL


def test_degenerate_face_policies():
    # a unit square whose vertex 5 lies on the segment 0-4: face (0, 4, 5) has zero area (angle π at 5)
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0], [0.25, 0.25, 0]], dtype=float)
    F = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 5], [3, 5, 4], [0, 4, 5]])
    mesh = TriMesh(V, F)
    with pytest.raises(errors.DegenerateFaceError, match="mollify"):
        laplacian(mesh, "idt-cotan")
    assert abs(laplacian(mesh, "cotan", degenerate="clamp").stiffness).max() > 1e6  # cot π: clamped, huge
    for policy in ("clamp", "mollify"):
        op = laplacian(mesh, "idt-cotan", degenerate=policy)
        L = op.stiffness
        assert np.isfinite(L.data).all() and abs(L).max() < 10  # the flip removed the needle
        lengths = spmorph.operators.cotan.prepare_lengths(mesh.edge_lengths, policy)
        tri = intrinsic_delaunay(mesh.faces, lengths, mesh.n_vertices)
        # interior edges are Delaunay; boundary edges cannot flip, and here one obtuse angle is
        # opposite the boundary edges 0-1 and 3-0 (weight cot / 2 < 0), as in any triangulation of them
        w = tri.cotan_weights()
        assert w[~tri.is_boundary].min() >= -DELAUNAY_TOL / 2 and tri.n_flips == 1
        # the flips keep the (mollified) metric's area; mollification (ε = 1e-4 · mean length added to
        # every length) gives the zero-area face an area of order √ε · l², here 0.2 % of the square
        heron = spmorph.geometry.measures.face_areas_from_lengths(lengths).sum()
        np.testing.assert_allclose(op.total_mass, heron, rtol=1e-12)
        np.testing.assert_allclose(op.total_mass, 1.0, rtol=1e-12 if policy == "clamp" else 1e-2)


def test_bad_inputs_raise_typed_errors(tetrahedron):
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    book = TriMesh(V, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])  # edge 0-1 has three faces
    with pytest.raises(errors.NonManifoldEdgeError, match="tufted"):
        laplacian(book, "idt-cotan")
    F = np.array(tetrahedron.faces)
    F[0] = F[0, [0, 2, 1]]
    with pytest.raises(errors.OrientationError):
        laplacian(TriMesh(tetrahedron.vertices, F), "idt-cotan")
    with pytest.raises(errors.OptionError, match="mass"):
        laplacian(tetrahedron, "idt-cotan", mass="cubic")
    with pytest.raises(errors.ArrayShapeError):
        intrinsic_delaunay(F, np.ones((3, 3)), 4)
    with pytest.raises(errors.MeshError, match="different lengths"):
        intrinsic_delaunay(tetrahedron.faces, np.arange(12.0).reshape(4, 3), 4)
    with pytest.raises(errors.ConvergenceError):
        thin = _thin_sphere(2, 0.2)[1]
        intrinsic_delaunay(thin.faces, thin.edge_lengths, thin.n_vertices, max_flips=1)


# -- tufted ---------------------------------------------------------------------


def test_tufted_is_robust_laplacian_output(thin_sphere):
    rl = pytest.importorskip("robust_laplacian", reason="robust-laplacian is not installed")
    _, mesh = thin_sphere
    L, M = rl.mesh_laplacian(np.array(mesh.vertices), np.array(mesh.faces), 1e-5)
    op = laplacian(mesh, "tufted")
    assert abs(op.stiffness - L).max() == 0 and abs(op.mass - M).max() == 0
    assert op.stiffness.diagonal().min() > 0  # robust-laplacian returns L PSD: spmorph's sign, not libigl's
    # Sharp & Crane: on a closed manifold mesh with no mollification the tufted cover is two copies of the
    # mesh, so it is the intrinsic Delaunay Laplacian (lumped barycentric mass): two implementations agree
    assert mesh.is_closed
    t, i = laplacian(mesh, "tufted", mollify_factor=0.0), laplacian(mesh, "idt-cotan", mass="barycentric")
    np.testing.assert_allclose(
        t.stiffness.toarray(), i.stiffness.toarray(), atol=1e-12 * abs(i.stiffness).max()
    )
    np.testing.assert_allclose(t.mass.diagonal(), i.mass.diagonal(), rtol=1e-12)
    # a point cloud: spmorph centres it first (robust-laplacian's result depends on where the cloud sits)
    P = np.array(shapes.fibonacci_sphere(500).vertices) + [0.5, 0.0, 0.0]
    L, M = rl.point_cloud_laplacian(P - P.mean(axis=0), 1e-5, 30)
    op = laplacian(PointCloud(P), "tufted")
    assert abs(op.stiffness - L).max() == 0 and abs(op.mass - M).max() == 0


def _jittered_cap(level=3, z0=0.3, jitter=0.2, rng=3):
    """The part of a jittered icosphere above z = z0: one boundary loop, some obtuse angles opposite it."""
    ico = shapes.icosphere(level)
    V = np.array(ico.vertices) + jitter * ico.unique_edge_lengths.mean() * np.random.default_rng(rng).normal(
        size=(ico.n_vertices, 3))
    F = ico.faces[ico.vertices[ico.faces].mean(axis=1)[:, 2] > z0]
    used = np.unique(F)
    inverse = np.full(ico.n_vertices, -1)
    inverse[used] = np.arange(used.size)
    return TriMesh(V[used], inverse[F])


def _folded_double_cover(mesh, igl):
    """Libigl's intrinsic Delaunay Laplacian of the double cover of ``mesh``, folded back onto its vertices.

    The double cover glues a reversed copy of the mesh (interior vertices duplicated) to the mesh along its
    boundary: a closed surface of twice the area, in which a former boundary edge has the same face on both
    sides and is flipped when the angle opposite it is obtuse.  Folding sums each vertex's copies and halves
    (the cover counts every face twice): ``(P^T L P) / 2``, ``(P^T M) / 2`` with the barycentric mass.
    """
    from spmorph.geometry.measures import face_areas_from_lengths

    V, F, n = np.asarray(mesh.vertices), np.asarray(mesh.faces), mesh.n_vertices
    on_boundary = np.zeros(n, dtype=bool)
    on_boundary[np.unique(mesh.boundary_edges)] = True
    inner = np.flatnonzero(~on_boundary)
    back = np.arange(n)
    back[inner] = n + np.arange(inner.size)
    V2, F2 = np.vstack([V, V[inner]]), np.vstack([F, back[F][:, ::-1]])
    L2, lengths, F_intrinsic = igl.intrinsic_delaunay_cotmatrix(V2, F2)
    P = sp.csr_array((np.ones(V2.shape[0]), (np.arange(V2.shape[0]), np.r_[np.arange(n), inner])),
                     shape=(V2.shape[0], n))
    M2 = np.bincount(
        np.asarray(F_intrinsic).ravel(),
        weights=np.repeat(face_areas_from_lengths(np.asarray(lengths)) / 3, 3),
        minlength=V2.shape[0],
    )
    return 0.5 * (P.T @ -sp.csr_array(L2) @ P), 0.5 * (P.T @ M2)


def test_tufted_differs_from_idt_cotan_on_a_bounded_mesh_and_equals_the_folded_double_cover():
    pytest.importorskip("robust_laplacian", reason="robust-laplacian is not installed")
    igl = pytest.importorskip("igl", reason="libigl is not installed")
    mesh = _jittered_cap()
    on_boundary = np.zeros(mesh.n_vertices, dtype=bool)
    on_boundary[np.unique(mesh.boundary_edges)] = True
    E = mesh.edges
    # the explicit cover below needs no interior edge between two boundary vertices (it would get four faces)
    assert not ((mesh.edge_face_counts == 2) & on_boundary[E[:, 0]] & on_boundary[E[:, 1]]).any()
    tri = intrinsic_delaunay(mesh.faces, mesh.edge_lengths, mesh.n_vertices, topology=mesh.edge_topology)
    assert (
        tri.cotan_weights()[tri.is_boundary] < 0
    ).any()  # idt-cotan keeps boundary edges facing obtuse angles
    t, i = laplacian(mesh, "tufted", mollify_factor=0.0), laplacian(mesh, "idt-cotan", mass="barycentric")
    # measured: 0.076 of max |L| and 0.117 of max M (measured on face scans: 0.07-0.17 and 0.005-0.11)
    assert abs(t.stiffness - i.stiffness).max() > 0.05 * abs(i.stiffness).max()
    assert abs(t.mass.diagonal() - i.mass.diagonal()).max() > 0.05 * i.mass.diagonal().max()
    L, M = _folded_double_cover(mesh, igl)
    assert abs(t.stiffness - L).max() <= 1e-12 * abs(L).max()
    np.testing.assert_allclose(t.mass.diagonal(), M, rtol=1e-12)
    # without obtuse angles opposite the boundary (the unjittered cap) the cover flips no former boundary
    # edge,
    # and the two agree on a bounded mesh too
    plain = _jittered_cap(level=2, z0=-0.2, jitter=0.0)
    tri = intrinsic_delaunay(plain.faces, plain.edge_lengths, plain.n_vertices)
    assert (tri.cotan_weights()[tri.is_boundary] >= 0).all()
    t, i = laplacian(plain, "tufted", mollify_factor=0.0), laplacian(plain, "idt-cotan", mass="barycentric")
    assert abs(t.stiffness - i.stiffness).max() <= 1e-12 * abs(i.stiffness).max()


def test_tufted_on_a_non_manifold_mesh_and_a_point_cloud():
    pytest.importorskip("robust_laplacian", reason="robust-laplacian is not installed")
    # two icospheres glued along one edge by sharing its two vertices, plus a fin: a non-manifold mesh
    a = shapes.icosphere(2)
    n = a.n_vertices
    e = np.array(a.edges[0])
    V2 = np.array(a.vertices) + [2.5, 0, 0]
    F2 = np.array(a.faces) + n
    remap = np.arange(2 * n)
    remap[n + e] = e  # the second sphere's copy of edge e is the first sphere's edge e
    V = np.concatenate([a.vertices, V2])
    F = remap[np.concatenate([a.faces, F2])]
    used = np.unique(F)
    inverse = np.full(2 * n, -1)
    inverse[used] = np.arange(used.size)
    mesh = TriMesh(V[used], inverse[F])
    assert mesh.edge_face_counts.max() == 4
    op = laplacian(mesh, "tufted")
    L, M = op
    assert abs(L - L.T).max() < 1e-12 * abs(L).max() and abs(L @ np.ones(op.n)).max() < 1e-10 * abs(L).max()
    assert sla.eigvalsh(L.toarray())[0] > -1e-10 * abs(L).max()
    np.testing.assert_allclose(op.total_mass, mesh.area, rtol=1e-4)  # lumped, mollified by 1e-5
    # a point cloud on the unit sphere: l = 1 has eigenvalue 2 with multiplicity 3 (within 5 % at 2000 points)
    X = np.asarray(shapes.fibonacci_sphere(2000).vertices)
    spec = spmorph.eigs(laplacian(PointCloud(X), "tufted"), 4)
    np.testing.assert_allclose(spec.eigenvalues[1:], 2.0, rtol=0.05)


def test_tufted_options_and_missing_dependency(tetrahedron, monkeypatch):
    pytest.importorskip("robust_laplacian", reason="robust-laplacian is not installed")
    assert {"idt-cotan", "tufted"} <= set(METHODS)
    with pytest.raises(errors.OptionError, match="applies to a PointCloud only"):
        laplacian(tetrahedron, "tufted", n_neighbors=10)
    with pytest.raises(errors.OptionError, match="mollify_factor"):
        laplacian(tetrahedron, "tufted", mollify_factor=-1.0)
    with pytest.raises(errors.OptionError, match="n_neighbors"):
        laplacian(PointCloud(tetrahedron.vertices), "tufted", n_neighbors=10)
    with pytest.raises(errors.UnreferencedVertexError, match="no area"):
        laplacian(TriMesh(np.vstack([tetrahedron.vertices, [[5.0, 5, 5]]]), tetrahedron.faces), "tufted")
    monkeypatch.setitem(sys.modules, "robust_laplacian", None)
    with pytest.raises(errors.MissingDependencyError, match="pointcloud"):
        laplacian(tetrahedron, "tufted")

"""Operators never return a wrong result silently: refusals for options and inputs they cannot serve.

Each case is one an adversarial pass found: an operator with no neighbour
pairs (which was all zero, so every eigenvalue was 0), neighbour searches
that would need more memory than the limit, coordinates whose squares
overflow, faces that repeat a vertex under the ``clamp``/``mollify``
policies, and untyped errors from deep inside numpy or robust-laplacian.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
from laplace_contract import assert_laplace_pair, assert_operator
from spmorph import errors, shapes
from spmorph.geometry import PointCloud, TriMesh
from spmorph.geometry.mesh import COORDINATE_LIMIT
from spmorph.operators import laplacian
from spmorph.operators.graph import kirchhoff_stiffness

ICO = shapes.icosphere(2)  # 162 vertices, edges 0.28 to 0.32


# -- no neighbour pairs: refused, naming the option ------------------------------------------------------


@pytest.mark.parametrize(("method", "options", "named"), [
    ("heat", {"h": 1e-300}, "h=1e-300"),
    ("heat-voronoi", {"cutoff": 1e-300}, "cutoff=1e-300"),
    ("heat", {"h": 1e-6}, "h=1e-06"),  # a radius of 0.0075, far below every edge
    ("burago", {"rho": 1e-9}, "rho=1e-09"),
    ("belkin-niyogi", {"t": 1e-300}, "t=1e-300"),
    ("belkin-niyogi", {"cutoff": 1e-12}, "t="),
])
def test_no_neighbour_pairs_is_refused(method, options, named):
    with pytest.raises(errors.OptionError, match="pass a larger") as exc:
        laplacian(ICO, method, **options)
    assert named in str(exc.value) and "\n" not in str(exc.value)


def test_weights_that_underflow_are_refused():
    # h = 1e300: every pair is within the radius, but A_p A_q / h² is 1e-604 -> 0: the operator would be zero
    with pytest.raises(errors.OptionError, match="underflow to zero.*pass a smaller h"):
        laplacian(ICO, "heat", h=1e300)


def test_a_few_lonely_vertices_are_named():
    # one vertex pulled far out of the sphere: no other vertex within the default radius of it
    V = np.array(ICO.vertices)
    V[7] *= 3.0
    with pytest.raises(errors.OptionError, match=r"1 \(7\) vertices to no other vertex"):
        laplacian(TriMesh(V, ICO.faces), "heat")


def test_point_clouds_may_have_isolated_points_but_not_only_those():
    # an outlier is its own component (eigenvalue 0), which is what the epsilon-graph means; no pair at all is
    # not
    X = np.vstack([np.asarray(ICO.vertices), [[50.0, 0, 0]]])
    op = laplacian(PointCloud(X), "burago", measure="uniform", area=4 * np.pi)
    assert_laplace_pair(op)
    assert op.stiffness.diagonal()[-1] == 0
    with pytest.raises(errors.OptionError, match="couples no two points"):
        laplacian(PointCloud(X), "burago", rho=1e-3, measure="uniform", area=4 * np.pi)


# -- memory: estimated before the pairs are listed ---------------------------------------------------------


@pytest.mark.parametrize(("method", "options", "named"), [
    ("heat", {"h": 100.0}, "h=100"),
    ("burago", {"rho": 10.0}, "rho"),
    ("belkin-niyogi", {"t": 10.0}, "t=10"),
])
def test_pair_memory_is_refused_before_allocation(method, options, named, monkeypatch):
    mesh = shapes.icosphere(3)  # 642 vertices: every pair, 205,000 of them, at these radii (26 MB)
    laplacian(mesh, method, **options)  # fine under the default limit
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(10**6))

    import scipy.spatial

    class NoListing(scipy.spatial.cKDTree):
        def query_pairs(self, *args, **kwargs):  # the pairs must not be listed at all
            raise AssertionError("query_pairs ran")

    monkeypatch.setattr(scipy.spatial, "cKDTree", NoListing)
    with pytest.raises(errors.ResourceLimitError, match=r"about 2\.1e\+05 pairs.*more than the limit") as exc:
        laplacian(mesh, method, **options)
    assert named in str(exc.value) and "SPMORPH_MAX_BYTES" in str(exc.value) and "smaller" in str(exc.value)


@pytest.mark.slow
def test_pair_estimate_is_close():
    from scipy.spatial import cKDTree

    from spmorph.geometry.neighbors import estimate_pair_count, radius_pairs

    X = np.asarray(shapes.icosphere(4).vertices)  # 2562 points: the estimate samples 256 of them
    for r in (0.05, 0.3, 1.0, 3.0):
        exact = radius_pairs(X, r)[0].size
        assert estimate_pair_count(cKDTree(X), X, r) == pytest.approx(exact, rel=0.1, abs=1)


# -- coordinate range ------------------------------------------------------------------------------------


@pytest.mark.parametrize("scale", [1e80, 1e160, 1e200, 1e307])
def test_coordinates_beyond_the_limit_are_refused(scale):
    for make in (lambda V: TriMesh(V, ICO.faces), PointCloud):
        with pytest.raises(errors.NonFiniteVertexError, match="rescale") as exc:
            make(np.asarray(ICO.vertices) * scale)
        assert "\n" not in str(exc.value)
        assert exc.value.vertices.size == ICO.n_vertices


def test_tiny_extents_are_refused_but_a_point_is_not():
    with pytest.raises(errors.NonFiniteVertexError, match="span only"):
        TriMesh(np.asarray(ICO.vertices) * 1e-80, ICO.faces)
    PointCloud(np.zeros((3, 3)))  # no extent at all: a degenerate cloud, for the operators to refuse
    TriMesh(np.asarray(ICO.vertices) * 1e-74 + 1.0, ICO.faces).area  # noqa: B018 - offset: extent 2e-74


@pytest.mark.parametrize("scale", [0.999 * COORDINATE_LIMIT, 1.0 / (0.5 * COORDINATE_LIMIT)])
def test_area_and_quality_at_the_ends_of_the_range(scale):
    big = TriMesh(np.asarray(ICO.vertices) * scale, ICO.faces)
    assert big.area == pytest.approx(ICO.area * scale**2, rel=1e-12)
    q, q0 = big.quality, ICO.quality
    assert q.min_angle == pytest.approx(q0.min_angle, rel=1e-12)
    assert q.max_aspect_ratio == pytest.approx(q0.max_aspect_ratio, rel=1e-12)
    assert q.mean_edge_length == pytest.approx(q0.mean_edge_length * scale, rel=1e-12)
    assert q.n_degenerate == 0


# -- faces that repeat a vertex under clamp and mollify
# -------------------------------------------------------


def _repeated() -> tuple[TriMesh, TriMesh]:
    """icosphere(1) with face 2 made (a, a, b), and the same mesh without that face."""
    ico = shapes.icosphere(1)
    F = np.array(ico.faces)
    F[2] = [F[2, 0], F[2, 0], F[2, 1]]
    return TriMesh(ico.vertices, F), TriMesh(ico.vertices, np.delete(F, 2, axis=0))


@pytest.mark.parametrize("method", ["cotan", "pinkall", "meyer", "desbrun1", "desbrun2", "mayer"])
@pytest.mark.parametrize("policy", ["clamp", "mollify"])
def test_repeated_vertex_faces_under_clamp_and_mollify(method, policy):
    mesh, without = _repeated()
    if method == "mayer" and policy == "clamp":  # the face's edge (a, a) has length 0: Mayer divides by it
        with pytest.raises(errors.MeshError, match="zero-length edge"):
            laplacian(mesh, method, degenerate=policy)
        return
    with pytest.warns(errors.NonManifoldWarning):  # the face uses its edge (a, b) twice: 3 face sides
        op = laplacian(mesh, method, degenerate=policy)
    assert_operator(op)
    if method == "cotan" and policy == "clamp":
        # the face's cotangents are 0, 0 (at the two corners a) and huge (at b, opposite the loop (a, a),
        # whose
        # weight multiplies f_a - f_a = 0): the stiffness is that of the mesh without the face
        ref = laplacian(without, "cotan", mass="barycentric").stiffness
        assert abs(op.stiffness - ref).max() <= 1e-12 * abs(ref).max()


def test_idt_cotan_names_repeated_vertex_faces():
    mesh, _ = _repeated()
    for policy in ("clamp", "mollify"):
        with pytest.raises(
            errors.RepeatedVertexFaceError, match=r"1 \(2\) faces repeat a vertex.*clean"
        ) as exc:
            laplacian(mesh, "idt-cotan", degenerate=policy)
        assert exc.value.faces.tolist() == [2]


def test_kirchhoff_stiffness_with_a_loop_edge_is_exact():
    mesh, without = _repeated()
    assert any(i == j for i, j in mesh.edges.tolist())  # the face (a, a, b) gives the edge (a, a)
    L = kirchhoff_stiffness(np.asarray(mesh.edges), mesh.n_vertices)
    # a loop adds 2 to the degree and 2 to A_aa: D - A is the simple graph's Laplacian, integers, no garbage
    ref = kirchhoff_stiffness(np.asarray(without.edges), without.n_vertices)
    assert L.has_canonical_format and abs(L - ref).max() == 0
    assert set(np.unique(L.data).tolist()) <= {-1.0, 0.0, 4.0, 5.0, 6.0}
    with pytest.raises(errors.ArrayShapeError, match="sorted"):
        kirchhoff_stiffness(np.array([[1, 2], [0, 1]]), 3)
    with pytest.raises(errors.ArrayShapeError, match="outside 0..2"):
        kirchhoff_stiffness(np.array([[0, 5]]), 3)
    with pytest.raises(errors.ArrayShapeError, match="i <= j"):
        kirchhoff_stiffness(np.array([[1, 0]]), 3)


def test_every_pattern_is_canonical_with_loops():
    mesh, _ = _repeated()
    p = mesh.edge_topology.laplacian_pattern
    A = sp.csr_array((np.ones(p.indices.size), p.indices, p.indptr), shape=(mesh.n_vertices,) * 2)
    B = A.copy()
    B.sum_duplicates()
    assert B.nnz == A.nnz  # one slot per (row, column): the loop has none of its own
    assert p.loops.size == 1 and p.upper[p.loops[0]] == p.diagonal[p.loop_vertices[0]]


# -- untyped errors that are typed now
# --------------------------------------------------------------------------


def test_dimension_beyond_the_ambient_one():
    cloud = PointCloud(np.asarray(ICO.vertices))
    for method in ("burago", "belkin-niyogi"):
        with pytest.raises(
            errors.OptionError, match=r"dimension .* in \[1, 3\] for points in R\^3; got 1000"
        ):
            laplacian(cloud, method, dimension=1000)
    # points in R^6 on a 5-sphere: dimension 5 works (the constants are taken in logarithms)
    X = np.random.default_rng(0).normal(size=(400, 6))
    X /= np.linalg.norm(X, axis=1, keepdims=True)
    op = laplacian(PointCloud(X, dimension=6), "burago", dimension=5, measure="uniform", area=np.pi**3)
    assert_laplace_pair(op)


@pytest.mark.parametrize("points", [
    np.column_stack([np.linspace(0, 1, 50), np.zeros(50), np.zeros(50)]),  # collinear
    np.zeros((50, 3)),  # coincident
])
def test_tufted_on_degenerate_point_clouds(points):
    pytest.importorskip("robust_laplacian", reason="robust-laplacian is not installed")
    with pytest.raises(errors.MeshError, match="robust-laplacian could not build") as exc:
        laplacian(PointCloud(points), "tufted")
    assert "\n" not in str(exc.value) and "GC_SAFETY_ASSERT" not in str(exc.value)


def test_tufted_needs_three_dimensional_points():
    pytest.importorskip("robust_laplacian", reason="robust-laplacian is not installed")
    with pytest.raises(errors.OptionError, match="R\\^3"):
        laplacian(PointCloud(np.random.default_rng(0).normal(size=(50, 4)), dimension=4), "tufted")


def test_arrays_where_names_are_expected():
    with pytest.raises(errors.OptionError, match="mass must be one of"):
        laplacian(ICO, "cotan", mass=np.array([1, 2]))
    with pytest.raises(errors.OptionError, match="one per point"):
        laplacian(ICO, "burago", measure=np.ones(3))
    with pytest.raises(errors.OptionError, match="not finite and > 0"):
        laplacian(ICO, "burago", measure=np.full(ICO.n_vertices, np.nan))
    assert_laplace_pair(spmorph.laplacian(ICO, "burago", measure=np.full(ICO.n_vertices, 4 * np.pi / 162)))

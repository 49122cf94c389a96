"""TriMesh and PointCloud: checked construction, immutability, topology on tiny meshes."""

import numpy as np
import pytest

from spmorph.errors import ArrayShapeError, FaceIndexError, MeshError, NonFiniteVertexError
from spmorph.geometry import PointCloud, TriMesh


def test_arrays_are_read_only_and_canonical(tetrahedron):
    assert tetrahedron.vertices.dtype == np.float64 and tetrahedron.faces.dtype == np.int64
    assert tetrahedron.vertices.flags.c_contiguous and tetrahedron.faces.flags.c_contiguous
    with pytest.raises(ValueError):
        tetrahedron.vertices[0, 0] = 1.0
    with pytest.raises(ValueError):
        tetrahedron.face_areas[0] = 1.0
    with pytest.raises(AttributeError):
        tetrahedron.vertices = np.zeros((4, 3))  # frozen


def test_constructor_copies_input():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    mesh = TriMesh(V, [[0, 1, 2]])
    V[0, 0] = 5.0
    assert mesh.vertices[0, 0] == 0.0


def test_transposed_vertices_are_an_error_not_fixed():
    with pytest.raises(ArrayShapeError, match=r"shape \(n, 3\).*transposed"):
        TriMesh(np.zeros((3, 5)), [[0, 1, 2]])


def test_non_finite_vertex_names_the_rows():
    V = np.zeros((5, 3))
    V[3, 1] = np.nan
    V[4, 0] = np.inf
    with pytest.raises(NonFiniteVertexError, match=r"2 \(3, 4\)") as exc:
        TriMesh(V, [[0, 1, 2]])
    assert exc.value.vertices.tolist() == [3, 4]


@pytest.mark.parametrize("bad", [[[0, 1, 3]], [[0, -1, 2]]])
def test_face_index_out_of_range_names_the_face(bad):
    with pytest.raises(FaceIndexError, match="face 0") as exc:
        TriMesh(np.zeros((3, 3)), bad)
    assert exc.value.faces.tolist() == [0]
    assert isinstance(exc.value, ValueError)


def test_faces_must_be_integers():
    with pytest.raises(ArrayShapeError, match="integer"):
        TriMesh(np.zeros((3, 3)), [[0, 1, 1.5]])
    # integral floats are accepted (common from MATLAB-style sources)
    assert TriMesh(np.zeros((3, 3)), [[0.0, 1.0, 2.0]]).faces.dtype == np.int64


def test_colors_uint8_become_unit_floats():
    mesh = TriMesh(np.eye(3), [[0, 1, 2]], colors=np.array([[255, 0, 0], [0, 255, 0], [0, 0, 51]], np.uint8))
    np.testing.assert_allclose(mesh.colors[2], [0, 0, 0.2])
    with pytest.raises(ArrayShapeError):
        TriMesh(np.eye(3), [[0, 1, 2]], colors=np.full((3, 3), 2.0))


def test_error_with_path_names_the_file():
    err = FaceIndexError("bad face", faces=[7]).with_path("scan.ply")
    assert str(err) == "scan.ply: bad face" and err.faces.tolist() == [7]
    assert isinstance(err, MeshError)


def test_cube_topology(cube):
    assert (cube.n_vertices, cube.n_edges, cube.n_faces) == (8, 18, 12)
    assert cube.euler_characteristic == 2 and cube.genus == 0
    assert cube.is_closed and cube.n_boundary_loops == 0 and cube.boundary_loops == []
    assert cube.area == pytest.approx(6.0, rel=1e-15)
    # outward orientation: signed volume = +1
    V, F = cube.vertices, cube.faces
    volume = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
    assert volume == pytest.approx(1.0, rel=1e-14)


def test_grid_boundary_loop_follows_face_orientation(make_grid):
    mesh = make_grid(4, 3)
    assert mesh.n_boundary_loops == 1 and mesh.genus == 0 and mesh.euler_characteristic == 1
    (loop,) = mesh.boundary_loops
    assert loop.size == 2 * (4 + 3)
    # consecutive loop vertices are boundary edges
    pairs = np.sort(np.stack([loop, np.roll(loop, -1)], axis=1), axis=1)
    b = {tuple(e) for e in mesh.boundary_edges.tolist()}
    assert {tuple(p) for p in pairs.tolist()} == b
    # faces have +z normals, so the boundary runs counter-clockwise: positive shoelace area
    x, y = mesh.vertices[loop, 0], mesh.vertices[loop, 1]
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) == pytest.approx(1.0)


def test_annulus_has_two_loops_and_genus_zero(make_grid):
    # a 3 x 3 grid with the middle cell's two triangles removed
    mesh = make_grid(3, 3)
    center = np.flatnonzero(np.all(np.isin(mesh.faces, [5, 6, 9, 10]), axis=1))
    assert center.size == 2
    annulus = TriMesh(mesh.vertices, np.delete(mesh.faces, center, axis=0))
    assert annulus.n_boundary_loops == 2 and len(annulus.boundary_loops) == 2
    assert annulus.euler_characteristic == 0 and annulus.genus == 0


def test_grid_torus_has_genus_one():
    n, k = 8, 6
    i, j = np.meshgrid(np.arange(n), np.arange(k), indexing="ij")
    u, v = 2 * np.pi * i.ravel() / n, 2 * np.pi * j.ravel() / k
    V = np.stack([(2 + np.cos(v)) * np.cos(u), (2 + np.cos(v)) * np.sin(u), np.sin(v)], axis=1)
    idx = lambda a, b: (a % n) * k + (b % k)  # noqa: E731
    a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
    F = np.concatenate(
        [np.stack([a.ravel(), b.ravel(), c.ravel()], 1), np.stack([a.ravel(), c.ravel(), d.ravel()], 1)]
    )
    torus = TriMesh(V, F)
    assert torus.euler_characteristic == 0 and torus.genus == 1 and torus.is_closed


def test_components_count_disjoint_pieces_and_isolated_vertices(tetrahedron):
    V = np.concatenate([tetrahedron.vertices, tetrahedron.vertices + 5.0, [[9.0, 9, 9]]])
    F = np.concatenate([tetrahedron.faces, tetrahedron.faces + 4])
    mesh = TriMesh(V, F)
    assert mesh.n_components == 3
    assert mesh.component_labels[0] != mesh.component_labels[4] != mesh.component_labels[8]
    # two spheres: chi = 2 + 2 + 1 (the isolated vertex counts as a point component)
    assert mesh.euler_characteristic == 5


def test_vertex_faces_lists_incident_faces(cube):
    vf = cube.vertex_faces
    assert vf.shape == (8, 12)
    np.testing.assert_array_equal(vf.sum(axis=1), np.bincount(cube.faces.ravel(), minlength=8))
    rows, cols = vf.nonzero()
    assert all(r in cube.faces[c] for r, c in zip(rows, cols, strict=True))


def test_quality_statistics(right_triangle, tetrahedron):
    q = tetrahedron.quality
    assert q.min_angle == pytest.approx(60.0) and q.max_angle == pytest.approx(60.0)
    assert q.min_aspect_ratio == pytest.approx(1.0) and q.n_obtuse == 0 and q.n_degenerate == 0
    r = right_triangle.quality
    assert r.max_angle == pytest.approx(90.0) and r.n_obtuse == 0
    # aspect ratio = l_max * perimeter / (4 sqrt(3) A) = 5 * 12 / (4 sqrt(3) 6)
    assert r.max_aspect_ratio == pytest.approx(60 / (24 * np.sqrt(3)))
    obtuse = TriMesh([[0.0, 0, 0], [1, 0, 0], [0.5, 0.1, 0]], [[0, 1, 2]])
    assert obtuse.quality.n_obtuse == 1


def test_transformed_returns_a_new_mesh(tetrahedron):
    R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    moved = tetrahedron.transformed(R, translate=[1, 2, 3], scale=2.0)
    assert moved is not tetrahedron
    assert moved.area == pytest.approx(4 * tetrahedron.area)
    np.testing.assert_allclose(moved.vertices[0], 2 * R @ tetrahedron.vertices[0] + [1, 2, 3])


def test_point_cloud():
    cloud = PointCloud(np.random.default_rng(0).normal(size=(50, 3)))
    assert cloud.n_points == 50
    d, i = cloud.kdtree.query(cloud.points[:3])
    np.testing.assert_array_equal(i, [0, 1, 2])
    with pytest.raises(ArrayShapeError):
        PointCloud(np.zeros((4, 2)))
    with pytest.raises(ArrayShapeError):
        PointCloud(np.zeros((4, 3)), normals=np.zeros((3, 3)))

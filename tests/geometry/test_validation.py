"""Each validation check on a hand-made bad mesh: the right error naming the right elements."""

import numpy as np
import pytest

from spmorph import errors
from spmorph.geometry import CHECKS, TriMesh, clean, inspect, summarize, validate

SQUARE = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])


def test_good_meshes_pass_every_check(cube, tetrahedron, grid):
    for mesh in (cube, tetrahedron, grid):
        assert inspect(mesh) == []
        assert validate(mesh) is mesh


def test_repeated_vertex():
    mesh = TriMesh(SQUARE, [[0, 1, 2], [2, 2, 3]])
    with pytest.raises(errors.RepeatedVertexFaceError, match=r"1 \(1\).*face 1 = \[2, 2, 3\]") as exc:
        validate(mesh, checks=["repeated_vertex"])
    assert exc.value.faces.tolist() == [1]


def test_zero_area_face():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]])
    mesh = TriMesh(V, [[0, 1, 2], [0, 1, 3]])  # face 1 is collinear
    with pytest.raises(errors.DegenerateFaceError, match=r"1 \(1\) faces have zero area") as exc:
        validate(mesh, checks=["degenerate"])
    assert exc.value.faces.tolist() == [1]
    assert exc.value.vertices.tolist() == [0, 1, 3]


def test_duplicate_faces_any_rotation_or_order():
    mesh = TriMesh(SQUARE, [[0, 1, 2], [0, 2, 3], [2, 0, 1], [2, 1, 0]])
    with pytest.raises(errors.DuplicateFaceError) as exc:
        validate(mesh, checks=["duplicate_faces"])
    assert exc.value.faces.tolist() == [2, 3]


def test_non_manifold_edge():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    mesh = TriMesh(V, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])  # edge (0,1) has three faces
    with pytest.raises(errors.NonManifoldEdgeError, match=r"edge \[0, 1\] with 3 faces") as exc:
        validate(mesh, checks=["non_manifold_edges"])
    assert exc.value.faces.tolist() == [0, 1, 2]
    assert exc.value.vertices.tolist() == [0, 1]


def test_non_manifold_vertex_bow_tie():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]])
    mesh = TriMesh(V, [[0, 1, 2], [0, 3, 4]])  # two triangles touching at vertex 0
    with pytest.raises(errors.NonManifoldVertexError, match=r"1 \(0\) vertices") as exc:
        validate(mesh)
    assert exc.value.vertices.tolist() == [0]


def test_closed_fan_is_manifold(cube, make_grid):
    # every cube vertex has one closed fan; a flat grid's corners have open fans
    assert inspect(cube, checks=["non_manifold_vertices"]) == []
    assert inspect(make_grid(2, 2), checks=["non_manifold_vertices"]) == []


def test_inconsistent_orientation():
    # both faces traverse the shared edge as 2 -> 0
    mesh = TriMesh(SQUARE, [[0, 1, 2], [0, 3, 2]])
    with pytest.raises(errors.OrientationError) as exc:
        validate(mesh, checks=["orientation"])
    assert exc.value.faces.tolist() == [0, 1]
    assert inspect(TriMesh(SQUARE, [[0, 1, 2], [0, 2, 3]]), checks=["orientation"]) == []


def test_mobius_strip_is_not_orientable():
    n = 12
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t), np.zeros(n)], axis=1)
    twist = np.stack([np.cos(t / 2) * np.cos(t), np.cos(t / 2) * np.sin(t), np.sin(t / 2)], axis=1)
    V = np.concatenate([ring - 0.2 * twist, ring + 0.2 * twist])
    F = []
    for i in range(n):
        j = (i + 1) % n
        a, b = i, i + n
        c, d = (j, j + n) if j else (n, 0)  # the half-turn swaps the two rails at the seam
        F += [[a, c, b], [b, c, d]]
    mesh = TriMesh(V, F)
    assert mesh.n_boundary_loops == 1
    assert inspect(mesh, checks=["non_manifold_edges", "non_manifold_vertices"]) == []
    with pytest.raises(errors.OrientationError):
        validate(mesh)


def test_unreferenced_vertex():
    mesh = TriMesh(np.concatenate([SQUARE, [[5.0, 5, 5]]]), [[0, 1, 2], [0, 2, 3]])
    with pytest.raises(errors.UnreferencedVertexError, match=r"1 \(4\)") as exc:
        validate(mesh)
    assert exc.value.vertices.tolist() == [4]


def test_messages_show_the_first_few_and_the_count():
    V = np.concatenate([SQUARE, np.ones((20, 3))])
    finding = inspect(TriMesh(V, [[0, 1, 2]]), checks=["unreferenced"])[0]
    assert "21 (3, 4, 5, 6, 7, ...)" in finding.message


def test_unknown_check_lists_the_valid_ones(cube):
    with pytest.raises(errors.OptionError, match="'orientation'"):
        inspect(cube, checks=["manifold"])
    assert len(CHECKS) == 7


def test_inspect_reports_every_failure_in_order():
    V = np.concatenate([SQUARE, [[5.0, 5, 5]]])
    mesh = TriMesh(V, [[0, 1, 2], [0, 3, 2], [0, 3, 2]])
    # face 2 repeats face 1; edge (0,2) has three faces; faces 1 and 2 both run 0 -> 3; vertex 4 unused
    checks = [f.check for f in inspect(mesh)]
    assert checks == ["duplicate_faces", "non_manifold_edges", "orientation", "unreferenced"]


def test_clean_merges_drops_and_reports():
    # two triangles of a square with the shared edge's vertices duplicated, plus junk
    V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 1e-9], [1, 1, 1e-9], [0, 1, 0], [7, 7, 7]])
    F = [[0, 1, 2], [3, 4, 5], [3, 4, 5], [0, 1, 1]]
    mesh = TriMesh(V, F, colors=np.linspace(0, 1, 21).reshape(7, 3))
    fixed, report = clean(mesh, merge_tolerance=1e-6, degenerate="drop", duplicate_faces="drop")
    assert (report.merged_vertices, report.dropped_vertices) == (2, 1)
    assert (report.dropped_degenerate, report.dropped_duplicates) == (1, 1)
    assert report.changed and "merged 2 vertices" in report.summary()
    assert fixed.n_vertices == 4 and fixed.n_faces == 2
    assert validate(fixed) is fixed
    assert fixed.area == pytest.approx(1.0)
    np.testing.assert_array_equal(report.vertex_map, [0, 1, 2, 0, 2, 3, -1])
    np.testing.assert_array_equal(report.kept_faces, [0, 1])
    np.testing.assert_allclose(fixed.colors, mesh.colors[[0, 1, 2, 5]])


def test_clean_keeps_everything_when_asked():
    V = np.concatenate([SQUARE, [[5.0, 5, 5]]])
    mesh = TriMesh(V, [[0, 1, 2], [0, 1, 2]])
    same, report = clean(mesh, unreferenced="keep")
    assert not report.changed and same.n_vertices == 5 and same.n_faces == 2
    with pytest.raises(errors.OptionError, match="'keep', 'drop'"):
        clean(mesh, degenerate="fix")


def test_summary_of_a_bad_mesh_lists_findings(cube):
    ok = summarize(cube)
    assert ok.valid and ok.genus == 0 and ok.closed and ok.to_dict()["valid"] is True
    bad = summarize(TriMesh(np.concatenate([SQUARE, [[5.0, 5, 5]]]), [[0, 1, 2]]))
    assert not bad.valid and bad.findings[0][0] == "unreferenced"

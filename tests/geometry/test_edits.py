"""Edge flips and decimation: topology kept, constraints respected, vertex counts hit."""

from __future__ import annotations

import numpy as np
import pytest

from extras import require
from spmorph.errors import ConvergenceError, MeshError, OptionError
from spmorph.geometry import TriMesh, decimate, inspect, random_edge_flips, shapes
from spmorph.geometry.edits import DECIMATION_RTOL


def edge_keys(mesh: TriMesh) -> set[tuple[int, int]]:
    return {(int(a), int(b)) for a, b in mesh.edges}


def face_keys(mesh: TriMesh) -> set[tuple[int, ...]]:
    return {tuple(sorted(map(int, f))) for f in mesh.faces}


def assert_manifold_oriented(mesh: TriMesh) -> None:
    found = inspect(mesh, checks=("non_manifold_edges", "non_manifold_vertices", "orientation",
                                  "duplicate_faces", "repeated_vertex"))
    assert found == [], [f.message for f in found]


def min_angle_deg(V: np.ndarray, tri: tuple[int, int, int]) -> float:
    P = V[list(tri)]
    out = []
    for i in range(3):
        u, v = P[(i + 1) % 3] - P[i], P[(i + 2) % 3] - P[i]
        out.append(np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v)), u @ v)))
    return min(out)


def unit_normal(V: np.ndarray, tri) -> np.ndarray:
    a, b, c = V[list(tri)]
    n = np.cross(b - a, c - a)
    return n / np.linalg.norm(n)


@pytest.mark.parametrize("level, n_flips", [(3, 200), (4, 1500)])
def test_flips_keep_vertices_topology_and_orientation(level, n_flips):
    sphere = shapes.icosphere(level)
    flipped = random_edge_flips(sphere, n_flips, rng=3)
    assert np.array_equal(flipped.vertices, sphere.vertices)
    assert flipped.n_faces == sphere.n_faces and flipped.n_edges == sphere.n_edges
    assert flipped.euler_characteristic == sphere.euler_characteristic == 2
    assert flipped.is_closed
    assert_manifold_oriented(flipped)
    # orientation agrees with the geometry: every normal still points outward on the sphere
    centroids = flipped.vertices[flipped.faces].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", flipped.face_normals, centroids) > 0)
    # each flip replaces one edge by another, never the same one twice
    removed, added = edge_keys(sphere) - edge_keys(flipped), edge_keys(flipped) - edge_keys(sphere)
    assert len(removed) == len(added) == n_flips


def test_each_flip_respects_the_constraints_and_touches_new_edges():
    """Replay: compare the mesh after every flip with the one before (snapshots after each flip)."""
    sphere = shapes.icosphere(2)
    n_flips, threshold, min_angle = 60, 0.97, 10.0
    steps, flips = random_edge_flips(sphere, n_flips, rng=1, normal_threshold=threshold, min_angle=min_angle,
                                     snapshots=range(n_flips + 1), return_flips=True)
    assert len(steps) == n_flips + 1 and flips.shape == (n_flips, 4)
    V = sphere.vertices
    seen: set[tuple[int, int]] = set()
    for t in range(n_flips):
        before, after = steps[t], steps[t + 1]
        gone, new = face_keys(before) - face_keys(after), face_keys(after) - face_keys(before)
        assert len(gone) == len(new) == 2
        old_edge = (edge_keys(before) - edge_keys(after)).pop()
        new_edge = (edge_keys(after) - edge_keys(before)).pop()
        a, b, c, d = (int(x) for x in flips[t])
        assert old_edge == tuple(sorted((a, b))) and new_edge == tuple(sorted((c, d)))
        assert old_edge not in seen and new_edge not in seen  # no vertex pair flipped or created twice
        seen |= {old_edge, new_edge}
        # the two old faces were nearly coplanar; the new ones are too, and not thin
        old_faces = [f for f in before.faces if tuple(sorted(map(int, f))) in gone]
        new_faces = [f for f in after.faces if tuple(sorted(map(int, f))) in new]
        assert unit_normal(V, old_faces[0]) @ unit_normal(V, old_faces[1]) > threshold
        assert unit_normal(V, new_faces[0]) @ unit_normal(V, new_faces[1]) > threshold
        assert min(min_angle_deg(V, tuple(f)) for f in new_faces) >= min_angle - 1e-9
    assert len(seen) == 2 * n_flips


def test_flips_never_touch_the_boundary_and_are_reproducible(make_grid):
    rng = np.random.default_rng(0)
    flat = make_grid(12, 12)
    V = flat.vertices + np.c_[np.zeros((flat.n_vertices, 2)), 1e-3 * rng.normal(size=flat.n_vertices)]
    mesh = TriMesh(V, flat.faces)
    one = random_edge_flips(mesh, 80, rng=7, normal_threshold=0.9)
    two = random_edge_flips(mesh, 80, rng=7, normal_threshold=0.9)
    assert np.array_equal(one.faces, two.faces)
    assert {tuple(e) for e in one.boundary_edges.tolist()} == {tuple(e) for e in mesh.boundary_edges.tolist()}
    assert one.euler_characteristic == mesh.euler_characteristic == 1
    assert_manifold_oriented(one)


def angle_at(V: np.ndarray, apex: int, b: int, c: int) -> float:
    u, v = V[b] - V[apex], V[c] - V[apex]
    return float(np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v)), u @ v)))


def test_the_subtended_angle_criterion_of_dyer_zhang_and_moller():
    """criterion="subtended": the new edge cd subtends at most the given angle at a and at b.

    The test of the robustness paper (Sec. 4), and that alone decides the angles; the minimum-angle test is
    not applied.
    """
    sphere = shapes.icosphere(3)
    V = sphere.vertices
    # on an icosphere a flip's new edge subtends about 2 x 60°, so 125° admits flips (and 100° none)
    _, flips = random_edge_flips(sphere, 400, rng=2, criterion="subtended", max_subtended_angle=125.0,
                                 min_angle=59.0, return_flips=True)  # 59° alone would allow almost no flip
    assert flips.shape == (400, 4)
    worst = max(max(angle_at(V, a, c, d), angle_at(V, b, c, d)) for a, b, c, d in flips.tolist())
    assert 100.0 < worst <= 125.0 + 1e-9
    with pytest.raises(ConvergenceError) as info:
        random_edge_flips(sphere, 1, rng=2, criterion="subtended", max_subtended_angle=100.0)
    assert info.value.converged == 0
    # the same sequence under the minimum-angle criterion at 59 degrees stalls long before
    with pytest.raises(ConvergenceError):
        random_edge_flips(sphere, 400, rng=2, min_angle=59.0)
    with pytest.raises(OptionError, match="criterion"):
        random_edge_flips(sphere, 1, criterion="delaunay")
    with pytest.raises(OptionError, match="max_subtended_angle"):
        random_edge_flips(sphere, 1, criterion="subtended", max_subtended_angle=30.0)


def test_flip_errors():
    sphere = shapes.icosphere(2)
    with pytest.raises(ConvergenceError) as info:
        random_edge_flips(sphere, sphere.n_edges, rng=0)  # each pair once: at most half the edges can go
    assert 0 < info.value.converged < sphere.n_edges
    with pytest.raises(OptionError, match="n_flips"):
        random_edge_flips(sphere, -1)
    with pytest.raises(OptionError, match="normal_threshold"):
        random_edge_flips(sphere, 1, normal_threshold=1.5)
    with pytest.raises(OptionError, match="snapshots"):
        random_edge_flips(sphere, 3, snapshots=[5])
    bad = TriMesh(sphere.vertices, np.vstack([sphere.faces, sphere.faces[:1]]))
    with pytest.raises(MeshError):
        random_edge_flips(bad, 1)


@pytest.mark.parametrize("method", ["quadric", "random"])
@pytest.mark.parametrize("fraction", [0.6, 0.25])
def test_decimation_hits_the_vertex_count_and_stays_manifold(method, fraction):
    if method == "quadric":
        require("pyvista", "viz")  # VTK's quadric decimation
    sphere = shapes.icosphere(4)
    target = int(fraction * sphere.n_vertices)
    coarse = decimate(sphere, target, method=method, rng=0)
    assert abs(coarse.n_vertices - target) <= DECIMATION_RTOL * target
    if method == "random":
        assert coarse.n_vertices == target  # exact by construction
        # the survivors keep their positions: a subset of the input's vertices
        idx = {tuple(v) for v in sphere.vertices.round(12).tolist()}
        assert all(tuple(v) in idx for v in coarse.vertices.round(12).tolist())
    assert coarse.is_closed and coarse.euler_characteristic == 2
    assert_manifold_oriented(coarse)
    assert np.all(np.einsum("ij,ij->i", coarse.face_normals, coarse.vertices[coarse.faces].mean(axis=1)) > 0)


@pytest.mark.slow  # a real mesh
def test_decimation_of_a_real_mesh(shared_data):
    from spmorph.io import datasets

    bob = datasets.load("bob")  # genus 1
    for method in ("random", "quadric"):
        if method == "quadric":
            require("pyvista", "viz")  # VTK's quadric decimation: the random one has run by now
        coarse = decimate(bob, 1500, method=method, rng=0)
        assert abs(coarse.n_vertices - 1500) <= DECIMATION_RTOL * 1500
        assert coarse.genus == 1 and coarse.is_closed
        assert_manifold_oriented(coarse)


def test_random_decimations_are_drawn_independently():
    """Each resolution comes from the input, so the coarser one is not a subset of the finer one."""
    sphere = shapes.icosphere(3)
    gen = np.random.default_rng(0)
    fine = decimate(sphere, 400, method="random", rng=gen)
    coarse = decimate(sphere, 200, method="random", rng=gen)
    fine_set = {tuple(v) for v in fine.vertices.tolist()}
    assert not all(tuple(v) in fine_set for v in coarse.vertices.tolist())


def test_decimation_errors():
    sphere = shapes.icosphere(2)
    with pytest.raises(OptionError, match="decimation method"):
        decimate(sphere, 50, method="qslim")  # type: ignore[arg-type]
    with pytest.raises(OptionError, match="target_vertices"):
        decimate(sphere, sphere.n_vertices + 1)
    assert decimate(sphere, sphere.n_vertices).n_vertices == sphere.n_vertices

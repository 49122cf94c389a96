"""Transfer between meshes, eigenspace comparison and eigenfunction matching."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
from spmorph.errors import ArrayShapeError
from spmorph.geometry import TriMesh, shapes
from spmorph.spectral import closest_points, compare_eigenspaces, match_eigenvectors, transfer_matrix


@pytest.fixture(scope="module")
def ellipsoid_spectrum():
    """An ellipsoid with distinct eigenvalues (no degeneracy), 642 vertices."""
    mesh = shapes.ellipsoid(1.6, 0.5, 0.7, level=3)
    return spmorph.eigs(spmorph.laplacian(mesh, "cotan", mass="mixed"), 16)


@pytest.fixture(scope="module")
def sphere_spectrum():
    return spmorph.eigs(spmorph.laplacian(shapes.icosphere(3), "cotan", mass="mixed"), 16)


def test_matching_recovers_a_known_permutation_and_signs(ellipsoid_spectrum):
    spec = ellipsoid_spectrum
    lam, phi = spec.eigenvalues[1:], spec.eigenvectors[:, 1:]
    k = lam.size
    rng = np.random.default_rng(5)
    perm = rng.permutation(k)  # target column j is reference column perm[j]
    signs = rng.choice([-1.0, 1.0], size=k)
    target = phi[:, perm] * signs
    m = match_eigenvectors(phi, target, mass=spec.mass, eigenvalues=lam)
    inverse = np.argsort(perm)
    assert np.array_equal(m.permutation, inverse)
    assert np.array_equal(m.signs, signs[inverse])
    assert np.allclose(m.overlaps, 1.0, atol=1e-10)
    # a move inside a (near-)degenerate group (eigenvalues within 1 %) is a change of basis, not a swap
    group = np.empty(k, dtype=int)
    for g, idx in enumerate(m.groups):
        group[idx] = g
    moved = np.flatnonzero(group[inverse] != group)
    assert moved.size > 0
    assert m.n_swaps == moved.size and {i for i, _ in m.swaps()} == set(moved.tolist())
    singles = np.array([len(m.groups[group[i]]) == 1 for i in range(k)])
    assert m.n_sign_flips == int(np.count_nonzero((signs[inverse] < 0) & singles)) > 0
    assert np.allclose(m.apply(target), phi)


def test_a_basis_change_inside_an_eigenspace_is_not_a_swap(sphere_spectrum):
    spec = sphere_spectrum  # eigenspaces {0}, {1,2,3}, {4..8}, {9..15}
    lam, phi = spec.eigenvalues, spec.eigenvectors
    target = phi.copy()
    target[:, [1, 2, 3]] = phi[:, [3, 1, 2]]
    m = match_eigenvectors(phi, target, mass=spec.mass, eigenvalues=lam)
    assert m.n_swaps == 0 and m.permutation[1:4].tolist() == [2, 3, 1]
    # without the eigenvalues each column is its own group, so the same permutation counts as swaps
    assert match_eigenvectors(phi, target, mass=spec.mass).n_swaps == 3


def test_principal_angles_of_identical_spaces_are_zero(sphere_spectrum):
    spec = sphere_spectrum
    lam, phi = spec.eigenvalues, spec.eigenvectors
    same = compare_eigenspaces(phi, phi, lam, mass=spec.mass)
    assert [g.tolist() for g in same.groups][:3] == [[0], [1, 2, 3], [4, 5, 6, 7, 8]]
    assert same.max_angles.max() < 1e-7
    # a rotation inside each eigenspace leaves the spaces, hence the angles, unchanged
    rng = np.random.default_rng(2)
    rotated = phi.copy()
    for g in same.groups:
        Q, _ = np.linalg.qr(rng.normal(size=(g.size, g.size)))
        rotated[:, g] = phi[:, g] @ Q
    turned = compare_eigenspaces(phi, rotated, lam, mass=spec.mass)
    assert turned.max_angles.max() < 1e-7
    # ...while single vectors of a degenerate space then disagree
    assert abs(phi[:, 1] @ (spec.mass @ rotated[:, 1])) < 0.999


def test_closest_points_agree_with_libigl():
    igl = pytest.importorskip("igl")
    mesh = shapes.random_sphere(300, rng=0)
    rng = np.random.default_rng(1)
    points = rng.normal(size=(200, 3)) * rng.uniform(0.5, 1.5, size=(200, 1))
    cp = closest_points(mesh, points)
    sq, _, closest = igl.point_mesh_squared_distance(points, np.asarray(mesh.vertices),
                                                     np.asarray(mesh.faces))
    # libigl's AABB-tree projection, independent code
    assert np.allclose(cp.distances, np.sqrt(sq), atol=1e-10)
    assert np.allclose(cp.points, closest, atol=1e-9)
    assert np.allclose(cp.barycentric.sum(axis=1), 1.0) and cp.barycentric.min() >= -1e-12
    recon = np.einsum("ij,ijk->ik", cp.barycentric, mesh.vertices[mesh.faces[cp.faces]])
    assert np.allclose(recon, cp.points)


def test_transfer_is_exact_for_linear_functions_and_identity_on_shared_vertices(make_grid):
    fine = make_grid(10, 10)
    W = transfer_matrix(fine, fine)
    assert (abs(W - sp.eye_array(fine.n_vertices)).max()) == 0
    rng = np.random.default_rng(0)
    pts = np.c_[rng.uniform(0, 1, size=(50, 2)), rng.uniform(-0.1, 0.1, size=50)]
    W = transfer_matrix(fine, pts)
    f = 2.0 * fine.vertices[:, 0] - 3.0 * fine.vertices[:, 1] + 1.0
    assert np.allclose(W @ f, 2.0 * pts[:, 0] - 3.0 * pts[:, 1] + 1.0)  # P1 interpolation of a linear field
    assert np.allclose(W.sum(axis=1), 1.0)


def test_shape_errors():
    with pytest.raises(ArrayShapeError):
        match_eigenvectors(np.eye(4)[:, :3], np.eye(5)[:, :3])
    with pytest.raises(ArrayShapeError):
        match_eigenvectors(np.eye(4)[:, :3], np.eye(4)[:, :2])
    with pytest.raises(ArrayShapeError):
        compare_eigenspaces(np.eye(4)[:, :3], np.eye(4)[:, :3], np.ones(2))
    with pytest.raises(ArrayShapeError):
        closest_points(TriMesh(np.eye(3), [[0, 1, 2]]), np.ones((3, 2)))

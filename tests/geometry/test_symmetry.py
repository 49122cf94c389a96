"""Mid-sagittal planes, mirror correspondence, LSCM, templates and controlled asymmetry."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from spmorph.errors import ArrayShapeError, MeshError, OptionError
from spmorph.geometry import (
    Plane,
    TriMesh,
    controlled_asymmetry,
    face_variants,
    lscm,
    midsagittal_plane,
    mirror_correspondence,
    shapes,
    symmetric_resample,
    symmetric_template,
    synthetic_face,
)
from spmorph.geometry.edits import random_edge_flips
from spmorph.geometry.symmetry import asymmetry_profile, fit_reflection, midline_pins
from spmorph.io import datasets
from spmorph.spectral.matching import closest_points

X_PLANE = Plane([1.0, 0.0, 0.0], 0.0)


@pytest.fixture(scope="module")
def face():
    return synthetic_face(16, holes=True)


def test_plane_basics():
    p = Plane([0.0, 0.0, 2.0], 4.0)  # z = 2
    assert np.allclose(p.normal, [0, 0, 1]) and p.offset == 2.0
    x = np.array([[1.0, 2.0, 5.0], [0.0, 0.0, 2.0]])
    assert np.allclose(p.reflect(x), [[1, 2, -1], [0, 0, 2]])
    assert np.allclose(p.reflect(p.reflect(x)), x)
    assert np.allclose(p.signed_distance(x), [3, 0])
    with pytest.raises(ArrayShapeError):
        Plane([0.0, 0.0, 0.0], 1.0)


def test_synthetic_face_is_exactly_symmetric_as_a_mesh(face):
    V = face.vertices
    m = mirror_correspondence(face, X_PLANE)
    assert m.is_involution and m.distance.max() == 0.0  # exact, by construction
    faces = {tuple(sorted(f)) for f in face.faces.tolist()}
    assert all(tuple(sorted(f)) in faces for f in m.partner[face.faces].tolist())
    assert face.n_boundary_loops == 3 and np.allclose(V[m.partner] * [-1, 1, 1], V, atol=0)


def test_plane_recovered_on_symmetric_mesh_after_a_rigid_motion(face):
    rng = np.random.default_rng(3)
    R = Rotation.random(random_state=7).as_matrix()
    t = rng.normal(size=3)
    moved = face.transformed(R, translate=t)
    plane = midsagittal_plane(moved)
    true_normal = R @ [1.0, 0.0, 0.0]
    # exact symmetry: the closed-form step lands on the plane to round-off
    assert plane.angle_to(Plane(true_normal, 0.0)) < 1e-9
    assert abs(plane.offset - np.sign(plane.normal @ true_normal) * true_normal @ t) < 1e-9
    assert plane.residual < 1e-9


def test_plane_from_landmarks(face):
    m = mirror_correspondence(face, X_PLANE)
    left = np.flatnonzero(face.vertices[:, 0] < -0.2)[:5]
    pairs = np.stack([left, m.partner[left]], axis=1)
    nose = np.flatnonzero(m.partner == np.arange(face.n_vertices))[:2]
    plane = midsagittal_plane(face, landmarks=pairs, midline=nose)
    assert plane.angle_to(X_PLANE) < 1e-12 and abs(plane.offset) < 1e-12 and plane.iterations == 0
    coords = midsagittal_plane(face, landmarks=face.vertices[pairs])  # coordinates work as well
    assert coords.angle_to(X_PLANE) < 1e-12
    with pytest.raises(OptionError):
        midsagittal_plane(face, midline=nose)


def test_fit_reflection_closed_form():
    # Combès et al.: the least-squares reflection of exact mirror pairs is the plane itself
    rng = np.random.default_rng(0)
    plane = Plane(rng.normal(size=3), 0.7)
    a = rng.normal(size=(40, 3))
    n, d = fit_reflection(a, plane.reflect(a))
    assert abs(abs(n @ plane.normal) - 1) < 1e-12 and abs(abs(d) - abs(plane.offset)) < 1e-12


def test_plane_of_the_sample_faces(shared_data):
    # both files are modelled symmetric about x = 0 (mirrored vertices match to 0.005 on the ICT face)
    for name in ("ict_face", "mediapipe_face"):
        mesh = datasets.load(name)
        plane = midsagittal_plane(mesh)
        assert plane.angle_to(X_PLANE) < 1e-3, name
        assert abs(plane.offset) < 1e-3 * mesh.quality.mean_edge_length, name
        assert plane.residual < 0.05 * mesh.quality.mean_edge_length, name


def test_lscm_on_a_flat_disk_is_a_similarity():
    flat = synthetic_face(10).replace(vertices=synthetic_face(10).vertices * [1, 1, 0])
    tilted = flat.transformed(Rotation.random(random_state=2).as_matrix(), translate=[1.0, 2.0, 3.0])
    p = lscm(tilted)
    assert p.is_bijective
    assert p.angle_distortion < 1e-8 and p.conformal_energy < 1e-16  # angle distortion ≈ 0
    # a similarity: all distances scale by one factor
    E = tilted.edges
    ratio = np.linalg.norm(p.uv[E[:, 0]] - p.uv[E[:, 1]], axis=1) / tilted.unique_edge_lengths
    assert np.ptp(ratio) < 1e-8 * ratio.mean()


def test_spectral_lscm_on_a_flat_disk_is_a_similarity():
    flat = synthetic_face(10).replace(vertices=synthetic_face(10).vertices * [1, 1, 0])
    p = lscm(flat.transformed(Rotation.random(random_state=5).as_matrix()), variant="spectral")
    assert p.is_bijective and p.pins.size == 0
    assert p.angle_distortion < 1e-8 and p.conformal_energy < 1e-16
    # rescaled to the mesh's area
    assert abs(np.abs(_uv_area(p.uv, flat.faces)) - flat.area) < 1e-9 * flat.area


def _uv_area(uv, faces):
    a, b, c = uv[faces[:, 0]], uv[faces[:, 1]], uv[faces[:, 2]]
    return 0.5 * np.sum((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1]))


def test_lscm_on_a_face_is_bijective(face):
    assert lscm(face, variant="spectral").is_bijective
    p = lscm(face)  # curved, with two eye holes
    assert p.is_bijective and p.flipped.size == 0
    assert 0 < p.angle_distortion < 0.5


@pytest.mark.slow
def test_lscm_on_the_sample_faces(shared_data):
    # LSCM is not guaranteed bijective: on these scans a handful of triangles flip (6 of 18460 and
    # 2 of 898 here), each at an interior saddle vertex whose angle sum is far above 360° (398-416°,
    # beyond the 99.9th percentile of the ICT face), where the discrete conformal map folds
    for name in ("ict_face", "mediapipe_face"):
        mesh = datasets.load(name)
        p = lscm(mesh)
        assert p.flipped.size <= 5e-3 * mesh.n_faces, (name, p.flipped.size)
        angle_sum = np.degrees(np.bincount(mesh.faces.ravel(), mesh.corner_angles.ravel(), mesh.n_vertices))
        boundary = np.zeros(mesh.n_vertices, dtype=bool)
        boundary[np.concatenate(mesh.boundary_loops)] = True
        saddle = (angle_sum > 395.0) & ~boundary
        assert saddle[mesh.faces[p.flipped]].any(axis=1).all(), name


def test_lscm_errors(tetrahedron):
    with pytest.raises(MeshError):
        lscm(tetrahedron)  # closed
    with pytest.raises(OptionError):
        lscm(shapes.grid(2, 2), pins=(0, 0))


def test_midline_pins_are_where_the_midline_meets_the_outer_boundary(face):
    # the generated face's outer rim crosses its mirror plane x = 0 twice, at the chin and at the brow:
    # the lowest and the highest rim vertex of the middle grid column
    a, b = midline_pins(face, X_PLANE)
    outer = max(face.boundary_loops, key=len)
    on_line = [v for v in outer if face.vertices[v, 0] == 0.0]
    y = face.vertices[:, 1]
    assert a != b and {a, b} <= set(on_line)
    assert {float(y[a]), float(y[b])} == {float(y[on_line].min()), float(y[on_line].max())}
    # a plane that misses the face: the two farthest-apart vertices of the loop
    far = midline_pins(face, Plane([1.0, 0.0, 0.0], 5.0))
    V = face.vertices[outer]
    assert np.linalg.norm(face.vertices[far[0]] - face.vertices[far[1]]) == pytest.approx(
        np.linalg.norm(V[:, None] - V[None], axis=-1).max())
    with pytest.raises(MeshError, match="closed"):
        midline_pins(shapes.icosphere(1), X_PLANE)


def test_correspondences(face):
    closest = mirror_correspondence(face, X_PLANE, method="closest")
    dense = mirror_correspondence(face, X_PLANE, method="dense", partner=closest.partner)
    resampled = mirror_correspondence(face, X_PLANE, method="lscm")
    assert dense.is_involution and np.array_equal(dense.partner, closest.partner)
    # the LSCM of a symmetric mesh pinned on the midline is symmetric, so resampling is exact
    assert np.allclose(resampled.matrix.sum(axis=1), 1.0)
    assert resampled.distance.max() < 1e-8
    assert np.array_equal(resampled.partner, closest.partner)
    with pytest.raises(OptionError):
        mirror_correspondence(face, X_PLANE, method="dense")
    with pytest.raises(OptionError):
        mirror_correspondence(face, X_PLANE, method="nearest")  # type: ignore[arg-type]


def test_symmetric_resample_of_an_asymmetric_triangulation():
    # random edge flips make the triangulation asymmetric; resampling restores a symmetric one
    scan = random_edge_flips(synthetic_face(20, holes=True), 200, rng=1)
    assert not mirror_correspondence(scan, X_PLANE).is_involution or _symmetric_faces(
        scan, mirror_correspondence(scan, X_PLANE).partner) < 1.0
    out, mirror = symmetric_resample(scan)
    assert mirror.is_involution and _symmetric_faces(out, mirror.partner) == 1.0
    assert np.array_equal(out.uvs[mirror.partner], out.uvs * [-1, 1])  # grid column j <-> -j
    # samples lie on the scan's surface, and cover most of it (the grid loses a rim of about a cell)
    assert closest_points(scan, out.vertices).distances.max() < 1e-9
    assert 0.85 * scan.area < out.area < scan.area
    # the shape is symmetric, but its flattening is not quite (the triangulation is not): measured 13 %
    assert mirror.distance.max() < 0.25 * scan.quality.mean_edge_length
    t = symmetric_template(out, mirror, X_PLANE)
    assert np.allclose(X_PLANE.reflect(t.vertices), t.vertices[mirror.partner], atol=1e-15)


def _symmetric_faces(mesh, partner):
    faces = {tuple(sorted(f)) for f in mesh.faces.tolist()}
    return np.mean([tuple(sorted(f)) in faces for f in partner[mesh.faces].tolist()])


@pytest.mark.slow
def test_symmetric_resample_of_the_sample_faces(shared_data):
    for name in ("ict_face", "mediapipe_face"):
        mesh = datasets.load(name)
        out, mirror = symmetric_resample(mesh)
        assert mirror.is_involution and _symmetric_faces(out, mirror.partner) == 1.0, name
        assert out.n_components == 1 and 0.85 * mesh.area < out.area < mesh.area, name


def test_template_is_exactly_symmetric(face):
    m = mirror_correspondence(face, X_PLANE)
    rng = np.random.default_rng(1)
    noisy = face.replace(vertices=face.vertices + 0.01 * rng.normal(size=face.vertices.shape))
    t = symmetric_template([noisy, controlled_asymmetry(face, X_PLANE, 15)], m, X_PLANE)
    V = t.vertices
    assert np.allclose(X_PLANE.reflect(V), V[m.partner], atol=1e-15)
    assert np.all(V[m.partner == np.arange(len(V)), 0] == 0.0)  # midline vertices on the plane
    faces = {tuple(sorted(f)) for f in t.faces.tolist()}
    assert all(tuple(sorted(f)) in faces for f in m.partner[t.faces].tolist())


@pytest.mark.slow
def test_template_of_the_sample_faces(shared_data):
    for name in ("ict_face", "mediapipe_face"):
        mesh = datasets.load(name)
        plane = midsagittal_plane(mesh)
        m = mirror_correspondence(mesh, plane)
        t = symmetric_template(mesh, m, plane)
        assert m.is_involution and t.n_faces == mesh.n_faces
        assert t.euler_characteristic == mesh.euler_characteristic
        assert np.abs(plane.reflect(t.vertices) - t.vertices[m.partner]).max() < 1e-12
        # only diagonals of split quads change: the template stays close to the scan
        assert np.abs(t.vertices - mesh.vertices).max() < 0.01 * mesh.quality.mean_edge_length


def test_plain_scaling_moves_the_left_side_by_exactly_p_percent_of_its_plane_distance(face):
    """The report's Fig. 8 operation: left distances to the plane times 1 + p/100, the right side fixed."""
    p = 20.0
    # an oblique plane through the face, so that the check does not rest on one coordinate
    plane = Plane.from_point_normal([0.05, -0.1, 0.2], [0.9, 0.3, -0.2])
    out = controlled_asymmetry(face, plane, p)
    s0, s1 = plane.signed_distance(face.vertices), plane.signed_distance(out.vertices)
    left = s0 > 0
    assert left.sum() > 0.3 * face.n_vertices and (~left).sum() > 0.3 * face.n_vertices
    assert np.array_equal(out.vertices[~left], face.vertices[~left])  # the right side does not move
    moved = out.vertices[left] - face.vertices[left]
    # the displacement is p % of the plane distance, along the normal (tolerance: a few ulps of the
    # coordinates)
    assert np.allclose(moved, (p / 100) * s0[left, None] * plane.normal[None], rtol=0, atol=1e-15)
    assert np.allclose(s1[left], 1.2 * s0[left], rtol=1e-13, atol=0)
    other = controlled_asymmetry(face, X_PLANE, 12.0, side=-1)
    m = mirror_correspondence(face, X_PLANE)
    assert np.allclose(other.vertices[m.partner] * [-1, 1, 1],
                       controlled_asymmetry(face, X_PLANE, 12.0).vertices)
    with pytest.raises(OptionError, match="above -100"):
        controlled_asymmetry(face, X_PLANE, -100)
    with pytest.raises(OptionError, match="transition"):
        controlled_asymmetry(face, X_PLANE, 10, transition=0.0)


def test_the_transition_band_is_smooth_and_exact_beyond_its_width(face):
    p, w = 12.0, 0.08
    out = controlled_asymmetry(face, X_PLANE, p, transition=w)
    s0, s1 = face.vertices[:, 0], out.vertices[:, 0]
    assert np.array_equal(out.vertices[s0 <= 0], face.vertices[s0 <= 0])  # the other side does not move
    assert np.array_equal(out.vertices[:, 1:], face.vertices[:, 1:])
    far = s0 >= w
    assert np.allclose(s1[far], 1.12 * s0[far], rtol=1e-14)  # beyond the band: distances grow by exactly p %
    inside = (s0 > 0) & (s0 < w)
    assert np.all(s1[inside] < 1.12 * s0[inside])  # inside it: less, rising smoothly
    order = np.argsort(s0)
    assert np.all(np.diff(s1[order]) >= 0)  # monotone: no fold-over


def test_face_variants_are_in_correspondence_and_asymmetric(face):
    faces = face_variants(face, 4, amplitude=0.02, rng=3)
    m = mirror_correspondence(face, X_PLANE)
    size = float(np.linalg.norm(face.vertices.max(0) - face.vertices.min(0)))
    for f in faces:
        assert np.array_equal(f.faces, face.faces)
        moved = np.linalg.norm(f.vertices - face.vertices, axis=1)
        # a bump moves at most amplitude·D, twelve overlapping ones and a 2 % stretch a few times that
        assert 0 < moved.max() < 0.2 * size
        asym = np.linalg.norm(X_PLANE.reflect(f.vertices[m.partner]) - f.vertices, axis=1)
        assert asym.max() > 1e-3 * size  # each variant is asymmetric
    assert not np.allclose(faces[0].vertices, faces[1].vertices)
    again = face_variants(face, 4, amplitude=0.02, rng=3)
    assert all(np.array_equal(a.vertices, b.vertices) for a, b in zip(faces, again, strict=True))
    t = symmetric_template(faces, m, X_PLANE)
    # the average is symmetric
    assert np.allclose(X_PLANE.reflect(t.vertices), t.vertices[m.partner], atol=1e-15)
    with pytest.raises(OptionError):
        face_variants(face, 0)
    with pytest.raises(OptionError):
        face_variants(face, 2, amplitude=0.5)


def test_asymmetry_profile_is_smooth():
    t = np.linspace(-0.5, 1.5, 4001)
    h = asymmetry_profile(t, 1.0)
    d1, d2 = np.gradient(h, t), np.gradient(np.gradient(h, t), t)
    assert h[0] == 0 and h[-1] == 1 and np.all(np.diff(h) >= 0)
    assert np.abs(d1[[0, 1000, 3000, -1]]).max() < 1e-3  # h' = 0 at both ends
    assert np.abs(d2).max() < 6.0  # h'' bounded (≤ 10/√3 ≈ 5.77 analytically): C²


def test_synthetic_face_rejects_bad_resolution():
    with pytest.raises(OptionError):
        synthetic_face(1)
    assert isinstance(synthetic_face(2), TriMesh)


def test_the_split_keeps_every_name_where_users_import_it():
    # the names of the one-module geometry.symmetry of before, and the subset spmorph.geometry re-exports
    import spmorph.geometry as geometry
    import spmorph.geometry.symmetry as symmetry

    before = ["Plane", "MirrorMap", "Parameterization", "fit_reflection", "midsagittal_plane",
              "mirror_correspondence", "symmetric_resample", "lscm", "symmetric_template", "symmetrize_faces",
              "controlled_asymmetry", "face_variants", "asymmetry_profile", "synthetic_face"]
    assert {*before, "CORRESPONDENCES"} <= set(symmetry.__all__)
    assert symmetry.CORRESPONDENCES == ("dense", "closest", "lscm")
    for name in before:  # defined in one of the package's modules
        assert getattr(symmetry, name).__module__.startswith("spmorph.geometry.symmetry."), name
    for name in set(geometry.__all__) & set(before):
        assert getattr(geometry, name) is getattr(symmetry, name), name

"""Spectral symmetry measures: scores, the asymmetry index, matching across levels, the baseline."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import spmorph
from spmorph.applications import (
    analyze_symmetry,
    asymmetry_baseline,
    spectral_asymmetry_index,
    symmetry_scores,
)
from spmorph.applications.symmetry import track_eigenfunctions
from spmorph.errors import ArrayShapeError, OptionError
from spmorph.geometry import (
    Plane,
    controlled_asymmetry,
    midsagittal_plane,
    mirror_correspondence,
    symmetric_template,
    synthetic_face,
)
from spmorph.io import datasets
from spmorph.operators import METHODS
from spmorph.spectral import Spectrum, match_eigenvectors

X_PLANE = Plane([1.0, 0.0, 0.0], 0.0)
LEVELS = (0.0, 2.0, 6.0, 12.0, 20.0)


@pytest.fixture(scope="module")
def face():
    return synthetic_face(16, holes=True)


def _spectrum(mesh, k=14):
    return spmorph.eigs(spmorph.laplacian(mesh), k=k + 1 + 4)


def _indices(template, plane, mirror, k=14):
    meshes = [controlled_asymmetry(template, plane, p) for p in LEVELS]
    return np.array([spectral_asymmetry_index(_spectrum(mesh, k), mirror, k=k) for mesh in meshes])


def test_exactly_symmetric_mesh_scores_and_index(face):
    a = analyze_symmetry(face, k=14)
    assert a.plane.angle_to(X_PLANE) < 1e-9 and a.mirror.is_involution
    assert np.allclose(np.abs(a.scores), 1.0, atol=1e-9)  # each eigenfunction even or odd
    assert (a.scores > 0).any() and (a.scores < 0).any()
    assert a.index < 1e-14  # zero to round-off
    assert a.baseline.max < 1e-12


def test_index_increases_strictly_with_p_on_a_generated_surface(face):
    idx = _indices(face, X_PLANE, mirror_correspondence(face, X_PLANE))
    assert idx[0] < 1e-14 and np.all(np.diff(idx) > 0), idx


@pytest.mark.parametrize("name", ["ict_face", "mediapipe_face"])
@pytest.mark.slow  # real face scans
def test_index_increases_strictly_with_p_on_the_sample_faces(shared_data, name):
    mesh = datasets.load(name)
    plane = midsagittal_plane(mesh)
    mirror = mirror_correspondence(mesh, plane)
    template = symmetric_template(mesh, mirror, plane)
    idx = _indices(template, plane, mirror)
    assert idx[0] < 1e-14 and np.all(np.diff(idx) > 0), idx


def test_scores_move_away_from_one_with_asymmetry(face):
    mirror = mirror_correspondence(face, X_PLANE)
    s = symmetry_scores(_spectrum(controlled_asymmetry(face, X_PLANE, 20)), mirror)
    assert np.all(np.abs(s) < 1.0) and np.abs(s).min() < 0.99


def test_mirror_image_has_the_same_measures(face):
    # enlarging the left side or the right side gives mirror images: same spectrum, index and baseline
    mirror = mirror_correspondence(face, X_PLANE)
    a, b = (controlled_asymmetry(face, X_PLANE, 12, side=s) for s in (1, -1))
    ia, ib = (spectral_asymmetry_index(_spectrum(m), mirror) for m in (a, b))
    assert abs(ia - ib) < 1e-8 * ia
    rms_a, rms_b = (asymmetry_baseline(mesh, mirror, X_PLANE).rms for mesh in (a, b))
    assert abs(rms_a - rms_b) < 1e-12


def test_baseline_is_rigid_invariant_and_linear_in_p(face):
    mirror = mirror_correspondence(face, X_PLANE)
    bent = controlled_asymmetry(face, X_PLANE, 10)
    R = Rotation.random(random_state=4).as_matrix()
    moved = bent.transformed(R, translate=[0.3, -1.0, 2.0])
    plane = midsagittal_plane(moved)  # the Procrustes step absorbs what the plane gets wrong
    b0 = asymmetry_baseline(bent, mirror, X_PLANE)
    b1 = asymmetry_baseline(moved, mirror, plane)
    assert abs(b0.rms - b1.rms) < 1e-3 * b0.rms
    b2 = asymmetry_baseline(controlled_asymmetry(face, X_PLANE, 20), mirror, X_PLANE)
    assert 1.9 < b2.rms / b0.rms < 2.1  # the displacement is linear in p; the fit takes out a little


def test_matching_recovers_a_known_swap_and_sign_flip(face):
    spec = _spectrum(face, 10)
    perm = np.arange(spec.k)
    perm[[4, 5]] = [5, 4]
    signs = np.ones(spec.k)
    signs[[5, 7]] = -1
    swapped = Spectrum(spec.eigenvalues, spec.eigenvectors[:, perm] * signs, spec.mass)
    m = match_eigenvectors(spec.eigenvectors, swapped.eigenvectors, mass=spec.mass)
    assert np.array_equal(m.permutation, perm) and np.allclose(m.overlaps, 1.0)
    assert np.array_equal(m.signs, signs[perm])
    t = track_eigenfunctions([spec, swapped, spec], k=8)
    # non-zero modes are columns 1..: the swap of columns 4 and 5 is positions 3 and 4
    assert [(s.level, s.first, s.second) for s in t.swaps] == [(1, 3, 4), (2, 3, 4)]
    assert t.order[1].tolist() == [0, 1, 2, 4, 3, 5, 6, 7] and t.order[2].tolist() == list(range(8))


@pytest.mark.slow  # real face scans
def test_tracking_across_a_real_eigenvalue_crossing():
    # on the synthetic face without holes at resolution 40, φ6 and φ7 (one even, one odd) change
    # places between 12 % and 20 %; the parity of the scores confirms the swap independently
    face = synthetic_face(40)
    mirror = mirror_correspondence(face, X_PLANE)
    spectra = [_spectrum(controlled_asymmetry(face, X_PLANE, p)) for p in LEVELS]
    t = track_eigenfunctions(spectra)
    assert [(s.level, s.first, s.second) for s in t.swaps] == [(4, 5, 6)]
    assert t.overlaps.min() > 0.5
    before, after = (np.sign(symmetry_scores(spectra[i], mirror)[[5, 6]]) for i in (3, 4))
    assert before[0] == -before[1] and np.array_equal(after, before[::-1])


@pytest.mark.skipif("heat" not in METHODS, reason="the heat operator is not registered")
def test_heat_operator_gives_zero_index_on_a_symmetric_mesh():
    a = analyze_symmetry(synthetic_face(10), operator="heat", k=8)
    assert a.index < 1e-10 and np.allclose(np.abs(a.scores), 1.0, atol=1e-6)


def test_errors(face):
    mirror = mirror_correspondence(face, X_PLANE)
    spec = _spectrum(face, 4)
    with pytest.raises(OptionError):
        spectral_asymmetry_index(spec, mirror, k=30)
    with pytest.raises(ArrayShapeError):
        symmetry_scores(_spectrum(synthetic_face(8), 4), mirror, k=4)
    with pytest.raises(OptionError):
        analyze_symmetry(face, correspondence="dense")

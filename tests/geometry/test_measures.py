"""Per-face measures against hand-computed values and against each other."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from spmorph.geometry import measures


def test_right_triangle_by_hand(right_triangle):
    m = right_triangle
    # lengths opposite corners 0, 1, 2: hypotenuse 5, leg 4, leg 3
    np.testing.assert_allclose(m.edge_lengths, [[5.0, 4.0, 3.0]], rtol=1e-15)
    assert m.area == pytest.approx(6.0, rel=1e-15)
    np.testing.assert_allclose(
        m.corner_angles, [[np.pi / 2, np.arctan2(4, 3), np.arctan2(3, 4)]], rtol=1e-14
    )
    # cot 90° = 0, cot at vertex 1 = 3/4, at vertex 2 = 4/3
    np.testing.assert_allclose(m.cotangents, [[0.0, 0.75, 4.0 / 3.0]], atol=1e-15)


def test_regular_tetrahedron_by_hand(tetrahedron):
    np.testing.assert_allclose(tetrahedron.edge_lengths, 1.0, rtol=1e-14)
    np.testing.assert_allclose(tetrahedron.corner_angles, np.pi / 3, rtol=1e-14)
    np.testing.assert_allclose(tetrahedron.cotangents, 1 / np.sqrt(3), rtol=1e-14)
    assert tetrahedron.area == pytest.approx(4 * np.sqrt(3) / 4, rel=1e-14)


@pytest.mark.parametrize("base", [1e-3, 1e-6, 1e-9])
def test_kahan_area_of_a_needle_is_accurate(base):
    # isosceles needle, legs 1e5: exact area (base / 2) * sqrt(leg² - base² / 4)
    leg = 1e5
    exact = 0.5 * base * np.sqrt(leg**2 - base**2 / 4)
    for lengths in ([leg, leg, base], [base, leg, leg]):
        assert measures.face_areas_from_lengths(np.array([lengths]))[0] == pytest.approx(exact, rel=1e-12)


def test_lengths_violating_triangle_inequality_give_zero_area():
    assert measures.face_areas_from_lengths(np.array([[1.0, 1.0, 3.0]]))[0] == 0.0


triangles = arrays(np.float64, (4, 3, 3), elements=st.floats(-10, 10, allow_nan=False, width=64))


@settings(max_examples=60, deadline=None)
@given(triangles)
def test_intrinsic_and_extrinsic_measures_agree(P):
    V = P.reshape(-1, 3)
    F = np.arange(12).reshape(4, 3)
    L = measures.edge_lengths(V, F)
    area = measures.face_areas(V, F)
    keep = area > 1e-3 * L.max(axis=1) ** 2  # well-shaped: both forms are accurate to ~1e-12
    if not keep.any():
        return
    L, V3 = L[keep], V.reshape(4, 3, 3)[keep].reshape(-1, 3)
    F3 = np.arange(3 * keep.sum()).reshape(-1, 3)
    np.testing.assert_allclose(measures.face_areas_from_lengths(L), area[keep], rtol=1e-9)
    np.testing.assert_allclose(
        measures.corner_angles_from_lengths(L), measures.corner_angles(V3, F3), rtol=1e-9, atol=1e-12
    )
    np.testing.assert_allclose(
        measures.cotangents_from_lengths(L), measures.cotangents(V3, F3), rtol=1e-7, atol=1e-9
    )
    # angles of a triangle sum to pi
    np.testing.assert_allclose(measures.corner_angles(V3, F3).sum(axis=1), np.pi, rtol=1e-12)

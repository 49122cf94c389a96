"""The five sharpening discretizations against slow per-vertex loops written from the formulas."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import TriMesh
from spmorph.operators import LaplaceOperator, laplacian
from spmorph.operators.sharpening import SHARPENING_METHODS, ApplyOnlyOperator

# -- slow references: one vertex at a time, from positions, straight from the formulas --------------


def _cot(a, b, c):
    """Cotangent of the angle at c in triangle (a, b, c)."""
    u, v = a - c, b - c
    return float(np.dot(u, v) / np.linalg.norm(np.cross(u, v)))


def _angle(a, b, c):
    u, v = a - c, b - c
    return float(np.arccos(np.dot(u, v) / (np.linalg.norm(u) * np.linalg.norm(v))))


def _ring(mesh, i):
    """The faces around vertex i as (j, k) pairs: the other two corners in face order."""
    out = []
    for f in np.asarray(mesh.faces):
        f = [int(x) for x in f]
        if i in f:
            c = f.index(i)
            out.append((f[(c + 1) % 3], f[(c + 2) % 3]))
    return out


def _area(a, b, c):
    return 0.5 * float(np.linalg.norm(np.cross(b - a, c - a)))


def reference(mesh, method, f, absolute=False):
    V, n = np.asarray(mesh.vertices), mesh.n_vertices
    out = np.zeros(n)
    for i in range(n):
        vi = V[i]
        cot_sum, weighted, ring_area, mixed, mayer = 0.0, 0.0, 0.0, 0.0, 0.0
        for j, k in _ring(mesh, i):
            vj, vk = V[j], V[k]
            ring_area += _area(vi, vj, vk)
            # edge ij is opposite corner k, edge ik opposite corner j (each face adds one of the two
            # cotangents)
            for q, w in ((j, _cot(vi, vj, vk)), (k, _cot(vi, vk, vj))):
                d = abs(f[q] - f[i]) if absolute else f[q] - f[i]
                weighted += w * d
                cot_sum += w
            # Meyer's mixed area (Meyer et al. 2002, fig. 4)
            ai, aj, ak = _angle(vj, vk, vi), _angle(vi, vk, vj), _angle(vi, vj, vk)
            if max(ai, aj, ak) <= np.pi / 2:
                mixed += (
                    np.sum((vi - vj) ** 2) * _cot(vi, vj, vk) + np.sum((vi - vk) ** 2) * _cot(vi, vk, vj)
                ) / 8
            else:
                mixed += _area(vi, vj, vk) / (2 if ai > np.pi / 2 else 4)
            # Mayer: half the link edge |vj - vk| at each of its ends, over the spoke length
            link = np.linalg.norm(vj - vk)
            mayer += link / (2 * np.linalg.norm(vi - vj)) * (f[j] - f[i])
            mayer += link / (2 * np.linalg.norm(vi - vk)) * (f[k] - f[i])
        out[i] = {
            "pinkall": 0.5 * weighted,
            "meyer": weighted / (2 * mixed),
            "mayer": mayer / ring_area,
            "desbrun1": weighted / cot_sum,
            "desbrun2": 3 / ring_area * 0.5 * weighted,
        }[method]
    return out


@pytest.fixture(scope="module")
def irregular():
    """Small irregular meshes: a closed random sphere (obtuse triangles), a jittered grid with a boundary."""
    sphere = shapes.random_sphere(60, rng=4)
    rng = np.random.default_rng(5)
    x, y = np.meshgrid(np.linspace(0, 1, 7), np.linspace(0, 1.3, 6), indexing="ij")
    V = np.stack([x.ravel(), y.ravel(), 0.1 * np.sin(3 * x.ravel())], axis=1)
    V[:, :2] += rng.uniform(-0.05, 0.05, size=(V.shape[0], 2))
    idx = np.arange(V.shape[0]).reshape(7, 6)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    grid = TriMesh(V, np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]))
    for m in (sphere, grid):
        assert (m.cotangents < 0).any()  # obtuse triangles exercise Meyer's mixed-area branch
    return sphere, grid


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_matches_per_vertex_loop(irregular, method):
    rng = np.random.default_rng(7)
    for mesh in irregular:
        f = rng.random(mesh.n_vertices)
        got = laplacian(mesh, method).apply(f)
        want = reference(mesh, method, f)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())


def test_printed_absolute_desbrun2_matches_loop(irregular):
    rng = np.random.default_rng(8)
    for mesh in irregular:
        f = rng.random((mesh.n_vertices, 3))
        op = laplacian(mesh, "desbrun2", differences="absolute")
        got = op.apply(f)
        for ch in range(3):
            want = reference(mesh, "desbrun2", f[:, ch], absolute=True)
            np.testing.assert_allclose(got[:, ch], want, rtol=0, atol=1e-12 * np.abs(want).max())
        assert np.all(got >= 0)  # it cannot tell a peak from a valley


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_constant_field_is_in_the_kernel(irregular, method):
    for mesh in irregular:
        op = laplacian(mesh, method)
        scale = np.abs(op.apply(np.random.default_rng(1).random(mesh.n_vertices))).max()
        np.testing.assert_allclose(op.apply(np.full((mesh.n_vertices, 3), 0.7)), 0.0, atol=1e-13 * scale)
    op = laplacian(irregular[0], "desbrun2", differences="absolute")
    assert np.all(op.apply(np.full(irregular[0].n_vertices, 0.7)) == 0)


def test_symmetric_ones_are_laplace_operators_and_the_others_say_why(irregular):
    mesh = irregular[0]
    for method in ("pinkall", "meyer", "desbrun1", "desbrun2"):
        op = laplacian(mesh, method)
        assert isinstance(op, LaplaceOperator)
        L, M = op
        assert abs(L - L.T).max() < 1e-14 * abs(L).max()
        assert sla.eigvalsh(M.toarray())[0] > 0
        assert op.name == method
    for op in (laplacian(mesh, "mayer"), laplacian(mesh, "desbrun2", differences="absolute")):
        assert isinstance(op, ApplyOnlyOperator) and op.reason
        assert not hasattr(op, "stiffness") and not hasattr(op, "__iter__")
    W = laplacian(mesh, "mayer").weights
    assert abs(W - W.T).max() > 1e-3  # Mayer's weights really are not symmetric


def test_relations_to_cotan(irregular):
    # meyer = cotan with the mixed mass; desbrun2 = cotan with the barycentric mass (A1/3); pinkall M = I
    mesh = irregular[0]
    f = mesh.vertices[:, 0] ** 2
    np.testing.assert_allclose(
        laplacian(mesh, "meyer").apply(f), laplacian(mesh, mass="mixed").apply(f), rtol=1e-13
    )
    np.testing.assert_allclose(
        laplacian(mesh, "desbrun2").apply(f), laplacian(mesh, mass="barycentric").apply(f), rtol=1e-13
    )
    np.testing.assert_allclose(laplacian(mesh, "pinkall").apply(f), laplacian(mesh, mass="identity").apply(f),
                               rtol=1e-13)


def test_x_squared_on_flat_equilateral_patch():
    # Δx² = 2 on a plane; an interior vertex of an equilateral patch: the cotangent forms give 2 exactly
    # (pinkall: the integral 2·A_bary = √3 h²; desbrun1: normalized to a weighted mean difference = h²/2),
    # Mayer with the 1-ring area gives 2/√3 (its weights are all 1, the 1-ring area 3√3/2 h²).
    h = 0.1
    ring = [(h * np.cos(t), h * np.sin(t), 0.0) for t in np.arange(6) * np.pi / 3]
    mesh = TriMesh([(0.0, 0, 0), *ring], [(0, 1 + k, 1 + (k + 1) % 6) for k in range(6)])
    f = mesh.vertices[:, 0] ** 2
    got = {m: laplacian(mesh, m).apply(f)[0] for m in SHARPENING_METHODS}
    assert got["meyer"] == pytest.approx(2.0, rel=1e-12)
    assert got["desbrun2"] == pytest.approx(2.0, rel=1e-12)
    assert got["pinkall"] == pytest.approx(np.sqrt(3) * h * h, rel=1e-12)
    assert got["desbrun1"] == pytest.approx(h * h / 2, rel=1e-12)
    assert got["mayer"] == pytest.approx(2 / np.sqrt(3), rel=1e-12)


def test_options_and_errors(tetrahedron):
    with pytest.raises(errors.OptionError, match="'signed', 'absolute'"):
        laplacian(tetrahedron, "desbrun2", differences="printed")
    with pytest.raises(errors.OptionError, match="does not take option"):
        laplacian(tetrahedron, "mayer", differences="absolute")
    with pytest.raises(errors.ArrayShapeError):
        laplacian(tetrahedron, "mayer").apply(np.ones(5))
    # a vertex in no face: no 1-ring area
    lonely = TriMesh(np.vstack([tetrahedron.vertices, [[5.0, 5, 5]]]), tetrahedron.faces)
    for method in ("meyer", "mayer", "desbrun1", "desbrun2"):
        with pytest.raises(errors.MeshError) as info:
            laplacian(lonely, method)
        assert 4 in np.asarray(info.value.vertices)
    # a zero-length edge: Mayer divides by it
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0]])
    with pytest.raises(errors.MeshError):
        laplacian(TriMesh(V, [[0, 1, 2], [1, 3, 2]]), "mayer", degenerate="clamp")


def test_registered_with_references():
    infos = {i.method: i for i in spmorph.operators.operators()}
    for method in SHARPENING_METHODS:
        assert "Afrose & Shen 2016" in infos[method].reference
    assert infos["desbrun2"].option("differences").choices == ("signed", "absolute")


#: The equation of Afrose & Shen (2016) each method is printed in, and the sign of its differences:
#: Eq. 6 (with Pinkall's weights, Eq. 7, and Meyer's, Eq. 10) is (1/d_i) Σ w_ij [f(v_i) − f(v_j)]; Mayer's
#: Eq. 13 and Desbrun's Eqs. 14–15 are Σ w (f(v_j) − f(v_i)).
PAPER_EQUATION = {
    "pinkall": ("6, 7", -1),
    "meyer": ("6, 10", -1),
    "mayer": ("13", +1),
    "desbrun1": ("14", +1),
    "desbrun2": ("15", +1),
}


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_the_papers_sharpening_constant_per_equation(irregular, method):
    """``g = f + c ∇²f`` with the paper's own ∇² of each equation.

    spmorph's ``c ← c − s κ Δc`` is it with ``c = +s κ`` for Eq. 6
    (``f_i − f_j``) and ``c = −s κ`` for Eqs. 13–15 (``f_j − f_i``).
    """
    from spmorph.applications.sharpening import sharpen_colors, strength_scale

    _, sign = PAPER_EQUATION[method]
    mesh = irregular[1]
    f = 0.4 + 0.2 * np.random.default_rng(9).random(mesh.n_vertices)
    paper_laplacian = sign * reference(mesh, method, f)  # the formula exactly as the equation is printed
    s = 0.05
    c = -sign * s * strength_scale(mesh, method)
    got = sharpen_colors(mesh, np.repeat(f[:, None], 3, axis=1), method, strength=s, clamp=False)[:, 0]
    np.testing.assert_allclose(got, f + c * paper_laplacian, rtol=0, atol=1e-13)
    assert (c > 0) == (sign < 0)  # Eq. 6 sharpens with a positive constant, Eqs. 13-15 with a negative one

"""spmorph.sharpen: undoes a blur on sharp colourings, leaves geometry and constant colours alone."""

from __future__ import annotations

import numpy as np
import pytest

import spmorph
from spmorph import errors, shapes
from spmorph.applications.sharpening import (
    blur_colors,
    border_edges,
    color_rmse,
    edge_contrast,
    linear_to_srgb,
    psnr,
    sharpen_colors,
    sharpen_image,
    srgb_to_linear,
    strength_scale,
)
from spmorph.geometry import TriMesh
from spmorph.operators import laplacian
from spmorph.operators.sharpening import SHARPENING_METHODS
from spmorph.studies.sharpening import checkered_cube

STRENGTHS = tuple(np.geomspace(0.005, 10.0, 12))


def _best_rmse(mesh):
    """Blur the sharp colours once by neighbour averaging; the RMSE before and each method's best after."""
    original = np.asarray(mesh.colors)
    blurred = blur_colors(mesh, original)
    blurred_mesh = mesh.replace(colors=blurred)
    best = {}
    for method in SHARPENING_METHODS:
        op = laplacian(blurred_mesh, method)
        best[method] = min(
            color_rmse(sharpen_colors(blurred_mesh, None, method, strength=s, operator=op), original)
            for s in STRENGTHS)
    return color_rmse(blurred, original), best


def test_each_method_undoes_part_of_the_blur_on_the_checkered_cube():
    before, best = _best_rmse(checkered_cube(16, 4))
    assert before > 0.1  # the blur is real (one-vertex-wide borders on a 16-cell side)
    for method, after in best.items():
        assert after < 0.97 * before, (method, after, before)


def test_each_method_undoes_part_of_the_blur_on_spot(shared_data):
    before, best = _best_rmse(spmorph.read(shared_data / "spot_vertex_colors.ply"))
    for method, after in best.items():
        assert after < before, (method, after, before)


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_geometry_bit_identical_and_strength_zero_is_the_identity(method):
    mesh = checkered_cube(6, 2)
    mesh = mesh.replace(uvs=mesh.vertices[:, :2].copy())
    out = spmorph.sharpen(mesh, method, strength=0.7)
    assert out.vertices is mesh.vertices and out.faces is mesh.faces and out.uvs is mesh.uvs
    assert not np.array_equal(out.colors, mesh.colors)
    same = spmorph.sharpen(mesh, method, strength=0.0)
    assert np.array_equal(same.colors, mesh.colors) and same.vertices is mesh.vertices
    assert np.array_equal(spmorph.sharpen(mesh, method, strength=0.7, iterations=0).colors, mesh.colors)
    # the input is untouched and the output is a valid, frozen mesh
    assert mesh.colors.flags.writeable is False and out.colors.flags.writeable is False
    TriMesh(out.vertices, out.faces, colors=out.colors)


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_constant_colours_are_unchanged(method):
    # an irregular closed surface.  L·1 = 0 up to rounding (a few ulps of the largest weight), hence the
    # tolerance; each further iteration amplifies that rounding as it would any high frequency (by up to
    # 1 + s·κ·λ_max), so one strong step is tested, and three in 8-bit colour, where it must be exact
    mesh = shapes.harmonic_sphere({(2, 1): 0.15, (3, -2): 0.1}, level=2)
    c = np.tile([0.2, 0.6, 0.9], (mesh.n_vertices, 1))
    out = spmorph.sharpen(mesh.replace(colors=c), method, strength=5.0)
    np.testing.assert_allclose(out.colors, c, rtol=0, atol=1e-14)
    for space in ("srgb", "linear"):
        u8 = sharpen_colors(mesh, np.full((mesh.n_vertices, 4), 77, dtype=np.uint8), method, strength=5.0,
                            iterations=3, space=space)
        assert u8.dtype == np.uint8 and np.all(u8 == 77)


def _kappa(mesh, method):
    """1 / trace(-Δ) * n from the dense matrix of Δ, built column by column from apply (independent code)."""
    op = laplacian(mesh, method)
    minus_delta = -op.apply(np.eye(mesh.n_vertices))
    return mesh.n_vertices / np.trace(minus_delta)


def test_update_is_c_minus_s_kappa_delta_c():
    # one step, no clamping needed: c_out = c - s κ Δc exactly, κ = n / trace(-Δ) (the mean eigenvalue of -Δ
    # is 1/κ)
    mesh = shapes.icosphere(3)
    c = 0.5 + 0.1 * mesh.vertices
    for method in ("meyer", "pinkall", "mayer"):
        op = laplacian(mesh, method)
        kappa = _kappa(mesh, method)
        assert strength_scale(mesh, method) == pytest.approx(kappa, rel=1e-12)
        got = sharpen_colors(mesh, c, method, strength=0.3)
        np.testing.assert_allclose(got, c - 0.3 * kappa * op.apply(c), rtol=0, atol=1e-15)
        raw = sharpen_colors(mesh, c, method, strength=1e-4, normalize=False)
        np.testing.assert_allclose(raw, c - 1e-4 * op.apply(c), rtol=0, atol=1e-15)
    # desbrun1's weights are normalized (each row of -Δ has diagonal 1), so κ = 1: plain unsharp masking
    assert strength_scale(mesh, "desbrun1") == pytest.approx(1.0, rel=1e-13)
    # the printed absolute form of desbrun2 takes the κ of its signed form
    assert strength_scale(mesh, "desbrun2", differences="absolute") == pytest.approx(
        _kappa(mesh, "desbrun2"), rel=1e-12)
    # a peak goes up: Δ is negative at a maximum, so c - sΔc sharpens
    peak = np.where(np.arange(mesh.n_vertices) == 0, 0.6, 0.5)[:, None].repeat(3, 1)
    assert sharpen_colors(mesh, peak, "meyer", strength=0.1)[0, 0] > 0.6


def test_one_unit_of_strength_is_the_same_change_for_every_method():
    # κ(-Δ) has mean eigenvalue 1 for every method (its trace is n), so on white noise one unit of strength
    # changes colours by the same expected amount: E[fᵀ κ(-Δ) f] / E[fᵀ f] = trace(κ(-Δ)) / n = 1
    mesh = shapes.random_sphere(200, rng=2)  # irregular: vertex areas vary by a factor of 30
    for method in SHARPENING_METHODS:
        assert _kappa(mesh, method) * np.trace(-laplacian(mesh, method).apply(np.eye(mesh.n_vertices))) \
            == pytest.approx(mesh.n_vertices, rel=1e-12)
    # and the measured colour change per unit strength agrees across methods within 6 % on the checkered cube
    # (a near-uniform mesh, where the methods differ only by their normalization)
    cube = checkered_cube(12, 3)
    c = np.random.default_rng(0).random((cube.n_vertices, 3))
    change = [np.sqrt(np.mean((sharpen_colors(cube, c, m, strength=0.01, clamp=False) - c) ** 2))
              for m in SHARPENING_METHODS]
    assert max(change) < 1.1 * min(change), change


def test_strength_means_comparable_change_on_the_ogre(shared_data):
    # the README's old example (meyer, strength 0.5 in units of the mean vertex area) changed colours 27 times
    # more than desbrun1 at the same strength (measured, RMS over channels); with κ the five methods agree
    # within a factor 2.1 (measured 2.04: meyer and desbrun2 still amplify most at the smallest vertices)
    ogre = spmorph.read(shared_data / "ogre_rest_vertex_colors.ply")
    c = np.asarray(ogre.colors)[:, :3]
    change = {m: np.sqrt(np.mean((sharpen_colors(ogre, c, m, strength=0.01, clamp=False) - c) ** 2))
              for m in SHARPENING_METHODS}
    assert max(change.values()) < 2.1 * min(change.values()), change
    # the README example, desbrun1 at strength 1, clips (to 0 or 1) under 0.2 % of the channel values
    raw = sharpen_colors(ogre, c, "desbrun1", strength=1.0, clamp=False)
    assert np.mean((raw < 0) | (raw > 1)) < 0.002


def test_strength_is_scale_invariant():
    mesh = checkered_cube(8, 2)
    big = mesh.transformed(scale=7.0)
    for method in SHARPENING_METHODS:
        a = spmorph.sharpen(mesh, method, strength=0.4).colors
        b = spmorph.sharpen(big, method, strength=0.4).colors
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)


def test_clamping_alpha_uint8_and_linear_space():
    mesh = checkered_cube(6, 2)
    rgba = np.concatenate([np.asarray(mesh.colors), np.full((mesh.n_vertices, 1), 0.25)], axis=1)
    m4 = mesh.replace(colors=rgba)
    out = spmorph.sharpen(m4, "desbrun1", strength=3.0)
    assert out.colors.min() >= 0 and out.colors.max() <= 1
    np.testing.assert_array_equal(out.colors[:, 3], 0.25)  # alpha passes through
    with pytest.raises(errors.OptionError, match="outside"):
        spmorph.sharpen(m4, "desbrun1", strength=3.0, clamp=False)
    unclamped = sharpen_colors(m4, None, "desbrun1", strength=3.0, clamp=False)
    assert unclamped.min() < 0 or unclamped.max() > 1
    u8 = sharpen_colors(mesh, np.rint(np.asarray(mesh.colors) * 255).astype(np.uint8), "meyer", strength=0.5)
    fl = sharpen_colors(mesh, np.asarray(mesh.colors), "meyer", strength=0.5)
    assert u8.dtype == np.uint8 and np.array_equal(u8, np.rint(fl * 255).astype(np.uint8))
    x = np.linspace(0, 1, 101)
    np.testing.assert_allclose(linear_to_srgb(srgb_to_linear(x)), x, atol=1e-12)
    # not at the ends of the range, where clamping would hide it
    soft = mesh.replace(colors=blur_colors(mesh))
    lin = spmorph.sharpen(soft, "meyer", strength=0.5, space="linear").colors
    assert np.abs(lin - spmorph.sharpen(soft, "meyer", strength=0.5).colors).max() > 0.01


def test_printed_absolute_form_is_an_option():
    mesh = checkered_cube(8, 2)
    blurred = mesh.replace(colors=blur_colors(mesh))
    out = spmorph.sharpen(blurred, "desbrun2", strength=0.5, differences="absolute")
    # non-negative Δ: c - sΔc can only lower each channel
    assert np.all(out.colors <= blurred.colors + 1e-15)


def test_errors_name_the_problem(tetrahedron):
    with pytest.raises(errors.MeshError, match="no per-vertex colours"):
        spmorph.sharpen(tetrahedron, "meyer")
    coloured = tetrahedron.replace(colors=np.full((4, 3), 0.5))
    with pytest.raises(errors.OptionError, match="'pinkall', 'meyer'"):
        spmorph.sharpen(coloured, "cotan")
    with pytest.raises(errors.OptionError, match="'srgb', 'linear'"):
        spmorph.sharpen(coloured, "meyer", space="rgb")
    with pytest.raises(errors.OptionError, match="does not take option"):
        spmorph.sharpen(coloured, "meyer", differences="absolute")
    with pytest.raises(errors.OptionError, match="iterations"):
        spmorph.sharpen(coloured, "meyer", iterations=-1)
    with pytest.raises(errors.ArrayShapeError):
        sharpen_colors(coloured, np.full((4, 3), 1.5), "meyer")


def test_measures():
    mesh = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    a = np.array([[1.0, 0, 0], [1, 0, 0], [0, 0, 1]])
    assert border_edges(mesh, a).tolist() == [1, 2]  # edges (0, 2) and (1, 2)
    assert edge_contrast(mesh, a, [1, 2]) == pytest.approx(np.sqrt(2))
    assert psnr(a, a) == float("inf") and psnr(a, a * 0.9) == pytest.approx(-20 * np.log10(0.1 / np.sqrt(3)))
    # averaging keeps the mean colour of a closed regular mesh and stays in range
    ico = shapes.icosphere(2)
    c = np.random.default_rng(0).random((ico.n_vertices, 3))
    b = blur_colors(ico, c, iterations=3)
    assert b.min() >= c.min() and b.max() <= c.max() and b.std() < c.std()


def test_ply_round_trip_keeps_8_bit_colours(tmp_path):
    mesh = checkered_cube(6, 2)
    out = spmorph.sharpen(mesh.replace(colors=blur_colors(mesh)), "pinkall", strength=0.5)
    spmorph.write(tmp_path / "s.ply", out)
    again = spmorph.read(tmp_path / "s.ply")
    np.testing.assert_array_equal(again.colors, np.rint(out.colors * 255) / 255)
    np.testing.assert_array_equal(again.vertices, mesh.vertices)


# -- images seen as grid meshes -------------------------------------------------------------------


def _step(height: int = 12, width: int = 16) -> np.ndarray:
    """A vertical step edge: 0.25 left of the middle column, 0.75 right of it (grey)."""
    return np.where(np.arange(width) < width // 2, 0.25, 0.75)[None, :].repeat(height, axis=0)


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_a_constant_image_is_unchanged(method):
    flat = np.full((9, 11, 3), 0.4)
    np.testing.assert_allclose(sharpen_image(flat, method, strength=2.0), flat, atol=1e-12)
    grey = np.full((5, 6), 77, dtype=np.uint8)  # uint8 stays uint8, grey stays grey
    out = sharpen_image(grey, method, strength=2.0)
    assert out.dtype == np.uint8 and out.shape == grey.shape and (out == 77).all()


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_a_step_edge_gains_contrast(method):
    """Across the edge the dark side gets darker and the bright side brighter; far from it nothing moves."""
    step = _step()
    out = sharpen_image(step, method, strength=0.5)
    left, right = out[:, 7], out[:, 8]
    assert (left < 0.25).all() and (right > 0.75).all()
    assert (right - left).min() > 0.5  # the jump of the original
    np.testing.assert_allclose(out[:, :5], 0.25, atol=1e-12)  # three columns from the edge: unchanged
    np.testing.assert_allclose(out[:, 11:], 0.75, atol=1e-12)


@pytest.mark.parametrize("method", SHARPENING_METHODS)
def test_the_change_has_the_direction_of_pillows_unsharp_mask(method):
    """Pillow's ImageFilter.UnsharpMask (radius 1, threshold 0) is the reference.

    At every pixel where both change by more than one 8-bit level, the mesh operator changes it the same way
    (a step and a bright square).
    """
    from PIL import Image, ImageFilter

    image = np.full((24, 24), 0.3)
    image[:, 12:] = 0.6
    image[5:10, 4:9] = 0.9
    out = sharpen_image(image, method, strength=1.0)
    im = Image.fromarray(np.rint(image * 255).astype(np.uint8))
    usm = np.asarray(im.filter(ImageFilter.UnsharpMask(radius=1, percent=100, threshold=0)),
                     dtype=float) / 255
    a, b = out - image, usm - image
    both = (np.abs(a) > 1 / 255) & (np.abs(b) > 1 / 255)
    assert both.sum() > 40  # the edges of both shapes
    assert (np.sign(a[both]) == np.sign(b[both])).all()


def test_on_a_grid_pinkall_is_the_image_laplacian_of_the_paper():
    """Afrose & Shen, Eq. 3 with the mask of Fig. 1(a): g = f − ∇²f.

    The grid's right triangles give the diagonal edges cotangent weight 0 and the others 1, so Pinkall with
    c = −1 is that mask at interior pixels.
    """
    from scipy.ndimage import convolve

    rng = np.random.default_rng(0)
    image = rng.random((10, 13, 3))
    out = sharpen_image(image, "pinkall", strength=1.0, normalize=False, clamp=False)
    mask = np.array([[0, 1, 0], [1, -4, 1], [0, 1, 0]], dtype=float)
    want = image - np.stack([convolve(image[:, :, c], mask) for c in range(3)], axis=2)
    np.testing.assert_allclose(out[1:-1, 1:-1], want[1:-1, 1:-1], atol=1e-12)


def test_image_mesh_layout_and_errors():
    from spmorph.applications.sharpening import image_mesh

    image = np.zeros((3, 4, 3))
    image[0, 1] = (1.0, 0.5, 0.25)  # row 0 is the top of the image
    mesh = image_mesh(image)
    assert mesh.n_vertices == 12 and mesh.n_faces == 2 * 2 * 3 and mesh.area == pytest.approx(6.0)
    top_row = mesh.vertices[:, 1] == 2.0
    hit = np.flatnonzero(top_row & (mesh.vertices[:, 0] == 1.0))
    assert hit.size == 1 and mesh.colors[hit[0]].tolist() == [1.0, 0.5, 0.25]
    with pytest.raises(errors.ArrayShapeError, match="2 x 2"):
        image_mesh(np.zeros((1, 5)))
    with pytest.raises(errors.ArrayShapeError, match="shape"):
        image_mesh(np.zeros((4, 4, 2)))
    with pytest.raises(errors.ArrayShapeError, match=r"\[0, 1\]"):
        image_mesh(np.full((3, 3), 2.0))


def test_meyer_with_the_printed_voronoi_area():
    """area="voronoi" is Afrose & Shen's Eq. 9.

    Without obtuse triangles it is the mixed area, and where obtuse triangles leave a vertex no positive
    circumcentric area it is refused with a one-line error.
    """
    cube = checkered_cube(6, 2)  # right triangles only: no obtuse angle
    a = laplacian(cube, "meyer", area="voronoi").mass.diagonal()
    np.testing.assert_allclose(a, laplacian(cube, "meyer").mass.diagonal(), rtol=1e-12)
    # a fan of very obtuse triangles round a vertex: its circumcentric area is negative
    angles = np.linspace(0, 2 * np.pi, 7)[:-1]
    ring = np.c_[np.cos(angles), np.sin(angles), np.zeros(6)]
    V = np.vstack([[0, 0, 0.0], ring, 3 * ring])
    F = [[0, 1 + i, 1 + (i + 1) % 6] for i in range(6)] + \
        [[1 + i, 7 + i, 1 + (i + 1) % 6] for i in range(6)] + \
        [[1 + (i + 1) % 6, 7 + i, 7 + (i + 1) % 6] for i in range(6)]
    flat = TriMesh(V, np.asarray(F))
    lengths = flat.edge_lengths  # triangles (ring_i, outer_i, ring_i+1) are obtuse at the ring vertices
    assert np.isfinite(lengths).all()
    try:
        mass = laplacian(flat, "meyer", area="voronoi").mass.diagonal()
    except errors.MeshError as exc:
        assert "voronoi area" in str(exc) and "\n" not in str(exc)
    else:
        assert not np.allclose(mass, laplacian(flat, "meyer").mass.diagonal())

"""Off-screen renders: the pixels show what was asked for."""

from __future__ import annotations

import numpy as np
import pytest

from spmorph import errors, shapes
from spmorph.geometry import TriMesh

pytest.importorskip("pyvista", reason="the viz extra (pyvista) is not installed")
from spmorph.viz.render import display_transform, grid, render  # noqa: E402

SIZE = (240, 200)


@pytest.fixture(scope="module")
def sphere():
    return shapes.icosphere(4)


def _sphere_pixels(image):
    """Mask of pixels that are not the white background."""
    return np.any(image < 245, axis=2)


def test_png_has_the_asked_size(sphere, tmp_path):
    from PIL import Image

    path = tmp_path / "x.png"
    image = render(sphere, sphere.vertices[:, 0], path=path, size=SIZE, camera="front")
    assert image.shape == (SIZE[1], SIZE[0], 3) and image.dtype == np.uint8
    with Image.open(path) as png:
        assert png.size == SIZE and png.format == "PNG"


def test_positive_hemisphere_gets_the_positive_colour(sphere):
    # front camera looks down -z with +y up, so +x is on the right of the image
    image = render(sphere, sphere.vertices[:, 0], size=SIZE, camera="front", colorbar=False).astype(int)
    cols = np.flatnonzero(_sphere_pixels(image).any(axis=0))
    left, right = cols.min(), cols.max()
    rows = slice(SIZE[1] // 3, 2 * SIZE[1] // 3)
    q = (right - left) // 4
    left_band = image[rows, left + q // 2 : left + q].reshape(-1, 3)
    right_band = image[rows, right - q : right - q // 2].reshape(-1, 3)
    # RdBu_r: positive is red, negative blue
    assert np.mean(right_band[:, 0] - right_band[:, 2]) > 60
    assert np.mean(left_band[:, 2] - left_band[:, 0]) > 60


def test_camera_presets_see_opposite_sides(sphere):
    z = sphere.vertices[:, 2]
    front = render(sphere, z, size=SIZE, camera="front", colorbar=False, clim=(-1, 1)).astype(int)
    back = render(sphere, z, size=SIZE, camera="back", colorbar=False, clim=(-1, 1)).astype(int)
    mask = _sphere_pixels(front) & _sphere_pixels(back)
    assert np.mean(front[mask, 0] - front[mask, 2]) > 40  # z > 0 faces the front camera: red
    assert np.mean(back[mask, 2] - back[mask, 0]) > 40  # z < 0 faces the back camera: blue


def test_nodal_curve_is_drawn_where_the_sign_changes(sphere):
    x = sphere.vertices[:, 0]
    plain = render(sphere, x, size=SIZE, camera="front", colorbar=False)
    with_curve = render(sphere, x, size=SIZE, camera="front", colorbar=False, nodal=True)
    dark = np.all(with_curve < 60, axis=2) & ~np.all(plain < 60, axis=2)
    cols = np.flatnonzero(dark.any(axis=0))
    # the zero level of x is the great circle x = 0: a vertical curve through the image centre
    assert dark.sum() > 0.5 * SIZE[1] * 0.5
    assert abs(np.median(np.flatnonzero(dark)[:] % SIZE[0]) - SIZE[0] / 2) < 0.05 * SIZE[0]
    assert cols.size < 0.1 * SIZE[0]


def test_quarter_root_shows_symmetric_and_antisymmetric_alike(sphere):
    x = sphere.vertices[:, 0]
    a = render(sphere, x, size=SIZE, camera="front", display="quarter-root", colorbar=False)
    b = render(sphere, -x, size=SIZE, camera="front", display="quarter-root", colorbar=False)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(display_transform(np.array([-1.0, 0.0625]), "quarter-root"), [1.0, 0.5])


def test_vertex_colours_are_drawn(sphere):
    red = np.tile([0.9, 0.1, 0.1], (sphere.n_vertices, 1))
    image = render(TriMesh(sphere.vertices, sphere.faces, colors=red), size=SIZE, camera="front").astype(int)
    mask = _sphere_pixels(image)
    assert np.mean(image[mask, 0] - image[mask, 1]) > 60


def test_grid_tiles_cells_with_titles(sphere):
    fields = [[sphere.vertices[:, 0], sphere.vertices[:, 1], None], [sphere.vertices[:, 2], None, None]]
    image = grid([sphere, sphere], fields, row_titles=["a", "b"], col_titles=["1", "2", "3"], cell_size=(80, 80))
    assert image.shape[0] > 2 * 80 and image.shape[1] > 3 * 80
    # blank cells stay white, drawn cells do not
    assert np.all(image[-80:, -80:] == 255) and not np.all(image[-80:, -3 * 80 : -2 * 80] == 255)


def test_bad_inputs_are_clear_errors(sphere):
    with pytest.raises(errors.ArrayShapeError, match=r"\(2562,\)"):
        render(sphere, np.ones(5))
    with pytest.raises(errors.ArrayShapeError, match="NaN"):
        render(sphere, np.full(sphere.n_vertices, np.nan))
    with pytest.raises(errors.OptionError, match="'front'"):
        render(sphere, camera="side")
    with pytest.raises(errors.OptionError, match="'quarter-root'"):
        render(sphere, sphere.vertices[:, 0], display="log")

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
    image = grid(
        [sphere, sphere],
        fields,
        row_titles=["a", "b"],
        col_titles=["1", "2", "3"],
        cell_size=(80, 80),
        colorbar="none",
    )
    assert image.shape[0] > 2 * 80 and image.shape[1] > 3 * 80
    # blank cells stay white, drawn cells do not, and each cell shows its own field
    assert np.all(image[-80:, -80:] == 255) and not np.all(image[-80:, -3 * 80 : -2 * 80] == 255)
    top = image.shape[0] - 2 * 80
    first, second = image[top : top + 80, -3 * 80 : -2 * 80], image[top : top + 80, -2 * 80 : -80]
    assert np.mean(np.any(first != second, axis=2)) > 0.2


def test_bad_inputs_are_clear_errors(sphere):
    with pytest.raises(errors.ArrayShapeError, match=r"\(2562,\)"):
        render(sphere, np.ones(5))
    with pytest.raises(errors.ArrayShapeError, match="NaN"):
        render(sphere, np.full(sphere.n_vertices, np.nan))
    with pytest.raises(errors.OptionError, match="'front'"):
        render(sphere, camera="side")
    with pytest.raises(errors.OptionError, match="'quarter-root'"):
        render(sphere, sphere.vertices[:, 0], display="log")
    with pytest.raises(errors.OptionError, match="direction must be a non-zero 3-vector"):
        render(sphere, camera={"direction": (0, 0, 0)})
    x = sphere.vertices[:, 0]
    with pytest.raises(errors.ArrayShapeError, match="2 labels for 1 colour bars"):
        grid(sphere, [[x, x]], colorbar_label=["a", "b"], cell_size=(40, 40))
    with pytest.raises(errors.ArrayShapeError, match="3 labels for 2 colour bars"):
        grid(sphere, [[x, x]], colorbar="columns", colorbar_label=["a", "b", "c"], cell_size=(40, 40))
    with pytest.raises(errors.OptionError, match="unknown render options"):
        grid(sphere, [[x]], cell_size=(40, 40), colourmap="viridis")
    with pytest.raises(errors.ArrayShapeError, match="row_options has 2 entries for 1"):
        grid(sphere, [[x]], cell_size=(40, 40), row_options=[{}, {}])



# -- colour bars, labels in a font with Greek letters ------------------------------------------------


def _strip_columns(image):
    """Columns that hold a vertical colour strip of RdBu_r: red at the top, blue at the bottom, varying."""
    img = image.astype(int)
    h = img.shape[0]
    top, bottom = img[int(0.15 * h) : int(0.25 * h)], img[int(0.75 * h) : int(0.85 * h)]
    red = (top[:, :, 0] - top[:, :, 2]).min(axis=0) > 60
    blue = (bottom[:, :, 2] - bottom[:, :, 0]).min(axis=0) > 60
    return np.flatnonzero(red & blue)


def test_render_draws_a_labelled_colour_bar(sphere):
    x = sphere.vertices[:, 0]
    bare = render(sphere, x, size=(400, 300), camera="front", colorbar=False)
    with_bar = render(sphere, x, size=(400, 300), camera="front", colorbar_label="height (m)")
    other_label = render(sphere, x, size=(400, 300), camera="front", colorbar_label="a different label")
    assert with_bar.shape == bare.shape == (300, 400, 3)
    # the strip of the diverging map lies right of the view, and the bare render has none
    strip = _strip_columns(with_bar)
    assert strip.size >= 6 and strip.min() > 0.6 * 400, strip
    assert _strip_columns(bare).size == 0
    # the label is drawn right of the strip and its tick values: changing it changes only that region
    changed = np.flatnonzero(np.any(with_bar != other_label, axis=(0, 2)))
    assert changed.size and changed.min() > strip.max()
    dark = np.all(with_bar[:, strip.max() + 1 :] < 80, axis=2)
    assert dark.sum() > 50  # tick labels and the label are ink on white


def test_the_colour_bar_shows_the_field_range(sphere):
    from spmorph.viz._canvas import colorbar_ticks

    ticks = colorbar_ticks(-0.0731, 0.0731)
    values = [v for v, _ in ticks]
    assert min(values) >= -0.0731 and max(values) <= 0.0731 and 0.0 in values
    assert len({t for _, t in ticks}) == len(ticks) >= 3  # distinct labels
    assert dict(ticks)[0.0] == "0"


def test_greek_letters_are_drawn_not_left_blank(sphere):
    x = sphere.vertices[:, 0]

    def label_band(text):
        image = grid(sphere, [[x]], cell_titles=[[text]], cell_size=(160, 160), colorbar="none")
        return image[: image.shape[0] - 160].astype(int)  # the band above the cell

    # a private-use code point: no glyph
    blank, lam, box = (
        label_band(" "),
        label_band("λ"),
        label_band("\ue000"),
    )
    assert lam.shape == blank.shape
    ink = np.all(lam < 128, axis=2)
    assert ink.sum() > 15  # the letter is drawn ...
    assert np.any(lam != box)  # ... as itself, not as the box of a missing glyph
    assert not np.any(np.all(blank < 128, axis=2))
    # the same for a title over a single render (the renderer's own font has no λ)
    plain = render(sphere, x, size=(300, 300), camera="front", colorbar=False, title="φ₃, λ₃ = 2")
    spaces = render(sphere, x, size=(300, 300), camera="front", colorbar=False, title="φ₃,    = 2")
    assert np.any(plain[:40] != spaces[:40])


def test_grid_shares_one_labelled_colour_bar_and_wraps_its_title(sphere):
    x, y = sphere.vertices[:, 0], sphere.vertices[:, 1]
    image = grid(sphere, [[x, y], [y, x]], cell_size=(120, 120), colorbar_label="coordinate",
                 title="a title " * 12, caption="a caption " * 20)
    wide = grid(sphere, [[x, y], [y, x]], cell_size=(120, 120), colorbar_label="coordinate")
    assert wide.shape[0] == 2 * 120 and wide.shape[1] > 2 * 120  # the bar sits right of the cells ...
    assert _strip_columns(wide[:, 2 * 120 :]).size  # ... as one strip of the shared scale
    # title and caption wrapped
    assert image.shape[1] == wide.shape[1] and image.shape[0] > wide.shape[0] + 60


def test_grid_bars_per_row_and_column(sphere):
    x = sphere.vertices[:, 0]
    rows = grid(sphere, [[x, x], [10 * x, 10 * x]], cell_size=(100, 100), colorbar="rows",
                colorbar_label=["small", "large"])
    cols = grid(sphere, [[x, 10 * x], [x, 10 * x]], cell_size=(100, 100), colorbar="columns",
                colorbar_label=["small", "large"])
    assert rows.shape[1] > 200 and rows.shape[0] == 200  # bars beside the rows
    assert cols.shape[1] == 200 and cols.shape[0] > 200  # bars under the columns


def test_normalized_cells_use_the_whole_colour_range(sphere):
    x = sphere.vertices[:, 0]
    image = grid(sphere, [[x, 0.01 * x]], cell_size=(120, 120), normalize=True, colorbar="none",
                 camera="front").astype(int)
    left, right = image[:, :120], image[:, 120:240]
    # each cell scaled to its own largest |value|: the same picture (but for a few anti-aliased edge pixels)
    assert np.mean(np.any(left != right, axis=2)) < 0.01


# -- the camera ---------------------------------------------------------------------------------------


def _view(mesh, camera="auto"):
    import sys

    render_module = sys.modules["spmorph.viz.render"]
    pos, focal, up = render_module._camera(mesh, camera)
    return (pos - focal) / np.linalg.norm(pos - focal), up / np.linalg.norm(up)


def _cap(direction):
    """The part of the unit sphere within 60° of ``direction``: an open surface that bulges towards it."""
    s = shapes.icosphere(3)
    keep = s.vertices @ np.asarray(direction, float) > 0.5
    faces = s.faces[keep[s.faces].all(axis=1)]
    used = np.unique(faces)
    remap = -np.ones(s.n_vertices, int)
    remap[used] = np.arange(used.size)
    return TriMesh(s.vertices[used], remap[faces])


@pytest.mark.parametrize("direction", [(0, 0, 1), (-1, 0, 0), (0.0, 0.6, 0.8)])
def test_open_meshes_are_seen_from_the_side_they_bulge_towards(direction):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    view, up = _view(_cap(d))
    horizontal = d - d[1] * np.array([0, 1, 0])
    # level, facing the bulge
    np.testing.assert_allclose(view, horizontal / np.linalg.norm(horizontal), atol=0.02)
    np.testing.assert_allclose(up, [0, 1, 0], atol=1e-9)  # upright


def test_closed_meshes_get_a_three_quarter_view(sphere):
    view, up = _view(sphere)
    elevation = np.degrees(np.arcsin(view[1]))
    azimuth = np.degrees(np.arctan2(view[0], view[2]))
    assert abs(elevation - 20) < 1 and abs(azimuth - 35) < 1  # a sphere has no front: +z, turned and raised
    upright = np.array([0, 1, 0]) - view[1] * view
    np.testing.assert_allclose(up, upright / np.linalg.norm(upright), atol=1e-9)  # +y, tilted with the view
    # a figure is looked at from the side of its highest part (its head)
    body = shapes.ellipsoid(1.0, 0.4, 0.4)
    V = body.vertices.copy()
    V[:, 1] += 0.8 * np.clip(-V[:, 0], 0, None) ** 2  # the -x end is raised: a head
    view, _ = _view(TriMesh(V, body.faces))
    assert view[0] < -0.5


def test_the_face_scans_are_seen_from_the_front(shared_data):
    from spmorph import io

    for name in ("ict_face_generic_neutral_mesh.ply", "mediapipe_canonical_face_model.obj"):
        mesh = io.read(shared_data / name)
        view, up = _view(mesh)
        nose = mesh.vertices[np.argmax(mesh.vertices[:, 2])]  # the scans look along +z with +y up
        assert view[2] > 0.95, (name, view)
        assert (nose - mesh.vertices.mean(axis=0)) @ view > 0
        np.testing.assert_allclose(up, [0, 1, 0], atol=1e-9)


def test_an_explicit_direction_frames_the_mesh(sphere):
    image = render(sphere, size=(200, 200), camera={"direction": (1, 0, 0), "view_up": (0, 0, 1)})
    rows = np.flatnonzero(_sphere_pixels(image).any(axis=1))
    assert rows.min() < 0.15 * 200 and rows.max() > 0.85 * 200  # as large as fits, with a margin


def test_nodal_curves_are_unbroken(sphere):
    from scipy import ndimage

    x = sphere.vertices[:, 0]  # zero at the vertices of a great circle: the curve runs along edges
    plain = render(sphere, x, size=(240, 240), colorbar=False)
    curve = render(sphere, x, size=(240, 240), colorbar=False, nodal=True)
    dark = np.all(curve < 60, axis=2) & ~np.all(plain < 60, axis=2)
    labels, count = ndimage.label(dark, structure=np.ones((3, 3)))
    sizes = np.bincount(labels.ravel())[1:]
    assert count >= 1 and sizes.max() > 0.97 * dark.sum(), (count, sorted(sizes)[-5:])  # one piece, no gaps


@pytest.mark.parametrize("display", ["linear", "quarter-root"])
def test_every_cell_of_a_grid_is_the_picture_of_its_own_field(sphere, display):
    # a grid keeps one surface and changes only its values from cell to cell: each cell must still be
    # exactly what a grid of that field alone draws, nodal curves and all
    x, y, z = sphere.vertices.T
    options = {
        "cell_size": (100, 100),
        "colorbar": "none",
        "camera": "front",
        "nodal": True,
        "clim": (-1.0, 1.0),
        "display": display,
    }
    together = grid(sphere, [[x, y, z]], **options)
    for c, f in enumerate((x, y, z)):
        alone = grid(sphere, [[f]], **options)
        np.testing.assert_array_equal(together[:, 100 * c : 100 * (c + 1)], alone)


def test_every_cell_of_a_grid_shows_its_own_colours(sphere):
    V = sphere.vertices
    colours = [(V + 1) / 2, (1 - V) / 2, np.tile([0.9, 0.2, 0.1], (len(V), 1))]
    options = {"cell_size": (90, 90), "camera": "front"}
    together = grid(sphere, [colours], **options)
    for c, f in enumerate(colours):
        np.testing.assert_array_equal(together[:, 90 * c : 90 * (c + 1)], grid(sphere, [[f]], **options))


def test_a_grid_canvas_beyond_the_memory_limit_is_refused_before_drawing(monkeypatch):
    # 10 x 20 cells of 300 x 300 RGB pixels, twice over while composing: 108 MB against a 1 MB limit
    monkeypatch.setenv("SPMORPH_MAX_BYTES", "1000000")
    s = shapes.icosphere(1)
    with pytest.raises(errors.ResourceLimitError, match=r"a grid of 10 × 20 cells of 300 × 300 pixels"):
        grid(s, [[s.vertices[:, 0]] * 20] * 10, cell_size=(300, 300))


def test_segments_are_drawn_as_lines_over_the_surface():
    """A line across a plain square shows as a dark stripe where it lies, and nowhere else."""
    square = shapes.grid(4, 4)  # [0, 1]² in z = 0, seen from the front (+z)
    plain = np.full((square.n_vertices, 3), 0.9)
    line = np.array([[[0.1, 0.5, 0.0], [0.9, 0.5, 0.0]]])  # horizontal, through the middle
    image = render(square, plain, segments=line, line_width=3.0, camera="front", size=(200, 200),
                   line_color="black").astype(float)
    bare = render(square, plain, camera="front", size=(200, 200)).astype(float)
    darker = (bare - image).sum(axis=2) > 150
    rows, cols = np.nonzero(darker)
    assert rows.size > 100  # a drawn line, several pixels thick
    assert np.ptp(rows) <= 8 and abs(rows.mean() - 100) < 6  # horizontal, at mid height
    assert np.ptp(cols) > 100  # long, as the segment
    same = grid(square, [[plain]], row_options=[{"segments": line, "line_width": 3.0}], camera="front",
                cell_size=(200, 200))
    assert ((bare.mean(axis=2) - same.astype(float).mean(axis=2)) > 50).sum() > 100  # grids draw them too
    with pytest.raises(errors.ArrayShapeError, match="segments"):
        render(square, plain, segments=np.zeros((3, 3)))
    with pytest.raises(errors.ArrayShapeError, match="NaN"):
        render(square, plain, segments=np.full((1, 2, 3), np.nan))

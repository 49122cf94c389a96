"""In-memory objects of other libraries both ways, the colour tolerance, and the sparse-matrix kind."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
from spmorph.errors import ArrayShapeError, MissingDependencyError, OptionError


@pytest.fixture
def coloured() -> spmorph.TriMesh:
    mesh = spmorph.shapes.icosphere(2)
    rng = np.random.default_rng(5)
    return mesh.replace(
        colors=rng.integers(0, 256, (mesh.n_vertices, 3)), uvs=rng.random((mesh.n_vertices, 2))
    )


def _same(a: spmorph.TriMesh, b: spmorph.TriMesh, *, colors: bool = True) -> None:
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.faces, b.faces)
    if colors:
        np.testing.assert_array_equal(a.colors, b.colors)


def test_trimesh_both_ways(coloured: spmorph.TriMesh) -> None:
    pytest.importorskip("trimesh")
    t = coloured.to_trimesh()
    assert t.vertices.shape == coloured.vertices.shape  # process=False: nothing merged
    _same(spmorph.as_mesh(t), coloured)
    plain = coloured.replace(colors=None)
    back = spmorph.as_mesh(plain.to_trimesh())  # uvs travel as TextureVisuals when there are no colours
    np.testing.assert_array_equal(back.uvs, coloured.uvs)


def test_pyvista_both_ways(coloured: spmorph.TriMesh) -> None:
    pv = pytest.importorskip("pyvista")
    poly = coloured.to_pyvista(fields={"height": coloured.vertices[:, 2], "xy": coloured.vertices[:, :2]})
    assert poly.point_data["RGB"].dtype == np.uint8
    np.testing.assert_array_equal(poly.point_data["height"], coloured.vertices[:, 2])
    np.testing.assert_array_equal(poly.active_texture_coordinates, coloured.uvs)
    back = spmorph.as_mesh(poly)
    _same(back, coloured)
    np.testing.assert_array_equal(back.uvs, coloured.uvs)
    quads = pv.Plane(i_resolution=3, j_resolution=2)
    assert spmorph.as_mesh(quads).n_faces == 2 * quads.n_cells  # triangulated
    with pytest.raises(ArrayShapeError, match="field 'bad' must have 162 rows"):
        coloured.to_pyvista(fields={"bad": np.zeros(3)})


def test_lapy_meshio_open3d_and_arrays(coloured: spmorph.TriMesh) -> None:
    pytest.importorskip("lapy")
    meshio = pytest.importorskip("meshio")
    _same(spmorph.as_mesh(coloured.to_lapy()), coloured, colors=False)
    m = meshio.Mesh(coloured.vertices, [("triangle", coloured.faces)],
                    point_data={"RGB": np.rint(coloured.colors * 255).astype(np.uint8)})
    _same(spmorph.as_mesh(m), coloured)
    _same(spmorph.as_mesh((coloured.vertices, coloured.faces)), coloured, colors=False)
    assert spmorph.as_mesh(coloured) is coloured
    try:
        import open3d as o3d
    except ImportError:
        pass
    else:
        o = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(coloured.vertices),
                                      o3d.utility.Vector3iVector(coloured.faces))
        _same(spmorph.as_mesh(o), coloured, colors=False)


def test_as_mesh_refuses_other_things() -> None:
    with pytest.raises(OptionError, match="as_point_cloud"):
        spmorph.as_mesh(np.zeros((5, 3)))
    with pytest.raises(OptionError, match=r"spmorph.read\('m.ply'\)"):
        spmorph.as_mesh("m.ply")


def test_as_point_cloud(coloured: spmorph.TriMesh) -> None:
    pv = pytest.importorskip("pyvista")
    np.testing.assert_array_equal(spmorph.as_point_cloud(coloured.vertices).points, coloured.vertices)
    cloud = spmorph.as_point_cloud(coloured.to_pyvista())
    np.testing.assert_array_equal(cloud.points, coloured.vertices)
    np.testing.assert_array_equal(cloud.colors, coloured.colors)
    pts = pv.PolyData(np.asarray(coloured.vertices))
    pts.point_data["Normals"] = coloured.vertices
    np.testing.assert_array_equal(spmorph.as_point_cloud(pts).normals, coloured.vertices)
    assert spmorph.as_point_cloud(coloured).n_points == coloured.n_vertices


def test_missing_library_gives_the_install_line(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "trimesh", None)  # as if not installed: importing it raises ImportError
    with pytest.raises(MissingDependencyError, match=r'pip install "spmorph\[interop\]"'):
        spmorph.shapes.icosphere(0).to_trimesh()


# -- colours within a tolerance ------------------------------------------------------------


def test_colours_within_1e9_are_clipped_beyond_refused() -> None:
    V, F = np.eye(3), [[0, 1, 2]]
    c = np.array([[1 + 2.2e-16, 0.5, -1e-12], [0.0, 1.0, 1 + 9e-10], [0.2, 0.2, 0.2]])
    mesh = spmorph.TriMesh(V, F, colors=c)
    assert mesh.colors.max() == 1.0 and mesh.colors.min() == 0.0
    np.testing.assert_array_equal(mesh.colors[2], 0.2)
    for bad in (1 + 2e-9, -2e-9):
        with pytest.raises(ArrayShapeError, match=r"\[0, 1\] \(within 1e-09\); 1 \(0\)"):
            spmorph.TriMesh(V, F, colors=[[bad, 0, 0], [0, 0, 0], [0, 0, 0]])


# -- the sparse convention -----------------------------------------------------------------


def test_matrices_kind() -> None:
    op = spmorph.laplacian(spmorph.shapes.icosphere(2))
    f = np.linspace(0, 1, op.n)
    La, Ma = op.matrices()
    assert isinstance(La, sp.csr_array) and La is op.stiffness
    Lm, Mm = op.matrices(kind="matrix")
    assert isinstance(Lm, sp.csr_matrix) and isinstance(Mm, sp.csr_matrix)
    np.testing.assert_array_equal(Lm * f, La @ f)  # '*' is the product for matrices ...
    assert (La * f).shape == (op.n, op.n)  # ... and an element-wise broadcast for arrays
    with pytest.raises(OptionError, match="'array', 'matrix'"):
        op.matrices(kind="dense")


def test_datasets_error_points_to_spmorph_data(monkeypatch: pytest.MonkeyPatch, tmp_path) -> None:  # noqa: ANN001
    from spmorph.io import datasets

    monkeypatch.delenv("SPMORPH_DATA", raising=False)
    monkeypatch.setattr(datasets, "_candidates", lambda: [("<repository>/../shared/data", tmp_path / "none")])
    monkeypatch.setattr(
        datasets, "__file__", str(tmp_path / "site-packages" / "spmorph" / "io" / "datasets.py")
    )
    with pytest.raises(datasets.DataNotFoundError, match="only works from a source checkout.*SPMORPH_DATA="):
        datasets.data_dir()

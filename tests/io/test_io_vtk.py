"""Legacy VTK, VTP and VTU: a corpus written by VTK (through PyVista) and lapy, and round trips both ways.

The reference for every file is what VTK itself reads from it
(``pyvista.read(...).triangulate()``): the same points (bit for bit), the
same triangles (as oriented cycles), the same uint8 colours.  Round trips
go spmorph -> lapy (``read_vtk``, ``read_off``), PyVista (``.vtk``, ``.vtp``,
``.vtu``, ``.ply`` with colours), meshio and trimesh, and back.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph.errors import FormatError

pv = pytest.importorskip("pyvista")
vtk = pytest.importorskip("vtk")


def _cycles(faces: np.ndarray) -> list[tuple[int, ...]]:
    """Oriented triangles with each rotated to start at its smallest index, sorted (order-free comparison)."""
    F = np.asarray(faces)
    k = np.argmin(F, axis=1)
    rolled = np.stack([F[np.arange(len(F)), (k + i) % 3] for i in range(3)], axis=1)
    return sorted(map(tuple, rolled.tolist()))


def _sphere(colors: bool, scalars: bool) -> pv.PolyData:
    s = pv.Sphere(theta_resolution=12, phi_resolution=9)
    if colors:
        rgb = (np.arange(s.n_points * 3).reshape(-1, 3) * 7 % 256).astype(np.uint8)
        s.point_data["RGB"] = rgb
    if scalars:
        s.point_data["height"] = np.asarray(s.points[:, 2], dtype=np.float64)
    return s


def _legacy(data: pv.PolyData, path: Path, *, binary: bool, version: int) -> Path:
    w = vtk.vtkPolyDataWriter()
    w.SetFileName(str(path))
    w.SetInputData(data)
    w.SetFileTypeToBinary() if binary else w.SetFileTypeToASCII()
    w.SetFileVersion(version)
    assert w.Write() == 1
    return path


def _xml(data: pv.DataSet, path: Path, *, mode: str, compressor: str, header: int, big: bool,
         base64: bool = True) -> Path:
    w = vtk.vtkXMLPolyDataWriter() if path.suffix == ".vtp" else vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(str(path))
    w.SetInputData(data)
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[
        mode
    ]()
    w.SetEncodeAppendedData(base64)
    {"none": w.SetCompressorTypeToNone, "zlib": w.SetCompressorTypeToZLib,
     "lzma": w.SetCompressorTypeToLZMA}[compressor]()
    w.SetHeaderTypeToUInt32() if header == 32 else w.SetHeaderTypeToUInt64()
    w.SetByteOrderToBigEndian() if big else w.SetByteOrderToLittleEndian()
    assert w.Write() == 1
    return path


def _check_same_as_vtk(path: Path, *, colors: bool) -> spmorph.TriMesh:
    mesh = spmorph.read(path)
    ref = pv.read(path)
    if isinstance(ref, pv.PolyData):
        ref = ref.triangulate()
        triangles = np.asarray(ref.faces).reshape(-1, 4)[:, 1:]
    else:
        triangles = ref.cells_dict[5]
    np.testing.assert_array_equal(mesh.vertices, np.asarray(ref.points, dtype=np.float64))
    assert _cycles(mesh.faces) == _cycles(triangles)
    if colors:
        np.testing.assert_array_equal(np.rint(mesh.colors * 255).astype(np.uint8), ref.point_data["RGB"])
    else:
        assert mesh.colors is None
    return mesh


# -- the corpus ------------------------------------------------------------------------


@pytest.mark.parametrize("binary", [False, True])
@pytest.mark.parametrize("version", [42, 51])
@pytest.mark.parametrize(("colors", "scalars"), [(False, False), (True, False), (True, True), (False, True)])
def test_legacy_vtk_written_by_vtk(
    tmp_path: Path, binary: bool, version: int, colors: bool, scalars: bool
) -> None:
    path = _legacy(_sphere(colors, scalars), tmp_path / "s.vtk", binary=binary, version=version)
    _check_same_as_vtk(path, colors=colors)


@pytest.mark.parametrize("binary", [False, True])
@pytest.mark.parametrize("version", [42, 51])
def test_triangle_strips_read_as_vtk_triangulates_them(tmp_path: Path, binary: bool, version: int) -> None:
    strips = pv.Sphere(theta_resolution=10, phi_resolution=8).strip()
    assert strips.n_strips > 0 and strips.n_cells == strips.n_strips
    _check_same_as_vtk(_legacy(strips, tmp_path / "strips.vtk", binary=binary, version=version), colors=False)
    _check_same_as_vtk(_xml(strips, tmp_path / "strips.vtp", mode="binary", compressor="zlib", header=64,
                            big=False), colors=False)


def test_quads_and_pyvista_save(tmp_path: Path) -> None:
    """Quads are fan-triangulated, (a b c d) -> (a b c), (a c d) (VTK may pick the other diagonal)."""
    plane = pv.Plane(i_resolution=4, j_resolution=3)
    quads = np.asarray(plane.faces).reshape(-1, 5)[:, 1:]
    fan = np.stack([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]], axis=1).reshape(-1, 3)
    for name in ("plane.vtk", "plane.vtp"):
        plane.save(tmp_path / name)  # PyVista's own defaults (binary; zlib for XML)
        mesh = spmorph.read(tmp_path / name)
        np.testing.assert_array_equal(mesh.vertices, np.asarray(plane.points, dtype=np.float64))
        np.testing.assert_array_equal(mesh.faces, fan)


@pytest.mark.parametrize("mode", ["ascii", "binary", "appended"])
@pytest.mark.parametrize("compressor", ["none", "zlib", "lzma"])
@pytest.mark.parametrize(("header", "big"), [(32, False), (64, False), (64, True)])
def test_vtp_written_by_vtk(tmp_path: Path, mode: str, compressor: str, header: int, big: bool) -> None:
    path = _xml(
        _sphere(True, True), tmp_path / "s.vtp", mode=mode, compressor=compressor, header=header, big=big
    )
    _check_same_as_vtk(path, colors=True)


@pytest.mark.parametrize("base64", [True, False])
def test_vtu_written_by_vtk(tmp_path: Path, base64: bool) -> None:
    grid = _sphere(True, False).cast_to_unstructured_grid()
    path = _xml(
        grid, tmp_path / "s.vtu", mode="appended", compressor="zlib", header=64, big=False, base64=base64
    )
    _check_same_as_vtk(path, colors=True)


def test_lz4_is_read_or_named(tmp_path: Path) -> None:
    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(str(tmp_path / "s.vtp"))
    w.SetInputData(_sphere(False, False))
    w.SetCompressorTypeToLZ4()
    w.Write()
    try:
        import lz4.block  # noqa: F401
    except ImportError:
        with pytest.raises(FormatError, match="lz4"):
            spmorph.read(tmp_path / "s.vtp")
    else:
        _check_same_as_vtk(tmp_path / "s.vtp", colors=False)


def test_lapy_written_vtk(tmp_path: Path) -> None:
    lapy = pytest.importorskip("lapy")
    mesh = spmorph.shapes.icosphere(2)
    lapy.TriaMesh(np.array(mesh.vertices), np.array(mesh.faces)).write_vtk(str(tmp_path / "lapy.vtk"))
    back = spmorph.read(tmp_path / "lapy.vtk")
    np.testing.assert_array_equal(back.faces, mesh.faces)
    # lapy declares the points 'float': read as float32, as VTK reads them
    np.testing.assert_array_equal(back.vertices, mesh.vertices.astype(np.float32))


# -- round trips through the other libraries ---------------------------------------------


@pytest.fixture
def coloured() -> spmorph.TriMesh:
    mesh = spmorph.shapes.icosphere(2)
    rgb = np.random.default_rng(3).integers(0, 256, (mesh.n_vertices, 3))
    return mesh.replace(colors=rgb)


@pytest.mark.parametrize(
    ("name", "binary"),
    [
        ("m.vtk", False),
        ("m.vtk", True),
        ("m.vtp", True),
        ("m.vtp", False),
        ("m.vtu", True),
        ("m.ply", True),
        ("m.ply", False),
    ],
)
def test_pyvista_reads_what_spmorph_writes(tmp_path: Path, coloured: spmorph.TriMesh, name: str,
                                           binary: bool) -> None:
    path = tmp_path / name
    spmorph.write(path, coloured, binary=binary)
    ref = pv.read(path)
    if name.endswith(".ply"):  # VTK's PLY reader keeps float32 points
        np.testing.assert_array_equal(ref.points, coloured.vertices.astype(np.float32))
    else:
        np.testing.assert_array_equal(ref.points, coloured.vertices)
    if isinstance(ref, pv.PolyData):
        np.testing.assert_array_equal(ref.regular_faces, coloured.faces)
    else:
        np.testing.assert_array_equal(ref.cells_dict[5], coloured.faces)
    rgb = np.asarray(ref.point_data["RGB"])
    assert rgb.dtype == np.uint8  # the uint8 RGB array VTK understands as colours
    np.testing.assert_array_equal(rgb, np.rint(coloured.colors * 255))
    # and back through pyvista's writer
    ref.save(tmp_path / f"again{path.suffix}", **({"texture": "RGB"} if name.endswith(".ply") else {}))
    again = spmorph.read(tmp_path / f"again{path.suffix}")
    np.testing.assert_array_equal(again.vertices, ref.points)
    np.testing.assert_array_equal(again.faces, coloured.faces)
    np.testing.assert_array_equal(again.colors, coloured.colors)


def test_lapy_reads_what_spmorph_writes(tmp_path: Path, coloured: spmorph.TriMesh) -> None:
    lapy = pytest.importorskip("lapy")
    spmorph.write(tmp_path / "m.vtk", coloured)   # ASCII POLYDATA by default: what lapy reads
    spmorph.write(tmp_path / "m.off", coloured)   # plain OFF by default
    assert (tmp_path / "m.off").read_text().startswith("OFF\n")
    for name in ("m.vtk", "m.off"):
        tria = getattr(lapy.TriaMesh, "read_" + name[2:])(str(tmp_path / name))
        np.testing.assert_array_equal(tria.t, coloured.faces)
        # lapy parses points as float32
        np.testing.assert_allclose(tria.v, coloured.vertices, rtol=0, atol=1e-7)


def test_meshio_both_ways(tmp_path: Path, coloured: spmorph.TriMesh) -> None:
    meshio = pytest.importorskip("meshio")
    spmorph.write(tmp_path / "m.vtu", coloured)
    m = meshio.read(tmp_path / "m.vtu")
    np.testing.assert_array_equal(m.points, coloured.vertices)
    np.testing.assert_array_equal(m.cells_dict["triangle"], coloured.faces)
    np.testing.assert_array_equal(m.point_data["RGB"], np.rint(coloured.colors * 255))
    for name in ("w.vtu", "w.vtk", "w.ply", "w.obj", "w.off"):
        m.write(tmp_path / name)
        back = spmorph.read(tmp_path / name)
        np.testing.assert_array_equal(back.faces, coloured.faces)
        np.testing.assert_allclose(back.vertices, coloured.vertices, rtol=1e-15 if name != "w.off" else 1e-7)


def test_trimesh_both_ways(tmp_path: Path, coloured: spmorph.TriMesh) -> None:
    trimesh = pytest.importorskip("trimesh")
    for name in ("m.ply", "m.obj", "m.off", "m.stl"):
        spmorph.write(tmp_path / name, coloured, colors=True)
        t = trimesh.load(tmp_path / name, process=False)
        if name == "m.stl":
            np.testing.assert_allclose(t.vertices[t.faces], coloured.vertices[coloured.faces], atol=1e-7)
            continue
        np.testing.assert_array_equal(t.faces, coloured.faces)
        np.testing.assert_allclose(t.vertices, coloured.vertices, rtol=1e-15)
        if name == "m.ply":
            np.testing.assert_array_equal(t.visual.vertex_colors[:, :3], np.rint(coloured.colors * 255))
    t = coloured.to_trimesh()
    for name in ("t.ply", "t.obj", "t.stl", "t.off"):
        t.export(tmp_path / name)
        back = spmorph.read(tmp_path / name)
        if name == "t.stl":  # trimesh's STL: a blank line before endsolid; positions as float32
            np.testing.assert_allclose(
                back.vertices[back.faces], coloured.vertices[coloured.faces], atol=1e-6
            )
            continue
        np.testing.assert_array_equal(back.faces, coloured.faces)
        np.testing.assert_allclose(back.vertices, coloured.vertices, rtol=1e-7)
        if name == "t.ply":  # trimesh writes an opaque alpha channel
            np.testing.assert_array_equal(back.colors[:, :3], coloured.colors)
            np.testing.assert_array_equal(back.colors[:, 3], 1.0)


def test_trimesh_ascii_stl(tmp_path: Path) -> None:
    trimesh = pytest.importorskip("trimesh")
    t = spmorph.shapes.icosphere(1).to_trimesh()
    (tmp_path / "t.stl").write_bytes(trimesh.exchange.stl.export_stl_ascii(t).encode())
    assert (
        "\n\nendsolid" in (tmp_path / "t.stl").read_text()
        or "\n endsolid" in (tmp_path / "t.stl").read_text()
    )
    back = spmorph.read(tmp_path / "t.stl")
    assert back.n_faces == 80 and back.n_vertices == 42

"""
Reading, writing and converting meshes
======================================

:func:`spmorph.write` and :func:`spmorph.read` handle PLY, OBJ, OFF, STL and
VTK's legacy, VTP and VTU files (writing atomically: a reader never sees a
half-written file); :func:`spmorph.as_mesh` takes the meshes of trimesh,
PyVista, meshio, lapy and Open3D, and :meth:`~spmorph.TriMesh.to_trimesh`
and :meth:`~spmorph.TriMesh.to_pyvista` hand a mesh back.  Vertex order is
kept both ways, so a per-vertex field computed on one side stays valid on
the other.  The conversions need ``pip install "spmorph[viz,interop]"``.
"""

import shutil
import tempfile
from pathlib import Path

import numpy as np

import spmorph

folder = Path(tempfile.mkdtemp(prefix="spmorph-io-"))  # your own paths go here

ellipsoid = spmorph.shapes.ellipsoid(1.5, 1.0, 0.6, level=3)
colours = 0.5 + 0.5 * ellipsoid.vertices / np.abs(ellipsoid.vertices).max(axis=0)
painted = ellipsoid.replace(colors=colours)

# %%
# Files: binary PLY keeps the colours; OFF is written as plain ``OFF`` (no
# colours) unless ``colors=True``; ``overwrite=True`` replaces an old file.
for name in ("ellipsoid.ply", "ellipsoid.obj", "ellipsoid.off"):
    spmorph.write(folder / name, painted, overwrite=True)
    back = spmorph.read(folder / name)
    moved = np.abs(back.vertices - painted.vertices).max()
    print(f"{name}: {back.n_vertices} vertices, {back.n_faces} faces, "
          f"colours {'kept' if back.colors is not None else 'not stored'}, largest vertex change {moved:.1e}")

mesh = spmorph.read(folder / "ellipsoid.ply")

# %%
# trimesh: the same vertices in the same order (``process=False``), the
# colours as uint8 vertex colours.
tm = mesh.to_trimesh()
print(f"trimesh: area {tm.area:.4f} (spmorph {mesh.area:.4f}), volume {tm.volume:.4f}, "
      f"watertight {tm.is_watertight}")
assert np.array_equal(spmorph.as_mesh(tm).faces, mesh.faces)

# %%
# PyVista: fields travel as point data, and come back as the same array.
H = spmorph.geometry.mean_curvature(mesh)
poly = mesh.to_pyvista({"mean curvature": H})
print(f"pyvista: {poly.n_points} points, {poly.n_cells} cells, point data {list(poly.point_data)}")
again = spmorph.as_mesh(poly)
assert np.allclose(again.vertices, mesh.vertices)

# %%
# The field drawn on the mesh that came back through PyVista: the mean
# curvature is largest at the ends of the long axis.
spmorph.viz.render(
    again,
    np.asarray(poly.point_data["mean curvature"]),
    title="Mean curvature of an ellipsoid (1.5 : 1 : 0.6), read back from PLY and PyVista",
    colorbar_label="mean curvature H",
    camera={"direction": (1.0, -0.8, 0.9), "view_up": (0.0, 0.0, 1.0)},  # one end of the long axis in view
    size=(640, 480),
    path="ellipsoid_mean_curvature.png",
)

shutil.rmtree(folder)  # the example's scratch files
